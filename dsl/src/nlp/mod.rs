//! The motion problem as a nonlinear program for the solver backend ([`crate::solver::Nlp`]).

mod dependent;
mod describe;
mod eval;
mod hessian;
pub mod interval;
pub mod intervals;
mod plan;
mod seeding;
mod sparsity;
mod start_projection;

pub use crate::constraints::knot_key;
pub use dependent::{dependent_knot_rows, DependentKnots, DEPENDENT};
pub use describe::describe;
pub use eval::{evaluate, evaluate_timed, interval_input, interval_rows, EvalTiming, Evaluation};
pub use hessian::HessianPlan;
pub use plan::{IntervalPlan, Plan};
pub use sparsity::RowPatterns;
pub use start_projection::StartProjection;

use crate::layout::Layout;
use crate::problem::{Hessian, InitialGuess, Problem, ProblemError, Resolved};
use crate::solver::{EvalError, Nlp};
use crate::start::Start;
use std::sync::Arc;

/// Every interval evaluates at the start point (an impossible stance, say, is reported at
/// transcription rather than at Ipopt's first call).
fn check_start(r: &Resolved, l: &Layout, plan: &Plan, s: &Start) -> Result<(), ProblemError> {
    let cv = crate::ctrl::evaluate(l, &plan.ctrl_deps, &plan.fixed_durations, &s.x);
    for ip in &plan.intervals {
        let (j, k) = (ip.phase, ip.span);
        let input = interval_input(l, &cv, j, k, &s.x);
        interval_rows(r, l, j, k, &plan.span_matrices[j][k], &input)
            .map_err(|e| ProblemError::Invalid(format!("at the initial guess: {}", e.0)))?;
    }
    Ok(())
}

/// Everything fixed about a transcribed problem.
#[derive(Clone, Debug)]
pub struct Transcription {
    /// The validated problem.
    pub resolved: Arc<Resolved>,
    /// Decision-vector layout.
    pub layout: Layout,
    /// Start point and variable bounds.
    pub start: Start,
    /// Program structure.
    pub plan: Plan,
    /// Pattern of the exact Hessian (`None` with a limited-memory Hessian).
    pub hessian: Option<HessianPlan>,
    /// How the start was moved onto the equality rows (`Options::project_start`; `None`
    /// when it was not moved).
    pub projection: Option<StartProjection>,
}

impl Transcription {
    /// Transcribes `problem`, choosing the interval count of every phase that leaves it out
    /// ([`intervals::with_intervals`]).
    pub fn of(problem: &Problem) -> Result<Self, ProblemError> {
        let mut r = intervals::with_intervals(problem)?.resolve()?;
        r.chosen_intervals = problem
            .phases
            .iter()
            .map(|p| p.intervals.is_none())
            .collect();
        Transcription::new(r)
    }

    /// Lays out and structures a resolved problem.
    pub fn new(mut resolved: Resolved) -> Result<Self, ProblemError> {
        let layout = Layout::new(&resolved);
        let mut start = layout.initial(&resolved)?;
        let mut plan = Plan::new(&resolved, &layout);
        check_start(&resolved, &layout, &plan, &start)?;
        if resolved.options.contact_rows.knots() && resolved.dependent_knots.is_empty() {
            // Derivatives that fail here fail Ipopt's first call too, which reports them.
            if let Ok(d) = dependent_knot_rows(&resolved, &layout, &plan, &start) {
                resolved.dependent_knots = d.left_out;
                plan = Plan::new(&resolved, &layout);
            }
        }
        // After the dependent rows are left out: the rest can all be held at once.
        let given = matches!(resolved.initial, InitialGuess::Warm(_));
        let projection = if resolved.options.project_start && given {
            start_projection::project_start(&resolved, &layout, &plan, &mut start)
        } else {
            None
        };
        let hessian = (resolved.options.hessian != Hessian::LimitedMemory)
            .then(|| HessianPlan::new(&resolved, &layout, &plan));
        Ok(Transcription {
            resolved: Arc::new(resolved),
            layout,
            start,
            plan,
            hessian,
            projection,
        })
    }

    /// Evaluates at `x`.
    pub fn evaluate(&self, x: &[f64], derivatives: bool) -> Result<Evaluation, EvalError> {
        evaluate(&self.resolved, &self.layout, &self.plan, x, derivatives)
            .map_err(|e| EvalError::new(e.0))
    }

    /// `sigma Hess f + sum_r lambda_r Hess g_r` at `x`, in the order of
    /// [`HessianPlan::structure`].
    ///
    /// # Errors
    /// Without an exact Hessian (`Options::hessian`), or if an evaluation fails.
    pub fn hessian(&self, x: &[f64], sigma: f64, lambda: &[f64]) -> Result<Vec<f64>, EvalError> {
        let h = self.hessian.as_ref().ok_or_else(|| {
            EvalError::new("the problem was transcribed with a limited-memory Hessian")
        })?;
        if x.len() != self.layout.n || lambda.len() != self.plan.m {
            return Err(EvalError::new(format!(
                "the Hessian takes {} variables and {} multipliers, got {} and {}",
                self.layout.n,
                self.plan.m,
                x.len(),
                lambda.len()
            )));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(EvalError::new(format!("x[{i}] = {} is not finite", x[i])));
        }
        h.values(&self.resolved, &self.layout, &self.plan, x, sigma, lambda)
            .map_err(|e| EvalError::new(e.0))
    }
}

/// Time spent in the program's callbacks over a solve, by kind (s).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct CallbackTime {
    /// Evaluations of values only.
    pub value_evaluations: usize,
    /// Evaluations with the gradient and the Jacobian.
    pub derivative_evaluations: usize,
    /// Evaluations of the Hessian of the Lagrangian.
    pub hessian_evaluations: usize,
    /// Jets of every interval (values and gradients).
    pub intervals: f64,
    /// Hessian of the Lagrangian (recording and sweeps of every interval, assembly).
    pub hessian: f64,
    /// Everything else inside the callbacks: chain rule to the decision vector, the scatter
    /// into Ipopt's sparse Jacobian, control-point (limit) rows, checks and copies.
    pub assembly: f64,
}

impl CallbackTime {
    /// Total time inside the callbacks.
    pub fn total(&self) -> f64 {
        self.intervals + self.assembly + self.hessian
    }

    /// Adds another solve's counts and times.
    pub fn add(&mut self, o: &CallbackTime) {
        self.value_evaluations += o.value_evaluations;
        self.derivative_evaluations += o.derivative_evaluations;
        self.hessian_evaluations += o.hessian_evaluations;
        self.intervals += o.intervals;
        self.hessian += o.hessian;
        self.assembly += o.assembly;
    }
}

/// Multipliers of a solve in Ipopt's sign convention: one per row (`g`, length `m`), one per
/// variable bound (`x_l`, `x_u`, length `n` each, `>= 0`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Duals {
    /// Row multipliers.
    pub g: Vec<f64>,
    /// Lower-bound multipliers.
    pub x_l: Vec<f64>,
    /// Upper-bound multipliers.
    pub x_u: Vec<f64>,
}

impl Duals {
    /// Whether these are multipliers of a program with `m` rows and `n` variables.
    pub fn fits(&self, m: usize, n: usize) -> bool {
        self.g.len() == m && self.x_l.len() == n && self.x_u.len() == n
    }
}

/// [`Nlp`] over a [`Transcription`], caching the last evaluation.
#[derive(Debug)]
pub struct MotionNlp {
    /// The transcription.
    pub t: Transcription,
    cache: Option<(Vec<f64>, Evaluation)>,
    /// Where the callbacks spent their time so far.
    pub time: CallbackTime,
    /// Starting multipliers (a warm start, e.g. a refined solve's); `None`: Ipopt's own.
    pub warm: Option<Duals>,
    /// Whether the working set's first round sends every row (a refined solve's; see
    /// [`crate::solve::working_set`]).
    pub every_row: bool,
}

impl MotionNlp {
    /// Wraps a transcription.
    pub fn new(t: Transcription) -> Self {
        MotionNlp {
            t,
            cache: None,
            time: CallbackTime::default(),
            warm: None,
            every_row: false,
        }
    }

    fn eval(&mut self, x: &[f64], derivatives: bool) -> Result<&Evaluation, EvalError> {
        let hit = match &self.cache {
            Some((cx, e)) => cx.as_slice() == x && (!derivatives || e.jac.is_some()),
            None => false,
        };
        if !hit {
            let t = &self.t;
            let (e, timing) = evaluate_timed(&t.resolved, &t.layout, &t.plan, x, derivatives)
                .map_err(|e| EvalError::new(e.0))?;
            if derivatives {
                self.time.derivative_evaluations += 1;
            } else {
                self.time.value_evaluations += 1;
            }
            self.time.intervals += timing.intervals;
            self.cache = Some((x.to_vec(), e));
        }
        Ok(&self.cache.as_ref().expect("just filled").1)
    }

    /// Every row's value at `x` (through the cache, timed like a callback).
    pub fn values(&mut self, x: &[f64]) -> Result<Vec<f64>, EvalError> {
        self.timed(|s| Ok(s.eval(x, false)?.g.clone()))
    }

    /// Runs a callback body, charging its time beyond the interval jets to assembly.
    fn timed<T>(&mut self, f: impl FnOnce(&mut Self) -> T) -> T {
        let start = std::time::Instant::now();
        let before = self.time.intervals;
        let out = f(self);
        let spent = start.elapsed().as_secs_f64();
        self.time.assembly += spent - (self.time.intervals - before);
        out
    }
}

impl Nlp for MotionNlp {
    fn n(&self) -> usize {
        self.t.layout.n
    }
    fn m(&self) -> usize {
        self.t.plan.m
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.copy_from_slice(&self.t.start.lower);
        x_u.copy_from_slice(&self.t.start.upper);
        for (i, row) in self.t.plan.rows().iter().enumerate() {
            g_l[i] = row.lower;
            g_u[i] = row.upper;
        }
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.t.start.x);
    }
    fn initial_multipliers(&self, g: &mut [f64], l: &mut [f64], u: &mut [f64]) -> bool {
        match &self.warm {
            Some(d) if d.fits(g.len(), l.len()) && u.len() == l.len() => {
                g.copy_from_slice(&d.g);
                l.copy_from_slice(&d.x_l);
                u.copy_from_slice(&d.x_u);
                true
            }
            _ => false,
        }
    }
    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, EvalError> {
        self.timed(|s| Ok(s.eval(x, false)?.objective))
    }
    fn gradient(&mut self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        self.timed(|s| {
            grad.copy_from_slice(s.eval(x, true)?.grad.as_ref().expect("with derivatives"));
            Ok(())
        })
    }
    fn constraints(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        self.timed(|s| {
            g.copy_from_slice(&s.eval(x, false)?.g);
            Ok(())
        })
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.t.plan.jacobian_structure()
    }
    fn jacobian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        vals: &mut [f64],
    ) -> Result<(), EvalError> {
        self.timed(|s| {
            vals.copy_from_slice(s.eval(x, true)?.jac.as_ref().expect("with derivatives"));
            Ok(())
        })
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.t.hessian.as_ref().map(|h| h.structure.clone())
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        obj_factor: f64,
        lambda: &[f64],
        vals: &mut [f64],
    ) -> Result<(), EvalError> {
        let start = std::time::Instant::now();
        let h = self.t.hessian(x, obj_factor, lambda);
        self.time.hessian_evaluations += 1;
        self.time.hessian += start.elapsed().as_secs_f64();
        vals.copy_from_slice(&h?);
        Ok(())
    }
}
