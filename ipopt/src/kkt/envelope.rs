//! An envelope (skyline) LDLᵀ factorisation without pivoting: row `i` stores its columns
//! `first[i]..=i`, and the factor fills only inside that envelope. Rows are processed as
//! contiguous dot products, which is what makes a banded matrix with a few full rows at the
//! end (the phase durations, betas and floating values of a motion) cheap.

/// A symmetric matrix's lower envelope, then its factor `L D Lᵀ` in place.
#[derive(Debug, Default)]
pub(crate) struct Envelope {
    first: Vec<usize>,
    start: Vec<usize>,
    /// Row `i`'s entries `first[i]..=i`, row after row (the matrix, then `L` with a unit
    /// diagonal left as stored).
    pub vals: Vec<f64>,
    d: Vec<f64>,
}

/// How a factorisation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Pivots {
    /// Every pivot is clear of zero; this many are negative.
    Negative(usize),
    /// This many pivots are zero relative to their row (the matrix is singular).
    Singular(usize),
}

impl Envelope {
    /// An envelope whose row `i` starts at column `first[i] <= i`.
    pub fn new(first: Vec<usize>) -> Envelope {
        let n = first.len();
        let mut start = Vec::with_capacity(n);
        let mut len = 0;
        for (i, &f) in first.iter().enumerate() {
            debug_assert!(f <= i);
            start.push(len);
            len += i - f + 1;
        }
        Envelope {
            first,
            start,
            vals: vec![0.0; len],
            d: vec![0.0; n],
        }
    }

    /// Order of the matrix.
    pub fn n(&self) -> usize {
        self.first.len()
    }

    /// Offset of entry `(i, j)` is `base(i) + j` for `first[i] <= j <= i`.
    pub fn base(&self, i: usize) -> usize {
        self.start[i] - self.first[i]
    }

    /// Factorises in place. A pivot is zero when `|d_i| <= tiny * max_j |a_ij|` over the
    /// row's stored entries.
    ///
    /// On x86-64 with AVX2 (checked at run time) the same code is compiled for 4-wide
    /// vectors: [`dot`]'s partial sums are independent, so the values are the same bit for
    /// bit.
    pub fn factor(&mut self, tiny: f64) -> Pivots {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, checked just above.
            return unsafe { self.factor_avx2(tiny) };
        }
        self.factor_generic(tiny)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn factor_avx2(&mut self, tiny: f64) -> Pivots {
        self.factor_generic(tiny)
    }

    #[inline(always)]
    fn factor_generic(&mut self, tiny: f64) -> Pivots {
        let n = self.n();
        let (mut negative, mut singular) = (0, 0);
        for i in 0..n {
            let fi = self.first[i];
            let si = self.start[i];
            let (done, rest) = self.vals.split_at_mut(si);
            let row = &mut rest[..i - fi + 1];
            let scale = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            // Row i holds U_ik = L_ik d_k for k < j while column j is being formed.
            for j in fi..i {
                let fj = self.first[j];
                let k0 = fi.max(fj);
                let sj = self.start[j];
                let lj = &done[sj + (k0 - fj)..sj + (j - fj)];
                let (ui, tail) = row.split_at_mut(j - fi);
                tail[0] -= dot(&ui[k0 - fi..], lj);
            }
            let mut dii = row[i - fi];
            for (k, u) in row[..i - fi].iter_mut().enumerate() {
                let l = *u / self.d[fi + k];
                dii -= *u * l;
                *u = l;
            }
            self.d[i] = dii;
            if dii.is_nan() || dii.abs() <= tiny * scale {
                singular += 1;
            } else if dii < 0.0 {
                negative += 1;
            }
        }
        if singular > 0 {
            Pivots::Singular(singular)
        } else {
            Pivots::Negative(negative)
        }
    }

    /// Solves `L D Lᵀ x = b` in place after [`Envelope::factor`].
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n();
        for i in 0..n {
            let fi = self.first[i];
            let l = &self.vals[self.start[i]..self.start[i] + (i - fi)];
            let s = dot(l, &b[fi..i]);
            b[i] -= s;
        }
        for (bi, di) in b.iter_mut().zip(&self.d) {
            *bi /= di;
        }
        for i in (0..n).rev() {
            let fi = self.first[i];
            let l = &self.vals[self.start[i]..self.start[i] + (i - fi)];
            let xi = b[i];
            for (bk, lk) in b[fi..i].iter_mut().zip(l) {
                *bk -= lk * xi;
            }
        }
    }
}

/// Partial sums of [`dot`]: enough independent additions in flight to hide their latency.
/// With four, and no AVX2, a factorisation of `kick`'s condensed matrix (order 1020,
/// 181 914 entries) took 7.8 ms; with sixteen and AVX2, 4.7 ms (stop 50).
const DOT_SUMS: usize = 16;

/// A dot product with [`DOT_SUMS`] partial sums, added in a fixed tree (vectorises; the
/// same bits at any vector width).
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; DOT_SUMS];
    let (ca, ra) = a.split_at(n - n % DOT_SUMS);
    let (cb, rb) = b.split_at(n - n % DOT_SUMS);
    for (x, y) in ca.chunks_exact(DOT_SUMS).zip(cb.chunks_exact(DOT_SUMS)) {
        for l in 0..DOT_SUMS {
            s[l] += x[l] * y[l];
        }
    }
    let mut w = DOT_SUMS;
    while w > 1 {
        w /= 2;
        for l in 0..w {
            s[l] += s[l + w];
        }
    }
    let mut t = s[0];
    for (x, y) in ra.iter().zip(rb) {
        t += x * y;
    }
    t
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // matrices read best by (i, j)
mod tests {
    use super::*;

    /// A dense symmetric matrix stored in an envelope of its own profile.
    fn envelope_of(a: &[Vec<f64>]) -> Envelope {
        let n = a.len();
        let first = (0..n)
            .map(|i| (0..=i).find(|&j| a[i][j] != 0.0).unwrap_or(i))
            .collect();
        let mut e = Envelope::new(first);
        for i in 0..n {
            for j in e.first[i]..=i {
                let o = e.base(i) + j;
                e.vals[o] = a[i][j];
            }
        }
        e
    }

    #[test]
    fn solves_an_indefinite_banded_system_and_counts_its_negative_pivots() {
        // Tridiagonal with a negative diagonal entry and an arrow row at the end.
        let n = 6;
        let mut a = vec![vec![0.0; n]; n];
        for i in 0..n {
            a[i][i] = [4.0, 5.0, -3.0, 6.0, 2.0, 7.0][i];
            if i > 0 && i < n - 1 {
                a[i][i - 1] = 1.0;
                a[i - 1][i] = 1.0;
            }
        }
        for j in 0..n - 1 {
            a[n - 1][j] = 0.5;
            a[j][n - 1] = 0.5;
        }
        let mut e = envelope_of(&a);
        assert_eq!(e.factor(1e-14), Pivots::Negative(1));
        assert_solves(&e, &a, (0..n).map(|i| i as f64 - 2.5).collect());
    }

    /// `e`, factorised from `a`, solves `a x = a x_true` to `1e-12`.
    fn assert_solves(e: &Envelope, a: &[Vec<f64>], x_true: Vec<f64>) {
        let n = a.len();
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[i][j] * x_true[j]).sum())
            .collect();
        e.solve(&mut b);
        for (x, t) in b.iter().zip(&x_true) {
            assert!((x - t).abs() < 1e-12, "{x} against {t}");
        }
    }

    #[test]
    fn the_vector_kernel_gives_the_portable_kernels_bits() {
        // Rows up to 60 entries long, longer than the dot product's partial sums.
        let n = 120;
        let mut a = vec![vec![0.0; n]; n];
        let mut r = 1u64;
        for i in 0..n {
            for j in i.saturating_sub(60)..i {
                r = r
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let v = ((r >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.1;
                a[i][j] = v;
                a[j][i] = v;
            }
            a[i][i] = if i % 7 == 3 { -4.0 } else { 4.0 };
        }
        let (mut fast, mut portable) = (envelope_of(&a), envelope_of(&a));
        let negative = (0..n).filter(|i| i % 7 == 3).count();
        assert_eq!(fast.factor(1e-14), Pivots::Negative(negative));
        assert_eq!(portable.factor_generic(1e-14), Pivots::Negative(negative));
        let bits = |e: &Envelope| {
            e.vals
                .iter()
                .chain(&e.d)
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&fast), bits(&portable));
        assert_solves(&fast, &a, (0..n).map(|i| (i as f64 * 0.3).cos()).collect());
    }

    #[test]
    fn a_repeated_row_is_singular() {
        let a = vec![
            vec![1.0, 1.0, 0.0],
            vec![1.0, 1.0, 0.0],
            vec![0.0, 0.0, 2.0],
        ];
        let mut e = envelope_of(&a);
        assert_eq!(e.factor(1e-12), Pivots::Singular(1));
    }
}
