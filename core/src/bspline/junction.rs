//! C2 junction of consecutive phases.
//!
//! At a clamped end, q, q', q'' depend only on the three end control points and on the end
//! knot gaps, which differ with `n` (for `n = 1` the second velocity control point spans the
//! whole phase). The gaps are read from the knot vector, so every `n >= 1` is handled alike.

use super::ClampedCubic;
use crate::Scalar;

impl ClampedCubic {
    /// Knot gaps (in units of `h`) behind the end derivatives at `t = 0`:
    /// `(t_4 - t_1, t_5 - t_2, t_4 - t_2)` for `Q_0`, `Q_1` and `R_0`.
    fn start_gaps(&self) -> (f64, f64, f64) {
        let t = |i| self.unit_knot(i);
        (t(4) - t(1), t(5) - t(2), t(4) - t(2))
    }

    /// Knot gaps (in units of `h`) behind the end derivatives at `t = T`:
    /// `(t_{m+2} - t_{m-1}, t_{m+1} - t_{m-2}, t_{m+1} - t_{m-1})` for `Q_{m-2}`, `Q_{m-3}`
    /// and `R_{m-3}`.
    fn end_gaps(&self) -> (f64, f64, f64) {
        let m = self.n_ctrl();
        let t = |i| self.unit_knot(i);
        (
            t(m + 2) - t(m - 1),
            t(m + 1) - t(m - 2),
            t(m + 1) - t(m - 1),
        )
    }

    /// `[q, q', q'']` at `t = 0` from the first three control points `[P_0, P_1, P_2]`.
    pub fn start_derivs<S: Scalar>(&self, first: &[S; 3], duration: &S) -> [S; 3] {
        let (a, b, c) = self.start_gaps();
        let inv_h = S::from_f64(self.n_spans as f64) / duration;
        let q0 = (first[1].clone() - &first[0]) * &inv_h * (3.0 / a);
        let q1 = (first[2].clone() - &first[1]) * &inv_h * (3.0 / b);
        let acc = (q1 - &q0) * &inv_h * (2.0 / c);
        [first[0].clone(), q0, acc]
    }

    /// `[q, q', q'']` at `t = T` from the last three control points
    /// `[P_{m-3}, P_{m-2}, P_{m-1}]`.
    pub fn end_derivs<S: Scalar>(&self, last: &[S; 3], duration: &S) -> [S; 3] {
        let (a, b, c) = self.end_gaps();
        let inv_h = S::from_f64(self.n_spans as f64) / duration;
        let q_last = (last[2].clone() - &last[1]) * &inv_h * (3.0 / a);
        let q_prev = (last[1].clone() - &last[0]) * &inv_h * (3.0 / b);
        let acc = (q_last.clone() - &q_prev) * &inv_h * (2.0 / c);
        [last[2].clone(), q_last, acc]
    }

    /// First three control points `[P_0, P_1, P_2]` giving `[q, q', q'']` at `t = 0`
    /// (the inverse of [`ClampedCubic::start_derivs`]).
    pub fn start_ctrl<S: Scalar>(&self, derivs: &[S; 3], duration: &S) -> [S; 3] {
        let (a, b, c) = self.start_gaps();
        let h = self.width(duration);
        let p0 = derivs[0].clone();
        let p1 = p0.clone() + derivs[1].clone() * &h * (a / 3.0);
        let q1 = derivs[1].clone() + derivs[2].clone() * &h * (c / 2.0);
        let p2 = p1.clone() + q1 * &h * (b / 3.0);
        [p0, p1, p2]
    }
}

/// First three control points of phase j so that q, q', q'' at its start equal those of
/// phase j-1 at its end, given phase j-1's structure, last three control points and duration,
/// and phase j's structure and duration.
pub fn c2_junction<S: Scalar>(
    prev: &ClampedCubic,
    prev_last: &[S; 3],
    prev_duration: &S,
    next: &ClampedCubic,
    next_duration: &S,
) -> [S; 3] {
    next.start_ctrl(&prev.end_derivs(prev_last, prev_duration), next_duration)
}
