//! Bounds that a contact or an instant's constraint holds at the bound itself.
//!
//! Bernstein rows keep every enclosed bound by a margin of at least
//! [`least_margin`] (the smoothing of the truncation estimate), at every instant of the
//! interval, its ends included. So `frame r_sole.z >= 0 during [swing]`, with the foot on
//! the floor at the swing's start and end, asks the rows for `z >= 1 mm` where the contact
//! holds `z = 0` within its drift: no motion satisfies them, and Ipopt runs to its
//! iteration limit (measured on a Talos side step written from scratch: 500 iterations and
//! 58.6 s, against 38 iterations and 4.5 s with the bound at -2 mm; docs/decisions.md, stop
//! 47). Such a spec is refused before the solve, with the instant, what pins the quantity
//! there, and the fix.

use super::ResolvedQuantity;
use super::{invalid, DiscreteKind, ResolvedBound, ResolvedContact, ResolvedDiscrete};
use crate::enclosure::{least_margin, Enclosure};
use crate::problem::{Component, Problem, ProblemError};

/// What holds a bounded quantity at one value at an instant.
struct Pin {
    /// The range of values it may take there (a floating contact's components move it).
    range: (f64, f64),
    /// How far the rows that hold it may leave it (a contact's drift band; 0 for discrete
    /// equalities, held to Ipopt's tolerance).
    room: f64,
    /// What it is, for the message.
    what: String,
}

/// Refuses a Bernstein-enclosed bound on a frame's position or a dof that a contact or an
/// instant's equality holds within the rows' least margin of the bound (module doc).
pub(super) fn check(
    p: &Problem,
    contacts: &[ResolvedContact],
    phase_contacts: &[Vec<usize>],
    bounds: &[ResolvedBound],
    discrete: &[ResolvedDiscrete],
) -> Result<(), ProblemError> {
    if p.options.enclosure != Enclosure::Bernstein {
        return Ok(());
    }
    let room = p.options.drift.max(p.options.contact_tolerance);
    let np = phase_contacts.len();
    for b in bounds {
        let margin = least_margin(b.lower, b.upper);
        for &j in &b.phases {
            for end in [false, true] {
                // The phases that meet at the instant: a contact of either holds there.
                let near: Vec<usize> = match end {
                    false => [j.checked_sub(1), Some(j)].into_iter().flatten().collect(),
                    true => [Some(j), (j + 1 < np).then_some(j + 1)]
                        .into_iter()
                        .flatten()
                        .collect(),
                };
                let pins = pins(b, contacts, phase_contacts, discrete, &near, (j, end), room);
                for pin in pins {
                    let (lo, hi) = pin.range;
                    let low = b.lower.is_finite() && hi + pin.room < b.lower + margin;
                    let high = b.upper.is_finite() && lo - pin.room > b.upper - margin;
                    if low || high {
                        return Err(invalid(message(p, b, j, end, &pin, low, margin)));
                    }
                }
            }
        }
    }
    Ok(())
}

/// Why the bound cannot hold, and the bound that could (twice the margin past the pin).
fn message(
    p: &Problem,
    b: &ResolvedBound,
    j: usize,
    end: bool,
    pin: &Pin,
    low: bool,
    margin: f64,
) -> String {
    let (side, value, most, limit, example) = if low {
        let (v, r) = (pin.range.1, pin.room);
        (">=", b.lower, "at most", v + r - margin, v - 2.0 * margin)
    } else {
        let (v, r) = (pin.range.0, pin.room);
        ("<=", b.upper, "at least", v - r + margin, v + 2.0 * margin)
    };
    let within = if pin.room > 0.0 {
        format!(" (within {:.1e})", pin.room)
    } else {
        String::new()
    };
    let clear = if pin.room > 0.0 {
        ", or keep the frame clear of its surface with `avoid` and a collision shape"
    } else {
        ""
    };
    format!(
        "the bound {} {side} {value} during `{}` cannot hold at the {} of `{}`: {} holds it at {}{within} there, and Bernstein rows keep every bound by a margin of at least {margin:.1e}, so no motion satisfies them; bound it {} {limit:.4} (e.g. `{side} {example:.4}`){clear}",
        b.label,
        p.phases[j].name,
        if end { "end" } else { "start" },
        p.phases[j].name,
        pin.what,
        shown(pin.range),
        most,
    )
}

/// `v`, or `lo..hi` where a floating component moves it.
fn shown((lo, hi): (f64, f64)) -> String {
    if lo == hi {
        format!("{lo}")
    } else {
        format!("{lo}..{hi}")
    }
}

/// What holds `b`'s quantity at the instant (`phase`, `end`), reached from the phases `near`.
fn pins(
    b: &ResolvedBound,
    contacts: &[ResolvedContact],
    phase_contacts: &[Vec<usize>],
    discrete: &[ResolvedDiscrete],
    near: &[usize],
    (phase, end): (usize, bool),
    room: f64,
) -> Vec<Pin> {
    let mut out = Vec::new();
    // The same instant, named from either side of the boundary.
    let here = |d: &ResolvedDiscrete| {
        (d.phase, d.end) == (phase, end)
            || (!end && d.end && d.phase + 1 == phase)
            || (end && !d.end && d.phase == phase + 1)
    };
    match b.quantity {
        ResolvedQuantity::FramePosition(f, axis) => {
            let mut seen = Vec::new();
            for &c in near.iter().flat_map(|&j| &phase_contacts[j]) {
                let rc = &contacts[c];
                if rc.frame != f || seen.contains(&c) {
                    continue;
                }
                seen.push(c);
                if let Some(range) = world_range(rc, axis) {
                    let what = format!("contact `{}`", rc.name);
                    out.push(Pin { range, room, what });
                }
            }
            for d in discrete.iter().filter(|d| here(d)) {
                if let DiscreteKind::FrameAt(g, comps) = &d.kind {
                    if let (true, Some(v)) = (*g == f, comps[axis]) {
                        let what = format!("`{}`", d.label);
                        out.push(Pin {
                            range: (v, v),
                            room: 0.0,
                            what,
                        });
                    }
                }
            }
        }
        ResolvedQuantity::Dof(dof) => {
            for d in discrete.iter().filter(|d| here(d)) {
                if let DiscreteKind::Posture(values) = &d.kind {
                    for &(_, v) in values.iter().filter(|(k, _)| *k == dof) {
                        let what = format!("`{}`", d.label);
                        out.push(Pin {
                            range: (v, v),
                            room: 0.0,
                            what,
                        });
                    }
                }
            }
        }
        _ => {}
    }
    out
}

/// The range of world axis `axis` of a contact frame's origin over its target's free
/// translation components (the rotation components do not move the origin); `None` where
/// a free component is unbounded.
fn world_range(c: &ResolvedContact, axis: usize) -> Option<(f64, f64)> {
    let mut lo = c.surface_pose.trans[axis];
    let mut hi = lo;
    for k in 0..3 {
        let r = c.surface_pose.rot[(axis, k)];
        let (a, b) = match c.target[k] {
            Component::Fixed(v) => (v, v),
            Component::Floating { lower, upper, .. } => (lower, upper),
        };
        if !(a.is_finite() && b.is_finite()) {
            if r.abs() > 1e-12 {
                return None;
            }
            continue;
        }
        lo += (r * a).min(r * b);
        hi += (r * a).max(r * b);
    }
    Some((lo, hi))
}
