//! The clearance items of `motion!` as parsed: `obstacle`, `collision` (a shape declared for
//! a link) and `avoid` (a link clear of an obstacle or a surface's extent, or
//! self-collision).

use super::{Name, Num, Vec3};

/// `obstacle NAME at (x, y, z) [rpy (r, p, y)] size (lx, ly, lz)`.
#[derive(Clone, Debug)]
pub struct Obstacle {
    /// Name.
    pub name: Name,
    /// Centre in the world.
    pub xyz: Vec3,
    /// Orientation (zero when absent).
    pub rpy: Option<Vec3>,
    /// Edge lengths.
    pub size: Vec3,
}

/// The primitive of a `collision` item.
#[derive(Clone, Debug)]
pub enum Shape {
    /// `sphere(r)`.
    Sphere(Num),
    /// `capsule(r, length)` along the shape frame's z axis.
    Capsule(Num, Num),
    /// `cylinder(r, length)`, covered as the capsule that encloses it.
    Cylinder(Num, Num),
    /// `box(lx, ly, lz)`.
    Box(Vec3),
}

/// `collision LINK: SHAPE [at (x, y, z)] [rpy (r, p, y)]`.
#[derive(Clone, Debug)]
pub struct Collision {
    /// The link.
    pub link: Name,
    /// What it is.
    pub shape: Shape,
    /// Shape frame in the link frame.
    pub at: Option<Vec3>,
    /// See `at`.
    pub rpy: Option<Vec3>,
}

/// An `avoid` item.
#[derive(Clone, Debug)]
pub enum Avoid {
    /// `avoid LINK with OBSTACLE|SURFACE min NUM [during [..]]`.
    With {
        /// The link.
        link: Name,
        /// Obstacle or surface (with an extent).
        other: Name,
        /// Clearance (m).
        min: Num,
        /// Phases (all when absent).
        during: Option<Vec<Name>>,
    },
    /// `avoid self [min NUM] [pairs [(a, b), ..]] [except [(a, b), ..]] [during [..]]`.
    Itself {
        /// Clearance (the runtime default when absent).
        min: Option<Num>,
        /// Link pairs (every non-adjacent pair with shapes when absent).
        pairs: Option<Vec<(Name, Name)>>,
        /// Pairs left out.
        except: Vec<(Name, Name)>,
        /// Phases (all when absent).
        during: Option<Vec<Name>>,
    },
}
