//! From "for all t in the interval" to finite rows: the enclosure of a series on [-w, w].
//!
//! `Bernstein` rows are the Bernstein coefficients shifted by a smooth margin for the
//! truncation error (`|a_K| w^K`, smoothed), so a two-sided bound needs two rows per
//! coefficient. `Extrema` and `Grid` rows are polynomial values, two-sided in one row.

use super::Continuous;
use crate::enclosure::{enclosure_values, Enclosure};
use mcmotion_core::{Jet, Scalar};

/// Smoothing of `|x|` in the margin (`sqrt(x^2 + e^2) - e`), so rows stay differentiable.
const SMOOTHING: f64 = 1e-9;

/// Smooth estimate of the truncation error of an order-`K` series on `[-w, w]`.
pub fn margin<S: Scalar, const K: usize>(g: &Jet<S, K>, w: &S) -> S {
    let x = g.coeff(K).mul_ref(&w.powi(K as i32));
    (x.sq() + SMOOTHING * SMOOTHING).sqrt() - SMOOTHING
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
            let mu = margin(&c.value, w);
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
