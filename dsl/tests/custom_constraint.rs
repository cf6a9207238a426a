//! User-defined constraint types (`#[mcmotion::constraint]`) on the test biped: name checks at
//! resolve time, exact Jacobians, every Taylor order, and a solve in which a bound on the
//! right knee (an "injured knee", as in the paper's injured-walk study) is verified.

use crate::common;

use mcmotion::constraints::{Context, Family};
use mcmotion::core::Scalar;
use mcmotion::nlp::Transcription;
use mcmotion::problem::{ConstraintSpec, Problem, ProblemError, Scope};
use mcmotion::solve::{default_solver, solve, Solution, SolveSettings};

/// The right knee angle (rad).
#[mcmotion::constraint]
fn right_knee<S: Scalar>(ctx: &Context<S>) -> S {
    ctx.q("r_knee")
}

/// A mix of every accessor of the context, to check their derivatives.
#[mcmotion::constraint]
fn everything<S: Scalar>(ctx: &Context<S>) -> S {
    let torso = ctx.frame_position("torso");
    let rpy = ctx.frame_rpy("l_sole");
    let rot = ctx.frame_rotation("torso");
    let com = ctx.com();
    let f = ctx.force("left");
    let pf = ctx.point_force("right", 2);
    let d2 = ctx.d2_force();
    let n = ctx.d2_moment();
    let pose = ctx.contact_pose("right");
    torso[2].clone() * com[0].clone()
        + rpy[1].clone()
        + rot[0][2].clone()
        + (f[2].clone() + pf[0].clone() + d2[2].clone() + n[0].clone()) * 1e-3
        + pose[2].clone()
        + pose[5].clone()
        + ctx.q("l_knee").mul_ref(&ctx.qd("r_knee"))
        + ctx.qdd("l_hip_pitch") * 0.01
        + ctx.tau("l_knee") * 0.01
        + ctx.constant(0.5)
}

#[mcmotion::constraint]
fn bad_dof<S: Scalar>(ctx: &Context<S>) -> S {
    ctx.q("r_kne")
}

#[mcmotion::constraint]
fn bad_frame<S: Scalar>(ctx: &Context<S>) -> S {
    ctx.frame_position("torsoo")[2].clone()
}

#[mcmotion::constraint]
fn bad_contact<S: Scalar>(ctx: &Context<S>) -> S {
    ctx.force("lef")[2].clone()
}

/// Asks for an unknown name only when the left knee is bent: the probe at resolve time (all
/// values zero) does not see it.
#[mcmotion::constraint]
fn hidden_bad_name<S: Scalar>(ctx: &Context<S>) -> S {
    if ctx.q("l_knee").re() > 0.3 {
        ctx.q("nope")
    } else {
        ctx.q("l_knee")
    }
}

fn with(mut p: Problem, c: ConstraintSpec) -> Problem {
    p.constrain(c);
    p
}

fn shift(c: impl mcmotion::constraints::CustomConstraint, lo: f64, hi: f64, n: usize) -> Problem {
    with(
        common::biped_weight_shift(n),
        ConstraintSpec::custom(c, lo, hi, Scope::phases(&["shift"])),
    )
}

#[test]
fn unknown_names_are_reported_with_the_nearest_ones() {
    let cases: [(Problem, &str); 3] = [
        (
            shift(bad_dof {}, 0.0, 1.0, 2),
            "custom constraint `bad_dof`: unknown dof `r_kne`; nearest: r_knee",
        ),
        (
            shift(bad_frame {}, 0.0, 1.0, 2),
            "custom constraint `bad_frame`: unknown frame `torsoo`; nearest: torso",
        ),
        (
            shift(bad_contact {}, 0.0, 1.0, 2),
            "custom constraint `bad_contact`: unknown contact `lef`; nearest: left",
        ),
    ];
    for (p, msg) in cases {
        let e = p.resolve().unwrap_err();
        assert!(matches!(e, ProblemError::InConstraint { .. }), "{e:?}");
        assert!(e.to_string().starts_with(msg), "{e}");
    }
    // An unknown phase in the scope.
    let p = with(
        common::biped_weight_shift(2),
        ConstraintSpec::custom(right_knee {}, 0.0, 1.0, Scope::phases(&["shfit"])),
    );
    assert!(p
        .resolve()
        .unwrap_err()
        .to_string()
        .contains("nearest: shift"));
    // Reversed bounds.
    assert!(shift(right_knee {}, 1.0, 0.0, 2).resolve().is_err());
}

#[test]
fn a_name_missed_by_the_probe_fails_the_evaluation_without_panicking() {
    let mut p = shift(hidden_bad_name {}, -1.0, 1.0, 2);
    let mut q = common::biped_posture(&common::biped());
    q[p.model.dof_id("l_knee").unwrap()] = 0.6;
    p.initial_posture(q);
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let e = t.evaluate(&t.start.x, true).unwrap_err();
    assert!(e.to_string().contains("not finite"), "{e}");
    // The verifier counts the NaN as a violation.
    let report = mcmotion::check::verify(&t, &t.start.x, 5);
    let f = report.family(Family::Custom).unwrap();
    assert_eq!(f.worst, f64::INFINITY);
    assert_eq!(f.at.as_ref().unwrap().item, "hidden_bad_name");
}

#[test]
fn jacobian_of_custom_rows_matches_finite_differences() {
    let mut p = shift(everything {}, -100.0, 100.0, 2);
    p.constrain(ConstraintSpec::custom(right_knee {}, 0.0, 0.15, Scope::All));
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let x = common::perturbed(&t.start.x, 11);
    let e = t.evaluate(&x, true).unwrap();
    let rows = t.plan.rows();
    let custom: Vec<usize> = (0..t.plan.m)
        .filter(|&r| rows[r].family == Family::Custom)
        .collect();
    // 2 intervals x: `everything` in [-100, 100], a row per Bernstein coefficient and a margin
    // row; `right_knee` in [0, 0.15], whose margin floor (1e-3) exceeds 1e-2 of its half-width,
    // a row per coefficient and side (`constraints::enclosed`).
    let order = t.resolved.options.order;
    assert_eq!(custom.len(), 2 * ((order + 2) + 2 * (order + 1)));
    assert!(custom.iter().any(|&r| rows[r].item == 0) && custom.iter().any(|&r| rows[r].item == 1));
    let n = t.layout.n;
    let mut dense = vec![vec![0.0; n]; t.plan.m];
    for (&(r, c), v) in t
        .plan
        .jacobian_structure()
        .iter()
        .zip(e.jac.as_ref().unwrap())
    {
        dense[r][c] += v;
    }
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    let mut nonzero = 0;
    for c in 0..n {
        let mut xp = x.clone();
        xp[c] += h;
        let mut xm = x.clone();
        xm[c] -= h;
        let (gp, gm) = (
            t.evaluate(&xp, false).unwrap().g,
            t.evaluate(&xm, false).unwrap().g,
        );
        for &r in &custom {
            let fd = (gp[r] - gm[r]) / (2.0 * h);
            worst = worst.max((fd - dense[r][c]).abs() / (1.0 + fd.abs()));
            nonzero += (dense[r][c] != 0.0) as usize;
        }
    }
    assert!(nonzero > 0);
    assert!(worst < 1e-5, "worst relative Jacobian error {worst:e}");
}

#[test]
fn every_taylor_order_evaluates_custom_constraints() {
    for order in 3..=8 {
        let mut p = shift(everything {}, -100.0, 100.0, 1);
        p.options.order = order;
        let t = Transcription::new(p.resolve().unwrap()).unwrap();
        let e = t.evaluate(&t.start.x, true).unwrap();
        let rows = t.plan.rows();
        let custom: Vec<usize> = (0..t.plan.m)
            .filter(|&r| rows[r].family == Family::Custom)
            .collect();
        assert_eq!(custom.len(), order + 2, "order {order}");
        assert!(custom.iter().all(|&r| e.g[r].is_finite()));
    }
}

/// Largest right-knee angle over the motion, sampled finely.
fn max_right_knee(sol: &Solution) -> f64 {
    let m = common::biped();
    let d = m.dof_id("r_knee").unwrap();
    let total = sol.trajectory.duration();
    (0..=400)
        .map(|i| sol.trajectory.state(total * i as f64 / 400.0).q[d])
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn an_injured_knee_bound_is_verified_after_a_solve() {
    let settings = SolveSettings {
        solver: default_solver().max_iter(400),
        ..SolveSettings::default()
    };
    let free = solve(&common::biped_weight_shift(4), &settings).unwrap();
    assert!(free.succeeded(), "{:?} {:?}", free.status, free.worst_rows);
    let unconstrained = max_right_knee(&free);
    println!("unconstrained: max right knee {unconstrained:.4} rad");
    let limit = 0.15;
    assert!(
        unconstrained > limit + 0.05,
        "the free motion bends the knee {unconstrained}"
    );

    let sol = solve(
        &shift(right_knee {}, f64::NEG_INFINITY, limit, 4),
        &settings,
    )
    .unwrap();
    assert!(sol.succeeded(), "{:?} {:?}", sol.status, sol.worst_rows);
    let constrained = max_right_knee(&sol);
    let f = sol.report.family(Family::Custom).expect("verified");
    println!(
        "constrained: max right knee {constrained:.4} rad, verifier worst {:.3e} at {:?}",
        f.worst, f.at
    );
    assert!(f.worst <= 0.0, "verifier: {f:?}");
    assert_eq!(f.checked, 4 * sol.report.samples_per_interval);
    assert_eq!(f.at.as_ref().unwrap().item, "right_knee");
    // The verifier saw the same quantity as the trajectory.
    assert!(
        (f.worst_abs - (constrained - limit)).abs() < 1e-3,
        "{} vs {}",
        f.worst_abs,
        constrained - limit
    );
    // The bound is active (within 1 cm rad of the limit) where the free motion violated it.
    assert!(
        constrained <= limit + 1e-9 && constrained > limit - 0.01,
        "{constrained}"
    );
    assert!(sol.report.worst() <= 1e-6, "{:?}", sol.report.families);
}

#[test]
fn motion_macro_uses_custom_constraints_by_path() {
    mod knees {
        pub(super) use super::right_knee;
    }
    let p = mcmotion::motion! {
        robot "../tests/data/robots/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
        phase stand: 0.8 s, 4 intervals, contacts [left, right];
        phase swing: 0.8 s, 4 intervals, contacts [left];
        constraint custom knees::right_knee in 0.0..0.8 during [swing];
        constraint custom everything <= 100.0;
        initial posture { base_z: 0.75 };
    };
    let r = p.resolve().unwrap();
    assert_eq!(r.customs.len(), 2);
    assert_eq!(r.customs[0].label, "right_knee");
    assert_eq!((r.customs[0].lower, r.customs[0].upper), (0.0, 0.8));
    assert_eq!(r.customs[0].phases, [1]);
    assert_eq!(r.customs[1].phases, [0, 1]);
    assert_eq!(r.customs[1].upper, 100.0);
    assert!(r.customs[1].lower.is_infinite());
    assert_eq!(
        r.customs[0].names.dofs,
        [("r_knee".to_string(), r.model.dof_id("r_knee").unwrap())]
    );
}
