//! Clamped uniform cubic B-splines: the trajectory of every joint (base dofs included) in a
//! motion phase.
//!
//! A phase of duration `T` with `n` knot spans ("intervals") of width `h = T / n` has
//! `m = n + 3` control points `P_0 .. P_{m-1}` and the knot vector
//! `[0, 0, 0, 0, h, 2h, .., (n-1)h, T, T, T, T]` (`n = 1` is a cubic Bezier curve).
//!
//! - [`ClampedCubic`] describes the knot structure and offers f64 reference evaluation
//!   (de Boor, Cox-de Boor basis and its derivatives), used by tests and dense verifiers;
//! - span matrices ([`ClampedCubic::span_matrix`], [`ClampedCubic::centred_span_matrix`]) give
//!   the exact cubic of one span as a linear map of its 4 active control points; in
//!   normalised local time they are f64 constants, so only the powers of `h` carry the
//!   dependence on the (decision variable) duration, see [`span_poly_centred`];
//! - [`ClampedCubic::velocity_ctrl`] / [`ClampedCubic::accel_ctrl`]: control points of the
//!   derivative splines, whose convex hulls bound q' and q'';
//! - [`c2_junction`]: the first three control points of a phase from the last three of the
//!   previous one, so that consecutive phases join with q, q', q'' continuous.
//!
//! Everything that depends on `h` (hence on `T`) is generic over [`crate::Scalar`], so values
//! and exact derivatives with respect to durations and control points flow through.
//!
//! Conventions: a span index `k` is in `0..n`; span `k` is `[k h, (k+1) h)` (the last span is
//! closed at `T`) and its active control points are `P_k .. P_{k+3}`. Knot indices `i` refer
//! to the full knot vector of length `n + 7`.

mod basis;
mod derivative;
mod junction;
mod refine;
mod span;

#[cfg(test)]
mod tests;

pub use basis::de_boor;
pub use junction::c2_junction;
pub use span::{horner, span_poly_centred, SpanMatrix, SpanPoly, UNIFORM_SPAN_MATRIX};

/// Knot structure of a clamped uniform cubic B-spline with `n_spans >= 1` knot spans.
///
/// It holds no duration: `T` is passed to each call because it is a decision variable that
/// may be a dual number or a jet.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ClampedCubic {
    n_spans: usize,
}

impl ClampedCubic {
    /// Spline degree (cubic).
    pub const DEGREE: usize = 3;

    /// A spline with `n_spans` knot spans. Panics if `n_spans == 0`.
    pub fn new(n_spans: usize) -> Self {
        assert!(
            n_spans >= 1,
            "a clamped cubic B-spline needs at least one span"
        );
        Self { n_spans }
    }

    /// Number of knot spans `n`.
    pub fn n_spans(&self) -> usize {
        self.n_spans
    }

    /// Number of control points `m = n + 3`.
    pub fn n_ctrl(&self) -> usize {
        self.n_spans + 3
    }

    /// Span width `h = T / n`.
    pub fn width<S: crate::Scalar>(&self, duration: &S) -> S {
        duration.clone() / self.n_spans as f64
    }

    /// Midpoint `(k + 1/2) h` of span `k`, the origin of the local time of [`SpanPoly`].
    pub fn span_mid<S: crate::Scalar>(&self, k: usize, duration: &S) -> S {
        assert!(
            k < self.n_spans,
            "span {k} out of range 0..{}",
            self.n_spans
        );
        self.width(duration) * (k as f64 + 0.5)
    }
}
