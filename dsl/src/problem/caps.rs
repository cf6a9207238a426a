//! Size and magnitude rules of a [`Problem`], checked before anything is allocated or sent
//! to Ipopt (the caps themselves are [`mcmotion_core::caps`], shared with `motion!`). One rule
//! per function; each error names the item at fault.

use super::{
    Component, ConstraintSpec, Duration, InitialGuess, Problem, ProblemError, Scope,
    COMPONENT_NAMES,
};
use crate::enclosure::Enclosure;
use mcmotion_core::caps;

fn invalid(msg: String) -> ProblemError {
    ProblemError::Invalid(msg)
}

/// Every rule of this file, in the order a reader would fix them.
pub(super) fn check(p: &Problem) -> Result<(), ProblemError> {
    something_moves(p)?;
    sizes(p)?;
    durations(p)?;
    weights(p)?;
    frictions(p)?;
    coordinates(p)?;
    bounds(p)?;
    scopes(p)?;
    Ok(())
}

/// A fixed-base robot with no moving joint has no trajectory to optimise.
fn something_moves(p: &Problem) -> Result<(), ProblemError> {
    if p.model.nv() == 0 {
        return Err(invalid(format!(
            "robot `{}` has nothing to move: a fixed base and no revolute, continuous or \
             prismatic joint (a single link, or links welded by fixed joints); give it a \
             free-flyer base or moving joints",
            p.model.name
        )));
    }
    Ok(())
}

/// Interval, grid and verifier counts within [`caps`].
fn sizes(p: &Problem) -> Result<(), ProblemError> {
    let total = p.phases.iter().fold(0usize, |s, ph| {
        s.saturating_add(ph.intervals.unwrap_or_else(|| ph.floor_count()))
    });
    caps::intervals(total).map_err(invalid)?;
    if let Enclosure::Grid(k) = p.options.enclosure {
        caps::grid(k, total).map_err(invalid)?;
    }
    caps::verifier(p.options.verifier_samples, total).map_err(invalid)
}

/// Phase durations at most [`caps::MAX_DURATION`].
fn durations(p: &Problem) -> Result<(), ProblemError> {
    for ph in &p.phases {
        let what = format!("duration of phase `{}`", ph.name);
        let longest = match ph.duration {
            Duration::Fixed(t) => t,
            Duration::Free { upper, .. } => upper,
        };
        caps::magnitude(&what, longest, caps::MAX_DURATION).map_err(invalid)?;
    }
    Ok(())
}

/// Cost weights at most [`caps::MAX_WEIGHT`].
fn weights(p: &Problem) -> Result<(), ProblemError> {
    let c = &p.options.cost;
    for (n, w) in [("a", c.a), ("b", c.b), ("c", c.c)] {
        caps::magnitude(&format!("cost weight {n}"), w, caps::MAX_WEIGHT).map_err(invalid)?;
    }
    Ok(())
}

/// Surface and contact frictions within [`caps::MIN_FRICTION`]..[`caps::MAX_FRICTION`].
fn frictions(p: &Problem) -> Result<(), ProblemError> {
    for s in p.surfaces.iter().filter(|s| !s.friction.is_nan()) {
        caps::friction(&format!("surface `{}`", s.name), s.friction).map_err(invalid)?;
    }
    for c in &p.contacts {
        if let Some(mu) = c.friction.filter(|m| !m.is_nan()) {
            caps::friction(&format!("contact `{}`", c.name), mu).map_err(invalid)?;
        }
    }
    Ok(())
}

/// Positions and angles at most [`caps::MAX_COORDINATE`].
fn coordinates(p: &Problem) -> Result<(), ProblemError> {
    let cap =
        |what: String, v: f64| caps::magnitude(&what, v, caps::MAX_COORDINATE).map_err(invalid);
    for s in &p.surfaces {
        for v in s.pose.trans.iter() {
            cap(format!("position of surface `{}`", s.name), *v)?;
        }
    }
    for c in &p.contacts {
        for v in c.points.iter().flat_map(|pt| pt.iter()) {
            cap(format!("contact point of `{}`", c.name), *v)?;
        }
        for (k, comp) in c.target.iter().enumerate() {
            let what = format!("target {} of contact `{}`", COMPONENT_NAMES[k], c.name);
            let values = match *comp {
                Component::Fixed(v) => vec![v],
                Component::Floating { lower, upper, init } => vec![lower, upper, init],
            };
            for v in values {
                cap(what.clone(), v)?;
            }
        }
    }
    let postures: Vec<(&str, &Vec<f64>)> = match &p.initial {
        InitialGuess::Posture(q) => vec![("initial posture", q)],
        InitialGuess::Keyframes(q) => vec![("keyframe reference posture", q)],
        InitialGuess::Interpolate(a, b) => {
            vec![("initial start posture", a), ("initial end posture", b)]
        }
        InitialGuess::Warm(_) => vec![],
    };
    let names = p.model.dof_names();
    for (what, q) in postures {
        for (v, n) in q.iter().zip(&names) {
            cap(format!("{what}, dof `{n}`"), *v)?;
        }
    }
    Ok(())
}

/// A bound or custom constraint as `(name, lower, upper, scope)`; `None` for the others.
fn ranged(c: &ConstraintSpec) -> Option<(String, f64, f64, &Scope)> {
    match c {
        ConstraintSpec::Bound {
            quantity,
            lower,
            upper,
            scope,
        } => Some((
            format!("bound on {}", quantity.label()),
            *lower,
            *upper,
            scope,
        )),
        ConstraintSpec::Custom {
            constraint,
            lower,
            upper,
            scope,
        } => Some((
            format!("custom constraint `{}`", constraint.name()),
            *lower,
            *upper,
            scope,
        )),
        _ => None,
    }
}

/// Bounds and custom-constraint ranges that constrain something and admit a finite value.
fn bounds(p: &Problem) -> Result<(), ProblemError> {
    for (what, lower, upper, _) in p.constraints.iter().filter_map(ranged) {
        if lower.is_nan() || upper.is_nan() {
            continue; // reported as not finite by `resolve`
        }
        caps::bound(&what, lower, upper).map_err(invalid)?;
    }
    Ok(())
}

/// The scope of an `avoid`, named for errors.
fn avoid_scope(c: &ConstraintSpec) -> Option<(String, &Scope)> {
    match c {
        ConstraintSpec::Avoid {
            link, with, scope, ..
        } => Some((format!("avoid {link} with {with}"), scope)),
        ConstraintSpec::AvoidSelf { scope, .. } => Some(("avoid self".to_string(), scope)),
        _ => None,
    }
}

/// `during [..]` lists that name at least one phase.
fn scopes(p: &Problem) -> Result<(), ProblemError> {
    let ranged_scopes = p
        .constraints
        .iter()
        .filter_map(ranged)
        .map(|(w, _, _, s)| (w, s));
    for (what, scope) in ranged_scopes.chain(p.constraints.iter().filter_map(avoid_scope)) {
        if matches!(scope, Scope::Phases(v) if v.is_empty()) {
            return Err(invalid(format!(
                "{what}: its phase list is empty, so it would constrain nothing (name phases, \
                 or use every phase)"
            )));
        }
    }
    Ok(())
}
