//! A stance that breaks at a phase boundary: the biped shifts its weight onto the left foot,
//! then lifts the right one. The friction rows of the phase that still has the right foot
//! hold at the lift-off instant itself (exact, no series), and the verifier, which samples
//! both ends of every interval, finds every friction facet inside at that instant.

use crate::common;

use mcmotion::check::sample;
use mcmotion::constraints::{friction_cones, Family, AT_END, AT_START};
use mcmotion::nlp::Transcription;
use mcmotion::problem::{At, ConstraintSpec, Duration, Phase, Problem};
use mcmotion::solve::{solve, SolveSettings};

fn shift_then_lift() -> Problem {
    let mut p = common::biped_weight_shift(3);
    p.phase(Phase::new("lift", Duration::free(0.3, 1.0), 2, &["left"]));
    p.constraints
        .retain(|c| !matches!(c, ConstraintSpec::Rest { at: At::End(_) }));
    let m = &p.model;
    let r = common::frame_position(m, &common::biped_posture(m), "r_sole");
    p.constrain(ConstraintSpec::FrameAt {
        at: At::End("lift".into()),
        frame: "r_sole".into(),
        position: [None, None, Some(r[2] + 0.02)],
    })
    .constrain(ConstraintSpec::Rest {
        at: At::End("lift".into()),
    });
    p
}

#[test]
fn friction_holds_at_the_lift_off_instant() {
    let p = shift_then_lift();
    let t = Transcription::of(&p).unwrap();
    // The rows at the instant: the end of `shift` (both feet, 8 points x 4 facets) and the
    // start of `lift` (the left foot, 4 x 4); none at the motion's own start and end.
    let rows = t.plan.rows();
    let at = |index, phase| {
        rows.iter()
            .filter(|r| r.family == Family::FrictionCone && r.index == index && r.phase == phase)
            .count()
    };
    assert_eq!((at(AT_END, 0), at(AT_START, 1)), (32, 16));
    assert_eq!((at(AT_START, 0), at(AT_END, 1)), (0, 0));

    let sol = solve(&p, &SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}: {:?}", sol.status, sol.worst_rows);
    let friction = sol.report.family(Family::FrictionCone).unwrap();
    assert!(friction.worst <= 0.0, "{friction:?}");
    // At the instant, on the side where the right foot still stands: every facet inside,
    // and the rows Ipopt held (the instant's own) agree with the verifier's sample.
    let tr = &sol.transcription;
    let tb = sol.trajectory.phases[1].start;
    let state = sol.trajectory.state_in(0, tb);
    let q = sample(tr, &sol.x, (0, 1.0), &state).unwrap();
    let mut values = Vec::new();
    friction_cones(&tr.resolved, 0, &q, &mut values);
    let worst = values
        .iter()
        .map(|c| c.value)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        worst <= 1e-9,
        "a facet over at the lift-off instant: {worst:e}"
    );
    let e = tr.evaluate(&sol.x, false).unwrap();
    let held: Vec<f64> = rows
        .iter()
        .zip(&e.g)
        .filter(|(r, _)| r.family == Family::FrictionCone && r.index == AT_END && r.phase == 0)
        .map(|(_, g)| *g)
        .collect();
    assert_eq!(held.len(), values.len());
    for (h, v) in held.iter().zip(&values) {
        assert!(
            (h - v.value).abs() < 1e-9,
            "row {h} against sample {}",
            v.value
        );
    }
}

/// The instant rows' Jacobian and their Hessian (weighted by multipliers on them alone)
/// against central differences at a perturbed point.
#[test]
fn the_instant_rows_have_exact_first_and_second_derivatives() {
    let mut p = shift_then_lift();
    p.options.hessian = mcmotion::problem::Hessian::Exact;
    let t = Transcription::of(&p).unwrap();
    let x = common::perturbed(&t.start.x, 5);
    let rows = t.plan.rows();
    let instant: Vec<usize> = (0..rows.len())
        .filter(|&r| rows[r].index == AT_START || rows[r].index == AT_END)
        .collect();
    common::assert_exact_derivatives(&t, &x, &instant);
}
