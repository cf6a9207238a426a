//! Collision geometry for clearance rows: every robot shape as a set of balls, every obstacle
//! as a box, and distances between them generic over [`Scalar`](crate::Scalar), so one
//! formula runs on `f64` (the verifier), on duals (gradients), on jets (a whole interval) and
//! on the recording scalar (Hessians).
//!
//! ## Formulation
//!
//! **Robot shapes are covered by balls** ([`cover()`]). A sphere is itself. A capsule of radius
//! `r` and axis length `L` becomes a chain of `n = ceil(L / (r / sqrt 2)) + 1` balls centred
//! on its axis at spacing `s = L / (n - 1) <= r / sqrt 2`, of radius `R = sqrt(r^2 + s^2 / 4)`
//! (`<= 1.061 r`): every point of the capsule is within `R` of a centre (its nearest axis
//! point is within `s / 2` of one, at a right angle). A cylinder is taken as the capsule of
//! the same radius and length, which encloses it. A box is cut into at most 4 cells per axis
//! (cells about as long as its shortest edge), each covered by the ball through its corners.
//! Every cover encloses its shape, so a distance to the cover is at most the distance to the
//! shape: clearance for the cover is conservative, by at most `R - r` for a capsule
//! (`0.061 r`), plus `r` beyond a cylinder's flat ends, and half a cell's diagonal less half
//! the box's shortest edge for a box.
//!
//! **A distance between two shapes of the robot** is the smallest distance between a ball of
//! one and a ball of the other, `|c_a - c_b| - R_a - R_b` (less at most 1 nm, so that it is
//! analytic where the centres meet too). The smallest is not smooth, but `min_i d_i >= d_min`
//! is the conjunction of `d_i >= d_min`: each ball pair is its own constraint, so nothing is
//! smoothed.
//!
//! **A distance from a ball to a box** (an obstacle, or a surface's extent) uses the box's
//! support planes in the 26 directions `n = m / |m|`, `m` in `{-1, 0, 1}^3 \ 0` (6 faces, 12
//! edges, 8 corners): with `p` the centre in the box frame and `e` the half extents,
//! `h_n(p) = n . p - sum_i |n_i| e_i` is the signed distance to the half space that holds
//! the box, so `h_n(p) <= d(p)`, the true signed distance. The largest `h_n` is exact inside
//! the box and in the regions facing a face; facing an edge or a corner it is at least
//! `kappa d(p)` with `kappa = 0.8867` (the smallest, over unit vectors `u`, of the largest
//! `n . u`; 0.924 facing an edge). The largest is smoothed by a log-sum-exp at temperature
//! `eps = BOX_SMOOTHING / ln 26`, shifted down by its worst excess:
//! `d~(p) = eps ln sum_n exp(h_n(p) / eps) - BOX_SMOOTHING`, so that
//! `max_n h_n - BOX_SMOOTHING <= d~ <= max_n h_n`, and altogether
//! `min(d, kappa d) - BOX_SMOOTHING <= d~(p) <= d(p)`: a smooth (analytic) lower bound of the
//! signed distance, within `BOX_SMOOTHING` (1 cm) of it inside and facing a face. The ball's
//! distance is `d~(p) - R`.
//!
//! **Limits of the smoothing.** The log-sum-exp is analytic, but near a change of the nearest
//! feature (a foot passing over an edge) its Taylor series in time converges only within
//! about `pi eps / |rate of change of h_n - h_m|` (about 10 ms at 1 m/s): there, on longer
//! intervals, the Bernstein margin (an estimate) can miss, and the dense verifier, which
//! samples the same `d~` in `f64`, is the proof, as for every family.

pub mod cover;
pub mod distance;

pub use cover::{cover, Ball};
pub use distance::{ball_ball, ball_box, Cuboid, BOX_SMOOTHING, KAPPA};

#[cfg(test)]
mod tests;
