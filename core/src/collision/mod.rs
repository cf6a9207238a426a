//! Collision geometry for clearance rows: every robot shape as a set of balls, every obstacle
//! as a box, and the rows between them generic over [`Scalar`](crate::Scalar), so one formula
//! runs on duals (gradients), on jets (a whole interval) and on the recording scalar
//! (Hessians); the verifier samples the same ball-ball distance and the exact ball-box
//! distance in `f64`.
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
//! **A distance from a ball to a box** (an obstacle, or a surface's extent) is bounded by a
//! separating plane, exactly. With `p` the ball's centre in the box frame and `e` the box's
//! half extents, support-function duality gives the distance of `p` from the box outside it:
//! `d(p) = max over |n| <= 1 of [ n . p - sum_i |n_i| e_i ]` (the maximum is the unit vector
//! from the nearest point; inside the box the maximum is 0). Writing `n = n+ - n-` with
//! `n+, n- >= 0` (6 variables, `|n_i| <= n+_i + n-_i`), the row
//! `g(t) = n . p(t) - sum_i (n+_i + n-_i) e_i - R >= min` ([`ball_plane`]), with the norm row
//! `|n+ - n-|^2 <= 1` ([`plane_norm`]) and bounds `0 <= n+, n- <= 1`, implies
//! `d(p(t)) - R >= min` at every `t` where it holds: no smoothing, nothing lost. Conversely, a
//! motion with clearance `min` admits such variables whenever one fixed plane has every ball
//! on its far side, `min` clear of it, over the whole interval (the planes are per interval,
//! so they turn from one interval to the next): the only conservatism is a path that wraps
//! around an edge or corner of the box within one interval, or a cover whose balls no single
//! plane separates from the box (a shorter interval helps the first).
//! The row is linear in the ball centre, so its Taylor series in time converges as far as the
//! kinematics' does (no feature switch inside it), and bilinear in (plane, centre): analytic,
//! with exact gradients and Hessians. One plane (its 6 variables) is shared by every ball of
//! one link's cover against one box on one interval, since a capsule's or a box's cover is
//! separated from a box by one plane whenever their hulls are disjoint. [`ball_box`] is the
//! exact signed distance (`|max(|p| - e, 0)| - R` outside, `max_i (|p_i| - e_i) - R` inside),
//! what the verifier samples; [`initial_plane`] picks a start among the 26 support directions
//! and the nearest-point directions.

pub mod cover;
pub mod distance;

pub use cover::{cover, Ball};
pub use distance::{
    ball_ball, ball_box, ball_plane, initial_plane, nearest_direction, plane_norm, plane_of, Cuboid,
};

#[cfg(test)]
mod tests;
