//! [`IpoptSolver`]: validates an [`Nlp`], runs Ipopt on it, collects the result.

use std::ptr;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use super::callbacks::{self, Ctx};
use super::ffi::{self, Index};
use super::nlp::Nlp;
use super::options::{self, OptionValue};
use super::status::IpoptStatus;

/// Ipopt with MUMPS is not thread-safe: one solve per process at a time.
static SOLVE_LOCK: Mutex<()> = Mutex::new(());

/// Ipopt solver configuration; build with [`IpoptSolver::new`] and the
/// option methods, then call [`IpoptSolver::solve`].
#[derive(Debug, Clone)]
pub struct IpoptSolver {
    pub(super) options: Vec<(String, OptionValue)>,
}

/// Per-iteration state handed to the progress closure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Iteration number (0 is the starting point).
    pub iteration: usize,
    /// Objective value (of the scaled problem, as Ipopt reports it).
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

/// Outcome of a solve: Ipopt's status and its final iterate.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveResult {
    /// Ipopt's return status.
    pub status: IpoptStatus,
    /// Final primal point.
    pub x: Vec<f64>,
    /// Objective at `x`.
    pub objective: f64,
    /// Constraint values at `x`.
    pub g: Vec<f64>,
    /// Constraint multipliers.
    pub mult_g: Vec<f64>,
    /// Lower-bound multipliers.
    pub mult_x_l: Vec<f64>,
    /// Upper-bound multipliers.
    pub mult_x_u: Vec<f64>,
    /// Last iteration number seen by the intermediate callback.
    pub iterations: usize,
    /// Wall time of the solve.
    pub elapsed: Duration,
    /// First panic or [`EvalError`](super::EvalError) raised by a callback;
    /// Ipopt then typically ends with `InvalidNumberDetected` or
    /// `UserRequestedStop`.
    pub callback_error: Option<String>,
}

/// Errors detected before or around the solve (not Ipopt's own status).
#[derive(Debug, thiserror::Error)]
pub enum SolverError {
    /// Ipopt rejected an option (unknown name, wrong type or bad value).
    #[error("Ipopt rejected option `{name}` = {value}")]
    OptionRejected {
        /// Option name.
        name: String,
        /// Rejected value.
        value: String,
    },
    /// A size does not fit Ipopt's `int` indices.
    #[error("{what} = {len} exceeds Ipopt's index range")]
    TooLarge {
        /// Which size.
        what: &'static str,
        /// Its value.
        len: usize,
    },
    /// A NaN (or, for the initial point, infinite) input value.
    #[error("{what}[{index}] = {value} is not a valid number")]
    NonFinite {
        /// Which array.
        what: &'static str,
        /// Entry index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Bounds that admit no value (lower above upper, or an infinite bound
    /// on the wrong side).
    #[error("{what} bounds at index {index} admit no value: lower {lower}, upper {upper}")]
    InconsistentBounds {
        /// `"variable"` or `"constraint"`.
        what: &'static str,
        /// Entry index.
        index: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A Jacobian structure entry outside the `m x n` matrix.
    #[error("Jacobian structure entry {entry} = ({row}, {col}) is outside {m} x {n}")]
    JacobianIndex {
        /// Entry position in the structure.
        entry: usize,
        /// Row index.
        row: usize,
        /// Column index.
        col: usize,
        /// Number of constraints.
        m: usize,
        /// Number of variables.
        n: usize,
    },
    /// `CreateIpoptProblem` returned null.
    #[error("Ipopt could not create the problem")]
    CreateFailed,
    /// A callback failed while the derivative checker ran.
    #[error("callback failed during derivative check: {0}")]
    Callback(String),
    /// The derivative checker's output could not be read or parsed.
    #[error("derivative checker: {0}")]
    DerivativeCheck(String),
}

/// Validated problem data, ready for `CreateIpoptProblem`.
struct Data {
    n: Index,
    m: Index,
    x_l: Vec<f64>,
    x_u: Vec<f64>,
    g_l: Vec<f64>,
    g_u: Vec<f64>,
    x0: Vec<f64>,
    rows: Vec<Index>,
    cols: Vec<Index>,
}

fn index(what: &'static str, len: usize) -> Result<Index, SolverError> {
    Index::try_from(len).map_err(|_| SolverError::TooLarge { what, len })
}

fn check_bounds(what: &'static str, l: &[f64], u: &[f64]) -> Result<(), SolverError> {
    for (i, (&lo, &up)) in l.iter().zip(u).enumerate() {
        let names = if what == "variable" {
            ("x_l", "x_u")
        } else {
            ("g_l", "g_u")
        };
        for (name, v) in [(names.0, lo), (names.1, up)] {
            if v.is_nan() {
                return Err(SolverError::NonFinite {
                    what: name,
                    index: i,
                    value: v,
                });
            }
        }
        if lo > up || lo == f64::INFINITY || up == f64::NEG_INFINITY {
            return Err(SolverError::InconsistentBounds {
                what,
                index: i,
                lower: lo,
                upper: up,
            });
        }
    }
    Ok(())
}

impl Data {
    /// Queries and validates sizes, bounds, start and Jacobian structure.
    /// Arrays start as NaN so entries the problem forgot to fill are caught.
    fn new<P: Nlp + ?Sized>(nlp: &P) -> Result<Self, SolverError> {
        let (n, m) = (nlp.n(), nlp.m());
        let (ni, mi) = (index("n", n)?, index("m", m)?);
        let (mut x_l, mut x_u) = (vec![f64::NAN; n], vec![f64::NAN; n]);
        let (mut g_l, mut g_u) = (vec![f64::NAN; m], vec![f64::NAN; m]);
        nlp.bounds(&mut x_l, &mut x_u, &mut g_l, &mut g_u);
        check_bounds("variable", &x_l, &x_u)?;
        check_bounds("constraint", &g_l, &g_u)?;
        let mut x0 = vec![f64::NAN; n];
        nlp.initial_point(&mut x0);
        if let Some((index, &value)) = x0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SolverError::NonFinite {
                what: "initial point x",
                index,
                value,
            });
        }
        let structure = nlp.jacobian_structure();
        index("Jacobian non-zeros", structure.len())?;
        let (mut rows, mut cols) = (Vec::new(), Vec::new());
        for (entry, &(row, col)) in structure.iter().enumerate() {
            if row >= m || col >= n {
                return Err(SolverError::JacobianIndex {
                    entry,
                    row,
                    col,
                    m,
                    n,
                });
            }
            // In range of n, m, hence of Index.
            rows.push(row as Index);
            cols.push(col as Index);
        }
        Ok(Self {
            n: ni,
            m: mi,
            x_l,
            x_u,
            g_l,
            g_u,
            x0,
            rows,
            cols,
        })
    }
}

/// Owns an `IpoptProblem`, freed on drop.
struct Problem(ffi::IpoptProblem);

impl Drop for Problem {
    fn drop(&mut self) {
        // SAFETY: created by CreateIpoptProblem, freed once.
        unsafe { ffi::FreeIpoptProblem(self.0) }
    }
}

impl IpoptSolver {
    /// Solves `nlp` from its initial point.
    ///
    /// Blocks while another solve in this process runs (do not call it from
    /// inside a callback of another solve: that deadlocks).
    pub fn solve<P: Nlp + ?Sized>(&self, nlp: &mut P) -> Result<SolveResult, SolverError> {
        self.run(nlp, None, &[])
    }

    /// Like [`IpoptSolver::solve`], calling `progress` once per iteration;
    /// returning `false` stops Ipopt with [`IpoptStatus::UserRequestedStop`].
    pub fn solve_with_progress<P, F>(
        &self,
        nlp: &mut P,
        mut progress: F,
    ) -> Result<SolveResult, SolverError>
    where
        P: Nlp + ?Sized,
        F: FnMut(&Progress) -> bool,
    {
        self.run(nlp, Some(&mut progress), &[])
    }

    /// Runs a solve with this solver's options, then `extra` ones (which win).
    pub(super) fn run<'a, P: Nlp + ?Sized>(
        &self,
        nlp: &'a mut P,
        progress: Option<&'a mut dyn FnMut(&Progress) -> bool>,
        extra: &[(String, OptionValue)],
    ) -> Result<SolveResult, SolverError> {
        let mut d = Data::new(nlp)?;
        let nele = d.rows.len() as Index;
        let _guard = SOLVE_LOCK.lock().unwrap_or_else(|e| e.into_inner());
        // SAFETY: arrays have the declared lengths; Ipopt copies the bounds.
        let raw = unsafe {
            ffi::CreateIpoptProblem(
                d.n,
                d.x_l.as_mut_ptr(),
                d.x_u.as_mut_ptr(),
                d.m,
                d.g_l.as_mut_ptr(),
                d.g_u.as_mut_ptr(),
                nele,
                0,
                0, // C-style (0-based) indices
                Some(callbacks::eval_f::<P>),
                Some(callbacks::eval_g::<P>),
                Some(callbacks::eval_grad_f::<P>),
                Some(callbacks::eval_jac_g::<P>),
                Some(callbacks::eval_h),
            )
        };
        if raw.is_null() {
            return Err(SolverError::CreateFailed);
        }
        let problem = Problem(raw);
        // SAFETY: `problem` is live until dropped at the end of this function.
        unsafe {
            options::apply(problem.0, &self.options)?;
            options::apply(problem.0, extra)?;
            ffi::SetIntermediateCallback(problem.0, Some(callbacks::intermediate::<P>));
        }
        let (n, m) = (d.x0.len(), d.g_l.len());
        let mut ctx = Ctx {
            nlp,
            progress,
            n,
            m,
            rows: std::mem::take(&mut d.rows),
            cols: std::mem::take(&mut d.cols),
            start: Instant::now(),
            iterations: 0,
            error: None,
        };
        let mut x = d.x0;
        let (mut g, mut mult_g) = (vec![0.0; m], vec![0.0; m]);
        let (mut mult_x_l, mut mult_x_u) = (vec![0.0; n], vec![0.0; n]);
        let mut objective = f64::NAN;
        // SAFETY: output arrays have lengths n / m; `ctx` outlives the call
        // and is only accessed through the user-data pointer meanwhile.
        let code = unsafe {
            ffi::IpoptSolve(
                problem.0,
                x.as_mut_ptr(),
                g.as_mut_ptr(),
                &mut objective,
                mult_g.as_mut_ptr(),
                mult_x_l.as_mut_ptr(),
                mult_x_u.as_mut_ptr(),
                ptr::from_mut(&mut ctx).cast(),
            )
        };
        drop(problem);
        Ok(SolveResult {
            status: IpoptStatus::from_code(code),
            x,
            objective,
            g,
            mult_g,
            mult_x_l,
            mult_x_u,
            iterations: ctx.iterations,
            elapsed: ctx.start.elapsed(),
            callback_error: ctx.error,
        })
    }
}
