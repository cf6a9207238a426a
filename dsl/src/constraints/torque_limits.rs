//! Torque limits: `-effort <= Gamma_k(t) <= effort` for every joint with a usable URDF effort
//! limit (finite and positive).

use super::{Continuous, Family};
use crate::interval::quantities::Quantities;
use crate::problem::Resolved;
use mcmotion_core::Scalar;

/// Appends one continuous quantity per limited joint.
pub fn torque_limits<T: Scalar>(r: &Resolved, q: &Quantities<T>, out: &mut Vec<Continuous<T>>) {
    let base = r.model.base.ndof();
    for (i, joint) in r.model.joints.iter().enumerate() {
        if let Some(e) = joint.limits.effort_limit() {
            out.push(Continuous {
                family: Family::Torque,
                item: base + i,
                value: q.tau[base + i].clone(),
                lower: -e,
                upper: e,
            });
        }
    }
}
