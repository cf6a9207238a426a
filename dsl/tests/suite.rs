//! The integration tests of mcmotion, one module per file, in one binary: one test crate to
//! check and link instead of 34.

mod common;
#[path = "../../examples/all/mod.rs"]
mod examples;

mod arm_reach;
mod arm_torque_limits;
mod biped_weight_shift;
mod clearance;
mod cli_flags;
mod contact_changes;
mod contact_rows;
mod custom_constraint;
mod dependent_knots;
mod example_specs;
mod flight_phases;
mod force_continuity;
mod interrupt;
mod ipopt_hs071;
mod ipopt_validation;
mod junction_limits;
mod keyframes;
mod macro_build;
mod macro_snapshots;
mod module_graph;
mod nlp_derivatives;
mod nlp_determinism;
mod nlp_hessian;
mod nlp_structure;
mod problem_errors;
mod proved;
mod refine;
mod report_plots;
mod report_viewer;
mod results_folder;
mod start_jitter;
mod start_projection;
mod summary_snapshots;
mod urdf_warnings;
mod viewer_meshes;
mod working_set;
