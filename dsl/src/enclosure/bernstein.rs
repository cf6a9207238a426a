//! Monomial -> Bernstein conversion on `[-w, w]`.
//!
//! With `t = s / w` and `u = (t + 1) / 2` in `[0, 1]`, write `t = u - v` and `1 = u + v`
//! (`v = 1 - u`). The degree-`K` homogenisation of `t^i` is `(u - v)^i (u + v)^(K - i)`, whose
//! coefficient of `u^j v^(K-j)` is the integer
//! `N[j][i] = sum_m C(i, m) (-1)^(i-m) C(K - i, j - m)`. Since `B_j = C(K, j) u^j v^(K-j)`,
//! the Bernstein coefficients of `g` are `b_j = sum_i N[j][i] / C(K, j) * (a_i w^i)`.
//! This is the same matrix as expanding `(2u - 1)^i` and applying
//! `b_j = sum_{m<=j} C(j, m) / C(K, m) p_m`, but computed in exact integers with a single
//! rounding per entry, so it stays accurate where the alternating sums would cancel.

use std::sync::OnceLock;

/// Highest degree [`bernstein_matrix`] supports (its integer sums fit in `i128`).
pub const MAX_BERNSTEIN_ORDER: usize = 40;

/// Row-major `(K+1) x (K+1)` matrices, built on first use per degree.
static CACHE: [OnceLock<Box<[f64]>>; MAX_BERNSTEIN_ORDER + 1] =
    [const { OnceLock::new() }; MAX_BERNSTEIN_ORDER + 1];

/// The matrix `M` with `b_j = sum_i M[j][i] * (a_i w^i)` (rows `j`, columns `i`) mapping
/// monomial coefficients in `s` on `[-w, w]` to Bernstein coefficients of degree `order`.
///
/// # Panics
/// If `order > MAX_BERNSTEIN_ORDER`.
pub fn bernstein_matrix(order: usize) -> Vec<Vec<f64>> {
    cached(order)
        .chunks(order + 1)
        .map(<[f64]>::to_vec)
        .collect()
}

/// The cached row-major matrix of degree `order`.
pub(super) fn cached(order: usize) -> &'static [f64] {
    assert!(
        order <= MAX_BERNSTEIN_ORDER,
        "Bernstein enclosure of degree {order} > {MAX_BERNSTEIN_ORDER}"
    );
    CACHE[order].get_or_init(|| build(order))
}

fn build(k: usize) -> Box<[f64]> {
    let c = pascal(k);
    let n = k + 1;
    let mut m = vec![0.0; n * n];
    for j in 0..=k {
        for i in 0..=k {
            let lo = j.saturating_sub(k - i);
            let hi = i.min(j);
            let num: i128 = (lo..=hi)
                .map(|mm| {
                    let t = c[i][mm] * c[k - i][j - mm];
                    if (i - mm) % 2 == 0 {
                        t
                    } else {
                        -t
                    }
                })
                .sum();
            m[j * n + i] = num as f64 / c[k][j] as f64;
        }
    }
    m.into_boxed_slice()
}

/// Binomial coefficients `C(n, r)` for `n <= k`, as `c[n][r]`.
fn pascal(k: usize) -> Vec<Vec<i128>> {
    let mut c: Vec<Vec<i128>> = Vec::with_capacity(k + 1);
    for n in 0..=k {
        let mut row = vec![1i128; n + 1];
        for r in 1..n {
            row[r] = c[n - 1][r - 1] + c[n - 1][r];
        }
        c.push(row);
    }
    c
}
