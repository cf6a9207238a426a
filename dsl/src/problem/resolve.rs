//! Validation of a [`Problem`] and resolution of its names to indices.

use super::{
    finite, At, Component, ConstraintSpec, Duration, InitialGuess, Options, Phase, Problem,
    ProblemError, Quantity, Scope, Surface,
};
use crate::constraints::custom::{prepare, Names};
use crate::constraints::CustomConstraint;
use crate::enclosure::Enclosure;
use mcmotion_core::model::nearest;
use mcmotion_core::{BaseKind, Model, Placement};
use nalgebra::{Matrix3, Vector3};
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

/// A validated problem: every name resolved, every number checked.
#[derive(Clone, Debug)]
pub struct Resolved {
    /// Problem name.
    pub name: String,
    /// Robot.
    pub model: Arc<Model>,
    /// Surfaces.
    pub surfaces: Vec<Surface>,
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
    /// Continuous bounds.
    pub bounds: Vec<ResolvedBound>,
    /// Discrete constraints.
    pub discrete: Vec<ResolvedDiscrete>,
    /// User-defined constraints.
    pub customs: Vec<ResolvedCustom>,
    /// Options.
    pub options: Options,
    /// Initial guess.
    pub initial: InitialGuess,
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

fn check_options(o: &Options) -> Result<(), ProblemError> {
    if !(3..=8).contains(&o.order) {
        return Err(ProblemError::Invalid(format!(
            "Taylor order {} is outside 3..=8",
            o.order
        )));
    }
    if o.ne > o.order {
        return Err(ProblemError::Invalid(format!(
            "ne = {} exceeds the Taylor order {}",
            o.ne, o.order
        )));
    }
    if !(finite(|| "contact tolerance".to_string(), o.contact_tolerance)? >= 0.0) {
        return Err(ProblemError::Invalid(
            "the contact tolerance must not be negative".into(),
        ));
    }
    if let Enclosure::Grid(0) = o.enclosure {
        return Err(ProblemError::Invalid("Grid(0) has no sample".into()));
    }
    if o.verifier_samples < 2 {
        return Err(ProblemError::Invalid(
            "the verifier needs at least 2 samples per interval".into(),
        ));
    }
    for (n, w) in [("a", o.cost.a), ("b", o.cost.b), ("c", o.cost.c)] {
        if !(finite(|| format!("cost weight {n}"), w)? >= 0.0) {
            return Err(ProblemError::Invalid(format!(
                "cost weight {n} = {w} is negative"
            )));
        }
    }
    if let super::Beta::Optimised { lower, upper } = o.beta {
        if !(lower > 0.0 && upper >= lower && upper.is_finite()) {
            return Err(ProblemError::Invalid(format!(
                "beta bounds [{lower}, {upper}] must be positive and ordered"
            )));
        }
    }
    Ok(())
}

fn check_range(what: &str, lower: f64, upper: f64) -> Result<(), ProblemError> {
    if lower.is_nan() || upper.is_nan() {
        return Err(ProblemError::NotFinite {
            what: what.to_string(),
            value: f64::NAN,
        });
    }
    if lower > upper {
        return Err(ProblemError::Invalid(format!(
            "{what}: lower bound {lower} > upper bound {upper}"
        )));
    }
    Ok(())
}

fn check_phase(p: &Phase) -> Result<(), ProblemError> {
    if p.intervals == 0 {
        return Err(ProblemError::Invalid(format!(
            "phase `{}` has no interval",
            p.name
        )));
    }
    match p.duration {
        Duration::Fixed(t) => {
            if !(finite(|| format!("duration of phase `{}`", p.name), t)? > 0.0) {
                return Err(ProblemError::Invalid(format!(
                    "phase `{}`: duration {t} must be positive",
                    p.name
                )));
            }
        }
        Duration::Free { lower, upper, init } => {
            let what = format!("duration bounds of phase `{}`", p.name);
            for v in [lower, upper, init] {
                finite(|| what.clone(), v)?;
            }
            if !(lower > 0.0) || lower > upper || init < lower || init > upper {
                return Err(ProblemError::Invalid(format!(
                    "phase `{}`: duration bounds must satisfy 0 < lower <= init <= upper, got [{lower}, {upper}] init {init}",
                    p.name
                )));
            }
        }
    }
    Ok(())
}

/// World position of a contact's points at its target (floating components at their initial guess).
fn target_points(c: &ResolvedContact) -> Vec<Vector3<f64>> {
    let v = |k: usize| c.target[k].initial();
    let local = Placement::from_xyz_rpy([v(0), v(1), v(2)], [v(3), v(4), v(5)]);
    let x = c.surface_pose.compose(&local);
    c.points.iter().map(|p| x.rot * p + x.trans).collect()
}

/// Omega is invertible only if the phase's points are at least three and not on one line.
fn check_stance(phase: &str, pts: &[Vector3<f64>]) -> Result<(), ProblemError> {
    if pts.len() < 3 {
        return Err(ProblemError::DegenerateStance {
            phase: phase.to_string(),
            reason: format!(
                "{} contact point(s); at least 3 non-collinear points are needed",
                pts.len()
            ),
        });
    }
    let mean = pts.iter().sum::<Vector3<f64>>() / pts.len() as f64;
    let cov: Matrix3<f64> = pts
        .iter()
        .map(|p| (p - mean) * (p - mean).transpose())
        .sum();
    let mut ev: Vec<f64> = cov.symmetric_eigen().eigenvalues.iter().copied().collect();
    ev.sort_by(|a, b| b.total_cmp(a));
    if ev[1] <= 1e-10 * ev[0].max(1e-12) {
        return Err(ProblemError::DegenerateStance {
            phase: phase.to_string(),
            reason: "all contact points lie on one line".to_string(),
        });
    }
    Ok(())
}

fn check_posture(what: &str, q: &[f64], nv: usize) -> Result<(), ProblemError> {
    if q.len() != nv {
        return Err(ProblemError::Invalid(format!(
            "{what} has {} values, the model has {nv} dofs",
            q.len()
        )));
    }
    for (k, v) in q.iter().enumerate() {
        finite(|| format!("{what}[{k}]"), *v)?;
    }
    Ok(())
}

fn phase_index(names: &[&str], name: &str) -> Result<usize, ProblemError> {
    names
        .iter()
        .position(|n| *n == name)
        .ok_or_else(|| unknown("phase", name, names))
}

pub(super) fn resolve(p: &Problem) -> Result<Resolved, ProblemError> {
    let model = &p.model;
    let nv = model.nv();
    check_options(&p.options)?;
    if p.phases.is_empty() {
        return Err(ProblemError::Invalid("the problem has no phase".into()));
    }
    super::caps::check(p)?;
    unique("surface", p.surfaces.iter().map(|s| s.name.as_str()))?;
    unique("contact", p.contacts.iter().map(|c| c.name.as_str()))?;
    unique("phase", p.phases.iter().map(|c| c.name.as_str()))?;
    for s in &p.surfaces {
        for v in s.pose.rot.iter().chain(s.pose.trans.iter()) {
            finite(|| format!("pose of surface `{}`", s.name), *v)?;
        }
        if !(finite(|| format!("friction of surface `{}`", s.name), s.friction)? > 0.0) {
            return Err(ProblemError::Invalid(format!(
                "surface `{}`: friction must be positive",
                s.name
            )));
        }
    }
    let surface_names: Vec<&str> = p.surfaces.iter().map(|s| s.name.as_str()).collect();
    let mut contacts = Vec::new();
    for c in &p.contacts {
        if model.base == BaseKind::Fixed {
            return Err(ProblemError::Invalid(format!(
                "contact `{}`: contacts need a free-flyer base (the model has a fixed base)",
                c.name
            )));
        }
        let frame = model.frame_id(&c.frame)?;
        let surface = surface_names
            .iter()
            .position(|n| *n == c.surface)
            .ok_or_else(|| unknown("surface", &c.surface, &surface_names))?;
        if c.points.is_empty() {
            return Err(ProblemError::Invalid(format!(
                "contact `{}` has no contact point",
                c.name
            )));
        }
        for pt in &c.points {
            for v in pt.iter() {
                finite(|| format!("contact point of `{}`", c.name), *v)?;
            }
        }
        let mu = c.friction.unwrap_or(p.surfaces[surface].friction);
        if !(finite(|| format!("friction of contact `{}`", c.name), mu)? > 0.0) {
            return Err(ProblemError::Invalid(format!(
                "contact `{}`: friction must be positive",
                c.name
            )));
        }
        for (k, comp) in c.target.iter().enumerate() {
            let what = format!(
                "target {} of contact `{}`",
                super::COMPONENT_NAMES[k],
                c.name
            );
            match *comp {
                Component::Fixed(v) => {
                    finite(|| what.clone(), v)?;
                }
                Component::Floating { lower, upper, init } => {
                    check_range(&what, lower, upper)?;
                    finite(|| what.clone(), init)?;
                    if init < lower || init > upper {
                        return Err(ProblemError::Invalid(format!(
                            "{what}: initial value {init} is outside [{lower}, {upper}]"
                        )));
                    }
                }
            }
        }
        let f = &model.frames[frame];
        contacts.push(ResolvedContact {
            name: c.name.clone(),
            frame,
            body: f.body,
            points_body: c
                .points
                .iter()
                .map(|q| f.placement.rot * q + f.placement.trans)
                .collect(),
            points: c.points.clone(),
            surface,
            surface_pose: p.surfaces[surface].pose,
            mu,
            alpha: 1000.0 / (mu * c.points.len() as f64),
            target: c.target,
        });
    }
    let contact_names: Vec<&str> = p.contacts.iter().map(|c| c.name.as_str()).collect();
    let mut phase_contacts = Vec::new();
    for ph in &p.phases {
        check_phase(ph)?;
        unique("contact in a phase", ph.contacts.iter().map(|s| s.as_str()))?;
        let idx: Vec<usize> = ph
            .contacts
            .iter()
            .map(|n| {
                contact_names
                    .iter()
                    .position(|c| c == n)
                    .ok_or_else(|| unknown("contact", n, &contact_names))
            })
            .collect::<Result<_, _>>()?;
        if model.base == BaseKind::FreeFlyer {
            if idx.is_empty() {
                return Err(ProblemError::Invalid(format!(
                    "phase `{}` has no active contact: flight phases are not supported (the base wrench would have to be zero)",
                    ph.name
                )));
            }
            let pts: Vec<Vector3<f64>> = idx
                .iter()
                .flat_map(|&c| target_points(&contacts[c]))
                .collect();
            check_stance(&ph.name, &pts)?;
        }
        phase_contacts.push(idx);
    }
    // Stances: maximal runs of consecutive phases per contact.
    let mut stances: Vec<Stance> = Vec::new();
    let mut stance_of = Vec::new();
    for (j, active) in phase_contacts.iter().enumerate() {
        let mut row = Vec::new();
        for &c in active {
            let prev = stances
                .iter()
                .position(|s| s.contact == c && s.last + 1 == j);
            let s = match prev {
                Some(s) => {
                    stances[s].last = j;
                    s
                }
                None => {
                    stances.push(Stance {
                        contact: c,
                        first: j,
                        last: j,
                    });
                    stances.len() - 1
                }
            };
            row.push(s);
        }
        stance_of.push(row);
    }

    let phase_names: Vec<&str> = p.phases.iter().map(|s| s.name.as_str()).collect();
    let mut bounds = Vec::new();
    let mut discrete = Vec::new();
    let mut customs = Vec::new();
    let scope_phases = |scope: &Scope| -> Result<Vec<usize>, ProblemError> {
        match scope {
            Scope::All => Ok((0..p.phases.len()).collect()),
            Scope::Phases(names) => names.iter().map(|n| phase_index(&phase_names, n)).collect(),
        }
    };
    let instant = |at: &At| -> Result<(usize, bool), ProblemError> {
        match at {
            At::Start(n) => Ok((phase_index(&phase_names, n)?, false)),
            At::End(n) => Ok((phase_index(&phase_names, n)?, true)),
        }
    };
    let at_label = |at: &At| match at {
        At::Start(n) => format!("start of {n}"),
        At::End(n) => format!("end of {n}"),
    };
    for c in &p.constraints {
        match c {
            ConstraintSpec::Bound {
                quantity,
                lower,
                upper,
                scope,
            } => {
                let label = quantity.label();
                let (q, n) = match quantity {
                    Quantity::BaseWrench(k) => (ResolvedQuantity::BaseWrench(*k), 6),
                    Quantity::FramePosition { frame, axis } => (
                        ResolvedQuantity::FramePosition(model.frame_id(frame)?, *axis),
                        3,
                    ),
                    Quantity::FrameOrientation { frame, axis } => (
                        ResolvedQuantity::FrameOrientation(model.frame_id(frame)?, *axis),
                        3,
                    ),
                    Quantity::Com(axis) => (ResolvedQuantity::Com(*axis), 3),
                    Quantity::Dof(name) => (ResolvedQuantity::Dof(model.dof_id(name)?), usize::MAX),
                };
                let axis = match &q {
                    ResolvedQuantity::BaseWrench(k) | ResolvedQuantity::Com(k) => *k,
                    ResolvedQuantity::FramePosition(_, k)
                    | ResolvedQuantity::FrameOrientation(_, k) => *k,
                    ResolvedQuantity::Dof(_) => 0,
                };
                if axis >= n {
                    return Err(ProblemError::Invalid(format!(
                        "bound on {label}: component {axis} is out of range"
                    )));
                }
                if matches!(q, ResolvedQuantity::BaseWrench(_)) && model.base == BaseKind::Fixed {
                    return Err(ProblemError::Invalid(
                        "a base-wrench bound needs a free-flyer base".into(),
                    ));
                }
                check_range(&format!("bound on {label}"), *lower, *upper)?;
                let phases = scope_phases(scope)?;
                bounds.push(ResolvedBound {
                    quantity: q,
                    lower: *lower,
                    upper: *upper,
                    phases,
                    label,
                });
            }
            ConstraintSpec::Posture { at, dofs } => {
                let (phase, end) = instant(at)?;
                let mut v = Vec::new();
                for (name, val) in dofs {
                    let d = model.dof_id(name)?;
                    v.push((d, finite(|| format!("posture value of `{name}`"), *val)?));
                }
                discrete.push(ResolvedDiscrete {
                    phase,
                    end,
                    kind: DiscreteKind::Posture(v),
                    label: format!("posture at {}", at_label(at)),
                });
            }
            ConstraintSpec::Rest { at } => {
                let (phase, end) = instant(at)?;
                discrete.push(ResolvedDiscrete {
                    phase,
                    end,
                    kind: DiscreteKind::Rest,
                    label: format!("rest at {}", at_label(at)),
                });
            }
            ConstraintSpec::Custom {
                constraint,
                lower,
                upper,
                scope,
            } => {
                let name = constraint.name().to_string();
                check_range(&format!("custom constraint `{name}`"), *lower, *upper)?;
                let phases = scope_phases(scope)?;
                let first = phases.first().map_or("", |&j| phase_names[j]);
                let names = prepare(&**constraint, model, &contact_names, first)?;
                customs.push(ResolvedCustom {
                    constraint: constraint.clone(),
                    lower: *lower,
                    upper: *upper,
                    phases,
                    label: name,
                    names,
                });
            }
            ConstraintSpec::FrameAt {
                at,
                frame,
                position,
            } => {
                let (phase, end) = instant(at)?;
                let f = model.frame_id(frame)?;
                for v in position.iter().flatten() {
                    finite(|| format!("position of `{frame}`"), *v)?;
                }
                discrete.push(ResolvedDiscrete {
                    phase,
                    end,
                    kind: DiscreteKind::FrameAt(f, *position),
                    label: format!("{frame} at {}", at_label(at)),
                });
            }
        }
    }
    match &p.initial {
        InitialGuess::Posture(q) => check_posture("initial posture", q, nv)?,
        InitialGuess::Keyframes(q) => check_posture("keyframe reference posture", q, nv)?,
        InitialGuess::Interpolate(a, b) => {
            check_posture("initial start posture", a, nv)?;
            check_posture("initial end posture", b, nv)?;
        }
        InitialGuess::Warm(x) => {
            for (k, v) in x.iter().enumerate() {
                finite(|| format!("warm start x[{k}]"), *v)?;
            }
        }
    }
    Ok(Resolved {
        name: p.name.clone(),
        model: p.model.clone(),
        surfaces: p.surfaces.clone(),
        contacts,
        phases: p.phases.clone(),
        phase_contacts,
        stances,
        stance_of,
        bounds,
        discrete,
        customs,
        options: p.options.clone(),
        initial: p.initial.clone(),
    })
}
