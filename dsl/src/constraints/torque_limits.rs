//! Torque limits: `-effort <= Gamma_k(t) <= effort` for every joint with a usable URDF effort
//! limit (finite and positive).

use super::{Continuous, ContinuousSpec, Family};
use crate::interval::quantities::Quantities;
use crate::problem::Resolved;
use mcmotion_core::Scalar;

/// One spec per limited joint (item: its dof), none when torque limits are off.
pub fn torque_specs(r: &Resolved) -> Vec<ContinuousSpec> {
    if !r.options.torque_limits {
        return Vec::new();
    }
    let base = r.model.base.ndof();
    r.model
        .joints
        .iter()
        .enumerate()
        .filter_map(|(i, joint)| {
            joint.limits.effort_limit().map(|e| ContinuousSpec {
                family: Family::Torque,
                item: base + i,
                lower: -e,
                upper: e,
            })
        })
        .collect()
}

/// Appends one continuous quantity per [`torque_specs`] entry.
pub fn torque_limits<T: Scalar>(r: &Resolved, q: &Quantities<T>, out: &mut Vec<Continuous<T>>) {
    for s in torque_specs(r) {
        out.push(s.with(q.tau[s.item].clone()));
    }
}
