//! Uniform refinement by knot insertion: the same curve on twice the spans.

use super::ClampedCubic;

impl ClampedCubic {
    /// The control points (`2n + 3`) of the curve that `ctrl` (`n + 3`) describes, on a
    /// spline of `2n` spans: every span's midpoint inserted as a knot (Boehm's algorithm), so
    /// the curve, and every derivative, is exactly the same; only its pieces are shorter.
    pub fn refined(&self, ctrl: &[f64]) -> Vec<f64> {
        let p = Self::DEGREE;
        assert_eq!(ctrl.len(), self.n_ctrl(), "control points of {self:?}");
        let mut knots = self.unit_knots();
        let mut pts = ctrl.to_vec();
        for k in 0..self.n_spans() {
            let u = k as f64 + 0.5;
            // The span holding u: knots[s] <= u < knots[s + 1].
            let s = (p..knots.len() - p - 1)
                .rfind(|&i| knots[i] <= u)
                .expect("u inside the knot range");
            let mut next = Vec::with_capacity(pts.len() + 1);
            next.extend_from_slice(&pts[..=s - p]);
            for i in s - p + 1..=s {
                let a = (u - knots[i]) / (knots[i + p] - knots[i]);
                next.push((1.0 - a) * pts[i - 1] + a * pts[i]);
            }
            next.extend_from_slice(&pts[s..]);
            knots.insert(s + 1, u);
            pts = next;
        }
        // The knots are now those of 2n uniform spans, in units of the old span.
        pts
    }
}
