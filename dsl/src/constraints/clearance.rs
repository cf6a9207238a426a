//! Clearance: the distance between a robot ball and a box (robot against the environment) or
//! another robot ball (self-collision) is at least `min` for every t of every interval of the
//! phases it covers. Each ball pair of [`crate::problem::Clearances`] is one quantity, enclosed
//! like every other family (Bernstein, Extrema, Grid); the distances and their error bounds
//! are those of [`mcmotion_core::collision`]: a lower bound of the true distance between the
//! shapes, analytic, so its jets, gradients and Hessians are exact.

use super::{Continuous, ContinuousSpec, Family};
use crate::interval::quantities::Quantities;
use crate::problem::{ClearanceTerm, Obstruction, Resolved};
use mcmotion_core::collision::{ball_ball, ball_box};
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

/// The distance of one ball pair at the given kinematics (m; negative when they overlap).
pub fn term_distance<T: Scalar>(kin: &Kinematics<T>, t: &ClearanceTerm) -> T {
    let a = kin.point(t.body, &t.ball.center);
    match &t.other {
        Obstruction::Box(b) => ball_box(&a, t.ball.radius, b),
        Obstruction::Ball(body, ball) => ball_ball(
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
    out: &mut Vec<Continuous<T>>,
) {
    for s in clearance_specs(r, j) {
        out.push(s.with(term_distance(&q.kin, &r.clearance.terms[s.item])));
    }
}
