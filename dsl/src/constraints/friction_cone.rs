//! Friction cones (paper Eq. 13): per contact point, in its contact frame,
//! `F_x^2 + F_y^2 - (2/pi) atan(F_z) mu^2 F_z^2 <= 0`. The `atan` stands in for `sign(F_z)`,
//! so the constraint also fails when the surface would have to pull (`F_z < 0`).
//!
//! The rows are divided by `F_ref^2`, `F_ref` the point's share of the robot's weight, so
//! they are of order one whatever the robot (better scaling for the solver).

use super::{Continuous, ContinuousSpec, Family};
use crate::interval::quantities::Quantities;
use crate::problem::Resolved;
use mcmotion_core::spatial::Vec3;
use mcmotion_core::Scalar;

/// The friction-cone function of one force (<= 0 inside the cone).
pub fn friction_cone<T: Scalar>(f: &Vec3<T>, mu: f64) -> T {
    let [fx, fy, fz] = &f.0;
    let normal = fz.atan() * fz.sq() * (std::f64::consts::FRAC_2_PI * mu * mu);
    fx.sq() + fy.sq() - normal
}

/// The force scale of phase `j`'s contact points: weight / number of points.
pub fn reference_force(r: &Resolved, j: usize) -> f64 {
    let points: usize = r.phase_contacts[j]
        .iter()
        .map(|&c| r.contacts[c].points.len())
        .sum();
    r.model.total_mass() * r.model.gravity.norm() / points.max(1) as f64
}

/// One spec per contact point of phase `j` (item: the point's index in the phase, slot by
/// slot), with the friction coefficient of its contact.
fn points(r: &Resolved, j: usize) -> impl Iterator<Item = (ContinuousSpec, f64)> + '_ {
    r.phase_contacts[j]
        .iter()
        .flat_map(|&c| {
            let mu = r.contacts[c].mu;
            (0..r.contacts[c].points.len()).map(move |_| mu)
        })
        .enumerate()
        .map(|(i, mu)| {
            let spec = ContinuousSpec {
                family: Family::FrictionCone,
                item: i,
                lower: f64::NEG_INFINITY,
                upper: 0.0,
            };
            (spec, mu)
        })
}

/// One spec per contact point of phase `j`.
pub fn friction_specs(r: &Resolved, j: usize) -> Vec<ContinuousSpec> {
    points(r, j).map(|(s, _)| s).collect()
}

/// Appends one quantity per contact point of phase `j` (scaled by `1 / F_ref^2`).
pub fn friction_cones<T: Scalar>(
    r: &Resolved,
    j: usize,
    q: &Quantities<T>,
    out: &mut Vec<Continuous<T>>,
) {
    let inv = 1.0 / reference_force(r, j).powi(2).max(f64::MIN_POSITIVE);
    for (s, mu) in points(r, j) {
        out.push(s.with(friction_cone(&q.forces[s.item], mu) * inv));
    }
}
