//! Elementary functions of Taylor models, and the [`Scalar`] implementation.
//!
//! `f(x)` expands `f` around the midpoint `x0` of `x`'s range: with `v = x - x0` (a model
//! carrying `x`'s remainder), `f(x) = sum_{k<N} f^(k)(x0)/k! v^k + f^(N)(xi)/N! v^N` with `xi`
//! between `x0` and `x(tau)`. The coefficients are intervals grown from the (widened) libm
//! value at `x0`; the sum is evaluated by Horner in model arithmetic, and the last term is
//! bounded by `max |f^(N)| / N!` over the hull of `x0` and `x`'s range times `max |v|^N`.
//! Expanding at the midpoint rather than at `c0` halves `max |v|`, so the Lagrange term is
//! `2^N` times smaller.

use super::interval::{down, up, Iv};
use super::TaylorModel;
use crate::Scalar;

/// Relative widening of a libm result: `2^-49 |v|` covers 4 ulp (`2^-50` relative to the
/// exact value, which is within a factor `1 + 2^-49` of `v`).
const LIBM_REL: f64 = 8.0 * f64::EPSILON;
/// Absolute widening of a libm result: 4 ulp of the subnormals.
const LIBM_ABS: f64 = f64::from_bits(4);
/// `pi`: `consts::PI` is the float just below it.
const PI: Iv = Iv {
    lo: std::f64::consts::PI,
    hi: f64::from_bits(0x4009_21FB_5444_2D19),
};
/// `pi / 2`: `consts::FRAC_PI_2` is the float just below it.
const HALF_PI: Iv = Iv {
    lo: std::f64::consts::FRAC_PI_2,
    hi: f64::from_bits(0x3FF9_21FB_5444_2D19),
};

/// The exact value of a libm function whose result is `v` (the one unproved assumption, see
/// the module documentation of [`crate::rigorous`]).
fn libm(v: f64) -> Iv {
    let e = up(up(v.abs() * LIBM_REL) + LIBM_ABS);
    Iv::new(down(v - e), up(v + e))
}

/// An upper bound of `x^n` for `x >= 0`.
fn pow_up(x: f64, n: usize) -> f64 {
    (0..n).fold(1.0, |acc, _| up(acc * x))
}

/// `1 / k!` for `k < N`, and `1 / N!`.
fn inv_factorials<const N: usize>() -> ([Iv; N], Iv) {
    let mut f = [Iv::ZERO; N];
    let mut fk = Iv::point(1.0);
    for (k, slot) in f.iter_mut().enumerate() {
        if k > 0 {
            fk = fk / Iv::point(k as f64);
        }
        *slot = fk;
    }
    (f, fk / Iv::point(N as f64))
}

/// `x = x0 + v` around the midpoint `x0` of `x`'s range.
struct Expansion<const N: usize> {
    /// Expansion point.
    x0: f64,
    /// `x - x0`.
    v: TaylorModel<N>,
    /// Every point between `x0` and any value of `x`.
    xi: Iv,
    /// `max |v|`.
    vmag: f64,
}

impl<const N: usize> Expansion<N> {
    /// `None` for an unbounded `x`.
    fn of(x: &TaylorModel<N>) -> Option<Self> {
        let xr = x.range();
        if !xr.is_finite() {
            return None;
        }
        let x0 = xr.mid();
        let v = *x - x0;
        let vr = v.range();
        let xi = (Iv::point(x0) + vr).hull(Iv::point(x0));
        (vr.is_finite() && xi.is_finite()).then(|| Expansion {
            x0,
            v,
            xi,
            vmag: vr.mag(),
        })
    }

    /// `sum_k a[k] v^k` by Horner, plus the Lagrange term `[-1, 1] ratio^N d`, where
    /// `ratio^N d` bounds `|f^(N)(xi)| / N! |v|^N`.
    fn series(&self, a: &[Iv; N], ratio: f64, d: f64) -> TaylorModel<N> {
        let (&top, rest) = a.split_last().expect("N >= 1");
        let p = rest
            .iter()
            .rev()
            .fold(TaylorModel::from_iv_coeffs(&[top]), |acc, &ak| {
                (acc * self.v).add_iv(ak)
            });
        p.widen(up(pow_up(ratio, N) * d))
    }
}

/// An interval of sine or cosine values, clipped to `[-1, 1]`.
fn unit(i: Iv) -> Iv {
    Iv::new(i.lo.max(-1.0), i.hi.min(1.0))
}

impl<const N: usize> TaylorModel<N> {
    /// Sine (`phase = 0`) or cosine (`phase = 1`); `|f^(N)| <= 1`.
    fn trig(&self, phase: usize) -> Self {
        let Some(e) = Expansion::of(self) else {
            return Self::entire();
        };
        let (s, c) = e.x0.sin_cos();
        let (s, c) = (unit(libm(s)), unit(libm(c)));
        // The derivatives of sin cycle through sin, cos, -sin, -cos; cos starts one later.
        let cycle = [s, c, -s, -c];
        let (f, f_n) = inv_factorials::<N>();
        let a = std::array::from_fn(|k| cycle[(k + phase) % 4] * f[k]);
        e.series(&a, e.vmag, f_n.hi)
    }

    /// Sine.
    pub fn sin(&self) -> Self {
        self.trig(0)
    }

    /// Cosine.
    pub fn cos(&self) -> Self {
        self.trig(1)
    }

    /// Sine and cosine.
    pub fn sin_cos(&self) -> (Self, Self) {
        (self.trig(0), self.trig(1))
    }

    /// Exponential; `exp^(N)` is largest at the upper end of the range.
    pub fn exp(&self) -> Self {
        let Some(e) = Expansion::of(self) else {
            return Self::entire();
        };
        let e0 = libm(e.x0.exp());
        let (f, f_n) = inv_factorials::<N>();
        let a = std::array::from_fn(|k| e0 * f[k]);
        e.series(&a, e.vmag, up(f_n.hi * libm(e.xi.hi.exp()).hi))
    }

    /// Natural logarithm ([`Self::entire`] unless the range is positive):
    /// `ln^(k)(x0) / k! = (-1)^(k-1) / (k x0^k)`.
    pub fn ln(&self) -> Self {
        let Some(e) = Expansion::of(self).filter(|e| e.xi.lo > 0.0) else {
            return Self::entire();
        };
        let t = Iv::point(e.x0).recip();
        let mut a = [libm(e.x0.ln()); N];
        let mut p = Iv::point(1.0);
        for (k, ak) in a.iter_mut().enumerate().skip(1) {
            p = p * t;
            let q = p / Iv::point(k as f64);
            *ak = if k % 2 == 0 { -q } else { q };
        }
        // |ln^(N)(xi)| / N! = 1 / (N xi^N), largest at the lower end.
        let lo = e.xi.lo;
        e.series(&a, up(e.vmag / lo), up(1.0 / N as f64))
    }

    /// `1 / self` ([`Self::entire`] when the range contains 0):
    /// `(1/x)^(k)(x0) / k! = (-1)^k / x0^(k+1)`.
    pub fn recip(&self) -> Self {
        let Some(e) = Expansion::of(self).filter(|e| e.xi.mig() > 0.0) else {
            return Self::entire();
        };
        let t = Iv::point(e.x0).recip();
        let mut a = [t; N];
        for k in 1..N {
            a[k] = a[k - 1] * -t;
        }
        // |(1/x)^(N)(xi)| / N! = 1 / |xi|^(N+1), largest nearest 0.
        let m = e.xi.mig();
        e.series(&a, up(e.vmag / m), up(1.0 / m))
    }

    /// Square root ([`Self::entire`] unless the range is positive):
    /// `sqrt^(k)(x0) / k! = binom(1/2, k) x0^(1/2 - k)`.
    pub fn sqrt(&self) -> Self {
        let Some(e) = Expansion::of(self).filter(|e| e.xi.lo > 0.0) else {
            return Self::entire();
        };
        let x0 = Iv::point(e.x0);
        let t = x0.recip();
        let (mut b, mut p) = (Iv::point(1.0), x0.sqrt());
        let mut a = [p; N];
        for (k, ak) in a.iter_mut().enumerate().skip(1) {
            b = b * Iv::point(1.5 - k as f64) / Iv::point(k as f64);
            p = p * t;
            *ak = b * p;
        }
        let b_n = b * Iv::point(1.5 - N as f64) / Iv::point(N as f64);
        // |binom(1/2, N)| xi^(1/2 - N) decreases in xi: largest at the lower end.
        let lo = e.xi.lo;
        e.series(&a, up(e.vmag / lo), up(b_n.mag() * up(lo.sqrt())))
    }

    /// Arc tangent: `atan' = 1 / w`, `w(s) = 1 + (x0 + s)^2 = w0 + w1 s + s^2`, whose series
    /// `r_k = -(w1 r_{k-1} + r_{k-2}) / w0` is integrated term by term.
    pub fn atan(&self) -> Self {
        let Some(e) = Expansion::of(self) else {
            return Self::entire();
        };
        let x0 = Iv::point(e.x0);
        let w0 = x0.sqr() + Iv::point(1.0);
        let w1 = x0 * Iv::point(2.0);
        let mut a = [libm(e.x0.atan()); N];
        // r_{k-2}, r_{k-1} (r_{-1} = 0).
        let (mut r2, mut r1) = (Iv::ZERO, Iv::ZERO);
        for (k, ak) in a.iter_mut().enumerate().skip(1) {
            let r = if k == 1 {
                w0.recip()
            } else {
                -(w1 * r1 + r2) / w0
            };
            *ak = r / Iv::point(k as f64);
            (r2, r1) = (r1, r);
        }
        // |atan^(n)(x)| <= (n-1)! (1 + x^2)^(-n/2) (the n-th derivative is
        // (n-1)! (-1)^(n-1) Im((x - i)^-n)); bounded with q >= (1 + mig^2)^(-1/2).
        let m = e.xi.mig();
        let q = up(1.0 / down(down(1.0 + down(m * m)).sqrt()));
        e.series(&a, up(e.vmag * q), up(1.0 / N as f64))
    }

    /// Four-quadrant arc tangent of `self / x`, by `atan(y / x)` (plus or minus `pi` for
    /// `x < 0`) or `+-pi/2 - atan(x / y)`; [`Self::entire`] where the ranges touch the branch
    /// cut or the origin.
    pub fn atan2(&self, x: &Self) -> Self {
        let (yr, xr) = (self.range(), x.range());
        if xr.lo > 0.0 {
            (*self / x).atan()
        } else if xr.hi < 0.0 && yr.lo > 0.0 {
            (*self / x).atan().add_iv(PI)
        } else if xr.hi < 0.0 && yr.hi < 0.0 {
            (*self / x).atan().add_iv(-PI)
        } else if yr.lo > 0.0 {
            (-(*x / self).atan()).add_iv(HALF_PI)
        } else if yr.hi < 0.0 {
            (-(*x / self).atan()).add_iv(-HALF_PI)
        } else {
            Self::entire()
        }
    }

    /// Integer power by repeated squaring; negative `n` powers the reciprocal.
    pub fn powi(&self, n: i32) -> Self {
        if !self.is_bounded() {
            return Self::entire();
        }
        let mut base = if n < 0 { self.recip() } else { *self };
        let mut e = n.unsigned_abs();
        let mut acc: Option<Self> = None;
        while e > 0 {
            if e & 1 == 1 {
                acc = Some(acc.map_or(base, |a| a * base));
            }
            e >>= 1;
            if e > 0 {
                base = base * base;
            }
        }
        acc.unwrap_or_else(|| Self::constant(1.0))
    }
}

impl<const N: usize> Scalar for TaylorModel<N> {
    fn from_f64(v: f64) -> Self {
        Self::constant(v)
    }
    /// The coefficient `c0` (the polynomial at `tau = 0`).
    fn re(&self) -> f64 {
        self.coeffs()[0]
    }
    fn sqrt(&self) -> Self {
        TaylorModel::sqrt(self)
    }
    fn sin(&self) -> Self {
        TaylorModel::sin(self)
    }
    fn cos(&self) -> Self {
        TaylorModel::cos(self)
    }
    fn sin_cos(&self) -> (Self, Self) {
        TaylorModel::sin_cos(self)
    }
    fn atan(&self) -> Self {
        TaylorModel::atan(self)
    }
    fn atan2(&self, x: &Self) -> Self {
        TaylorModel::atan2(self, x)
    }
    fn exp(&self) -> Self {
        TaylorModel::exp(self)
    }
    fn ln(&self) -> Self {
        TaylorModel::ln(self)
    }
    fn powi(&self, n: i32) -> Self {
        TaylorModel::powi(self, n)
    }
    fn mul_ref(&self, rhs: &Self) -> Self {
        *self * rhs
    }
}
