//! Checking a solved motion, apart from how it was solved: today the dense sampled verifier
//! (`sampled`), which recomputes every constraint in plain f64 at many instants of every
//! interval; a rigorous enclosure over every instant belongs beside it (issue 33).

mod sampled;

pub use sampled::*;
