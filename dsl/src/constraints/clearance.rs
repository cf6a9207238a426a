//! Clearance: the distance between a robot ball and a box (robot against the environment) or
//! another robot ball (self-collision) is at least `min` for every t of every interval of the
//! phases it covers. Each ball pair of [`crate::problem::Clearances`] is one quantity, enclosed
//! like every other family (Bernstein, Extrema, Grid). Between balls it is their distance;
//! against a box, the optimiser's quantity is the separating-plane row of the plane of the
//! ball's shape on that interval (its 6 variables are interval parameters) and the norm row `|n|^2 <= 1` of
//! each plane is a row of the interval too ([`plane_specs`]); the verifier's is the exact
//! distance. See [`mcmotion_core::collision`]: analytic rows, so jets, gradients and Hessians
//! are exact.

use super::{Continuous, ContinuousSpec, Family, Row, RowInfo};
use crate::interval::quantities::Quantities;
use crate::problem::{ClearanceTerm, Obstruction, Resolved};
use mcmotion_core::collision::{ball_ball, ball_box, ball_plane, plane_norm};
use mcmotion_core::dynamics::Kinematics;
use mcmotion_core::Scalar;

/// One spec per ball pair whose clearance covers phase `j` (item: its index in
/// `Resolved::clearance.terms`; lower bound the pair's `min`, no upper bound).
pub fn clearance_specs(r: &Resolved, j: usize) -> Vec<ContinuousSpec> {
    let c = &r.clearance;
    c.terms
        .iter()
        .enumerate()
        .filter(|(_, t)| c.pairs[t.pair].phases.contains(&j))
        .map(|(item, t)| ContinuousSpec {
            family: Family::Clearance,
            item,
            lower: c.pairs[t.pair].min,
            upper: f64::INFINITY,
        })
        .collect()
}

/// What a ball-box term is measured with.
#[derive(Clone, Copy, Debug)]
pub enum BoxMeasure<'a, T> {
    /// The exact distance (the verifier, in `f64`).
    Exact,
    /// The separating-plane rows, with the planes of the phase's
    /// `Clearances::planes_in` on this interval (the optimiser).
    Planes(&'a [[T; 6]]),
}

/// The quantity of one ball pair at the given kinematics (m; negative when they overlap):
/// between balls their distance; against a box the exact distance, or the row of `plane`.
pub fn term_distance<T: Scalar>(
    kin: &Kinematics<T>,
    t: &ClearanceTerm,
    plane: Option<&[T; 6]>,
) -> T {
    let a = kin.point(t.body, &t.ball.center);
    match (&t.other, plane) {
        (Obstruction::Box(b), None) => ball_box(&a, t.ball.radius, b),
        (Obstruction::Box(b), Some(n)) => ball_plane(&a, t.ball.radius, b, n),
        (Obstruction::Ball(body, ball), _) => ball_ball(
            &a,
            t.ball.radius,
            &kin.point(*body, &ball.center),
            ball.radius,
        ),
    }
}

/// Appends one quantity per [`clearance_specs`] entry.
pub fn clearances<T: Scalar>(
    r: &Resolved,
    j: usize,
    q: &Quantities<T>,
    boxes: BoxMeasure<'_, T>,
    out: &mut Vec<Continuous<T>>,
) {
    let ids = r.clearance.planes_in(j);
    for s in clearance_specs(r, j) {
        let t = &r.clearance.terms[s.item];
        let plane = match boxes {
            BoxMeasure::Exact => None,
            BoxMeasure::Planes(planes) => t
                .plane
                .and_then(|id| ids.iter().position(|&p| p == id))
                .map(|p| &planes[p]),
        };
        out.push(s.with(term_distance(&q.kin, t, plane)));
    }
}

/// The norm rows `|n+ - n-|^2 <= 1` of the separating planes of interval `k` of phase `j`
/// (item: the plane's index in `Resolved::clearance.planes`).
pub fn plane_specs(r: &Resolved, j: usize, k: usize) -> Vec<RowInfo> {
    r.clearance
        .planes_in(j)
        .into_iter()
        .map(|item| RowInfo {
            family: Family::SeparatingPlane,
            phase: j,
            interval: Some(k),
            item,
            index: 0,
            lower: f64::NEG_INFINITY,
            upper: 1.0,
            subtract: None,
        })
        .collect()
}

/// Appends the rows of [`plane_specs`] given the interval's planes.
pub fn plane_rows<S: Scalar>(
    r: &Resolved,
    (j, k): (usize, usize),
    planes: &[[S; 6]],
    out: &mut Vec<Row<S>>,
) {
    for (info, plane) in plane_specs(r, j, k).into_iter().zip(planes) {
        out.push(Row {
            info,
            value: plane_norm(plane),
        });
    }
}
