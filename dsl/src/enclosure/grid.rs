//! Uniform sampling, the non-guaranteed baseline.

/// Normalised time `t = s / w` in `[-1, 1]` of sample `p` of `k`: uniformly spaced with both
/// ends included exactly (`k = 1`: the midpoint `0`).
///
/// # Panics
/// If `p >= k`.
pub fn grid_fraction(k: usize, p: usize) -> f64 {
    assert!(p < k, "sample {p} of a {k}-point grid");
    if k == 1 {
        return 0.0;
    }
    // Integer numerator so that p = 0 and p = k - 1 give exactly -1 and +1.
    (2 * p) as f64 / (k - 1) as f64 - 1.0
}
