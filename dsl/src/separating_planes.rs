//! The separating planes of a solution, as geometry a user can check or draw: each plane of
//! a shape against a box on each interval, in the world frame (`normal . x = offset`, the box
//! on the side `normal . x <= offset`, the shape's balls at least `min` beyond it).

use crate::nlp::Transcription;
use serde::Serialize;

/// One separating plane on one interval, as optimised.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlaneValue {
    /// Which shape and box: `l_foot / platform, shape 0`.
    pub name: String,
    /// Phase name.
    pub phase: String,
    /// Interval index within the phase.
    pub interval: usize,
    /// Unit normal in the world, pointing away from the box.
    pub normal: [f64; 3],
    /// The plane is `normal . x = offset` (m).
    pub offset: f64,
    /// `|n|` of the plane variables (at most 1; a ball's row is its distance beyond the plane
    /// times this).
    pub norm: f64,
}

/// Every separating plane at `x`, phase by phase, interval by interval; a plane whose
/// variables are all zero (no direction) is left out.
pub fn plane_values(t: &Transcription, x: &[f64]) -> Vec<PlaneValue> {
    let r = &t.resolved;
    let c = &r.clearance;
    let mut out = Vec::new();
    for (j, spans) in t.layout.planes.iter().enumerate() {
        let ids = c.planes_in(j);
        for (k, starts) in spans.iter().enumerate() {
            for (&id, &v) in ids.iter().zip(starts) {
                let b = &c.planes[id].cuboid;
                let p = &x[v..v + 6];
                let n = nalgebra::Vector3::from_fn(|i, _| p[i] - p[i + 3]);
                let norm = n.norm();
                if !(norm > 0.0) {
                    continue;
                }
                let support: f64 = (0..3).map(|i| (p[i] + p[i + 3]) * b.half[i]).sum();
                let world = b.pose.rot * n;
                out.push(PlaneValue {
                    name: c.plane_label(id),
                    phase: r.phases[j].name.clone(),
                    interval: k,
                    normal: std::array::from_fn(|i| world[i] / norm),
                    offset: (support + world.dot(&b.pose.trans)) / norm,
                    norm,
                });
            }
        }
    }
    out
}
