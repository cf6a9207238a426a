//! Contact geometry (paper Eq. 3-5): the pose of the contact frame in the surface frame, as
//! x, y, z and ZYX Euler angles, held at its target (a fixed component) or at the stance's
//! shared variable (a floating component, so the contact does not drift between intervals).
//!
//! Two ways to make rows of "X_k(t) = X^e_k for every t of the stance"
//! ([`ContactRows`](crate::problem::ContactRows)):
//!
//! - **Knots** (default): per stance and component, `X` at every knot of the stance and
//!   `w X'` at the stance's first and last instant, each within `+-KNOT_SLACK` (1e-8). A
//!   cubic spline over `n` spans has `n + 3` coefficients and these are its `n + 3`
//!   complete-interpolation conditions, so the rows are independent within a stance (a
//!   contact limb's joints, through its Jacobian, carry them); across stances they need not
//!   be (legs without a yaw joint give both soles the base's yaw), and the rows the others
//!   impose at the start point are left out at transcription (`nlp::dependent`). Knot values
//!   come from the interval to the right of the knot (the stance's last knot from the
//!   interval to its left), so no knot is constrained twice across intervals or phases. A
//!   velocity row is left out where a `rest` constraint holds at that instant: zero joint
//!   velocities already give `X' = 0`, and the row would duplicate them. On every interval
//!   the band's enclosure rows bound `|X(t) - X^e|` in between, each component's band
//!   chosen so that the contact's points stay within `Options::drift` of their place
//!   ([`component_band`]).
//! - **Coefficients** (the paper's): Taylor coefficients `0..=Ne` of `X_k(t) - X^e_k` on
//!   every interval, each row `a_i w^i` (in metres or radians) within
//!   `+-Options::contact_tolerance`. Exact equalities (tolerance 0) are the paper's form, but
//!   the equalities of consecutive intervals are linearly dependent (each pose component is
//!   locally a spline with `n + 3` coefficients, constrained at `(Ne + 1) n` points) and for
//!   multi-contact stances they outnumber the variables, which Ipopt rejects as having too
//!   few degrees of freedom; the band keeps the problem regular, but at a solution many
//!   bands are active on nearly dependent rows (measured on `sit`: smallest normalised
//!   singular value 1.5e-8), which is what slowed Ipopt's convergence.
//!
//! Coefficient rows pin `X` at finitely many points and leave the drift in between to the
//! verifier; knot rows bound it by the band, and the verifier checks it too.

use super::{enclosed_at_scale, enclosure_bounds, ContinuousSpec, Family, Row, RowInfo};
use crate::interval::quantities::Quantities;
use crate::layout::Layout;
use crate::problem::{Component, DiscreteKind, KnotKey, Resolved};
use mcmotion_core::{Jet, Scalar};

/// What a knot-mode contact row pins ([`RowInfo::index`] of its rows).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KnotRow {
    /// `X` at the interval's start.
    StartPose,
    /// `X` at the interval's end (the stance's last knot).
    EndPose,
    /// `w X'` at the interval's start (the stance's first instant).
    StartVelocity,
    /// `w X'` at the interval's end (the stance's last instant).
    EndVelocity,
    /// Enclosure row `e` of the band `|X(t) - X^e| <= band` over the interval.
    Band(usize),
}

/// The band's truncation margin is smoothed over `1e-3 * BAND_MARGIN_SCALE * tol` (a tenth
/// of the band): its curvature, `1 / (0.1 tol)`, would be 1e7 for a 1e-4 band smoothed at
/// the other families' relative width, and it enters the Hessian of the Lagrangian.
const BAND_MARGIN_SCALE: f64 = 100.0;

/// Half-width (m or rad) of a knot row: `|X(knot) - X^e| <= KNOT_SLACK` rather than an
/// equality. Ipopt gives a two-sided row a slack, whose barrier term keeps the row's block of
/// the KKT matrix regular where an equality's is zero; measured (docs/measurements.md, "Contact rows"): the
/// test biped's weight shift in 16 iterations instead of 25, `sit` in 80 instead of 128. Ipopt
/// relaxes the bounds of inequalities by 1e-8 anyway (`bound_relax_factor`), so a smaller
/// value would not be tighter; it is far below `constr_viol_tol` (1e-6), the tolerance Ipopt
/// holds an equality to.
pub const KNOT_SLACK: f64 = 1e-8;

/// Row index of the first band row (the four knot rows come first).
const BAND: usize = 4;

/// How far (per pose component, m or rad) a knot row may be off at Ipopt's solution: its
/// `constr_viol_tol`, far above the rows' own `KNOT_SLACK`.
pub const KNOT_ACCURACY: f64 = 1e-6;

/// The band (m or rad) of pose component `comp` (0-2 position, 3-5 ZYX angles) of a contact
/// with `points` that keeps each point within `drift` (m) of its place. A point `p` of the
/// contact frame is off by at most `|dT| + |dR| |p|`, with `|dT| <= sqrt(3) b_t` and, the
/// rotation a product of three axis rotations each within `b_r` of its target,
/// `|dR| <= 3 b_r`. The knots' own error (each component within [`KNOT_ACCURACY`]) is
/// taken off `drift` (at most half of it), and half of the rest goes to each term:
/// `b_t = d / (2 sqrt 3)`, `b_r = d / (6 r)`, `r` the farthest point (at least 1 cm, so that
/// a point contact's angles keep a finite band).
///
/// Measured on every example (docs/benchmarks.md, "Contact drift (stop 39)"): the points
/// then drift by 19-27 % of `drift`. Rows on each point's world coordinates instead (three
/// per point, twice the rows for a four-point sole) took as many iterations or more.
pub fn component_band(drift: f64, points: &[nalgebra::Vector3<f64>], comp: usize) -> f64 {
    let r = points.iter().map(|p| p.norm()).fold(1e-2, f64::max);
    let d = (drift - (3f64.sqrt() + 3.0 * r) * KNOT_ACCURACY).max(0.5 * drift);
    if comp < 3 {
        d / (2.0 * 3f64.sqrt())
    } else {
        d / (6.0 * r)
    }
}

impl KnotRow {
    /// The row kind of a knot-mode row index.
    pub fn of(index: usize) -> KnotRow {
        match index {
            0 => KnotRow::StartPose,
            1 => KnotRow::EndPose,
            2 => KnotRow::StartVelocity,
            3 => KnotRow::EndVelocity,
            e => KnotRow::Band(e - BAND),
        }
    }

    /// The row index ([`RowInfo::index`]) of a knot-mode row kind.
    pub fn index(self) -> usize {
        match self {
            KnotRow::StartPose => 0,
            KnotRow::EndPose => 1,
            KnotRow::StartVelocity => 2,
            KnotRow::EndVelocity => 3,
            KnotRow::Band(e) => BAND + e,
        }
    }

    /// For reports.
    pub fn name(self) -> String {
        match self {
            KnotRow::StartPose => "pose at the interval's start".to_string(),
            KnotRow::EndPose => "pose at the interval's end".to_string(),
            KnotRow::StartVelocity => "velocity at the stance's start".to_string(),
            KnotRow::EndVelocity => "velocity at the stance's end".to_string(),
            KnotRow::Band(e) => format!("band, enclosure row {e}"),
        }
    }
}

/// The key of a knot equality row (a pose or velocity row, not the band).
pub fn knot_key(r: &Resolved, info: &RowInfo) -> Option<KnotKey> {
    if !r.options.contact_rows.knots() {
        return None;
    }
    let contact = matches!(
        info.family,
        Family::ContactGeometry | Family::FloatingContact
    );
    let k = info.interval?;
    (contact && !matches!(KnotRow::of(info.index), KnotRow::Band(_)))
        .then_some((info.phase, k, info.item, info.index))
}

/// Whether a `rest` constraint holds at the start (`end == false`) or end of phase `j`.
fn rest_at(r: &Resolved, j: usize, end: bool) -> bool {
    r.discrete.iter().any(|d| {
        matches!(d.kind, DiscreteKind::Rest)
            && ((d.phase == j && d.end == end)
                || (!end && j > 0 && d.phase == j - 1 && d.end)
                || (end && d.phase == j + 1 && !d.end))
    })
}

/// The declared rows of phase `j`'s contacts on interval `k`, in evaluation order: per slot,
/// per pose component, the rows of the chosen [`ContactRows`](crate::problem::ContactRows); item `slot * 6 + component`,
/// index the coefficient (or the [`KnotRow`]); pose rows of a floating component subtract
/// the stance's variable.
// Why long: per slot and pose component, the rows of each contact-row mode, in
// evaluation order.
pub fn contact_specs(r: &Resolved, layout: &Layout, j: usize, k: usize) -> Vec<RowInfo> {
    let knots = r.options.contact_rows.knots();
    let tol = r.options.contact_tolerance;
    let band_rows = |points: &[nalgebra::Vector3<f64>], comp: usize| {
        let b = component_band(r.options.drift, points, comp);
        enclosure_bounds(
            r.options.enclosure,
            r.options.order,
            -b,
            b,
            BAND_MARGIN_SCALE * b,
        )
    };
    let last = k + 1 == layout.spans[j];
    let mut out = Vec::new();
    for (slot, &c) in r.phase_contacts[j].iter().enumerate() {
        let stance = r.stance_of[j][slot];
        let st = &r.stances[stance];
        let knot_rows: Vec<KnotRow> = if knots {
            let mut v: Vec<KnotRow> = [
                (KnotRow::StartPose, true),
                (KnotRow::EndPose, last && j == st.last),
                (
                    KnotRow::StartVelocity,
                    k == 0 && j == st.first && !rest_at(r, j, false),
                ),
                (
                    KnotRow::EndVelocity,
                    last && j == st.last && !rest_at(r, j, true),
                ),
            ]
            .into_iter()
            .filter_map(|(kind, on)| on.then_some(kind))
            .collect();
            // Every component has as many band rows (their bounds scale with the band).
            v.extend((0..band_rows(&[], 0).len()).map(KnotRow::Band));
            v
        } else {
            Vec::new()
        };
        for (comp, target) in r.contacts[c].target.iter().enumerate() {
            let bounds = band_rows(&r.contacts[c].points, comp);
            let floating = match target {
                Component::Fixed(_) => None,
                Component::Floating { .. } => Some(layout.floating[stance][comp]),
            };
            let family = match floating {
                None => Family::ContactGeometry,
                Some(_) => Family::FloatingContact,
            };
            let mut push = |index: usize, lower: f64, upper: f64, pose: bool| {
                out.push(RowInfo {
                    family,
                    phase: j,
                    interval: Some(k),
                    item: slot * 6 + comp,
                    index,
                    lower,
                    upper,
                    subtract: floating.flatten().filter(|_| pose),
                })
            };
            if knots {
                for kind in &knot_rows {
                    match kind {
                        KnotRow::Band(e) => {
                            let (lo, hi) = bounds[*e];
                            push(kind.index(), lo, hi, true);
                        }
                        KnotRow::StartPose | KnotRow::EndPose => {
                            push(kind.index(), -KNOT_SLACK, KNOT_SLACK, true)
                        }
                        _ => push(kind.index(), -KNOT_SLACK, KNOT_SLACK, false),
                    }
                }
            } else {
                for index in 0..=r.options.ne {
                    push(index, -tol, tol, index == 0);
                }
            }
        }
    }
    // Knot rows the other rows impose (`nlp::dependent`) are not rows of the program.
    if !r.dependent_knots.is_empty() {
        out.retain(|i| knot_key(r, i).is_none_or(|key| !r.dependent_knots.contains(&key)));
    }
    out
}

/// Appends the contact rows of interval `k` of phase `j` ([`contact_specs`]), minus the
/// fixed target for pose rows of a fixed component: with coefficients `a_i w^i`; at the
/// knots `X(-+w)` and `w X'(-+w)`; the band's rows are the enclosure of `X(t)` on the
/// interval.
pub fn contact_rows<S: Scalar, const K: usize>(
    r: &Resolved,
    layout: &Layout,
    (j, k): (usize, usize),
    q: &Quantities<Jet<S, K>>,
    w: &S,
    out: &mut Vec<Row<S>>,
) {
    let ne = r.options.ne;
    let mut wi = Vec::with_capacity(ne + 1);
    wi.push(S::one());
    for i in 1..=ne {
        wi.push(wi[i - 1].mul_ref(w));
    }
    let start = -w.clone();
    let knots = r.options.contact_rows.knots();
    // The band's rows of the current item, computed at its first band row.
    let mut cached: Option<(usize, Vec<Row<S>>)> = None;
    for info in contact_specs(r, layout, j, k) {
        let (slot, comp, i) = (info.item / 6, info.item % 6, info.index);
        let x = &q.contact_pose[slot][comp];
        let c = r.phase_contacts[j][slot];
        let target = match r.contacts[c].target[comp] {
            Component::Fixed(v) => v,
            Component::Floating { .. } => 0.0,
        };
        if !knots {
            let t = x.coeff(i).mul_ref(&wi[i]);
            out.push(Row {
                info,
                value: if i == 0 { t - target } else { t },
            });
            continue;
        }
        let value = match KnotRow::of(i) {
            KnotRow::StartPose => x.eval(&start) - target,
            KnotRow::EndPose => x.eval(w) - target,
            KnotRow::StartVelocity => x.derivative().eval(&start).mul_ref(w),
            KnotRow::EndVelocity => x.derivative().eval(w).mul_ref(w),
            KnotRow::Band(e) => {
                if cached.as_ref().is_none_or(|(item, _)| *item != info.item) {
                    let tol = component_band(r.options.drift, &r.contacts[c].points, comp);
                    let spec = ContinuousSpec {
                        family: info.family,
                        item: info.item,
                        lower: -tol,
                        upper: tol,
                    };
                    let mut rows = Vec::new();
                    let shifted = x.clone() - Jet::constant(S::from_f64(target));
                    enclosed_at_scale(
                        r.options.enclosure,
                        &spec.with(shifted),
                        w,
                        (j, k),
                        // The bands are not compared with proved tails: no floor.
                        (BAND_MARGIN_SCALE * tol, 0.0),
                        &mut rows,
                    );
                    cached = Some((info.item, rows));
                }
                cached.as_ref().expect("just set").1[e].value.clone()
            }
        };
        out.push(Row { info, value });
    }
}
