//! mcmotion-core: the numeric foundation of mcmotion.
//!
//! - [`scalar`]: the [`Scalar`] trait (f64, num-dual duals, jets);
//! - [`model`]: robot [`Model`] read from URDF;
//!
//! Numeric code is generic over [`Scalar`], so one RNEA runs on `f64`, on dual numbers and on
//! truncated Taylor series of either.

pub mod jet;
pub mod model;
pub mod scalar;

pub use jet::Jet;
pub use model::{BaseKind, Inertia, Joint, JointKind, Limits, Model, ModelError, Placement};
pub use scalar::Scalar;
