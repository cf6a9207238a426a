//! User bounds over phases: a component of the base wrench D2 (paper Eq. 16, e.g.
//! `560 <= F_z <= 580` N during a platform crossing), a frame position or orientation
//! component, the centre of mass, or a coordinate.

use super::{Continuous, ContinuousSpec, Family};
use crate::interval::quantities::{phase_bounds, Quantities};
use crate::problem::Resolved;
use mcmotion_core::Scalar;

/// One spec per bound active in phase `j` (item: index in `Resolved::bounds`).
pub fn bound_specs(r: &Resolved, j: usize) -> Vec<ContinuousSpec> {
    phase_bounds(r, j)
        .into_iter()
        .map(|b| ContinuousSpec {
            family: Family::Bound,
            item: b,
            lower: r.bounds[b].lower,
            upper: r.bounds[b].upper,
        })
        .collect()
}

/// Appends one quantity per [`bound_specs`] entry (`q.bound_values` is in the same order).
pub fn quantity_bounds<T: Scalar>(
    r: &Resolved,
    j: usize,
    q: &Quantities<T>,
    out: &mut Vec<Continuous<T>>,
) {
    for (s, v) in bound_specs(r, j).into_iter().zip(&q.bound_values) {
        out.push(s.with(v.clone()));
    }
}
