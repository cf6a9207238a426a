//! Control points of the derivative splines.
//!
//! q' is a clamped quadratic B-spline on knots `[0, 0, 0, h, .., T, T, T]` and q'' a clamped
//! linear one on `[0, 0, h, .., T, T]`; a spline lies in the convex hull of its control points
//! (span-wise: of the active ones), which is how velocity and acceleration bounds are imposed.

use super::ClampedCubic;
use crate::Scalar;

impl ClampedCubic {
    /// Velocity control points `Q_i = 3 (P_{i+1} - P_i) / (t_{i+4} - t_{i+1})`, `i < n + 2`.
    pub fn velocity_ctrl<S: Scalar>(&self, ctrl: &[S], duration: &S) -> Vec<S> {
        self.check_ctrl(ctrl.len());
        let inv_h = S::from_f64(self.n_spans as f64) / duration;
        (0..ctrl.len() - 1)
            .map(|i| {
                let gap = self.unit_knot(i + 4) - self.unit_knot(i + 1);
                (ctrl[i + 1].clone() - &ctrl[i]) * &inv_h * (3.0 / gap)
            })
            .collect()
    }

    /// Acceleration control points `R_i = 2 (Q_{i+1} - Q_i) / (t_{i+4} - t_{i+2})`,
    /// `i < n + 1`, with `Q` the [velocity control points](ClampedCubic::velocity_ctrl).
    pub fn accel_ctrl<S: Scalar>(&self, ctrl: &[S], duration: &S) -> Vec<S> {
        let vel = self.velocity_ctrl(ctrl, duration);
        let inv_h = S::from_f64(self.n_spans as f64) / duration;
        (0..vel.len() - 1)
            .map(|i| {
                let gap = self.unit_knot(i + 4) - self.unit_knot(i + 2);
                (vel[i + 1].clone() - &vel[i]) * &inv_h * (2.0 / gap)
            })
            .collect()
    }
}
