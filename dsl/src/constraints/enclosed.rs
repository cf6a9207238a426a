//! From "for all t in the interval" to finite rows: the enclosure of a series on [-w, w].
//!
//! `Bernstein` rows are the Bernstein coefficients `b_i` shifted by a smooth margin `m` for
//! the truncation error (`|a_K| w^K`, smoothed): `b_i + m <= hi` and `b_i - m >= lo`. With
//! one finite bound that is one row per coefficient. With two, the pair is one two-sided row
//! per coefficient and one for the margin, with `c` the bounds' centre and `r` their
//! half-width:
//!
//! ```text
//! -r <= (b_i - c) r / (r - m) <= r,   and   m <= 0.9 r,
//! ```
//!
//! which together say `|b_i - c| <= r - m`, the pair exactly (a margin above `0.9 r` would
//! leave the coefficients a tenth of the band; the bound keeps `r - m` away from 0): `per + 1`
//! rows instead of `2 per` (on HRP-2 the torque rows, the densest of all, 6 per dof and
//! interval instead of 10). The row is linear in the coefficients, with slope `r / (r - m)`,
//! about 1 for a small margin, so Ipopt sees the pair's active side. That holds where the
//! margin's floor (its smoothing width, `SMOOTHING` of the scale) is at most 1e-2 of `r`,
//! which is where the one-row form is used: a contact band's floor is a tenth of the band, the
//! slope then moves by 10 % and more with the margin, and with the band in one row
//! `table_lean` took 226 iterations to another optimum (12.85) against 37 with the band kept
//! in pairs (10.430043; torque rows in one row both times). `Extrema` and `Grid` rows are
//! polynomial values, two-sided in one row.

use super::{Continuous, ContinuousSpec, Row, RowInfo};
pub use crate::enclosure::bound_scale;
use crate::enclosure::{count, enclosure_values, Enclosure, SMOOTHING};
use mcmotion_core::{Jet, Scalar};

/// Smooth upper estimate of the truncation error of an order-`K` series on `[-w, w]`
/// (`|a_K| w^K`), for a quantity whose bounds have magnitude `scale`, at least `floor`: a
/// proved tail of an earlier solve (`Resolved::margin_floor`, 0 where none). The floor is a
/// constant, so it moves the rows without changing their derivatives' form.
pub fn margin<S: Scalar, const K: usize>(g: &Jet<S, K>, w: &S, scale: f64, floor: f64) -> S {
    let x = g.coeff(K).mul_ref(&w.powi(K as i32));
    let e = SMOOTHING * scale;
    // `e * e + 0.0` is `e * e` exactly: without a floor the margin is unchanged to the bit.
    (x.sq() + (e * e + floor * floor)).sqrt()
}

/// Share of the half-width the margin may take where the Bernstein pair is one row per
/// coefficient (module doc).
const MARGIN_SHARE: f64 = 0.9;

/// The one-row form is used where the margin's floor (its smoothing width) is at most this
/// share of the half-width (module doc).
const FLOOR_SHARE: f64 = 1e-2;

/// Half-width `r` of two finite bounds where the Bernstein pair is one row per coefficient and
/// a margin row (module doc): Bernstein mode, `hi > lo` and a margin floor
/// `SMOOTHING * scale <= 1e-2 r`.
fn two_sided(mode: Enclosure, lo: f64, hi: f64, scale: f64) -> Option<f64> {
    let r = 0.5 * (hi - lo);
    let bernstein = matches!(mode, Enclosure::Bernstein);
    (bernstein && lo.is_finite() && hi.is_finite() && SMOOTHING * scale <= FLOOR_SHARE * r)
        .then_some(r)
}

/// The bounds of the rows one continuous quantity with bounds `[lo, hi]`, its margin smoothed
/// at `scale`, yields under `mode` at Taylor order `order`, in row order: Bernstein with two
/// bounds a row per coefficient within `[-r, r]`, then the margin row (module doc); otherwise
/// an upper row per coefficient, then a lower row per coefficient (each side that is finite);
/// Extrema and Grid one two-sided row per value; a quantity with no finite bound yields none.
pub fn enclosure_bounds(
    mode: Enclosure,
    order: usize,
    lo: f64,
    hi: f64,
    scale: f64,
) -> Vec<(f64, f64)> {
    let per = count(mode, order);
    if !lo.is_finite() && !hi.is_finite() {
        return Vec::new();
    }
    if let Some(r) = two_sided(mode, lo, hi, scale) {
        let mut out = vec![(-r, r); per];
        out.push((f64::NEG_INFINITY, MARGIN_SHARE * r));
        return out;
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

/// The declared rows of one continuous quantity on interval `k` of phase `j`, its margin
/// smoothed at [`bound_scale`].
pub fn enclosure_rows(
    mode: Enclosure,
    order: usize,
    c: &ContinuousSpec,
    (j, k): (usize, usize),
) -> Vec<RowInfo> {
    rows_at_scale(mode, order, c, (j, k), bound_scale(c.lower, c.upper))
}

fn rows_at_scale(
    mode: Enclosure,
    order: usize,
    c: &ContinuousSpec,
    (j, k): (usize, usize),
    scale: f64,
) -> Vec<RowInfo> {
    enclosure_bounds(mode, order, c.lower, c.upper, scale)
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
/// ([`enclosure_rows`]), its margin at least `floor`.
pub fn enclosed<S: Scalar, const K: usize>(
    mode: Enclosure,
    c: &Continuous<Jet<S, K>>,
    w: &S,
    (j, k): (usize, usize),
    floor: f64,
    out: &mut Vec<Row<S>>,
) {
    let scale = bound_scale(c.spec.lower, c.spec.upper);
    enclosed_at_scale(mode, c, w, (j, k), (scale, floor), out)
}

/// [`enclosed`] with the margin's smoothing relative to `scale` rather than to the bounds'
/// magnitude (at least 1): for quantities whose bounds are far below 1, as contact bands.
pub fn enclosed_at_scale<S: Scalar, const K: usize>(
    mode: Enclosure,
    c: &Continuous<Jet<S, K>>,
    w: &S,
    (j, k): (usize, usize),
    (scale, floor): (f64, f64),
    out: &mut Vec<Row<S>>,
) {
    let (lo, hi) = (c.spec.lower, c.spec.upper);
    let infos = rows_at_scale(mode, K, &c.spec, (j, k), scale);
    if infos.is_empty() {
        return;
    }
    let coeffs: Vec<S> = c.value.iter().cloned().collect();
    let mut vals = Vec::with_capacity(K + 1);
    enclosure_values(mode, &coeffs, w, &mut vals);
    let values: Vec<S> = match (mode, two_sided(mode, lo, hi, scale)) {
        (_, Some(r)) => {
            let centre = 0.5 * (hi + lo);
            let mu = margin(&c.value, w, scale, floor);
            let slope = S::from_f64(r) / (S::from_f64(r) - &mu);
            let mut values: Vec<S> = vals.into_iter().map(|b| (b - centre) * &slope).collect();
            values.push(mu);
            values
        }
        (Enclosure::Bernstein, None) => {
            let mu = margin(&c.value, w, scale, floor);
            let mut values = Vec::with_capacity(infos.len());
            if hi.is_finite() {
                values.extend(vals.iter().map(|v| v.clone() + &mu));
            }
            if lo.is_finite() {
                values.extend(vals.into_iter().map(|v| v - &mu));
            }
            values
        }
        (Enclosure::Extrema | Enclosure::Grid(_), None) => vals,
    };
    out.extend(
        values
            .into_iter()
            .zip(infos)
            .map(|(value, info)| Row { info, value }),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::Family;

    /// Whether the paired rows `b_i + m <= hi`, `b_i - m >= lo` of a series hold (from its
    /// Bernstein values and margin directly), and the margin.
    fn pair_holds(g: &Jet<f64, 4>, w: f64, lo: f64, hi: f64) -> (bool, f64) {
        let a: Vec<f64> = g.iter().copied().collect();
        let mut b = Vec::new();
        enclosure_values(Enclosure::Bernstein, &a, &w, &mut b);
        let m = margin(g, &w, bound_scale(lo, hi), 0.0);
        (b.iter().all(|v| v + m <= hi && v - m >= lo), m)
    }

    /// With two finite bounds, the one-row-per-coefficient form and its margin row hold
    /// exactly when the pair of rows does and the margin is within its share of the band,
    /// over random series straddling every case (inside, over either bound, a margin wider
    /// than the band).
    #[test]
    fn two_sided_rows_hold_exactly_when_the_pair_does() {
        let mut s = 7u64;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (lo, hi) = (-30.0, 150.0);
        let spec = ContinuousSpec {
            family: Family::Torque,
            item: 0,
            lower: lo,
            upper: hi,
        };
        let (mut holds, mut fails) = (0, 0);
        for case in 0..4000 {
            let spread = [10.0, 100.0, 400.0][case % 3];
            let g: Jet<f64, 4> = Jet::from_fn(|i| 60.0 + spread * next() / (i + 1) as f64);
            let w = 0.05 + 0.5 * next().abs();
            let mut rows = Vec::new();
            enclosed(
                Enclosure::Bernstein,
                &spec.with(g),
                &w,
                (0, 0),
                0.0,
                &mut rows,
            );
            assert_eq!(rows.len(), 6);
            let declared = enclosure_bounds(Enclosure::Bernstein, 4, lo, hi, bound_scale(lo, hi));
            assert_eq!(rows.len(), declared.len());
            let rows_hold = rows
                .iter()
                .all(|r| r.value <= r.info.upper && r.value >= r.info.lower);
            let (pair, m) = pair_holds(&g, w, lo, hi);
            let share = m <= MARGIN_SHARE * 0.5 * (hi - lo);
            assert_eq!(rows_hold, pair && share, "case {case}: {g:?}, w {w}");
            if rows_hold {
                holds += 1;
            } else {
                fails += 1;
            }
        }
        assert!(holds > 400 && fails > 400, "{holds} hold, {fails} fail");
    }

    /// One finite bound keeps one row per coefficient; two equal bounds, or a margin floor wide
    /// against the band, keep the pair.
    #[test]
    fn one_sided_and_degenerate_bounds_keep_a_row_per_side() {
        let inf = f64::INFINITY;
        let b =
            |lo: f64, hi: f64, scale: f64| enclosure_bounds(Enclosure::Bernstein, 4, lo, hi, scale);
        assert_eq!(b(-inf, 2.0, 2.0).len(), 5);
        assert_eq!(b(1.0, 1.0, 1.0).len(), 10);
        let mut two = vec![(-2.0, 2.0); 5];
        two.push((-inf, 1.8));
        assert_eq!(b(-1.0, 3.0, 3.0), two);
        // A margin floor above 1e-2 of the half-width (a contact band: 1e-4 in 1e-3) keeps the
        // pair.
        assert_eq!(b(-1e-3, 1e-3, 0.1).len(), 10);
        assert_eq!(b(-1e-3, 1e-3, 1e-3).len(), 6);
        assert_eq!(
            enclosure_bounds(Enclosure::Extrema, 4, -1.0, 3.0, 3.0).len(),
            5
        );
    }

    /// A floor raises the margin to at least itself and leaves a larger margin nearly as it
    /// was; without one (0) the margin is the same to the bit.
    #[test]
    fn a_margin_floor_is_a_least_margin() {
        let g: Jet<f64, 4> = Jet::from_fn(|i| [3.0, -1.0, 0.5, 2.0, 40.0][i]);
        let (w, scale) = (0.1, 150.0);
        let plain = margin(&g, &w, scale, 0.0);
        let e = SMOOTHING * scale;
        assert_eq!(plain, ((40.0f64 * 1e-4).powi(2) + e * e).sqrt());
        let floored = margin(&g, &w, scale, 0.05);
        assert!(
            floored >= 0.05 && floored < 0.05 + plain,
            "{plain} {floored}"
        );
        let low = margin(&g, &w, scale, 1e-6);
        assert!(low >= plain && low - plain < 1e-9, "{plain} {low}");
    }
}
