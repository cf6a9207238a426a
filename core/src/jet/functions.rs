//! Elementary functions of jets by the Taylor coefficient recurrences of Griewank & Walther,
//! "Evaluating Derivatives", ch. 13.
//!
//! Each function `v = f(u)` takes its constant term from the scalar function and builds
//! `v_1..=v_K` from an ODE it satisfies: `v' = u' v` (exp), `v' = u' / u` (ln), ...
//! Where the ODE is `v' = p / w`, `p` and `w` are jets and the coefficients come from the
//! division recurrence followed by termwise integration ([`integrate_ratio`]).

use super::ops::{cauchy, cauchy_acc, cauchy_coeff, div_in_place};
use super::Jet;
use crate::Scalar;

/// The jet `v` with `v(0) = v0` and `v' = p / w`, where only `p_0..p_{K-1}` are used.
fn integrate_ratio<S: Scalar, const K: usize>(v0: S, mut p: Jet<S, K>, w: &Jet<S, K>) -> Jet<S, K> {
    if K == 0 {
        return Jet::constant(v0);
    }
    // v_k = (p / w)_{k-1} / k: the quotient's top term would be dropped, so skip it.
    div_in_place(&mut p, w, K - 1);
    p.integrate_in_place(v0);
    p
}

impl<S: Scalar, const K: usize> Jet<S, K> {
    /// `1 / self` by `v_k = -(1 / u_0) sum_{j=1}^{k} u_j v_{k-j}`.
    pub fn recip(&self) -> Self {
        let mut v = Self::constant(S::one() / &self.c0);
        if K == 0 {
            return v;
        }
        let neg_v0 = v.c0.clone() * -1.0;
        for m in 0..K {
            // sum_{j=1}^{k} u_j v_{k-j} with k = m + 1 (the j = k term uses v_0).
            let mut acc = self.c[m].mul_ref(&v.c0);
            for j in 0..m {
                acc.add_mul_assign(&self.c[j], &v.c[m - 1 - j]);
            }
            v.c[m] = acc.mul_ref(&neg_v0);
        }
        v
    }

    /// Square root by `v_k = (u_k - sum_{j=1}^{k-1} v_j v_{k-j}) / (2 v_0)`. The higher
    /// coefficients are infinite or NaN when `u_0 = 0` (the square root is not analytic there).
    pub fn sqrt(&self) -> Self {
        let mut v = Self::constant(self.c0.sqrt());
        if K == 0 {
            return v;
        }
        let mut inv_2v0 = S::one() / &v.c0;
        inv_2v0 *= 0.5;
        for k in 1..=K {
            // -(sum_{j=1}^{k-1} v_j v_{k-j}), folding the symmetric pairs (half the products).
            let mut acc = S::zero();
            for j in 1..=(k - 1) / 2 {
                acc.add_mul_assign(&v.c[j - 1], &v.c[k - j - 1]);
            }
            acc *= -2.0;
            if k.is_multiple_of(2) {
                acc.sub_mul_assign(&v.c[k / 2 - 1], &v.c[k / 2 - 1]);
            }
            acc.add_scaled_assign(&self.c[k - 1], 1.0);
            v.c[k - 1] = acc.mul_ref(&inv_2v0);
        }
        v
    }

    /// Sine and cosine together, by the coupled recurrences
    /// `k s_k = sum_{j=1}^{k} j u_j c_{k-j}`, `k c_k = -sum_{j=1}^{k} j u_j s_{k-j}`.
    pub fn sin_cos(&self) -> (Self, Self) {
        let (s0, c0) = self.c0.sin_cos();
        let mut s = Self::constant(s0);
        let mut c = Self::constant(c0);
        // du_m = (m + 1) u_{m+1}: scaled once so the inner loops need no per-term weight.
        let du = self.derivative();
        for k in 1..=K {
            let sk = cauchy_coeff(&du, &c, k - 1);
            let ck = cauchy_coeff(&du, &s, k - 1);
            let kf = k as f64;
            s.c[k - 1] = sk / kf;
            c.c[k - 1] = ck / -kf;
        }
        (s, c)
    }

    /// Sine (computed with the cosine it is coupled to).
    pub fn sin(&self) -> Self {
        self.sin_cos().0
    }

    /// Cosine (computed with the sine it is coupled to).
    pub fn cos(&self) -> Self {
        self.sin_cos().1
    }

    /// Exponential by `k v_k = sum_{j=1}^{k} j u_j v_{k-j}`.
    pub fn exp(&self) -> Self {
        let mut v = Self::constant(self.c0.exp());
        let du = self.derivative();
        for k in 1..=K {
            v.c[k - 1] = cauchy_coeff(&du, &v, k - 1) / k as f64;
        }
        v
    }

    /// Natural logarithm, from `v' = u' / u`.
    pub fn ln(&self) -> Self {
        integrate_ratio(self.c0.ln(), self.derivative(), self)
    }

    /// Arc tangent, from `v' = u' / (1 + u^2)`.
    pub fn atan(&self) -> Self {
        let w = self.sq() + 1.0;
        integrate_ratio(self.c0.atan(), self.derivative(), &w)
    }

    /// Four-quadrant arc tangent of `self / x` (`self` is `y`). The constant term is the
    /// scalar `atan2`, so the quadrant is right; the rest follows
    /// `d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)` (undefined where `x_0 = y_0 = 0`).
    pub fn atan2(&self, x: &Self) -> Self {
        let mut p = cauchy(x, &self.derivative());
        cauchy_acc(&mut p, self, &x.derivative(), S::sub_mul_assign);
        let mut w = x.sq();
        w += &self.sq();
        integrate_ratio(self.c0.atan2(&x.c0), p, &w)
    }

    /// Integer power by repeated squaring (valid for `u_0 = 0` too, unlike the power
    /// recurrence); negative `n` takes the reciprocal of the positive power.
    pub fn powi(&self, n: i32) -> Self {
        let pos = match n.unsigned_abs() {
            0 => return Self::from_f64(1.0),
            1 => self.clone(),
            2 => self.sq(),
            e => {
                let mut e = e;
                let mut base = self.clone();
                let mut acc: Option<Self> = None;
                loop {
                    if e & 1 == 1 {
                        acc = Some(match acc {
                            None => base.clone(),
                            Some(a) => cauchy(&a, &base),
                        });
                    }
                    e >>= 1;
                    if e == 0 {
                        break;
                    }
                    base = base.sq();
                }
                acc.expect("exponent >= 3 has a set bit")
            }
        };
        if n < 0 {
            pos.recip()
        } else {
            pos
        }
    }
}
