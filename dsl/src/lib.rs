//! mcmotion: whole-body multi-contact motion generation by optimisation.
//!
//! The numeric core lives in [`mcmotion_core`], re-exported here as [`core`].
//!
//! A problem is written with [`motion!`] (see there) or with the builder API of
//! [`problem::Problem`], which is what the macro expands to; [`solve::solve`] transcribes
//! it, solves it with Ipopt and verifies the motion, and returns a [`solve::Solution`]. A
//! UR5 moving between two postures, at rest at both ends, in the least time its torque
//! limits allow:
//!
//! ```
//! use mcmotion::core::{BaseKind, Model};
//! use mcmotion::problem::{At, ConstraintSpec, Duration, Phase, Problem};
//! use mcmotion::solve::{solve, SolveSettings};
//!
//! let model = Model::from_urdf_file("../tests/data/robots/ur5_robot.urdf", BaseKind::Fixed)?;
//! let (start, end) = ([0.0, -1.6, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.2, 0.0, 0.0, 0.0]);
//! let names = model.dof_names();
//! let posture = |q: &[f64]| names.iter().cloned().zip(q.iter().copied()).collect();
//! let mut problem = Problem::new(model);
//! problem
//!     .named("ur5_point_to_point")
//!     .phase(Phase::new("move", Duration::free(0.2, 3.0), 5, &[]));
//! for (at, q) in [(At::Start("move".into()), &start), (At::End("move".into()), &end)] {
//!     problem.constrain(ConstraintSpec::Posture { at: at.clone(), dofs: posture(q) });
//!     problem.constrain(ConstraintSpec::Rest { at });
//! }
//! problem.options.velocity_limits = false; // the torques are the binding limit
//! problem.initial_interpolation(start.to_vec(), end.to_vec());
//!
//! let solution = solve(&problem, &SolveSettings::default())?;
//! assert!(solution.succeeded() && solution.report.holds());
//! let duration = solution.trajectory.duration();
//! assert!(duration > 0.2 && duration < 3.0, "{duration}");
//! println!("{solution}"); // the result table
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]
// `!(x > 0.0)` is deliberate throughout: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub use mcmotion_core as core;

// Lets the expansion of `#[mcmotion::constraint]` (which names `::mcmotion`) work inside the
// crate too.
extern crate self as mcmotion;

pub mod check;
pub mod cli;
pub mod constraints;
pub mod ctrl;
pub mod custom;
pub mod enclosure;
pub mod interval;
pub mod keyframes;
pub mod layout;
pub mod nlp;
pub mod output;
pub mod problem;
pub mod separating_planes;
/// Plots and the viewer (the `mcmotion-report` crate).
pub use mcmotion_report as report;
pub mod solution_table;
pub mod solve;
pub mod start;
/// The Ipopt backend (the `mcmotion-ipopt` crate): the [`solver::Nlp`] trait, the solver, its
/// options and statuses, cancellation.
pub use mcmotion_ipopt as solver;
pub mod summary;
pub mod trajectory;

pub use mcmotion_macros::{constraint, motion};
