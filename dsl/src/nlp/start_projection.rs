//! The start moved onto the program's equality rows before Ipopt sees it: the knot rows
//! that pin every stance contact (pose at each knot, velocity at the stance's ends), the
//! paper's coefficient rows, and the discrete constraints (postures, rest, frame
//! positions).
//!
//! A start that breaks a contact by a centimetre (a jittered start, a user's point) leaves
//! Ipopt to repair the contacts and optimise at once, and from such starts the Talos walk
//! ran to its iteration limit on 4 of 5 starts, against 1 of 5 once projected
//! (docs/benchmarks.md, "Robustness from jittered starts"). Here a damped Gauss-Newton
//! (Levenberg-Marquardt) step on the control points and floating components, `min |J dx +
//! r|^2 + delta |dx|^2`, takes the start to the rows in a few exact evaluations; the small
//! damping makes the step the least change that repairs the rows, so the rest of the start
//! (durations, betas, planes, the shape of the motion) stays the user's.
//!
//! Only starts given as a decision vector are projected (`Options::project_start`):
//! mcmotion's own guesses are smooth motions that break a contact between keyframes or
//! across a hand's reach, and the least change that repairs them is not smooth; measured,
//! it cost 21-58 % more iterations on `table_lean`, `kick` and the Talos walk.

use super::eval::evaluate;
use super::plan::Plan;
use crate::constraints::{Family, KnotRow, RowInfo};
use crate::layout::Layout;
use crate::problem::{ContactRows, Resolved};
use crate::start::Start;
use nalgebra::{DMatrix, DVector};

/// Rows whose bounds are at most this far apart (m, rad, or the row's unit) are held at
/// their middle: the knot rows (`2 * KNOT_SLACK`) and the discrete equalities (0).
const EQUALITY_WIDTH: f64 = 1e-6;

/// The projection stops once every equality row is within this of its middle: a tenth of
/// the knot rows' half-width, far below Ipopt's `constr_viol_tol` (1e-6).
const TOLERANCE: f64 = 1e-9;

/// Gauss-Newton steps at most; measured: 5-8 reach [`TOLERANCE`] from a 0.01 rad jitter of
/// the Talos walk's start.
const MAX_STEPS: usize = 40;

/// A start whose equality rows are all within this (Ipopt's `constr_viol_tol`) of their
/// middle is left as given (a converged motion, a warm start); below it, a step that does not
/// halve the largest residual ends the projection. Such a residual is what rows dependent at first order leave
/// (two soles on legs without a yaw joint, whose yaws differ only at second order); the
/// transcription leaves those rows out (`nlp::dependent`), and Gauss-Newton converges on them
/// only linearly.
const STALL_LEVEL: f64 = 1e-6;

/// Damping relative to the largest diagonal entry of `J^T J`: small, so that the step is the
/// least-norm repair. The rows are independent: those that others impose at the start
/// (both soles on legs without a yaw joint share the base's yaw) are left out before the
/// projection (`nlp::dependent`); with them, a 0.02 jitter of the test biped was repaired by
/// moving a control point 0.22, along a nearly singular direction.
const DAMPING: f64 = 1e-10;

/// Longest change of one variable in one step (rad or m).
const MAX_STEP: f64 = 0.02;

/// Damping beyond which a step that does not reduce the residual ends the projection.
const MAX_DAMPING: f64 = 1e6;

/// What the projection did.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct StartProjection {
    /// Largest equality-row residual at the given start (in the row's unit).
    pub before: f64,
    /// Largest residual after the projection.
    pub after: f64,
    /// Gauss-Newton steps taken.
    pub steps: usize,
    /// Largest change of a variable (rad or m).
    pub moved: f64,
}

/// Whether row `info` is held at its middle by the projection.
fn is_equality(r: &Resolved, info: &RowInfo) -> bool {
    if !(info.lower.is_finite() && info.upper.is_finite()) {
        return false;
    }
    let contact = matches!(
        info.family,
        Family::ContactGeometry | Family::FloatingContact
    );
    match r.options.contact_rows {
        ContactRows::Coefficients if contact => true,
        _ if contact && matches!(KnotRow::of(info.index), KnotRow::Band(_)) => false,
        _ => info.upper - info.lower <= EQUALITY_WIDTH,
    }
}

/// The equality rows and their targets, which variables may move (owned control points and
/// floating components; `None` for the others), and where each row's moving entries sit in
/// the Jacobian (read off the plan once, not at every step).
struct Setup {
    rows: Vec<(usize, f64)>,
    column: Vec<Option<usize>>,
    moving: usize,
    /// Per equality row: `(position in Plan::jacobian_structure, moving column)`.
    entries: Vec<Vec<(usize, usize)>>,
}

impl Setup {
    fn new(r: &Resolved, layout: &Layout, plan: &Plan, start: &Start) -> Setup {
        let rows: Vec<(usize, f64)> = plan
            .rows()
            .iter()
            .enumerate()
            .filter(|(_, info)| is_equality(r, info))
            .map(|(i, info)| (i, 0.5 * (info.lower + info.upper)))
            .collect();
        let mut column = vec![None; layout.n];
        let mut moving = 0;
        let vars = layout
            .owned_ctrl()
            .map(|(_, _, _, v)| v)
            .chain(layout.floating.iter().flatten().flatten().copied());
        for v in vars {
            // A variable held between equal bounds cannot move.
            if start.lower[v] < start.upper[v] && column[v].is_none() {
                column[v] = Some(moving);
                moving += 1;
            }
        }
        let offsets = plan.row_offsets();
        let structure = plan.jacobian_structure();
        let entries = (rows.iter())
            .map(|&(row, _)| {
                (offsets[row]..offsets[row + 1])
                    .filter_map(|e| column[structure[e].1].map(|c| (e, c)))
                    .collect()
            })
            .collect();
        Setup {
            rows,
            column,
            moving,
            entries,
        }
    }

    /// Residuals of the equality rows at values `g`.
    fn residual(&self, g: &[f64]) -> Vec<f64> {
        self.rows.iter().map(|&(i, target)| g[i] - target).collect()
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn sum_sq(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum()
}

/// `J^T J` and `J^T r` over the moving variables, from a Jacobian in
/// `Plan::jacobian_structure` order.
fn normal_equations(s: &Setup, jac: &[f64], res: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
    let mut a = DMatrix::zeros(s.moving, s.moving);
    let mut b = DVector::zeros(s.moving);
    let mut entries: Vec<(usize, f64)> = Vec::new();
    for (row, &ri) in s.entries.iter().zip(res) {
        entries.clear();
        entries.extend(
            (row.iter())
                .filter(|&&(e, _)| jac[e] != 0.0)
                .map(|&(e, c)| (c, jac[e])),
        );
        for &(c, v) in &entries {
            b[c] += v * ri;
            for &(c2, v2) in &entries {
                a[(c, c2)] += v * v2;
            }
        }
    }
    (a, b)
}

/// The point one step from `x`: the solution of `(a + damping I) dx = -b`, shortened to at
/// most [`MAX_STEP`] per variable, within the variable bounds; `None` where the damped
/// matrix is not positive definite.
fn trial_point(
    s: &Setup,
    start: &Start,
    x: &[f64],
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    damping: f64,
) -> Option<Vec<f64>> {
    let mut m = a.clone();
    for i in 0..s.moving {
        m[(i, i)] += damping;
    }
    let mut dx = m.cholesky()?.solve(&(-b));
    // Short steps follow the least change; a long one leaves it for a far solution of the
    // nonlinear rows.
    let longest = dx.amax();
    if longest > MAX_STEP {
        dx *= MAX_STEP / longest;
    }
    let mut y = x.to_vec();
    for (v, col) in s.column.iter().enumerate() {
        if let Some(c) = col {
            y[v] = (y[v] + dx[*c]).clamp(start.lower[v], start.upper[v]);
        }
    }
    Some(y)
}

/// Moves `start.x` onto the equality rows (see the module comment); `None` when they
/// already hold to [`STALL_LEVEL`] or there are none. A start at which an evaluation fails
/// is left as it is (the transcription's start check reports it).
pub fn project_start(
    r: &Resolved,
    layout: &Layout,
    plan: &Plan,
    start: &mut Start,
) -> Option<StartProjection> {
    let s = Setup::new(r, layout, plan, start);
    if s.rows.is_empty() || s.moving == 0 {
        return None;
    }
    let values = |x: &[f64]| evaluate(r, layout, plan, x, false).ok().map(|e| e.g);
    let mut res = s.residual(&values(&start.x)?);
    let before = max_abs(&res);
    if before <= STALL_LEVEL {
        return None;
    }
    let mut x = start.x.clone();
    let mut steps = 0;
    let mut damping = DAMPING;
    while steps < MAX_STEPS && max_abs(&res) > TOLERANCE && damping <= MAX_DAMPING {
        let Some(jac) = evaluate(r, layout, plan, &x, true).ok().and_then(|e| e.jac) else {
            break;
        };
        let (a, b) = normal_equations(&s, &jac, &res);
        let scale = a.diagonal().max().max(f64::MIN_POSITIVE);
        // Raise the damping until a step lowers the residual.
        loop {
            let trial = trial_point(&s, start, &x, &a, &b, damping * scale);
            let better = trial.and_then(|y| {
                let ry = s.residual(&values(&y)?);
                (sum_sq(&ry) < sum_sq(&res)).then_some((y, ry))
            });
            match better {
                Some((y, ry)) => {
                    let stalled = max_abs(&ry) <= STALL_LEVEL && max_abs(&ry) > 0.5 * max_abs(&res);
                    x = y;
                    res = ry;
                    steps += 1;
                    damping = (damping / 10.0).max(DAMPING);
                    if stalled {
                        damping = f64::INFINITY;
                    }
                    break;
                }
                None if damping * 10.0 <= MAX_DAMPING => damping *= 10.0,
                None => {
                    damping *= 10.0;
                    break;
                }
            }
        }
    }
    let moved = x
        .iter()
        .zip(&start.x)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    start.x = x;
    Some(StartProjection {
        before,
        after: max_abs(&res),
        steps,
        moved,
    })
}
