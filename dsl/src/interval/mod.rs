//! The physics of one interval, below the constraint families: from jets of q, q', q''
//! to kinematics, dynamics, contact forces and torques as Taylor series ([`quantities`],
//! [`contact_forces`]), and the cost ([`cost`]). `nlp::interval` turns them into rows.

pub mod contact_forces;
pub mod cost;
pub mod presence;
pub mod quantities;
