//! The scalar trait every numeric routine of mcmotion is written against.
//!
//! It is implemented for `f64`, for num-dual's gradient duals (stack-sized [`DualSVec64`] and
//! heap-sized [`DualDVec64`]) and for [`crate::Jet`] over any of them, so one RNEA serves for
//! plain values, exact gradients and Taylor series of either. It deliberately does not build
//! on nalgebra's `RealField`, which num-dual only provides for non-nested duals.

use nalgebra::U1;
use num_dual::{Derivative, DualDVec64, DualNum, DualSVec64, DualVec};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Arithmetic by value, by reference and with `f64` on either side of the scalar.
pub trait Scalar:
    Clone
    + Debug
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + for<'a> Add<&'a Self, Output = Self>
    + for<'a> Sub<&'a Self, Output = Self>
    + for<'a> Mul<&'a Self, Output = Self>
    + for<'a> Div<&'a Self, Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + AddAssign<f64>
    + SubAssign<f64>
    + MulAssign<f64>
{
    /// A constant (no derivative part).
    fn from_f64(v: f64) -> Self;
    /// The plain value: `f64` itself, a dual's real part, a jet's constant term's value.
    fn re(&self) -> f64;
    /// Square root.
    fn sqrt(&self) -> Self;
    /// Sine.
    fn sin(&self) -> Self;
    /// Cosine.
    fn cos(&self) -> Self;
    /// Sine and cosine together (cheaper than two calls for jets).
    fn sin_cos(&self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    /// Arc tangent.
    fn atan(&self) -> Self;
    /// Four-quadrant arc tangent of `self / x`.
    fn atan2(&self, x: &Self) -> Self;
    /// Exponential.
    fn exp(&self) -> Self;
    /// Natural logarithm.
    fn ln(&self) -> Self;
    /// Integer power.
    fn powi(&self, n: i32) -> Self;

    /// Zero constant.
    fn zero() -> Self {
        Self::from_f64(0.0)
    }
    /// One constant.
    fn one() -> Self {
        Self::from_f64(1.0)
    }
    /// `self * self`.
    fn sq(&self) -> Self {
        self.mul_ref(self)
    }
    /// `self * rhs` without consuming either (heap duals avoid a clone).
    fn mul_ref(&self, rhs: &Self) -> Self {
        self.clone() * rhs
    }
    /// `self += a * b`, in place where the scalar allows (the hot loop of jet products).
    fn add_mul_assign(&mut self, a: &Self, b: &Self) {
        *self += a.mul_ref(b);
    }
    /// `self -= a * b`.
    fn sub_mul_assign(&mut self, a: &Self, b: &Self) {
        *self -= a.mul_ref(b);
    }
    /// `self += k * a` for a constant `k`.
    fn add_scaled_assign(&mut self, a: &Self, k: f64) {
        *self += a.clone() * k;
    }
    /// `self += a` without cloning `a` (heap duals add in place).
    fn add_assign_ref(&mut self, a: &Self) {
        self.add_scaled_assign(a, 1.0);
    }
}

impl Scalar for f64 {
    #[inline]
    fn from_f64(v: f64) -> Self {
        v
    }
    #[inline]
    fn re(&self) -> f64 {
        *self
    }
    #[inline]
    fn sqrt(&self) -> Self {
        f64::sqrt(*self)
    }
    #[inline]
    fn sin(&self) -> Self {
        f64::sin(*self)
    }
    #[inline]
    fn cos(&self) -> Self {
        f64::cos(*self)
    }
    #[inline]
    fn sin_cos(&self) -> (Self, Self) {
        f64::sin_cos(*self)
    }
    #[inline]
    fn atan(&self) -> Self {
        f64::atan(*self)
    }
    #[inline]
    fn atan2(&self, x: &Self) -> Self {
        f64::atan2(*self, *x)
    }
    #[inline]
    fn exp(&self) -> Self {
        f64::exp(*self)
    }
    #[inline]
    fn ln(&self) -> Self {
        f64::ln(*self)
    }
    #[inline]
    fn powi(&self, n: i32) -> Self {
        f64::powi(*self, n)
    }
    #[inline]
    fn mul_ref(&self, rhs: &Self) -> Self {
        self * rhs
    }
    #[inline]
    fn add_mul_assign(&mut self, a: &Self, b: &Self) {
        *self += a * b;
    }
    #[inline]
    fn sub_mul_assign(&mut self, a: &Self, b: &Self) {
        *self -= a * b;
    }
    #[inline]
    fn add_scaled_assign(&mut self, a: &Self, k: f64) {
        *self += a * k;
    }
    #[inline]
    fn add_assign_ref(&mut self, a: &Self) {
        *self += *a;
    }
}

/// num-dual's vector duals over f64 (both the stack and the heap sized ones).
impl<D> Scalar for DualVec<f64, D>
where
    D: nalgebra::Dim,
    nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<D>,
    DualVec<f64, D>: DualNum + Send + Sync,
{
    #[inline]
    fn from_f64(v: f64) -> Self {
        DualVec::from_re(v)
    }
    #[inline]
    fn re(&self) -> f64 {
        self.re
    }
    #[inline]
    fn sqrt(&self) -> Self {
        DualNum::sqrt(self)
    }
    #[inline]
    fn sin(&self) -> Self {
        DualNum::sin(self)
    }
    #[inline]
    fn cos(&self) -> Self {
        DualNum::cos(self)
    }
    #[inline]
    fn sin_cos(&self) -> (Self, Self) {
        DualNum::sin_cos(self)
    }
    #[inline]
    fn atan(&self) -> Self {
        DualNum::atan(self)
    }
    #[inline]
    fn atan2(&self, x: &Self) -> Self {
        // num-dual differentiates atan2 through atan(y / x), which is NaN at x = 0; use
        // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2) directly.
        let r2 = self.re * self.re + x.re * x.re;
        let mut eps = Derivative::none();
        axpy(&mut eps, x.re / r2, &self.eps);
        axpy(&mut eps, -self.re / r2, &x.eps);
        DualVec::new(self.re.atan2(x.re), eps)
    }
    #[inline]
    fn exp(&self) -> Self {
        DualNum::exp(self)
    }
    #[inline]
    fn ln(&self) -> Self {
        DualNum::ln(self)
    }
    #[inline]
    fn powi(&self, n: i32) -> Self {
        DualNum::powi(self, n)
    }
    #[inline]
    fn mul_ref(&self, rhs: &Self) -> Self {
        self * rhs
    }
    #[inline]
    fn add_mul_assign(&mut self, a: &Self, b: &Self) {
        self.re += a.re * b.re;
        axpy(&mut self.eps, b.re, &a.eps);
        axpy(&mut self.eps, a.re, &b.eps);
    }
    #[inline]
    fn sub_mul_assign(&mut self, a: &Self, b: &Self) {
        self.re -= a.re * b.re;
        axpy(&mut self.eps, -b.re, &a.eps);
        axpy(&mut self.eps, -a.re, &b.eps);
    }
    #[inline]
    fn add_scaled_assign(&mut self, a: &Self, k: f64) {
        self.re += a.re * k;
        axpy(&mut self.eps, k, &a.eps);
    }
    #[inline]
    fn add_assign_ref(&mut self, a: &Self) {
        self.re += a.re;
        match (&mut self.eps.0, &a.eps.0) {
            (Some(y), Some(x)) => *y += x,
            (y @ None, Some(x)) => *y = Some(x.clone()),
            (_, None) => {}
        }
    }
}

/// `y += alpha * x` on optional derivative vectors, without allocating when both exist.
#[inline]
fn axpy<D>(y: &mut Derivative<f64, D, U1>, alpha: f64, x: &Derivative<f64, D, U1>)
where
    D: nalgebra::Dim,
    nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<D>,
{
    match (&mut y.0, &x.0) {
        (Some(y), Some(x)) => y.axpy(alpha, x, 1.0),
        (y @ None, Some(x)) => *y = Some(x * alpha),
        (_, None) => {}
    }
}

/// Gradient part of a heap dual as a slice of length `n` (zeros when it has none).
pub fn dual_gradient(x: &DualDVec64, n: usize) -> Vec<f64> {
    match &x.eps.0 {
        Some(v) => v.iter().copied().collect(),
        None => vec![0.0; n],
    }
}

/// A heap dual that is variable `index` of `n` with value `v`.
pub fn dual_variable(v: f64, n: usize, index: usize) -> DualDVec64 {
    DualDVec64::from_re(v).derivative(n, index)
}

/// A stack dual that is variable `index` with value `v`.
pub fn sdual_variable<const N: usize>(v: f64, index: usize) -> DualSVec64<N> {
    DualSVec64::<N>::from_re(v).derivative(index)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Written once, run on every scalar.
    fn f<S: Scalar>(x: &S, y: &S) -> S {
        let (s, c) = x.sin_cos();
        s * y + c.sq() + x.exp().ln() * 2.0 + y.atan2(x) + (x.clone() * x).sqrt() + y.powi(3)
            - x.atan()
    }

    #[test]
    fn duals_agree_with_f64_and_finite_differences() {
        let (x0, y0) = (0.7, -1.3);
        let x = dual_variable(x0, 2, 0);
        let y = dual_variable(y0, 2, 1);
        let d = f(&x, &y);
        assert!((d.re - f(&x0, &y0)).abs() < 1e-15);
        let g = dual_gradient(&d, 2);
        let eps = 1e-6;
        let fx = (f(&(x0 + eps), &y0) - f(&(x0 - eps), &y0)) / (2.0 * eps);
        let fy = (f(&x0, &(y0 + eps)) - f(&x0, &(y0 - eps))) / (2.0 * eps);
        assert!((g[0] - fx).abs() < 1e-8, "{} vs {}", g[0], fx);
        assert!((g[1] - fy).abs() < 1e-8, "{} vs {}", g[1], fy);

        let xs = sdual_variable::<2>(x0, 0);
        let ys = sdual_variable::<2>(y0, 1);
        let ds = f(&xs, &ys);
        let gs = ds.eps.unwrap_generic(nalgebra::Const::<2>, nalgebra::U1);
        assert!((gs[0] - g[0]).abs() < 1e-14 && (gs[1] - g[1]).abs() < 1e-14);
    }

    #[test]
    fn fused_updates_match_plain_arithmetic() {
        let a = dual_variable(1.5, 3, 0);
        let b = dual_variable(-0.5, 3, 2) * 2.0;
        let mut acc = DualDVec64::from_f64(0.25);
        acc.add_mul_assign(&a, &b);
        acc.sub_mul_assign(&b, &b);
        acc.add_scaled_assign(&a, 3.0);
        let plain = DualDVec64::from_f64(0.25) + &a * &b - &b * &b + a.clone() * 3.0;
        assert_eq!(acc.re, plain.re);
        assert_eq!(dual_gradient(&acc, 3), dual_gradient(&plain, 3));
        let mut x = 0.5_f64;
        x.add_mul_assign(&2.0, &3.0);
        x.sub_mul_assign(&1.0, &0.5);
        x.add_scaled_assign(&4.0, 0.25);
        assert_eq!(x, 0.5 + 6.0 - 0.5 + 1.0);
    }

    #[test]
    fn dual_atan2_is_finite_on_the_y_axis() {
        let y = dual_variable(1.0, 2, 0);
        let x = dual_variable(0.0, 2, 1);
        let a = Scalar::atan2(&y, &x);
        assert!((a.re - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(dual_gradient(&a, 2), vec![0.0, -1.0]);
    }

    #[test]
    fn constants_have_no_gradient() {
        let c = DualDVec64::from_f64(3.0);
        assert!(c.eps.0.is_none());
        assert_eq!(dual_gradient(&c, 4), vec![0.0; 4]);
    }
}
