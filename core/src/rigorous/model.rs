//! [`TaylorModel`]: construction, rigorous arithmetic and range bounds over tau in [0, 1].

use super::interval::{up, Iv};
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Unit roundoff of round-to-nearest f64, 2^-53.
const U: f64 = f64::EPSILON / 2.0;
/// Underflow slack per rounded product, 2^-1070 (one subnormal rounding errs by 2^-1075).
const ETA: f64 = f64::from_bits(16);
/// Bisection levels [`TaylorModel::bound_on`] spends below a piece where `p'` changes sign.
const REFINE_LEVELS: u32 = 12;
/// Most bisections of one [`TaylorModel::upper_bound_adaptive`] call (bounds its cost).
const MAX_BISECTIONS: usize = 4096;

/// Upper bound of the total rounding error of results that each went through one dot product
/// of at most `m` terms (`m = 1`: one rounded operation), where `abs_sum` is the computed sum of
/// the magnitudes of all their terms and `terms` counts them.
///
/// One result errs by at most `gamma_m` times its exact magnitude sum plus `m 2^-1075` from
/// underflow (Higham, "Accuracy and Stability of Numerical Algorithms", §2.1, §3.1). For
/// `m (m + 1) u <= 1`, `gamma_m <= (m + 1) u`, and the computed magnitude sum is at least half
/// the exact one up to underflow (its own error is far below 1/2 for `N <= 2^20`): hence
/// `2 (m + 1) u` and the generous `ETA` per term.
#[inline]
fn rounding_bound(m: usize, abs_sum: f64, terms: usize) -> f64 {
    up(up((2 * (m + 1)) as f64 * U * abs_sum) + up(terms as f64 * ETA))
}

/// `p(t)` for every `t` in `t`, by interval Horner.
#[inline]
fn horner(c: &[Iv], t: Iv) -> Iv {
    let (&top, rest) = c.split_last().expect("N >= 1");
    rest.iter().rev().fold(top, |acc, &ck| acc * t + ck)
}

/// A rigorous enclosure of a real function `f` of `tau in [0, 1]`: for every such `tau`,
/// `f(tau) - sum_k c[k] tau^k` lies in the remainder interval (exact real arithmetic).
#[derive(Clone, Copy, Debug)]
pub struct TaylorModel<const N: usize> {
    /// Coefficient of `tau^k` (always finite).
    c: [f64; N],
    /// Remainder interval (infinite for an unbounded model).
    r: Iv,
}

impl<const N: usize> TaylorModel<N> {
    /// Assembles a model; a non-finite coefficient or a NaN remainder gives [`Self::entire`].
    #[inline]
    fn checked(c: [f64; N], r: Iv) -> Self {
        const {
            assert!(N >= 1, "a TaylorModel needs a coefficient");
            assert!(N <= 1 << 20, "rounding_bound assumes N <= 2^20");
        }
        if c.iter().all(|x| x.is_finite()) && r.lo <= r.hi {
            TaylorModel { c, r }
        } else {
            Self::entire()
        }
    }

    /// The unbounded model (remainder [`Iv::ENTIRE`]): what every operation returns when it
    /// cannot prove anything better, and what it keeps returning afterwards.
    pub fn entire() -> Self {
        TaylorModel {
            c: [0.0; N],
            r: Iv::ENTIRE,
        }
    }

    /// The constant `x` (exact; non-finite `x` gives [`Self::entire`]).
    pub fn constant(x: f64) -> Self {
        let mut c = [0.0; N];
        c[0] = x;
        Self::checked(c, Iv::ZERO)
    }

    /// The exact polynomial `sum_k c[k] tau^k`.
    pub fn from_coeffs(c: [f64; N]) -> Self {
        Self::checked(c, Iv::ZERO)
    }

    /// The polynomial `c` with remainder `r`.
    pub fn with_remainder(c: [f64; N], r: Iv) -> Self {
        Self::checked(c, r)
    }

    /// A model of every `sum_k a_k tau^k` with `a_k` in `coeffs[k]` (any length): midpoints
    /// become coefficients, the rest goes into the remainder (`tau^k` lies in `[0, 1]`).
    pub fn from_iv_coeffs(coeffs: &[Iv]) -> Self {
        let mut c = [0.0; N];
        let mut r = Iv::ZERO;
        for (k, &a) in coeffs.iter().enumerate() {
            let left = if k < N {
                c[k] = a.mid();
                a - Iv::point(c[k])
            } else {
                a
            };
            // {d tau^k : tau in [0, 1]} = hull(0, d) for k >= 1.
            r = r + if k == 0 { left } else { left.hull(Iv::ZERO) };
        }
        Self::checked(c, r)
    }

    /// The coefficients, `tau^0` first.
    pub fn coeffs(&self) -> &[f64; N] {
        &self.c
    }

    /// The remainder interval.
    pub fn remainder(&self) -> Iv {
        self.r
    }

    /// Whether the remainder is finite (the model bounds something).
    pub fn is_bounded(&self) -> bool {
        self.r.is_finite()
    }

    /// `self + o`, coefficient-wise.
    fn add_model(&self, o: &Self) -> Self {
        let c: [f64; N] = std::array::from_fn(|k| self.c[k] + o.c[k]);
        let abs: f64 = c.iter().map(|x| x.abs()).sum();
        Self::checked(c, self.r + o.r + Iv::pm(rounding_bound(1, abs, 0)))
    }

    /// `-self` (exact).
    fn neg_model(&self) -> Self {
        TaylorModel {
            c: self.c.map(|x| -x),
            r: -self.r,
        }
    }

    /// `self - o`.
    fn sub_model(&self, o: &Self) -> Self {
        self.add_model(&o.neg_model())
    }

    /// `self * o`: the truncated product, its rounding, the dropped terms of degree `>= N`
    /// and the products involving remainders.
    fn mul_model(&self, o: &Self) -> Self {
        let mut c = [0.0; N];
        // high[j]: the coefficient of tau^(N + j), dropped below.
        let mut high = [0.0; N];
        // Computed magnitude sum of all N^2 products, for one rounding bound over every
        // coefficient (kept or dropped).
        let mut abs = 0.0;
        for (i, &ai) in self.c.iter().enumerate() {
            let (kept, dropped) = o.c.split_at(N - i);
            for (ck, &bj) in c[i..].iter_mut().zip(kept) {
                let p = ai * bj;
                *ck += p;
                abs += p.abs();
            }
            for (hj, &bj) in high.iter_mut().zip(dropped) {
                let p = ai * bj;
                *hj += p;
                abs += p.abs();
            }
        }
        // A dropped s tau^k lies in hull(0, s) since tau^k lies in [0, 1].
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        for &s in &high {
            if s < 0.0 {
                lo = (lo + s).next_down();
            } else {
                hi = up(hi + s);
            }
        }
        let mut r = Iv::pm(rounding_bound(N, abs, N * N)) + Iv::new(lo, hi);
        // Exact inputs (zero remainders) skip the cross terms.
        if o.r != Iv::ZERO {
            r = r + self.poly_range() * o.r;
        }
        if self.r != Iv::ZERO {
            r = r + o.poly_range() * self.r + self.r * o.r;
        }
        Self::checked(c, r)
    }

    /// The coefficients times `x` and a bound of their rounding error.
    fn scaled_coeffs(&self, x: f64) -> ([f64; N], f64) {
        let c = self.c.map(|ck| ck * x);
        let abs: f64 = c.iter().map(|x| x.abs()).sum();
        (c, rounding_bound(1, abs, N))
    }

    /// `self * x` for an f64 `x`.
    fn scale(&self, x: f64) -> Self {
        let (c, e) = self.scaled_coeffs(x);
        Self::checked(c, self.r * Iv::point(x) + Iv::pm(e))
    }

    /// `self * k` for every `k` in the interval: the polynomial times `mid(k)`, plus its range
    /// times `k - mid(k)`, plus the remainder times `k`.
    pub fn scale_iv(&self, k: Iv) -> Self {
        if k.lo == k.hi {
            return self.scale(k.lo);
        }
        let m = k.mid();
        let (c, e) = self.scaled_coeffs(m);
        let r = Iv::pm(e) + self.poly_range() * (k - Iv::point(m)) + self.r * k;
        Self::checked(c, r)
    }

    /// `self + x` for an f64 `x`.
    fn add_f64(&self, x: f64) -> Self {
        let mut c = self.c;
        c[0] += x;
        Self::checked(c, self.r + Iv::pm(rounding_bound(1, c[0].abs(), 0)))
    }

    /// `self + k` for every `k` in the interval.
    pub fn add_iv(&self, k: Iv) -> Self {
        let m = k.mid();
        let s = self.add_f64(m);
        Self::checked(s.c, s.r + (k - Iv::point(m)))
    }

    /// The remainder widened by `[-e, e]`.
    pub(super) fn widen(&self, e: f64) -> Self {
        Self::checked(self.c, self.r + Iv::pm(e))
    }

    /// Cheap enclosure of the polynomial over [0, 1]: `c0` plus the negative, resp. positive,
    /// higher coefficients (`tau^k` lies in `[0, 1]`), rounded outward.
    fn poly_range(&self) -> Iv {
        let (mut lo, mut hi) = (self.c[0], self.c[0]);
        for &ck in &self.c[1..] {
            if ck < 0.0 {
                lo = (lo + ck).next_down();
            } else {
                hi = up(hi + ck);
            }
        }
        Iv::new(lo, hi)
    }

    /// Cheap enclosure of the model over [0, 1] (coefficient signs, no subdivision).
    pub fn range(&self) -> Iv {
        self.poly_range() + self.r
    }

    /// The polynomial at one point, in interval Horner.
    fn poly_at(&self, t: f64) -> Iv {
        let t = Iv::point(t);
        let (&top, rest) = self.c.split_last().expect("N >= 1");
        rest.iter()
            .rev()
            .fold(Iv::point(top), |acc, &ck| acc * t + Iv::point(ck))
    }

    /// Enclosure of the model at one `tau` in [0, 1] ([`Iv::ENTIRE`] outside it).
    pub fn eval(&self, tau: f64) -> Iv {
        if (0.0..=1.0).contains(&tau) {
            self.poly_at(tau) + self.r
        } else {
            Iv::ENTIRE
        }
    }

    /// Enclosures of the derivative's coefficients, `p'` of degree `N - 2` (last one zero).
    fn derivative_coeffs(&self) -> [Iv; N] {
        std::array::from_fn(|k| match self.c.get(k + 1) {
            Some(&ck) => Iv::point(ck) * Iv::point((k + 1) as f64),
            None => Iv::ZERO,
        })
    }

    /// The piece `[a, b]` with the polynomial's enclosures at its ends.
    fn piece(&self, a: f64, b: f64) -> Piece {
        Piece {
            a,
            b,
            pa: self.poly_at(a),
            pb: self.poly_at(b),
        }
    }

    /// Enclosure of the polynomial over a piece: exact ends where `p'` has one sign, else
    /// the mean-value form, refined by bisection for up to `levels` more levels.
    fn poly_on(&self, d: &[Iv; N], p: Piece, levels: u32) -> Iv {
        let t = Iv { lo: p.a, hi: p.b };
        let dp = horner(d, t);
        if dp.lo >= 0.0 || dp.hi <= 0.0 {
            return p.pa.hull(p.pb);
        }
        // p(t) = p(m) + p'(xi) (t - m) with xi between m and t.
        let m = p.mid();
        let pm = self.poly_at(m);
        let mv = pm + dp * (t - Iv::point(m));
        // Once the slope term is down to rounding level, splitting buys nothing.
        let negligible =
            dp.mag() * (p.b - p.a) <= 16.0 * f64::EPSILON * pm.mag() + f64::MIN_POSITIVE;
        if levels == 0 || negligible {
            return mv;
        }
        let left = Piece { b: m, pb: pm, ..p };
        let right = Piece { a: m, pa: pm, ..p };
        let halves = self
            .poly_on(d, left, levels - 1)
            .hull(self.poly_on(d, right, levels - 1));
        // Both enclose the range, so their intersection does too.
        Iv::new(halves.lo.max(mv.lo), halves.hi.min(mv.hi))
    }

    /// Tight enclosure of the model over `[a, b]`, `0 <= a <= b <= 1` ([`Iv::ENTIRE`]
    /// otherwise): mean-value form `p(m) + p'([a, b]) [a - m, b - m]`, exact ends on
    /// monotone pieces, bisection near sign changes of `p'`; plus the remainder.
    pub fn bound_on(&self, a: f64, b: f64) -> Iv {
        if !((0.0..=b).contains(&a) && b <= 1.0) {
            return Iv::ENTIRE;
        }
        self.poly_on(&self.derivative_coeffs(), self.piece(a, b), REFINE_LEVELS) + self.r
    }

    /// Enclosure of the model over [0, 1]: the hull of [`Self::bound_on`] over `pieces` equal
    /// sub-intervals. The polynomial's overestimation falls as `O(1 / pieces^2)`.
    pub fn bound(&self, pieces: usize) -> Iv {
        if !self.r.is_finite() {
            return Iv::ENTIRE;
        }
        let n = pieces.max(1);
        let d = self.derivative_coeffs();
        // t_0 = 0 and t_n = 1 exactly; neighbouring pieces share their computed end.
        let t = |i: usize| i as f64 / n as f64;
        let mut pa = self.poly_at(0.0);
        let mut acc = pa;
        for i in 0..n {
            let (a, b) = (t(i), t(i + 1));
            let pb = self.poly_at(b);
            acc = acc.hull(self.poly_on(&d, Piece { a, b, pa, pb }, REFINE_LEVELS));
            pa = pb;
        }
        acc + self.r
    }

    /// An upper bound of the model's maximum over [0, 1], refined where it decides the
    /// answer: a piece is bisected (depth-first, at most `depth` levels, at most 4096
    /// bisections in all) only while its upper bound exceeds both `target` and the best lower
    /// bound of the maximum found so far (the polynomial at piece midpoints). The result is
    /// either `<= target` (the model is proved below it) or close to the true maximum plus
    /// the remainder's upper end.
    pub fn upper_bound_adaptive(&self, target: f64, depth: usize) -> f64 {
        if !self.r.is_finite() {
            return f64::INFINITY;
        }
        let mut s = Search {
            d: self.derivative_coeffs(),
            best: f64::NEG_INFINITY,
            budget: MAX_BISECTIONS,
            target,
            rhi: self.r.hi,
        };
        up(self.adapt(self.piece(0.0, 1.0), depth, &mut s) + self.r.hi)
    }

    /// Upper bound of the polynomial over `[a, b]` (see [`Self::upper_bound_adaptive`]).
    fn adapt(&self, p: Piece, depth: usize, s: &mut Search<N>) -> f64 {
        let m = p.mid();
        let pm = self.poly_at(m);
        s.best = s.best.max(pm.lo);
        let ub = self.poly_on(&s.d, p, 0).hi;
        let settled = up(ub + s.rhi) <= s.target || ub <= s.best + 4.0 * f64::EPSILON * ub.abs();
        if depth == 0 || settled || s.budget == 0 {
            return ub;
        }
        s.budget -= 1;
        let left = self.adapt(Piece { b: m, pb: pm, ..p }, depth - 1, s);
        left.max(self.adapt(Piece { a: m, pa: pm, ..p }, depth - 1, s))
            .min(ub)
    }
}

/// A sub-interval `[a, b]` of [0, 1] with enclosures of the polynomial at its ends (shared by
/// neighbours and halves, so each point is evaluated once).
#[derive(Clone, Copy)]
struct Piece {
    /// Lower end.
    a: f64,
    /// Upper end.
    b: f64,
    /// The polynomial at `a`.
    pa: Iv,
    /// The polynomial at `b`.
    pb: Iv,
}

impl Piece {
    /// A point of `[a, b]` near its middle (the mean-value form needs one inside).
    fn mid(&self) -> f64 {
        (0.5 * self.a + 0.5 * self.b).clamp(self.a, self.b)
    }
}

/// State of one [`TaylorModel::upper_bound_adaptive`] search.
struct Search<const N: usize> {
    /// Derivative coefficients.
    d: [Iv; N],
    /// Best lower bound of the polynomial's maximum so far.
    best: f64,
    /// Bisections left.
    budget: usize,
    /// The caller's target for the whole model.
    target: f64,
    /// Upper end of the remainder.
    rhi: f64,
}

/// Binary model ops (by value and by reference on the right) from the named methods.
macro_rules! model_ops {
    ($($trait:ident $method:ident $f:ident $assign:ident $am:ident),*) => {$(
        impl<const N: usize> $trait for TaylorModel<N> {
            type Output = Self;
            #[inline]
            fn $method(self, o: Self) -> Self {
                self.$f(&o)
            }
        }
        impl<const N: usize> $trait<&TaylorModel<N>> for TaylorModel<N> {
            type Output = Self;
            #[inline]
            fn $method(self, o: &Self) -> Self {
                self.$f(o)
            }
        }
        impl<const N: usize> $assign for TaylorModel<N> {
            #[inline]
            fn $am(&mut self, o: Self) {
                *self = self.$f(&o);
            }
        }
    )*};
}
model_ops!(
    Add add add_model AddAssign add_assign,
    Sub sub sub_model SubAssign sub_assign,
    Mul mul mul_model MulAssign mul_assign,
    Div div div_model DivAssign div_assign
);

/// Ops with an f64 on the right, from the named methods.
macro_rules! f64_ops {
    ($($trait:ident $method:ident $assign:ident $am:ident |$m:ident, $x:ident| $e:expr),*) => {$(
        impl<const N: usize> $trait<f64> for TaylorModel<N> {
            type Output = Self;
            #[inline]
            fn $method(self, $x: f64) -> Self {
                let $m = &self;
                $e
            }
        }
        impl<const N: usize> $assign<f64> for TaylorModel<N> {
            #[inline]
            fn $am(&mut self, $x: f64) {
                let $m = &*self;
                *self = $e;
            }
        }
    )*};
}
f64_ops!(
    Add add AddAssign add_assign |m, x| m.add_f64(x),
    Sub sub SubAssign sub_assign |m, x| m.add_f64(-x),
    Mul mul MulAssign mul_assign |m, x| m.scale(x),
    Div div DivAssign div_assign |m, x| m.scale_iv(Iv::point(1.0) / Iv::point(x))
);

impl<const N: usize> Neg for TaylorModel<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.neg_model()
    }
}

impl<const N: usize> TaylorModel<N> {
    /// `self / o = self * (1 / o)`.
    fn div_model(&self, o: &Self) -> Self {
        self.mul_model(&o.recip())
    }
}
