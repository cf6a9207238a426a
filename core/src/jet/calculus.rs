//! Calculus on jets as polynomials in `s`: d/ds, antiderivative, evaluation and exact
//! integrals of products (the cost terms integrate squares of these polynomials).

use super::ops::cauchy;
use super::Jet;
use crate::Scalar;

impl<S: Scalar, const K: usize> Jet<S, K> {
    /// `d/ds` of the series. Its top coefficient `c_K` is zero because the truncated series
    /// does not know `c_{K+1}`: the result is exact only up to order `K - 1`.
    pub fn derivative(&self) -> Self {
        Self::from_fn(|i| {
            if i < K {
                self.c[i].clone() * (i + 1) as f64
            } else {
                S::zero()
            }
        })
    }

    /// The antiderivative with zero constant term. The `s^{K+1}` term it would have
    /// (`c_K / (K + 1)`) does not fit in order `K` and is dropped.
    pub fn antiderivative(&self) -> Self {
        Self::from_fn(|i| {
            if i == 0 {
                S::zero()
            } else {
                self.coeff(i - 1).clone() / i as f64
            }
        })
    }

    /// In place: the antiderivative plus `v0` (drops the `s^{K+1}` term, as
    /// [`Jet::antiderivative`]), reusing the coefficients' storage.
    pub(super) fn integrate_in_place(&mut self, v0: S) {
        for m in (1..K).rev() {
            // c_{m+1} <- c_m / (m + 1)
            let prev = std::mem::replace(&mut self.c[m - 1], S::zero());
            self.c[m] = prev / (m + 1) as f64;
        }
        let prev = std::mem::replace(&mut self.c0, v0);
        if let Some(c1) = self.c.first_mut() {
            *c1 = prev;
        }
    }

    /// The polynomial's value at `s` (Horner's scheme).
    pub fn eval(&self, s: &S) -> S {
        let Some((top, rest)) = self.c.split_last() else {
            return self.c0.clone();
        };
        let mut acc = top.clone();
        for ck in rest.iter().rev().chain(std::iter::once(&self.c0)) {
            let mut t = ck.clone();
            t.add_mul_assign(&acc, s);
            acc = t;
        }
        acc
    }

    /// The value at `s` of the polynomial of the coefficients' plain values.
    pub fn eval_f64(&self, s: f64) -> f64 {
        self.iter().rev().fold(0.0, |acc, c| acc * s + c.re())
    }

    /// `integral_lo^hi self(s) * other(s) ds`, exact for the polynomials: the product is
    /// formed to its full degree `2K` (no truncation) before integrating.
    pub fn integral_of_product(&self, other: &Self, lo: &S, hi: &S) -> S {
        let p = FullProduct::of(self, other);
        let mut out = p.primitive_at(hi);
        out.add_scaled_assign(&p.primitive_at(lo), -1.0);
        out
    }

    /// `integral_{-w}^{w} self(s)^2 ds` over the symmetric interval `[-w, w]` with
    /// `w = half_width`, exact for the polynomial (full degree-`2K` square). Only even powers
    /// contribute, so this is cheaper and better conditioned than the general integral.
    pub fn integral_of_square(&self, half_width: &S) -> S {
        let p = FullProduct::square(self);
        let w2 = half_width.sq();
        // 2 w sum_{m even} p_m w^m / (m + 1), by Horner in w^2.
        let mut acc = S::zero();
        for m in (0..=2 * K).rev().step_by(2) {
            let mut t = p.get(m).clone() / (m + 1) as f64;
            t.add_mul_assign(&acc, &w2);
            acc = t;
        }
        acc.mul_ref(half_width) * 2.0
    }
}

/// The full product of two order-`K` polynomials: degree `2K`, coefficients `0..=K` in `low`
/// and `K+1..=2K` in `high` (stack storage, as `[S; 2K + 1]` cannot be named on stable).
struct FullProduct<S, const K: usize> {
    low: Jet<S, K>,
    high: [S; K],
}

impl<S: Scalar, const K: usize> FullProduct<S, K> {
    fn of(a: &Jet<S, K>, b: &Jet<S, K>) -> Self {
        let high = std::array::from_fn(|h| {
            // Degree m = K + 1 + h: sum_{i=m-K}^{K} a_i b_{m-i}; every index is >= 1.
            let m = K + 1 + h;
            let mut acc = S::zero();
            for i in (h + 1)..=K {
                acc.add_mul_assign(&a.c[i - 1], &b.c[m - i - 1]);
            }
            acc
        });
        FullProduct {
            low: cauchy(a, b),
            high,
        }
    }

    fn square(a: &Jet<S, K>) -> Self {
        let high = std::array::from_fn(|h| {
            // Degree m = K + 1 + h: symmetric pairs twice, plus the middle square if m is even.
            let m = K + 1 + h;
            let mut acc = S::zero();
            for i in (h + 1)..=(m - 1) / 2 {
                acc.add_mul_assign(&a.c[i - 1], &a.c[m - i - 1]);
            }
            acc *= 2.0;
            if m.is_multiple_of(2) {
                acc.add_mul_assign(&a.c[m / 2 - 1], &a.c[m / 2 - 1]);
            }
            acc
        });
        FullProduct { low: a.sq(), high }
    }

    /// Coefficient of `s^m`, `m <= 2K`.
    fn get(&self, m: usize) -> &S {
        if m <= K {
            self.low.coeff(m)
        } else {
            &self.high[m - K - 1]
        }
    }

    /// `sum_{m=0}^{2K} p_m s^{m+1} / (m + 1)` (the primitive vanishing at 0), by Horner.
    fn primitive_at(&self, s: &S) -> S {
        let mut acc = S::zero();
        for m in (0..=2 * K).rev() {
            let mut t = self.get(m).clone() / (m + 1) as f64;
            t.add_mul_assign(&acc, s);
            acc = t;
        }
        acc.mul_ref(s)
    }
}
