//! Balls that enclose a link's collision primitive (see the [module header](super)).

use crate::model::{Geometry, Placement};
use nalgebra::Vector3;

/// A ball fixed to a link: centre in the link frame, radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball {
    /// Centre in the link frame (m).
    pub center: Vector3<f64>,
    /// Radius (m).
    pub radius: f64,
}

/// Most cells per axis of a box's cover.
const BOX_CELLS: f64 = 4.0;

/// Balls whose union encloses `geometry` placed at `origin` (the `<origin>` of a collision
/// element, in the link frame); `None` for a mesh, which needs a declared shape.
pub fn cover(geometry: &Geometry, origin: &Placement) -> Option<Vec<Ball>> {
    let local: Vec<(Vector3<f64>, f64)> = match *geometry {
        Geometry::Sphere { radius } => vec![(Vector3::zeros(), radius)],
        Geometry::Capsule { radius, length } | Geometry::Cylinder { radius, length } => {
            chain(radius, length)
        }
        Geometry::Box { size } => grid(size),
        Geometry::Mesh { .. } => return None,
    };
    Some(
        local
            .into_iter()
            .map(|(c, radius)| Ball {
                center: origin.rot * c + origin.trans,
                radius,
            })
            .collect(),
    )
}

/// Balls on the z axis covering a capsule of radius `r` and axis length `l`.
fn chain(r: f64, l: f64) -> Vec<(Vector3<f64>, f64)> {
    if l <= 0.0 {
        return vec![(Vector3::zeros(), r)];
    }
    let n = (l / (r / std::f64::consts::SQRT_2)).ceil().max(1.0) as usize + 1;
    let s = l / (n - 1) as f64;
    let radius = (r * r + s * s / 4.0).sqrt();
    (0..n)
        .map(|i| (Vector3::new(0.0, 0.0, -l / 2.0 + s * i as f64), radius))
        .collect()
}

/// Balls through the corners of the cells of a box of edge lengths `size`.
fn grid(size: [f64; 3]) -> Vec<(Vector3<f64>, f64)> {
    let longest = size.iter().fold(0.0f64, |m, v| m.max(*v));
    let cell = size
        .iter()
        .fold(f64::INFINITY, |m, v| m.min(*v))
        .max(longest / BOX_CELLS);
    let n: [usize; 3] = std::array::from_fn(|i| ((size[i] / cell).ceil() as usize).max(1));
    let a: [f64; 3] = std::array::from_fn(|i| size[i] / n[i] as f64);
    let radius = 0.5 * (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let at = |i: usize, k: usize| -size[i] / 2.0 + a[i] * (k as f64 + 0.5);
    let mut out = Vec::with_capacity(n[0] * n[1] * n[2]);
    for x in 0..n[0] {
        for y in 0..n[1] {
            for z in 0..n[2] {
                out.push((Vector3::new(at(0, x), at(1, y), at(2, z)), radius));
            }
        }
    }
    out
}
