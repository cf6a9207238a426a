//! Checking a solved motion, apart from how it was solved: the dense sampled verifier
//! (`sampled`), which recomputes every constraint in plain f64 at many instants of every
//! interval; the proof (`proved`), which encloses every constraint over every instant with
//! Taylor models; what happens where the stance changes (`transition`); and the working-set
//! solve's report of the rows Ipopt did not see (`working_set`).

pub mod proved;
mod sampled;
pub mod tail;
pub mod transition;
pub mod working_set;

pub use proved::{ProvedBound, Verdict};
pub use sampled::*;
pub use tail::{margin_against_tail, TailReport};
pub use transition::{transitions, Transition};
