//! Knots, span lookup and the f64 reference evaluation (de Boor, Cox-de Boor).
//!
//! These are deliberately the textbook algorithms on the real knot vector, independent of the
//! span matrices, so that they can verify them (and be used by dense f64 verifiers).

use super::ClampedCubic;
use crate::Scalar;

impl ClampedCubic {
    /// Knot `i` (of `0..n+7`) in units of `h`: `clamp(i - 3, 0, n)`.
    pub fn unit_knot(&self, i: usize) -> f64 {
        assert!(i < self.n_spans + 7, "knot index {i} out of range");
        i.saturating_sub(3).min(self.n_spans) as f64
    }

    /// Greville abscissa of control point `i` in units of `h`: the mean of knots `i + 1..=i + 3`.
    /// Control points placed on a line at their abscissae give that line.
    pub fn greville(&self, i: usize) -> f64 {
        (1..4).map(|k| self.unit_knot(i + k)).sum::<f64>() / 3.0
    }

    /// The knot vector for `T = n` (`h = 1`): `[0, 0, 0, 0, 1, .., n-1, n, n, n, n]`.
    pub fn unit_knots(&self) -> Vec<f64> {
        (0..self.n_spans + 7).map(|i| self.unit_knot(i)).collect()
    }

    /// The knot vector `[0, 0, 0, 0, h, .., (n-1) h, T, T, T, T]` (length `n + 7`).
    ///
    /// Inner knots are `h * j`, exactly the values [`ClampedCubic::span_of`] compares with,
    /// and the end knots are `T` itself (not `n h`, which may differ by rounding).
    pub fn knots<S: Scalar>(&self, duration: &S) -> Vec<S> {
        let n = self.n_spans;
        let h = self.width(duration);
        let mut knots = Vec::with_capacity(n + 7);
        knots.extend((0..4).map(|_| S::zero()));
        knots.extend((1..n).map(|j| h.clone() * j as f64));
        knots.extend((0..4).map(|_| duration.clone()));
        knots
    }

    /// Span containing `t`: the largest `k < n` with `k h <= t`.
    ///
    /// Spans are right-open except the last, which is closed at `T`; `t < 0` (or NaN) maps to
    /// span 0 and `t > T` to span `n - 1` (evaluation then extrapolates the end cubics).
    pub fn span_of(&self, t: f64, duration: f64) -> usize {
        let n = self.n_spans;
        if t.is_nan() || t <= 0.0 {
            return 0;
        }
        if t >= duration {
            return n - 1;
        }
        let h = duration / n as f64;
        let mut k = ((t / h).floor() as usize).min(n - 1);
        // The quotient may round across a knot; settle against the knots themselves.
        while k + 1 < n && h * (k + 1) as f64 <= t {
            k += 1;
        }
        while k > 0 && h * k as f64 > t {
            k -= 1;
        }
        k
    }

    /// The 4 basis functions nonzero on the span of `t`: `(k, [N_k(t), .., N_{k+3}(t)])`.
    pub fn basis(&self, duration: f64, t: f64) -> (usize, [f64; 4]) {
        self.basis_deriv(duration, t, 0)
    }

    /// Derivative of order `order` of the 4 active basis functions at `t` (Cox-de Boor
    /// recursion with the derivative formula; zero for `order > 3`).
    ///
    /// At an inner knot the right derivative is returned (spans are right-open), at `T` the
    /// left one.
    pub fn basis_deriv(&self, duration: f64, t: f64, order: usize) -> (usize, [f64; 4]) {
        let knots = self.knots(&duration);
        let k = self.span_of(t, duration);
        let l = k + Self::DEGREE;
        let mut values = [0.0; 4];
        for (j, v) in values.iter_mut().enumerate() {
            *v = cox_de_boor(&knots, l, k + j, Self::DEGREE, order, t);
        }
        (k, values)
    }

    /// Value of the spline with control points `ctrl` (length `n + 3`) at `t` (de Boor).
    pub fn eval(&self, ctrl: &[f64], duration: f64, t: f64) -> f64 {
        self.check_ctrl(ctrl.len());
        de_boor(Self::DEGREE, &self.knots(&duration), ctrl, t)
    }

    /// Derivative of order `order` (0..=3; zero above) of the spline at `t`, from the
    /// Cox-de Boor basis derivatives. Right derivative at inner knots, left one at `T`.
    pub fn eval_deriv(&self, ctrl: &[f64], duration: f64, t: f64, order: usize) -> f64 {
        self.check_ctrl(ctrl.len());
        let (k, b) = self.basis_deriv(duration, t, order);
        b.iter().zip(&ctrl[k..k + 4]).map(|(b, p)| b * p).sum()
    }

    pub(super) fn check_ctrl(&self, len: usize) {
        assert_eq!(
            len,
            self.n_ctrl(),
            "a clamped cubic with {} spans has {} control points",
            self.n_spans,
            self.n_ctrl()
        );
    }
}

/// Derivative of order `r` of the basis function `N_{i,p}` at `t`, where `l` is the index of
/// the knot span holding `t` (so `N_{i,0} = [i == l]`, which fixes the convention at knots).
/// Terms with a zero knot difference vanish (0/0 := 0).
fn cox_de_boor(knots: &[f64], l: usize, i: usize, p: usize, r: usize, t: f64) -> f64 {
    if r > p {
        return 0.0;
    }
    if p == 0 {
        return if i == l { 1.0 } else { 0.0 };
    }
    let d1 = knots[i + p] - knots[i];
    let d2 = knots[i + p + 1] - knots[i + 1];
    let mut v = 0.0;
    if r == 0 {
        if d1 > 0.0 {
            v += (t - knots[i]) / d1 * cox_de_boor(knots, l, i, p - 1, 0, t);
        }
        if d2 > 0.0 {
            v += (knots[i + p + 1] - t) / d2 * cox_de_boor(knots, l, i + 1, p - 1, 0, t);
        }
    } else {
        if d1 > 0.0 {
            v += p as f64 / d1 * cox_de_boor(knots, l, i, p - 1, r - 1, t);
        }
        if d2 > 0.0 {
            v -= p as f64 / d2 * cox_de_boor(knots, l, i + 1, p - 1, r - 1, t);
        }
    }
    v
}

/// Value at `t` of a B-spline of degree `degree` with knot vector `knots`
/// (`knots.len() == ctrl.len() + degree + 1`, nondecreasing) by de Boor's algorithm.
///
/// The span is the last nonempty one starting at or before `t`, so spans are right-open
/// except the last; outside the knot range the end polynomials are extrapolated.
pub fn de_boor(degree: usize, knots: &[f64], ctrl: &[f64], t: f64) -> f64 {
    let p = degree;
    let m = ctrl.len();
    assert!(m > p, "need more than {p} control points, got {m}");
    assert_eq!(
        knots.len(),
        m + p + 1,
        "knot vector length must be n_ctrl + degree + 1"
    );
    let mut l = p;
    for i in p..m {
        if knots[i] <= t && knots[i] < knots[i + 1] {
            l = i;
        }
    }
    let mut d = ctrl[l - p..=l].to_vec();
    for r in 1..=p {
        for j in (r..=p).rev() {
            let lo = knots[j + l - p];
            let hi = knots[j + 1 + l - r];
            let alpha = if hi > lo { (t - lo) / (hi - lo) } else { 0.0 };
            d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
        }
    }
    d[p]
}
