//! Bad input gives a clear error that names the culprit, never a panic.

mod common;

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
fn flight_phases_are_rejected_with_the_reason() {
    let mut p = base();
    p.phase(Phase::new("jump", Duration::Fixed(0.3), 2, &[]));
    let e = err(&p);
    assert!(
        e.contains("phase `jump` has no active contact") && e.contains("flight"),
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
