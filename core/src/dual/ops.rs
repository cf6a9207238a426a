//! Operators of [`WinDual`]: by value (reusing an owned operand's buffer), by reference and
//! with `f64`.

use super::WinDual;
use crate::Scalar;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

impl WinDual {
    /// `self * rhs` in place (bitwise the same as [`Scalar::mul_ref`]).
    #[inline]
    fn mul_in_place(&mut self, rhs: &WinDual) {
        let are = self.re;
        self.re *= rhs.re;
        self.scale_grad(rhs.re);
        self.grad_axpy(are, rhs);
    }
}

impl Add<&WinDual> for WinDual {
    type Output = WinDual;
    #[inline]
    fn add(mut self, rhs: &WinDual) -> WinDual {
        self.add_assign_ref(rhs);
        self
    }
}

impl Add for WinDual {
    type Output = WinDual;
    #[inline]
    fn add(mut self, mut rhs: WinDual) -> WinDual {
        if self.buf.is_none() {
            rhs.re += self.re;
            return rhs;
        }
        self.add_assign_ref(&rhs);
        self
    }
}

impl Sub<&WinDual> for WinDual {
    type Output = WinDual;
    #[inline]
    fn sub(mut self, rhs: &WinDual) -> WinDual {
        self.sub_assign_ref(rhs);
        self
    }
}

impl Sub for WinDual {
    type Output = WinDual;
    #[inline]
    fn sub(mut self, mut rhs: WinDual) -> WinDual {
        if self.buf.is_none() {
            rhs.re = self.re - rhs.re;
            rhs.scale_grad(-1.0);
            return rhs;
        }
        self.sub_assign_ref(&rhs);
        self
    }
}

impl Mul<&WinDual> for WinDual {
    type Output = WinDual;
    #[inline]
    fn mul(mut self, rhs: &WinDual) -> WinDual {
        self.mul_in_place(rhs);
        self
    }
}

impl Mul for WinDual {
    type Output = WinDual;
    #[inline]
    fn mul(mut self, mut rhs: WinDual) -> WinDual {
        if self.buf.is_none() {
            rhs.mul_in_place(&self);
            return rhs;
        }
        self.mul_in_place(&rhs);
        self
    }
}

impl Div<&WinDual> for WinDual {
    type Output = WinDual;
    #[inline]
    fn div(mut self, rhs: &WinDual) -> WinDual {
        self.div_assign_ref(rhs);
        self
    }
}

impl Div for WinDual {
    type Output = WinDual;
    #[inline]
    fn div(mut self, rhs: WinDual) -> WinDual {
        self.div_assign_ref(&rhs);
        self
    }
}

impl Neg for WinDual {
    type Output = WinDual;
    #[inline]
    fn neg(mut self) -> WinDual {
        self.re = -self.re;
        self.scale_grad(-1.0);
        self
    }
}

impl AddAssign for WinDual {
    #[inline]
    fn add_assign(&mut self, rhs: WinDual) {
        *self = std::mem::take(self) + rhs;
    }
}

impl SubAssign for WinDual {
    #[inline]
    fn sub_assign(&mut self, rhs: WinDual) {
        *self = std::mem::take(self) - rhs;
    }
}

impl MulAssign for WinDual {
    #[inline]
    fn mul_assign(&mut self, rhs: WinDual) {
        *self = std::mem::take(self) * rhs;
    }
}

impl DivAssign for WinDual {
    #[inline]
    fn div_assign(&mut self, rhs: WinDual) {
        self.div_assign_ref(&rhs);
    }
}

impl AddAssign<&WinDual> for WinDual {
    #[inline]
    fn add_assign(&mut self, rhs: &WinDual) {
        self.add_assign_ref(rhs);
    }
}

impl SubAssign<&WinDual> for WinDual {
    #[inline]
    fn sub_assign(&mut self, rhs: &WinDual) {
        self.sub_assign_ref(rhs);
    }
}

impl MulAssign<&WinDual> for WinDual {
    #[inline]
    fn mul_assign(&mut self, rhs: &WinDual) {
        self.mul_in_place(rhs);
    }
}

impl DivAssign<&WinDual> for WinDual {
    #[inline]
    fn div_assign(&mut self, rhs: &WinDual) {
        self.div_assign_ref(rhs);
    }
}

// ---- with f64 ----

impl AddAssign<f64> for WinDual {
    #[inline]
    fn add_assign(&mut self, rhs: f64) {
        self.re += rhs;
    }
}

impl SubAssign<f64> for WinDual {
    #[inline]
    fn sub_assign(&mut self, rhs: f64) {
        self.re -= rhs;
    }
}

impl MulAssign<f64> for WinDual {
    #[inline]
    fn mul_assign(&mut self, rhs: f64) {
        self.re *= rhs;
        self.scale_grad(rhs);
    }
}

impl DivAssign<f64> for WinDual {
    #[inline]
    fn div_assign(&mut self, rhs: f64) {
        self.re /= rhs;
        self.div_grad(rhs);
    }
}

/// `WinDual op f64` from the assign ops.
macro_rules! f64_rhs {
    ($($trait:ident $method:ident $assign:ident),*) => {$(
        impl $trait<f64> for WinDual {
            type Output = WinDual;
            #[inline]
            fn $method(mut self, rhs: f64) -> WinDual {
                self.$assign(rhs);
                self
            }
        }
    )*};
}
f64_rhs!(Add add add_assign, Sub sub sub_assign, Mul mul mul_assign, Div div div_assign);

/// `&WinDual op &WinDual` and `&WinDual op f64`, by cloning the left operand (products
/// build fresh storage directly).
macro_rules! ref_lhs {
    ($($trait:ident $method:ident),*) => {$(
        impl $trait<&WinDual> for &WinDual {
            type Output = WinDual;
            #[inline]
            fn $method(self, rhs: &WinDual) -> WinDual {
                self.clone().$method(rhs)
            }
        }
        impl $trait<f64> for &WinDual {
            type Output = WinDual;
            #[inline]
            fn $method(self, rhs: f64) -> WinDual {
                self.clone().$method(rhs)
            }
        }
    )*};
}
ref_lhs!(Add add, Sub sub, Div div);

impl Mul<&WinDual> for &WinDual {
    type Output = WinDual;
    #[inline]
    fn mul(self, rhs: &WinDual) -> WinDual {
        self.mul_ref(rhs)
    }
}

impl Mul<f64> for &WinDual {
    type Output = WinDual;
    #[inline]
    fn mul(self, rhs: f64) -> WinDual {
        self.scaled(self.re * rhs, rhs)
    }
}

impl Neg for &WinDual {
    type Output = WinDual;
    #[inline]
    fn neg(self) -> WinDual {
        self.scaled(-self.re, -1.0)
    }
}
