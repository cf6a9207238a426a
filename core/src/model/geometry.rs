//! Link geometry read from the URDF (`<visual>`, `<collision>`). The dynamics never use it; it
//! is kept for the viewer (visuals) and for clearance rows (collision primitives). Mesh files
//! are named, never opened here.

use crate::model::Placement;
use std::path::PathBuf;

/// A URDF `<geometry>`.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A box centred on its frame, full edge lengths (m).
    Box {
        /// Edge lengths along x, y, z.
        size: [f64; 3],
    },
    /// A cylinder along its frame's z axis, centred on its frame.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// A capsule along z: a cylinder of `length` with hemispherical caps (urdfdom extension).
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the cylindrical part (m).
        length: f64,
    },
    /// A sphere centred on its frame.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A mesh file, as written in the URDF (`package://...`, `file://...` or a relative path).
    Mesh {
        /// The `filename` attribute, unresolved.
        filename: String,
        /// Scale per axis (`[1, 1, 1]` when absent).
        scale: [f64; 3],
    },
}

/// Whether a shape is drawn or collides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeRole {
    /// A `<visual>` element.
    Visual,
    /// A `<collision>` element.
    Collision,
}

/// One `<visual>` or `<collision>` element of a link.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// The link it belongs to (a link frame of the model).
    pub link: String,
    /// Visual or collision.
    pub role: ShapeRole,
    /// The geometry's frame in the link frame (`<origin>`).
    pub origin: Placement,
    /// What it is.
    pub geometry: Geometry,
    /// Colour (RGBA in 0..1) of a visual, from its material or the robot's named material.
    pub rgba: Option<[f64; 4]>,
}

/// Where the model was read from, to resolve relative and `package://` mesh names.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Source {
    /// The URDF file, when read from one.
    pub path: Option<PathBuf>,
    /// What the reader accepted with a warning (`path:line:column: message`, naming the
    /// link or joint; see [`UrdfOptions`](crate::model::UrdfOptions)).
    pub warnings: Vec<String>,
}
