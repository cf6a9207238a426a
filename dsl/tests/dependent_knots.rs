//! Knot rows that the other rows impose are left out at transcription (`nlp::dependent`): the
//! test biped's legs have no yaw joint, so both soles' yaw at a knot is the base's yaw and one
//! stance's yaw rows repeat the other's; HRP-2's legs have one, and nothing is left out.

use crate::common;
use crate::examples;

use mcmotion::constraints::{Family, KnotRow};
use mcmotion::nlp::{dependent_knot_rows, knot_key, Transcription};
use mcmotion::problem::{ContactRows, Problem};
use nalgebra::DMatrix;

const INTERVALS: usize = 4;

/// Knot rows (the default, stated so the tests hold if it changes).
fn knots(mut p: Problem) -> Problem {
    p.options.contact_rows = ContactRows::KNOTS;
    p
}

/// Singular values of the knot equality rows' Jacobian at `x`, normalised rows.
fn knot_singular_values(t: &Transcription, x: &[f64]) -> Vec<f64> {
    let rows: Vec<usize> = (0..t.plan.m)
        .filter(|&i| knot_key(&t.resolved, &t.plan.rows()[i]).is_some())
        .collect();
    let jac = t.evaluate(x, true).unwrap().jac.unwrap();
    let mut m = DMatrix::<f64>::zeros(rows.len(), t.layout.n);
    for (v, &(r, c)) in jac.iter().zip(&t.plan.jacobian_structure()) {
        if let Ok(a) = rows.binary_search(&r) {
            if t.start.lower[c] != t.start.upper[c] {
                m[(a, c)] += v;
            }
        }
    }
    for mut row in m.row_iter_mut() {
        let n = row.norm();
        row /= n;
    }
    let mut s: Vec<f64> = m.singular_values().iter().copied().collect();
    s.sort_by(f64::total_cmp);
    s
}

/// The test biped standing: one knot row per knot is the other foot's yaw, exactly
/// dependent at the start; those are left out and the rest are well conditioned.
#[test]
fn a_biped_without_leg_yaw_keeps_one_soles_yaw_rows() {
    let t = Transcription::new(
        knots(common::biped_weight_shift(INTERVALS))
            .resolve()
            .unwrap(),
    )
    .unwrap();
    // Item 11: slot 1 (the right sole), component 5 (yaw); its pose at the 5 knots (the last
    // knot is the last interval's end) and nothing else.
    let mut expected: Vec<_> = (0..INTERVALS).map(|k| (0, k, 11, 0)).collect();
    expected.push((0, INTERVALS - 1, 11, KnotRow::EndPose.index()));
    let dropped: Vec<_> = t.resolved.dependent_knots.iter().copied().collect();
    assert_eq!(dropped, expected);
    assert_eq!(mcmotion::problem::COMPONENT_NAMES[11 % 6], "yaw");
    let kept = knot_singular_values(&t, &t.start.x);
    assert!(kept[0] > 1e-2, "smallest kept singular value {}", kept[0]);
    // Without leaving them out, the knot rows are singular at the start point.
    let mut r = t.resolved.as_ref().clone();
    r.dependent_knots.clear();
    let plan = mcmotion::nlp::Plan::new(&r, &t.layout);
    let d = dependent_knot_rows(&r, &t.layout, &plan, &t.start).unwrap();
    let (again, residuals) = (d.left_out, d.residuals);
    assert_eq!(again, t.resolved.dependent_knots);
    let tiny = residuals.iter().filter(|(_, v)| *v < 1e-12).count();
    assert_eq!(tiny, expected.len(), "{residuals:?}");
    assert!(residuals
        .iter()
        .all(|(key, v)| *v < 1e-12 || (*v > 1e-2 && !again.contains(key))));
}

/// HRP-2's `table_lean`: every leg has a yaw joint, nothing is left out.
#[test]
fn hrp2_keeps_every_knot_row() {
    let p = knots(examples::table_lean());
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    assert!(t.resolved.dependent_knots.is_empty());
    let n = t
        .plan
        .rows()
        .iter()
        .filter(|i| knot_key(&t.resolved, i).is_some() && i.family == Family::ContactGeometry)
        .count();
    assert!(n > 100, "{n} knot rows");
}

/// With the dependent rows left out, the weight shift solves with knot rows (with them, it
/// ran out of 500 iterations with Ipopt regularising every step; measured: 16 iterations,
/// 55 with the dependent rows kept).
#[test]
fn the_biped_weight_shift_converges_with_knot_rows() {
    let p = knots(common::biped_weight_shift(INTERVALS));
    let sol = mcmotion::solve::solve(&p, &mcmotion::solve::SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}: {:?}", sol.status, sol.worst_rows);
    eprintln!("iterations {}", sol.iterations);
    assert!(sol.iterations <= 60, "{} iterations", sol.iterations);
    assert!(sol.report.max_drift_mm() < 1.0);
}
