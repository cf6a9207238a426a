//! The proof over every t: Taylor-model enclosures of the solved motion hold every dense
//! sample, prove the families that hold, and refuse to prove a violation hiding between
//! samples; the proved tails of the rows' series hold their series' error.

use crate::common;

use mcmotion::check::proved::interval_models;
use mcmotion::check::tail::interval_comparisons;
use mcmotion::check::{margin_against_tail, sample, verify_trajectory, Verdict, VerifierReport};
use mcmotion::constraints::{continuous, BoxMeasure, Family};
use mcmotion::enclosure::Enclosure;
use mcmotion::solve::{solve, Solution, SolveSettings};
use std::sync::Arc;

fn verdict(r: &VerifierReport, f: Family) -> Verdict {
    r.family(f).expect("family checked").verdict
}

/// Largest |torque| of dof `d` over `n` evenly spaced samples of every interval.
fn torque_max(sol: &Solution, d: usize, n: usize) -> f64 {
    let t = &sol.transcription;
    let mut m: f64 = 0.0;
    for (j, ph) in sol.trajectory.phases.iter().enumerate() {
        let h = ph.duration / t.layout.spans[j] as f64;
        for k in 0..t.layout.spans[j] {
            for i in 0..n {
                let tl = h * (k as f64 + i as f64 / (n - 1) as f64);
                let q = sample(
                    t,
                    &sol.x,
                    (j, tl / ph.duration),
                    &sol.trajectory.state_in(j, tl),
                )
                .unwrap();
                m = m.max(q.tau[d].abs());
            }
        }
    }
    m
}

#[test]
fn the_torque_limited_arm_is_proved_tightly_and_a_peak_between_samples_is_not() {
    let sol = solve(
        &common::arm(Enclosure::Bernstein),
        &SolveSettings::default(),
    )
    .unwrap();
    assert!(sol.succeeded(), "{:?}", sol.status);
    for f in &sol.report.families {
        assert_eq!(f.verdict, Verdict::Proved, "{}: {:?}", f.family, f.proved);
    }
    // Torques are active (the time cost drives them to their limits): the proved bound is
    // within 1e-3 of the limit above the sampled worst.
    let tq = sol.report.family(Family::Torque).unwrap();
    let bound = tq.proved.as_ref().unwrap().bound_abs;
    assert!(
        bound >= tq.worst_abs,
        "{bound} below the samples' {}",
        tq.worst_abs
    );
    assert!(
        bound - tq.worst_abs < 1e-3 * 150.0,
        "{bound} vs {}",
        tq.worst_abs
    );

    // The dof whose torque peaks most between the samples 0, 1/2, 1 of its intervals; its
    // limit set halfway between that peak and the samples' largest value.
    let nv = sol.transcription.resolved.model.nv();
    let (d, dense, coarse) = (0..nv)
        .map(|d| (d, torque_max(&sol, d, 401), torque_max(&sol, d, 3)))
        .max_by(|a, b| (a.1 - a.2).total_cmp(&(b.1 - b.2)))
        .unwrap();
    assert!(
        dense - coarse > 1e-3,
        "no peak between samples: {dense} vs {coarse}"
    );
    let limit = 0.5 * (dense + coarse);
    let mut t = sol.transcription.clone();
    let mut r = (*t.resolved).clone();
    let mut model = (*r.model).clone();
    model.joints[d - model.base.ndof()].limits.effort = limit;
    r.model = Arc::new(model);
    t.resolved = Arc::new(r);
    let few = verify_trajectory(&t, &sol.x, &sol.trajectory, 3);
    let tq = few.family(Family::Torque).unwrap();
    assert!(tq.worst <= 0.0, "the three samples see it: {}", tq.worst);
    assert_eq!(tq.verdict, Verdict::HoldsAtSamples);
    // The bound is the peak's excess, from above and within 1e-3 of the limit.
    let bound = tq.proved.as_ref().unwrap().bound_abs;
    assert!(bound >= dense - limit, "{bound} < {}", dense - limit);
    assert!(
        bound < dense - limit + 1e-3 * limit,
        "{bound} vs {}",
        dense - limit
    );
    let all = verify_trajectory(&t, &sol.x, &sol.trajectory, 200);
    assert_eq!(verdict(&all, Family::Torque), Verdict::Violated);
    // As `motion.json` has them.
    let json = serde_json::to_string(&few).unwrap();
    assert!(
        json.contains(r#""verdict":"holds_at_samples""#),
        "{json:.300}"
    );
    assert!(json.contains(r#""verdict":"proved""#), "{json:.300}");
}

/// Every continuous constraint's model on every quarter of every interval of a solved biped
/// motion (kinematics, RNEA, contact forces from D2, friction, torques) holds the f64 values
/// at dense samples, and is tight there.
#[test]
fn biped_enclosures_hold_every_dense_sample() {
    let sol = solve(&common::biped_weight_shift(2), &SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}", sol.status);
    for f in [Family::Torque, Family::FrictionCone, Family::PositionLimit] {
        assert_eq!(verdict(&sol.report, f), Verdict::Proved, "{}", f.name());
    }
    let t = &sol.transcription;
    let traj = &sol.trajectory;
    let mut checked = 0;
    for (j, ph) in traj.phases.iter().enumerate() {
        let h = ph.duration / t.layout.spans[j] as f64;
        for k in 0..t.layout.spans[j] {
            for quarter in 0..4 {
                let w = (quarter as f64 / 4.0, (quarter + 1) as f64 / 4.0);
                let models = interval_models(t, &sol.x, traj, j, k, w).expect("evaluates");
                for i in 0..=20 {
                    let tau = i as f64 / 20.0;
                    let tl = h * (k as f64 + w.0 + (w.1 - w.0) * tau);
                    let st = traj.state_in(j, tl);
                    let q = sample(t, &sol.x, (j, tl / traj.phases[j].duration), &st).unwrap();
                    let values = continuous(&t.resolved, j, &q, BoxMeasure::Exact);
                    for (m, v) in models.iter().zip(&values) {
                        let e = m.value.eval(tau);
                        // The f64 sample is off the exact value by its own rounding (a chain
                        // of ~10^4 operations on values up to ~10^2): 1e-9 of slack.
                        let scale = v.value.abs().max(1.0);
                        let what = format!(
                            "{:?} item {} phase {j} interval {k} quarter {quarter} tau {tau}",
                            v.spec.family, v.spec.item
                        );
                        assert!(
                            e.lo - 1e-9 * scale <= v.value && v.value <= e.hi + 1e-9 * scale,
                            "{what}: {} not in {e:?}",
                            v.value
                        );
                        assert!(e.hi - e.lo < 1e-3 * scale, "{what}: {e:?}");
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 1000, "{checked}");
    tails_hold_the_series_error(&sol);
}

/// On every interval of `sol`, each bounded constraint's proved tail is at least the
/// distance of the f64 value from its order-4 series at 101 samples, and the per-family
/// report counts every function.
fn tails_hold_the_series_error(sol: &Solution) {
    let t = &sol.transcription;
    let traj = &sol.trajectory;
    let mut functions = 0;
    let mut above = 0;
    for (j, ph) in traj.phases.iter().enumerate() {
        let h = ph.duration / t.layout.spans[j] as f64;
        for k in 0..t.layout.spans[j] {
            let comps = interval_comparisons(t, &sol.x, traj, j, k);
            assert!(!comps.is_empty());
            functions += comps.len();
            above += comps.iter().filter(|c| c.tail > c.margin).count();
            for i in 0..=100 {
                let u = i as f64 / 100.0;
                let tl = h * (k as f64 + u);
                let q = sample(t, &sol.x, (j, tl / ph.duration), &traj.state_in(j, tl)).unwrap();
                let values = continuous(&t.resolved, j, &q, BoxMeasure::Exact);
                let s = h * (u - 0.5);
                for c in &comps {
                    let v = values
                        .iter()
                        .find(|v| v.spec.family == c.family && v.spec.item == c.item)
                        .expect("the same constraint");
                    let p = c.series.iter().rev().fold(0.0, |acc, a| acc * s + a);
                    let err = (v.value - p).abs();
                    assert!(c.tail.is_finite() && c.margin > 0.0, "{c:?}");
                    assert!(
                        err <= c.tail + 1e-9 * v.value.abs().max(1.0),
                        "{:?} item {} phase {j} interval {k} u {u}: |g - p| {err} above {}",
                        c.family,
                        c.item,
                        c.tail
                    );
                }
            }
        }
    }
    let report = margin_against_tail(t, &sol.x, traj);
    assert_eq!(report.iter().map(|f| f.functions).sum::<usize>(), functions);
    assert_eq!(report.iter().map(|f| f.above).sum::<usize>(), above);
}
