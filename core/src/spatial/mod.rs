//! Small 3-D and spatial (6-D) algebra generic over [`Scalar`](crate::Scalar).
//!
//! nalgebra is used for the model's f64 constants; the quantities that move (and carry jets
//! or duals) use these plain types, which need only the `Scalar` operations. Products with
//! f64 constants are kept separate because scaling a dual or a jet is much cheaper than a
//! full product.

mod mat3;
mod motion;
mod vec3;

pub use mat3::Mat3;
pub use motion::{Force, Motion};
pub use vec3::Vec3;
