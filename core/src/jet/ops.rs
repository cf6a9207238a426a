//! Arithmetic on jets, truncated at order `K`: with jets, with `f64` on either side.
//!
//! Every coefficient update goes through the scalar's fused in-place methods
//! (`add_mul_assign`, `add_scaled_assign`, ...), so heap duals allocate only for the
//! coefficients a result really needs and never clone an operand to multiply it.

use super::{update, Jet};
use crate::Scalar;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// The truncated Cauchy product `a * b` into fresh coefficients.
pub(super) fn cauchy<S: Scalar, const K: usize>(a: &Jet<S, K>, b: &Jet<S, K>) -> Jet<S, K> {
    Jet {
        c0: a.c0.mul_ref(&b.c0),
        c: std::array::from_fn(|m| cauchy_coeff(a, b, m + 1)),
    }
}

/// Coefficient `k <= K` of `a * b`: `sum_{i=0}^{k} a_i b_{k-i}`, reading only `a_0..=a_k` and
/// `b_0..=b_k` (recurrences call it while later coefficients are still unset).
#[inline]
pub(super) fn cauchy_coeff<S: Scalar, const K: usize>(a: &Jet<S, K>, b: &Jet<S, K>, k: usize) -> S {
    if k == 0 {
        return a.c0.mul_ref(&b.c0);
    }
    // a_0 b_k + a_k b_0 + sum_{i=1}^{k-1} a_i b_{k-i}: the end terms are split off so the inner
    // loop indexes `c` without a branch.
    let m = k - 1;
    let mut acc = a.c0.mul_ref(&b.c[m]);
    acc.add_mul_assign(&a.c[m], &b.c0);
    for i in 0..m {
        acc.add_mul_assign(&a.c[i], &b.c[m - 1 - i]);
    }
    acc
}

/// `out (+|-)= a * b` (truncated) with `f` = `S::add_mul_assign` or `S::sub_mul_assign`.
pub(super) fn cauchy_acc<S: Scalar, const K: usize>(
    out: &mut Jet<S, K>,
    a: &Jet<S, K>,
    b: &Jet<S, K>,
    f: impl Fn(&mut S, &S, &S),
) {
    f(&mut out.c0, &a.c0, &b.c0);
    for m in 0..K {
        let o = &mut out.c[m];
        f(o, &a.c0, &b.c[m]);
        f(o, &a.c[m], &b.c0);
        for i in 0..m {
            f(o, &a.c[i], &b.c[m - 1 - i]);
        }
    }
}

/// `q /= b` in place for the coefficients `0..=top` (those above `top` are left as they are),
/// by the recurrence `q_k = (a_k - sum_{j=1}^{k} b_j q_{k-j}) / b_0`.
pub(super) fn div_in_place<S: Scalar, const K: usize>(
    q: &mut Jet<S, K>,
    b: &Jet<S, K>,
    top: usize,
) {
    // One reciprocal, then products: cheaper than a division per term for duals, and the
    // same rounding as num-dual's own division (`a * (1 / b)`), so f64 and dual jets agree.
    let inv = S::one() / &b.c0;
    q.c0 = q.c0.mul_ref(&inv);
    for m in 0..top.min(K) {
        let (done, rest) = q.c.split_at_mut(m);
        let qk = &mut rest[0];
        for j in 0..m {
            qk.sub_mul_assign(&b.c[j], &done[m - 1 - j]);
        }
        qk.sub_mul_assign(&b.c[m], &q.c0);
        *qk = qk.mul_ref(&inv);
    }
}

impl<S: Scalar, const K: usize> Jet<S, K> {
    /// `self * self`, using the symmetry of the Cauchy product (about half the multiplications).
    pub fn sq(&self) -> Self {
        let u = &self.c;
        Jet {
            c0: self.c0.mul_ref(&self.c0),
            c: std::array::from_fn(|m| {
                let k = m + 1;
                // sum_{i=0}^{k} u_i u_{k-i} = 2 sum_{i < k/2} u_i u_{k-i} + [k even] u_{k/2}^2.
                let mut acc = self.c0.mul_ref(&u[m]);
                for i in 1..=(k - 1) / 2 {
                    acc.add_mul_assign(&u[i - 1], &u[k - i - 1]);
                }
                acc *= 2.0;
                if k.is_multiple_of(2) {
                    acc.add_mul_assign(&u[k / 2 - 1], &u[k / 2 - 1]);
                }
                acc
            }),
        }
    }
}

// ---- jet (+|-) jet: coefficient-wise, in place on the left operand ----

impl<S: Scalar, const K: usize> AddAssign<&Jet<S, K>> for Jet<S, K> {
    fn add_assign(&mut self, rhs: &Jet<S, K>) {
        // Coefficient-wise, in place: no clone of the right operand.
        Scalar::add_assign_ref(self, rhs);
    }
}

impl<S: Scalar, const K: usize> SubAssign<&Jet<S, K>> for Jet<S, K> {
    fn sub_assign(&mut self, rhs: &Jet<S, K>) {
        self.add_scaled_assign(rhs, -1.0);
    }
}

impl<S: Scalar, const K: usize> MulAssign<&Jet<S, K>> for Jet<S, K> {
    fn mul_assign(&mut self, rhs: &Jet<S, K>) {
        *self = cauchy(self, rhs);
    }
}

impl<S: Scalar, const K: usize> DivAssign<&Jet<S, K>> for Jet<S, K> {
    fn div_assign(&mut self, rhs: &Jet<S, K>) {
        div_in_place(self, rhs, K);
    }
}

/// By-value right-hand sides of the assign ops forward to the by-reference ones.
macro_rules! assign_by_value {
    ($($trait:ident $method:ident),*) => {$(
        impl<S: Scalar, const K: usize> $trait<Jet<S, K>> for Jet<S, K> {
            #[inline]
            fn $method(&mut self, rhs: Jet<S, K>) {
                self.$method(&rhs);
            }
        }
    )*};
}
assign_by_value!(AddAssign add_assign, SubAssign sub_assign, MulAssign mul_assign, DivAssign div_assign);

/// Binary jet ops from the assign ops; the left operand's storage is reused when it is owned.
macro_rules! binop_from_assign {
    ($($trait:ident $method:ident $assign:ident),*) => {$(
        impl<S: Scalar, const K: usize> $trait<&Jet<S, K>> for Jet<S, K> {
            type Output = Jet<S, K>;
            #[inline]
            fn $method(mut self, rhs: &Jet<S, K>) -> Jet<S, K> {
                self.$assign(rhs);
                self
            }
        }
        impl<S: Scalar, const K: usize> $trait<Jet<S, K>> for Jet<S, K> {
            type Output = Jet<S, K>;
            #[inline]
            fn $method(mut self, rhs: Jet<S, K>) -> Jet<S, K> {
                self.$assign(&rhs);
                self
            }
        }
    )*};
}
binop_from_assign!(Add add add_assign, Sub sub sub_assign, Div div div_assign);

impl<S: Scalar, const K: usize> Add<&Jet<S, K>> for &Jet<S, K> {
    type Output = Jet<S, K>;
    fn add(self, rhs: &Jet<S, K>) -> Jet<S, K> {
        self.clone() + rhs
    }
}

impl<S: Scalar, const K: usize> Add<Jet<S, K>> for &Jet<S, K> {
    type Output = Jet<S, K>;
    fn add(self, rhs: Jet<S, K>) -> Jet<S, K> {
        // Commutative: reuse the owned right operand instead of cloning the left.
        rhs + self
    }
}

impl<S: Scalar, const K: usize> Sub<&Jet<S, K>> for &Jet<S, K> {
    type Output = Jet<S, K>;
    fn sub(self, rhs: &Jet<S, K>) -> Jet<S, K> {
        self.clone() - rhs
    }
}

impl<S: Scalar, const K: usize> Sub<Jet<S, K>> for &Jet<S, K> {
    type Output = Jet<S, K>;
    fn sub(self, rhs: Jet<S, K>) -> Jet<S, K> {
        // a - b == (-b) + a exactly in IEEE arithmetic; reuses the owned right operand.
        let mut out = -rhs;
        out += self;
        out
    }
}

/// Products always build fresh coefficients (the recurrence reads every input coefficient).
macro_rules! mul_all {
    ($($lhs:ty, $rhs:ty);*) => {$(
        impl<S: Scalar, const K: usize> Mul<$rhs> for $lhs {
            type Output = Jet<S, K>;
            #[inline]
            #[allow(clippy::needless_borrow)]
            fn mul(self, rhs: $rhs) -> Jet<S, K> {
                cauchy(&self, &rhs)
            }
        }
    )*};
}
mul_all!(Jet<S, K>, Jet<S, K>; Jet<S, K>, &Jet<S, K>; &Jet<S, K>, Jet<S, K>; &Jet<S, K>, &Jet<S, K>);

impl<S: Scalar, const K: usize> Div<&Jet<S, K>> for &Jet<S, K> {
    type Output = Jet<S, K>;
    fn div(self, rhs: &Jet<S, K>) -> Jet<S, K> {
        self.clone() / rhs
    }
}

impl<S: Scalar, const K: usize> Div<Jet<S, K>> for &Jet<S, K> {
    type Output = Jet<S, K>;
    fn div(self, rhs: Jet<S, K>) -> Jet<S, K> {
        self.clone() / &rhs
    }
}

impl<S: Scalar, const K: usize> Neg for Jet<S, K> {
    type Output = Jet<S, K>;
    fn neg(mut self) -> Jet<S, K> {
        // In place: `*= -1.0` is exact and, unlike dual `Neg`, does not reallocate.
        self *= -1.0;
        self
    }
}

impl<S: Scalar, const K: usize> Neg for &Jet<S, K> {
    type Output = Jet<S, K>;
    fn neg(self) -> Jet<S, K> {
        -self.clone()
    }
}

// ---- jet with f64 ----

impl<S: Scalar, const K: usize> AddAssign<f64> for Jet<S, K> {
    fn add_assign(&mut self, rhs: f64) {
        self.c0 += rhs;
    }
}

impl<S: Scalar, const K: usize> SubAssign<f64> for Jet<S, K> {
    fn sub_assign(&mut self, rhs: f64) {
        self.c0 -= rhs;
    }
}

impl<S: Scalar, const K: usize> MulAssign<f64> for Jet<S, K> {
    fn mul_assign(&mut self, rhs: f64) {
        self.iter_mut().for_each(|x| *x *= rhs);
    }
}

impl<S: Scalar, const K: usize> DivAssign<f64> for Jet<S, K> {
    fn div_assign(&mut self, rhs: f64) {
        // Divide (not multiply by 1/rhs) so each coefficient is correctly rounded.
        self.iter_mut().for_each(|x| update(x, |v| v / rhs));
    }
}

/// `Jet op f64` and `&Jet op f64` from the f64 assign ops.
macro_rules! f64_rhs {
    ($($trait:ident $method:ident $assign:ident),*) => {$(
        impl<S: Scalar, const K: usize> $trait<f64> for Jet<S, K> {
            type Output = Jet<S, K>;
            #[inline]
            fn $method(mut self, rhs: f64) -> Jet<S, K> {
                self.$assign(rhs);
                self
            }
        }
        impl<S: Scalar, const K: usize> $trait<f64> for &Jet<S, K> {
            type Output = Jet<S, K>;
            #[inline]
            fn $method(self, rhs: f64) -> Jet<S, K> {
                let mut out = self.clone();
                out.$assign(rhs);
                out
            }
        }
    )*};
}
f64_rhs!(Add add add_assign, Sub sub sub_assign, Mul mul mul_assign, Div div div_assign);

impl<S: Scalar, const K: usize> Add<Jet<S, K>> for f64 {
    type Output = Jet<S, K>;
    fn add(self, rhs: Jet<S, K>) -> Jet<S, K> {
        rhs + self
    }
}

impl<S: Scalar, const K: usize> Add<&Jet<S, K>> for f64 {
    type Output = Jet<S, K>;
    fn add(self, rhs: &Jet<S, K>) -> Jet<S, K> {
        rhs + self
    }
}

impl<S: Scalar, const K: usize> Sub<Jet<S, K>> for f64 {
    type Output = Jet<S, K>;
    fn sub(self, rhs: Jet<S, K>) -> Jet<S, K> {
        -rhs + self
    }
}

impl<S: Scalar, const K: usize> Sub<&Jet<S, K>> for f64 {
    type Output = Jet<S, K>;
    fn sub(self, rhs: &Jet<S, K>) -> Jet<S, K> {
        -rhs + self
    }
}

impl<S: Scalar, const K: usize> Mul<Jet<S, K>> for f64 {
    type Output = Jet<S, K>;
    fn mul(self, rhs: Jet<S, K>) -> Jet<S, K> {
        rhs * self
    }
}

impl<S: Scalar, const K: usize> Mul<&Jet<S, K>> for f64 {
    type Output = Jet<S, K>;
    fn mul(self, rhs: &Jet<S, K>) -> Jet<S, K> {
        rhs * self
    }
}

impl<S: Scalar, const K: usize> Div<Jet<S, K>> for f64 {
    type Output = Jet<S, K>;
    fn div(self, rhs: Jet<S, K>) -> Jet<S, K> {
        self / &rhs
    }
}

impl<S: Scalar, const K: usize> Div<&Jet<S, K>> for f64 {
    type Output = Jet<S, K>;
    fn div(self, rhs: &Jet<S, K>) -> Jet<S, K> {
        // The division recurrence with a constant numerator (its zero terms do not allocate).
        let mut q = Jet::from_f64(self);
        div_in_place(&mut q, rhs, K);
        q
    }
}
