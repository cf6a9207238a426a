//! Validation of a [`Problem`] and resolution of its names to indices.

mod clearance;
mod constraints;
mod contacts;
pub use contacts::CARRY_POINTS;
mod flight;
mod tight_bounds;

pub use clearance::{ClearancePair, ClearanceTerm, Clearances, Obstruction, PlaneOwner};

use super::{
    finite, Beta, Component, InitialGuess, Options, Phase, Problem, ProblemError, Surface,
};
use crate::custom::{CustomConstraint, Names};
use crate::enclosure::Enclosure;
use mcmotion_core::model::nearest;
use mcmotion_core::vocabulary::rules;
use mcmotion_core::{Model, Placement};
use nalgebra::Vector3;
use std::sync::Arc;

/// A contact with its names resolved.
#[derive(Clone, Debug)]
pub struct ResolvedContact {
    /// Contact name.
    pub name: String,
    /// Robot frame index.
    pub frame: usize,
    /// Body the frame is attached to.
    pub body: usize,
    /// Contact points in the robot frame.
    pub points: Vec<Vector3<f64>>,
    /// Contact points in the body frame.
    pub points_body: Vec<Vector3<f64>>,
    /// Surface index.
    pub surface: usize,
    /// Surface frame in the world.
    pub surface_pose: Placement,
    /// Friction coefficient.
    pub mu: f64,
    /// Tangential weight alpha = 1000 / (mu N) of Eq. 10.
    pub alpha: f64,
    /// Target pose components in the surface frame.
    pub target: [Component; 6],
}

/// A maximal run of consecutive phases in which one contact stays active; floating
/// components are shared over a stance, so the contact does not move while it is kept.
#[derive(Clone, Debug, PartialEq)]
pub struct Stance {
    /// Contact index.
    pub contact: usize,
    /// First phase of the run.
    pub first: usize,
    /// Last phase of the run (inclusive).
    pub last: usize,
}

/// A bounded quantity with its names resolved.
#[derive(Clone, Debug, PartialEq)]
pub enum ResolvedQuantity {
    /// D2 component 0..6.
    BaseWrench(usize),
    /// Frame index and axis.
    FramePosition(usize, usize),
    /// Frame index and Euler angle.
    FrameOrientation(usize, usize),
    /// CoM axis.
    Com(usize),
    /// Dof index.
    Dof(usize),
}

/// A continuous bound over some phases.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedBound {
    /// What is bounded.
    pub quantity: ResolvedQuantity,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Phase indices it covers.
    pub phases: Vec<usize>,
    /// Human-readable name for reports.
    pub label: String,
}

/// A user-defined constraint over some phases, with the names it uses resolved.
#[derive(Clone, Debug)]
pub struct ResolvedCustom {
    /// The constraint.
    pub constraint: Arc<dyn CustomConstraint>,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Phase indices it covers.
    pub phases: Vec<usize>,
    /// Human-readable name for reports (the constraint's name).
    pub label: String,
    /// The dofs, frames and contacts it uses.
    pub names: Names,
}

/// A constraint at an instant: the start (`end == false`) or end of a phase.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedDiscrete {
    /// Phase index.
    pub phase: usize,
    /// At the end of the phase rather than its start.
    pub end: bool,
    /// What must hold there.
    pub kind: DiscreteKind,
    /// Human-readable name for reports.
    pub label: String,
}

/// The condition of a [`ResolvedDiscrete`].
#[derive(Clone, Debug, PartialEq)]
pub enum DiscreteKind {
    /// Coordinates equal values.
    Posture(Vec<(usize, f64)>),
    /// All velocities zero.
    Rest,
    /// Frame position components equal values.
    FrameAt(usize, [Option<f64>; 3]),
}

/// A knot contact row: phase, interval, item (`slot * 6 + component`), row index
/// (`constraints::KnotRow::index`).
pub type KnotKey = (usize, usize, usize, usize);

/// A continuous constraint function of one interval: phase, interval, and its place in the
/// phase's list of continuous constraints (`constraints::continuous_specs`).
pub type MarginKey = (usize, usize, usize);

/// A validated problem: every name resolved, every number checked.
#[derive(Clone, Debug)]
pub struct Resolved {
    /// Problem name.
    pub name: String,
    /// Robot.
    pub model: Arc<Model>,
    /// Surfaces.
    pub surfaces: Vec<Surface>,
    /// Obstacle boxes.
    pub obstacles: Vec<super::Obstacle>,
    /// Contacts.
    pub contacts: Vec<ResolvedContact>,
    /// Phases as given.
    pub phases: Vec<Phase>,
    /// Active contact indices of each phase.
    pub phase_contacts: Vec<Vec<usize>>,
    /// Stances (contact activity runs).
    pub stances: Vec<Stance>,
    /// `stance_of[phase][slot]`: the stance of the phase's `slot`-th active contact.
    pub stance_of: Vec<Vec<usize>>,
    /// `fades[phase][slot]`: whether the contact fades in from the phase's start and out to
    /// its end (`interval::presence`; none without `Options::force_continuity`).
    pub fades: Vec<Vec<(bool, bool)>>,
    /// Continuous bounds.
    pub bounds: Vec<ResolvedBound>,
    /// Discrete constraints.
    pub discrete: Vec<ResolvedDiscrete>,
    /// User-defined constraints.
    pub customs: Vec<ResolvedCustom>,
    /// Clearance constraints (`avoid`), as ball pairs.
    pub clearance: Clearances,
    /// Options.
    pub options: Options,
    /// Initial guess.
    pub initial: InitialGuess,
    /// Knot contact rows left out because the other rows impose them (set at transcription,
    /// `nlp::dependent_knot_rows`).
    pub dependent_knots: std::collections::BTreeSet<KnotKey>,
    /// Per phase: whether its interval count was left to mcmotion (and chosen by it).
    pub chosen_intervals: Vec<bool>,
    /// Least margins of the Taylor rows, set from the proved tails of an earlier solve of
    /// the same intervals (`check::tail::tail_floors`); a function not listed has none.
    pub margin_floors: std::collections::BTreeMap<MarginKey, f64>,
}

impl Resolved {
    /// The least margin of the `i`-th continuous constraint of phase `j` on its interval `k`
    /// (0 unless a margin round set one).
    pub fn margin_floor(&self, j: usize, k: usize, i: usize) -> f64 {
        self.margin_floors.get(&(j, k, i)).copied().unwrap_or(0.0)
    }
}

fn unknown(what: &'static str, name: &str, names: &[&str]) -> ProblemError {
    ProblemError::Unknown {
        what,
        name: name.to_string(),
        near: nearest(name, names.iter().copied()),
    }
}

fn unique<'a>(
    what: &'static str,
    names: impl Iterator<Item = &'a str>,
) -> Result<(), ProblemError> {
    let mut seen = std::collections::HashSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(ProblemError::Duplicate {
                what,
                name: n.to_string(),
            });
        }
    }
    Ok(())
}

fn invalid(msg: String) -> ProblemError {
    ProblemError::Invalid(msg)
}

fn check_range(what: &str, lower: f64, upper: f64) -> Result<(), ProblemError> {
    if lower.is_nan() || upper.is_nan() {
        return Err(ProblemError::NotFinite {
            what: what.to_string(),
            value: f64::NAN,
        });
    }
    if lower > upper {
        return Err(invalid(format!(
            "{what}: lower bound {lower} > upper bound {upper}"
        )));
    }
    Ok(())
}

/// Every check, in the order a reader would fix them, then the names resolved to indices.
pub(super) fn resolve(p: &Problem) -> Result<Resolved, ProblemError> {
    options(&p.options)?;
    if p.phases.is_empty() {
        return Err(invalid("the problem has no phase".into()));
    }
    super::caps::check(p)?;
    unique("surface", p.surfaces.iter().map(|s| s.name.as_str()))?;
    unique("contact", p.contacts.iter().map(|c| c.name.as_str()))?;
    unique("phase", p.phases.iter().map(|c| c.name.as_str()))?;
    p.surfaces.iter().try_for_each(surface)?;
    clearance::obstacles(p)?;
    let contacts: Vec<ResolvedContact> = p
        .contacts
        .iter()
        .map(|c| contacts::contact(p, c))
        .collect::<Result<_, _>>()?;
    let phase_contacts: Vec<Vec<usize>> = p
        .phases
        .iter()
        .map(|ph| contacts::phase(p, &contacts, ph))
        .collect::<Result<_, _>>()?;
    flight::ends(p, &phase_contacts)?;
    let (stances, stance_of) = contacts::stances(&phase_contacts);
    let fades = contacts::fades(&phase_contacts, &contacts, p.options.force_continuity);
    let mut c = constraints::resolve(p)?;
    tight_bounds::check(p, &contacts, &phase_contacts, &c.bounds, &c.discrete)?;
    c.bounds.extend(flight::bounds(p, &phase_contacts));
    initial(&p.initial, p.model.nv())?;
    Ok(Resolved {
        name: p.name.clone(),
        model: p.model.clone(),
        surfaces: p.surfaces.clone(),
        obstacles: p.obstacles.clone(),
        contacts,
        phases: p.phases.clone(),
        phase_contacts,
        stances,
        stance_of,
        fades,
        bounds: c.bounds,
        discrete: c.discrete,
        customs: c.customs,
        clearance: c.clearance,
        options: p.options.clone(),
        initial: p.initial.clone(),
        dependent_knots: Default::default(),
        chosen_intervals: vec![false; p.phases.len()],
        margin_floors: Default::default(),
    })
}

/// The option rules of [`rules`], and non-negative cost weights.
fn options(o: &Options) -> Result<(), ProblemError> {
    rules::taylor_order(o.order).map_err(invalid)?;
    rules::ne(o.ne, o.order).map_err(invalid)?;
    finite(|| "contact tolerance".to_string(), o.contact_tolerance)?;
    rules::contact_tolerance(o.contact_tolerance).map_err(invalid)?;
    if let Some(t) = o.flight_tolerance {
        rules::flight_tolerance(t).map_err(invalid)?;
    }
    rules::contact_drift(o.drift).map_err(invalid)?;
    if let Enclosure::Grid(k) = o.enclosure {
        rules::grid_samples(k).map_err(invalid)?;
    }
    rules::verifier_samples(o.verifier_samples).map_err(invalid)?;
    if o.working_set_rounds == 0 {
        return Err(invalid(
            "the working set needs at least 1 exchange round".into(),
        ));
    }
    if o.working_set_patience == 0 {
        return Err(invalid(
            "the working set's patience must be at least 1 iteration".into(),
        ));
    }
    for (n, w) in [("a", o.cost.a), ("b", o.cost.b), ("c", o.cost.c)] {
        if !(finite(|| format!("cost weight {n}"), w)? >= 0.0) {
            return Err(invalid(format!("cost weight {n} = {w} is negative")));
        }
    }
    if let Beta::Optimised { lower, upper } = o.beta {
        rules::beta_bounds(lower, upper).map_err(invalid)?;
    }
    if let Some(t) = o.refine_time {
        if !(finite(|| "refinement time bound".to_string(), t)? > 0.0) {
            return Err(invalid(format!(
                "the refinement time bound must be positive (s), got {t}"
            )));
        }
    }
    Ok(())
}

/// A finite pose and a positive friction.
fn surface(s: &Surface) -> Result<(), ProblemError> {
    for v in s.pose.rot.iter().chain(s.pose.trans.iter()) {
        finite(|| format!("pose of surface `{}`", s.name), *v)?;
    }
    if !(finite(|| format!("friction of surface `{}`", s.name), s.friction)? > 0.0) {
        return Err(invalid(format!(
            "surface `{}`: friction must be positive",
            s.name
        )));
    }
    Ok(())
}

fn check_posture(what: &str, q: &[f64], nv: usize) -> Result<(), ProblemError> {
    if q.len() != nv {
        return Err(invalid(format!(
            "{what} has {} values, the model has {nv} dofs",
            q.len()
        )));
    }
    for (k, v) in q.iter().enumerate() {
        finite(|| format!("{what}[{k}]"), *v)?;
    }
    Ok(())
}

/// Postures of the model's size, finite values.
fn initial(guess: &InitialGuess, nv: usize) -> Result<(), ProblemError> {
    match guess {
        InitialGuess::Posture(q) => check_posture("initial posture", q, nv),
        InitialGuess::Keyframes(q) => check_posture("keyframe reference posture", q, nv),
        InitialGuess::Interpolate(a, b) => {
            check_posture("initial start posture", a, nv)?;
            check_posture("initial end posture", b, nv)
        }
        InitialGuess::Warm(x) => {
            for (k, v) in x.iter().enumerate() {
                finite(|| format!("warm start x[{k}]"), *v)?;
            }
            Ok(())
        }
    }
}
