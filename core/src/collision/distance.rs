//! Distances between balls and boxes, generic over the scalar (see the [module
//! header](super) for the formulation): ball-ball, the exact ball-box distance, and the
//! separating-plane row that bounds it from below.

use crate::model::Placement;
use crate::spatial::Vec3;
use crate::Scalar;
use nalgebra::Vector3;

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

/// A world point in the box frame (relative to the box centre).
fn in_box_frame<S: Scalar>(c: &Vec3<S>, b: &Cuboid) -> Vec3<S> {
    c.sub(&Vec3::from_f64(&b.pose.trans))
        .rotated_by_f64(&b.pose.rot.transpose())
}

/// The exact signed distance from a ball (centre `c` in the world, radius `r`) to a box:
/// `|max(|p| - e, 0)| - r` outside, `max_i (|p_i| - e_i) - r` inside (`p` the centre in the box
/// frame, `e` the half extents). Exact in value; not smooth where the nearest feature changes
/// (the verifier's measure; rows use [`ball_plane`]).
pub fn ball_box<S: Scalar>(c: &Vec3<S>, r: f64, b: &Cuboid) -> S {
    let p = in_box_frame(c, b);
    let q: [S; 3] = std::array::from_fn(|i| {
        let v = &p.0[i];
        let abs = if v.re() < 0.0 { -v.clone() } else { v.clone() };
        abs - b.half[i]
    });
    if q.iter().all(|v| v.re() <= 0.0) {
        let deepest = (0..3)
            .max_by(|&a, &z| q[a].re().total_cmp(&q[z].re()))
            .expect("three axes");
        return q[deepest].clone() - r;
    }
    let mut s = S::zero();
    for v in q.iter().filter(|v| v.re() > 0.0) {
        s.add_mul_assign(v, v);
    }
    s.sqrt() - r
}

/// The separating-plane row of a ball against a box: with `plane = [n+; n-]` (box frame,
/// `n = n+ - n-`), `n . p - sum_i (n+_i + n-_i) e_i - r`, `p` the centre in the box frame.
/// Whenever `|n| <= 1` and `n+, n- >= 0` it is at most the ball's distance from the box
/// (support-function duality, [module header](super)); at the nearest-point direction it is
/// equal outside the box. Linear in the centre, bilinear in (plane, centre).
pub fn ball_plane<S: Scalar>(c: &Vec3<S>, r: f64, b: &Cuboid, plane: &[S; 6]) -> S {
    let p = in_box_frame(c, b);
    let mut v = S::from_f64(-r);
    for i in 0..3 {
        let n = plane[i].clone() - &plane[i + 3];
        v.add_mul_assign(&n, &p.0[i]);
        let both = plane[i].clone() + &plane[i + 3];
        v -= both * b.half[i];
    }
    v
}

/// `|n+ - n-|^2` of a plane's variables (the norm row, at most 1).
pub fn plane_norm<S: Scalar>(plane: &[S; 6]) -> S {
    let mut s = S::zero();
    for i in 0..3 {
        let n = plane[i].clone() - &plane[i + 3];
        s.add_mul_assign(&n, &n);
    }
    s
}

/// A unit direction (box frame) split into the plane variables `[n+; n-]`.
pub fn plane_of(n: &Vector3<f64>) -> [f64; 6] {
    std::array::from_fn(|i| {
        if i < 3 {
            n[i].max(0.0)
        } else {
            (-n[i - 3]).max(0.0)
        }
    })
}

/// The direction (box frame, unit) from the box's nearest point to the world point `c`, or
/// `None` inside the box.
pub fn nearest_direction(c: &Vector3<f64>, b: &Cuboid) -> Option<Vector3<f64>> {
    let p = b.pose.rot.transpose() * (c - b.pose.trans);
    let d = Vector3::from_fn(|i, _| p[i] - p[i].clamp(-b.half[i], b.half[i]));
    let l = d.norm();
    (l > 0.0).then(|| d / l)
}

/// The 26 support directions `m / |m|`, `m` in `{-1, 0, 1}^3 \ 0` (faces, edges, corners).
fn support_directions() -> impl Iterator<Item = Vector3<f64>> {
    (0..27).filter(|&i| i != 13).map(|i| {
        Vector3::new(
            (i / 9) as f64 - 1.0,
            ((i / 3) % 3) as f64 - 1.0,
            (i % 3) as f64 - 1.0,
        )
        .normalize()
    })
}

/// A starting plane for balls (world centres, radii) against a box: among the 26 support
/// directions and the nearest-point direction from the box to each of `towards`, the unit
/// direction whose smallest [`ball_plane`] row over the balls is largest, as `[n+; n-]`.
pub fn initial_plane(
    balls: &[(Vector3<f64>, f64)],
    towards: &[Vector3<f64>],
    b: &Cuboid,
) -> [f64; 6] {
    let row = |plane: &[f64; 6]| {
        balls
            .iter()
            .map(|(c, r)| ball_plane(&Vec3([c.x, c.y, c.z]), *r, b, plane))
            .fold(f64::INFINITY, f64::min)
    };
    let mut best = (f64::NEG_INFINITY, [0.0; 6]);
    let nearest = towards.iter().filter_map(|c| nearest_direction(c, b));
    for n in nearest.chain(support_directions()) {
        let plane = plane_of(&n);
        let v = row(&plane);
        if v > best.0 {
            best = (v, plane);
        }
    }
    best.1
}
