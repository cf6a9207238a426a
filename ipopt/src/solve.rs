//! Solving: validates an [`Nlp`], runs Ipopt on it, collects the result.

use std::ptr;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use super::callbacks::{self, Ctx};
use super::ffi::{self, Index};
use super::kkt::{self, KktStats, LinearSolver};
use super::nlp::Nlp;
use super::options::{self, IpoptSolver, OptionValue};
use super::progress::Progress;
use super::status::IpoptStatus;
use super::validate::Data;

use super::error::SolverError;

/// Ipopt with MUMPS is not thread-safe: one solve per process at a time.
static SOLVE_LOCK: Mutex<()> = Mutex::new(());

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
    /// Wall time of the solve (from when it held the solve lock).
    pub elapsed: Duration,
    /// Time spent waiting for another solve of this process to finish (not in `elapsed`).
    pub lock_wait: Duration,
    /// Whether the solver's [`CancelToken`](super::CancelToken) stopped the solve (status `UserRequestedStop`,
    /// `x` the last iterate).
    pub interrupted: bool,
    /// Whether the solver's [`IpoptSolver::time_limit`] stopped the solve (status
    /// `UserRequestedStop`, `x` the last iterate).
    pub timed_out: bool,
    /// What the condensed KKT solver did ([`LinearSolver::Condensed`] only).
    pub kkt: Option<KktStats>,
    /// First panic or [`EvalError`](super::EvalError) raised by a callback;
    /// Ipopt then typically ends with `InvalidNumberDetected` or
    /// `UserRequestedStop`.
    pub callback_error: Option<String>,
}

/// The per-iteration callback of [`IpoptSolver::solve_with_progress`].
pub(super) type Callback<'a> = dyn FnMut(&Progress) -> bool + Send + 'a;

/// Runs `f` on a worker of rayon's global pool, the caller waiting, unless it runs on one
/// already. The callbacks' parallel regions then start on the thread that reached them
/// instead of handing their work to two sleeping workers and waiting: over 15 solves side
/// by side, 22 % less time in the jets and 6 % less in all (docs/decisions.md, stop 46).
fn on_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
        f()
    } else {
        rayon::scope(|_| f())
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
    /// inside a callback of another solve, or from several tasks of one rayon
    /// parallel region: a worker that waits in a region may pick up a second
    /// solve, which then waits for the lock its own thread holds). Ipopt and the
    /// callbacks run on a worker of rayon's global pool, the calling thread
    /// waiting.
    pub fn solve<P: Nlp + Send + ?Sized>(&self, nlp: &mut P) -> Result<SolveResult, SolverError> {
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
        P: Nlp + Send + ?Sized,
        F: FnMut(&Progress) -> bool + Send,
    {
        self.run(nlp, Some(&mut progress), &[])
    }

    /// Runs a solve with this solver's options, then `extra` ones (which win), on a worker
    /// of rayon's global pool ([`on_pool`]).
    pub(super) fn run<'a, P: Nlp + Send + ?Sized>(
        &self,
        nlp: &'a mut P,
        progress: Option<&'a mut Callback<'a>>,
        extra: &[(String, OptionValue)],
    ) -> Result<SolveResult, SolverError> {
        let waiting = Instant::now();
        // Held by the calling thread, before the solve moves to the pool: a worker waiting
        // in a parallel region may run other queued jobs, and a second solve among them
        // would block on this lock on top of the first one's stack.
        let _guard = SOLVE_LOCK.lock().unwrap_or_else(|e| e.into_inner());
        let lock_wait = waiting.elapsed();
        on_pool(|| self.run_locked(nlp, progress, extra, lock_wait))
    }

    /// [`IpoptSolver::run`] once the solve lock is held.
    // Why long: one scope owns the Ipopt problem, its options and the callback context
    // from creation to free, which the SAFETY comments rely on.
    fn run_locked<'a, P: Nlp + ?Sized>(
        &self,
        nlp: &'a mut P,
        progress: Option<&'a mut Callback<'a>>,
        extra: &[(String, OptionValue)],
        lock_wait: Duration,
    ) -> Result<SolveResult, SolverError> {
        let mut d = Data::new(nlp)?;
        let nele = d.rows.len() as Index;
        let pattern = d.hessian.take();
        let exact = pattern.is_some();
        let (hess_rows, hess_cols) = pattern.unwrap_or_default();
        let nele_hess = hess_rows.len() as Index;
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
                nele_hess,
                0, // C-style (0-based) indices
                Some(callbacks::eval_f::<P>),
                Some(callbacks::eval_g::<P>),
                Some(callbacks::eval_grad_f::<P>),
                Some(callbacks::eval_jac_g::<P>),
                Some(callbacks::eval_h::<P>),
            )
        };
        if raw.is_null() {
            return Err(SolverError::CreateFailed);
        }
        let problem = Problem(raw);
        // SAFETY: `problem` is live until dropped at the end of this function.
        unsafe {
            // A program without second derivatives gets the limited-memory Hessian; one
            // with them, Ipopt's default (exact) unless the options say otherwise.
            if !exact {
                let lm = [(
                    "hessian_approximation".to_string(),
                    OptionValue::Str("limited-memory".to_string()),
                )];
                options::apply(problem.0, &lm)?;
            }
            if d.multipliers.is_some() {
                let warm = [(
                    "warm_start_init_point".to_string(),
                    OptionValue::Str("yes".to_string()),
                )];
                options::apply(problem.0, &warm)?;
            }
            if self.linear_solver == LinearSolver::Condensed {
                if let Some(select) = kkt::select() {
                    let o: Vec<_> = select
                        .iter()
                        .map(|(k, v)| (k.to_string(), OptionValue::Str(v.to_string())))
                        .collect();
                    options::apply(problem.0, &o)?;
                }
            }
            options::apply(problem.0, &self.options)?;
            options::apply(problem.0, extra)?;
            ffi::SetIntermediateCallback(problem.0, Some(callbacks::intermediate::<P>));
        }
        let (n, m) = (d.x0.len(), d.g_l.len());
        let mut ctx = Ctx {
            nlp,
            progress,
            cancel: self.cancel.clone(),
            interrupted: false,
            time_limit: self.time_limit,
            timed_out: false,
            n,
            m,
            rows: std::mem::take(&mut d.rows),
            cols: std::mem::take(&mut d.cols),
            hess_rows,
            hess_cols,
            start: Instant::now(),
            iterations: 0,
            error: None,
        };
        let mut x = d.x0;
        // With a warm start Ipopt reads its starting multipliers from the output arrays.
        let (mut mult_g, mut mult_x_l, mut mult_x_u) = d
            .multipliers
            .take()
            .unwrap_or_else(|| (vec![0.0; m], vec![0.0; n], vec![0.0; n]));
        let mut g = vec![0.0; m];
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
        let kkt_stats = kkt::finish();
        let kkt = (self.linear_solver == LinearSolver::Condensed
            && LinearSolver::condensed_available())
        .then_some(kkt_stats);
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
            lock_wait,
            interrupted: ctx.interrupted,
            timed_out: ctx.timed_out,
            kkt,
            callback_error: ctx.error,
        })
    }
}
