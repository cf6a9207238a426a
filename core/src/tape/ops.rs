//! Operators of [`TVar`]: with another `TVar` (by value or reference) and with `f64`.

use super::TVar;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

impl Add for TVar {
    type Output = TVar;
    #[inline]
    fn add(self, o: TVar) -> TVar {
        self.binary(&o, self.v + o.v, [1.0, 1.0], [0.0; 3])
    }
}

impl Sub for TVar {
    type Output = TVar;
    #[inline]
    fn sub(self, o: TVar) -> TVar {
        self.binary(&o, self.v - o.v, [1.0, -1.0], [0.0; 3])
    }
}

impl Mul for TVar {
    type Output = TVar;
    #[inline]
    fn mul(self, o: TVar) -> TVar {
        self.binary(&o, self.v * o.v, [o.v, self.v], [0.0, 1.0, 0.0])
    }
}

impl Div for TVar {
    type Output = TVar;
    #[inline]
    fn div(self, o: TVar) -> TVar {
        // a / b: d/da = 1/b, d/db = -a/b^2; d2/da db = -1/b^2, d2/db2 = 2a/b^3.
        let inv = 1.0 / o.v;
        let q = self.v * inv;
        self.binary(
            &o,
            q,
            [inv, -q * inv],
            [0.0, -inv * inv, 2.0 * q * inv * inv],
        )
    }
}

impl Neg for TVar {
    type Output = TVar;
    #[inline]
    fn neg(self) -> TVar {
        self.unary(-self.v, -1.0, 0.0)
    }
}

macro_rules! by_ref {
    ($($tr:ident $f:ident),*) => {$(
        impl<'a> $tr<&'a TVar> for TVar {
            type Output = TVar;
            #[inline]
            fn $f(self, o: &'a TVar) -> TVar {
                $tr::$f(self, *o)
            }
        }
    )*};
}
by_ref!(Add add, Sub sub, Mul mul, Div div);

impl Add<f64> for TVar {
    type Output = TVar;
    #[inline]
    fn add(self, c: f64) -> TVar {
        self.shifted(self.v + c)
    }
}

impl Sub<f64> for TVar {
    type Output = TVar;
    #[inline]
    fn sub(self, c: f64) -> TVar {
        self.shifted(self.v - c)
    }
}

impl Mul<f64> for TVar {
    type Output = TVar;
    #[inline]
    fn mul(self, c: f64) -> TVar {
        if c == 1.0 {
            return self;
        }
        self.unary(self.v * c, c, 0.0)
    }
}

impl Div<f64> for TVar {
    type Output = TVar;
    #[inline]
    fn div(self, c: f64) -> TVar {
        self.unary(self.v / c, 1.0 / c, 0.0)
    }
}

macro_rules! assign {
    ($($tr:ident $f:ident $op:tt),*) => {$(
        impl $tr for TVar {
            #[inline]
            fn $f(&mut self, o: TVar) {
                *self = *self $op o;
            }
        }
        impl $tr<f64> for TVar {
            #[inline]
            fn $f(&mut self, c: f64) {
                *self = *self $op c;
            }
        }
    )*};
}
assign!(AddAssign add_assign +, SubAssign sub_assign -, MulAssign mul_assign *);

impl DivAssign for TVar {
    #[inline]
    fn div_assign(&mut self, o: TVar) {
        *self = *self / o;
    }
}
