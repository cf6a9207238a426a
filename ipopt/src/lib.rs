//! Nonlinear-programming backend: the [`Nlp`] trait and the [`IpoptSolver`].
//!
//! Ipopt (with MUMPS) is not thread-safe, so every solve in the process is
//! serialised behind one lock; evaluation callbacks may still use threads.

#![deny(missing_docs)]

mod callbacks;
mod cancel;
mod dcheck;
mod error;
pub mod ffi;
mod kkt;
mod nlp;
mod options;
mod progress;
mod solve;
mod status;
mod validate;

pub use cancel::{sigint_token, CancelToken};
pub use dcheck::DerivativeCheck;
pub use error::SolverError;
pub use kkt::{KktStats, LinearSolver};
pub use nlp::{EvalError, Nlp};
pub use options::{IpoptSolver, OptionValue};
pub use progress::Progress;
pub use solve::SolveResult;
pub use status::IpoptStatus;
