//! The structure of the nonlinear program, computed once: which variables each interval
//! depends on, where its rows start, and the sparse Jacobian pattern.

use crate::constraints::{limit_rows, RowInfo};
use crate::ctrl::{self, CtrlDeps};
use crate::interval::eval::IntervalRows;
use crate::interval::quantities::EvalFailure;
use crate::layout::{Layout, Start};
use crate::problem::{Duration, ProblemError, Resolved};
use mcmotion_core::bspline::{ClampedCubic, SpanMatrix};

/// One interval's place in the program.
#[derive(Clone, Debug)]
pub struct IntervalPlan {
    /// Phase.
    pub phase: usize,
    /// Span within the phase.
    pub span: usize,
    /// Variables the interval depends on, sorted: the columns of its Jacobian block.
    pub deps: Vec<usize>,
    /// `ctrl_pos[dof][slot]`: positions in `deps` of each dependency of that control point.
    pub ctrl_pos: Vec<[Vec<usize>; 4]>,
    /// Position in `deps` of the phase duration variable.
    pub t_pos: Option<usize>,
    /// Position in `deps` of each active contact's beta variable.
    pub beta_pos: Vec<Option<usize>>,
    /// First row.
    pub row_start: usize,
    /// Rows (origin and bounds).
    pub info: Vec<RowInfo>,
    /// `(row in block, position in deps)` of floating variables subtracted from rows.
    pub floating: Vec<(usize, usize)>,
}

/// The whole program's structure.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Interval plans in time order.
    pub intervals: Vec<IntervalPlan>,
    /// Control-point rows: origin, bounds and structural dependencies.
    pub limits: Vec<(RowInfo, Vec<usize>)>,
    /// First control-point row.
    pub limit_start: usize,
    /// Number of rows.
    pub m: usize,
    /// Jacobian non-zeros.
    pub nnz: usize,
    /// Duration of each phase when fixed (initial guess otherwise).
    pub fixed_durations: Vec<f64>,
    /// Centred basis matrix of every span of every phase.
    pub span_matrices: Vec<Vec<SpanMatrix>>,
    /// Control-point dependencies.
    pub ctrl_deps: CtrlDeps,
}

fn position(deps: &[usize], v: usize) -> usize {
    deps.binary_search(&v)
        .expect("variable in the interval's dependency set")
}

impl Plan {
    /// Builds the structure; `first` evaluates an interval at the start point to learn its
    /// rows.
    pub fn new(
        r: &Resolved,
        layout: &Layout,
        start: &Start,
        mut first: impl FnMut(&Plan, usize, usize) -> Result<IntervalRows<f64>, EvalFailure>,
    ) -> Result<Plan, ProblemError> {
        let nv = r.model.nv();
        let ctrl_deps = CtrlDeps::new(layout);
        let fixed_durations: Vec<f64> = r
            .phases
            .iter()
            .map(|p| match p.duration {
                Duration::Fixed(t) => t,
                Duration::Free { init, .. } => init,
            })
            .collect();
        let span_matrices = layout
            .spans
            .iter()
            .map(|&n| ClampedCubic::new(n).centred_span_matrices())
            .collect();
        let mut plan = Plan {
            intervals: vec![],
            limits: vec![],
            limit_start: 0,
            m: 0,
            nnz: 0,
            fixed_durations,
            span_matrices,
            ctrl_deps,
        };
        for j in 0..layout.spans.len() {
            for k in 0..layout.spans[j] {
                let mut deps: Vec<usize> = Vec::new();
                for d in 0..nv {
                    for s in 0..4 {
                        deps.extend(&plan.ctrl_deps.deps[d][j][k + s]);
                    }
                }
                deps.extend(layout.duration[j]);
                deps.extend(layout.beta[j].iter().flatten());
                for &st in &r.stance_of[j] {
                    deps.extend(layout.floating[st].iter().flatten());
                }
                deps.sort_unstable();
                deps.dedup();
                let ctrl_pos = (0..nv)
                    .map(|d| {
                        std::array::from_fn(|s| {
                            plan.ctrl_deps.deps[d][j][k + s]
                                .iter()
                                .map(|&v| position(&deps, v))
                                .collect()
                        })
                    })
                    .collect();
                let t_pos = layout.duration[j].map(|v| position(&deps, v));
                let beta_pos = layout.beta[j]
                    .iter()
                    .map(|b| b.map(|v| position(&deps, v)))
                    .collect();
                plan.intervals.push(IntervalPlan {
                    phase: j,
                    span: k,
                    deps,
                    ctrl_pos,
                    t_pos,
                    beta_pos,
                    row_start: 0,
                    info: vec![],
                    floating: vec![],
                });
            }
        }
        let mut row = 0;
        for i in 0..plan.intervals.len() {
            let (j, k) = (plan.intervals[i].phase, plan.intervals[i].span);
            let rows = first(&plan, j, k)
                .map_err(|e| ProblemError::Invalid(format!("at the initial guess: {}", e.0)))?;
            let ip = &mut plan.intervals[i];
            ip.row_start = row;
            row += rows.info.len();
            ip.floating = rows
                .floating
                .iter()
                .map(|&(rw, v)| (rw, position(&ip.deps, v)))
                .collect();
            ip.info = rows.info;
            plan.nnz += ip.info.len() * ip.deps.len();
        }
        plan.limit_start = row;
        let cv = ctrl::evaluate(layout, &plan.ctrl_deps, &plan.fixed_durations, &start.x);
        for lr in limit_rows(r, layout, &plan.ctrl_deps, &cv) {
            plan.nnz += lr.deps.len();
            plan.limits.push((lr.info, lr.deps));
        }
        plan.m = row + plan.limits.len();
        Ok(plan)
    }

    /// The Jacobian's (row, column) pattern, in the order values are written.
    pub fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let mut s = Vec::with_capacity(self.nnz);
        for ip in &self.intervals {
            for r in 0..ip.info.len() {
                s.extend(ip.deps.iter().map(|&c| (ip.row_start + r, c)));
            }
        }
        for (k, (_, deps)) in self.limits.iter().enumerate() {
            s.extend(deps.iter().map(|&c| (self.limit_start + k, c)));
        }
        s
    }

    /// Every row's origin and bounds, in row order.
    pub fn rows(&self) -> Vec<RowInfo> {
        let mut v: Vec<RowInfo> = self
            .intervals
            .iter()
            .flat_map(|ip| ip.info.iter().copied())
            .collect();
        v.extend(self.limits.iter().map(|(i, _)| *i));
        v
    }
}
