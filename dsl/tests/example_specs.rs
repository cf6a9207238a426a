//! Every example spec builds, resolves, has a stable summary, and a short bounded solve lowers
//! the infeasibility and writes valid results (the full solves are the examples themselves:
//! `cargo run --release --example NAME`).

use crate::examples;

use mcmotion::nlp::MotionNlp;
use mcmotion::output::write_results;
use mcmotion::problem::Problem;
use mcmotion::solve::{default_solver, solve_transcription, SolveSettings};
use mcmotion::solver::Nlp;

/// Worst violation of the rows and variable bounds of `nlp` at `x`.
fn infeasibility(nlp: &mut MotionNlp, x: &[f64]) -> f64 {
    let (n, m) = (nlp.n(), nlp.m());
    let (mut xl, mut xu, mut gl, mut gu) = (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
    nlp.bounds(&mut xl, &mut xu, &mut gl, &mut gu);
    let mut g = vec![0.0; m];
    nlp.constraints(x, true, &mut g).unwrap();
    g.iter()
        .zip(gl.iter().zip(&gu))
        .chain(x.iter().zip(xl.iter().zip(&xu)))
        .map(|(v, (l, u))| (v - u).max(l - v).max(0.0))
        .fold(0.0, f64::max)
}

/// Snapshot of the summary, then one Ipopt iteration: the iterate is not dominated by
/// the start (Ipopt's filter accepts only points that lower the objective or the
/// infeasibility; early iterations of some specs trade feasibility for a much lower
/// objective), the results are written and read back with `floating` floating components
/// and the name.
fn check_spec(p: Problem, name: &str, floating: usize) {
    check_spec_over(p, name, floating, 1);
}

/// [`check_spec`] over `iterations` Ipopt iterations (the filter measures scaled rows and the
/// barrier objective, so a first step can leave the worst unscaled row and the objective a
/// hair higher: `romeo_step`'s moves them by 4e-3 and 5e-3 before its second step lowers
/// both).
fn check_spec_over(mut p: Problem, name: &str, floating: usize, iterations: usize) {
    insta::assert_snapshot!(
        format!("{name}_summary"),
        mcmotion::summary::problem_summary(&p).unwrap()
    );
    // The verifier's report is not what this checks: a few samples keep it short.
    p.options.verifier_samples = 10;
    let t = mcmotion::nlp::Transcription::of(&p).unwrap();
    let mut nlp = MotionNlp::new(t.clone());
    let inf0 = infeasibility(&mut nlp, &t.start.x);
    let obj0 = nlp.objective(&t.start.x, true).unwrap();
    let settings = SolveSettings {
        solver: default_solver().max_iter(iterations as i32),
        progress: false,
    };
    let sol = solve_transcription(t, &settings).unwrap();
    let inf1 = infeasibility(&mut nlp, &sol.x);
    let obj1 = nlp.objective(&sol.x, true).unwrap();
    assert_eq!(sol.iterations, iterations);
    assert!(
        inf1 < inf0 || obj1 < obj0,
        "{name}: infeasibility {inf0} -> {inf1}, objective {obj0} -> {obj1}"
    );
    eprintln!("{name}: infeasibility {inf0:.3e} -> {inf1:.3e}, objective {obj0:.4} -> {obj1:.4}");
    let tm = sol.timing;
    assert!(tm.callbacks.derivative_evaluations >= 1 && tm.callbacks.intervals > 0.0);
    assert!((tm.callbacks.total() + tm.ipopt - tm.total).abs() < 1e-9 * tm.total.max(1.0));
    let dir = std::env::temp_dir().join(format!("mcmotion-{name}-{}", std::process::id()));
    let rec = write_results(&dir, &sol, 0.05).unwrap();
    assert!(rec.samples.len() > 10);
    assert_eq!(rec.floating.len(), floating);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("motion.json")).unwrap()).unwrap();
    assert_eq!(json["name"], name);
    assert_eq!(
        json["timing"]["callbacks"]["derivative_evaluations"],
        tm.callbacks.derivative_evaluations
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn table_lean_spec_builds_and_starts_to_converge() {
    check_spec(examples::table_lean(), "table_lean", 3);
}

#[test]
fn platform_walk_specs_build_and_start_to_converge() {
    let band = examples::platform_walk(Some((560.0, 580.0)));
    let free = examples::platform_walk(None);
    // The band is the only difference: 5 Bernstein rows per side and interval.
    let (rb, rf) = (band.resolve().unwrap(), free.resolve().unwrap());
    let intervals: usize = rf.phases.iter().map(|p| p.count()).sum();
    assert_eq!(rb.bounds.len(), rf.bounds.len() + 1);
    let rows = |r| mcmotion::nlp::Transcription::new(r).unwrap().plan.m;
    assert_eq!(rows(rb), rows(rf) + 2 * 5 * intervals);
    check_spec(band, "platform_walk", 0);
}

#[test]
fn kick_specs_build_and_start_to_converge() {
    check_spec(examples::kick(false), "kick", 0);
    check_spec(examples::kick(true), "kick_hand", 2);
}

#[test]
fn romeo_step_spec_builds_and_starts_to_converge() {
    check_spec_over(examples::romeo_step(), "romeo_step", 0, 2);
}

#[test]
fn talos_reach_spec_builds_and_starts_to_converge() {
    check_spec(examples::talos_reach(), "talos_reach", 0);
}

#[test]
fn sit_spec_builds_and_starts_to_converge() {
    check_spec(examples::sit(), "sit", 5);
}

#[test]
fn talos_jump_spec_builds_and_starts_to_converge() {
    let p = examples::talos_jump();
    // A flight phase between two stances: its six zero-wrench bounds are the spec's only ones.
    let r = p.resolve().unwrap();
    assert_eq!(r.bounds.len(), 6);
    assert!(r.bounds.iter().all(|b| b.phases == [2] && b.upper == 10.0));
    check_spec(p, "talos_jump", 0);
}

/// One iteration of each spec with the working set: Ipopt sees at least three times
/// fewer rows and Jacobian non-zeros than the full problem has, the report covers every row,
/// and its count of violated rows outside the set is the recomputed one at the returned
/// point (the full solves, which end with none, are `examples/working_set.rs`). The band and
/// the legs-only walk are left out: the same rows as `platform_walk` plus enclosure rows, and
/// the same spec as `talos_walk` on a smaller model.
#[test]
fn every_spec_starts_a_working_set_solve_on_a_third_of_the_rows() {
    use mcmotion::solve::working_set::{can_leave_out, relative_slack};
    let twins = ["platform_walk_band", "talos_walk_legs"];
    for (name, mut p) in examples::paper_examples() {
        if twins.contains(&name) {
            continue;
        }
        p.options.working_set = mcmotion::problem::WorkingSet::On;
        // The verifier's report is not what this checks: a few samples keep it short.
        p.options.verifier_samples = 10;
        let settings = SolveSettings {
            solver: default_solver().max_iter(1),
            progress: false,
        };
        let sol = mcmotion::solve::solve(&p, &settings).unwrap();
        let t = &sol.transcription;
        let ws = sol.report.working_set.as_ref().unwrap();
        let first = &ws.rounds[0];
        eprintln!(
            "{name}: {} of {} rows, {} of {} non-zeros to Ipopt, {} rounds",
            first.rows,
            t.plan.m,
            first.jacobian_nonzeros,
            t.plan.nnz,
            ws.rounds.len()
        );
        assert_eq!(sol.iterations, 1, "{name}");
        assert_eq!(ws.working_rows + ws.checked_outside, t.plan.m, "{name}");
        assert!(3 * first.rows <= t.plan.m, "{name}: {} rows", first.rows);
        assert!(3 * first.jacobian_nonzeros <= t.plan.nnz, "{name}");
        // Rows outside the set are enclosure rows only, and the report's count of violated
        // ones is the count at the returned point.
        let g = t.evaluate(&sol.x, false).unwrap().g;
        let rows = t.plan.rows();
        let leavable: Vec<usize> = (0..t.plan.m)
            .filter(|&r| can_leave_out(&rows[r], t.resolved.options.contact_rows))
            .collect();
        assert!(ws.checked_outside <= leavable.len(), "{name}");
        let violated_leavable = leavable
            .iter()
            .filter(|&&r| relative_slack(&rows[r], g[r]) < 0.0)
            .count();
        assert!(ws.violated_outside <= violated_leavable, "{name}");
        if let Some(tight) = &ws.tightest_outside {
            assert_eq!(
                tight.relative_slack < 0.0,
                ws.violated_outside > 0,
                "{name}"
            );
        }
    }
}
