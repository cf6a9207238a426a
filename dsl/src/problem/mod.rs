//! The motion problem as a user states it: robot, surfaces, contacts, phases, constraints,
//! cost and options (paper Sections II-III), and its validation into resolved indices.
//!
//! ```text
//! let mut p = Problem::new(model);
//! p.surface(Surface::ground(0.8))
//!  .contact(Contact::new("left", "l_sole", "ground", Contact::rectangle([0.0; 3], 0.2, 0.1)))
//!  .phase(Phase::new("stand", Duration::free(0.5, 2.0), 8, &["left", "right"]));
//! ```

mod caps;
mod collision;
mod constraint;
mod contact;
mod environment;
mod error;
mod options;
mod phase;
mod resolve;

pub use collision::{CollisionShape, Obstacle, SELF_CLEARANCE};
pub use constraint::{At, ConstraintSpec, Quantity, Scope};
pub use contact::{Component, Contact, COMPONENT_NAMES};
pub use environment::Surface;
pub(crate) use error::finite;
pub use error::ProblemError;
pub use options::{
    Beta, ContactRows, CostWeights, Friction, Hessian, Options, WorkingSet, DEFAULT_DRIFT,
    FLIGHT_WEIGHT_SHARE, REFINE_ROUNDS, REFINE_TIME_FACTOR, REFINE_TIME_FLOOR,
    WORKING_SET_PATIENCE, WORKING_SET_ROUNDS,
};
pub use phase::{Duration, Phase, AUTO_FEWEST, AUTO_WIDTH};
pub use resolve::{
    ClearancePair, ClearanceTerm, Clearances, DiscreteKind, KnotKey, MarginKey, Obstruction,
    PlaneOwner, Resolved, ResolvedBound, ResolvedContact, ResolvedCustom, ResolvedDiscrete,
    ResolvedQuantity, Stance, CARRY_POINTS,
};

use mcmotion_core::{BaseKind, Model};
use std::sync::Arc;

/// Where the solver starts.
#[derive(Clone, Debug, PartialEq)]
pub enum InitialGuess {
    /// Every coordinate held constant at this posture (length `nv`).
    Posture(Vec<f64>),
    /// Every coordinate moving linearly in time from the first posture to the second.
    Interpolate(Vec<f64>, Vec<f64>),
    /// A decision vector from an earlier solve of a problem with the same layout.
    Warm(Vec<f64>),
    /// Static keyframes at the phase boundaries by inverse kinematics, near this reference
    /// posture, each phase moving between its two (see [`crate::keyframes`]).
    Keyframes(Vec<f64>),
}

/// A multi-contact motion problem, built step by step and checked by [`Problem::resolve`].
/// The crate's front page has a runnable example (a UR5 built, solved and checked);
/// [`crate::motion!`] writes the same builder calls from a spec.
#[derive(Clone, Debug)]
pub struct Problem {
    /// Name used in reports and output folders.
    pub name: String,
    /// The robot.
    pub model: Arc<Model>,
    /// Environment surfaces.
    pub surfaces: Vec<Surface>,
    /// Obstacle boxes (not contact surfaces), for clearance constraints.
    pub obstacles: Vec<Obstacle>,
    /// Collision shapes declared for links (replacing the URDF's for those links).
    pub collision_shapes: Vec<CollisionShape>,
    /// Contacts.
    pub contacts: Vec<Contact>,
    /// Phases in time order.
    pub phases: Vec<Phase>,
    /// User constraints.
    pub constraints: Vec<ConstraintSpec>,
    /// Options.
    pub options: Options,
    /// Initial guess (default: every coordinate zero).
    pub initial: InitialGuess,
}

impl Problem {
    /// An empty problem for `model`.
    pub fn new(model: Model) -> Self {
        let nv = model.nv();
        Problem {
            name: model.name.clone(),
            model: Arc::new(model),
            surfaces: vec![],
            obstacles: vec![],
            collision_shapes: vec![],
            contacts: vec![],
            phases: vec![],
            constraints: vec![],
            options: Options::default(),
            initial: InitialGuess::Posture(vec![0.0; nv]),
        }
    }
    /// Reads the robot from a URDF file.
    pub fn from_urdf(
        path: impl AsRef<std::path::Path>,
        base: BaseKind,
    ) -> Result<Self, ProblemError> {
        Ok(Problem::new(Model::from_urdf_file(path, base)?))
    }
    /// Renames the problem.
    pub fn named(&mut self, name: &str) -> &mut Self {
        self.name = name.to_string();
        self
    }
    /// Adds a surface.
    pub fn surface(&mut self, s: Surface) -> &mut Self {
        self.surfaces.push(s);
        self
    }
    /// Adds an obstacle box.
    pub fn obstacle(&mut self, o: Obstacle) -> &mut Self {
        self.obstacles.push(o);
        self
    }
    /// Declares a collision shape for a link.
    pub fn collision(&mut self, s: CollisionShape) -> &mut Self {
        self.collision_shapes.push(s);
        self
    }
    /// Adds a contact.
    pub fn contact(&mut self, c: Contact) -> &mut Self {
        self.contacts.push(c);
        self
    }
    /// Appends a phase.
    pub fn phase(&mut self, p: Phase) -> &mut Self {
        self.phases.push(p);
        self
    }
    /// Adds a constraint.
    pub fn constrain(&mut self, c: ConstraintSpec) -> &mut Self {
        self.constraints.push(c);
        self
    }
    /// Replaces the options.
    pub fn with_options(&mut self, o: Options) -> &mut Self {
        self.options = o;
        self
    }
    /// Starts from a posture held constant (length `nv`, model coordinates).
    pub fn initial_posture(&mut self, q: Vec<f64>) -> &mut Self {
        self.initial = InitialGuess::Posture(q);
        self
    }
    /// Starts from a linear interpolation between two postures over the whole motion.
    pub fn initial_interpolation(&mut self, from: Vec<f64>, to: Vec<f64>) -> &mut Self {
        self.initial = InitialGuess::Interpolate(from, to);
        self
    }
    /// Starts from static keyframes at the phase boundaries (inverse kinematics near
    /// `reference`: contacts and frame targets met, centre of mass over the support).
    pub fn initial_keyframes(&mut self, reference: Vec<f64>) -> &mut Self {
        self.initial = InitialGuess::Keyframes(reference);
        self
    }
    /// Starts from the decision vector of an earlier solve.
    pub fn warm_start(&mut self, x: Vec<f64>) -> &mut Self {
        self.initial = InitialGuess::Warm(x);
        self
    }
    /// Checks everything and resolves names to indices. A phase that leaves out its interval
    /// count gets [`Phase::floor_count`] here; [`crate::nlp::Transcription::of`] (and so
    /// [`crate::solve::solve`]) chooses it from the start motion instead.
    pub fn resolve(&self) -> Result<Resolved, ProblemError> {
        if self.phases.iter().any(|p| p.intervals.is_none()) {
            let mut p = self.clone();
            for ph in &mut p.phases {
                if ph.intervals.is_none() {
                    ph.intervals = Some(ph.floor_count());
                }
            }
            let mut r = resolve::resolve(&p)?;
            r.chosen_intervals = self.phases.iter().map(|p| p.intervals.is_none()).collect();
            return Ok(r);
        }
        resolve::resolve(self)
    }
}
