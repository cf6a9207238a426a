//! Closed real intervals with outward-rounded arithmetic.
//!
//! Each bound is computed in round-to-nearest and then moved one float outward
//! (`next_down` / `next_up`): a correctly rounded result is within half an ulp of the exact
//! one, so the step always reaches past it (also at overflow and underflow).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// One float down: a lower bound of the exact value `x` is the rounded result of.
#[inline]
pub(super) fn down(x: f64) -> f64 {
    x.next_down()
}

/// One float up: an upper bound of the exact value `x` is the rounded result of.
#[inline]
pub(super) fn up(x: f64) -> f64 {
    x.next_up()
}

/// The closed interval `[lo, hi]` of reals (`lo <= hi`; infinite ends mean unbounded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iv {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Iv {
    /// The whole real line: the answer whenever nothing better can be proved.
    pub const ENTIRE: Iv = Iv {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };
    /// `[0, 0]`.
    pub const ZERO: Iv = Iv { lo: 0.0, hi: 0.0 };

    /// `[lo, hi]`; [`Iv::ENTIRE`] if an end is NaN or `lo > hi`.
    #[inline]
    pub fn new(lo: f64, hi: f64) -> Iv {
        if lo <= hi {
            Iv { lo, hi }
        } else {
            Iv::ENTIRE
        }
    }

    /// `[x, x]`; [`Iv::ENTIRE`] for a NaN or infinite `x` (not a real number).
    #[inline]
    pub fn point(x: f64) -> Iv {
        if x.is_finite() {
            Iv { lo: x, hi: x }
        } else {
            Iv::ENTIRE
        }
    }

    /// `[-r, r]` for `r >= 0` ([`Iv::ENTIRE`] for a NaN `r`).
    #[inline]
    pub fn pm(r: f64) -> Iv {
        Iv::new(-r, r)
    }

    /// `lo <= hi` (false for a NaN end).
    #[inline]
    fn ordered(&self) -> bool {
        self.lo <= self.hi
    }

    /// The rounded-to-nearest ends `lo`, `hi` moved one float outward.
    #[inline]
    fn out(lo: f64, hi: f64) -> Iv {
        Iv::new(down(lo), up(hi))
    }

    /// A finite point of the interval near its centre (0 for an unbounded interval).
    pub fn mid(&self) -> f64 {
        if self.lo == self.hi {
            return self.lo;
        }
        // Halving first cannot overflow.
        let m = 0.5 * self.lo + 0.5 * self.hi;
        if m.is_finite() {
            m.clamp(self.lo, self.hi)
        } else {
            0.0
        }
    }

    /// A radius, rounded up, such that `[mid - rad, mid + rad]` contains the interval.
    pub fn rad(&self) -> f64 {
        if !self.ordered() {
            return f64::INFINITY;
        }
        let m = self.mid();
        up(m - self.lo).max(up(self.hi - m))
    }

    /// The smallest interval containing both.
    #[inline]
    pub fn hull(&self, o: Iv) -> Iv {
        // `min`/`max` drop a NaN, so a NaN end is caught first.
        if self.lo.is_nan() || self.hi.is_nan() || o.lo.is_nan() || o.hi.is_nan() {
            return Iv::ENTIRE;
        }
        Iv {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    /// Whether `x` lies in the interval.
    #[inline]
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// `max |x|` over the interval.
    #[inline]
    pub fn mag(&self) -> f64 {
        if !self.ordered() {
            return f64::INFINITY;
        }
        self.lo.abs().max(self.hi.abs())
    }

    /// `min |x|` over the interval (0 when it contains 0).
    #[inline]
    pub fn mig(&self) -> f64 {
        if self.lo > 0.0 {
            self.lo
        } else if self.hi < 0.0 {
            -self.hi
        } else {
            0.0
        }
    }

    /// Whether both ends are finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// `{x^2}`: tight, `[0, ..]` when the interval straddles 0.
    pub fn sqr(&self) -> Iv {
        if self.lo.is_nan() || self.hi.is_nan() {
            Iv::ENTIRE
        } else if self.lo >= 0.0 {
            Iv::new(down(self.lo * self.lo).max(0.0), up(self.hi * self.hi))
        } else if self.hi <= 0.0 {
            Iv::new(down(self.hi * self.hi).max(0.0), up(self.lo * self.lo))
        } else {
            Iv::new(0.0, up((self.lo * self.lo).max(self.hi * self.hi)))
        }
    }

    /// `{sqrt(x)}`; [`Iv::ENTIRE`] when `lo < 0` (partly outside the domain). IEEE square roots
    /// are correctly rounded, so one float outward suffices.
    pub fn sqrt(&self) -> Iv {
        if self.lo >= 0.0 {
            Iv::new(down(self.lo.sqrt()).max(0.0), up(self.hi.sqrt()))
        } else {
            Iv::ENTIRE
        }
    }

    /// `{1 / x}`; [`Iv::ENTIRE`] when the interval contains 0.
    pub fn recip(&self) -> Iv {
        if self.lo > 0.0 || self.hi < 0.0 {
            Iv::out(1.0 / self.hi, 1.0 / self.lo)
        } else {
            Iv::ENTIRE
        }
    }
}

impl Add for Iv {
    type Output = Iv;
    #[inline]
    fn add(self, o: Iv) -> Iv {
        Iv::out(self.lo + o.lo, self.hi + o.hi)
    }
}

impl Sub for Iv {
    type Output = Iv;
    #[inline]
    fn sub(self, o: Iv) -> Iv {
        Iv::out(self.lo - o.hi, self.hi - o.lo)
    }
}

impl Neg for Iv {
    type Output = Iv;
    #[inline]
    fn neg(self) -> Iv {
        Iv::new(-self.hi, -self.lo)
    }
}

/// The hull of four end products (or quotients), outward; a NaN one (`0 * inf`, `inf / inf`)
/// gives [`Iv::ENTIRE`].
#[inline]
fn hull4(p: [f64; 4]) -> Iv {
    if p.iter().any(|x| x.is_nan()) {
        return Iv::ENTIRE;
    }
    Iv::out(
        p[0].min(p[1]).min(p[2].min(p[3])),
        p[0].max(p[1]).max(p[2].max(p[3])),
    )
}

impl Mul for Iv {
    type Output = Iv;
    #[inline]
    fn mul(self, o: Iv) -> Iv {
        hull4([
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ])
    }
}

impl Div for Iv {
    type Output = Iv;
    /// [`Iv::ENTIRE`] when the divisor contains 0.
    #[inline]
    fn div(self, o: Iv) -> Iv {
        if o.lo > 0.0 || o.hi < 0.0 {
            hull4([
                self.lo / o.lo,
                self.lo / o.hi,
                self.hi / o.lo,
                self.hi / o.hi,
            ])
        } else {
            Iv::ENTIRE
        }
    }
}
