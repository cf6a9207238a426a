//! Solving a motion problem: transcription, Ipopt, then the check of the result
//! ([`crate::check`]). Every solve returns Ipopt's status and the verifier's report; a failed
//! solve also names the worst violated constraints at the last iterate. The ways to solve sit
//! here together: the plain solve (this file), the working set ([`working_set`]), and the
//! refinement rounds (`refinement.rs`) on refined problems ([`refine`]).

pub mod refine;
mod refinement;
pub mod working_set;

use crate::check::{verify_trajectory, VerifierReport};
use crate::constraints::RowInfo;
pub use crate::nlp::describe;
use crate::nlp::{CallbackTime, Duals, MotionNlp, Transcription};
use crate::problem::{Problem, ProblemError, COMPONENT_NAMES};
use crate::separating_planes::{plane_values, PlaneValue};
use crate::solve::refine::Refinement;
use crate::solver::{IpoptSolver, IpoptStatus, Progress};
use crate::trajectory::Trajectory;
use serde::Serialize;

/// How to solve.
#[derive(Clone, Debug)]
pub struct SolveSettings {
    /// The Ipopt backend with its options.
    pub solver: IpoptSolver,
    /// Print one progress line per iteration (iteration, objective, infeasibility, elapsed).
    pub progress: bool,
}

impl Default for SolveSettings {
    fn default() -> Self {
        SolveSettings {
            solver: default_solver(),
            progress: false,
        }
    }
}

/// Factor on the objective's scaling (Ipopt's `obj_scaling_factor`), on top of the
/// gradient rule that scales it, like every row, to a largest gradient of 3 at the start.
///
/// The start's gradient measures the start, not the problem: the Talos walk's static
/// keyframes cross 0.35 m in its 0.3 s double support, with knee and ankle torques up to
/// 1458 N m, so its objective's largest gradient is 4.2e5 at the start against 1.2e4 at the
/// optimum, and the rule scaled the objective to 4e-4 at the optimum (0.07-0.4 on the other
/// examples). Ipopt then lowered the barrier parameter to 1e-10 to reach it, 65 iterations
/// of short steps. Measured on the nine examples (iterations of the first solve, each
/// verified and proved; docs/benchmarks.md, stop 42), factors 10 to 1000: 100 took 895
/// iterations in all against 1338 without, and fewer or within 3 on every example; 33
/// (Ipopt's own target of 100 for the objective) and 300 were worse on `table_lean` and
/// `kick`, 1000 took twice the iterations on `table_lean`.
pub const OBJECTIVE_SCALING: f64 = 100.0;

/// Ipopt quiet, `tol 1e-4`, `constr_viol_tol 1e-6`, at most 500 iterations. A success status
/// is Ipopt's own optimality test (its acceptable-level heuristic keeps its defaults, which
/// are tighter than `tol`). The Hessian follows `Options::hessian` (exact by default).
///
/// Two start-up settings, measured on `table_lean` from its standing start (docs/measurements.md, "Solver
/// defaults, measured"): rows are scaled so that their largest gradient entry is at most 3
/// (`nlp_scaling_max_gradient`; Ipopt's default 100 leaves torque rows, whose gradients
/// reach 1e3, much steeper than contact rows; 1 made the UR5's Extrema solve fail), and the constraint multipliers start at zero
/// (`constr_mult_init_max 0`) rather than at a least-squares estimate, which at an infeasible
/// start is large and makes the first Hessians of the Lagrangian strongly indefinite. A first
/// solve scales the objective [`OBJECTIVE_SCALING`] times more than that rule gives
/// ([`solve_transcription`]).
///
/// MUMPS's pivot tolerance is 1e-8 (`mumps_pivtol`; Ipopt's default 1e-6): rows held at a
/// value (the knot contact rows) give the KKT matrix near-zero diagonal entries whose pivots
/// MUMPS otherwise delays, factorising ever larger fronts with unblocked kernels (`perf`).
/// Measured alone, same iterations and optimum: `table_lean` 43.2 -> 29.6 s, `sit` 163.2 ->
/// 80.2 s (docs/measurements.md). Ipopt raises the tolerance itself, up to `mumps_pivtolmax`, when a
/// solve comes out inaccurate. MUMPS's row permutation and scaling keep Ipopt's default
/// (`mumps_permuting_scaling 7`): turning them off (0) cut Ipopt's own time on `table_lean`,
/// `sit` and `kick` by 1.7-2.9x, but an iteration of `kick_hand`'s first refined solve took
/// 32 s, where the whole solve with the default averages 7 s (docs/measurements.md, "Solver defaults,
/// measured").
pub fn default_solver() -> IpoptSolver {
    IpoptSolver::new()
        .print_level(0)
        .option_str("sb", "yes")
        .tol(1e-4)
        .option_num("constr_viol_tol", 1e-6)
        .max_iter(500)
        .option_num("nlp_scaling_max_gradient", 3.0)
        .option_num("constr_mult_init_max", 0.0)
        .option_num("mumps_pivtol", 1e-8)
        .linear_solver(crate::solver::LinearSolver::best())
}

/// Ipopt options that keep a solve at the point it starts from (a converged motion, refined
/// or solved again under other rows): a small barrier parameter and pushes of 1e-6 off the
/// bounds, where Ipopt's defaults (`mu_init 0.1`, pushes of 1e-2) would move it back to the
/// centre. Meant for [`IpoptSolver::with_defaults`], so the caller's own settings win.
pub const STAY_AT_START: [(&str, f64); 5] = [
    ("mu_init", 1e-4),
    ("bound_push", 1e-6),
    ("bound_frac", 1e-6),
    ("slack_bound_push", 1e-6),
    ("slack_bound_frac", 1e-6),
];

/// `solver` with a stall-based acceptable stop (opt-in): a feasible point whose objective has
/// not moved by more than 1e-6 (relative) for 10 iterations ends the solve with
/// `SolvedToAcceptableLevel`, whatever its dual infeasibility. Limited-memory solves of the
/// humanoid examples stall that way far from Ipopt's optimality test; the status then says
/// "acceptable", not "optimal".
pub fn with_stall_stop(solver: IpoptSolver) -> IpoptSolver {
    solver
        .option_num("acceptable_tol", 1e10)
        .option_num("acceptable_dual_inf_tol", 1e10)
        .option_num("acceptable_constr_viol_tol", 1e-6)
        .option_num("acceptable_compl_inf_tol", 1e-3)
        .option_num("acceptable_obj_change_tol", 1e-6)
        .option_int("acceptable_iter", 10)
}

/// A constraint row and by how much it is violated.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Violation {
    /// Family, phase, interval, item.
    pub what: String,
    /// Amount beyond the bound (in the row's units).
    pub amount: f64,
}

/// A floating contact component as optimised.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FloatingValue {
    /// Contact name.
    pub contact: String,
    /// First and last phase of the stance.
    pub phases: (String, String),
    /// Component name (x, y, z, roll, pitch, yaw).
    pub component: String,
    /// Value.
    pub value: f64,
    /// Bounds.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

/// Where a solve's wall-clock time went (s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SolveTiming {
    /// Whole solve (Ipopt's run, callbacks included; not the verifier).
    pub total: f64,
    /// Inside the callbacks, by kind.
    pub callbacks: CallbackTime,
    /// Ipopt itself: `total` minus the callbacks (KKT factorisations, line search, L-BFGS).
    pub ipopt: f64,
    /// Waiting for another solve of the process to release Ipopt (not in `total`).
    pub lock_wait: f64,
    /// Ipopt's KKT factorisations and solves (with the condensed linear solver; zero with
    /// MUMPS, whose calls are not seen).
    pub kkt: KktTime,
}

/// What the condensed linear solver did within Ipopt's time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct KktTime {
    /// KKT factorisations (one per iteration plus one per inertia correction).
    pub factorisations: u64,
    /// Ipopt's unperturbed tries answered singular, as the matrix before was, without a
    /// factorisation (not among `factorisations`).
    pub answered: u64,
    /// Their time (s).
    pub factor_time: f64,
    /// Of it, condensing the slacks and inequality rows away (s).
    pub condense_time: f64,
    /// Of it, the envelope factorisation of what is left (s).
    pub ldlt_time: f64,
    /// Solves with a factorisation (right-hand sides and refinement steps).
    pub solves: u64,
    /// Their time (s).
    pub solve_time: f64,
    /// Order of the largest condensed matrix (variables and equality rows).
    pub condensed_order: u64,
    /// Entries of its envelope (what the `L D Lᵀ` works on).
    pub envelope: u64,
}

impl KktTime {
    fn of(s: Option<crate::solver::KktStats>) -> KktTime {
        s.map_or(KktTime::default(), |s| KktTime {
            factorisations: s.factorisations,
            answered: s.answered,
            factor_time: s.factor_time,
            condense_time: s.condense_time,
            ldlt_time: s.ldlt_time,
            solves: s.solves,
            solve_time: s.solve_time,
            condensed_order: s.condensed_order,
            envelope: s.envelope,
        })
    }

    fn add(&mut self, o: &KktTime) {
        self.factorisations += o.factorisations;
        self.answered += o.answered;
        self.factor_time += o.factor_time;
        self.condense_time += o.condense_time;
        self.ldlt_time += o.ldlt_time;
        self.solves += o.solves;
        self.solve_time += o.solve_time;
        self.condensed_order = self.condensed_order.max(o.condensed_order);
        self.envelope = self.envelope.max(o.envelope);
    }
}

impl SolveTiming {
    /// Shares of `total` as (interval jets, Jacobian assembly, Hessian, Ipopt), in percent.
    pub fn shares(&self) -> (f64, f64, f64, f64) {
        let pct = |v: f64| {
            if self.total > 0.0 {
                100.0 * v / self.total
            } else {
                0.0
            }
        };
        (
            pct(self.callbacks.intervals),
            pct(self.callbacks.assembly),
            pct(self.callbacks.hessian),
            pct(self.ipopt),
        )
    }

    /// Adds another solve's times (refinement rounds report totals).
    pub fn add(&mut self, o: &SolveTiming) {
        self.total += o.total;
        self.ipopt += o.ipopt;
        self.lock_wait += o.lock_wait;
        self.callbacks.add(&o.callbacks);
        self.kkt.add(&o.kkt);
    }
}

/// Everything a solve produces: status, motion, verifier report, timings, and the result
/// table through `Display` (the crate's front page has a runnable example).
#[derive(Clone, Debug)]
pub struct Solution {
    /// The problem as transcribed.
    pub transcription: Transcription,
    /// Ipopt's return status.
    pub status: IpoptStatus,
    /// Whether a [`CancelToken`](crate::solver::CancelToken) (Ctrl-C) stopped the solve:
    /// the status is then `UserRequestedStop` and the motion is the last iterate, verified;
    /// when it stopped a refinement round, the motion is the best one seen (the round's
    /// [`Refinement::improved`] says which).
    pub interrupted: bool,
    /// Whether a wall-time bound ([`IpoptSolver::time_limit`](crate::solver::IpoptSolver))
    /// stopped the solve: the status is then `UserRequestedStop` and the motion is the last
    /// iterate, verified.
    pub timed_out: bool,
    /// Iterations.
    pub iterations: usize,
    /// Wall-clock solve time (s), Ipopt's run with its callbacks (no lock wait, no verifier).
    pub solve_time: f64,
    /// Where that time went.
    pub timing: SolveTiming,
    /// Objective at the solution.
    pub objective: f64,
    /// Decision vector (usable as a warm start).
    pub x: Vec<f64>,
    /// Ipopt's multipliers at `x` (with the working set, zero for rows outside it).
    pub duals: Duals,
    /// The motion.
    pub trajectory: Trajectory,
    /// Floating contact components.
    pub floating: Vec<FloatingValue>,
    /// The separating planes of clearance against boxes, per interval.
    pub planes: Vec<PlaneValue>,
    /// Refinement rounds after the first solve (empty when none was needed or allowed);
    /// `iterations`, `solve_time` and `timing` are totals over every solve.
    pub refinements: Vec<Refinement>,
    /// The dense verifier's report.
    pub report: VerifierReport,
    /// The worst violated rows at the returned point (empty when all hold).
    pub worst_rows: Vec<Violation>,
    /// Error raised inside a solver callback, if any.
    pub callback_error: Option<String>,
}

impl Solution {
    /// Whether Ipopt reports success (optimal, acceptable or feasible point found).
    pub fn succeeded(&self) -> bool {
        self.status.is_success()
    }
}

/// The `count` most violated rows of `g` (amount > `tol`), worst first; rows whose value is
/// NaN or infinite come first, with an infinite amount.
pub fn worst_rows(t: &Transcription, g: &[f64], count: usize, tol: f64) -> Vec<Violation> {
    let mut v: Vec<(f64, RowInfo)> = t
        .plan
        .rows()
        .into_iter()
        .zip(g)
        // A non-finite row value (what ends a solve `InvalidNumberDetected`) ranks first.
        .map(|(row, &val)| {
            let amount = if val.is_finite() {
                (val - row.upper).max(row.lower - val)
            } else {
                f64::INFINITY
            };
            (amount, row)
        })
        .filter(|(a, _)| *a > tol)
        .collect();
    v.sort_by(|a, b| b.0.total_cmp(&a.0));
    v.into_iter()
        .take(count)
        .map(|(amount, row)| Violation {
            what: describe(t, &row),
            amount,
        })
        .collect()
}

/// Validates, transcribes and solves `problem`, then verifies the result; where the verifier
/// finds a Taylor-enclosed bound broken after Ipopt's success, refines those phases and
/// solves again from the same motion, up to `Options::refine` rounds ([`crate::solve::refine`];
/// Bernstein and Extrema enclosures, not the Grid baseline). The crate's front page has a
/// runnable example; [`crate::cli::run`] adds the result table and the results folder.
pub fn solve(problem: &Problem, settings: &SolveSettings) -> Result<Solution, ProblemError> {
    let t = Transcription::of(problem)?;
    let sol = solve_transcription(t, settings)?;
    refinement::refine_while_violated(problem, sol, settings)
}

/// Solves an existing transcription: a first solve, whose objective is scaled
/// [`OBJECTIVE_SCALING`] times more than Ipopt's gradient rule gives unless `settings` sets
/// `obj_scaling_factor`. Refined rounds start from a converged motion, where the rule measures
/// the problem rather than a start, and keep Ipopt's own scaling.
pub fn solve_transcription(
    t: Transcription,
    settings: &SolveSettings,
) -> Result<Solution, ProblemError> {
    let first = SolveSettings {
        solver: (settings.solver.clone())
            .with_defaults(&[("obj_scaling_factor", OBJECTIVE_SCALING)]),
        ..settings.clone()
    };
    solve_from(t, &first, None, false)
}

/// Solves `t`, Ipopt starting from the multipliers `duals` when given (lengths `m`, `n`);
/// with `every_row`, a working-set solve sends every row from its first round.
// Why long: a solve's steps in order (progress lines, Ipopt or the working set, the
// verifier, the report's parts), sharing the program and its timings.
pub(crate) fn solve_from(
    t: Transcription,
    settings: &SolveSettings,
    duals: Option<Duals>,
    every_row: bool,
) -> Result<Solution, ProblemError> {
    // The problem's own Ipopt options win over the settings' (`Options::solver`).
    let own = &t.resolved.options.solver;
    let settings = &SolveSettings {
        solver: own
            .iter()
            .fold(settings.solver.clone(), |s, (k, v)| s.option(k, v.clone())),
        ..settings.clone()
    };
    let mut nlp = MotionNlp::new(t);
    nlp.warm = duals;
    nlp.every_row = every_row;
    let print = settings.progress;
    let mut progress = |p: &Progress| {
        if print {
            println!(
                "iter {:4}  objective {:12.6e}  inf_pr {:9.2e}  inf_du {:9.2e}  mu {:8.1e}  {:7.2}s",
                p.iteration,
                p.objective,
                p.inf_pr,
                p.inf_du,
                p.mu,
                p.elapsed.as_secs_f64()
            );
        }
        true
    };
    let (mut result, iterations, solve_time, lock_wait, exchange) =
        if nlp.t.resolved.options.working_set == crate::problem::WorkingSet::On {
            let o = crate::solve::working_set::solve(&mut nlp, &settings.solver, &mut progress)?;
            (
                o.result,
                o.iterations,
                o.elapsed,
                o.lock_wait,
                Some(o.report),
            )
        } else {
            let r = settings
                .solver
                .solve_with_progress(&mut nlp, progress)
                .map_err(|e| ProblemError::Solver(e.to_string()))?;
            let (it, el, lw) = (r.iterations, r.elapsed.as_secs_f64(), r.lock_wait);
            (r, it, el, lw.as_secs_f64(), None)
        };
    let timing = SolveTiming {
        total: solve_time,
        callbacks: nlp.time,
        ipopt: (solve_time - nlp.time.total()).max(0.0),
        lock_wait,
        kkt: KktTime::of(result.kkt),
    };
    let t = nlp.t;
    let x = result.x.clone();
    let duals = Duals {
        g: std::mem::take(&mut result.mult_g),
        x_l: std::mem::take(&mut result.mult_x_l),
        x_u: std::mem::take(&mut result.mult_x_u),
    };
    let g = t
        .evaluate(&x, false)
        .map(|e| e.g)
        .unwrap_or_else(|_| result.g.clone());
    let tol = 1e-6;
    let worst = worst_rows(&t, &g, 10, tol);
    let r = &t.resolved;
    let mut floating = Vec::new();
    for (s, st) in r.stances.iter().enumerate() {
        let c = &r.contacts[st.contact];
        for (k, v) in t.layout.floating[s].iter().enumerate() {
            if let (Some(v), crate::problem::Component::Floating { lower, upper, .. }) =
                (v, c.target[k])
            {
                floating.push(FloatingValue {
                    contact: c.name.clone(),
                    phases: (
                        r.phases[st.first].name.clone(),
                        r.phases[st.last].name.clone(),
                    ),
                    component: COMPONENT_NAMES[k].into(),
                    value: x[*v],
                    lower,
                    upper,
                });
            }
        }
    }
    let planes = plane_values(&t, &x);
    let trajectory = Trajectory::from_x(&t, &x);
    let mut report = verify_trajectory(&t, &x, &trajectory, r.options.verifier_samples);
    report.working_set = exchange;
    Ok(Solution {
        status: result.status,
        interrupted: result.interrupted,
        timed_out: result.timed_out,
        iterations,
        solve_time,
        timing,
        objective: result.objective,
        trajectory,
        floating,
        planes,
        refinements: Vec::new(),
        report,
        worst_rows: worst,
        callback_error: result.callback_error,
        x,
        duals,
        transcription: t,
    })
}
