//! The environment: named surfaces (ground, table top, platform) the robot can touch.

use mcmotion_core::Placement;

/// A named frame of the environment whose z axis is the surface normal (pointing out of the
/// surface, towards the robot).
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// Name used by contacts.
    pub name: String,
    /// Frame in the world.
    pub pose: Placement,
    /// Friction coefficient of contacts on it (a contact may override it).
    pub friction: f64,
    /// Optional box extent (x, y, z) below the frame, for plots and the viewer only.
    pub extent: Option<[f64; 3]>,
}

impl Surface {
    /// A surface at `xyz` with orientation `rpy` (ZYX Euler, like URDF) and friction `mu`.
    pub fn new(name: &str, xyz: [f64; 3], rpy: [f64; 3], mu: f64) -> Self {
        Surface {
            name: name.to_string(),
            pose: Placement::from_xyz_rpy(xyz, rpy),
            friction: mu,
            extent: None,
        }
    }
    /// The horizontal ground plane z = 0.
    pub fn ground(mu: f64) -> Self {
        Surface::new("ground", [0.0; 3], [0.0; 3], mu)
    }
    /// With a box extent, for display.
    pub fn with_extent(mut self, extent: [f64; 3]) -> Self {
        self.extent = Some(extent);
        self
    }
}
