//! mcmotion-core: the numeric foundation of mcmotion.
//!
//! - [`scalar`]: the [`Scalar`] trait (f64, num-dual duals, jets);
//! - [`dual`]: [`WinDual`], a dual with a head-plus-window sparse gradient (kinematic trees);
//! - [`model`]: robot [`Model`] read from URDF;
//! - [`spatial`]: 3-D and spatial vectors over a scalar;
//! - [`dynamics`]: forward kinematics, RNEA, CRBA, centre of mass;
//! - [`jet`]: truncated Taylor series [`Jet`] over any scalar;
//! - [`bspline`]: clamped uniform cubic B-splines, span polynomials, C2 junctions;
//! - [`tape`]: [`TVar`], a recording scalar for exact Hessians (forward-over-reverse);
//! - [`rigorous`]: [`TaylorModel`], rigorous polynomial-plus-interval enclosures over time;
//! - [`collision`]: balls covering link shapes, boxes, ball-ball distances and
//!   separating-plane rows for clearance, the exact ball-box distance;
//! - [`caps`] and [`vocabulary`]: sizes, names and option rules shared with `motion!`;
//!
//! Numeric code is generic over [`Scalar`], so one RNEA runs on `f64`, on dual numbers and on
//! truncated Taylor series of either.
#![deny(missing_docs)]

pub mod bspline;
pub mod caps;
pub mod collision;
pub mod dual;
pub mod dynamics;
pub mod jet;
pub mod model;
pub mod rigorous;
pub mod scalar;
pub mod spatial;
pub mod tape;
pub mod vocabulary;

pub use dual::WinDual;
pub use jet::Jet;
pub use model::{
    BaseKind, Inertia, Joint, JointKind, Limits, Model, ModelError, Placement, UrdfOptions,
};
pub use rigorous::{Iv, TaylorModel};
pub use scalar::Scalar;
pub use tape::TVar;
