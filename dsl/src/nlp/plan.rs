//! The structure of the nonlinear program, declared once from the resolved problem (nothing
//! is evaluated): which variables each interval depends on, its rows and where they start,
//! and the sparse Jacobian pattern.

use super::seeding::Seeding;
use super::sparsity::{row_patterns, RowPatterns};
use crate::constraints::structure::interval_structure;
use crate::constraints::{limit_structure, RowInfo};
use crate::ctrl::CtrlDeps;
use crate::layout::Layout;
use crate::problem::Resolved;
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
    /// Positions in `deps` of the 6 variables of each of the interval's separating planes.
    pub plane_pos: Vec<[usize; 6]>,
    /// First row.
    pub row_start: usize,
    /// Rows (origin and bounds).
    pub info: Vec<RowInfo>,
    /// `(row in block, position in deps)` of floating variables subtracted from rows.
    pub floating: Vec<(usize, usize)>,
    /// The columns (positions in `deps`) each row is declared over.
    pub sparsity: RowPatterns,
}

impl IntervalPlan {
    /// Declared Jacobian entries of the interval's rows.
    pub fn nnz(&self) -> usize {
        (0..self.info.len()).map(|i| self.sparsity.len(i)).sum()
    }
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
    /// Numbering of each phase's local parameters in the Jacobian pass.
    pub(crate) seedings: Vec<Seeding>,
}

pub(super) fn position(deps: &[usize], v: usize) -> usize {
    deps.binary_search(&v)
        .expect("variable in the interval's dependency set")
}

impl Plan {
    /// Declares the structure of `r` laid out as `layout`.
    // Why long: each interval's dependencies, their positions and its rows are declared
    // in one pass, then the control-point rows.
    pub fn new(r: &Resolved, layout: &Layout) -> Plan {
        let nv = r.model.nv();
        let ctrl_deps = CtrlDeps::new(layout);
        let fixed_durations: Vec<f64> = r.phases.iter().map(|p| p.duration.initial()).collect();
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
            seedings: layout
                .beta
                .iter()
                .zip(&layout.planes)
                .map(|(b, p)| Seeding::new(&r.model, b.len(), p.first().map_or(0, Vec::len)))
                .collect(),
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
                for &v in &layout.planes[j][k] {
                    deps.extend(v..v + 6);
                }
                deps.sort_unstable();
                deps.dedup();
                let ctrl_pos: Vec<[Vec<usize>; 4]> = (0..nv)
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
                let plane_pos = layout.planes[j][k]
                    .iter()
                    .map(|&v| std::array::from_fn(|i| position(&deps, v + i)))
                    .collect();
                let info = interval_structure(r, layout, j, k);
                let sparsity = row_patterns(r, j, &deps, &ctrl_pos, t_pos, &info);
                let floating = info
                    .iter()
                    .enumerate()
                    .filter_map(|(row, i)| i.subtract.map(|v| (row, position(&deps, v))))
                    .collect();
                plan.intervals.push(IntervalPlan {
                    phase: j,
                    span: k,
                    row_start: plan.m,
                    deps,
                    ctrl_pos,
                    t_pos,
                    beta_pos,
                    plane_pos,
                    info,
                    floating,
                    sparsity,
                });
                let ip = plan.intervals.last().expect("just pushed");
                plan.m += ip.info.len();
                plan.nnz += ip.nnz();
            }
        }
        plan.limit_start = plan.m;
        plan.limits = limit_structure(r, layout, &plan.ctrl_deps);
        plan.m += plan.limits.len();
        plan.nnz += plan.limits.iter().map(|(_, d)| d.len()).sum::<usize>();
        plan
    }

    /// The Jacobian's (row, column) pattern, in the order values are written.
    pub fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let mut s = Vec::with_capacity(self.nnz);
        for ip in &self.intervals {
            for r in 0..ip.info.len() {
                let cols = &ip.sparsity.patterns[ip.sparsity.of_row[r]];
                s.extend(cols.iter().map(|&c| (ip.row_start + r, ip.deps[c])));
            }
        }
        for (k, (_, deps)) in self.limits.iter().enumerate() {
            s.extend(deps.iter().map(|&c| (self.limit_start + k, c)));
        }
        s
    }

    /// Start of each row's entries in [`Plan::jacobian_structure`] (every row's entries are
    /// written together, rows in order), and the total at the end: length `m + 1`.
    pub fn row_offsets(&self) -> Vec<usize> {
        let mut offsets = Vec::with_capacity(self.m + 1);
        let mut at = 0;
        for ip in &self.intervals {
            for r in 0..ip.info.len() {
                offsets.push(at);
                at += ip.sparsity.len(r);
            }
        }
        for (_, deps) in &self.limits {
            offsets.push(at);
            at += deps.len();
        }
        offsets.push(at);
        offsets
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
