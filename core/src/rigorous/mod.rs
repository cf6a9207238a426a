//! Rigorous enclosures of functions of one local time `tau in [0, 1]`: Taylor models.
//!
//! A [`TaylorModel<N>`] is a polynomial `p(tau) = sum_{k<N} c_k tau^k` with f64 coefficients
//! plus an interval remainder `R`: it stands for every real function `f` with
//! `f(tau) - p(tau) in R` for all `tau in [0, 1]`, in exact real arithmetic. Each operation
//! keeps that true for its exact real result: the truncated terms of degree `>= N`, the
//! Lagrange remainder of an elementary function and every floating-point rounding go into `R`
//! (outward rounding; intervals are [`Iv`]). The domain is fixed to `[0, 1]` so that
//! `tau^k in [0, 1]` bounds any dropped term by its coefficient's sign.
//!
//! [`TaylorModel::bound`] then encloses the model over `[0, 1]` (converging to the exact range
//! as the pieces shrink) and [`TaylorModel::upper_bound_adaptive`] certifies a maximum against
//! a target, so a verifier can prove, not sample, that a motion meets its limits. The type
//! implements [`crate::Scalar`], so the generic kinematics and dynamics run on it unchanged.
//!
//! Whatever cannot be proved (NaN, overflow, `ln`/`sqrt`/`1/x` whose range reaches 0, `atan2`
//! across its branch cut) gives [`TaylorModel::entire`], an unbounded model every later
//! operation keeps unbounded: never a silently wrong enclosure, never a panic.
//!
//! Assumption, the one step not proved: libm's `sin`, `cos`, `exp`, `ln`, `atan` are not
//! correctly rounded, and their results are taken to be within 4 ulp (relative `2^-50`) plus
//! `2^-1072` of the exact value; glibc documents at most 1-2 ulp for these on x86_64. `sqrt`
//! and `+ - * /` are IEEE correctly rounded and need no assumption.

mod functions;
mod interval;
mod model;
#[cfg(test)]
mod tests;

pub use interval::Iv;
pub use model::TaylorModel;

/// Coefficients of the models mcmotion's verifier proves with (degree 7): on half an
/// interval of the examples the remainder of degree 8 is already far below the constraints'
/// scale, and a higher degree costs quadratically in every product.
pub const PROOF_COEFFS: usize = 8;

/// The model of the verifier's proof.
pub type ProofModel = TaylorModel<PROOF_COEFFS>;
