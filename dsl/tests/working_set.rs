//! The working-set solve (`Options::working_set`): Ipopt sees a subset of the rows, every
//! left-out row is checked exactly at the returned point, and the result satisfies every row
//! of the full problem, like the plain solve.

use crate::common;

use mcmotion::constraints::Family;
use mcmotion::enclosure::Enclosure;
use mcmotion::nlp::Transcription;
use mcmotion::problem::{Problem, WorkingSet, WORKING_SET_ROUNDS};
use mcmotion::solve::working_set::{
    can_leave_out, relative_slack, Fallback, WorkingSetReport, MIN_ROUND_ITERATIONS, STALLED_ROUNDS,
};
use mcmotion::solve::{solve, Solution, SolveSettings};

fn on(mut p: Problem) -> Problem {
    p.options.working_set = WorkingSet::On;
    p
}

fn exchange(sol: &Solution) -> &WorkingSetReport {
    sol.report
        .working_set
        .as_ref()
        .expect("a working-set solve reports its working set")
}

/// Every row of the full problem at the returned point, recomputed independently of the
/// solve: the worst excess over the bounds (<= 0 holds).
fn full_worst(sol: &Solution) -> f64 {
    let t = &sol.transcription;
    let g = t.evaluate(&sol.x, false).unwrap().g;
    t.plan
        .rows()
        .iter()
        .zip(&g)
        .map(|(r, &v)| (v - r.upper).max(r.lower - v))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The report's counts against the full rows: the set and its complement cover the rows,
/// the tightest outside row is the recomputed one, the rounds are bounded.
fn check_report(sol: &Solution) {
    let ws = exchange(sol);
    let t = &sol.transcription;
    assert_eq!(ws.full_rows, t.plan.m);
    assert_eq!(ws.full_jacobian_nonzeros, t.plan.nnz);
    assert_eq!(ws.working_rows + ws.checked_outside, t.plan.m);
    assert!(!ws.rounds.is_empty() && ws.rounds.len() <= WORKING_SET_ROUNDS + 1);
    assert_eq!(
        ws.rounds.iter().map(|r| r.iterations).sum::<usize>(),
        sol.iterations
    );
    assert_eq!(ws.rounds.last().unwrap().rows, ws.working_rows);
    for pair in ws.rounds.windows(2) {
        assert_eq!(pair[0].rows + pair[0].added, pair[1].rows);
    }
    // The rows that joined, by family, add up to the round's count; the violated ones among
    // them are the round's violated rows (all of them join).
    for r in &ws.rounds {
        assert_eq!(r.joined.iter().map(|j| j.rows).sum::<usize>(), r.added);
        assert!(r.joined.iter().all(|j| j.rows > 0 && j.violated <= j.rows));
        if r.added > 0 {
            assert_eq!(
                r.joined.iter().map(|j| j.violated).sum::<usize>(),
                r.violated
            );
        }
    }
    // The rows that may be left out, at the returned point: the tightest of those outside
    // the set is at least as tight as the report says, and none is looser than all of them.
    let g = t.evaluate(&sol.x, false).unwrap().g;
    let rows = t.plan.rows();
    let outside_min = rows
        .iter()
        .zip(&g)
        .filter(|(r, _)| can_leave_out(r, t.resolved.options.contact_rows))
        .map(|(r, &v)| relative_slack(r, v))
        .fold(f64::INFINITY, f64::min);
    if let Some(tight) = &ws.tightest_outside {
        assert!(tight.relative_slack >= outside_min - 1e-12);
    }
}

#[test]
fn the_arm_with_a_working_set_holds_every_row_and_matches_the_plain_solve() {
    let settings = SolveSettings::default();
    let mut every_row = common::arm(Enclosure::Bernstein);
    every_row.options.working_set = WorkingSet::Off;
    let plain = solve(&every_row, &settings).unwrap();
    let ws = solve(&on(common::arm(Enclosure::Bernstein)), &settings).unwrap();
    assert!(ws.succeeded(), "{:?} {:?}", ws.status, ws.worst_rows);
    assert!(plain.report.working_set.is_none());
    check_report(&ws);
    let rep = exchange(&ws);
    eprintln!("arm: {rep:#?}");
    assert_eq!(rep.violated_outside, 0);
    assert!(ws.worst_rows.is_empty(), "{:?}", ws.worst_rows);
    assert!(full_worst(&ws) <= 1e-6, "{}", full_worst(&ws));
    // Verified torques within their limits, and active as in the plain solve.
    let torque = |s: &Solution| s.report.family(Family::Torque).unwrap().worst;
    assert!(torque(&ws) <= 0.0 && torque(&ws) > -0.05, "{}", torque(&ws));
    assert!(
        (ws.objective - plain.objective).abs() <= 1e-3 * plain.objective.abs(),
        "objective {} vs {}",
        ws.objective,
        plain.objective
    );
}

#[test]
fn the_biped_with_a_working_set_holds_every_row() {
    let p = on(common::biped_weight_shift(4));
    let sol = solve(&p, &SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}: {:?}", sol.status, sol.worst_rows);
    check_report(&sol);
    let rep = exchange(&sol);
    eprintln!("biped: {rep:#?}");
    assert_eq!(rep.violated_outside, 0);
    assert!(rep.working_rows < rep.full_rows);
    assert!(full_worst(&sol) <= 1e-6, "{}", full_worst(&sol));
    for f in [Family::FrictionCone, Family::Torque] {
        let r = sol.report.family(f).unwrap();
        assert!(r.worst <= 0.0, "{}: {:?}", f.name(), r);
    }
    assert!(sol.report.max_drift_mm() < 1.0);
}

/// The constructed case of the exchange: the arm starts at rest, where every torque row is
/// far below its limit and left out, and the time cost drives the torques to their limits,
/// so the first solve violates left-out torque rows; they join and the second solve holds
/// them (the rounds before the last violated something, the last nothing).
#[test]
fn left_out_torque_rows_violated_by_the_first_solve_are_added_back() {
    let p = on(common::arm(Enclosure::Bernstein));
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let rows = t.plan.rows();
    let torque_rows = rows.iter().filter(|r| r.family == Family::Torque).count();
    let sol = solve(&p, &SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}", sol.status);
    let rep = exchange(&sol);
    let first = &rep.rounds[0];
    // At rest every torque row is out: the first set is the limit rows alone.
    assert_eq!(first.rows, t.plan.m - torque_rows, "{rep:#?}");
    assert!(rep.rounds.len() >= 2, "{rep:#?}");
    assert!(
        first.violated > 0 && first.added >= first.violated,
        "{rep:#?}"
    );
    // Every row that joined is a torque row, and the report says so.
    assert_eq!(first.joined.len(), 1, "{rep:#?}");
    assert_eq!(first.joined[0].family, Family::Torque.name());
    assert_eq!(
        (first.joined[0].rows, first.joined[0].violated),
        (first.added, first.violated)
    );
    // The first round did not run to its end: it stopped once its own rows held and
    // left-out ones were violated, and the next resumed from there.
    assert!(
        first.stopped_early && first.iterations >= MIN_ROUND_ITERATIONS,
        "{rep:#?}"
    );
    let (last, before) = rep.rounds.split_last().unwrap();
    assert!(before.iter().all(|r| r.violated > 0 && r.added > 0));
    assert_eq!(last.violated, 0);
    assert_eq!(rep.violated_outside, 0);
    assert_eq!(rep.fallback, Fallback::None);
    // Some torque row binds at the end, and it is in the working set.
    let g = t.evaluate(&sol.x, false).unwrap().g;
    let binding = rows
        .iter()
        .zip(&g)
        .filter(|(r, &v)| r.family == Family::Torque && r.upper - v < 1e-3 * r.upper)
        .count();
    assert!(binding > 0);
    assert!(rep.working_rows > first.rows);
    // The solution table reports the check.
    let table = sol.to_string();
    assert!(
        table.contains("working set:") && table.contains("0 violated"),
        "{table}"
    );
    let joined = format!(
        "{} it, then +torque limits {} ({} violated)",
        first.iterations, first.added, first.violated
    );
    assert!(table.contains(&joined), "{table}");
}

/// With one exchange round the constructed case cannot settle in it (the first set leaves
/// every torque row out, and the round may not stop early, being the last), so the fallback
/// round sends every row: nothing is left outside and the result holds every row.
#[test]
fn rounds_that_do_not_settle_end_with_a_round_of_every_row() {
    let mut p = on(common::arm(Enclosure::Bernstein));
    p.options.working_set_rounds = 1;
    let sol = solve(&p, &SolveSettings::default()).unwrap();
    assert!(sol.succeeded(), "{:?}", sol.status);
    check_report(&sol);
    let rep = exchange(&sol);
    assert_eq!(rep.fallback, Fallback::Warm, "{rep:#?}");
    assert_eq!(rep.rounds.len(), 2, "{rep:#?}");
    let (first, last) = (&rep.rounds[0], &rep.rounds[1]);
    assert!(!first.stopped_early && first.violated > 0, "{rep:#?}");
    assert_eq!(first.added, rep.full_rows - first.rows);
    assert_eq!(last.rows, rep.full_rows);
    assert_eq!((rep.checked_outside, rep.violated_outside), (0, 0));
    assert!(rep.tightest_outside.is_none());
    assert!(full_worst(&sol) <= 1e-6, "{}", full_worst(&sol));
    // No round is not a working set.
    p.options.working_set_rounds = 0;
    let e = p.resolve().unwrap_err().to_string();
    assert!(e.contains("at least 1 exchange round"), "{e}");
}

/// Rounds that stall give the exchange up (`Options::working_set_patience`,
/// `STALLED_ROUNDS`): with a patience of one iteration the constructed case's first two rounds
/// are cut as soon as left-out torque rows are violated, before they could settle, and the
/// last round is the plain solve from the start: the same iterations, point and objective,
/// bit for bit, as the working set off.
#[test]
fn rounds_that_stall_give_way_to_the_plain_solve_from_the_start() {
    let mut p = on(common::arm(Enclosure::Bernstein));
    p.options.refine = 0;
    p.options.working_set_patience = 1;
    let settings = SolveSettings::default();
    let sol = solve(&p, &settings).unwrap();
    let mut off = p.clone();
    off.options.working_set = WorkingSet::Off;
    let plain = solve(&off, &settings).unwrap();
    assert!(plain.succeeded(), "{:?}", plain.status);
    check_report(&sol);
    let rep = exchange(&sol);
    assert_eq!(rep.fallback, Fallback::Cold, "{rep:#?}");
    assert_eq!(rep.rounds.len(), STALLED_ROUNDS + 1, "{rep:#?}");
    let (last, cut) = rep.rounds.split_last().unwrap();
    assert!(
        cut.iter()
            .all(|r| r.stopped_early && r.iterations < MIN_ROUND_ITERATIONS && r.violated > 0),
        "{rep:#?}"
    );
    assert_eq!(last.rows, rep.full_rows);
    assert_eq!((rep.checked_outside, rep.violated_outside), (0, 0));
    assert_eq!(last.iterations, plain.iterations);
    let exchange_iterations: usize = cut.iter().map(|r| r.iterations).sum();
    assert_eq!(sol.iterations, exchange_iterations + plain.iterations);
    assert_eq!(sol.status, plain.status);
    assert_eq!(sol.objective.to_bits(), plain.objective.to_bits());
    assert_eq!(sol.x, plain.x);
    let table = sol.to_string();
    assert!(table.contains("the exchange gave up"), "{table}");
    // No patience is no exchange.
    p.options.working_set_patience = 0;
    let e = p.resolve().unwrap_err().to_string();
    assert!(e.contains("patience must be at least 1"), "{e}");
}

/// A refined solve of a working-set problem sends every row (`mcmotion::solve::working_set`): the
/// beam pendulum's coarse solve leaves rows out and passes Ipopt but not the verifier; each
/// refined solve is one round of every row, and the last holds.
#[test]
fn a_refined_working_set_solve_sends_every_row() {
    let mut p = on(common::pendulum_under_a_beam(Enclosure::Extrema, 2));
    p.options.order = 3;
    p.options.refine = 0;
    let s = solve(&p, &SolveSettings::default()).unwrap();
    assert!(s.succeeded(), "{:?}", s.status);
    check_report(&s);
    let coarse = exchange(&s);
    assert!(coarse.working_rows < coarse.full_rows, "{coarse:#?}");
    assert!(!s.report.violations.is_empty());

    p.options.refine = 2;
    let r = solve(&p, &SolveSettings::default()).unwrap();
    assert!(r.succeeded() && !r.refinements.is_empty(), "{:?}", r.status);
    assert!(r.report.violations.is_empty(), "{:?}", r.report.violations);
    let fine = exchange(&r);
    assert_eq!(fine.rounds.len(), 1, "{fine:#?}");
    assert_eq!(fine.working_rows, fine.full_rows);
    assert_eq!(fine.rounds[0].rows, r.transcription.plan.m);
    assert_eq!((fine.checked_outside, fine.violated_outside), (0, 0));
    assert!(fine.fallback == Fallback::None && fine.tightest_outside.is_none());
    assert!(full_worst(&r) <= 1e-6, "{}", full_worst(&r));
    // The coarse solve's exchange stays in the report and the table, as it was (but for
    // its wall times).
    let kept = r.report.first_working_set.as_ref().expect("first exchange");
    let counts = |w: &WorkingSetReport| {
        let rounds: Vec<_> = w
            .rounds
            .iter()
            .map(|r| (r.rows, r.iterations, r.added))
            .collect();
        (w.working_rows, w.full_rows, w.violated_outside, rounds)
    };
    assert_eq!(counts(kept), counts(coarse));
    assert!(s.report.first_working_set.is_none());
    let table = r.to_string();
    let first = format!(
        "first solve's working set: {} of {} rows sent",
        coarse.working_rows, coarse.full_rows
    );
    assert!(table.contains(&first), "{table}");
}
