//! [`WinDual`]: a gradient-carrying dual number whose gradient is stored densely only on a
//! *head* prefix `[0, hl)` plus one contiguous *window* `[lo, hi)` of the parameter space.
//!
//! Built for kinematic trees: order the parameters so that the ones every body depends on
//! (phase duration, base dofs, force weights) come first (the head, indices `< head`), then
//! the joints' parameters in depth-first joint order. A body's pose then depends on the head
//! and on the contiguous block of its own chain's joints, so its gradients are a few dozen
//! entries long instead of the full parameter count. An operation on two duals covers the
//! hull of their windows (and the longer head); entries outside a dual's ranges are zero and
//! are never read.
//!
//! [`DofOrder`] gives such a numbering for a robot model.
//!
//! Storage is a buffer of the full parameter count `n`, indexed by parameter, taken from and
//! returned to a thread-local free list, so the hot path does not call the allocator once the
//! list is warm; only the active ranges are ever written or read (a clone copies just those).
//! Constants carry no buffer at all.
//!
//! Arithmetic is deterministic (no FMA contraction, no dependence on the buffer's history):
//! the same operations give bitwise the same results on any thread.

#![warn(missing_docs)]

mod ops;
#[cfg(test)]
mod tests;
mod tree;

pub use tree::DofOrder;

use crate::Scalar;
use std::cell::RefCell;
use std::fmt;

/// A dual number with a head-plus-window sparse gradient (see the module documentation).
pub struct WinDual {
    /// Value.
    re: f64,
    /// Active head `[0, hl)`.
    hl: u32,
    /// Active window `[lo, hi)` (empty when `lo == hi`); always `hl <= lo` when non-empty.
    lo: u32,
    hi: u32,
    /// Gradient storage indexed by parameter (length `n`); `None` for a constant.
    buf: Option<Box<[f64]>>,
}

/// At most this many spare buffers are kept per thread and length.
const POOL_CAP: usize = 1 << 14;

/// Buffer lengths kept apart on each thread: the phases of one motion differ in their force
/// weights, so their intervals' duals differ in length, and one thread evaluates intervals of
/// several phases in a row. A single list of one length missed on every buffer of the
/// other phases (5-6 % of a solve's time in the allocator on the Talos walk, stop 50).
const POOL_LENGTHS: usize = 4;

/// Spare gradient buffers of a few lengths; the most recently used length first.
struct Pool {
    lists: Vec<(usize, Vec<Box<[f64]>>)>,
}

impl Pool {
    /// The list of buffers of length `n`, made (evicting the least recently used length when
    /// full) if there is none.
    #[inline]
    fn list(&mut self, n: usize) -> &mut Vec<Box<[f64]>> {
        if self.lists.first().is_some_and(|(len, _)| *len == n) {
            return &mut self.lists[0].1;
        }
        match self.lists.iter().position(|(len, _)| *len == n) {
            Some(i) => self.lists[..=i].rotate_right(1),
            None => {
                if self.lists.len() == POOL_LENGTHS {
                    self.lists.pop();
                }
                self.lists.insert(0, (n, Vec::new()));
            }
        }
        &mut self.lists[0].1
    }
}

thread_local! {
    /// Spare gradient buffers, by length.
    static POOL: RefCell<Pool> = const { RefCell::new(Pool { lists: Vec::new() }) };
}

/// A buffer of length `n` (contents unspecified) from the thread's free list.
#[inline]
fn acquire(n: usize) -> Box<[f64]> {
    let got = POOL
        .try_with(|p| p.borrow_mut().list(n).pop())
        .ok()
        .flatten();
    got.unwrap_or_else(|| vec![0.0; n].into_boxed_slice())
}

/// Returns a buffer to the thread's free list (or frees it).
#[inline]
fn release(b: Box<[f64]>) {
    let _ = POOL.try_with(|p| {
        let mut p = p.borrow_mut();
        let list = p.list(b.len());
        if list.len() < POOL_CAP {
            list.push(b);
        }
    });
}

impl Drop for WinDual {
    #[inline]
    fn drop(&mut self) {
        if let Some(b) = self.buf.take() {
            release(b);
        }
    }
}

impl WinDual {
    /// A constant (no gradient).
    #[inline]
    pub const fn constant(re: f64) -> Self {
        WinDual {
            re,
            hl: 0,
            lo: 0,
            hi: 0,
            buf: None,
        }
    }

    /// Parameter `index` of `n` with value `v`. Parameters `< head` are head parameters (kept
    /// densely from index 0), the others are window parameters. Use the same `n` and `head`
    /// for every variable of one computation.
    pub fn variable(v: f64, n: usize, head: usize, index: usize) -> Self {
        assert!(
            index < n && head <= n,
            "parameter {index} of {n} (head {head})"
        );
        assert!(n <= u32::MAX as usize, "too many parameters");
        let mut buf = acquire(n);
        buf[index] = 1.0;
        let i = index as u32;
        let (hl, lo, hi) = if index < head {
            // The head is dense from 0: zero what precedes the variable.
            buf[..index].fill(0.0);
            (i + 1, 0, 0)
        } else {
            (0, i, i + 1)
        };
        WinDual {
            re: v,
            hl,
            lo,
            hi,
            buf: Some(buf),
        }
    }

    /// The value.
    #[inline]
    pub fn re(&self) -> f64 {
        self.re
    }

    /// Total number of parameters (0 for a constant).
    pub fn len(&self) -> usize {
        self.buf.as_ref().map_or(0, |b| b.len())
    }

    /// Whether the gradient is structurally zero (a constant).
    pub fn is_empty(&self) -> bool {
        self.buf.is_none()
    }

    /// The active head length and window: entries outside are zero.
    pub fn ranges(&self) -> (usize, std::ops::Range<usize>) {
        (self.hl as usize, self.lo as usize..self.hi as usize)
    }

    /// Calls `f(index, derivative)` for every entry of the active ranges, increasing index.
    pub fn for_each_entry(&self, mut f: impl FnMut(usize, f64)) {
        if let Some(b) = &self.buf {
            for (i, v) in b[..self.hl as usize].iter().enumerate() {
                f(i, *v);
            }
            for i in self.lo as usize..self.hi as usize {
                f(i, b[i]);
            }
        }
    }

    /// The full gradient into `out` (length `n`; zeros outside the active ranges).
    pub fn gradient_into(&self, out: &mut [f64]) {
        out.fill(0.0);
        self.for_each_entry(|i, v| out[i] = v);
    }

    /// The full gradient as a vector of length `n`.
    pub fn gradient(&self, n: usize) -> Vec<f64> {
        let mut g = vec![0.0; n];
        self.gradient_into(&mut g);
        g
    }

    /// Derivative with respect to parameter `i`.
    pub fn derivative(&self, i: usize) -> f64 {
        match &self.buf {
            Some(b)
                if i < self.hl as usize || (self.lo as usize..self.hi as usize).contains(&i) =>
            {
                b[i]
            }
            _ => 0.0,
        }
    }

    /// Grows the active ranges to cover `[0, thl)` and `[tlo, thi)` (a buffer of length `n`
    /// is taken if there is none), zeroing the newly covered entries.
    #[inline]
    fn cover(&mut self, n: usize, thl: u32, tlo: u32, thi: u32) {
        if self.buf.is_some()
            && thl <= self.hl
            && (tlo >= thi || (self.lo <= tlo && thi <= self.hi && self.lo < self.hi))
        {
            return;
        }
        self.cover_slow(n, thl, tlo, thi);
    }

    #[cold]
    #[inline(never)]
    fn cover_slow(&mut self, n: usize, thl: u32, tlo: u32, thi: u32) {
        if self.buf.is_none() {
            self.buf = Some(acquire(n));
            self.hl = 0;
            self.lo = 0;
            self.hi = 0;
        }
        let (hl, lo, hi) = (self.hl, self.lo, self.hi);
        let mut nhl = hl.max(thl);
        let (mut nlo, mut nhi) = hull(lo, hi, tlo, thi);
        if nlo < nhi && nlo <= nhl {
            // Window and head touch: one dense head.
            nhl = nhl.max(nhi);
            nlo = 0;
            nhi = 0;
        }
        let buf = self.buf.as_mut().expect("just ensured");
        debug_assert_eq!(buf.len(), n, "duals of different parameter counts");
        zero_new(buf, 0, nhl, hl, lo, hi);
        if nlo < nhi {
            zero_new(buf, nlo, nhi, hl, lo, hi);
        }
        self.hl = nhl;
        self.lo = nlo;
        self.hi = nhi;
    }
}

/// Hull of two windows, either possibly empty.
#[inline]
fn hull(lo: u32, hi: u32, tlo: u32, thi: u32) -> (u32, u32) {
    if lo >= hi {
        (tlo, thi)
    } else if tlo >= thi {
        (lo, hi)
    } else {
        (lo.min(tlo), hi.max(thi))
    }
}

/// Zeroes `[s, e) \ ([0, hl) u [lo, hi))`.
#[inline]
fn zero_new(buf: &mut [f64], s: u32, e: u32, hl: u32, lo: u32, hi: u32) {
    let s = s.max(hl);
    let mut zero = |a: u32, b: u32| {
        if a < b {
            buf[a as usize..b as usize].fill(0.0);
        }
    };
    if lo < hi {
        zero(s, e.min(lo));
        zero(s.max(hi), e);
    } else {
        zero(s, e);
    }
}

impl Clone for WinDual {
    #[inline]
    fn clone(&self) -> Self {
        let buf = self.buf.as_ref().map(|b| {
            let mut nb = acquire(b.len());
            let (hl, lo, hi) = (self.hl as usize, self.lo as usize, self.hi as usize);
            nb[..hl].copy_from_slice(&b[..hl]);
            nb[lo..hi].copy_from_slice(&b[lo..hi]);
            nb
        });
        WinDual {
            re: self.re,
            hl: self.hl,
            lo: self.lo,
            hi: self.hi,
            buf,
        }
    }
}

impl fmt::Debug for WinDual {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut d = f.debug_struct("WinDual");
        d.field("re", &self.re);
        if let Some(b) = &self.buf {
            d.field("n", &b.len())
                .field("head", &&b[..self.hl as usize])
                .field("window_start", &self.lo)
                .field("window", &&b[self.lo as usize..self.hi as usize]);
        }
        d.finish()
    }
}

impl Default for WinDual {
    fn default() -> Self {
        WinDual::constant(0.0)
    }
}

/// `y += a * x` on the active ranges of `x` (`y` must cover them).
#[inline]
fn axpy(y: &mut [f64], a: f64, x: &WinDual) {
    if let Some(xb) = &x.buf {
        let (hl, lo, hi) = (x.hl as usize, x.lo as usize, x.hi as usize);
        axpy_slice(&mut y[..hl], a, &xb[..hl]);
        axpy_slice(&mut y[lo..hi], a, &xb[lo..hi]);
    }
}

#[inline(always)]
fn axpy_slice(y: &mut [f64], a: f64, x: &[f64]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += a * *x;
    }
}

/// `y += x` on the active ranges of `x`.
#[inline]
fn add_into(y: &mut [f64], x: &WinDual) {
    if let Some(xb) = &x.buf {
        let (hl, lo, hi) = (x.hl as usize, x.lo as usize, x.hi as usize);
        for (y, x) in y[..hl].iter_mut().zip(&xb[..hl]) {
            *y += *x;
        }
        for (y, x) in y[lo..hi].iter_mut().zip(&xb[lo..hi]) {
            *y += *x;
        }
    }
}

impl WinDual {
    /// `self.grad += a * x.grad` (the value is left alone).
    #[inline]
    fn grad_axpy(&mut self, a: f64, x: &WinDual) {
        if let Some(xb) = &x.buf {
            self.cover(xb.len(), x.hl, x.lo, x.hi);
            axpy(self.buf.as_mut().expect("covered"), a, x);
        }
    }

    /// `self.grad += ka * a.grad + kb * b.grad`, in one pass where the ranges agree.
    #[inline]
    fn grad_axpy2(&mut self, ka: f64, a: &WinDual, kb: f64, b: &WinDual) {
        match (&a.buf, &b.buf) {
            (None, None) => {}
            (Some(_), None) => self.grad_axpy(ka, a),
            (None, Some(_)) => self.grad_axpy(kb, b),
            (Some(ab), Some(bb)) => {
                if a.hl == b.hl && a.lo == b.lo && a.hi == b.hi {
                    self.cover(ab.len(), a.hl, a.lo, a.hi);
                    let y = self.buf.as_mut().expect("covered");
                    let (hl, lo, hi) = (a.hl as usize, a.lo as usize, a.hi as usize);
                    axpy2_slice(&mut y[..hl], ka, &ab[..hl], kb, &bb[..hl]);
                    axpy2_slice(&mut y[lo..hi], ka, &ab[lo..hi], kb, &bb[lo..hi]);
                } else {
                    let (lo, hi) = hull(a.lo, a.hi, b.lo, b.hi);
                    self.cover(ab.len(), a.hl.max(b.hl), lo, hi);
                    let y = self.buf.as_mut().expect("covered");
                    axpy(y, ka, a);
                    axpy(y, kb, b);
                }
            }
        }
    }

    /// `ka * a.grad + kb * b.grad` into fresh storage, with value `re`.
    #[inline]
    fn lincomb(re: f64, ka: f64, a: &WinDual, kb: f64, b: &WinDual) -> WinDual {
        match (&a.buf, &b.buf) {
            (None, None) => WinDual::constant(re),
            (Some(_), None) => a.scaled(re, ka),
            (None, Some(_)) => b.scaled(re, kb),
            (Some(ab), Some(bb)) => {
                if a.hl == b.hl && a.lo == b.lo && a.hi == b.hi {
                    let mut y = acquire(ab.len());
                    let (hl, lo, hi) = (a.hl as usize, a.lo as usize, a.hi as usize);
                    lin2_slice(&mut y[..hl], ka, &ab[..hl], kb, &bb[..hl]);
                    lin2_slice(&mut y[lo..hi], ka, &ab[lo..hi], kb, &bb[lo..hi]);
                    WinDual {
                        re,
                        hl: a.hl,
                        lo: a.lo,
                        hi: a.hi,
                        buf: Some(y),
                    }
                } else {
                    let mut out = a.scaled(re, ka);
                    out.grad_axpy(kb, b);
                    out
                }
            }
        }
    }

    /// A dual with value `re` and gradient `k * self.grad`.
    #[inline]
    fn scaled(&self, re: f64, k: f64) -> WinDual {
        let buf = self.buf.as_ref().map(|b| {
            let mut nb = acquire(b.len());
            let (hl, lo, hi) = (self.hl as usize, self.lo as usize, self.hi as usize);
            scale_slice(&mut nb[..hl], k, &b[..hl]);
            scale_slice(&mut nb[lo..hi], k, &b[lo..hi]);
            nb
        });
        WinDual {
            re,
            hl: self.hl,
            lo: self.lo,
            hi: self.hi,
            buf,
        }
    }

    #[inline]
    fn scale_grad(&mut self, k: f64) {
        let (hl, lo, hi) = (self.hl as usize, self.lo as usize, self.hi as usize);
        if let Some(b) = &mut self.buf {
            b[..hl].iter_mut().for_each(|v| *v *= k);
            b[lo..hi].iter_mut().for_each(|v| *v *= k);
        }
    }

    #[inline]
    fn div_grad(&mut self, k: f64) {
        let (hl, lo, hi) = (self.hl as usize, self.lo as usize, self.hi as usize);
        if let Some(b) = &mut self.buf {
            b[..hl].iter_mut().for_each(|v| *v /= k);
            b[lo..hi].iter_mut().for_each(|v| *v /= k);
        }
    }

    /// `f(self)` with `f(re) = v` and `f'(re) = d` (chain rule).
    #[inline]
    fn chain(&self, v: f64, d: f64) -> WinDual {
        self.scaled(v, d)
    }
}

#[inline(always)]
fn axpy2_slice(y: &mut [f64], ka: f64, a: &[f64], kb: f64, b: &[f64]) {
    for ((y, a), b) in y.iter_mut().zip(a).zip(b) {
        *y += *a * ka + *b * kb;
    }
}

#[inline(always)]
fn lin2_slice(y: &mut [f64], ka: f64, a: &[f64], kb: f64, b: &[f64]) {
    for ((y, a), b) in y.iter_mut().zip(a).zip(b) {
        *y = *a * ka + *b * kb;
    }
}

#[inline(always)]
fn scale_slice(y: &mut [f64], k: f64, x: &[f64]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y = *x * k;
    }
}

impl Scalar for WinDual {
    #[inline]
    fn from_f64(v: f64) -> Self {
        WinDual::constant(v)
    }
    #[inline]
    fn re(&self) -> f64 {
        self.re
    }
    #[inline]
    fn sqrt(&self) -> Self {
        let s = self.re.sqrt();
        self.chain(s, 0.5 / s)
    }
    #[inline]
    fn sin(&self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c)
    }
    #[inline]
    fn cos(&self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s)
    }
    #[inline]
    fn sin_cos(&self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    #[inline]
    fn atan(&self) -> Self {
        self.chain(self.re.atan(), 1.0 / (1.0 + self.re * self.re))
    }
    #[inline]
    fn atan2(&self, x: &Self) -> Self {
        // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2), finite on the axes.
        let r2 = self.re * self.re + x.re * x.re;
        WinDual::lincomb(self.re.atan2(x.re), x.re / r2, self, -self.re / r2, x)
    }
    #[inline]
    fn exp(&self) -> Self {
        let e = self.re.exp();
        self.chain(e, e)
    }
    #[inline]
    fn ln(&self) -> Self {
        self.chain(self.re.ln(), 1.0 / self.re)
    }
    #[inline]
    fn powi(&self, n: i32) -> Self {
        match n {
            0 => WinDual::constant(1.0),
            1 => self.clone(),
            _ => self.chain(self.re.powi(n), n as f64 * self.re.powi(n - 1)),
        }
    }
    #[inline]
    fn sq(&self) -> Self {
        self.chain(self.re * self.re, 2.0 * self.re)
    }
    #[inline]
    fn mul_ref(&self, rhs: &Self) -> Self {
        WinDual::lincomb(self.re * rhs.re, rhs.re, self, self.re, rhs)
    }
    #[inline]
    fn add_mul_assign(&mut self, a: &Self, b: &Self) {
        self.re += a.re * b.re;
        self.grad_axpy2(b.re, a, a.re, b);
    }
    #[inline]
    fn sub_mul_assign(&mut self, a: &Self, b: &Self) {
        self.re -= a.re * b.re;
        self.grad_axpy2(-b.re, a, -a.re, b);
    }
    #[inline]
    fn add_scaled_assign(&mut self, a: &Self, k: f64) {
        self.re += a.re * k;
        self.grad_axpy(k, a);
    }
    #[inline]
    fn add_assign_ref(&mut self, a: &Self) {
        self.re += a.re;
        if let Some(ab) = &a.buf {
            if self.buf.is_none() {
                // Copy instead of adding to zeros.
                let re = self.re;
                *self = a.clone();
                self.re = re;
                return;
            }
            self.cover(ab.len(), a.hl, a.lo, a.hi);
            add_into(self.buf.as_mut().expect("covered"), a);
        }
    }
}

impl WinDual {
    /// `self - a` in place (value and gradient).
    #[inline]
    fn sub_assign_ref(&mut self, a: &Self) {
        self.re -= a.re;
        self.grad_axpy(-1.0, a);
    }

    /// `self / b` in place.
    #[inline]
    fn div_assign_ref(&mut self, b: &Self) {
        let inv = 1.0 / b.re;
        let re = self.re * inv;
        if b.buf.is_none() {
            // Same rounding as a division by a constant.
            self.re /= b.re;
            self.div_grad(b.re);
            return;
        }
        // (a' b - b' a) / b^2.
        let (ka, kb) = (b.re * inv * inv, -self.re * inv * inv);
        self.scale_grad(ka);
        self.grad_axpy(kb, b);
        self.re = re;
    }
}
