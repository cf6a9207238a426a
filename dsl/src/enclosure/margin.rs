//! Estimate of the Taylor truncation error, for shrinking the bounds.

use mcmotion_core::Scalar;

/// Safety factor of [`truncation_margin`]: the omitted tail is estimated as
/// `TRUNCATION_FACTOR * |a_K| w^K`. With `1.0` this is exact if the terms
/// `|a_i| w^i` of the true series at least halve with each further order
/// (`1/2 + 1/4 + ... = 1` times the last kept term).
pub const TRUNCATION_FACTOR: f64 = 1.0;

/// Estimated size of the terms a Taylor polynomial of order `K` omits on `[-w, w]`:
/// `TRUNCATION_FACTOR * |a_K| |w|^K`, as a plain `f64` (deliberately not differentiated, so
/// the constraint layer can shrink `[lo, hi]` by it without altering gradients).
///
/// This is a heuristic estimate from the last kept coefficient, not a bound: the dense
/// verifier on the true trajectory is what proves feasibility. Zero for an empty slice.
pub fn truncation_margin<S: Scalar>(a: &[S], w: &S) -> f64 {
    let Some(last) = a.last() else {
        return 0.0;
    };
    TRUNCATION_FACTOR * last.re().abs() * w.re().abs().powi((a.len() - 1) as i32)
}
