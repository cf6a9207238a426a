//! Rigid-body algorithms, one per file, generic over [`Scalar`](crate::Scalar) (Pinocchio-style:
//! the [`Model`](crate::Model) says what the robot is, [`Kinematics`] holds one evaluation).
//!
//! Generalised coordinates: with a free-flyer, `q[0..6] = [x, y, z, roll, pitch, yaw]` of the
//! root link (ZYX Euler), and `qd`, `qdd` are their plain time derivatives; the base rows of
//! `tau` are the generalised forces conjugate to those coordinates. The base wrench itself
//! (the paper's D2) is returned as a wrench at the world origin, world axes.

mod base;
mod com;
mod crba;
mod inertia;
mod joint_frame;
mod kinematics;
pub mod pinocchio;
mod point_forces;
mod rnea;

pub use base::{euler_rate_matrix, euler_rate_matrix_dot_times, rpy_of, rpy_rotation};
pub use com::center_of_mass;
pub use crba::crba;
pub use inertia::SpatialInertia;
pub use kinematics::{forward_kinematics, Kinematics};
pub use point_forces::point_force_torques;
pub use rnea::{nonlinear_effects, rnea, PointForce, Rnea};

#[cfg(test)]
mod tests;
