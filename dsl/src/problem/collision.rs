//! What the robot must stay clear of: obstacle boxes of the environment, collision shapes
//! declared for links whose URDF has only meshes (or nothing), and the `avoid` constraints
//! themselves are [`crate::problem::ConstraintSpec::Avoid`] and
//! [`crate::problem::ConstraintSpec::AvoidSelf`].

use mcmotion_core::model::Geometry;
use mcmotion_core::Placement;

/// The default clearance of `avoid self` (m): the balls covering the shapes may touch but not
/// overlap (the covers already enclose the shapes).
pub const SELF_CLEARANCE: f64 = 0.0;

/// A box of the environment that the robot must not touch (not a contact surface).
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// Name used by `avoid`.
    pub name: String,
    /// The box frame in the world; the box is centred on it.
    pub pose: Placement,
    /// Edge lengths along the frame's x, y, z (m).
    pub size: [f64; 3],
}

impl Obstacle {
    /// A box of edge lengths `size` centred at `xyz`, oriented by `rpy` (ZYX Euler).
    pub fn new(name: &str, xyz: [f64; 3], rpy: [f64; 3], size: [f64; 3]) -> Self {
        Obstacle {
            name: name.to_string(),
            pose: Placement::from_xyz_rpy(xyz, rpy),
            size,
        }
    }
}

/// A collision shape stated in the problem for a link. A link with declared shapes collides
/// as those only (its URDF `<collision>` elements are then ignored).
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionShape {
    /// Link name (a link frame of the model).
    pub link: String,
    /// A sphere, capsule, cylinder or box (not a mesh).
    pub geometry: Geometry,
    /// The shape's frame in the link frame.
    pub origin: Placement,
}

impl CollisionShape {
    /// A sphere of `radius` centred at `at` in the link frame.
    pub fn sphere(link: &str, radius: f64, at: [f64; 3]) -> Self {
        CollisionShape {
            link: link.to_string(),
            geometry: Geometry::Sphere { radius },
            origin: Placement::from_xyz_rpy(at, [0.0; 3]),
        }
    }
    /// A capsule of `radius` and axis `length` along the z axis of the frame at `at`, `rpy`.
    pub fn capsule(link: &str, radius: f64, length: f64, at: [f64; 3], rpy: [f64; 3]) -> Self {
        CollisionShape {
            link: link.to_string(),
            geometry: Geometry::Capsule { radius, length },
            origin: Placement::from_xyz_rpy(at, rpy),
        }
    }
    /// A box of edge lengths `size` centred at `at`, oriented by `rpy`, in the link frame.
    pub fn cuboid(link: &str, size: [f64; 3], at: [f64; 3], rpy: [f64; 3]) -> Self {
        CollisionShape {
            link: link.to_string(),
            geometry: Geometry::Box { size },
            origin: Placement::from_xyz_rpy(at, rpy),
        }
    }
}
