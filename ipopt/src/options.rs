//! Typed option builder for [`IpoptSolver`] and passing options to Ipopt.

use std::ffi::CString;
use std::fmt;
use std::time::Duration;

use super::cancel::CancelToken;
use super::error::SolverError;
use super::ffi;
use super::kkt::LinearSolver;

/// Value of an Ipopt option; the variant picks the `AddIpopt*Option` call.
#[derive(Debug, Clone, PartialEq)]
pub enum OptionValue {
    /// String option (`AddIpoptStrOption`).
    Str(String),
    /// Integer option (`AddIpoptIntOption`).
    Int(i32),
    /// Numeric option (`AddIpoptNumOption`).
    Num(f64),
}

impl OptionValue {
    /// A value from command-line text: an integer if it parses as one, else a number, else a
    /// string (so a numeric option given as `1` must be written `1.0`).
    pub fn parse(text: &str) -> OptionValue {
        if let Ok(i) = text.parse::<i32>() {
            OptionValue::Int(i)
        } else if let Ok(x) = text.parse::<f64>() {
            OptionValue::Num(x)
        } else {
            OptionValue::Str(text.to_string())
        }
    }
}

impl fmt::Display for OptionValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Str(s) => write!(f, "\"{s}\""),
            Self::Int(i) => write!(f, "{i}"),
            Self::Num(x) => write!(f, "{x}"),
        }
    }
}

/// Ipopt solver configuration; build with [`IpoptSolver::new`] and the
/// option methods, then call [`IpoptSolver::solve`].
#[derive(Debug, Clone)]
pub struct IpoptSolver {
    pub(super) options: Vec<(String, OptionValue)>,
    pub(super) cancel: Option<CancelToken>,
    pub(super) linear_solver: LinearSolver,
    pub(super) time_limit: Option<Duration>,
}

impl Default for IpoptSolver {
    fn default() -> Self {
        Self::new()
    }
}

impl IpoptSolver {
    /// A solver with Ipopt's defaults. The Hessian follows the program: exact when
    /// [`Nlp::hessian_structure`](super::Nlp::hessian_structure) gives one (set
    /// `hessian_approximation` to `limited-memory` to ignore it), limited-memory (L-BFGS)
    /// otherwise.
    pub fn new() -> Self {
        Self {
            options: Vec::new(),
            cancel: None,
            linear_solver: LinearSolver::Ipopt,
            time_limit: None,
        }
    }

    /// Stops every solve of this solver at the next iteration once `token` is cancelled
    /// ([`IpoptStatus::UserRequestedStop`](super::IpoptStatus), with
    /// [`SolveResult::interrupted`](super::SolveResult) set and the last iterate returned).
    pub fn cancel_on(mut self, token: CancelToken) -> Self {
        self.cancel = Some(token);
        self
    }

    /// Stops every solve of this solver at the first iteration that ends after `limit` of
    /// wall time ([`IpoptStatus::UserRequestedStop`](super::IpoptStatus), with
    /// [`SolveResult::timed_out`](super::SolveResult) set and the last iterate returned).
    /// Wall time, not Ipopt's `max_cpu_time`, which adds up the threads of parallel callbacks.
    pub fn time_limit(mut self, limit: Duration) -> Self {
        self.time_limit = Some(limit);
        self
    }

    /// The limit set with [`IpoptSolver::time_limit`].
    pub fn wall_time_limit(&self) -> Option<Duration> {
        self.time_limit
    }

    /// Chooses the linear solver of the KKT systems. [`LinearSolver::Condensed`] sets
    /// `linear_solver ma27` and `linear_system_scaling none` before this solver's own
    /// options (an explicit `linear_solver` option still wins).
    pub fn linear_solver(mut self, solver: LinearSolver) -> Self {
        self.linear_solver = solver;
        self
    }

    /// The linear solver chosen with [`IpoptSolver::linear_solver`].
    pub fn kkt_solver(&self) -> LinearSolver {
        self.linear_solver
    }

    /// Sets `tol`, the convergence tolerance.
    pub fn tol(self, tol: f64) -> Self {
        self.option_num("tol", tol)
    }

    /// Sets `max_iter`.
    pub fn max_iter(self, max_iter: i32) -> Self {
        self.option_int("max_iter", max_iter)
    }

    /// Sets `print_level` (0 = silent, 5 = Ipopt's default).
    pub fn print_level(self, level: i32) -> Self {
        self.option_int("print_level", level)
    }

    /// Sets any string option; a later value for the same name replaces it.
    pub fn option_str(self, name: &str, value: &str) -> Self {
        self.option(name, OptionValue::Str(value.to_string()))
    }

    /// Sets any integer option.
    pub fn option_int(self, name: &str, value: i32) -> Self {
        self.option(name, OptionValue::Int(value))
    }

    /// Sets any numeric option.
    pub fn option_num(self, name: &str, value: f64) -> Self {
        self.option(name, OptionValue::Num(value))
    }

    /// Sets each numeric option of `defaults` that is not set yet (the caller's choice wins).
    pub fn with_defaults(mut self, defaults: &[(&str, f64)]) -> Self {
        for &(name, value) in defaults {
            if !self.options.iter().any(|(n, _)| n == name) {
                self = self.option_num(name, value);
            }
        }
        self
    }

    /// Sets an option of any type.
    pub fn option(mut self, name: &str, value: OptionValue) -> Self {
        match self.options.iter_mut().find(|(n, _)| n == name) {
            Some(slot) => slot.1 = value,
            None => self.options.push((name.to_string(), value)),
        }
        self
    }

    /// The options that will be passed to Ipopt, in order.
    pub fn options(&self) -> &[(String, OptionValue)] {
        &self.options
    }
}

fn c_string(name: &str, s: &str) -> Result<CString, SolverError> {
    CString::new(s).map_err(|_| SolverError::OptionRejected {
        name: name.to_string(),
        value: format!("{s:?} (contains a NUL byte)"),
    })
}

/// Passes each option to `problem`; the first one Ipopt rejects is an error.
///
/// # Safety
/// `problem` must be a live problem from `CreateIpoptProblem`.
pub(super) unsafe fn apply(
    problem: ffi::IpoptProblem,
    options: &[(String, OptionValue)],
) -> Result<(), SolverError> {
    for (name, value) in options {
        let key = c_string(name, name)?;
        // SAFETY: `problem` is live; the strings outlive the calls (Ipopt copies them).
        let ok = unsafe {
            match value {
                OptionValue::Str(s) => {
                    let v = c_string(name, s)?;
                    ffi::AddIpoptStrOption(problem, key.as_ptr(), v.as_ptr())
                }
                OptionValue::Int(i) => ffi::AddIpoptIntOption(problem, key.as_ptr(), *i),
                OptionValue::Num(x) => ffi::AddIpoptNumOption(problem, key.as_ptr(), *x),
            }
        };
        if !ffi::to_bool(ok) {
            return Err(SolverError::OptionRejected {
                name: name.clone(),
                value: value.to_string(),
            });
        }
    }
    Ok(())
}
