//! The exact Hessian of the Lagrangian: every family in every enclosure mode, custom
//! constraints and the cost against central differences of the exact gradient; symmetry by
//! construction (lower triangle); thread-count independence; Ipopt's second-order derivative
//! checker.

use crate::common;

use mcmotion::constraints::{Context, Family};
use mcmotion::core::Scalar;
use mcmotion::enclosure::Enclosure;
use mcmotion::nlp::{Evaluation, MotionNlp, Transcription};
use mcmotion::problem::{ConstraintSpec, Friction, Hessian, Problem, Scope};
use mcmotion::solver::IpoptSolver;
use std::collections::BTreeMap;

/// Frames, rotations, the CoM, forces, D2 and dofs together, to exercise the custom path.
#[mcmotion::constraint]
fn mixed<S: Scalar>(ctx: &Context<S>) -> S {
    let torso = ctx.frame_position("torso");
    let rot = ctx.frame_rotation("torso");
    let com = ctx.com();
    let f = ctx.force("left");
    let d2 = ctx.d2_moment();
    torso[2].mul_ref(&com[0])
        + rot[0][2].clone()
        + (f[2].clone() + d2[0].clone()) * 1e-3
        + ctx.q("l_knee").mul_ref(&ctx.qd("r_knee"))
        + ctx.tau("l_knee") * 0.01
}

/// Pseudo-random numbers in [-1, 1] (seeded LCG), deterministic.
fn uniform(n: usize, seed: u64) -> Vec<f64> {
    common::perturbed(&vec![0.0; n], seed)
        .iter()
        .map(|v| v * 100.0)
        .collect()
}

/// The dense gradient of `sigma f + lambda^T g` from an evaluation with derivatives.
fn lagrangian_gradient(t: &Transcription, e: &Evaluation, sigma: f64, lambda: &[f64]) -> Vec<f64> {
    let mut g: Vec<f64> = e.grad.as_ref().unwrap().iter().map(|v| sigma * v).collect();
    for (&(r, c), v) in t
        .plan
        .jacobian_structure()
        .iter()
        .zip(e.jac.as_ref().unwrap())
    {
        g[c] += lambda[r] * v;
    }
    g
}

/// The dense symmetric Hessian from the lower-triangle values.
fn dense(t: &Transcription, x: &[f64], sigma: f64, lambda: &[f64]) -> Vec<Vec<f64>> {
    let n = t.layout.n;
    let vals = t.hessian(x, sigma, lambda).unwrap();
    let mut h = vec![vec![0.0; n]; n];
    for (&(r, c), v) in t.hessian.as_ref().unwrap().structure.iter().zip(&vals) {
        assert!(r >= c, "({r}, {c}) above the diagonal");
        h[r][c] += v;
        if r != c {
            h[c][r] += v;
        }
    }
    h
}

/// Worst `|H - FD| / (1 + |FD|)` for each choice of weights `(sigma, lambda)`, FD being
/// central differences of the exact gradient (each perturbed point is evaluated once and
/// contracted with every choice). Each entry takes the better of the `steps` (1e-6 and 1e-7
/// by default): near-binding torque rows have third derivatives large enough that a step of
/// 1e-6 is off by 4e-5 (the error falls with h^2), while entries near zero pick up rounding
/// noise of order 1e-5 at 1e-7.
fn worst_errors(
    t: &Transcription,
    x: &[f64],
    weights: &[(f64, Vec<f64>)],
    steps: &[f64],
) -> Vec<f64> {
    let hs: Vec<_> = weights.iter().map(|(s, l)| dense(t, x, *s, l)).collect();
    let n = t.layout.n;
    let mut worst = vec![0.0f64; weights.len()];
    for c in 0..n {
        let mut best = vec![vec![f64::INFINITY; n]; weights.len()];
        for &step in steps {
            let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
            xp[c] += step;
            xm[c] -= step;
            let ep = t.evaluate(&xp, true).unwrap();
            let em = t.evaluate(&xm, true).unwrap();
            for (w, (sigma, lambda)) in weights.iter().enumerate() {
                let gp = lagrangian_gradient(t, &ep, *sigma, lambda);
                let gm = lagrangian_gradient(t, &em, *sigma, lambda);
                for r in 0..n {
                    let fd = (gp[r] - gm[r]) / (2.0 * step);
                    let e = (hs[w][r][c] - fd).abs() / (1.0 + fd.abs());
                    best[w][r] = best[w][r].min(e);
                }
            }
        }
        for (wst, b) in worst.iter_mut().zip(&best) {
            *wst = b.iter().fold(*wst, |m, e| m.max(*e));
        }
    }
    worst
}

/// For each family (and the cost, as `None`): the worst error with random multipliers on
/// that family's rows only.
fn per_family(p: &Problem) -> BTreeMap<Option<Family>, f64> {
    per_family_with(p, &[1e-6, 1e-7])
}

/// [`per_family`] with the better of the given steps, on the double-precision sweeps
/// (the default single-precision ones are compared with them below).
fn per_family_with(p: &Problem, steps: &[f64]) -> BTreeMap<Option<Family>, f64> {
    let mut p = p.clone();
    p.options.hessian = Hessian::Exact;
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let x = common::perturbed(&t.start.x, 11);
    let rows = t.plan.rows();
    let lambda = uniform(rows.len(), 5);
    let mut families: Vec<Family> = rows.iter().map(|r| r.family).collect();
    families.sort();
    families.dedup();
    let mut keys = vec![None];
    let mut weights = vec![(0.7, vec![0.0; rows.len()])];
    for f in families {
        let l: Vec<f64> = rows
            .iter()
            .zip(&lambda)
            .map(|(r, l)| if r.family == f { *l } else { 0.0 })
            .collect();
        keys.push(Some(f));
        weights.push((0.0, l));
    }
    keys.into_iter()
        .zip(worst_errors(&t, &x, &weights, steps))
        .collect()
}

fn assert_all(what: &str, errs: &BTreeMap<Option<Family>, f64>, expected: &[Family]) {
    for (f, e) in errs {
        let name = f.map_or("cost", Family::name);
        assert!(*e < 1e-5, "{what}, {name}: worst relative error {e:e}");
    }
    for f in expected {
        assert!(
            errs.contains_key(&Some(*f)),
            "{what}: {} not exercised",
            f.name()
        );
    }
}

#[test]
fn every_family_in_every_mode_matches_differences_of_the_gradient() {
    for mode in [Enclosure::Bernstein, Enclosure::Extrema, Enclosure::Grid(3)] {
        let mut p = common::biped_all_families(1);
        p.options.enclosure = mode;
        assert_all(&format!("{mode:?}"), &per_family(&p), &common::ALL_FAMILIES);
    }
}

#[test]
fn the_quadratic_friction_cone_matches_differences_of_the_gradient() {
    let mut p = common::biped_all_families(1);
    p.options.friction = Friction::Cone;
    assert_all("cone", &per_family(&p), &[Family::FrictionCone]);
}

#[test]
fn knot_contact_rows_match_differences_of_the_gradient() {
    for mode in [Enclosure::Bernstein, Enclosure::Grid(3)] {
        let mut p = common::biped_all_families(1);
        p.options.enclosure = mode;
        p.options.contact_rows = mcmotion::problem::ContactRows::KNOTS;
        assert_all(
            &format!("knots {mode:?}"),
            &per_family(&p),
            &[Family::ContactGeometry, Family::FloatingContact],
        );
    }
}

#[test]
fn custom_constraints_match_differences_of_the_gradient() {
    let mut p = common::biped_weight_shift(1);
    p.constrain(ConstraintSpec::custom(mixed {}, -5.0, 5.0, Scope::All));
    assert_all("custom", &per_family(&p), &[Family::Custom]);
}

#[test]
fn clearance_rows_match_differences_of_the_gradient() {
    // Steps up to 1e-4: on the pendulum the Lagrangian's gradient (multipliers up to 100 on
    // every ball's rows) has rounding noise ~1e-9, so the differences' error falls as 1/h
    // (measured worst: 3.3e-3 at 1e-7, 2.1e-4 at 1e-6, 2.7e-5 at 1e-5, 4.3e-6 at 1e-4).
    let steps = [1e-4, 1e-5, 1e-6, 1e-7];
    for mode in [Enclosure::Bernstein, Enclosure::Extrema, Enclosure::Grid(3)] {
        let p = common::pendulum_under_a_beam(mode, 2);
        let errs = per_family_with(&p, &steps);
        assert_all(
            &format!("pendulum {mode:?}"),
            &errs,
            &[Family::Clearance, Family::SeparatingPlane],
        );
    }
    // A free-flyer: ball pairs between the legs and a foot against a box.
    for mode in [Enclosure::Bernstein, Enclosure::Grid(3)] {
        let mut p = common::biped_clearance(1);
        p.options.enclosure = mode;
        assert_all(
            &format!("biped {mode:?}"),
            &per_family(&p),
            &[Family::Clearance, Family::SeparatingPlane],
        );
    }
}

#[test]
fn the_arm_with_a_free_duration_matches_differences_of_the_gradient() {
    // Two intervals: the finite differences take one gradient per variable and step.
    let p = common::arm_with(Enclosure::Bernstein, 2);
    assert_all("arm", &per_family(&p), &[Family::Torque, Family::Discrete]);
}

#[test]
fn values_do_not_depend_on_the_thread_count() {
    let t = Transcription::new(common::biped_all_families(2).resolve().unwrap()).unwrap();
    let x = common::perturbed(&t.start.x, 3);
    let lambda = uniform(t.plan.m, 9);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| t.hessian(&x, 0.3, &lambda).unwrap())
    };
    let one = run(1);
    assert!(one.iter().any(|v| *v != 0.0));
    assert_eq!(one, run(2));
    assert_eq!(one, run(4));
}

#[test]
fn limited_memory_transcriptions_have_no_hessian() {
    let mut p = common::biped_weight_shift(1);
    p.options.hessian = Hessian::LimitedMemory;
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    assert!(t.hessian.is_none());
    let err = t
        .hessian(&t.start.x, 1.0, &vec![0.0; t.plan.m])
        .unwrap_err();
    assert!(err.0.contains("limited-memory"), "{err}");
}

/// Ipopt's own checker on the arm: an independent reading of the Hessian through Ipopt's
/// interface (structure, triangle, scaling by the multipliers). The biped's Hessian is
/// checked entry by entry for every family above; Ipopt's checker differentiates every row
/// separately, and on the biped (one interval per phase) it took 155 of the suite's seconds.
#[test]
fn ipopt_second_order_derivative_checker_passes_on_the_arm() {
    // Two intervals: the finite differences take one gradient per variable and step.
    let p = common::arm_with(Enclosure::Bernstein, 2);
    let mut nlp = MotionNlp::new(Transcription::new(p.resolve().unwrap()).unwrap());
    // Tolerance 1e-3 rather than Ipopt's 1e-4: the checker's one-sided differences of the
    // Jacobian were off by ~2e-4 on the biped's torque rows (it reported entries (6, 15)
    // and (15, 6) of one row's Hessian as -0.22097 and -0.22071, where the exact Hessian is
    // symmetric), while a wrong term is off by O(1).
    let solver = IpoptSolver::new()
        .option_num("point_perturbation_radius", 0.01)
        .option_num("derivative_test_tol", 1e-3);
    let check = solver.check_second_derivatives(&mut nlp).unwrap();
    assert!(
        check.passed(),
        "{}: {} errors:\n{}",
        p.name,
        check.errors,
        check.report
    );
}

#[test]
fn a_non_finite_point_or_a_wrong_length_is_an_error_not_a_panic() {
    let t = Transcription::new(common::biped_weight_shift(1).resolve().unwrap()).unwrap();
    let mut x = t.start.x.clone();
    x[3] = f64::NAN;
    let err = t.hessian(&x, 1.0, &vec![0.0; t.plan.m]).unwrap_err();
    assert!(err.0.contains("x[3]"), "{err}");
    let err = t.hessian(&t.start.x, 1.0, &[0.0; 3]).unwrap_err();
    assert!(err.0.contains("multipliers"), "{err}");
    // Through the solver interface: Ipopt's callback gets the error, not a panic.
    let mut nlp = MotionNlp::new(t);
    let n = nlp.t.hessian.as_ref().unwrap().structure.len();
    let mut vals = vec![0.0; n];
    use mcmotion::solver::Nlp;
    let e = nlp
        .hessian_values(&x, true, 1.0, &vec![0.0; nlp.m()], &mut vals)
        .unwrap_err();
    assert!(e.0.contains("not finite"), "{e}");
}

/// The limit rows are linear in the control points for given durations, so with a free
/// duration the Hessian couples a control point with the duration, not with the dof's other
/// control points: two points share an entry only through an interval (at most 3 apart).
/// A dense declared block had put every pair of a dof's points in the KKT matrix.
#[test]
fn control_points_far_apart_share_no_hessian_entry() {
    let mut p = common::arm_with(Enclosure::Bernstein, 8);
    p.options.velocity_limits = true;
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let point: BTreeMap<usize, usize> = t.layout.owned_ctrl().map(|(_, _, i, v)| (v, i)).collect();
    let structure = &t.hessian.as_ref().unwrap().structure;
    let mut pairs = 0;
    for (r, c) in structure {
        if let (Some(a), Some(b)) = (point.get(r), point.get(c)) {
            assert!(a.abs_diff(*b) <= 3, "points {a} and {b} share ({r}, {c})");
            pairs += 1;
        }
    }
    assert!(pairs > 0);
    let duration = t.layout.duration[0].expect("a free duration");
    assert!(point
        .keys()
        .all(|v| structure.contains(&(duration.max(*v), duration.min(*v)))));
}

/// `Hessian::Single` sweeps the same second derivatives in `f32`: on every family of the
/// biped, with random multipliers, each entry within `1e-5` of the largest of the
/// double-precision Hessian, which it does not copy.
#[test]
fn the_single_precision_hessian_agrees_with_the_double_one() {
    let hessian = |h: Hessian| {
        let mut p = common::biped_all_families(1);
        p.options.hessian = h;
        let t = Transcription::new(p.resolve().unwrap()).unwrap();
        let x = common::perturbed(&t.start.x, 3);
        let lambda = uniform(t.plan.m, 9);
        t.hessian(&x, 0.3, &lambda).unwrap()
    };
    let (double, single) = (hessian(Hessian::Exact), hessian(Hessian::Single));
    assert_eq!(double.len(), single.len());
    let scale = double.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = double
        .iter()
        .zip(&single)
        .fold(0.0f64, |m, (d, s)| m.max((d - s).abs()));
    assert!(worst <= 1e-5 * scale, "worst {worst:e} against {scale:e}");
    assert_ne!(double, single);
}
