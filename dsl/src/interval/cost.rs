//! The cost of one interval (paper Eq. 15): `a h + b sum_joints int Gamma^2 + c sum_dofs int
//! jerk^2` over the interval `[-w, w]` of length `h` (the base's six "torques" are the base
//! wrench, not actuated, so they are not charged).

use crate::problem::Resolved;
use mcmotion_core::{Jet, Scalar};

/// The cost contribution of an interval of length `h = 2 w` with torque series `tau` and
/// constant jerks `jerk` (one per dof).
pub fn interval_cost<S: Scalar, const K: usize>(
    r: &Resolved,
    h: &S,
    w: &S,
    tau: &[Jet<S, K>],
    jerk: &[S],
) -> S {
    let cw = r.options.cost;
    let base = r.model.base.ndof();
    let mut cost = h.clone() * cw.a;
    if cw.b != 0.0 {
        for t in &tau[base..] {
            cost.add_scaled_assign(&t.integral_of_square(w), cw.b);
        }
    }
    if cw.c != 0.0 {
        let two_w = w.clone() * 2.0;
        for jk in jerk {
            cost.add_scaled_assign(&jk.sq().mul_ref(&two_w), cw.c);
        }
    }
    cost
}
