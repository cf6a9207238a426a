//! Results a person can look at: SVG plots of forces, torques and friction over time
//! ([`plots`]) and a self-contained HTML page that plays the motion in 3D ([`viewer`]), with
//! the robot's STL/OBJ meshes ([`mesh`], found by [`mesh_search`]); and the atomic file
//! writes every result goes through ([`atomic`]). A report reads a solved motion through
//! [`record::Motion`] and the robot's [`mcmotion_core::Model`], nothing else of mcmotion.

#![deny(missing_docs)]

pub mod atomic;
mod error;
pub mod mesh;
pub mod mesh_search;
mod mesh_visuals;
pub mod plots;
pub mod record;
pub mod viewer;

pub use error::ReportError;
pub use mesh_search::MeshSearch;
pub use plots::write_plots;
pub use viewer::write_viewer;
