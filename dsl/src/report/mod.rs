//! Results a person can look at: SVG plots of forces, torques and friction over time
//! ([`plots`]) and a self-contained HTML page that plays the motion in 3D ([`viewer`]), with
//! the robot's STL/OBJ meshes ([`mesh`], found by [`mesh_search`]).

pub mod mesh;
pub mod mesh_search;
mod mesh_visuals;
pub mod plots;
pub mod viewer;

pub use mesh_search::MeshSearch;
pub use plots::write_plots;
pub use viewer::write_viewer;

use crate::problem::{Resolved, ResolvedQuantity};

/// The bounds on the base wrench's vertical force F_z (D2 component 5) of a resolved
/// problem, intersected over every such constraint; `None` when it has none.
pub fn fz_bounds(resolved: &Resolved) -> Option<(f64, f64)> {
    resolved
        .bounds
        .iter()
        .filter(|b| b.quantity == ResolvedQuantity::BaseWrench(5))
        .map(|b| (b.lower, b.upper))
        .reduce(|a, b| (a.0.max(b.0), a.1.min(b.1)))
}
