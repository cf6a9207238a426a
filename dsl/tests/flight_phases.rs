//! Flight phases: the hopper (a body on one prismatic leg, `tests/data/robots/hopper.urdf`)
//! pushes off, flies and lands. In the air the base wrench D2 stays within the flight
//! tolerance at every sample, no contact carries a force, and the centre of mass follows
//! the ballistic arc; a motion that starts in the air is refused with the phase named.

use crate::common;

use mcmotion::constraints::Family;
use mcmotion::output::record;
use mcmotion::problem::{
    At, ConstraintSpec, Contact, Duration, Phase, Problem, Quantity, Scope, Surface,
};
use mcmotion::solve::{solve, SolveSettings};
use mcmotion::summary::summary;
use mcmotion_core::dynamics::{center_of_mass, forward_kinematics};
use mcmotion_core::{BaseKind, Model};

fn hopper() -> Model {
    Model::from_urdf_file(
        common::data().join("robots/hopper.urdf"),
        BaseKind::FreeFlyer,
    )
    .unwrap()
}

/// The hopper standing on its sole at the origin, then the given phases, at rest at both
/// ends.
fn hop(phases: &[(&str, f64, &[&str])]) -> Problem {
    let m = hopper();
    let mut q0 = vec![0.0; m.nv()];
    // The sole is 0.42 m below the body with the leg at 0.
    q0[2] = 0.42;
    let mut p = Problem::new(m);
    p.named("hop").surface(Surface::ground(0.8)).contact(
        Contact::new(
            "foot",
            "sole",
            "ground",
            Contact::rectangle([0.0; 3], 0.2, 0.2),
        )
        .at([0.0; 3], [0.0; 3]),
    );
    for (name, t, contacts) in phases {
        p.phase(Phase::auto(name, Duration::Fixed(*t), contacts));
    }
    let (first, last) = (phases[0].0, phases[phases.len() - 1].0);
    p.constrain(ConstraintSpec::Rest {
        at: At::Start(first.into()),
    })
    .constrain(ConstraintSpec::Rest {
        at: At::End(last.into()),
    })
    .initial_posture(q0);
    p
}

const FLIGHT: f64 = 0.2;

#[test]
fn in_a_flight_phase_the_base_wrench_vanishes_and_the_com_flies_a_parabola() {
    let p = hop(&[
        ("push", 0.5, &["foot"]),
        ("air", FLIGHT, &[]),
        ("land", 0.5, &["foot"]),
    ]);
    // The default tolerance is 2 % of the hopper's weight (10 kg).
    let tol = p.options.flight_tolerance_for(&p.model);
    assert!((tol - 0.02 * 10.0 * 9.81).abs() < 1e-9, "{tol}");
    let sol = solve(&p, &SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}: {:?}", sol.status, sol.worst_rows);
    assert!(sol.report.holds(), "{:?}", sol.report);
    // The automatic counts give the flight and the phases beside it room to land in.
    let r = &sol.transcription.resolved;
    let counts: Vec<usize> = r.phases.iter().map(|ph| ph.count()).collect();
    assert_eq!(counts, [mcmotion::nlp::intervals::FLIGHT_FEWEST; 3]);
    // The six zero-wrench rows are bounds of the flight phase, verified with the others.
    let flight: Vec<_> = r.bounds.iter().filter(|b| b.phases == [1]).collect();
    assert_eq!(flight.len(), 6);
    assert!(
        flight[5].label.contains("in flight `air`"),
        "{}",
        flight[5].label
    );
    let bounds = sol.report.family(Family::Bound).expect("bounds verified");
    assert!(bounds.worst <= 0.0 && bounds.checked > 0, "{bounds:?}");
    assert!(summary(&sol.transcription).contains("contacts [] (flight: |D2| <= 1.96 N, N m)"));

    let rec = record(&sol, 0.002).unwrap();
    let m = &r.model;
    let com_z = |q: &[f64]| center_of_mass(m, &forward_kinematics(m, q)).0 .0[2];
    let air: Vec<_> = rec.samples.iter().filter(|s| s.phase == 1).collect();
    assert!(air.len() > 50);
    for s in &air {
        let d2 = s.d2.expect("a free-flyer has D2");
        assert!(
            d2.iter().all(|v| v.abs() <= tol * (1.0 + 1e-6)),
            "t = {}: D2 = {d2:?}",
            s.t
        );
        assert!(s.forces.is_empty(), "t = {}: a force in the air", s.t);
    }
    // Ballistic: z(mid) - (z(start) + z(end)) / 2 = g T^2 / 8 for a parabola of span T. A
    // residual force of `tol` on the 10 kg hopper changes it by at most tol / m T^2 / 8.
    let (a, b) = (air[0], air[air.len() - 1]);
    let mid = air[air.len() / 2];
    let span = b.t - a.t;
    let rise = com_z(&mid.q) - 0.5 * (com_z(&a.q) + com_z(&b.q));
    let ballistic = 9.81 * span * span / 8.0;
    let slack = 2.0 * tol / m.total_mass() * span * span / 8.0 + 1e-4;
    assert!(span > 0.95 * FLIGHT, "flight samples over {span} s");
    assert!(
        (rise - ballistic).abs() < slack,
        "the CoM rose {rise} m above its chord, a ballistic arc {ballistic} m"
    );
}

#[test]
fn a_motion_that_starts_or_ends_in_the_air_is_refused() {
    let starts = hop(&[("air", FLIGHT, &[]), ("land", 0.5, &["foot"])]);
    let e = starts.resolve().unwrap_err().to_string();
    assert!(
        e.contains("phase `air` has no active contact and starts the motion"),
        "{e}"
    );
    // An arm loaded as a free-flyer by mistake gets this error too: it says what to write.
    assert!(e.contains("`BaseKind::Fixed`"), "{e}");
    let ends = hop(&[("push", 0.5, &["foot"]), ("air", FLIGHT, &[])]);
    let e = ends.resolve().unwrap_err().to_string();
    assert!(
        e.contains("phase `air` has no active contact and ends the motion"),
        "{e}"
    );
}

#[test]
fn a_flight_tolerance_must_be_positive() {
    let mut p = hop(&[
        ("push", 0.5, &["foot"]),
        ("air", FLIGHT, &[]),
        ("land", 0.5, &["foot"]),
    ]);
    p.options.flight_tolerance = Some(0.0);
    let e = p.resolve().unwrap_err().to_string();
    assert!(e.contains("the flight tolerance must be positive"), "{e}");
}

#[test]
fn a_flight_too_short_for_its_height_fails_with_the_rows_named() {
    // 0.3 m above the standing centre of mass: more than the leg's 0.2 m stroke and the
    // 3 cm a 0.15 s flight rises by.
    let mut p = hop(&[
        ("push", 0.5, &["foot"]),
        ("air", 0.15, &[]),
        ("land", 0.5, &["foot"]),
    ]);
    let m = hopper();
    let mut q0 = vec![0.0; m.nv()];
    q0[2] = 0.42;
    let high = center_of_mass(&m, &forward_kinematics(&m, &q0)).0 .0[2] + 0.3;
    p.constrain(ConstraintSpec::Bound {
        quantity: Quantity::Com(2),
        lower: high,
        upper: f64::INFINITY,
        scope: Scope::phases(&["air"]),
    });
    // Stopped after 60 iterations (to declare it infeasible Ipopt takes a few seconds more):
    // the rows it cannot hold together are named.
    let mut settings = SolveSettings::default();
    settings.solver = settings.solver.clone().max_iter(60);
    let sol = solve(&p, &settings).unwrap();
    assert!(!sol.succeeded(), "{:?}", sol.status);
    // The flight's zero wrench, the height, or the foot's contact on either side of the
    // flight (leaving the ground early would gain height).
    let named = |v: &mcmotion::solve::Violation| {
        v.what.contains("= 0 in flight `air`")
            || v.what.contains("com.z")
            || ["push", "land"].iter().any(|ph| {
                v.what
                    .starts_with(&format!("contact geometry: phase `{ph}`"))
            })
    };
    assert!(
        !sol.worst_rows.is_empty() && sol.worst_rows.iter().all(named),
        "{:?}",
        sol.worst_rows
    );
}
