//! The sampled motion a report draws: phases, contacts, surfaces and samples (q, q', q'',
//! torques, D2, contact forces), behind [`Motion`] so that any record carrying them (such as
//! `mcmotion::output::MotionRecord`) can be plotted and viewed.

use serde::Serialize;

/// A phase of the solved motion.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhaseRecord {
    /// Name.
    pub name: String,
    /// Start time (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
    /// Intervals.
    pub intervals: usize,
    /// Active contacts.
    pub contacts: Vec<String>,
}

/// One contact point's force at a sample.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ForceRecord {
    /// Contact name.
    pub contact: String,
    /// Point index within the contact.
    pub point: usize,
    /// World position (m).
    pub position: [f64; 3],
    /// Force in the contact frame (N; z is the normal).
    pub local: [f64; 3],
    /// Force in world axes (N).
    pub world: [f64; 3],
}

/// The motion at one instant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SampleRecord {
    /// Motion time (s).
    pub t: f64,
    /// Phase index.
    pub phase: usize,
    /// Coordinates.
    pub q: Vec<f64>,
    /// Velocities.
    pub qd: Vec<f64>,
    /// Accelerations.
    pub qdd: Vec<f64>,
    /// Generalised forces with contacts (joint torques; base rows are the balance residual).
    pub tau: Vec<f64>,
    /// Base wrench D2 `[Mx, My, Mz, Fx, Fy, Fz]` at the world origin.
    pub d2: Option<[f64; 6]>,
    /// Contact point forces.
    pub forces: Vec<ForceRecord>,
}

/// A contact as declared.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ContactRecord {
    /// Name.
    pub name: String,
    /// Robot frame.
    pub frame: String,
    /// Surface.
    pub surface: String,
    /// Friction coefficient.
    pub mu: f64,
    /// Points in the robot frame.
    pub points: Vec<[f64; 3]>,
}

/// An environment surface.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SurfaceRecord {
    /// Name.
    pub name: String,
    /// Origin in the world.
    pub translation: [f64; 3],
    /// Rotation, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Display extent, if any.
    pub extent: Option<[f64; 3]>,
}

/// What the plots and the viewer read of a solved motion.
pub trait Motion {
    /// Problem name.
    fn name(&self) -> &str;
    /// Robot name.
    fn robot(&self) -> &str;
    /// Solver status, as shown in titles.
    fn status(&self) -> &str;
    /// Phases in time order.
    fn phases(&self) -> &[PhaseRecord];
    /// Contacts as declared.
    fn contacts(&self) -> &[ContactRecord];
    /// Environment surfaces.
    fn surfaces(&self) -> &[SurfaceRecord];
    /// Samples in time order.
    fn samples(&self) -> &[SampleRecord];
}
