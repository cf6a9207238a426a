//! Contacts: a robot frame, its contact points, and the target pose on a surface.

use mcmotion_core::vocabulary::PoseComponent;
use nalgebra::Vector3;

/// One of the six pose components of a contact target, fixed or floating.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Component {
    /// The component equals this value.
    Fixed(f64),
    /// A decision variable, shared by every interval of the stance, within bounds.
    Floating {
        /// Lower bound (may be `-inf`).
        lower: f64,
        /// Upper bound (may be `inf`).
        upper: f64,
        /// Initial guess.
        init: f64,
    },
}

impl Component {
    /// Floating within `[lower, upper]`, starting at the midpoint (or 0 if unbounded).
    pub fn free(lower: f64, upper: f64) -> Self {
        let init = match (lower.is_finite(), upper.is_finite()) {
            (true, true) => 0.5 * (lower + upper),
            (true, false) => lower,
            (false, true) => upper,
            (false, false) => 0.0,
        };
        Component::Floating { lower, upper, init }
    }
    /// The fixed value, or the floating component's initial value.
    pub fn initial(&self) -> f64 {
        match *self {
            Component::Fixed(v) => v,
            Component::Floating { init, .. } => init,
        }
    }
    /// Whether the component is a decision variable.
    pub fn is_floating(&self) -> bool {
        matches!(self, Component::Floating { .. })
    }
}

/// Names of the six components, in order (the shared [`PoseComponent::NAMES`]).
pub const COMPONENT_NAMES: [&str; 6] = PoseComponent::NAMES;

/// A contact between a robot frame and an environment surface.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    /// Name used by phases.
    pub name: String,
    /// Robot frame (a link or joint name of the URDF).
    pub frame: String,
    /// Contact points in that frame (a foot: its sole corners).
    pub points: Vec<Vector3<f64>>,
    /// Surface name.
    pub surface: String,
    /// Friction coefficient, overriding the surface's.
    pub friction: Option<f64>,
    /// Pose of the robot frame in the surface frame: x, y, z, roll, pitch, yaw.
    pub target: [Component; 6],
}

impl Contact {
    /// A contact of `frame` with `surface` through `points`, its frame at the surface origin
    /// with the same orientation (set the target with [`Contact::at`] or [`Contact::target`]).
    pub fn new(name: &str, frame: &str, surface: &str, points: Vec<Vector3<f64>>) -> Self {
        Contact {
            name: name.to_string(),
            frame: frame.to_string(),
            points,
            surface: surface.to_string(),
            friction: None,
            target: [Component::Fixed(0.0); 6],
        }
    }
    /// Fixed target: position `xyz` and orientation `rpy` in the surface frame.
    pub fn at(mut self, xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        for k in 0..3 {
            self.target[k] = Component::Fixed(xyz[k]);
            self.target[3 + k] = Component::Fixed(rpy[k]);
        }
        self
    }
    /// Sets one component (0..6 = x, y, z, roll, pitch, yaw).
    pub fn target(mut self, component: usize, c: Component) -> Self {
        self.target[component] = c;
        self
    }
    /// Overrides the surface's friction coefficient.
    pub fn friction(mut self, mu: f64) -> Self {
        self.friction = Some(mu);
        self
    }
    /// The four corners of a rectangular sole of size `lx` by `ly`, centred at `centre` of
    /// the frame, in its xy plane.
    pub fn rectangle(centre: [f64; 3], lx: f64, ly: f64) -> Vec<Vector3<f64>> {
        let c = Vector3::new(centre[0], centre[1], centre[2]);
        [(1.0, 1.0), (1.0, -1.0), (-1.0, -1.0), (-1.0, 1.0)]
            .iter()
            .map(|(sx, sy)| c + Vector3::new(sx * lx / 2.0, sy * ly / 2.0, 0.0))
            .collect()
    }
}
