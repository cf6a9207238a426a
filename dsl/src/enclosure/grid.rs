//! Uniform sampling, the non-guaranteed baseline.

/// Normalised time `t = s / w` in `(-1, 1)` of sample `p` of `k`: the centres of `k` equal
/// cells of the interval (`k = 1`: the midpoint `0`). Cell centres rather than end points, so
/// neighbouring intervals never sample the same instant twice (duplicated rows would make the
/// constraint Jacobian rank-deficient).
///
/// # Panics
/// If `p >= k`.
pub fn grid_fraction(k: usize, p: usize) -> f64 {
    assert!(p < k, "sample {p} of a {k}-point grid");
    (2 * p + 1) as f64 / k as f64 - 1.0
}
