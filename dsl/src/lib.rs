//! mcmotion: whole-body multi-contact motion generation by optimisation.
//!
//! The numeric core lives in [`mcmotion_core`], re-exported here as [`core`].
pub use mcmotion_core as core;

pub mod enclosure;
pub mod solver;
