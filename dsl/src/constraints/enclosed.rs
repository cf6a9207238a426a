//! From "for all t in the interval" to finite rows: the enclosure of a series on [-w, w].
//!
//! `Bernstein` rows are the Bernstein coefficients shifted by a smooth margin for the
//! truncation error (`|a_K| w^K`, smoothed), so a two-sided bound needs two rows per
//! coefficient. `Extrema` and `Grid` rows are polynomial values, two-sided in one row.

use super::{Continuous, ContinuousSpec, Row, RowInfo};
use crate::enclosure::{count, enclosure_values, Enclosure};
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

/// The bounds of the rows one continuous quantity with bounds `[lo, hi]` yields under `mode`
/// at Taylor order `order`, in row order: Bernstein gives an upper row per coefficient, then
/// a lower row per coefficient (each side that is finite); Extrema and Grid one two-sided
/// row per value; a quantity with no finite bound yields none.
pub fn enclosure_bounds(mode: Enclosure, order: usize, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let per = count(mode, order);
    if !lo.is_finite() && !hi.is_finite() {
        return Vec::new();
    }
    match mode {
        Enclosure::Bernstein => {
            let mut out = Vec::with_capacity(2 * per);
            if hi.is_finite() {
                out.extend(std::iter::repeat_n((f64::NEG_INFINITY, hi), per));
            }
            if lo.is_finite() {
                out.extend(std::iter::repeat_n((lo, f64::INFINITY), per));
            }
            out
        }
        Enclosure::Extrema | Enclosure::Grid(_) => vec![(lo, hi); per],
    }
}

/// The declared rows of one continuous quantity on interval `k` of phase `j`.
pub fn enclosure_rows(
    mode: Enclosure,
    order: usize,
    c: &ContinuousSpec,
    (j, k): (usize, usize),
) -> Vec<RowInfo> {
    enclosure_bounds(mode, order, c.lower, c.upper)
        .into_iter()
        .enumerate()
        .map(|(index, (lower, upper))| RowInfo {
            family: c.family,
            phase: j,
            interval: Some(k),
            item: c.item,
            index,
            lower,
            upper,
            subtract: None,
        })
        .collect()
}

/// Appends the rows of one continuous quantity on interval `k` of phase `j`
/// ([`enclosure_rows`]).
pub fn enclosed<S: Scalar, const K: usize>(
    mode: Enclosure,
    c: &Continuous<Jet<S, K>>,
    w: &S,
    (j, k): (usize, usize),
    out: &mut Vec<Row<S>>,
) {
    let scale = [c.spec.lower, c.spec.upper]
        .iter()
        .filter(|b| b.is_finite())
        .fold(1.0f64, |m, b| m.max(b.abs()));
    enclosed_at_scale(mode, c, w, (j, k), scale, out)
}

/// [`enclosed`] with the margin's smoothing relative to `scale` rather than to the bounds'
/// magnitude (at least 1): for quantities whose bounds are far below 1, as contact bands.
pub fn enclosed_at_scale<S: Scalar, const K: usize>(
    mode: Enclosure,
    c: &Continuous<Jet<S, K>>,
    w: &S,
    (j, k): (usize, usize),
    scale: f64,
    out: &mut Vec<Row<S>>,
) {
    let (lo, hi) = (c.spec.lower, c.spec.upper);
    let infos = enclosure_rows(mode, K, &c.spec, (j, k));
    if infos.is_empty() {
        return;
    }
    let coeffs: Vec<S> = c.value.iter().cloned().collect();
    let mut vals = Vec::with_capacity(K + 1);
    enclosure_values(mode, &coeffs, w, &mut vals);
    let values: Vec<S> = match mode {
        Enclosure::Bernstein => {
            let mu = margin(&c.value, w, scale);
            let mut values = Vec::with_capacity(infos.len());
            if hi.is_finite() {
                values.extend(vals.iter().map(|v| v.clone() + &mu));
            }
            if lo.is_finite() {
                values.extend(vals.into_iter().map(|v| v - &mu));
            }
            values
        }
        Enclosure::Extrema | Enclosure::Grid(_) => vals,
    };
    out.extend(
        values
            .into_iter()
            .zip(infos)
            .map(|(value, info)| Row { info, value }),
    );
}
