//! The motion problem as a nonlinear program for the solver backend ([`crate::solver::Nlp`]).

mod eval;
mod plan;

pub use eval::{evaluate, interval_input, interval_rows, Evaluation};
pub use plan::{IntervalPlan, Plan};

use crate::layout::{Layout, Start};
use crate::problem::{ProblemError, Resolved};
use crate::solver::{EvalError, Nlp};
use std::sync::Arc;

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
}

impl Transcription {
    /// Lays out and structures a resolved problem.
    pub fn new(resolved: Resolved) -> Result<Self, ProblemError> {
        let layout = Layout::new(&resolved);
        let start = layout.initial(&resolved)?;
        let plan = {
            let r = &resolved;
            let (l, s) = (&layout, &start);
            Plan::new(r, l, s, |plan, j, k| {
                let cv = crate::ctrl::evaluate(l, &plan.ctrl_deps, &plan.fixed_durations, &s.x);
                let input = interval_input(l, &cv, j, k, &s.x);
                interval_rows(r, l, j, k, &plan.span_matrices[j][k], &input)
            })?
        };
        Ok(Transcription {
            resolved: Arc::new(resolved),
            layout,
            start,
            plan,
        })
    }

    /// Evaluates at `x`.
    pub fn evaluate(&self, x: &[f64], derivatives: bool) -> Result<Evaluation, EvalError> {
        evaluate(&self.resolved, &self.layout, &self.plan, x, derivatives)
            .map_err(|e| EvalError::new(e.0))
    }
}

/// [`Nlp`] over a [`Transcription`], caching the last evaluation.
#[derive(Debug)]
pub struct MotionNlp {
    /// The transcription.
    pub t: Transcription,
    cache: Option<(Vec<f64>, Evaluation)>,
}

impl MotionNlp {
    /// Wraps a transcription.
    pub fn new(t: Transcription) -> Self {
        MotionNlp { t, cache: None }
    }

    fn eval(&mut self, x: &[f64], derivatives: bool) -> Result<&Evaluation, EvalError> {
        let hit = match &self.cache {
            Some((cx, e)) => cx.as_slice() == x && (!derivatives || e.jac.is_some()),
            None => false,
        };
        if !hit {
            let e = self.t.evaluate(x, derivatives)?;
            self.cache = Some((x.to_vec(), e));
        }
        Ok(&self.cache.as_ref().expect("just filled").1)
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
    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, EvalError> {
        Ok(self.eval(x, false)?.objective)
    }
    fn gradient(&mut self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        grad.copy_from_slice(self.eval(x, true)?.grad.as_ref().expect("with derivatives"));
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g.copy_from_slice(&self.eval(x, false)?.g);
        Ok(())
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
        vals.copy_from_slice(self.eval(x, true)?.jac.as_ref().expect("with derivatives"));
        Ok(())
    }
}
