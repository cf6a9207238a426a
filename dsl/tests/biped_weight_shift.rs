//! A small free-flyer biped standing on two feet (4 sole corners each) shifts its torso over
//! the left foot. The solve is verified densely: the contact forces supply D2, the friction
//! cones and limits hold, the feet do not drift; the results are written and read back.

use crate::common;

use mcmotion::check::sample;
use mcmotion::constraints::Family;
use mcmotion::output::write_results;
use mcmotion::problem::{Component, ProblemError};
use mcmotion::solve::{default_solver, solve, SolveSettings};

#[test]
fn weight_shift_balances_d2_within_friction_cones_without_drift() {
    let p = common::biped_weight_shift(4);
    let sol = solve(&p, &SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}: {:?}", sol.status, sol.worst_rows);
    // The knot rows make Ipopt's unperturbed tries singular; the condensed solver answers
    // some of them without factorising, and the motion is verified all the same (below).
    if mcmotion::solver::LinearSolver::condensed_available() {
        let kkt = &sol.timing.kkt;
        assert!(
            kkt.answered > 0 && kkt.factorisations > kkt.answered,
            "{kkt:?}"
        );
    }
    let rep = &sol.report;
    let weight = p.model.total_mass() * 9.81;
    // sum_i G_i F_i = D2 at every verifier sample.
    assert!(
        rep.balance_residual < 1e-9 * weight,
        "balance residual {}",
        rep.balance_residual
    );
    for f in [
        Family::FrictionCone,
        Family::Torque,
        Family::PositionLimit,
        Family::VelocityLimit,
    ] {
        let r = rep
            .family(f)
            .unwrap_or_else(|| panic!("{} not verified", f.name()));
        assert!(r.worst <= 0.0, "{}: {:?}", f.name(), r);
        assert!(r.checked > 100);
    }
    assert!(
        rep.max_drift_mm() < 1.0,
        "contact drift {} mm",
        rep.max_drift_mm()
    );
    assert!(
        (rep.cost - sol.objective).abs() < 1e-3 * sol.objective,
        "quadrature cost {} vs {}",
        rep.cost,
        sol.objective
    );

    // At the end, the torso is over the left foot (60 % of the way) and at rest.
    let m = &p.model;
    let end = sol.trajectory.state(sol.trajectory.duration());
    let l = common::frame_position(m, &common::biped_posture(m), "l_sole");
    let torso = common::frame_position(m, &end.q, "torso");
    assert!(
        (torso[1] - 0.6 * l[1]).abs() < 1e-6,
        "torso y {} vs {}",
        torso[1],
        0.6 * l[1]
    );
    assert!(end.qd.iter().all(|v| v.abs() < 1e-6));
    // The left foot now carries most of the weight.
    let qty = sample(&sol.transcription, &sol.x, (0, 1.0), &end).unwrap();
    let fz = |slot: usize| -> f64 {
        qty.slot_points[slot]
            .clone()
            .map(|i| qty.forces[i].0[2])
            .sum()
    };
    assert!(
        fz(0) > 0.6 * weight && fz(1) > 0.0,
        "left {} right {} of {weight}",
        fz(0),
        fz(1)
    );

    // Results files, written atomically and readable.
    let dir = std::env::temp_dir().join(format!("mcmotion-test-{}", std::process::id()));
    let rec = write_results(&dir, &sol, 0.02).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("motion.json")).unwrap()).unwrap();
    assert_eq!(json["samples"].as_array().unwrap().len(), rec.samples.len());
    assert_eq!(json["dof_names"].as_array().unwrap().len(), m.nv());
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t,phase,q_base_x") && header.contains("left_0_fz"));
    assert_eq!(csv.lines().count(), rec.samples.len() + 1);
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".tmp")
        })
        .collect();
    assert!(leftovers.is_empty());
    std::fs::remove_dir_all(&dir).unwrap();

    // Writing where no folder can be created is a clear error, not a panic.
    let bad = std::path::Path::new("/proc/mcmotion-cannot-write-here");
    assert!(matches!(
        write_results(bad, &sol, 0.02),
        Err(ProblemError::Io { .. })
    ));
}

#[test]
fn floating_contact_settles_inside_its_bounds_without_drift() {
    let mut p = common::biped_weight_shift(3);
    // The right foot's x floats in [-0.08, 0.08], starting 6 cm away from where it stands.
    p.contacts[1].target[0] = Component::Floating {
        lower: -0.08,
        upper: 0.08,
        init: 0.06,
    };
    let sol = solve(&p, &SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}: {:?}", sol.status, sol.worst_rows);
    assert_eq!(sol.floating.len(), 1);
    let f = &sol.floating[0];
    assert_eq!((f.contact.as_str(), f.component.as_str()), ("right", "x"));
    assert!(f.value > -0.08 && f.value < 0.08, "{f:?}");
    // Where the foot really is equals the floating value, and it stays there.
    let foot = common::frame_position(&p.model, &sol.trajectory.state(0.0).q, "r_sole");
    assert!(
        (foot[0] - f.value).abs() < 5e-4,
        "foot x {} vs floating {}",
        foot[0],
        f.value
    );
    assert!(
        sol.report.max_drift_mm() < 1.0,
        "drift {} mm",
        sol.report.max_drift_mm()
    );
}

#[test]
fn an_unreachable_stance_reports_status_and_the_worst_constraints() {
    let mut p = common::biped_weight_shift(2);
    // The torso cannot reach 0.5 m sideways with both feet on the ground.
    if let mcmotion::problem::ConstraintSpec::FrameAt { position, .. } = &mut p.constraints[3] {
        position[1] = Some(0.5);
    }
    let s = SolveSettings {
        solver: default_solver().max_iter(60),
        progress: false,
    };
    let sol = solve(&p, &s).unwrap();
    assert!(!sol.succeeded(), "status {:?}", sol.status);
    assert!(!sol.worst_rows.is_empty());
    let all = format!("{:?}", sol.worst_rows);
    assert!(
        all.contains("torso at end of shift") || all.contains("contact geometry"),
        "{all}"
    );
    assert!(sol
        .worst_rows
        .windows(2)
        .all(|w| w[0].amount >= w[1].amount));
}
