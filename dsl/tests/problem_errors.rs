//! Bad input gives a clear error that names the culprit, never a panic.

use crate::common;

use mcmotion::problem::{
    At, Component, ConstraintSpec, Contact, Duration, Phase, Problem, ProblemError, Surface,
};

fn base() -> Problem {
    common::biped_weight_shift(2)
}

fn err(p: &Problem) -> String {
    p.resolve().expect_err("must be rejected").to_string()
}

#[test]
fn unknown_frame_lists_the_nearest_names() {
    let mut p = base();
    p.contact(Contact::new(
        "hand",
        "l_sloe",
        "ground",
        Contact::rectangle([0.0; 3], 0.1, 0.1),
    ));
    let e = err(&p);
    assert!(
        e.contains("unknown frame `l_sloe`") && e.contains("l_sole"),
        "{e}"
    );
}

#[test]
fn unknown_contact_and_surface_and_phase_are_named() {
    let mut p = base();
    p.phase(Phase::new(
        "next",
        Duration::Fixed(1.0),
        2,
        &["left", "rigth"],
    ));
    let e = err(&p);
    assert!(
        e.contains("unknown contact `rigth`") && e.contains("right"),
        "{e}"
    );

    let mut p = base();
    p.contact(Contact::new(
        "x",
        "l_sole",
        "flor",
        Contact::rectangle([0.0; 3], 0.1, 0.1),
    ));
    assert!(err(&p).contains("unknown surface `flor`"));

    let mut p = base();
    p.constrain(ConstraintSpec::Rest {
        at: At::End("shfit".into()),
    });
    let e = err(&p);
    assert!(
        e.contains("unknown phase `shfit`") && e.contains("shift"),
        "{e}"
    );
}

#[test]
fn contact_without_points_is_rejected() {
    let mut p = base();
    p.contact(Contact::new("empty", "l_sole", "ground", vec![]));
    assert!(err(&p).contains("contact `empty` has no contact point"));
}

#[test]
fn duration_bounds_must_be_positive_and_ordered() {
    for d in [
        Duration::Fixed(0.0),
        Duration::Fixed(-1.0),
        Duration::free(0.0, 1.0),
        Duration::Free {
            lower: 2.0,
            upper: 1.0,
            init: 1.5,
        },
    ] {
        let mut p = base();
        p.phases[0].duration = d;
        let e = err(&p);
        assert!(
            e.contains("phase `shift`") && e.contains("duration"),
            "{d:?}: {e}"
        );
    }
}

#[test]
fn a_flight_phase_that_ends_the_motion_is_rejected_with_the_reason() {
    let mut p = base();
    p.phase(Phase::new("jump", Duration::Fixed(0.3), 2, &[]));
    let e = err(&p);
    assert!(
        e.contains("phase `jump` has no active contact and ends the motion")
            && e.contains("a flight phase goes between two phases with contacts"),
        "{e}"
    );
}

#[test]
fn nan_anywhere_is_named() {
    let mut p = base();
    p.surfaces[0].friction = f64::NAN;
    assert!(err(&p).contains("friction of surface `ground` is not finite"));

    let mut p = base();
    p.contacts[0].points[1].x = f64::NAN;
    assert!(err(&p).contains("contact point of `left` is not finite"));

    let mut p = base();
    p.contacts[1].target[0] = Component::Fixed(f64::INFINITY);
    assert!(err(&p).contains("target x of contact `right` is not finite"));

    let mut p = base();
    if let mcmotion::problem::InitialGuess::Posture(q) = &mut p.initial {
        q[3] = f64::NAN;
    }
    assert!(err(&p).contains("initial posture[3] is not finite"));

    let mut p = base();
    p.options.cost.a = f64::NAN;
    assert!(err(&p).contains("cost weight a is not finite"));
}

#[test]
fn degenerate_stances_are_named() {
    // Two points only: Omega has rank 5 at most.
    let mut p = base();
    p.contacts[0].points.truncate(1);
    p.contacts[1].points.truncate(1);
    let e = err(&p);
    assert!(matches!(
        p.resolve(),
        Err(ProblemError::DegenerateStance { .. })
    ));
    assert!(
        e.contains("phase `shift`") && e.contains("2 contact point(s)"),
        "{e}"
    );

    // Four collinear points.
    let mut p = base();
    for c in &mut p.contacts {
        for (i, pt) in c.points.iter_mut().enumerate() {
            *pt = nalgebra::Vector3::new(0.05 * i as f64, 0.0, 0.0);
        }
        c.target[1] = Component::Fixed(0.0);
    }
    assert!(err(&p).contains("all contact points lie on one line"));
}

#[test]
fn inconsistent_options_and_bounds_are_rejected() {
    let mut p = base();
    p.options.order = 2;
    assert!(err(&p).contains("Taylor order 2 is outside 3..=8"));

    let mut p = base();
    p.contacts[0].target[0] = Component::Floating {
        lower: 0.3,
        upper: 0.1,
        init: 0.2,
    };
    assert!(err(&p).contains("lower bound 0.3 > upper bound 0.1"));

    let mut p = base();
    p.surface(Surface::ground(0.5));
    assert!(err(&p).contains("duplicate surface `ground`"));

    let mut p = base();
    p.constrain(ConstraintSpec::Posture {
        at: At::End("shift".into()),
        dofs: vec![("l_kne".into(), 0.3)],
    });
    let e = err(&p);
    assert!(
        e.contains("unknown dof `l_kne`") && e.contains("l_knee"),
        "{e}"
    );
}

fn com_bound(lower: f64, upper: f64, scope: mcmotion::problem::Scope) -> ConstraintSpec {
    ConstraintSpec::Bound {
        quantity: mcmotion::problem::Quantity::Com(2),
        lower,
        upper,
        scope,
    }
}

#[test]
fn bounds_that_admit_nothing_or_constrain_nothing_are_named() {
    use mcmotion::problem::Scope;
    let inf = f64::INFINITY;
    for (lo, hi, says) in [
        (inf, inf, "admits no finite value"),
        (-inf, -inf, "admits no finite value"),
        (-inf, inf, "constrains nothing"),
        (0.0, 1e300, "upper bound = 1e300 is beyond the cap"),
    ] {
        let mut p = base();
        p.constrain(com_bound(lo, hi, Scope::All));
        let e = err(&p);
        assert!(e.contains("bound on com.z") && e.contains(says), "{e}");
    }
    let mut p = base();
    p.constrain(com_bound(0.5, inf, Scope::Phases(vec![])));
    let e = err(&p);
    assert!(
        e.contains("bound on com.z") && e.contains("phase list is empty"),
        "{e}"
    );
    // A one-sided bound is fine.
    let mut p = base();
    p.constrain(com_bound(0.5, inf, Scope::All));
    assert!(p.resolve().is_ok());
}

#[test]
fn sizes_are_capped_before_anything_is_allocated() {
    let mut p = base();
    p.phases[0].intervals = Some(usize::MAX);
    let e = err(&p);
    assert!(e.contains("intervals in all exceed the cap of 2000"), "{e}");

    let mut p = base();
    p.phases[0].intervals = Some(100_000);
    assert!(err(&p).contains("100000 intervals in all"));

    let mut p = base();
    p.options.enclosure = mcmotion::enclosure::Enclosure::Grid(1_000_000);
    assert!(err(&p).contains("Grid(1000000) exceeds the cap of 256"));

    let mut p = base();
    p.options.verifier_samples = 1_000_000_000;
    assert!(err(&p).contains("1000000000 verifier samples per interval exceed"));
}

#[test]
fn magnitudes_that_would_overflow_ipopt_are_named() {
    let mut p = base();
    p.phases[0].duration = Duration::Fixed(1e300);
    let e = err(&p);
    assert!(e.contains("duration of phase `shift` = 1e300"), "{e}");

    let mut p = base();
    p.options.cost.b = 1e300;
    assert!(err(&p).contains("cost weight b = 1e300"));

    let mut p = base();
    p.contacts[0].friction = Some(1e-300);
    let e = err(&p);
    assert!(
        e.contains("contact `left`: friction coefficient 1e-300 is outside"),
        "{e}"
    );

    let mut p = base();
    p.contacts[1].target[2] = Component::Fixed(1e9);
    let e = err(&p);
    assert!(e.contains("target z of contact `right` = 1e9"), "{e}");
}

#[test]
fn a_robot_with_nothing_to_move_is_explained() {
    let urdf = r#"<robot name="brick"><link name="block"><inertial><mass value="1"/>
        <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>"#;
    let m = mcmotion_core::Model::from_urdf_str(urdf, mcmotion_core::BaseKind::Fixed).unwrap();
    let mut p = Problem::new(m);
    p.phase(Phase::new("still", Duration::Fixed(1.0), 2, &[]));
    let e = err(&p);
    assert!(
        e.contains("robot `brick` has nothing to move") && e.contains("free-flyer"),
        "{e}"
    );
}

#[test]
fn non_finite_rows_are_named_first_among_the_worst() {
    let t = mcmotion::nlp::Transcription::new(base().resolve().unwrap()).unwrap();
    let mut g = t.evaluate(&t.start.x, false).unwrap().g;
    let rows = t.plan.rows();
    let (bad, _) = rows
        .iter()
        .enumerate()
        .find(|(_, r)| r.family == mcmotion::constraints::Family::Torque)
        .unwrap();
    g[bad] = f64::NAN;
    let worst = mcmotion::solve::worst_rows(&t, &g, 3, 1e-6);
    assert_eq!(worst[0].amount, f64::INFINITY);
    assert_eq!(worst[0].what, mcmotion::solve::describe(&t, &rows[bad]));
    assert!(worst[0].what.starts_with("torque"), "{}", worst[0].what);
}

fn bound(quantity: mcmotion::problem::Quantity, lower: f64, upper: f64) -> ConstraintSpec {
    ConstraintSpec::Bound {
        quantity,
        lower,
        upper,
        scope: mcmotion::problem::Scope::Phases(vec!["shift".into()]),
    }
}

/// A sole's height bounded at the floor it stands on, a torso bounded at the position an
/// instant's constraint puts it and a knee at a posture's value: Bernstein rows keep every
/// bound by at least 1e-3 of its scale, so each is refused before the solve, with what holds
/// the quantity and a bound that can hold; past that the same specs resolve.
#[test]
fn bounds_held_at_their_value_by_a_contact_or_an_instant_are_refused() {
    use mcmotion::problem::Quantity;
    let inf = f64::INFINITY;
    let sole = || Quantity::FramePosition {
        frame: "l_sole".into(),
        axis: 2,
    };
    let mut p = base();
    p.constrain(bound(sole(), 0.0, inf));
    let e = err(&p);
    for says in [
        "l_sole.z >= 0",
        "start of `shift`",
        "contact `left` holds it at 0 (within 3.0e-4)",
        "at least 1.0e-3",
        "bound it at most -0.0007",
        "`>= -0.0020`",
        "`avoid`",
    ] {
        assert!(e.contains(says), "{says}: {e}");
    }
    let mut p = base();
    p.constrain(bound(sole(), -inf, 0.0005));
    let e = err(&p);
    assert!(
        e.contains("l_sole.z <= 0.0005") && e.contains("at least 0.0007"),
        "{e}"
    );
    for (lo, hi) in [(-0.002, inf), (-inf, 0.002)] {
        let mut p = base();
        p.constrain(bound(sole(), lo, hi));
        assert!(p.resolve().is_ok(), "{lo}..{hi}");
    }

    // The torso's x at the start of `shift` is the instant's target.
    let q0 = common::biped_posture(&common::biped());
    let torso_x = q0[0];
    let torso = || Quantity::FramePosition {
        frame: "torso".into(),
        axis: 0,
    };
    let mut p = base();
    p.constrain(bound(torso(), torso_x, inf));
    let e = err(&p);
    assert!(
        e.contains("torso.x >=") && e.contains("`torso at start of shift`"),
        "{e}"
    );
    let mut p = base();
    p.constrain(bound(torso(), torso_x - 0.01, inf));
    assert!(p.resolve().is_ok());

    // A knee bounded from the value a posture gives it at the end of `shift`.
    let knee = || Quantity::Dof("l_knee".into());
    let posture = |v: f64| ConstraintSpec::Posture {
        at: At::End("shift".into()),
        dofs: vec![("l_knee".into(), v)],
    };
    let mut p = base();
    p.constrain(posture(0.3)).constrain(bound(knee(), 0.3, 2.0));
    let e = err(&p);
    assert!(
        e.contains("l_knee")
            && e.contains("end of `shift`")
            && e.contains("posture at end of shift"),
        "{e}"
    );
    let mut p = base();
    p.constrain(posture(0.3))
        .constrain(bound(knee(), 0.29, 2.0));
    assert!(p.resolve().is_ok());

    // Extrema rows have no margin: the bound at the floor is theirs to keep.
    let mut p = base();
    p.options.enclosure = mcmotion::enclosure::Enclosure::Extrema;
    p.constrain(bound(sole(), 0.0, inf));
    assert!(p.resolve().is_ok());
}
