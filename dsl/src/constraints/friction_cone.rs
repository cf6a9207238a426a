//! Friction (paper Eq. 13), per contact point, in its contact frame, in one of two models
//! ([`Friction`]):
//!
//! - the cone: `F_x^2 + F_y^2 - (2/pi) atan(F_z) mu^2 F_z^2 <= 0`, the `atan` standing in for
//!   `sign(F_z)` so the row also fails when the surface would have to pull (`F_z < 0`); rows
//!   divided by `F_ref^2`;
//! - the pyramid: `s_x F_x + s_y F_y - mu F_z <= 0` for the four sign pairs, which also gives
//!   `F_z >= 0`; rows divided by `F_ref`.
//!
//! `F_ref` is the point's share of the robot's weight, so rows are of order one whatever the
//! robot. Why the pyramid is the default: the cone's Hessian in the forces is
//! `diag(2, 2, -2 mu^2) / F_ref^2`, and the forces follow the base's accelerations with
//! gradients of order `m / h^2`; weighted by even small multipliers this made the Hessian of
//! the Lagrangian so indefinite (most negative eigenvalue -1e6 against 3e4 for the cost on
//! `kick`) that Ipopt's regularisation turned its steps into small gradient steps. The
//! pyramid's rows are linear in the forces.

use super::{Continuous, ContinuousSpec, Family};
use crate::interval::quantities::Quantities;
use crate::problem::{Friction, Resolved};
use mcmotion_core::spatial::Vec3;
use mcmotion_core::Scalar;

/// Sign pairs `(s_x, s_y)` of the pyramid's facets, in item order.
pub const FACETS: [(f64, f64); 4] = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)];

/// The friction-cone function of one force (<= 0 inside the cone).
pub fn friction_cone<T: Scalar>(f: &Vec3<T>, mu: f64) -> T {
    let [fx, fy, fz] = &f.0;
    let normal = fz.atan() * fz.sq() * (std::f64::consts::FRAC_2_PI * mu * mu);
    fx.sq() + fy.sq() - normal
}

/// One facet of the friction pyramid, `s_x F_x + s_y F_y - mu F_z` (<= 0 inside).
pub fn friction_facet<T: Scalar>(f: &Vec3<T>, mu: f64, (sx, sy): (f64, f64)) -> T {
    let [fx, fy, fz] = &f.0;
    let mut v = fz.clone() * (-mu);
    v.add_scaled_assign(fx, sx);
    v.add_scaled_assign(fy, sy);
    v
}

/// The force scale of phase `j`'s contact points: weight / number of points.
pub fn reference_force(r: &Resolved, j: usize) -> f64 {
    let points: usize = r.phase_contacts[j]
        .iter()
        .map(|&c| r.contacts[c].points.len())
        .sum();
    r.model.total_mass() * r.model.gravity.norm() / points.max(1) as f64
}

/// Rows per contact point: 1 for the cone, 4 for the pyramid.
fn per_point(r: &Resolved) -> usize {
    match r.options.friction {
        Friction::Cone => 1,
        Friction::Pyramid => FACETS.len(),
    }
}

/// The contact point (index in the phase, slot by slot) and, for the pyramid, the facet
/// (index into [`FACETS`]) of friction item `item`.
pub fn friction_point(r: &Resolved, item: usize) -> (usize, Option<usize>) {
    match r.options.friction {
        Friction::Cone => (item, None),
        Friction::Pyramid => (item / FACETS.len(), Some(item % FACETS.len())),
    }
}

/// One spec per row of phase `j` (item: point * rows per point + facet), with the friction
/// coefficient of its contact.
fn specs(r: &Resolved, j: usize) -> impl Iterator<Item = (ContinuousSpec, f64)> + '_ {
    let per = per_point(r);
    r.phase_contacts[j]
        .iter()
        .flat_map(|&c| {
            let mu = r.contacts[c].mu;
            (0..r.contacts[c].points.len()).map(move |_| mu)
        })
        .enumerate()
        .flat_map(move |(i, mu)| {
            (0..per).map(move |f| {
                let spec = ContinuousSpec {
                    family: Family::FrictionCone,
                    item: i * per + f,
                    lower: f64::NEG_INFINITY,
                    upper: 0.0,
                };
                (spec, mu)
            })
        })
}

/// The friction rows of phase `j`, one per point (cone) or four (pyramid).
pub fn friction_specs(r: &Resolved, j: usize) -> Vec<ContinuousSpec> {
    specs(r, j).map(|(s, _)| s).collect()
}

/// Appends the friction quantities of phase `j` ([`friction_specs`] order), scaled by
/// `1 / F_ref^2` (cone) or `1 / F_ref` (pyramid).
pub fn friction_cones<T: Scalar>(
    r: &Resolved,
    j: usize,
    q: &Quantities<T>,
    out: &mut Vec<Continuous<T>>,
) {
    let fref = reference_force(r, j);
    let inv = match r.options.friction {
        Friction::Cone => 1.0 / fref.powi(2).max(f64::MIN_POSITIVE),
        Friction::Pyramid => 1.0 / fref.max(f64::MIN_POSITIVE),
    };
    for (s, mu) in specs(r, j) {
        let value = match friction_point(r, s.item) {
            (p, None) => friction_cone(q.share(p), mu) * inv,
            (p, Some(f)) => friction_facet(q.share(p), mu, FACETS[f]) * inv,
        };
        out.push(s.with(value));
    }
}

/// A pyramid facet as its sign pair, e.g. `facet +x-y`.
pub fn facet_name(f: usize) -> String {
    let (sx, sy) = FACETS[f];
    let sign = |v: f64| if v > 0.0 { '+' } else { '-' };
    format!("facet {}x{}y", sign(sx), sign(sy))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pyramid_lies_inside_the_cone_and_touches_it_on_the_axes() {
        let mu = 0.7;
        let cone = |f: [f64; 3]| f[0] * f[0] + f[1] * f[1] - (mu * f[2]).powi(2);
        let inside = |f: [f64; 3]| {
            FACETS
                .iter()
                .all(|s| friction_facet(&Vec3(f), mu, *s) <= 0.0)
        };
        // A fan of directions and magnitudes: every force the pyramid admits, the cone admits
        // (with F_z >= 0), and the axis points at the cone's edge are on the pyramid's edge.
        for i in 0..64 {
            let a = i as f64 * std::f64::consts::TAU / 64.0;
            for rho in [0.1, 0.5, 0.69, 0.7, 0.71, 1.0] {
                for fz in [-1.0f64, 0.0, 2.0] {
                    let f = [rho * fz.abs() * a.cos(), rho * fz.abs() * a.sin(), fz];
                    if inside(f) {
                        assert!(cone(f) <= 1e-12 && fz >= 0.0, "{f:?}");
                    }
                }
            }
        }
        assert!(inside([0.7 * 2.0, 0.0, 2.0]) && !inside([0.71 * 2.0, 0.0, 2.0]));
        assert!(inside([0.0, -0.7 * 2.0, 2.0]));
        // On the diagonal the pyramid admits |F_t| = mu / sqrt(2) F_z (mu / 2 per component).
        let d = 0.7 / 2.0;
        assert!(inside([d * 0.999, d * 0.999, 1.0]) && !inside([d * 1.001, d * 1.001, 1.0]));
        assert!(!inside([0.0, 0.0, -1e-9]));
        assert_eq!(facet_name(1), "facet +x-y");
    }
}
