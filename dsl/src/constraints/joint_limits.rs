//! Joint position and velocity limits on control points. A clamped B-spline lies in the
//! convex hull of its control points and its derivative in that of its velocity control
//! points, so these linear(ised) rows guarantee the limits over the whole motion. Owned
//! control points are bounded as variables (see [`crate::layout::Layout::initial`]); here are
//! the rows for the computed ones of each later phase and for every velocity control
//! point `Q_i = 3 (P_{i+1} - P_i) / (t_{i+4} - t_{i+1})`.
//!
//! A later phase's first position and velocity control points are the previous phase's
//! last ones (a clamped spline starts at its first point with its first velocity point, and
//! the C2 junction matches position and velocity), so they get no rows: the previous phase's
//! rows bound them already, and a repeated row would make the Jacobian rank-deficient where
//! the limit binds at a junction.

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

/// Every control-point row's origin and bounds, in row order: per joint, per phase, the
/// computed position control points (item the dof, index the control point), then the
/// velocity control points `c` (between points `c` and `c + 1`).
pub fn limit_specs(r: &Resolved, layout: &Layout) -> Vec<RowInfo> {
    (0..r.model.joints.len())
        .flat_map(|i| joint_limit_specs(r, layout, i))
        .collect()
}

/// The rows of [`limit_specs`] that belong to joint `i`, in the same order.
fn joint_limit_specs(r: &Resolved, layout: &Layout, i: usize) -> Vec<RowInfo> {
    let mut rows = Vec::new();
    let d = r.model.base.ndof() + i;
    let lim = r.model.joints[i].limits;
    let row = |family, j, index, lower, upper| RowInfo {
        family,
        phase: j,
        interval: None,
        item: d,
        index,
        lower,
        upper,
        subtract: None,
    };
    for j in 0..layout.spans.len() {
        if let (true, Some((lower, upper))) = (r.options.position_limits, lim.position()) {
            for c in junction_skip(j)..layout.n_ctrl(j) {
                // An owned control point is a variable, bounded as such.
                if layout.ctrl_var(j, d, c).is_none() {
                    rows.push(row(Family::PositionLimit, j, c, lower, upper));
                }
            }
        }
        if let (true, Some(vmax)) = (r.options.velocity_limits, lim.velocity_limit()) {
            for c in junction_skip(j)..layout.n_ctrl(j) - 1 {
                rows.push(row(Family::VelocityLimit, j, c, -vmax, vmax));
            }
        }
    }
    rows
}

/// The first control point of phase `j` with rows: 1 in a later phase, whose point 0 (and
/// velocity point 0) is the previous phase's last (see the module header).
fn junction_skip(j: usize) -> usize {
    usize::from(j > 0)
}

/// `Q_c = k (P_{c+1} - P_c) / T`: the factor `k = 3 n / (u_{c+4} - u_{c+1})` in knot units.
fn velocity_factor(layout: &Layout, j: usize, c: usize) -> f64 {
    let spline = ClampedCubic::new(layout.spans[j]);
    3.0 * layout.spans[j] as f64 / (spline.unit_knot(c + 4) - spline.unit_knot(c + 1))
}

/// The variables a velocity row touches: both control points' and the phase duration.
fn velocity_deps(layout: &Layout, deps: &CtrlDeps, info: &RowInfo) -> Vec<usize> {
    let (d, j, c) = (info.item, info.phase, info.index);
    let mut v: Vec<usize> = deps.deps[d][j][c]
        .iter()
        .chain(&deps.deps[d][j][c + 1])
        .copied()
        .chain(layout.duration[j])
        .collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// Every control-point row with the variables it touches (declared, never evaluated).
pub fn limit_structure(
    r: &Resolved,
    layout: &Layout,
    deps: &CtrlDeps,
) -> Vec<(RowInfo, Vec<usize>)> {
    limit_specs(r, layout)
        .into_iter()
        .map(|info| {
            let touched = match info.family {
                Family::PositionLimit => deps.deps[info.item][info.phase][info.index].clone(),
                _ => velocity_deps(layout, deps, &info),
            };
            (info, touched)
        })
        .collect()
}

/// All control-point limit rows (`limit_specs`) at the given control points.
pub fn limit_rows(
    r: &Resolved,
    layout: &Layout,
    deps: &CtrlDeps,
    ctrl: &CtrlValues,
) -> Vec<LimitRow> {
    limit_specs(r, layout)
        .into_iter()
        .map(|info| {
            let (d, j, c) = (info.item, info.phase, info.index);
            if info.family == Family::PositionLimit {
                return LimitRow {
                    info,
                    value: ctrl.value[d][j][c],
                    deps: deps.deps[d][j][c].clone(),
                    grad: ctrl.grad[d][j][c].clone(),
                };
            }
            let (k, t) = (velocity_factor(layout, j, c), ctrl.durations[j]);
            let value = k * (ctrl.value[d][j][c + 1] - ctrl.value[d][j][c]) / t;
            let dv = velocity_deps(layout, deps, &info);
            let mut gv = vec![0.0; dv.len()];
            let mut add = |v: usize, g: f64| {
                gv[dv.binary_search(&v).expect("declared dependency")] += g;
            };
            for (v, g) in deps.deps[d][j][c + 1].iter().zip(&ctrl.grad[d][j][c + 1]) {
                add(*v, k / t * g);
            }
            for (v, g) in deps.deps[d][j][c].iter().zip(&ctrl.grad[d][j][c]) {
                add(*v, -k / t * g);
            }
            if let Some(tv) = layout.duration[j] {
                add(tv, -value / t);
            }
            LimitRow {
                info,
                value,
                deps: dv,
                grad: gv,
            }
        })
        .collect()
}

/// The values of joint `i`'s rows of `limit_specs`, in the same order, on any scalar (the
/// second-order path evaluates them on a recording scalar; `pts` are that joint's dof's
/// control points).
pub fn limit_values<S: Scalar, F: Fn(usize) -> S>(
    r: &Resolved,
    layout: &Layout,
    i: usize,
    pts: &mut DofPoints<'_, S, F>,
    out: &mut Vec<S>,
) {
    for info in joint_limit_specs(r, layout, i) {
        let (j, c) = (info.phase, info.index);
        if info.family == Family::PositionLimit {
            out.push(pts.point(j, c));
        } else {
            let dp = pts.point(j, c + 1) - pts.point(j, c);
            out.push(dp * velocity_factor(layout, j, c) / pts.duration(j));
        }
    }
}
