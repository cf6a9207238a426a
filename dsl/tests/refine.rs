//! Refinement (`Options::refine`): the intervals of the phases where the verifier finds a
//! bound broken after Ipopt's success are halved by knot insertion, which keeps the motion
//! exactly, and the problem is solved again from it.

use crate::common;

use common::{biped_all_families, pendulum_under_a_beam};
use mcmotion::check::tail::{interval_comparisons, tail_floors};
use mcmotion::check::Verdict;
use mcmotion::constraints::Family;
use mcmotion::enclosure::Enclosure;
use mcmotion::nlp::Transcription;
use mcmotion::problem::{REFINE_TIME_FACTOR, REFINE_TIME_FLOOR};
use mcmotion::solve::refine::{self, phases_to_refine, refined};
use mcmotion::solve::{solve, SolveSettings};
use mcmotion::trajectory::Trajectory;

/// Largest difference of q, q', q'' between the motions of `(t, x)` and `(u, y)` over 600
/// instants.
fn motion_gap(t: &Transcription, x: &[f64], u: &Transcription, y: &[f64]) -> f64 {
    let (a, b) = (Trajectory::from_x(t, x), Trajectory::from_x(u, y));
    assert!((a.duration() - b.duration()).abs() < 1e-15);
    let mut gap = 0.0f64;
    for i in 0..=600 {
        let time = a.duration() * i as f64 / 600.0;
        let (s, r) = (a.state(time), b.state(time));
        for (v, w) in [(&s.q, &r.q), (&s.qd, &r.qd), (&s.qdd, &r.qdd)] {
            for (v, w) in v.iter().zip(w.iter()) {
                gap = gap.max((v - w).abs() / (1.0 + v.abs()));
            }
        }
    }
    gap
}

#[test]
fn refining_keeps_the_motion_exactly() {
    // Two phases joined C2 (the second's first control points computed), a floating
    // component, free durations and force weights.
    let p = biped_all_families(2);
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let x = common::perturbed(&t.start.x, 7);
    for phases in [vec![0], vec![1], vec![0, 1]] {
        let q = refined(&p, &t, &x, &phases).unwrap();
        for (j, ph) in q.phases.iter().enumerate() {
            let k = if phases.contains(&j) { 4 } else { 2 };
            assert_eq!(ph.count(), k, "{phases:?}");
        }
        let u = Transcription::new(q.resolve().unwrap()).unwrap();
        let y = &u.start.x;
        assert_eq!(y.len(), u.layout.n);
        let gap = motion_gap(&t, &x, &u, y);
        assert!(gap < 1e-9, "{phases:?}: {gap}");
        // Durations, force weights and the floating component carried over.
        let at = |l: &mcmotion::layout::Layout, v: &[f64]| -> Vec<f64> {
            (l.duration.iter().flatten())
                .chain(l.beta.iter().flatten().flatten())
                .chain(l.floating.iter().flatten().flatten())
                .map(|&i| v[i])
                .collect()
        };
        assert_eq!(at(&t.layout, &x), at(&u.layout, y));
    }
}

#[test]
fn each_half_of_a_refined_interval_starts_with_its_separating_plane() {
    let p = pendulum_under_a_beam(Enclosure::Bernstein, 4);
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let x = &t.start.x;
    let q = refined(&p, &t, x, &[0]).unwrap();
    let u = Transcription::new(q.resolve().unwrap()).unwrap();
    assert_eq!(u.layout.planes[0].len(), 8);
    for (k, planes) in u.layout.planes[0].iter().enumerate() {
        let (v, w) = (planes[0], t.layout.planes[0][k / 2][0]);
        assert_eq!(u.start.x[v..v + 6], x[w..w + 6], "interval {k}");
    }
    assert!(motion_gap(&t, x, &u, &u.start.x) < 1e-9);
}

#[test]
fn a_solve_that_passes_ipopt_but_not_the_verifier_is_refined_until_it_holds() {
    // Extrema rows of order 3 on 2 intervals: the link's swing under the beam is a series
    // whose truncation the rows do not cover; the verifier finds it 7.6 mm inside the
    // clearance.
    let mut p = pendulum_under_a_beam(Enclosure::Extrema, 2);
    p.options.order = 3;
    p.options.refine = 0;
    let s = solve(&p, &SolveSettings::default()).unwrap();
    assert!(s.succeeded() && s.refinements.is_empty());
    let coarse = s.report.clearance[0].distance;
    assert!(coarse < 0.005, "{coarse}");
    assert_eq!(phases_to_refine(&s.transcription, &s.report), vec![0]);
    assert!(s.report.violations.iter().all(|v| v.family == "clearance"));

    // Two rounds (the default): 4 intervals, then 8; each from the motion before it.
    p.options.refine = 2;
    let r = solve(&p, &SolveSettings::default()).unwrap();
    assert!(r.succeeded(), "{:?}", r.status);
    let rounds: Vec<_> = r.refinements.iter().map(|x| x.intervals.clone()).collect();
    assert_eq!(rounds, vec![vec![4], vec![8]]);
    // Each round improved on the one before, within its default time bound.
    assert!(r.refinements.iter().all(|x| x.improved && !x.timed_out));
    let most = (REFINE_TIME_FACTOR * r.solve_time).max(REFINE_TIME_FLOOR);
    assert!(r
        .refinements
        .iter()
        .all(|x| (REFINE_TIME_FLOOR..=most).contains(&x.time_limit)));
    assert!(r.refinements.iter().all(|x| x.phases == ["swing"]));
    assert_eq!(r.transcription.layout.spans, vec![8]);
    let total: usize = s.iterations + r.refinements.iter().map(|x| x.iterations).sum::<usize>();
    assert_eq!(r.iterations, total);
    // Each round starts from what the verifier found of the one before.
    assert!((r.refinements[0].worst_before - s.report.worst()).abs() < 1e-12);
    assert!(r.refinements[1].worst_before < 0.1 * r.refinements[0].worst_before);
    // Now it holds: the link clears the beam by the clearance.
    assert!(r.report.violations.is_empty(), "{:?}", r.report.violations);
    let fine = r.report.clearance[0].distance;
    assert!(fine >= 0.01, "{coarse} -> {fine}");
}

#[test]
fn a_margin_below_its_proved_tail_is_raised_on_the_same_intervals() {
    // Bernstein rows of order 4 on 2 intervals: the series tails of the link's clearance
    // are up to 9.6 times the margins the rows add for them, and the first solve ends 2 mm
    // inside the clearance between samples.
    let mut p = pendulum_under_a_beam(Enclosure::Bernstein, 2);
    p.options.refine = 0;
    let s = solve(&p, &SolveSettings::default()).unwrap();
    assert!(s.succeeded() && s.refinements.is_empty());
    assert!(
        s.report.clearance[0].distance < 0.009,
        "{:?}",
        s.report.clearance
    );
    assert!(s.report.violations.iter().all(|v| v.family == "clearance"));
    let traj = Trajectory::from_x(&s.transcription, &s.x);
    let floors = tail_floors(&s.transcription, &s.x, &traj, |f| f == Family::Clearance);
    // The clearance is the family left open, and the only one with margins to raise.
    assert_eq!(floors, tail_floors(&s.transcription, &s.x, &traj, |_| true));
    assert!(tail_floors(&s.transcription, &s.x, &traj, |f| f != Family::Clearance).is_empty());
    let compared: Vec<_> = (0..2)
        .flat_map(|k| {
            let c = interval_comparisons(&s.transcription, &s.x, &traj, 0, k);
            c.into_iter().map(move |c| (k, c))
        })
        .collect();
    let above = compared.iter().filter(|(_, c)| c.tail > c.margin).count();
    assert!(above > 0 && floors.len() == above, "{above} {floors:?}");
    // Every function above its margin gets a floor, on its interval and place.
    for (k, c) in compared.iter().filter(|(_, c)| c.tail > c.margin) {
        let key = (0, *k, c.place);
        assert!(
            c.family == Family::Clearance && floors.contains_key(&key),
            "{key:?}"
        );
    }

    // One round raises those margins to their tails on the same intervals: the motion is
    // then proved to clear the beam, where halving the intervals would grow the program.
    p.options.refine = 2;
    let r = solve(&p, &SolveSettings::default()).unwrap();
    assert!(r.succeeded(), "{:?}", r.status);
    assert_eq!(r.refinements.len(), 1, "{:?}", r.refinements);
    let round = &r.refinements[0];
    assert!(round.improved && round.margins == floors.len() && round.phases == ["swing"]);
    assert_eq!(round.intervals, vec![2]);
    assert_eq!(r.transcription.layout.spans, vec![2]);
    assert_eq!(r.transcription.resolved.margin_floors, floors);
    assert!(r.report.violations.is_empty(), "{:?}", r.report.violations);
    assert!(
        r.report.clearance[0].distance >= 0.01,
        "{:?}",
        r.report.clearance
    );
    assert!(r
        .report
        .families
        .iter()
        .all(|f| f.verdict == Verdict::Proved));
    let table = r.to_string();
    assert!(table.contains(&format!(
        "{} margins raised to their proved tails",
        floors.len()
    )));
}

#[test]
fn a_round_stopped_at_its_time_bound_leaves_the_best_motion_seen() {
    // The set-up above, whose first solve needs refinement; its rounds get no time at all.
    let mut p = pendulum_under_a_beam(Enclosure::Extrema, 2);
    p.options.order = 3;
    p.options.refine = 0;
    let s = solve(&p, &SolveSettings::default()).unwrap();
    p.options.refine = 2;
    p.options.refine_time = Some(1e-9);
    let r = solve(&p, &SolveSettings::default()).unwrap();
    // One round, stopped at its first iteration; no second round after a stalled one.
    assert_eq!(r.refinements.len(), 1);
    let round = &r.refinements[0];
    assert!(round.timed_out && !round.improved, "{round:?}");
    assert_eq!(round.status, "UserRequestedStop");
    assert_eq!(round.time_limit, 1e-9);
    assert!(round.iterations <= 1);
    // What comes back is the converged first solve (Ipopt's success beats an iterate that
    // stopped), with every iteration counted.
    assert!(r.succeeded() && !r.timed_out);
    assert_eq!(r.transcription.layout.spans, vec![2]);
    assert_eq!(r.x, s.x);
    assert_eq!(r.objective, s.objective);
    assert_eq!(r.iterations, s.iterations + round.iterations);
}

#[test]
fn a_refinement_time_bound_that_is_not_a_positive_number_is_refused() {
    let mut p = pendulum_under_a_beam(Enclosure::Extrema, 2);
    for (t, words) in [
        (f64::NAN, "refinement time bound"),
        (0.0, "must be positive"),
    ] {
        p.options.refine_time = Some(t);
        let e = p.resolve().unwrap_err().to_string();
        assert!(e.contains(words), "{e}");
    }
}

#[test]
fn the_grid_baseline_is_not_refined() {
    // Grid(5) on 4 intervals lets the link inside its clearance between its samples (by
    // 0.9 mm).
    let p = pendulum_under_a_beam(Enclosure::Grid(5), 4);
    assert_eq!(p.options.refine, mcmotion::problem::REFINE_ROUNDS);
    let s = solve(&p, &SolveSettings::default()).unwrap();
    assert!(s.succeeded());
    assert!(
        s.report.clearance[0].distance < 0.0095,
        "{:?}",
        s.report.clearance
    );
    assert!(!s.report.violations.is_empty() && s.refinements.is_empty());
}

/// Deterministic multipliers of every row and bound of `t`, none zero.
fn some_duals(t: &Transcription) -> mcmotion::nlp::Duals {
    let n = t.layout.n;
    let wave = |k: usize, s: f64| {
        (0..k)
            .map(|i| s * (1.0 + (i as f64 * 0.37).sin().abs()))
            .collect()
    };
    mcmotion::nlp::Duals {
        g: wave(t.plan.m, -2.0),
        x_l: wave(n, 0.5),
        x_u: wave(n, 0.25),
    }
}

#[test]
fn multipliers_carry_over_to_the_refined_problem() {
    let p = biped_all_families(2);
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let d = some_duals(&t);
    // Nothing refined: every row and bound finds itself.
    let same = refine::refined_duals(&t, &d, &t, &[]);
    assert_eq!(same, d);

    let q = refined(&p, &t, &t.start.x, &[0]).unwrap();
    let u = Transcription::new(q.resolve().unwrap()).unwrap();
    let e = refine::refined_duals(&t, &d, &u, &[0]);
    assert_eq!((e.g.len(), e.x_l.len()), (u.plan.m, u.layout.n));
    // Phase 1's rows keep their own multipliers; a row of phase 0's intervals shares its
    // parent's with its sibling, so each parent's rows sum to the parent's multiplier.
    let (coarse, fine) = (t.plan.rows(), u.plan.rows());
    let mut sums = std::collections::HashMap::new();
    for (r, l) in fine.iter().zip(&e.g) {
        if let (0, Some(k)) = (r.phase, r.interval) {
            *sums
                .entry((r.family, k / 2, r.item, r.index))
                .or_insert(0.0) += l;
        }
    }
    let mut parents = 0;
    for (r, l) in coarse.iter().zip(&d.g) {
        if let (0, Some(k)) = (r.phase, r.interval) {
            let s = sums[&(r.family, k, r.item, r.index)];
            assert!((s - l).abs() < 1e-12 * l.abs(), "{r:?}: {s} against {l}");
            parents += 1;
        }
    }
    assert!(parents > 100, "{parents}");
    let own = |rows: &[mcmotion::constraints::RowInfo], g: &[f64]| -> Vec<f64> {
        rows.iter()
            .zip(g)
            .filter(|(r, _)| r.phase == 1)
            .map(|(_, l)| *l)
            .collect()
    };
    assert_eq!(own(&coarse, &d.g), own(&fine, &e.g));
    // Durations and the floating component keep their bound multipliers.
    let at = |l: &mcmotion::layout::Layout, v: &[f64]| -> Vec<f64> {
        (l.duration.iter().flatten())
            .chain(l.floating.iter().flatten().flatten())
            .map(|&i| v[i])
            .collect()
    };
    assert_eq!(at(&t.layout, &d.x_l), at(&u.layout, &e.x_l));
    assert_eq!(at(&t.layout, &d.x_u), at(&u.layout, &e.x_u));
    // Multipliers that are not the coarse problem's (here none) give zeros, not a panic.
    let z = refine::refined_duals(&t, &mcmotion::nlp::Duals::default(), &u, &[0]);
    assert_eq!(
        (z.g.len(), z.x_l.len(), z.x_u.len()),
        (u.plan.m, u.layout.n, u.layout.n)
    );
    assert!(z.g.iter().chain(&z.x_l).all(|&v| v == 0.0));
}

#[test]
fn refined_rounds_start_from_the_converged_multipliers() {
    // The three set-ups of the beam pendulum that need refinement, with and without the
    // multipliers carried over (`warm_start_init_point no` starts them afresh).
    let rounds = |cold: bool| -> Vec<usize> {
        let mut its = Vec::new();
        for (order, intervals) in [(3, 2), (4, 2), (3, 3)] {
            let mut p = pendulum_under_a_beam(Enclosure::Extrema, intervals);
            p.options.order = order;
            let mut st = SolveSettings::default();
            if cold {
                st.solver = st.solver.option_str("warm_start_init_point", "no");
            }
            let r = solve(&p, &st).unwrap();
            assert!(
                r.succeeded() && !r.refinements.is_empty(),
                "{order} {intervals}"
            );
            assert!(r.report.violations.is_empty(), "{order} {intervals}");
            its.extend(r.refinements.iter().map(|x| x.iterations));
        }
        its
    };
    let (warm, cold) = (rounds(false), rounds(true));
    eprintln!("refined rounds' iterations: warm {warm:?}, cold {cold:?}");
    let sum = |v: &[usize]| v.iter().sum::<usize>();
    assert!(sum(&warm) < sum(&cold), "{warm:?} against {cold:?}");
}
