//! What the robot is: bodies, joints, inertias, limits and named frames (Pinocchio's `Model`).
//!
//! Body indices: body 0 is the root link (with every link welded to it); body `i + 1` is the
//! child of `joints[i]`. Joints are in topological order (a parent body always has a smaller
//! index than its children). With a fixed base, body 0 is welded to the world and its mass is
//! not counted (as Pinocchio does); with a free-flyer, the first six dofs are the base pose
//! `[x, y, z, roll, pitch, yaw]` (ZYX Euler: `R = Rz(yaw) Ry(pitch) Rx(roll)`).

mod error;
mod geometry;
mod reduce;
mod urdf;

pub use error::ModelError;
pub use geometry::{Geometry, Shape, ShapeRole, Source};
pub use urdf::{MissingMimic, NonPhysicalInertia, UrdfOptions};

use nalgebra::{Matrix3, Vector3};

/// How the root link is attached to the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseKind {
    /// The root link frame is the world frame.
    Fixed,
    /// Six base dofs `[x, y, z, roll, pitch, yaw]` (ZYX Euler) of the root link frame.
    FreeFlyer,
}

impl BaseKind {
    /// Number of dofs the base contributes (0 or 6).
    pub fn ndof(self) -> usize {
        match self {
            BaseKind::Fixed => 0,
            BaseKind::FreeFlyer => 6,
        }
    }
}

/// A rigid transform: a point `x` of the child frame is `rot * x + trans` in the parent frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Rotation child -> parent.
    pub rot: Matrix3<f64>,
    /// Child origin in the parent frame.
    pub trans: Vector3<f64>,
}

impl Placement {
    /// The identity transform.
    pub fn identity() -> Self {
        Placement {
            rot: Matrix3::identity(),
            trans: Vector3::zeros(),
        }
    }
    /// `self * other` (other's child frame expressed in self's parent frame).
    pub fn compose(&self, other: &Placement) -> Placement {
        Placement {
            rot: self.rot * other.rot,
            trans: self.rot * other.trans + self.trans,
        }
    }
    /// The inverse transform.
    pub fn inverse(&self) -> Placement {
        let rt = self.rot.transpose();
        Placement {
            rot: rt,
            trans: -(rt * self.trans),
        }
    }
    /// From URDF `xyz` and `rpy` (fixed-axis roll, pitch, yaw: `R = Rz(y) Ry(p) Rx(r)`).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Placement {
            rot: rpy_matrix(rpy),
            trans: Vector3::new(xyz[0], xyz[1], xyz[2]),
        }
    }
}

/// `Rz(y) Ry(p) Rx(r)` for `rpy = [r, p, y]`, the URDF and base-orientation convention.
pub fn rpy_matrix(rpy: [f64; 3]) -> Matrix3<f64> {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// Mass properties of a body, in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body-frame axes (kg m^2).
    pub rot: Matrix3<f64>,
}

impl Inertia {
    /// No mass.
    pub fn zero() -> Self {
        Inertia {
            mass: 0.0,
            com: Vector3::zeros(),
            rot: Matrix3::zeros(),
        }
    }
    /// [`Inertia::merged`], except that the rotational inertia of a massless part is kept
    /// (Pinocchio adds it too): how a fixed or locked joint's link joins its parent body.
    pub fn welded(&self, x: &Placement, other: &Inertia) -> Inertia {
        if self.mass + other.mass > 0.0 {
            self.merged(x, other)
        } else {
            Inertia {
                rot: self.rot + x.rot * other.rot * x.rot.transpose(),
                ..*self
            }
        }
    }
    /// The inertia of `other`, placed in this body by `x` (other's frame in this body's), added
    /// to this one (how fixed joints are merged).
    pub fn merged(&self, x: &Placement, other: &Inertia) -> Inertia {
        let m = self.mass + other.mass;
        if m <= 0.0 {
            return Inertia::zero();
        }
        let c_other = x.rot * other.com + x.trans;
        let com = (self.com * self.mass + c_other * other.mass) / m;
        let steiner = |mass: f64, d: Vector3<f64>| {
            (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * mass
        };
        let rot = self.rot
            + steiner(self.mass, self.com - com)
            + x.rot * other.rot * x.rot.transpose()
            + steiner(other.mass, c_other - com);
        Inertia { mass: m, com, rot }
    }
}

/// Joint limits from the URDF `<limit>` tag (infinite where the URDF gives none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Lower position (rad or m).
    pub lower: f64,
    /// Upper position (rad or m).
    pub upper: f64,
    /// Absolute velocity limit.
    pub velocity: f64,
    /// Absolute effort (torque or force) limit.
    pub effort: f64,
}

impl Limits {
    /// No limits at all.
    pub fn unbounded() -> Self {
        Limits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }
    /// The usable position range: `None` when unbounded or degenerate (`lower >= upper`, as
    /// in URDFs that write `lower="0" upper="0"` for "no limit").
    pub fn position(&self) -> Option<(f64, f64)> {
        (self.lower < self.upper && (self.lower.is_finite() || self.upper.is_finite()))
            .then_some((self.lower, self.upper))
    }
    /// The usable velocity limit: `None` when infinite or zero (a zero limit means unset).
    pub fn velocity_limit(&self) -> Option<f64> {
        (self.velocity.is_finite() && self.velocity > 0.0).then_some(self.velocity)
    }
    /// The usable effort limit: `None` when infinite or zero (a zero limit means unset).
    pub fn effort_limit(&self) -> Option<f64> {
        (self.effort.is_finite() && self.effort > 0.0).then_some(self.effort)
    }
}

/// The motion a 1-dof joint allows, about or along a unit axis of the joint frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Rotation about `axis` (URDF `revolute` or, with `continuous`, `continuous`).
    Revolute {
        /// Unit axis in the joint frame.
        axis: Vector3<f64>,
        /// True for a URDF `continuous` joint (no position limits).
        continuous: bool,
    },
    /// Translation along `axis`.
    Prismatic {
        /// Unit axis in the joint frame.
        axis: Vector3<f64>,
    },
}

/// A URDF `<mimic>` tag, recorded but not enforced: the joint stays an independent dof.
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// The joint it mimics.
    pub joint: String,
    /// `q = multiplier * q_joint + offset` in the URDF.
    pub multiplier: f64,
    /// Offset.
    pub offset: f64,
}

/// A moving 1-dof joint and the body it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// URDF joint name.
    pub name: String,
    /// Revolute or prismatic, with its axis.
    pub kind: JointKind,
    /// Parent body index (0 is the root body).
    pub parent: usize,
    /// Joint frame in the parent body frame at q = 0 (fixed joints above it folded in).
    pub placement: Placement,
    /// Index of this joint's dof in q (after the base dofs).
    pub idx_v: usize,
    /// Limits from the URDF.
    pub limits: Limits,
    /// Mass properties of the child body (its link plus every link welded to it).
    pub inertia: Inertia,
    /// URDF name of the child link (the body's name).
    pub child_link: String,
    /// URDF mimic tag, if any (ignored by the dynamics).
    pub mimic: Option<Mimic>,
}

/// A named frame attached to a body: every URDF link, and every joint frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Link or joint name.
    pub name: String,
    /// Body the frame is attached to.
    pub body: usize,
    /// Frame in the body frame.
    pub placement: Placement,
    /// Whether it is a link (`true`) or a joint frame.
    pub is_link: bool,
}

/// A robot: kinematic tree, mass properties, limits and frames.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// URDF robot name.
    pub name: String,
    /// Base attachment.
    pub base: BaseKind,
    /// URDF name of the root link.
    pub root_link: String,
    /// Mass properties of the root body (root link plus links welded to it).
    pub root_inertia: Inertia,
    /// Moving joints in topological order; `joints[i]` moves body `i + 1`.
    pub joints: Vec<Joint>,
    /// Every link and joint as a named frame.
    pub frames: Vec<Frame>,
    /// Gravity in the world frame (default `[0, 0, -9.81]`).
    pub gravity: Vector3<f64>,
    /// Visual and collision shapes of the links, in document order.
    pub shapes: Vec<Shape>,
    /// Where the model was read from.
    pub source: Source,
}

impl Model {
    /// Number of dofs (base dofs plus joints); q, q', q'' and tau all have this length.
    pub fn nv(&self) -> usize {
        self.base.ndof() + self.joints.len()
    }
    /// Number of bodies (root included).
    pub fn nbodies(&self) -> usize {
        self.joints.len() + 1
    }
    /// Parent body of body `b > 0`.
    pub fn parent(&self, b: usize) -> usize {
        self.joints[b - 1].parent
    }
    /// Mass properties of body `b`.
    pub fn inertia(&self, b: usize) -> &Inertia {
        if b == 0 {
            &self.root_inertia
        } else {
            &self.joints[b - 1].inertia
        }
    }
    /// Name of each dof: the base's `base_x .. base_yaw`, then the joint names.
    pub fn dof_names(&self) -> Vec<String> {
        let mut names: Vec<String> = match self.base {
            BaseKind::Fixed => vec![],
            BaseKind::FreeFlyer => [
                "base_x",
                "base_y",
                "base_z",
                "base_roll",
                "base_pitch",
                "base_yaw",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        };
        names.extend(self.joints.iter().map(|j| j.name.clone()));
        names
    }
    /// Index of the frame named `name`, or an error listing the nearest names.
    pub fn frame_id(&self, name: &str) -> Result<usize, ModelError> {
        lookup("frame", name, self.frames.iter().map(|f| f.name.as_str()))
    }
    /// Index in `joints` of the joint named `name`, or an error listing the nearest names.
    pub fn joint_id(&self, name: &str) -> Result<usize, ModelError> {
        lookup("joint", name, self.joints.iter().map(|j| j.name.as_str()))
    }
    /// Index of the dof named `name` (see [`Model::dof_names`]).
    pub fn dof_id(&self, name: &str) -> Result<usize, ModelError> {
        let names = self.dof_names();
        lookup("dof", name, names.iter().map(|s| s.as_str()))
    }
    /// Total mass of the moving bodies (the root's too with a free-flyer).
    pub fn total_mass(&self) -> f64 {
        let joints: f64 = self.joints.iter().map(|j| j.inertia.mass).sum();
        match self.base {
            BaseKind::Fixed => joints,
            BaseKind::FreeFlyer => joints + self.root_inertia.mass,
        }
    }
}

/// Position of `name` among `names`, or an error listing the nearest ones.
fn lookup<'a>(
    what: &'static str,
    name: &str,
    names: impl Iterator<Item = &'a str> + Clone,
) -> Result<usize, ModelError> {
    names
        .clone()
        .position(|n| n == name)
        .ok_or_else(|| ModelError::UnknownName {
            what,
            name: name.to_string(),
            near: nearest(name, names),
        })
}

/// Up to five names closest to `name` by edit distance, for error messages.
pub fn nearest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut scored: Vec<(usize, &str)> = candidates.map(|c| (edit_distance(name, c), c)).collect();
    scored.sort();
    scored.dedup_by(|a, b| a.1 == b.1);
    scored
        .into_iter()
        .take(5)
        .map(|(_, c)| c.to_string())
        .collect()
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}
