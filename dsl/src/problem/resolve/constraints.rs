//! The user's constraints: one function per kind, in the order they are given.

use super::clearance::{Clearances, Shapes};
use super::{
    check_range, invalid, unknown, DiscreteKind, ResolvedBound, ResolvedCustom, ResolvedDiscrete,
    ResolvedQuantity,
};
use crate::custom::{prepare, CustomConstraint};
use crate::problem::{finite, At, ConstraintSpec, Problem, ProblemError, Quantity, Scope};
use mcmotion_core::BaseKind;
use std::sync::Arc;

/// The resolved constraints of a problem, by kind.
#[derive(Default)]
pub(super) struct Constraints {
    pub bounds: Vec<ResolvedBound>,
    pub discrete: Vec<ResolvedDiscrete>,
    pub customs: Vec<ResolvedCustom>,
    pub clearance: Clearances,
}

/// Phase names, to resolve scopes and instants.
struct Phases<'a>(Vec<&'a str>);

impl Phases<'_> {
    fn index(&self, name: &str) -> Result<usize, ProblemError> {
        self.0
            .iter()
            .position(|n| *n == name)
            .ok_or_else(|| unknown("phase", name, &self.0))
    }
    fn scope(&self, scope: &Scope) -> Result<Vec<usize>, ProblemError> {
        match scope {
            Scope::All => Ok((0..self.0.len()).collect()),
            Scope::Phases(names) => names.iter().map(|n| self.index(n)).collect(),
        }
    }
    /// Phase index, and whether at its end.
    fn instant(&self, at: &At) -> Result<(usize, bool), ProblemError> {
        match at {
            At::Start(n) => Ok((self.index(n)?, false)),
            At::End(n) => Ok((self.index(n)?, true)),
        }
    }
}

fn at_label(at: &At) -> String {
    match at {
        At::Start(n) => format!("start of {n}"),
        At::End(n) => format!("end of {n}"),
    }
}

/// Every constraint, in order.
pub(super) fn resolve(p: &Problem) -> Result<Constraints, ProblemError> {
    let phases = Phases(p.phases.iter().map(|s| s.name.as_str()).collect());
    let mut out = Constraints::default();
    let shapes = Shapes::of(p)?;
    for c in &p.constraints {
        match c {
            ConstraintSpec::Bound {
                quantity,
                lower,
                upper,
                scope,
            } => out
                .bounds
                .push(bound(p, &phases, quantity, *lower, *upper, scope)?),
            ConstraintSpec::Posture { at, dofs } => {
                out.discrete.push(posture(p, &phases, at, dofs)?)
            }
            ConstraintSpec::Rest { at } => out.discrete.push(rest(&phases, at)?),
            ConstraintSpec::Avoid {
                link,
                with,
                min,
                scope,
            } => out
                .clearance
                .avoid(p, &shapes, (link, with, *min), phases.scope(scope)?)?,
            ConstraintSpec::AvoidSelf {
                min,
                pairs,
                except,
                scope,
            } => out.clearance.avoid_self(
                p,
                &shapes,
                (*min, pairs.as_deref(), except),
                phases.scope(scope)?,
            )?,
            ConstraintSpec::Custom {
                constraint,
                lower,
                upper,
                scope,
            } => out
                .customs
                .push(custom(p, &phases, constraint, *lower, *upper, scope)?),
            ConstraintSpec::FrameAt {
                at,
                frame,
                position,
            } => out
                .discrete
                .push(frame_at(p, &phases, at, frame, position)?),
        }
    }
    Ok(out)
}

/// The quantity's names resolved, with the number of its components.
fn quantity(p: &Problem, quantity: &Quantity) -> Result<(ResolvedQuantity, usize), ProblemError> {
    let model = &p.model;
    Ok(match quantity {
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
    })
}

/// A bound on a known quantity and component, an ordered range, known phases.
fn bound(
    p: &Problem,
    phases: &Phases,
    quantity_spec: &Quantity,
    lower: f64,
    upper: f64,
    scope: &Scope,
) -> Result<ResolvedBound, ProblemError> {
    let label = quantity_spec.label();
    let (q, n) = quantity(p, quantity_spec)?;
    let axis = match &q {
        ResolvedQuantity::BaseWrench(k) | ResolvedQuantity::Com(k) => *k,
        ResolvedQuantity::FramePosition(_, k) | ResolvedQuantity::FrameOrientation(_, k) => *k,
        ResolvedQuantity::Dof(_) => 0,
    };
    if axis >= n {
        return Err(invalid(format!(
            "bound on {label}: component {axis} is out of range"
        )));
    }
    if matches!(q, ResolvedQuantity::BaseWrench(_)) && p.model.base == BaseKind::Fixed {
        return Err(invalid(
            "a base-wrench bound needs a free-flyer base".into(),
        ));
    }
    check_range(&format!("bound on {label}"), lower, upper)?;
    Ok(ResolvedBound {
        quantity: q,
        lower,
        upper,
        phases: phases.scope(scope)?,
        label,
    })
}

/// Known phase and dofs, finite values.
fn posture(
    p: &Problem,
    phases: &Phases,
    at: &At,
    dofs: &[(String, f64)],
) -> Result<ResolvedDiscrete, ProblemError> {
    let (phase, end) = phases.instant(at)?;
    let mut v = Vec::new();
    for (name, val) in dofs {
        let d = p.model.dof_id(name)?;
        v.push((d, finite(|| format!("posture value of `{name}`"), *val)?));
    }
    Ok(ResolvedDiscrete {
        phase,
        end,
        kind: DiscreteKind::Posture(v),
        label: format!("posture at {}", at_label(at)),
    })
}

/// A known phase.
fn rest(phases: &Phases, at: &At) -> Result<ResolvedDiscrete, ProblemError> {
    let (phase, end) = phases.instant(at)?;
    Ok(ResolvedDiscrete {
        phase,
        end,
        kind: DiscreteKind::Rest,
        label: format!("rest at {}", at_label(at)),
    })
}

/// An ordered range, known phases, and the names the constraint uses.
fn custom(
    p: &Problem,
    phases: &Phases,
    constraint: &Arc<dyn CustomConstraint>,
    lower: f64,
    upper: f64,
    scope: &Scope,
) -> Result<ResolvedCustom, ProblemError> {
    let name = constraint.name().to_string();
    check_range(&format!("custom constraint `{name}`"), lower, upper)?;
    let scoped = phases.scope(scope)?;
    let first = scoped.first().map_or("", |&j| phases.0[j]);
    let contacts: Vec<&str> = p.contacts.iter().map(|c| c.name.as_str()).collect();
    let names = prepare(&**constraint, &p.model, &contacts, first).map_err(|e| {
        ProblemError::InConstraint {
            constraint: name.clone(),
            error: Box::new(e.into()),
        }
    })?;
    Ok(ResolvedCustom {
        constraint: constraint.clone(),
        lower,
        upper,
        phases: scoped,
        label: name,
        names,
    })
}

/// A known phase and frame, finite coordinates.
fn frame_at(
    p: &Problem,
    phases: &Phases,
    at: &At,
    frame: &str,
    position: &[Option<f64>; 3],
) -> Result<ResolvedDiscrete, ProblemError> {
    let (phase, end) = phases.instant(at)?;
    let f = p.model.frame_id(frame)?;
    for v in position.iter().flatten() {
        finite(|| format!("position of `{frame}`"), *v)?;
    }
    Ok(ResolvedDiscrete {
        phase,
        end,
        kind: DiscreteKind::FrameAt(f, *position),
        label: format!("{frame} at {}", at_label(at)),
    })
}
