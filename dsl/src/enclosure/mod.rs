//! Finite enclosures of "lo <= g(s) <= hi for every s in [-w, w]".
//!
//! On each time interval a constrained quantity is a polynomial in local time around the
//! interval midpoint, `g(s) = sum_{i=0..=K} a_i s^i` for `s` in `[-w, w]`, whose coefficients
//! `a_i` and half-width `w` are [`Scalar`]s carrying gradients. The semi-infinite constraint is
//! replaced by a fixed number ([`count`]) of smooth values `c_k(a, w)`, each to be kept in
//! `[lo, hi]`, chosen by an [`Enclosure`] mode:
//!
//! - [`Enclosure::Bernstein`] (default): the `K + 1` Bernstein coefficients on `[-w, w]`. The
//!   polynomial lies in their convex hull, so keeping them in `[lo, hi]` is *sufficient*;
//!   they are linear in the `a_i` for a given `w`.
//! - [`Enclosure::Extrema`]: the values at both ends and at the stationary points inside,
//!   i.e. exactly the maximum and minimum (necessary and sufficient), padded to `K + 1`.
//! - [`Enclosure::Grid`]: values at uniformly spaced samples (non-guaranteed baseline).
//!
//! All three are computed in the normalised time `t = s / w` in `[-1, 1]` on the scaled
//! coefficients `a_i w^i`, which keeps root finding well conditioned and lets every mode share
//! one generic kernel: `c_p = sum_i W[p][i] (a_i w^i)` with an `f64` weight matrix `W`.
//!
//! The polynomial is a truncated Taylor series; the constraint layer adds a smooth margin for
//! the omitted tail (`constraints::margin`). That is an estimate only: the verifier checks the
//! true trajectory at samples, and its proof (`check/proved.rs`) bounds it over every t.

mod bernstein;
mod extrema;
mod grid;
#[cfg(test)]
mod tests;

pub use bernstein::{bernstein_matrix, MAX_BERNSTEIN_ORDER};
pub use extrema::{max_min_on_interval, stationary_points};
pub use grid::grid_fraction;

use mcmotion_core::Scalar;

/// Relative width of the smoothing of `|x|` in the Bernstein rows' margin
/// (`constraints::margin`). The margin is `sqrt(x^2 + e^2) >= |x|` with
/// `e = SMOOTHING * scale`: always conservative, and its curvature (`1 / e`) stays moderate
/// so quasi-Newton updates are not thrown off where the top coefficient changes sign.
pub const SMOOTHING: f64 = 1e-3;

/// The scale a quantity's margin is smoothed at: its largest finite bound, at least 1.
pub fn bound_scale(lo: f64, hi: f64) -> f64 {
    [lo, hi]
        .iter()
        .filter(|b| b.is_finite())
        .fold(1.0f64, |m, b| m.max(b.abs()))
}

/// The least margin Bernstein rows keep from the bounds `[lo, hi]` at every instant
/// ([`SMOOTHING`] at [`bound_scale`]), whatever the series.
pub fn least_margin(lo: f64, hi: f64) -> f64 {
    SMOOTHING * bound_scale(lo, hi)
}

/// How a polynomial's range over `[-w, w]` is turned into finitely many constraint values.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Enclosure {
    /// Bernstein coefficients of degree `K` on `[-w, w]`: `K + 1` values, guaranteed
    /// (sufficient) enclosure, smooth and linear in the coefficients.
    #[default]
    Bernstein,
    /// Values at `-w`, `+w` and the stationary points inside: `K + 1` values whose max/min are
    /// the polynomial's exact max/min (slots past the stationary points repeat `g(+w)`).
    Extrema,
    /// Values at `k` uniformly spaced times including both ends (`k = 1`: the midpoint only).
    /// Not guaranteed: violations can hide between samples.
    Grid(usize),
}

/// Number of values [`enclosure_values`] produces for a polynomial of degree `order`
/// (`order + 1` coefficients). Fixed for a given mode and order, as Ipopt requires.
pub fn count(mode: Enclosure, order: usize) -> usize {
    match mode {
        Enclosure::Bernstein | Enclosure::Extrema => order + 1,
        Enclosure::Grid(k) => k,
    }
}

/// Writes into `out` (cleared first) the [`count`]`(mode, a.len() - 1)` enclosure values of
/// `g(s) = sum_i a[i] s^i` on `[-w, w]`; keeping each in `[lo, hi]` encodes the constraint.
///
/// Gradients are exact: Bernstein and Grid values are linear in `a_i w^i`; Extrema values are
/// evaluated at `f64` stationary points treated as constants, which is exact to first order
/// because `g'(s*) = 0` there (envelope theorem), plus a term that vanishes with `g'` and
/// makes second derivatives exact too (see `extrema::second_order_terms`).
///
/// # Panics
/// If `a` is empty, for `Grid(0)`, or for Bernstein above [`MAX_BERNSTEIN_ORDER`].
pub fn enclosure_values<S: Scalar>(mode: Enclosure, a: &[S], w: &S, out: &mut Vec<S>) {
    assert!(
        !a.is_empty(),
        "enclosure of a polynomial without coefficients"
    );
    let order = a.len() - 1;
    match mode {
        Enclosure::Bernstein => {
            let m = bernstein::cached(order);
            combine(a, w, order + 1, |j, i| m[j * (order + 1) + i], out);
        }
        Enclosure::Extrema => {
            let t = extrema::sample_points(a, w);
            debug_assert_eq!(t.len(), order + 1);
            combine(a, w, t.len(), |p, i| t[p].powi(i as i32), out);
            extrema::second_order_terms(a, w, &t, out);
        }
        Enclosure::Grid(k) => {
            assert!(k >= 1, "Grid(0) would drop the constraint");
            combine(a, w, k, |p, i| grid_fraction(k, p).powi(i as i32), out);
        }
    }
}

/// `sum_i a[i] s^i` by Horner's rule (zero for an empty slice).
pub fn eval_poly<S: Scalar>(a: &[S], s: &S) -> S {
    let mut it = a.iter().rev();
    let Some(last) = it.next() else {
        return S::zero();
    };
    let mut acc = last.clone();
    for ai in it {
        acc = acc.mul_ref(s) + ai;
    }
    acc
}

/// Horner on plain `f64` coefficients (the root finder's and verifier's workhorse).
pub(crate) fn horner(c: &[f64], t: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * t + ci)
}

/// Scaled `f64` coefficients `a_i.re() * w.re()^i` of the polynomial in `t = s / w`.
pub(crate) fn scaled_re<S: Scalar>(a: &[S], w: &S) -> Vec<f64> {
    let w = w.re();
    let mut wp = 1.0;
    a.iter()
        .map(|ai| {
            let c = ai.re() * wp;
            wp *= w;
            c
        })
        .collect()
}

/// `out[p] = sum_i weight(p, i) * (a_i w^i)` for `p < n`: one scalar product per coefficient,
/// then only fused `f64`-scaled accumulations (no temporaries for heap duals).
fn combine<S: Scalar>(
    a: &[S],
    w: &S,
    n: usize,
    weight: impl Fn(usize, usize) -> f64,
    out: &mut Vec<S>,
) {
    out.clear();
    out.resize(n, S::zero());
    let mut wp: Option<S> = None; // w^i, None standing for w^0 = 1
    for (i, ai) in a.iter().enumerate() {
        let scaled = match &wp {
            None => ai.clone(),
            Some(wp) => ai.mul_ref(wp),
        };
        for (p, o) in out.iter_mut().enumerate() {
            let k = weight(p, i);
            if k != 0.0 {
                o.add_scaled_assign(&scaled, k);
            }
        }
        if i + 1 < a.len() {
            wp = Some(match wp {
                None => w.clone(),
                Some(wp) => wp.mul_ref(w),
            });
        }
    }
}
