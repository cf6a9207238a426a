//! Contacts, phases and stances: one rule per function.

use super::{check_range, invalid, unique, unknown, ResolvedContact, Stance};
use crate::problem::{finite, Component, Contact, Duration, Phase, Problem, ProblemError};
use mcmotion_core::vocabulary::PoseComponent;
use mcmotion_core::{BaseKind, Placement};
use nalgebra::{Matrix3, Vector3};

/// One contact: a free-flyer base, known frame and surface, finite points, a positive
/// friction and consistent target components.
pub(super) fn contact(p: &Problem, c: &Contact) -> Result<ResolvedContact, ProblemError> {
    let model = &p.model;
    if model.base == BaseKind::Fixed {
        return Err(invalid(format!(
            "contact `{}`: contacts need a free-flyer base (the model has a fixed base)",
            c.name
        )));
    }
    let frame = model.frame_id(&c.frame)?;
    let surface_names: Vec<&str> = p.surfaces.iter().map(|s| s.name.as_str()).collect();
    let surface = surface_names
        .iter()
        .position(|n| *n == c.surface)
        .ok_or_else(|| unknown("surface", &c.surface, &surface_names))?;
    points(c)?;
    let mu = c.friction.unwrap_or(p.surfaces[surface].friction);
    if !(finite(|| format!("friction of contact `{}`", c.name), mu)? > 0.0) {
        return Err(invalid(format!(
            "contact `{}`: friction must be positive",
            c.name
        )));
    }
    for (comp, target) in PoseComponent::ALL.iter().zip(&c.target) {
        target_component(c, *comp, target)?;
    }
    let f = &model.frames[frame];
    Ok(ResolvedContact {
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
    })
}

/// At least one contact point, all finite.
fn points(c: &Contact) -> Result<(), ProblemError> {
    if c.points.is_empty() {
        return Err(invalid(format!(
            "contact `{}` has no contact point",
            c.name
        )));
    }
    for v in c.points.iter().flat_map(|pt| pt.iter()) {
        finite(|| format!("contact point of `{}`", c.name), *v)?;
    }
    Ok(())
}

/// A finite fixed value, or an ordered range holding its initial value.
fn target_component(c: &Contact, k: PoseComponent, comp: &Component) -> Result<(), ProblemError> {
    let what = format!("target {} of contact `{}`", k.name(), c.name);
    match *comp {
        Component::Fixed(v) => {
            finite(|| what.clone(), v)?;
        }
        Component::Floating { lower, upper, init } => {
            check_range(&what, lower, upper)?;
            finite(|| what.clone(), init)?;
            if init < lower || init > upper {
                return Err(invalid(format!(
                    "{what}: initial value {init} is outside [{lower}, {upper}]"
                )));
            }
        }
    }
    Ok(())
}

/// One phase: intervals, duration, known distinct contacts and (on a free-flyer) a stance
/// that can carry the base wrench. Returns the phase's contact indices.
pub(super) fn phase(
    p: &Problem,
    contacts: &[ResolvedContact],
    ph: &Phase,
) -> Result<Vec<usize>, ProblemError> {
    intervals_and_duration(ph)?;
    unique("contact in a phase", ph.contacts.iter().map(|s| s.as_str()))?;
    let names: Vec<&str> = p.contacts.iter().map(|c| c.name.as_str()).collect();
    let idx: Vec<usize> = ph
        .contacts
        .iter()
        .map(|n| {
            names
                .iter()
                .position(|c| c == n)
                .ok_or_else(|| unknown("contact", n, &names))
        })
        .collect::<Result<_, _>>()?;
    // No contact on a free-flyer is a flight phase (`flight.rs`).
    if p.model.base == BaseKind::FreeFlyer && !idx.is_empty() {
        let pts: Vec<Vector3<f64>> = idx
            .iter()
            .flat_map(|&c| target_points(&contacts[c]))
            .collect();
        check_stance(&ph.name, &pts)?;
    }
    Ok(idx)
}

/// At least one interval; a positive fixed duration or consistent free bounds.
fn intervals_and_duration(p: &Phase) -> Result<(), ProblemError> {
    if p.intervals == Some(0) {
        return Err(invalid(format!("phase `{}` has no interval", p.name)));
    }
    match p.duration {
        Duration::Fixed(t) => {
            if !(finite(|| format!("duration of phase `{}`", p.name), t)? > 0.0) {
                return Err(invalid(format!(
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
                return Err(invalid(format!(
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

/// Fewest points of the contacts carried across a boundary for the others to fade: fewer
/// cannot carry a general wrench alone (three non-collinear points span the six components).
pub const CARRY_POINTS: usize = 3;

/// How each active contact of each phase fades (`interval::presence`): `(in from the
/// phase's start, out to its end)`, where it is made or broken there while contacts of at
/// least [`CARRY_POINTS`] points carry the robot across; nothing fades when `on` is false.
pub(super) fn fades(
    phase_contacts: &[Vec<usize>],
    contacts: &[ResolvedContact],
    on: bool,
) -> Vec<Vec<(bool, bool)>> {
    (0..phase_contacts.len())
        .map(|j| {
            let here = &phase_contacts[j];
            let side = |other: Option<usize>| -> Option<&[usize]> {
                let other = &phase_contacts[other?];
                let carried: usize = (here.iter().filter(|c| other.contains(c)))
                    .map(|&c| contacts[c].points.len())
                    .sum();
                (on && carried >= CARRY_POINTS).then_some(other)
            };
            let before = side(j.checked_sub(1));
            let after = side(Some(j + 1).filter(|&i| i < phase_contacts.len()));
            (here.iter())
                .map(|c| {
                    (
                        before.is_some_and(|o| !o.contains(c)),
                        after.is_some_and(|o| !o.contains(c)),
                    )
                })
                .collect()
        })
        .collect()
}

/// Stances: maximal runs of consecutive phases per contact, and the stance of each phase's
/// active contacts.
pub(super) fn stances(phase_contacts: &[Vec<usize>]) -> (Vec<Stance>, Vec<Vec<usize>>) {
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
    (stances, stance_of)
}
