//! Checking a solved motion, apart from how it was solved: today the dense sampled verifier
//! (`sampled`), which recomputes every constraint in plain f64 at many instants of every
//! interval, and the working-set solve's report of the rows Ipopt did not see
//! (`working_set`); a rigorous enclosure over every instant belongs beside them (issue 33).

mod sampled;
pub mod working_set;

pub use sampled::*;
