//! Exact extrema of a polynomial on `[-w, w]` via its stationary points.
//!
//! Real roots are isolated recursively without a companion matrix: the roots of `p'`
//! split the interval into pieces on which `p` is monotone, so each piece holds at most one
//! root, present iff the end values differ in sign, and found by safeguarded Newton. This is
//! robust at any degree (no eigenvalue noise, no missed close pairs beyond `f64` resolution).

use super::{horner, scaled_re};
use mcmotion_core::Scalar;

/// Normalised sample points `t` in `[-1, 1]` for [`super::Enclosure::Extrema`]:
/// `[-1, t*_1 < ... < t*_n, +1, +1, ...]`, exactly `K + 1` of them (a single `0` for `K = 0`).
///
/// Interior stationary points are sorted ascending and the padding repeats `+1`, so a
/// stationary point leaving through `+w` turns continuously into a copy of `g(+w)`.
/// Duplicated values are harmless (the same constraint twice); a degree-`K` polynomial has
/// at most `K - 1` stationary points, so the count never overflows.
pub(super) fn sample_points<S: Scalar>(a: &[S], w: &S) -> Vec<f64> {
    let order = a.len() - 1;
    if order == 0 {
        return vec![0.0];
    }
    let c = scaled_re(a, w);
    let mut t = Vec::with_capacity(order + 1);
    t.push(-1.0);
    roots_in(&derivative(&c), -1.0, 1.0, &mut t);
    t.truncate(order); // defensive: at most K - 1 interior points
    t.resize(order + 1, 1.0);
    t
}

/// Adds to each value at an interior stationary point `t0` the term `-g'(t0)^2 / (2 g''(t0))`
/// (in the scalar `S`). It is zero where `g'(t0) = 0`, so values and gradients are unchanged,
/// but its second derivatives are the envelope correction `-g_tp g_tp^T / g_tt` that the
/// moving stationary point `t*(p)` contributes: with it, the Hessian of the value is that of
/// `max_t g(t, p)`, not of `g(t0, p)` at a frozen `t0`. Skipped where `g''(t0)` vanishes.
pub(super) fn second_order_terms<S: Scalar>(a: &[S], w: &S, t: &[f64], out: &mut [S]) {
    let mut wp = S::one();
    let c: Vec<S> = a
        .iter()
        .map(|ai| {
            let ci = ai.mul_ref(&wp);
            wp = wp.mul_ref(w);
            ci
        })
        .collect();
    let size: f64 = c.iter().map(|ci| ci.re().abs()).sum();
    for (tp, o) in t.iter().zip(out.iter_mut()) {
        if tp.abs() >= 1.0 {
            continue;
        }
        let (mut d1, mut d2) = (S::zero(), S::zero());
        for (i, ci) in c.iter().enumerate().skip(1) {
            d1.add_scaled_assign(ci, i as f64 * tp.powi(i as i32 - 1));
            if i >= 2 {
                d2.add_scaled_assign(ci, (i * (i - 1)) as f64 * tp.powi(i as i32 - 2));
            }
        }
        if d2.re().abs() <= 1e-12 * size {
            continue;
        }
        let corr = d1.sq() / (d2 * 2.0);
        *o -= corr;
    }
}

/// Appends to `out` the times `s` in `(-w, w)`, ascending, where `g(s) = sum_i a[i] s^i`
/// has a stationary point at which `g'` changes sign (local extrema) or vanishes exactly at a
/// critical point of `g'`.
pub fn stationary_points(a: &[f64], w: f64, out: &mut Vec<f64>) {
    let start = out.len();
    roots_in(&derivative(&scaled_re(a, &w)), -1.0, 1.0, out);
    for s in &mut out[start..] {
        *s *= w;
    }
}

/// `(max, min)` of `g(s) = sum_i a[i] s^i` over `s` in `[-w, w]`, from the end values and
/// the stationary points (exact up to `f64` rounding; used by tests and the dense verifier).
///
/// # Panics
/// If `a` is empty.
pub fn max_min_on_interval(a: &[f64], w: f64) -> (f64, f64) {
    assert!(!a.is_empty(), "range of a polynomial without coefficients");
    let c = scaled_re(a, &w);
    let mut t = vec![-1.0, 1.0];
    roots_in(&derivative(&c), -1.0, 1.0, &mut t);
    t.iter()
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(hi, lo), &t| {
            let v = horner(&c, t);
            (hi.max(v), lo.min(v))
        })
}

fn derivative(c: &[f64]) -> Vec<f64> {
    c.iter()
        .enumerate()
        .skip(1)
        .map(|(i, ci)| i as f64 * ci)
        .collect()
}

/// Appends, ascending, the roots of `p` in the open interval `(lo, hi)` at which `p` changes
/// sign, plus exact zeros of `p` at its own interior critical points.
fn roots_in(p: &[f64], lo: f64, hi: f64, out: &mut Vec<f64>) {
    // Exact trailing zeros would make the degree (and the recursion) look higher than it is.
    let deg = match p.iter().rposition(|&x| x != 0.0) {
        None | Some(0) => return, // zero or nonzero constant: no isolated roots
        Some(d) => d,
    };
    let p = &p[..=deg];
    if deg == 1 {
        let r = -p[0] / p[1];
        if r > lo && r < hi {
            out.push(r);
        }
        return;
    }
    let dp = derivative(p);
    let mut crit = Vec::with_capacity(deg - 1);
    roots_in(&dp, lo, hi, &mut crit);
    let (mut x0, mut v0) = (lo, horner(p, lo));
    for x1 in crit.into_iter().chain(std::iter::once(hi)) {
        let v1 = horner(p, x1);
        if v0 * v1 < 0.0 {
            out.push(refine(p, &dp, x0, x1, v0));
        }
        if v1 == 0.0 && x1 < hi {
            out.push(x1);
        }
        (x0, v0) = (x1, v1);
    }
}

/// The single root of `p` in `[a, b]` where `p` is monotone and `p(a) = va` has the sign
/// opposite to `p(b)`: Newton steps kept inside the shrinking bracket, bisection otherwise.
fn refine(p: &[f64], dp: &[f64], mut a: f64, mut b: f64, va: f64) -> f64 {
    let neg_at_a = va < 0.0;
    let mut x = 0.5 * (a + b);
    let mut last_step = b - a;
    // Each bisection halves the bracket, so ~64 of them already reach adjacent floats.
    for _ in 0..200 {
        let fx = horner(p, x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == neg_at_a {
            a = x;
        } else {
            b = x;
        }
        let dfx = horner(dp, x);
        let newton = x - fx / dfx;
        // Newton only if it lands inside the bracket and converges at least linearly.
        let next = if newton > a && newton < b && (x - newton).abs() < 0.5 * last_step.abs() {
            newton
        } else {
            0.5 * (a + b)
        };
        last_step = next - x;
        if next == x || (b - a) <= f64::EPSILON * (a.abs() + b.abs()) {
            return next;
        }
        x = next;
    }
    x
}
