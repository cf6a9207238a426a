//! The exact Hessian of the Lagrangian, `sigma Hess f + sum_r lambda_r Hess g_r`, for Ipopt's
//! `eval_h`.
//!
//! Each interval's rows and cost depend only on the interval's own variables (`deps`), so
//! its contribution is a dense block over them. The block is computed by recording the
//! interval's whole evaluation — control points through the C2 junction, splines, jets,
//! kinematics, RNEA, contact forces, enclosures with their margins, discrete rows, the cost
//! — on [`TVar`] directly from the decision variables, then one forward-over-reverse sweep
//! ([`mcmotion_core::tape`]) weighted by the multipliers. The same generic code as the
//! Jacobian's `Jet<WinDual, K>` runs, so every family (custom ones included) and every
//! enclosure mode is covered by construction. Floating-contact subtractions are linear and
//! add nothing. Control-point limit rows are nonlinear only through free durations; their
//! blocks are recorded per joint over that dof's variables.
//!
//! Blocks are computed in parallel and summed in a fixed order, so the values do not depend
//! on the number of threads.

use super::interval::IntervalInput;
use super::plan::{IntervalPlan, Plan};
use crate::constraints::{limit_values, RowInfo};
use crate::ctrl::DofPoints;
use crate::interval::quantities::EvalFailure;
use crate::layout::Layout;
use crate::nlp::interval_rows;
use crate::problem::{Hessian, Resolved};
use mcmotion_core::dual::DofOrder;
use mcmotion_core::tape::{record, Recording};
use mcmotion_core::TVar;
use rayon::prelude::*;
use std::collections::BTreeMap;

/// The Hessian's lower-triangle pattern and where each block's entries go.
#[derive(Clone, Debug)]
pub struct HessianPlan {
    /// `(row, col)` with `row >= col`, sorted, each once.
    pub structure: Vec<(usize, usize)>,
    /// Per interval: the order in which its dependencies become tape inputs, and the
    /// position in `structure` of each pair `(a, b)`, `b <= a`, of inputs in that order
    /// (row-major over the lower triangle).
    intervals: Vec<(Vec<usize>, Vec<usize>)>,
    /// Joints whose limit rows are nonlinear (free durations), with their variables.
    joints: Vec<JointBlock>,
}

#[derive(Clone, Debug)]
struct JointBlock {
    /// Joint index.
    joint: usize,
    /// First row of the joint's limit rows.
    row: usize,
    /// Number of rows.
    rows: usize,
    /// The dof's variables, sorted.
    vars: Vec<usize>,
    /// `(index in the block, position in structure)` of the pairs that involve a duration:
    /// the rows are linear in the control points for given durations (velocity rows scale
    /// their differences by `1 / T`, the C2 junction's control points are linear in the ones
    /// before with coefficients in the durations), so every other second derivative is zero.
    /// Declaring the dense block put every control point of a dof, over the whole motion,
    /// beside every other: on `platform_walk` that made the condensed KKT matrix's envelope
    /// 3.4 times larger (1 039 925 entries against 305 979; `kick_hand` 1 529 542 against
    /// 350 302).
    pos: Vec<(usize, usize)>,
}

/// Every pair of `vars` once, as `(larger, smaller)`, in row-major lower-triangle order of
/// the list.
fn lower_pairs(vars: &[usize]) -> impl Iterator<Item = (usize, usize)> + '_ {
    (0..vars.len())
        .flat_map(move |a| (0..=a).map(move |b| (vars[a].max(vars[b]), vars[a].min(vars[b]))))
}

/// Tape input order of an interval's dependencies (positions in `deps`), by `var_rank`:
/// durations and betas, then control points dof by dof in [`DofOrder`] (base, trunk, then
/// each limb), then the rest. Every node of the recording then depends on a short range of
/// inputs unless it mixes limbs, which lets the sweeps skip most of it for most input
/// blocks (`mcmotion_core::tape`).
fn tape_order(var_rank: &[usize], deps: &[usize]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..deps.len()).collect();
    order.sort_by_key(|&p| (var_rank[deps[p]], deps[p]));
    order
}

impl HessianPlan {
    /// The pattern of `plan`'s program.
    // Why long: the pattern, the tape order and each block's positions are built from
    // one ranking of the variables.
    pub fn new(r: &Resolved, layout: &Layout, plan: &Plan) -> HessianPlan {
        let mut joints = Vec::new();
        if layout.duration.iter().any(Option::is_some) {
            let base = r.model.base.ndof();
            for i in 0..r.model.joints.len() {
                let d = base + i;
                // A joint's limit rows are consecutive in the plan, `item` being their dof.
                let mine = |(info, _): &&(RowInfo, Vec<usize>)| info.item == d;
                let Some(first) = plan.limits.iter().position(|l| mine(&l)) else {
                    continue;
                };
                let rows = plan.limits.iter().filter(mine).count();
                let mut vars: Vec<usize> = plan.ctrl_deps.deps[d]
                    .iter()
                    .flatten()
                    .flatten()
                    .copied()
                    .collect();
                // Velocity rows divide by every phase's duration.
                vars.extend(layout.duration.iter().flatten());
                vars.sort_unstable();
                vars.dedup();
                joints.push(JointBlock {
                    joint: i,
                    row: plan.limit_start + first,
                    rows,
                    vars,
                    pos: vec![],
                });
            }
        }
        // Rank of each variable in the tape order: durations 0, betas 1, control points
        // 2 + the dof's place in `DofOrder`, everything else after.
        let dof_rank = {
            let order = DofOrder::new(&r.model).order;
            let mut rank = vec![0; layout.nv];
            for (p, d) in order.iter().enumerate() {
                rank[*d] = p;
            }
            rank
        };
        let mut var_rank = vec![2 + layout.nv; layout.n];
        for v in layout.duration.iter().flatten() {
            var_rank[*v] = 0;
        }
        for v in layout.beta.iter().flatten().flatten() {
            var_rank[*v] = 1;
        }
        for (_, d, _, v) in layout.owned_ctrl() {
            var_rank[v] = 2 + dof_rank[d];
        }
        let orders: Vec<Vec<usize>> = plan
            .intervals
            .iter()
            .map(|ip| tape_order(&var_rank, &ip.deps))
            .collect();
        let inputs: Vec<Vec<usize>> = plan
            .intervals
            .iter()
            .zip(&orders)
            .map(|(ip, order)| order.iter().map(|&p| ip.deps[p]).collect())
            .collect();
        let mut map: BTreeMap<(usize, usize), usize> = BTreeMap::new();
        for vars in &inputs {
            map.extend(lower_pairs(vars).map(|p| (p, 0)));
        }
        let is_duration = {
            let mut d = vec![false; layout.n];
            for v in layout.duration.iter().flatten() {
                d[*v] = true;
            }
            d
        };
        let timed = |&(a, b): &(usize, usize)| is_duration[a] || is_duration[b];
        for jb in &joints {
            map.extend(lower_pairs(&jb.vars).filter(timed).map(|p| (p, 0)));
        }
        for (i, v) in map.values_mut().enumerate() {
            *v = i;
        }
        let at = |vars: &[usize]| lower_pairs(vars).map(|p| map[&p]).collect::<Vec<_>>();
        let intervals = orders
            .into_iter()
            .zip(&inputs)
            .map(|(order, vars)| (order, at(vars)))
            .collect();
        for jb in &mut joints {
            jb.pos = lower_pairs(&jb.vars)
                .enumerate()
                .filter(|(_, p)| timed(p))
                .map(|(k, p)| (k, map[&p]))
                .collect();
        }
        HessianPlan {
            structure: map.into_keys().collect(),
            intervals,
            joints,
        }
    }

    /// `sigma Hess f + sum_r lambda_r Hess g_r` at `x`, in `structure` order.
    pub fn values(
        &self,
        r: &Resolved,
        layout: &Layout,
        plan: &Plan,
        x: &[f64],
        sigma: f64,
        lambda: &[f64],
    ) -> Result<Vec<f64>, EvalFailure> {
        let blocks: Vec<Result<Vec<f64>, EvalFailure>> = plan
            .intervals
            .par_iter()
            .zip(&self.intervals)
            .map(|(ip, (order, _))| interval_block(r, layout, plan, ip, order, x, (sigma, lambda)))
            .collect();
        let joints: Vec<Result<Vec<f64>, EvalFailure>> = self
            .joints
            .par_iter()
            .map(|jb| joint_block(r, layout, plan, jb, x, lambda))
            .collect();
        let mut vals = vec![0.0; self.structure.len()];
        for (b, (_, pos)) in blocks.into_iter().zip(&self.intervals) {
            for (v, p) in b?.iter().zip(pos) {
                vals[*p] += v;
            }
        }
        for (b, jb) in joints.into_iter().zip(&self.joints) {
            let b = b?;
            if b.is_empty() {
                continue;
            }
            for &(k, p) in &jb.pos {
                vals[p] += b[k];
            }
        }
        if let Some(i) = vals.iter().position(|v| !v.is_finite()) {
            let (row, col) = self.structure[i];
            return Err(EvalFailure(format!(
                "the Hessian entry ({row}, {col}) is not finite ({})",
                vals[i]
            )));
        }
        Ok(vals)
    }
}

/// Phase durations on the tape: the inputs among `vars` where free, constants otherwise
/// (a duration a block does not depend on stays a constant there).
fn durations(
    layout: &Layout,
    plan: &Plan,
    x: &[f64],
    vars: &[usize],
    inputs: &[TVar],
) -> Vec<TVar> {
    layout
        .duration
        .iter()
        .zip(&plan.fixed_durations)
        .map(|(v, t)| match v {
            Some(v) => match vars.binary_search(v) {
                Ok(p) => inputs[p],
                Err(_) => TVar::constant(x[*v]),
            },
            None => TVar::constant(*t),
        })
        .collect()
}

/// The lower triangle of a recording's weighted Hessian, row-major, swept in single
/// precision where `single`.
fn lower(rec: Recording, outputs: &[(TVar, f64)], single: bool) -> Vec<f64> {
    let so = if single {
        rec.hessian_single(outputs)
    } else {
        rec.hessian(outputs)
    };
    rec.recycle();
    let n = so.n;
    (0..n)
        .flat_map(|a| (0..=a).map(move |b| (a, b)))
        .map(|(a, b)| so.hessian[a * n + b])
        .collect()
}

fn tape_error(e: mcmotion_core::tape::TapeError) -> EvalFailure {
    EvalFailure(format!("second derivatives: {e}"))
}

/// One interval's block over its dependencies (empty when every weight is zero, as for
/// Ipopt's derivative checker, which asks for one row at a time).
fn interval_block(
    r: &Resolved,
    layout: &Layout,
    plan: &Plan,
    ip: &IntervalPlan,
    order: &[usize],
    x: &[f64],
    (sigma, lambda): (f64, &[f64]),
) -> Result<Vec<f64>, EvalFailure> {
    let mine = &lambda[ip.row_start..ip.row_start + ip.info.len()];
    if sigma == 0.0 && mine.iter().all(|l| *l == 0.0) {
        return Ok(Vec::new());
    }
    let (j, k) = (ip.phase, ip.span);
    let (rows, rec) = record(|| {
        let mut inputs = vec![TVar::constant(0.0); order.len()];
        for &p in order {
            inputs[p] = TVar::variable(x[ip.deps[p]]);
        }
        let var = |v: usize| {
            let p = ip
                .deps
                .binary_search(&v)
                .expect("variable among the interval's");
            inputs[p]
        };
        let ts = durations(layout, plan, x, &ip.deps, &inputs);
        let input = IntervalInput {
            ctrl: (0..layout.nv)
                .map(|d| {
                    let mut pts = DofPoints::new(layout, d, var, ts.clone());
                    std::array::from_fn(|s| pts.point(j, k + s))
                })
                .collect(),
            duration: ts[j],
            betas: layout.beta[j]
                .iter()
                .map(|b| b.map_or(TVar::constant(1.0), var))
                .collect(),
            planes: layout.planes[j][k]
                .iter()
                .map(|&v| std::array::from_fn(|i| var(v + i)))
                .collect(),
        };
        interval_rows(r, layout, j, k, &plan.span_matrices[j][k], &input)
    })
    .map_err(tape_error)?;
    let out = rows?;
    let mut outputs: Vec<(TVar, f64)> = Vec::with_capacity(out.rows.len() + 1);
    outputs.push((out.cost, sigma));
    for (i, row) in out.rows.iter().enumerate() {
        let l = lambda[ip.row_start + i];
        if l != 0.0 {
            outputs.push((row.value, l));
        }
    }
    Ok(lower(rec, &outputs, r.options.hessian == Hessian::Single))
}

/// One joint's limit-row block over its dof's variables.
fn joint_block(
    r: &Resolved,
    layout: &Layout,
    plan: &Plan,
    jb: &JointBlock,
    x: &[f64],
    lambda: &[f64],
) -> Result<Vec<f64>, EvalFailure> {
    if lambda[jb.row..jb.row + jb.rows].iter().all(|l| *l == 0.0) {
        return Ok(Vec::new());
    }
    let (vals, rec) = record(|| {
        let inputs: Vec<TVar> = jb.vars.iter().map(|&v| TVar::variable(x[v])).collect();
        let var = |v: usize| {
            let p = jb.vars.binary_search(&v).expect("variable among the dof's");
            inputs[p]
        };
        let ts = durations(layout, plan, x, &jb.vars, &inputs);
        let d = r.model.base.ndof() + jb.joint;
        let mut pts = DofPoints::new(layout, d, var, ts);
        let mut out = Vec::with_capacity(jb.rows);
        limit_values(r, layout, jb.joint, &mut pts, &mut out);
        out
    })
    .map_err(tape_error)?;
    if vals.len() != jb.rows {
        return Err(EvalFailure(format!(
            "joint {}: {} limit rows, expected {}",
            jb.joint,
            vals.len(),
            jb.rows
        )));
    }
    let outputs: Vec<(TVar, f64)> = vals
        .iter()
        .enumerate()
        .map(|(i, v)| (*v, lambda[jb.row + i]))
        .collect();
    Ok(lower(rec, &outputs, r.options.hessian == Hessian::Single))
}
