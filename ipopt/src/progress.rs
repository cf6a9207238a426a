//! What the intermediate callback reports once per iteration.

use std::time::Duration;

/// Per-iteration state handed to the progress closure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Iteration number (0 is the starting point).
    pub iteration: usize,
    /// Objective value, as in Ipopt's iteration output.
    pub objective: f64,
    /// Primal infeasibility.
    pub inf_pr: f64,
    /// Dual infeasibility.
    pub inf_du: f64,
    /// Barrier parameter.
    pub mu: f64,
    /// Infinity norm of the primal step.
    pub d_norm: f64,
    /// Primal step size.
    pub alpha_pr: f64,
    /// Dual step size.
    pub alpha_du: f64,
    /// Line-search trials in this iteration.
    pub ls_trials: usize,
    /// True while in the restoration phase.
    pub restoration: bool,
    /// Wall time since the solve started.
    pub elapsed: Duration,
}
