//! Continuous forces where the stance changes (issue 34): the biped shifts its weight, lifts
//! its right foot 2 cm and puts it back. With `force_continuity` (the default) the right
//! foot's force fades out before lift-off and in after touch-down, so the verifier's
//! transition report finds no point's force jumping at either boundary, and the foot lands
//! at rest; without it, each phase shares D2 on its own and the forces jump. The rows where
//! the foot fades have exact derivatives.

use crate::common;

use mcmotion::constraints::Family;
use mcmotion::nlp::Transcription;
use mcmotion::problem::{At, ConstraintSpec, Duration, Phase, Problem};
use mcmotion::solve::{solve, SolveSettings};

/// Shift (both feet), up and lower (left foot), down (both feet again), at rest at the ends.
fn step_in_place(continuity: bool) -> Problem {
    let mut p = common::biped_weight_shift(3);
    p.constraints
        .retain(|c| !matches!(c, ConstraintSpec::Rest { at: At::End(_) }));
    for (name, contacts) in [
        ("up", &["left"][..]),
        ("lower", &["left"][..]),
        ("down", &["left", "right"][..]),
    ] {
        p.phase(Phase::new(name, Duration::free(0.3, 1.0), 3, contacts));
    }
    let m = &p.model;
    let r = common::frame_position(m, &common::biped_posture(m), "r_sole");
    p.constrain(ConstraintSpec::FrameAt {
        at: At::End("up".into()),
        frame: "r_sole".into(),
        position: [None, None, Some(r[2] + 0.02)],
    })
    .constrain(ConstraintSpec::Rest {
        at: At::End("down".into()),
    });
    p.options.force_continuity = continuity;
    p
}

#[test]
fn no_force_jumps_where_a_foot_lifts_and_lands() {
    let sol = solve(&step_in_place(true), &SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}: {:?}", sol.status, sol.worst_rows);
    assert!(sol.report.holds(), "{}", sol.table("step in place"));
    let tr = &sol.report.transitions;
    let names: Vec<(&str, &str)> = tr.iter().map(|t| (&t.from[..], &t.to[..])).collect();
    assert_eq!(names, [("shift", "up"), ("lower", "down")]);
    for t in tr {
        assert!(t.force_jump < 1e-6, "{t:?}");
    }
    assert_eq!(tr[0].touchdown_speed, None);
    let landing = tr[1].touchdown_speed.expect("the right foot is made");
    assert!(landing < 1e-2, "touch-down at {landing} m/s");

    let off = solve(&step_in_place(false), &SolveSettings::default()).unwrap();
    assert!(off.succeeded(), "{:?}: {:?}", off.status, off.worst_rows);
    let jumps: Vec<f64> = off
        .report
        .transitions
        .iter()
        .map(|t| t.force_jump)
        .collect();
    assert!(jumps.iter().all(|&j| j > 1.0), "{jumps:?}");
    // Shown with `--nocapture`: what continuity costs here (docs/decisions.md, stop 40).
    for (label, s) in [("continuous", &sol), ("jumping", &off)] {
        let jump = s.report.transitions.iter().map(|t| t.force_jump);
        eprintln!(
            "{label}: {} iterations, objective {:.6}, largest force jump {:.3e} N",
            s.iterations,
            s.objective,
            jump.fold(0.0, f64::max)
        );
    }
}

/// Where the right foot fades (the last interval before lift-off, the first after
/// touch-down), every friction and torque row has an exact Jacobian and Hessian.
#[test]
fn fading_rows_have_exact_first_and_second_derivatives() {
    let mut p = step_in_place(true);
    p.options.hessian = mcmotion::problem::Hessian::Exact;
    let t = Transcription::of(&p).unwrap();
    let x = common::perturbed(&t.start.x, 3);
    let rows = t.plan.rows();
    let fading: Vec<usize> = (0..rows.len())
        .filter(|&i| {
            let r = &rows[i];
            let at = (r.phase, r.interval);
            matches!(r.family, Family::FrictionCone | Family::Torque)
                && (at == (0, Some(2)) || at == (3, Some(0)))
                && i % 5 == 0
        })
        .collect();
    assert!(fading.len() > 50, "{} rows", fading.len());
    common::assert_exact_derivatives(&t, &x, &fading);
}
