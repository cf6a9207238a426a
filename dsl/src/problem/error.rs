//! Errors of building, validating and solving a motion problem.

use crate::custom::{nearest_list, NameError};
use thiserror::Error;

/// Why a motion problem is not valid, or could not be solved.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ProblemError {
    /// The robot model could not be read or a name is unknown to it.
    #[error(transparent)]
    Model(#[from] mcmotion_core::ModelError),
    /// A name (surface, contact, phase, dof) the problem does not know.
    #[error("unknown {what} `{name}`; nearest: {}", nearest_list(near))]
    Unknown {
        /// "surface", "contact", "phase" or "dof".
        what: &'static str,
        /// The name asked for.
        name: String,
        /// Existing names closest to it.
        near: Vec<String>,
    },
    /// An error in a custom constraint (an unknown name it uses, ...).
    #[error("custom constraint `{constraint}`: {error}")]
    InConstraint {
        /// The constraint's name.
        constraint: String,
        /// What is wrong.
        error: Box<ProblemError>,
    },
    /// Two things of one kind with the same name.
    #[error("duplicate {what} `{name}`")]
    Duplicate {
        /// What kind of thing.
        what: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A number that is NaN or infinite where a finite one is needed.
    #[error("{what} is not finite ({value})")]
    NotFinite {
        /// Where it was found.
        what: String,
        /// The value.
        value: f64,
    },
    /// Anything else that makes the problem meaningless, with the reason.
    #[error("invalid problem: {0}")]
    Invalid(String),
    /// A phase whose contact points cannot carry an arbitrary wrench (Omega singular).
    #[error("phase `{phase}`: degenerate stance: {reason}")]
    DegenerateStance {
        /// Phase name.
        phase: String,
        /// What is wrong (too few points, collinear points).
        reason: String,
    },
    /// The solver backend failed before or during the solve.
    #[error("solver: {0}")]
    Solver(String),
    /// Writing results failed.
    #[error("cannot write {path}: {reason}")]
    Io {
        /// File path.
        path: String,
        /// OS error.
        reason: String,
    },
}

/// An unknown name of a custom constraint is an unknown name of the problem.
impl From<NameError> for ProblemError {
    fn from(e: NameError) -> Self {
        ProblemError::Unknown {
            what: e.what,
            name: e.name,
            near: e.near,
        }
    }
}

/// Checks that `v` is finite, naming it otherwise.
pub(crate) fn finite(what: impl FnOnce() -> String, v: f64) -> Result<f64, ProblemError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ProblemError::NotFinite {
            what: what(),
            value: v,
        })
    }
}
