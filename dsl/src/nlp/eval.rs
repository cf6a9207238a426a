//! Evaluation of the whole program at a point: every interval in parallel (rayon), then the
//! chain rule from each interval's local parameters to the decision vector. Results are
//! assembled in a fixed order, so they do not depend on the number of threads.

use super::interval::{evaluate as eval_interval, IntervalInput, IntervalRows};
use super::plan::{IntervalPlan, Plan};
use super::seeding::Seeding;
use super::sparsity::pack;
use crate::constraints::limit_rows;
use crate::ctrl::{self, CtrlValues};
use crate::interval::quantities::EvalFailure;
use crate::layout::Layout;
use crate::problem::Resolved;
use mcmotion_core::bspline::SpanMatrix;
use mcmotion_core::{Scalar, WinDual};
use rayon::prelude::*;
use std::time::Instant;

/// Values (and optionally derivatives) of the program at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Objective.
    pub objective: f64,
    /// Constraint rows.
    pub g: Vec<f64>,
    /// Objective gradient (with derivatives).
    pub grad: Option<Vec<f64>>,
    /// Jacobian values in `Plan::jacobian_structure` order (with derivatives).
    pub jac: Option<Vec<f64>>,
}

/// Where one evaluation spent its time (s). The parallel region's wall time is split
/// between interval evaluation and Jacobian assembly in proportion to the threads' time in
/// each, so the two add up to wall-clock time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EvalTiming {
    /// Jets of every interval (kinematics, RNEA, contact forces, rows, cost).
    pub intervals: f64,
    /// Chain rule to the decision vector, row scatter, control-point (limit) rows.
    pub assembly: f64,
}

/// Evaluates one interval on any scalar, dispatching on the Taylor order.
pub fn interval_rows<S: Scalar>(
    r: &Resolved,
    layout: &Layout,
    j: usize,
    k: usize,
    span: &SpanMatrix,
    input: &IntervalInput<S>,
) -> Result<IntervalRows<S>, EvalFailure> {
    match r.options.order {
        3 => eval_interval::<S, 3>(r, layout, j, k, span, input),
        4 => eval_interval::<S, 4>(r, layout, j, k, span, input),
        5 => eval_interval::<S, 5>(r, layout, j, k, span, input),
        6 => eval_interval::<S, 6>(r, layout, j, k, span, input),
        7 => eval_interval::<S, 7>(r, layout, j, k, span, input),
        8 => eval_interval::<S, 8>(r, layout, j, k, span, input),
        o => Err(EvalFailure(format!("Taylor order {o} is not supported"))),
    }
}

/// The f64 local parameters of interval `k` of phase `j` at `x`.
pub fn interval_input(
    layout: &Layout,
    cv: &CtrlValues,
    j: usize,
    k: usize,
    x: &[f64],
) -> IntervalInput<f64> {
    IntervalInput {
        ctrl: (0..layout.nv)
            .map(|d| std::array::from_fn(|s| cv.value[d][j][k + s]))
            .collect(),
        duration: cv.durations[j],
        betas: layout.betas(j, x),
        planes: layout.planes[j][k]
            .iter()
            .map(|&v| std::array::from_fn(|i| x[v + i]))
            .collect(),
    }
}

/// Local parameters as duals: 4 control points per dof, the duration, the betas, the planes.
fn dual_input(v: &IntervalInput<f64>, seeding: &Seeding) -> IntervalInput<WinDual> {
    let (n, head) = (seeding.n, seeding.head);
    IntervalInput {
        ctrl: v
            .ctrl
            .iter()
            .zip(&seeding.dof)
            .map(|(c, &i)| std::array::from_fn(|s| WinDual::variable(c[s], n, head, i + s)))
            .collect(),
        duration: WinDual::variable(v.duration, n, head, 0),
        betas: v
            .betas
            .iter()
            .enumerate()
            .map(|(i, b)| WinDual::variable(*b, n, head, seeding.beta + i))
            .collect(),
        planes: v
            .planes
            .iter()
            .enumerate()
            .map(|(p, plane)| {
                std::array::from_fn(|i| {
                    WinDual::variable(plane[i], n, head, seeding.plane + 6 * p + i)
                })
            })
            .collect(),
    }
}

/// Maps a local gradient to the interval's dependency columns (adds into `out`).
fn chain(ip: &IntervalPlan, cv: &CtrlValues, local: &[f64], out: &mut [f64]) {
    let nv = ip.ctrl_pos.len();
    let (j, k) = (ip.phase, ip.span);
    for d in 0..nv {
        for s in 0..4 {
            let g = local[4 * d + s];
            if g == 0.0 {
                continue;
            }
            for (pos, dg) in ip.ctrl_pos[d][s].iter().zip(&cv.grad[d][j][k + s]) {
                out[*pos] += g * dg;
            }
        }
    }
    if let Some(p) = ip.t_pos {
        out[p] += local[4 * nv];
    }
    for (i, b) in ip.beta_pos.iter().enumerate() {
        if let Some(p) = b {
            out[*p] += local[4 * nv + 1 + i];
        }
    }
    let first = 4 * nv + 1 + ip.beta_pos.len();
    for (p, pos) in ip.plane_pos.iter().enumerate() {
        for (i, at) in pos.iter().enumerate() {
            out[*at] += local[first + 6 * p + i];
        }
    }
}

struct Block {
    /// Thread time in the interval's jets and in its chain rule (s).
    rows_time: f64,
    chain_time: f64,
    values: Vec<f64>,
    jac: Vec<f64>,
    cost: f64,
    cost_grad: Vec<f64>,
}

fn block(
    r: &Resolved,
    layout: &Layout,
    plan: &Plan,
    ip: &IntervalPlan,
    cv: &CtrlValues,
    x: &[f64],
    derivatives: bool,
) -> Result<Block, EvalFailure> {
    let (j, k) = (ip.phase, ip.span);
    let span = &plan.span_matrices[j][k];
    let input = interval_input(layout, cv, j, k, x);
    let nd = ip.deps.len();
    let t0 = Instant::now();
    let rows_time;
    let (mut values, jac, cost, cost_grad) = if derivatives {
        let seeding = &plan.seedings[j];
        let out = interval_rows(r, layout, j, k, span, &dual_input(&input, seeding))?;
        rows_time = t0.elapsed().as_secs_f64();
        let mut local = vec![0.0; seeding.n];
        let mut jac = vec![0.0; out.rows.len() * nd];
        for (i, row) in out.rows.iter().enumerate() {
            seeding.local_gradient(&row.value, &mut local);
            chain(ip, cv, &local, &mut jac[i * nd..(i + 1) * nd]);
        }
        let mut cg = vec![0.0; nd];
        seeding.local_gradient(&out.cost, &mut local);
        chain(ip, cv, &local, &mut cg);
        (
            out.rows
                .iter()
                .map(|row| row.value.re())
                .collect::<Vec<f64>>(),
            jac,
            out.cost.re(),
            cg,
        )
    } else {
        let out = interval_rows(r, layout, j, k, span, &input)?;
        rows_time = t0.elapsed().as_secs_f64();
        let values = out.rows.into_iter().map(|row| row.value).collect();
        (values, vec![], out.cost, vec![])
    };
    let chain_time = t0.elapsed().as_secs_f64() - rows_time;
    // The rows are the declared ones (`constraints::structure`, tests/nlp_structure.rs).
    debug_assert_eq!(values.len(), ip.info.len(), "interval {k} of phase {j}");
    let mut jac = jac;
    for &(row, pos) in &ip.floating {
        values[row] -= x[ip.deps[pos]];
        if derivatives {
            jac[row * nd + pos] -= 1.0;
        }
    }
    if derivatives {
        jac = pack(&ip.sparsity, jac, nd, (j, k), &ip.info)?;
    }
    Ok(Block {
        rows_time,
        chain_time,
        values,
        jac,
        cost,
        cost_grad,
    })
}

/// Evaluates the program at `x`; with `derivatives`, also the gradient and the Jacobian.
pub fn evaluate(
    r: &Resolved,
    layout: &Layout,
    plan: &Plan,
    x: &[f64],
    derivatives: bool,
) -> Result<Evaluation, EvalFailure> {
    evaluate_timed(r, layout, plan, x, derivatives).map(|(e, _)| e)
}

/// [`evaluate`], also saying where the time went.
pub fn evaluate_timed(
    r: &Resolved,
    layout: &Layout,
    plan: &Plan,
    x: &[f64],
    derivatives: bool,
) -> Result<(Evaluation, EvalTiming), EvalFailure> {
    let start = Instant::now();
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(EvalFailure(format!("x[{i}] = {} is not finite", x[i])));
    }
    let cv = ctrl::evaluate(layout, &plan.ctrl_deps, &plan.fixed_durations, x);
    let par_start = Instant::now();
    let blocks: Vec<Result<Block, EvalFailure>> = plan
        .intervals
        .par_iter()
        .map(|ip| block(r, layout, plan, ip, &cv, x, derivatives))
        .collect();
    let par_wall = par_start.elapsed().as_secs_f64();
    let (mut rows_time, mut chain_time) = (0.0, 0.0);
    let mut g = vec![0.0; plan.m];
    let mut objective = 0.0;
    let mut grad = derivatives.then(|| vec![0.0; layout.n]);
    let mut jac = derivatives.then(|| Vec::with_capacity(plan.nnz));
    for (ip, b) in plan.intervals.iter().zip(blocks) {
        let b = b?;
        rows_time += b.rows_time;
        chain_time += b.chain_time;
        g[ip.row_start..ip.row_start + b.values.len()].copy_from_slice(&b.values);
        objective += b.cost;
        if let (Some(gr), Some(jv)) = (grad.as_mut(), jac.as_mut()) {
            for (pos, v) in ip.deps.iter().zip(&b.cost_grad) {
                gr[*pos] += v;
            }
            jv.extend_from_slice(&b.jac);
        }
    }
    let limits = limit_rows(r, layout, &plan.ctrl_deps, &cv);
    for (i, lr) in limits.iter().enumerate() {
        g[plan.limit_start + i] = lr.value;
        if let Some(jv) = jac.as_mut() {
            jv.extend_from_slice(&lr.grad);
        }
    }
    if !objective.is_finite() {
        return Err(EvalFailure(format!(
            "the objective is not finite ({objective})"
        )));
    }
    if let Some(i) = g.iter().position(|v| !v.is_finite()) {
        return Err(EvalFailure(format!(
            "constraint row {i} is not finite ({})",
            g[i]
        )));
    }
    let share = if rows_time + chain_time > 0.0 {
        rows_time / (rows_time + chain_time)
    } else {
        1.0
    };
    let intervals = par_wall * share;
    let timing = EvalTiming {
        intervals,
        assembly: start.elapsed().as_secs_f64() - intervals,
    };
    Ok((
        Evaluation {
            objective,
            g,
            grad,
            jac,
        },
        timing,
    ))
}
