//! Contact rows: at the knots they are independent by construction (one row per cubic-spline
//! coefficient of each pose component, velocity rows left out where `rest` pins them); the
//! paper's coefficient rows outnumber what the splines can carry, so their Jacobian is rank
//! deficient. Checked on the two-phase biped (one stance per foot across both phases, a
//! floating component, rest at both ends).

use crate::common;

use mcmotion::check::{verify_trajectory, Verdict};
use mcmotion::constraints::{Family, KnotRow};
use mcmotion::nlp::Transcription;
use mcmotion::problem::{ContactRows, Problem};
use nalgebra::DMatrix;
use std::collections::HashMap;

const INTERVALS: usize = 3;

/// The number of contact rows selected by `keep`, the numerical rank of their Jacobian at a
/// perturbed start point (singular values above 1e-9 of the largest), and the number of knot
/// rows left out as dependent (`nlp::dependent`).
fn contact_jacobian(p: &Problem, keep: impl Fn(usize) -> bool) -> (usize, usize, usize) {
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let x = common::perturbed(&t.start.x, 5);
    let rows: Vec<usize> = t
        .plan
        .rows()
        .iter()
        .enumerate()
        .filter(|(_, r)| {
            matches!(r.family, Family::ContactGeometry | Family::FloatingContact) && keep(r.index)
        })
        .map(|(i, _)| i)
        .collect();
    let at: HashMap<usize, usize> = rows.iter().enumerate().map(|(a, &r)| (r, a)).collect();
    let jac = t.evaluate(&x, true).unwrap().jac.unwrap();
    let mut m = DMatrix::<f64>::zeros(rows.len(), t.layout.n);
    for (v, &(r, c)) in jac.iter().zip(&t.plan.jacobian_structure()) {
        if let Some(&a) = at.get(&r) {
            m[(a, c)] += v;
        }
    }
    let s = m.singular_values();
    let top = s.max();
    let rank = s.iter().filter(|&&v| v > 1e-9 * top).count();
    (rows.len(), rank, t.resolved.dependent_knots.len())
}

#[test]
fn knot_equalities_are_independent_and_counted_per_stance() {
    let p = common::biped_all_families(INTERVALS);
    let (rows, rank, dependent) =
        contact_jacobian(&p, |index| !matches!(KnotRow::of(index), KnotRow::Band(_)));
    // Two stances (a foot each) over both phases: per component the pose at the 2 * 3 + 1
    // knots; both velocity rows are left out, `rest` holds at the start and at the end. The
    // legs have no yaw joint: one foot's yaw at each knot is the other's, left out.
    assert_eq!(dependent, 2 * INTERVALS + 1);
    assert_eq!(rows, 2 * 6 * (2 * INTERVALS + 1) - dependent);
    assert_eq!(rank, rows, "knot rows must be independent");
}

#[test]
fn the_papers_coefficient_equalities_are_rank_deficient() {
    let mut p = common::biped_all_families(INTERVALS);
    assert_eq!(p.options.contact_rows, ContactRows::KNOTS, "the default");
    p.options.contact_rows = ContactRows::Coefficients;
    p.options.contact_tolerance = 0.0;
    let (rows, rank, _) = contact_jacobian(&p, |_| true);
    assert_eq!(rows, 2 * 6 * 3 * (2 * INTERVALS));
    assert!(rank < rows, "rank {rank} of {rows} rows");
}

#[test]
fn a_velocity_row_is_kept_where_no_rest_pins_it() {
    // Without the rest at the end, each component gains its velocity row at the stance's
    // last instant, still independent of the rest.
    let mut p = common::biped_all_families(INTERVALS);
    p.constraints
        .retain(|c| !matches!(c, mcmotion::problem::ConstraintSpec::Rest { at } if matches!(at, mcmotion::problem::At::End(_))));
    let (rows, rank, dependent) =
        contact_jacobian(&p, |index| !matches!(KnotRow::of(index), KnotRow::Band(_)));
    assert_eq!(rows, 2 * 6 * (2 * INTERVALS + 2) - dependent);
    assert_eq!(rank, rows);
}

#[test]
fn the_bands_bound_the_drift_of_a_solved_motion_and_the_verifier_proves_it() {
    // The floating-foot weight shift with a 0.1 mm drift tolerance: every contact point's
    // distance from its place, densely sampled, stays within it, and the drift family is
    // proved over every t.
    let drift = 1e-4;
    let mut p = common::biped_weight_shift(3);
    p.contacts[1].target[0] = mcmotion::problem::Component::Floating {
        lower: -0.08,
        upper: 0.08,
        init: 0.06,
    };
    p.options.drift = drift;
    let sol = mcmotion::solve::solve(&p, &mcmotion::solve::SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}: {:?}", sol.status, sol.worst_rows);
    for d in &sol.report.drift {
        assert!(d.max_mm <= drift * 1e3, "{d:?} beyond {drift} m");
    }
    let fam = sol
        .report
        .family(Family::ContactDrift)
        .expect("drift checked");
    assert_eq!(fam.verdict, Verdict::Proved, "{fam:?}");
    let largest = sol.report.max_drift_mm() * 1e-3;
    assert!(largest > 0.0);
    // The family's worst is the largest drift's excess over the tolerance (m).
    assert!(
        (fam.worst_abs - (largest - drift)).abs() < 1e-12,
        "{fam:?} vs {largest}"
    );
    let bound = fam.proved.as_ref().unwrap().bound_abs;
    assert!(bound >= fam.worst_abs && bound - fam.worst_abs < 1e-3 * drift);

    // A tolerance below the drift found: violated at the samples, and so not proved.
    let mut t = sol.transcription.clone();
    let mut r = (*t.resolved).clone();
    r.options.drift = 0.5 * largest;
    t.resolved = std::sync::Arc::new(r);
    let tighter = verify_trajectory(&t, &sol.x, &sol.trajectory, 200);
    let fam = tighter.family(Family::ContactDrift).unwrap();
    assert_eq!(fam.verdict, Verdict::Violated, "{fam:?}");
    assert!((fam.worst_abs - 0.5 * largest).abs() < 1e-12);
}
