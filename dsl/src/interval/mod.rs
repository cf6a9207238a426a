//! Per-interval evaluation: jets of q, q', q'' from four control points per dof, then
//! kinematics, dynamics, contact forces and torques as Taylor series, and the cost.

pub mod contact_forces;
pub mod cost;
pub mod eval;
pub mod quantities;
