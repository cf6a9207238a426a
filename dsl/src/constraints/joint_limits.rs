//! Joint position and velocity limits on control points. A clamped B-spline lies in the
//! convex hull of its control points and its derivative in that of its velocity control
//! points, so these linear(ised) rows guarantee the limits over the whole motion. Owned
//! control points are bounded as variables (see [`crate::layout::Layout::initial`]); here are
//! the rows for the three computed ones of each later phase and for every velocity control
//! point `Q_i = 3 (P_{i+1} - P_i) / (t_{i+4} - t_{i+1})`.

use super::{Family, RowInfo};
use crate::ctrl::{CtrlDeps, CtrlValues, DofPoints};
use crate::layout::Layout;
use crate::problem::Resolved;
use mcmotion_core::bspline::ClampedCubic;
use mcmotion_core::Scalar;

/// A row on control points: value, bounds and sparse gradient.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitRow {
    /// Origin and bounds.
    pub info: RowInfo,
    /// Value.
    pub value: f64,
    /// Variables it depends on (sorted, structural).
    pub deps: Vec<usize>,
    /// Derivative with respect to each of `deps`.
    pub grad: Vec<f64>,
}

/// All control-point limit rows at the given control points.
pub fn limit_rows(
    r: &Resolved,
    layout: &Layout,
    deps: &CtrlDeps,
    ctrl: &CtrlValues,
) -> Vec<LimitRow> {
    let mut rows = Vec::new();
    let base = r.model.base.ndof();
    for (i, joint) in r.model.joints.iter().enumerate() {
        let d = base + i;
        let lim = joint.limits;
        for j in 0..layout.spans.len() {
            if let (true, Some((lower, upper))) = (r.options.position_limits, lim.position()) {
                for c in 0..layout.n_ctrl(j) {
                    if layout.ctrl_var(j, d, c).is_some() {
                        continue; // a variable bound does it
                    }
                    rows.push(LimitRow {
                        info: RowInfo {
                            family: Family::PositionLimit,
                            phase: j,
                            interval: None,
                            item: d,
                            index: c,
                            lower,
                            upper,
                        },
                        value: ctrl.value[d][j][c],
                        deps: deps.deps[d][j][c].clone(),
                        grad: ctrl.grad[d][j][c].clone(),
                    });
                }
            }
            if let (true, Some(vmax)) = (r.options.velocity_limits, lim.velocity_limit()) {
                let spline = ClampedCubic::new(layout.spans[j]);
                let t = ctrl.durations[j];
                for c in 0..layout.n_ctrl(j) - 1 {
                    // Q = k (P_{c+1} - P_c) / T with k = 3 n / (u_{c+4} - u_{c+1}) in knot units.
                    let k = 3.0 * layout.spans[j] as f64
                        / (spline.unit_knot(c + 4) - spline.unit_knot(c + 1));
                    let (p0, p1) = (ctrl.value[d][j][c], ctrl.value[d][j][c + 1]);
                    let value = k * (p1 - p0) / t;
                    let mut acc: Vec<(usize, f64)> = Vec::new();
                    for (v, g) in deps.deps[d][j][c + 1].iter().zip(&ctrl.grad[d][j][c + 1]) {
                        acc.push((*v, k / t * g));
                    }
                    for (v, g) in deps.deps[d][j][c].iter().zip(&ctrl.grad[d][j][c]) {
                        acc.push((*v, -k / t * g));
                    }
                    if let Some(tv) = layout.duration[j] {
                        acc.push((tv, -value / t));
                    }
                    acc.sort_by_key(|e| e.0);
                    let mut dv: Vec<usize> = Vec::new();
                    let mut gv: Vec<f64> = Vec::new();
                    for (v, g) in acc {
                        if dv.last() == Some(&v) {
                            *gv.last_mut().expect("same length") += g;
                        } else {
                            dv.push(v);
                            gv.push(g);
                        }
                    }
                    rows.push(LimitRow {
                        info: RowInfo {
                            family: Family::VelocityLimit,
                            phase: j,
                            interval: None,
                            item: d,
                            index: c,
                            lower: -vmax,
                            upper: vmax,
                        },
                        value,
                        deps: dv,
                        grad: gv,
                    });
                }
            }
        }
    }
    rows
}

/// The values of joint `i`'s rows of [`limit_rows`], in the same order, on any scalar (the
/// second-order path evaluates them on a recording scalar; `pts` are that joint's dof's
/// control points).
pub fn limit_values<S: Scalar, F: Fn(usize) -> S>(
    r: &Resolved,
    layout: &Layout,
    i: usize,
    pts: &mut DofPoints<'_, S, F>,
    out: &mut Vec<S>,
) {
    let d = r.model.base.ndof() + i;
    let lim = r.model.joints[i].limits;
    for j in 0..layout.spans.len() {
        if let (true, Some(_)) = (r.options.position_limits, lim.position()) {
            for c in 0..layout.n_ctrl(j) {
                if layout.ctrl_var(j, d, c).is_none() {
                    out.push(pts.point(j, c));
                }
            }
        }
        if let (true, Some(_)) = (r.options.velocity_limits, lim.velocity_limit()) {
            let spline = ClampedCubic::new(layout.spans[j]);
            for c in 0..layout.n_ctrl(j) - 1 {
                let k = 3.0 * layout.spans[j] as f64
                    / (spline.unit_knot(c + 4) - spline.unit_knot(c + 1));
                let dp = pts.point(j, c + 1) - pts.point(j, c);
                out.push(dp * k / pts.duration(j));
            }
        }
    }
}
