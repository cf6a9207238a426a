//! Flight phases: a free-flyer phase without contact, between two phases with contacts.
//!
//! Nothing carries the robot in the air, so the base wrench D2 that the contacts would have
//! to supply must vanish: the centre of mass then follows a ballistic arc and the angular
//! momentum about it is conserved. That is six bounds, `|D2_k(t)| <= flight_tolerance` for
//! every t of the phase, which are enclosed on every interval and verified like the user's
//! bounds (the `bounds` family, each labelled with its phase). A motion starts and ends in
//! contact: a rest in the air at either end could not last.

use super::{invalid, ResolvedBound, ResolvedQuantity};
use crate::problem::{Problem, ProblemError, Quantity};
use mcmotion_core::BaseKind;

/// Whether phase `j` is a flight phase: no contact on a free-flyer.
pub(super) fn is_flight(p: &Problem, phase_contacts: &[Vec<usize>], j: usize) -> bool {
    p.model.base == BaseKind::FreeFlyer && phase_contacts[j].is_empty()
}

/// The first and last phases have contacts.
pub(super) fn ends(p: &Problem, phase_contacts: &[Vec<usize>]) -> Result<(), ProblemError> {
    let last = phase_contacts.len() - 1;
    for (j, end) in [(0, "starts"), (last, "ends")] {
        if is_flight(p, phase_contacts, j) {
            return Err(invalid(format!(
                "phase `{}` has no active contact and {end} the motion: a motion starts and ends in contact (a flight phase goes between two phases with contacts); a robot whose base is fixed to the world is loaded with `BaseKind::Fixed`",
                p.phases[j].name
            )));
        }
    }
    Ok(())
}

/// The bounds `-tol <= D2_k <= tol` of every flight phase, six per phase.
pub(super) fn bounds(p: &Problem, phase_contacts: &[Vec<usize>]) -> Vec<ResolvedBound> {
    let tol = p.options.flight_tolerance_for(&p.model);
    (0..phase_contacts.len())
        .filter(|&j| is_flight(p, phase_contacts, j))
        .flat_map(|j| {
            (0..6).map(move |k| ResolvedBound {
                quantity: ResolvedQuantity::BaseWrench(k),
                lower: -tol,
                upper: tol,
                phases: vec![j],
                label: format!(
                    "{} = 0 in flight `{}`",
                    Quantity::BaseWrench(k).label(),
                    p.phases[j].name
                ),
            })
        })
        .collect()
}
