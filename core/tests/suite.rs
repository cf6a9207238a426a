//! The integration tests of mcmotion-core, one module per file, in one binary (one link
//! instead of twelve).

mod support;

mod golden;
mod lenient_urdf;
mod public_robots;
mod reduced_model;
mod robots;
mod taylor;
mod urdf;
mod urdf_errors;
mod urdf_fuzz;
mod urdf_positions;
mod urdf_rs_interchange;
mod urdf_semantics;
