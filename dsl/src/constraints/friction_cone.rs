//! Friction cones (paper Eq. 13): per contact point, in its contact frame,
//! `F_x^2 + F_y^2 - (2/pi) atan(F_z) mu^2 F_z^2 <= 0`. The `atan` stands in for `sign(F_z)`,
//! so the constraint also fails when the surface would have to pull (`F_z < 0`).

use super::{Continuous, Family};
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

/// Appends one quantity per contact point of phase `j`.
pub fn friction_cones<T: Scalar>(r: &Resolved, j: usize, q: &Quantities<T>, out: &mut Vec<Continuous<T>>) {
    for (slot, &c) in r.phase_contacts[j].iter().enumerate() {
        let mu = r.contacts[c].mu;
        for i in q.slot_points[slot].clone() {
            out.push(Continuous {
                family: Family::FrictionCone,
                item: i,
                value: friction_cone(&q.forces[i], mu),
                lower: f64::NEG_INFINITY,
                upper: 0.0,
            });
        }
    }
}
