//! Friction at the instants where the stance changes. Where a contact is broken or made at a
//! phase boundary the forces of the phase on either side jump, and the boundary is an end of
//! an interval, where a series centred on its midpoint is least exact: measured on a
//! stepping spec, the friction rows held and the verifier found a facet 2.6e-2 over at the
//! lift-off instant itself. So each phase whose contacts differ from its neighbour's gets
//! its friction rows once more at that instant, evaluated exactly (the configuration at the
//! instant, no series), on its own side of the boundary: the phase that still has the
//! breaking contact at its end, the phase that has the new contact at its start.

use super::{friction_cones, Row, RowInfo};
use crate::interval::quantities::Quantities;
use crate::problem::Resolved;
use mcmotion_core::Scalar;

/// `RowInfo::index` of a friction row at its phase's start instant (beyond any enclosure
/// coefficient or sample index).
pub const AT_START: usize = 1 << 20;
/// `RowInfo::index` of a friction row at its phase's end instant.
pub const AT_END: usize = AT_START + 1;

/// Whether phase `j`'s contacts differ from the previous phase's (at its start) or the next
/// one's (at its end); the motion's own start and end are no change.
pub fn stance_changes(r: &Resolved, j: usize, at_end: bool) -> bool {
    let other = if at_end {
        r.phase_contacts.get(j + 1)
    } else {
        j.checked_sub(1).map(|i| &r.phase_contacts[i])
    };
    other.is_some_and(|o| *o != r.phase_contacts[j])
}

/// The declared instant rows of interval `k` (the first or last of phase `j`) at one end.
pub fn instant_specs(r: &Resolved, j: usize, k: usize, at_end: bool) -> Vec<RowInfo> {
    if !stance_changes(r, j, at_end) {
        return Vec::new();
    }
    let index = if at_end { AT_END } else { AT_START };
    super::friction_specs(r, j)
        .into_iter()
        .map(|s| RowInfo {
            family: s.family,
            phase: j,
            interval: Some(k),
            item: s.item,
            index,
            lower: s.lower,
            upper: s.upper,
            subtract: None,
        })
        .collect()
}

/// Appends the instant rows at one end, `q` being the phase's quantities at that instant.
pub fn instant_rows<S: Scalar>(
    r: &Resolved,
    (j, k): (usize, usize),
    at_end: bool,
    q: &Quantities<S>,
    out: &mut Vec<Row<S>>,
) {
    let specs = instant_specs(r, j, k, at_end);
    if specs.is_empty() {
        return;
    }
    let mut values = Vec::with_capacity(specs.len());
    friction_cones(r, j, q, &mut values);
    out.extend(specs.into_iter().zip(values).map(|(info, c)| Row {
        info,
        value: c.value,
    }));
}
