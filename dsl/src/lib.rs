//! mcmotion: whole-body multi-contact motion generation by optimisation.
//!
//! The numeric core lives in [`mcmotion_core`], re-exported here as [`core`].
// `!(x > 0.0)` is deliberate throughout: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub use mcmotion_core as core;

// Lets the expansion of `#[mcmotion::constraint]` (which names `::mcmotion`) work inside the
// crate too.
extern crate self as mcmotion;

pub mod constraints;
pub mod ctrl;
pub mod custom;
pub mod enclosure;
pub mod interval;
pub mod keyframes;
pub mod layout;
pub mod nlp;
pub mod output;
pub mod problem;
pub mod refine;
pub mod separating_planes;
/// Plots and the viewer (the `mcmotion-report` crate).
pub use mcmotion_report as report;
pub mod solution_table;
pub mod solve;
pub mod start;
/// The Ipopt backend (the `mcmotion-ipopt` crate): the [`solver::Nlp`] trait, the solver, its
/// options and statuses, cancellation.
pub use mcmotion_ipopt as solver;
pub mod summary;
pub mod trajectory;
pub mod verify;
pub mod working_set;

pub use mcmotion_macros::{constraint, motion};
