//! Constraint specifications beyond the built-in families (limits, friction, contacts).

use crate::custom::CustomConstraint;
use mcmotion_core::vocabulary::{PoseComponent, WrenchComponent};
use std::sync::Arc;

/// Which phases a continuous constraint covers.
#[derive(Clone, Debug, PartialEq)]
pub enum Scope {
    /// Every phase.
    All,
    /// The named phases.
    Phases(Vec<String>),
}

/// An instant of the motion.
#[derive(Clone, Debug, PartialEq)]
pub enum At {
    /// The start of the named phase.
    Start(String),
    /// The end of the named phase.
    End(String),
}

/// A continuous quantity of the motion that can be bounded over a phase.
#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    /// Component of the base wrench D2 at the world origin, world axes: 0..3 moment x, y, z;
    /// 3..6 force x, y, z (the paper's Eq. 16 bounds F_z = component 5).
    BaseWrench(usize),
    /// World position component (0, 1, 2 = x, y, z) of a robot frame's origin.
    FramePosition {
        /// Frame name.
        frame: String,
        /// Axis index.
        axis: usize,
    },
    /// ZYX Euler angle (0, 1, 2 = roll, pitch, yaw) of a robot frame in the world.
    FrameOrientation {
        /// Frame name.
        frame: String,
        /// Angle index.
        axis: usize,
    },
    /// World centre-of-mass component (0, 1, 2).
    Com(usize),
    /// A joint (or base) coordinate.
    Dof(String),
}

impl Quantity {
    /// How reports name it: `D2[Fz]`, `l_sole.z`, `l_sole.yaw`, `com.x`, or the dof's name.
    pub fn label(&self) -> String {
        let pick = |names: &[&str], k: usize| names.get(k).copied().unwrap_or("?").to_string();
        match self {
            Quantity::BaseWrench(k) => {
                format!("D2[{}]", pick(&WrenchComponent::NAMES, *k))
            }
            Quantity::FramePosition { frame, axis } => {
                format!("{frame}.{}", pick(&PoseComponent::NAMES[..3], *axis))
            }
            Quantity::FrameOrientation { frame, axis } => {
                format!("{frame}.{}", pick(&PoseComponent::NAMES[3..], *axis))
            }
            Quantity::Com(axis) => format!("com.{}", pick(&PoseComponent::NAMES[..3], *axis)),
            Quantity::Dof(name) => name.clone(),
        }
    }
}

/// A constraint the user adds to the problem.
#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintSpec {
    /// `lower <= quantity(t) <= upper` for every t of the scoped phases.
    Bound {
        /// What is bounded.
        quantity: Quantity,
        /// Lower bound (may be `-inf`).
        lower: f64,
        /// Upper bound (may be `inf`).
        upper: f64,
        /// Phases it covers.
        scope: Scope,
    },
    /// Coordinates equal given values at an instant (`(dof name, value)`).
    Posture {
        /// When.
        at: At,
        /// Dof names and values.
        dofs: Vec<(String, f64)>,
    },
    /// Every coordinate's velocity is zero at an instant (the robot is at rest).
    Rest {
        /// When.
        at: At,
    },
    /// Some world position components of a frame equal given values at an instant.
    FrameAt {
        /// When.
        at: At,
        /// Frame name.
        frame: String,
        /// Target x, y, z; `None` leaves a component free.
        position: [Option<f64>; 3],
    },
    /// The distance between a link's collision shapes and an obstacle box or a surface's
    /// box extent is at least `min` for every t of the scoped phases (see
    /// [`mcmotion_core::collision`] for the formulation).
    Avoid {
        /// Link name (with a collision primitive in the URDF or a declared shape).
        link: String,
        /// An obstacle, or a surface with an extent.
        with: String,
        /// Smallest distance (m), at least 0.
        min: f64,
        /// Phases it covers.
        scope: Scope,
    },
    /// Self-collision: the distance between the shapes of two links is at least `min` for
    /// every t of the scoped phases, for the given `pairs` or, when `pairs` is `None`, for
    /// every pair of links with shapes that are not adjacent in the kinematic tree (on the
    /// same body or parent and child body; links with mesh-only collisions are left out),
    /// less the pairs in `except`.
    AvoidSelf {
        /// Smallest distance (m), at least 0 ([`crate::problem::SELF_CLEARANCE`] by default).
        min: f64,
        /// The link pairs, or every non-adjacent pair of links with shapes.
        pairs: Option<Vec<(String, String)>>,
        /// Pairs left out (either order).
        except: Vec<(String, String)>,
        /// Phases it covers.
        scope: Scope,
    },
    /// `lower <= c(t) <= upper` for every t of the scoped phases, for a user-defined
    /// constraint type `c` (see [`crate::custom`]).
    Custom {
        /// The constraint (e.g. `Arc::new(knee_angle {})` for a function registered with
        /// `#[mcmotion::constraint]`).
        constraint: Arc<dyn CustomConstraint>,
        /// Lower bound (may be `-inf`).
        lower: f64,
        /// Upper bound (may be `inf`).
        upper: f64,
        /// Phases it covers.
        scope: Scope,
    },
}

impl ConstraintSpec {
    /// `lower <= c(t) <= upper` over `scope` for a user-defined constraint type.
    pub fn custom(c: impl CustomConstraint, lower: f64, upper: f64, scope: Scope) -> Self {
        ConstraintSpec::Custom {
            constraint: Arc::new(c),
            lower,
            upper,
            scope,
        }
    }
}

impl Scope {
    /// The named phases.
    pub fn phases(names: &[&str]) -> Self {
        Scope::Phases(names.iter().map(|n| n.to_string()).collect())
    }
}
