//! The working-set solve (`Options::working_set`): an exchange method for the
//! semi-infinite program. Most enclosure rows (every Bernstein coefficient of every torque,
//! friction facet and bound, each side) never bind; Ipopt is given only the rows that can,
//! and the others are checked exactly (the same enclosure rows, at the returned point) after
//! every solve.
//!
//! - The first working set holds every row that is not an enclosure row (contact, discrete,
//!   control-point limits), every equality, and the enclosure rows whose value at the start
//!   point is within [`INITIAL_MARGIN`] of their bound, relative to the row's scale
//!   ([`row_scale`]).
//! - A refined solve ([`crate::solve::refine`]) sends every row: it starts at a converged motion and
//!   is a short Newton-like descent, which the exchange's restarts would break up. Measured
//!   on `kick_hand` (refined rounds after the same working-set first solve): every row,
//!   76 + 42 iterations, 124-131 s (two runs); the coarse solve's final set carried to the
//!   halves (plus the rows within the margin), 205 + 132 iterations in 6 and 7 rounds,
//!   157-163 s (two runs; the rows that joined were contact band rows of the hand and feet,
//!   0.5 to 1.5 bands from their bounds at the start); the rows within the margin alone, no
//!   convergence in 300; every row but the torque rows beyond the margin, 74 + 66
//!   iterations, 124 s (no gain). On `platform_walk` the carried set did not converge in 300
//!   either.
//! - After a solve, every left-out row is evaluated at the returned point. None violated: the
//!   point satisfies every row of the full problem, and since the left-out rows are inactive
//!   it is a KKT point of the full problem as well (their multipliers are zero); the solve
//!   ends. Otherwise the violated rows and those within [`ADD_MARGIN`] join, and Ipopt
//!   re-solves from the returned point and multipliers.
//! - At most `Options::working_set_rounds` rounds (default
//!   [`WORKING_SET_ROUNDS`](crate::problem::WORKING_SET_ROUNDS)); if left-out rows are still
//!   violated after them, one last round sends every row (the plain solve, warm-started),
//!   so the guarantee never depends on the exchange converging ([`Fallback::Warm`]).
//! - A round need not run to its end: when the rows Ipopt sees hold within
//!   [`PRIMAL_SETTLED`] but a left-out row is violated at an iterate (checked at every
//!   constraint evaluation, at no cost: the rows are evaluated together), the round stops
//!   there, and the next starts warm at that barrier parameter, so a solve stopped by its
//!   iteration budget does not end with left-out rows violated that an earlier exchange
//!   would have caught. Only after [`MIN_ROUND_ITERATIONS`] and once the barrier parameter
//!   has fallen in the round, i.e. at the end of a barrier problem: a restart resets
//!   Ipopt's filter and line search, and stopping every few iterations (measured on `kick`:
//!   nine rounds of 10 iterations) keeps it from converging.
//! - A round whose own rows have not settled after `Options::working_set_patience`
//!   iterations (default [`WORKING_SET_PATIENCE`](crate::problem::WORKING_SET_PATIENCE))
//!   while left-out rows are violated at its iterates is cut all the same, and the next
//!   resumes at its barrier parameter: rows it crosses may be what keeps it from settling
//!   (measured: `kick` converges after one such round). The [`STALLED_ROUNDS`]th such round,
//!   or a round in which Ipopt fails otherwise than by the iteration budget, gives the
//!   exchange up: the plain solve then runs from the start, every row, with the whole
//!   iteration budget again ([`Fallback::Cold`]), so the result is the one the working set
//!   off gives. Measured: on the stepping motions the exchange goes astray there (the rounds
//!   after the first cut, warm at a barrier parameter of 1.8e-6, crawl on inertia-corrected
//!   steps, and `platform_walk` and its F_z band variant end at their iteration budgets
//!   where the plain solve converges; docs/measurements.md, "Working set of rows").
//!
//! The iteration limit is a budget over the exchange's rounds, and again for a cold
//! fallback.

pub use crate::check::working_set::{Fallback, Joined, Round, TightestRow, WorkingSetReport};
use crate::constraints::{Family, KnotRow, RowInfo};
use crate::nlp::{describe, MotionNlp};
use crate::problem::{ContactRows, ProblemError};
use crate::solver::{EvalError, IpoptSolver, IpoptStatus, KktStats, Nlp, Progress, SolveResult};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// An enclosure row whose start-point slack is below this fraction of its scale joins the
/// first working set.
pub const INITIAL_MARGIN: f64 = 0.2;
/// After a round with violated left-out rows, every left-out row whose slack is below this
/// fraction of its scale joins (not only the violated ones), to spare rounds.
pub const ADD_MARGIN: f64 = 0.1;
/// Iterations a round runs before it may stop early for violated left-out rows.
pub const MIN_ROUND_ITERATIONS: usize = 10;
/// Rounds cut by `Options::working_set_patience` after which the exchange is given up for
/// the plain solve from the start.
pub const STALLED_ROUNDS: usize = 2;
/// Primal infeasibility of the working rows below which a round may stop early: before, the
/// iterates are in transit and a left-out row they cross says little about the solution.
pub const PRIMAL_SETTLED: f64 = 1e-2;

/// Ipopt's warm-start pushes of the point and the slacks off their bounds, 1e-6 each (its
/// defaults, 1e-3, would move a warm start back towards the centre); the multipliers' push
/// is each caller's choice.
pub const WARM_START_PUSHES: [(&str, f64); 4] = [
    ("warm_start_bound_push", 1e-6),
    ("warm_start_bound_frac", 1e-6),
    ("warm_start_slack_bound_push", 1e-6),
    ("warm_start_slack_bound_frac", 1e-6),
];

/// Options set on the warm-started rounds, with [`WARM_START_PUSHES`], unless the solver
/// already sets them: a small barrier parameter and small pushes keep Ipopt near the point
/// and multipliers it starts from (its default `mu_init 0.1` would move it back to the
/// centre).
const WARM_OPTIONS: [(&str, f64); 2] = [("mu_init", 1e-5), ("warm_start_mult_bound_push", 1e-6)];

/// Whether a row may be left out of the working set: an inequality enclosure row of a
/// continuous family (torque, friction, bound, custom, clearance) on an interval, or with
/// knot contact rows (`contact_rows`) an enclosure row of a contact's band (the knot
/// equalities stay).
pub fn can_leave_out(row: &RowInfo, contact_rows: ContactRows) -> bool {
    let inequality = row.interval.is_some() && row.lower < row.upper;
    inequality
        && match row.family {
            Family::Torque
            | Family::FrictionCone
            | Family::Bound
            | Family::Custom
            | Family::Clearance => row.subtract.is_none(),
            Family::ContactGeometry | Family::FloatingContact => {
                contact_rows.knots() && matches!(KnotRow::of(row.index), KnotRow::Band(_))
            }
            _ => false,
        }
}

/// The scale margins are relative to: the largest finite bound magnitude, at least 1
/// (friction rows are in units of a point's weight share, so 1 is their natural scale),
/// except for contact rows, whose scale is their band (1e-3 m would otherwise always look
/// tight).
pub fn row_scale(row: &RowInfo) -> f64 {
    let largest = [row.lower, row.upper]
        .iter()
        .filter(|b| b.is_finite())
        .fold(0.0f64, |m, b| m.max(b.abs()));
    match row.family {
        // A contact equality (0, 0) has no band to be relative to.
        Family::ContactGeometry | Family::FloatingContact if largest > 0.0 => largest,
        _ => largest.max(1.0),
    }
}

/// Room left to the nearer bound relative to [`row_scale`] (negative: violated; NaN
/// counts as violated, `-inf`).
pub fn relative_slack(row: &RowInfo, value: f64) -> f64 {
    if value.is_nan() {
        return f64::NEG_INFINITY;
    }
    (row.upper - value).min(value - row.lower) / row_scale(row)
}

/// The rows `add` by family, with how many of them are violated at `g`.
fn joined(rows: &[RowInfo], g: &[f64], add: &[usize]) -> Vec<Joined> {
    let mut by = std::collections::BTreeMap::<Family, Joined>::new();
    for &r in add {
        let j = by.entry(rows[r].family).or_insert(Joined {
            family: rows[r].family.name(),
            rows: 0,
            violated: 0,
        });
        j.rows += 1;
        j.violated += usize::from(relative_slack(&rows[r], g[r]) < 0.0);
    }
    by.into_values().collect()
}

/// The Ipopt-facing program: the rows `rows` of a [`MotionNlp`] (full-row indices, sorted),
/// from a given point and optional multipliers. Jacobian values are slices of the full
/// Jacobian; the Hessian is the full one with zero multipliers outside the set.
struct Subset<'a> {
    nlp: &'a mut MotionNlp,
    rows: &'a [usize],
    /// Start of each full row's entries in the full Jacobian (length `m + 1`).
    offsets: &'a [usize],
    bounds: Vec<(f64, f64)>,
    x0: Vec<f64>,
    warm: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
    full_g: Vec<f64>,
    full_jac: Vec<f64>,
    lambda: Vec<f64>,
    /// The left-out rows and every row's bounds, for `violated`.
    outside: &'a [usize],
    all_rows: &'a [RowInfo],
    /// Left-out rows violated at the last point whose rows were evaluated.
    violated: &'a AtomicUsize,
}

impl Nlp for Subset<'_> {
    fn n(&self) -> usize {
        self.nlp.n()
    }
    fn m(&self) -> usize {
        self.rows.len()
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.copy_from_slice(&self.nlp.t.start.lower);
        x_u.copy_from_slice(&self.nlp.t.start.upper);
        for (i, &(l, u)) in self.bounds.iter().enumerate() {
            g_l[i] = l;
            g_u[i] = u;
        }
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x0);
    }
    fn initial_multipliers(&self, g: &mut [f64], l: &mut [f64], u: &mut [f64]) -> bool {
        match &self.warm {
            Some((mg, ml, mu)) => {
                g.copy_from_slice(mg);
                l.copy_from_slice(ml);
                u.copy_from_slice(mu);
                true
            }
            None => false,
        }
    }
    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError> {
        self.nlp.objective(x, new_x)
    }
    fn gradient(&mut self, x: &[f64], new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        self.nlp.gradient(x, new_x, grad)
    }
    fn constraints(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        self.nlp.constraints(x, new_x, &mut self.full_g)?;
        for (v, &r) in g.iter_mut().zip(self.rows) {
            *v = self.full_g[r];
        }
        let violated = tight(self.all_rows, &self.full_g, self.outside, 0.0).len();
        self.violated.store(violated, Ordering::Relaxed);
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let full = self.nlp.jacobian_structure();
        let mut s = Vec::new();
        for (i, &r) in self.rows.iter().enumerate() {
            let entries = &full[self.offsets[r]..self.offsets[r + 1]];
            debug_assert!(entries.iter().all(|&(row, _)| row == r), "row {r}");
            s.extend(entries.iter().map(|&(_, c)| (i, c)));
        }
        s
    }
    fn jacobian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        vals: &mut [f64],
    ) -> Result<(), EvalError> {
        self.nlp.jacobian_values(x, new_x, &mut self.full_jac)?;
        let mut at = 0;
        for &r in self.rows {
            let src = &self.full_jac[self.offsets[r]..self.offsets[r + 1]];
            vals[at..at + src.len()].copy_from_slice(src);
            at += src.len();
        }
        Ok(())
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.nlp.hessian_structure()
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        obj_factor: f64,
        lambda: &[f64],
        vals: &mut [f64],
    ) -> Result<(), EvalError> {
        for (&l, &r) in lambda.iter().zip(self.rows) {
            self.lambda[r] = l;
        }
        self.nlp
            .hessian_values(x, new_x, obj_factor, &self.lambda, vals)
    }
}

/// The outcome of a working-set solve: the last round's result (multipliers over the full
/// rows, zero outside the set; `g` the full rows), summed iterations and times.
pub(crate) struct Outcome {
    pub result: SolveResult,
    pub iterations: usize,
    /// Summed Ipopt wall time of the rounds plus the checks between them (s).
    pub elapsed: f64,
    pub lock_wait: f64,
    pub report: WorkingSetReport,
}

/// The rows whose relative slack at `g` is below `margin` among `candidates`.
fn tight(rows: &[RowInfo], g: &[f64], candidates: &[usize], margin: f64) -> Vec<usize> {
    candidates
        .iter()
        .copied()
        .filter(|&r| relative_slack(&rows[r], g[r]) < margin)
        .collect()
}

/// Runs the exchange on `nlp` with `solver`; `progress` as in a plain solve.
// Why long: one loop carries the exchange's state (working rows, warm multipliers, round
// records, the fallback) from round to round; split, each helper would take most of it.
pub(crate) fn solve(
    nlp: &mut MotionNlp,
    solver: &IpoptSolver,
    progress: &mut (dyn FnMut(&Progress) -> bool + Send),
) -> Result<Outcome, ProblemError> {
    let started = Instant::now();
    let rows = nlp.t.plan.rows();
    let contact_rows = nlp.t.resolved.options.contact_rows;
    let max_rounds = nlp.t.resolved.options.working_set_rounds;
    let m = rows.len();
    let offsets = nlp.t.plan.row_offsets();
    let full_nnz = offsets[m];
    let x_start = nlp.t.start.x.clone();
    let g0 = nlp
        .values(&x_start)
        .map_err(|e| ProblemError::Invalid(format!("at the initial guess: {}", e.0)))?;
    let (mut working, mut outside): (Vec<usize>, Vec<usize>) = (0..m).partition(|&r| {
        nlp.every_row
            || !can_leave_out(&rows[r], contact_rows)
            || relative_slack(&rows[r], g0[r]) < INITIAL_MARGIN
    });
    let budget = solver
        .options()
        .iter()
        .find(|(n, _)| n == "max_iter")
        .and_then(|(_, v)| match v {
            crate::solver::OptionValue::Int(i) => usize::try_from(*i).ok(),
            _ => None,
        })
        .unwrap_or(3000);
    let warm_solver = solver
        .clone()
        .with_defaults(&WARM_OPTIONS)
        .with_defaults(&WARM_START_PUSHES);
    let mut x = x_start.clone();
    // Multipliers over the full rows (zero outside the set), bound multipliers.
    // The caller's starting multipliers (a refined solve's) seed the first round.
    let mut warm: Option<(Vec<f64>, Vec<f64>, Vec<f64>)> = nlp
        .warm
        .take()
        .filter(|d| d.fits(m, nlp.n()))
        .map(|d| (d.g, d.x_l, d.x_u));
    // A cold fallback starts where the exchange did.
    let caller_warm = warm.clone();
    let patience = nlp.t.resolved.options.working_set_patience;
    let mut rounds = Vec::new();
    let mut iterations = 0;
    let mut lock_wait = Duration::ZERO;
    let mut kkt: Option<KktStats> = None;
    let mut fallback = Fallback::None;
    let mut stalls = 0;
    let n = nlp.n();
    let violated_now = AtomicUsize::new(0);
    let mut resume_mu: Option<f64> = None;
    let user_mu = solver.options().iter().any(|(n, _)| n == "mu_init");
    loop {
        let mut sub = Subset {
            rows: &working,
            offsets: &offsets,
            bounds: working
                .iter()
                .map(|&r| (rows[r].lower, rows[r].upper))
                .collect(),
            x0: x.clone(),
            warm: warm.as_ref().map(|(g, l, u)| {
                (
                    working.iter().map(|&r| g[r]).collect(),
                    l.clone(),
                    u.clone(),
                )
            }),
            full_g: vec![0.0; m],
            full_jac: vec![0.0; full_nnz],
            lambda: vec![0.0; m],
            outside: &outside,
            all_rows: &rows,
            violated: &violated_now,
            nlp: &mut *nlp,
        };
        // The cold fallback is the plain solve: the caller's solver, a budget of its own.
        let cold = fallback == Fallback::Cold;
        let remaining = if cold {
            budget
        } else {
            budget.saturating_sub(iterations)
        };
        let mut s = if warm.is_some() && !cold {
            warm_solver.clone()
        } else {
            solver.clone()
        };
        if let Some(mu) = resume_mu.filter(|_| !user_mu) {
            s = s.option_num("mu_init", mu);
        }
        let s = s.max_iter(i32::try_from(remaining.max(1)).unwrap_or(i32::MAX));
        // Stops the round early (see the module's header) unless this is the last one, and
        // cuts a round that stalls.
        let mut early: Option<f64> = None;
        let mut stalled = false;
        let mut round_mu: Option<f64> = None;
        let exchanging = fallback == Fallback::None;
        let may_stop = exchanging && rounds.len() + 1 < max_rounds;
        let result = s
            .solve_with_progress(&mut sub, |p: &Progress| {
                if !progress(p) {
                    return false;
                }
                let mu0 = *round_mu.get_or_insert(p.mu);
                let settled = p.iteration >= MIN_ROUND_ITERATIONS
                    && !p.restoration
                    && p.inf_pr <= PRIMAL_SETTLED
                    && p.mu < mu0;
                if violated_now.load(Ordering::Relaxed) == 0 {
                    return true;
                }
                if may_stop && settled {
                    early = Some(p.mu);
                    return false;
                }
                // A round whose own rows do not settle is cut after a while all the same:
                // rows it crosses may be what keeps it from settling.
                if exchanging && p.iteration >= patience && !p.restoration {
                    stalled = true;
                    early = Some(p.mu);
                    return false;
                }
                true
            })
            .map_err(|e| ProblemError::Solver(e.to_string()))?;
        let sent_nnz: usize = working.iter().map(|&r| offsets[r + 1] - offsets[r]).sum();
        drop(sub);
        iterations += result.iterations;
        lock_wait += result.lock_wait;
        kkt = KktStats::merge(kkt, result.kkt);
        x.clone_from(&result.x);
        let g = match nlp.values(&x) {
            Ok(g) => g,
            // The point cannot be evaluated (Ipopt stopped on an invalid number): nothing
            // can be checked, the caller reports the failure.
            Err(_) => vec![f64::NAN; m],
        };
        let violated = tight(&rows, &g, &outside, 0.0);
        let mut round = Round {
            rows: working.len(),
            jacobian_nonzeros: sent_nnz,
            iterations: result.iterations,
            status: format!("{:?}", result.status),
            seconds: result.elapsed.as_secs_f64(),
            violated: violated.len(),
            added: 0,
            stopped_early: early.is_some(),
            joined: Vec::new(),
        };
        let mut mult_g = vec![0.0; m];
        for (&r, &l) in working.iter().zip(&result.mult_g) {
            mult_g[r] = l;
        }
        stalls += usize::from(stalled);
        // A round stopped early goes on with a next one even if the check at the returned
        // iterate finds nothing (the trigger saw the last evaluated point, usually the same).
        let aborted = result.interrupted || result.timed_out || result.callback_error.is_some();
        let ended = !exchanging
            || iterations >= budget
            || (early.is_none() && (violated.is_empty() || !result.status.is_success()));
        let converged = early.is_none() && result.status.is_success() && violated.is_empty();
        // The iteration budget is the caller's: spent, the solve ends as it stands.
        let spent = iterations >= budget || result.status == IpoptStatus::MaximumIterationsExceeded;
        // An exchange that stalls again, or fails otherwise, gives way to the plain solve.
        let give_up = !aborted
            && fallback != Fallback::Cold
            && (stalls >= STALLED_ROUNDS || (ended && !converged && !spent));
        if aborted || (ended && !give_up) {
            rounds.push(round);
            let result = SolveResult { kkt, ..result };
            return Ok(finish(
                nlp,
                &rows,
                &working,
                &outside,
                result,
                mult_g,
                g,
                (iterations, started, lock_wait),
                (rounds, fallback, full_nnz),
            ));
        }
        let add = if give_up {
            fallback = Fallback::Cold;
            std::mem::take(&mut outside)
        } else if rounds.len() + 1 >= max_rounds {
            fallback = Fallback::Warm;
            std::mem::take(&mut outside)
        } else {
            tight(&rows, &g, &outside, ADD_MARGIN)
        };
        round.added = add.len();
        round.joined = joined(&rows, &g, &add);
        rounds.push(round);
        outside.retain(|r| add.binary_search(r).is_err());
        working.extend(add);
        working.sort_unstable();
        debug_assert_eq!(working.len() + outside.len(), m);
        if give_up {
            x.clone_from(&x_start);
            warm.clone_from(&caller_warm);
            resume_mu = None;
            continue;
        }
        warm = Some((mult_g, result.mult_x_l, result.mult_x_u));
        // A round stopped early resumes at its barrier parameter, a finished one near zero.
        resume_mu = early;
        debug_assert_eq!(warm.as_ref().map(|w| w.1.len()), Some(n));
    }
}

/// Assembles the outcome of the last round: the check of every left-out row at its point.
#[allow(clippy::too_many_arguments)]
fn finish(
    nlp: &MotionNlp,
    rows: &[RowInfo],
    working: &[usize],
    outside: &[usize],
    mut result: SolveResult,
    mult_g: Vec<f64>,
    g: Vec<f64>,
    (iterations, started, lock_wait): (usize, Instant, Duration),
    (rounds, fallback, full_nnz): (Vec<Round>, Fallback, usize),
) -> Outcome {
    let tightest = outside
        .iter()
        .map(|&r| (relative_slack(&rows[r], g[r]), r))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(rel, r)| TightestRow {
            what: describe(&nlp.t, &rows[r]),
            relative_slack: rel,
            slack: rel * row_scale(&rows[r]),
        });
    let report = WorkingSetReport {
        full_rows: rows.len(),
        full_jacobian_nonzeros: full_nnz,
        working_rows: working.len(),
        checked_outside: outside.len(),
        violated_outside: tight(rows, &g, outside, 0.0).len(),
        tightest_outside: tightest,
        rounds,
        fallback,
    };
    result.mult_g = mult_g;
    result.g = g;
    let elapsed = (started.elapsed() - lock_wait).as_secs_f64();
    Outcome {
        result,
        iterations,
        elapsed,
        lock_wait: lock_wait.as_secs_f64(),
        report,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(family: Family, interval: Option<usize>, lower: f64, upper: f64) -> RowInfo {
        RowInfo {
            family,
            phase: 0,
            interval,
            item: 0,
            index: 0,
            lower,
            upper,
            subtract: None,
        }
    }

    #[test]
    fn only_inequality_enclosure_rows_may_be_left_out() {
        let inf = f64::INFINITY;
        let leave = |r: &RowInfo| can_leave_out(r, ContactRows::Coefficients);
        assert!(leave(&row(Family::Torque, Some(0), -inf, 50.0)));
        assert!(leave(&row(Family::Clearance, Some(2), 0.03, inf)));
        assert!(leave(&row(Family::FrictionCone, Some(3), -inf, 0.0)));
        assert!(leave(&row(Family::Bound, Some(1), 0.5, 0.7)));
        // Control-point limits, contact rows, discrete rows and equalities stay.
        assert!(!leave(&row(Family::PositionLimit, None, -1.0, 1.0)));
        assert!(!leave(&row(Family::ContactGeometry, Some(0), -1e-4, 1e-4)));
        assert!(!leave(&row(Family::Discrete, Some(0), 0.0, 1.0)));
        assert!(!leave(&row(Family::Bound, Some(0), 0.6, 0.6)));
        let mut floating = row(Family::Bound, Some(0), 0.0, 1.0);
        floating.subtract = Some(7);
        assert!(!leave(&floating));
    }

    #[test]
    fn knot_bands_may_be_left_out_but_not_the_knot_equalities() {
        let knots = ContactRows::KNOTS;
        let mut band = row(Family::FloatingContact, Some(2), -1e-3, 1e-3);
        band.index = KnotRow::Band(3).index();
        band.subtract = Some(5);
        assert!(can_leave_out(&band, knots));
        // The same index is a Taylor coefficient with coefficient rows: it stays.
        band.family = Family::ContactGeometry;
        assert!(!can_leave_out(&band, ContactRows::Coefficients));
        let mut start = row(Family::ContactGeometry, Some(2), 0.0, 0.0);
        start.index = KnotRow::StartPose.index();
        assert!(!can_leave_out(&start, knots));
        // A band row is relative to its band: 0.4 mm of room in a 1 mm band is 0.4.
        assert_eq!(row_scale(&band), 1e-3);
        assert!((relative_slack(&band, 0.6e-3) - 0.4).abs() < 1e-12);
        assert_eq!(row_scale(&start), 1.0);
    }

    #[test]
    fn slack_is_relative_to_the_larger_bound_and_nan_is_violated() {
        let inf = f64::INFINITY;
        let torque = row(Family::Torque, Some(0), -inf, 150.0);
        assert_eq!(row_scale(&torque), 150.0);
        assert!((relative_slack(&torque, 120.0) - 0.2).abs() < 1e-12);
        assert!(relative_slack(&torque, 151.5) < 0.0);
        // A friction facet (bound 0) is relative to 1, a point's weight share.
        let facet = row(Family::FrictionCone, Some(0), -inf, 0.0);
        assert_eq!(relative_slack(&facet, -0.25), 0.25);
        let band = row(Family::Bound, Some(0), 0.5, 0.7);
        assert!((relative_slack(&band, 0.55) - 0.05).abs() < 1e-12);
        assert_eq!(relative_slack(&torque, f64::NAN), f64::NEG_INFINITY);
    }
}
