//! User-defined constraint types: one generic function over the scalar, registered with the
//! [`#[mcmotion::constraint]`](crate::constraint) attribute, bounded over phases like the
//! built-in quantities.
//!
//! The function receives a [`Context`] (the interval's Taylor series of `q`, `q'`, `q''`,
//! joint torques, frame poses, the base wrench D2 and the contact forces) and returns the
//! quantity to bound:
//!
//! ```
//! use mcmotion::custom::Context;
//! use mcmotion::core::Scalar;
//!
//! /// Height of the torso above the mean height of the two soles.
//! #[mcmotion::constraint]
//! fn torso_height<S: Scalar>(ctx: &Context<S>) -> S {
//!     let [l, r] = [ctx.frame_position("l_sole")[2].clone(), ctx.frame_position("r_sole")[2].clone()];
//!     ctx.frame_position("torso")[2].clone() - (l + r) * 0.5
//! }
//!
//! // The attribute keeps the function and adds a registration type of the same name
//! // (`torso_height {}`), which the problem uses with bounds and a scope:
//! use mcmotion::problem::{ConstraintSpec, Scope};
//! let spec = ConstraintSpec::custom(torso_height {}, 0.5, f64::INFINITY, Scope::All);
//! # let _ = spec;
//! ```
//!
//! The optimiser evaluates the function on `Jet<Dual, K>` (Taylor series in the interval's
//! time with exact gradients), so the bound holds over whole intervals through the problem's
//! enclosure, exactly as for the built-in families; the dense verifier evaluates it on `f64`
//! and reports it as [`Family::Custom`](crate::constraints::Family::Custom), labelled with its
//! name.
//!
//! Names (`ctx.q("l_knee")`, `ctx.frame_position("torso")`, `ctx.force("left")`) are resolved
//! once, when the problem is resolved: the function is called with a probing context whose
//! values are all zero, every name it asks for is looked up, and an unknown one is a
//! [`NameError`] listing the nearest valid names (a
//! [`ProblemError`](crate::problem::ProblemError) of the problem). Evaluation then uses the
//! resolved indices. A name asked for only on some values (inside a branch the probe did not
//! take) is looked up when it is first reached; if it is unknown there, the value is NaN and
//! the evaluation fails with a non-finite row instead of panicking.
//!
//! This module depends on `mcmotion-core` only: the context reads a narrow view of one phase
//! (the model, the series, the kinematics, D2, the contacts and their forces) that the
//! runtime builds (`constraints::custom`), not the resolved problem.
//!
//! # Scalars
//!
//! Generic methods are not object-safe, so a registered constraint is a
//! [`CustomConstraint`] trait object whose [`evaluate`](CustomConstraint::evaluate) takes an
//! [`AnyContext`], an enum with one variant per scalar the library evaluates on, and returns
//! the matching [`AnyValue`]. Both enums, and the monomorphised calls of every registered
//! function, come from the `scalar_kinds!` list at the bottom of `any.rs`: a new scalar is one
//! line there (a plain scalar, or a jet base scalar for every Taylor order 3..=8).

mod any;
mod context;
mod names;

pub use any::{evaluate_on, AnyContext, AnyValue, JetContext, JetValue};
pub use context::Context;
pub(crate) use context::{ContactView, View};
pub(crate) use names::{nearest_list, prepare};
pub use names::{NameError, Names};

use mcmotion_core::Scalar;
use std::fmt;

/// A user-defined constraint type: the quantity it computes, on every scalar the library
/// evaluates on. Implemented for every [`ConstraintFn`] (what `#[mcmotion::constraint]`
/// generates); implement it by hand only for a constraint that is not one function.
pub trait CustomConstraint: Send + Sync + 'static {
    /// Name used in reports (the function's name).
    fn name(&self) -> &str;
    /// The quantity at `ctx`, on the scalar of `ctx` (the returned variant must match).
    fn evaluate(&self, ctx: AnyContext<'_, '_>) -> AnyValue;
}

/// A constraint written as one generic function (see the module documentation);
/// `#[mcmotion::constraint]` implements it for the registration type it generates.
pub trait ConstraintFn: Send + Sync + 'static {
    /// Name used in reports.
    const NAME: &'static str;
    /// The quantity at `ctx`.
    fn call<S: Scalar>(ctx: &Context<'_, S>) -> S;
}

impl fmt::Debug for dyn CustomConstraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "custom constraint `{}`", self.name())
    }
}

/// Two custom constraints are equal when they have the same name.
impl PartialEq for dyn CustomConstraint {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}
