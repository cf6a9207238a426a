//! Truncated Taylor series ("jets") over any [`Scalar`].
//!
//! A [`Jet<S, K>`] holds the `K + 1` coefficients of `f(s) = sum_{i=0..=K} c_i s^i` in a local
//! time variable `s`. Arithmetic and elementary functions are truncated at order `K` and use
//! the standard coefficient recurrences (Griewank & Walther, "Evaluating Derivatives", ch. 13),
//! so `c_i = f^(i)(0) / i!` exactly (up to rounding) for any composition of supported operations.
//!
//! `Jet` itself implements [`Scalar`], so generic dynamics code runs on `Jet<f64, K>` (time
//! derivatives) and on `Jet<DualDVec64, K>` (time derivatives and their gradients).
//!
//! Storage: the constant term `c0` and the higher terms `c: [S; K]` are separate fields,
//! because stable Rust cannot name `[S; K + 1]`. Keeping `K` as the *order* in the type (rather
//! than the coefficient count) matches how callers think about jets; hot loops index the two
//! fields directly so they carry no per-term branch.

#![warn(missing_docs)]

mod calculus;
mod functions;
mod ops;
#[cfg(test)]
mod tests;

use crate::Scalar;

/// A truncated Taylor series of order `K` (`K + 1` coefficients) in a local variable `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet<S, const K: usize> {
    /// Constant term `c_0`.
    c0: S,
    /// Terms `c_1 ..= c_K` (`c[i - 1]` is the coefficient of `s^i`).
    c: [S; K],
}

impl<S: Scalar, const K: usize> Jet<S, K> {
    /// The order `K` of the series (highest power of `s` kept).
    pub const ORDER: usize = K;

    /// The constant series `c0` (all higher coefficients zero).
    pub fn constant(c0: S) -> Self {
        Jet {
            c0,
            c: std::array::from_fn(|_| S::zero()),
        }
    }

    /// The constant series with value `v`.
    pub fn from_f64(v: f64) -> Self {
        Self::constant(S::from_f64(v))
    }

    /// The time variable itself shifted to `x0`: `x0 + s`.
    pub fn variable(x0: S) -> Self {
        let mut j = Self::constant(x0);
        if let Some(c1) = j.c.first_mut() {
            *c1 = S::one();
        }
        j
    }

    /// The series whose coefficient of `s^i` is `f(i)`, for `i = 0..=K` in increasing order.
    pub fn from_fn(mut f: impl FnMut(usize) -> S) -> Self {
        let c0 = f(0);
        let c = std::array::from_fn(|i| f(i + 1));
        Jet { c0, c }
    }

    /// The constant term `c_0` (the value at `s = 0`).
    #[inline]
    pub fn value(&self) -> &S {
        &self.c0
    }

    /// Coefficient of `s^i`. Panics if `i > K`.
    #[inline]
    pub fn coeff(&self, i: usize) -> &S {
        assert!(i <= K, "coefficient {i} of a jet of order {K}");
        if i == 0 {
            &self.c0
        } else {
            &self.c[i - 1]
        }
    }

    /// Mutable coefficient of `s^i`. Panics if `i > K`.
    #[inline]
    pub fn coeff_mut(&mut self, i: usize) -> &mut S {
        assert!(i <= K, "coefficient {i} of a jet of order {K}");
        if i == 0 {
            &mut self.c0
        } else {
            &mut self.c[i - 1]
        }
    }

    /// The plain value ([`Scalar::re`]) of every coefficient, `c_0` first.
    pub fn coeffs_f64(&self) -> Vec<f64> {
        self.iter().map(Scalar::re).collect()
    }

    /// The coefficients `c_0 ..= c_K` in increasing order.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = &S> + '_ {
        std::iter::once(&self.c0).chain(self.c.iter())
    }

    /// The coefficients `c_0 ..= c_K` in increasing order, mutably.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut S> + '_ {
        std::iter::once(&mut self.c0).chain(self.c.iter_mut())
    }

    /// Every coefficient multiplied by the scalar `k`.
    pub fn scale(&self, k: &S) -> Self {
        Jet {
            c0: self.c0.mul_ref(k),
            c: std::array::from_fn(|i| self.c[i].mul_ref(k)),
        }
    }

    /// `self + a` for a scalar `a` (only the constant term changes).
    pub fn add_scalar(&self, a: &S) -> Self {
        let mut out = self.clone();
        out.c0.add_scaled_assign(a, 1.0);
        out
    }
}

/// Replaces `*x` by `f(*x)`, moving the value out (heap duals keep their allocation).
#[inline]
fn update<S: Scalar>(x: &mut S, f: impl FnOnce(S) -> S) {
    // A zero dual carries no derivative vector, so the placeholder does not allocate.
    let v = std::mem::replace(x, S::zero());
    *x = f(v);
}

impl<S: Scalar, const K: usize> Scalar for Jet<S, K> {
    #[inline]
    fn from_f64(v: f64) -> Self {
        Self::constant(S::from_f64(v))
    }
    #[inline]
    fn re(&self) -> f64 {
        self.c0.re()
    }
    fn sqrt(&self) -> Self {
        Jet::sqrt(self)
    }
    fn sin(&self) -> Self {
        Jet::sin(self)
    }
    fn cos(&self) -> Self {
        Jet::cos(self)
    }
    fn sin_cos(&self) -> (Self, Self) {
        Jet::sin_cos(self)
    }
    fn atan(&self) -> Self {
        Jet::atan(self)
    }
    fn atan2(&self, x: &Self) -> Self {
        Jet::atan2(self, x)
    }
    fn exp(&self) -> Self {
        Jet::exp(self)
    }
    fn ln(&self) -> Self {
        Jet::ln(self)
    }
    fn powi(&self, n: i32) -> Self {
        Jet::powi(self, n)
    }
    fn sq(&self) -> Self {
        Jet::sq(self)
    }
    fn mul_ref(&self, rhs: &Self) -> Self {
        ops::cauchy(self, rhs)
    }
    fn add_mul_assign(&mut self, a: &Self, b: &Self) {
        ops::cauchy_acc(self, a, b, S::add_mul_assign);
    }
    fn sub_mul_assign(&mut self, a: &Self, b: &Self) {
        ops::cauchy_acc(self, a, b, S::sub_mul_assign);
    }
    fn add_scaled_assign(&mut self, a: &Self, k: f64) {
        self.c0.add_scaled_assign(&a.c0, k);
        for (y, x) in self.c.iter_mut().zip(&a.c) {
            y.add_scaled_assign(x, k);
        }
    }
    fn add_assign_ref(&mut self, a: &Self) {
        self.c0.add_assign_ref(&a.c0);
        for (y, x) in self.c.iter_mut().zip(&a.c) {
            y.add_assign_ref(x);
        }
    }
}
