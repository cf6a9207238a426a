//! User bounds over phases: a component of the base wrench D2 (paper Eq. 16, e.g.
//! `560 <= F_z <= 580` N during a platform crossing), a frame position or orientation
//! component, the centre of mass, or a coordinate.

use super::{Continuous, Family};
use crate::interval::quantities::{phase_bounds, Quantities};
use crate::problem::Resolved;
use mcmotion_core::Scalar;

/// Appends one quantity per bound active in phase `j`.
pub fn quantity_bounds<T: Scalar>(
    r: &Resolved,
    j: usize,
    q: &Quantities<T>,
    out: &mut Vec<Continuous<T>>,
) {
    for (k, b) in phase_bounds(r, j).into_iter().enumerate() {
        let rb = &r.bounds[b];
        out.push(Continuous {
            family: Family::Bound,
            item: b,
            value: q.bound_values[k].clone(),
            lower: rb.lower,
            upper: rb.upper,
        });
    }
}
