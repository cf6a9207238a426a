//! Distances between balls and boxes, generic over the scalar (see the [module
//! header](super) for the formulation and its error bound).

use crate::model::Placement;
use crate::spatial::Vec3;
use crate::Scalar;

/// The largest excess of the smoothed box distance over the largest support-plane distance
/// (m): the log-sum-exp's offset `eps ln 26`, subtracted so the result is a lower bound.
pub const BOX_SMOOTHING: f64 = 0.01;

/// The smallest, over unit vectors `u`, of the largest `n . u` over the 26 support
/// directions: facing a corner, the support planes see at least `KAPPA` times the distance.
pub const KAPPA: f64 = 0.8867;

/// A box: its frame in the world (centred) and half edge lengths along the frame's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuboid {
    /// The box frame in the world; the box is centred on it.
    pub pose: Placement,
    /// Half edge lengths (m).
    pub half: [f64; 3],
}

/// Regularisation of the centre distance (m): `sqrt(d^2 + e^2) - e` is smooth where the centres
/// meet and within `e` below `d` everywhere.
const CENTRE_REGULARISATION: f64 = 1e-9;

/// Distance between two balls (negative when they overlap): `|a - b| - ra - rb`, less at most
/// 1 nm so that it stays smooth (and finite in its derivatives) where the centres meet.
pub fn ball_ball<S: Scalar>(a: &Vec3<S>, ra: f64, b: &Vec3<S>, rb: f64) -> S {
    let d = a.sub(b);
    let e = CENTRE_REGULARISATION;
    (d.dot(&d) + e * e).sqrt() - (ra + rb + e)
}

/// The 26 support directions `m / |m|`, `m` in `{-1, 0, 1}^3 \ 0`.
fn directions() -> impl Iterator<Item = [f64; 3]> {
    (0..27).filter(|&i| i != 13).map(|i| {
        let m = [
            (i / 9) as f64 - 1.0,
            ((i / 3) % 3) as f64 - 1.0,
            (i % 3) as f64 - 1.0,
        ];
        let l = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
        m.map(|v| v / l)
    })
}

/// Smooth lower bound of the signed distance from a ball (centre `c` in the world, radius
/// `r`) to a box: within [`BOX_SMOOTHING`] of the true distance inside and facing a face,
/// and of [`KAPPA`] times it facing an edge or a corner; never above it.
pub fn ball_box<S: Scalar>(c: &Vec3<S>, r: f64, b: &Cuboid) -> S {
    let p = c
        .sub(&Vec3::from_f64(&b.pose.trans))
        .rotated_by_f64(&b.pose.rot.transpose());
    let h: Vec<S> = directions()
        .map(|n| {
            let support: f64 = (0..3).map(|i| n[i].abs() * b.half[i]).sum();
            let mut v = p.0[0].clone() * n[0];
            v.add_scaled_assign(&p.0[1], n[1]);
            v.add_scaled_assign(&p.0[2], n[2]);
            v - support
        })
        .collect();
    let eps = BOX_SMOOTHING / (h.len() as f64).ln();
    // The log-sum-exp is shifted by the largest plain value, a constant, for range only.
    let top = h.iter().fold(f64::NEG_INFINITY, |m, v| m.max(v.re()));
    let mut sum = S::zero();
    for v in &h {
        sum.add_assign_ref(&((v.clone() - top) * (1.0 / eps)).exp());
    }
    sum.ln() * eps + (top - BOX_SMOOTHING - r)
}
