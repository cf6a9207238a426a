//! From "for all t in the interval" to finite rows: the enclosure of a series on [-w, w].
//!
//! `Bernstein` rows are the Bernstein coefficients shifted by a smooth margin for the
//! truncation error (`|a_K| w^K`, smoothed), so a two-sided bound needs two rows per
//! coefficient. `Extrema` and `Grid` rows are polynomial values, two-sided in one row.

use super::Continuous;
use crate::enclosure::{enclosure_values, Enclosure};
use mcmotion_core::{Jet, Scalar};

/// Relative width of the smoothing of `|x|` in the margin. The margin is
/// `sqrt(x^2 + e^2) >= |x|` with `e = SMOOTHING * scale`: always conservative, and its
/// curvature (`1 / e`) stays moderate so quasi-Newton updates are not thrown off where the
/// top coefficient changes sign.
const SMOOTHING: f64 = 1e-3;

/// Smooth upper estimate of the truncation error of an order-`K` series on `[-w, w]`
/// (`|a_K| w^K`), for a quantity whose bounds have magnitude `scale`.
pub fn margin<S: Scalar, const K: usize>(g: &Jet<S, K>, w: &S, scale: f64) -> S {
    let x = g.coeff(K).mul_ref(&w.powi(K as i32));
    let e = SMOOTHING * scale;
    (x.sq() + e * e).sqrt()
}

/// Appends the rows `(value, lower, upper)` of one continuous quantity.
pub fn enclosed<S: Scalar, const K: usize>(
    mode: Enclosure,
    c: &Continuous<Jet<S, K>>,
    w: &S,
    out: &mut Vec<(S, f64, f64)>,
) {
    let (lo, hi) = (c.lower, c.upper);
    if !lo.is_finite() && !hi.is_finite() {
        return;
    }
    let coeffs: Vec<S> = c.value.iter().cloned().collect();
    let mut vals = Vec::with_capacity(K + 1);
    enclosure_values(mode, &coeffs, w, &mut vals);
    match mode {
        Enclosure::Bernstein => {
            let scale = [lo, hi]
                .iter()
                .filter(|b| b.is_finite())
                .fold(1.0f64, |m, b| m.max(b.abs()));
            let mu = margin(&c.value, w, scale);
            if hi.is_finite() {
                for v in &vals {
                    out.push((v.clone() + &mu, f64::NEG_INFINITY, hi));
                }
            }
            if lo.is_finite() {
                for v in vals {
                    out.push((v - &mu, lo, f64::INFINITY));
                }
            }
        }
        Enclosure::Extrema | Enclosure::Grid(_) => {
            out.extend(vals.into_iter().map(|v| (v, lo, hi)));
        }
    }
}
