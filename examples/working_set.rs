//! Every paper example solved twice in one run, every row to Ipopt (`working_set: off`) and
//! the working-set solve (`working_set: on`), side by side: rows and Jacobian non-zeros sent
//! to Ipopt (the first solve's final working set: refined solves send every row),
//! iterations (the first solve's, then each refined solve's), Ipopt's own time per iteration
//! (KKT factorisations and solves, line search) and the Hessian's, exchange rounds of the
//! first solve, total solve time, status, objective and the verifier's worst violation per
//! family.
//!
//! `cargo run --release --example working_set -- --quiet` (full solves, at most 500
//! iterations; `--only NAME` (repeatable) picks examples, `--max-iter N` and
//! `--ipopt name=value` as for every example). Writes no files.

mod all;

use all::common;

use mcmotion::problem::WorkingSet;
use mcmotion::solve::{solve, Solution};

fn row(name: &str, mode: &str, sol: &Solution) {
    let t = &sol.transcription;
    let tm = &sol.timing;
    // After refinement, the first solve's exchange (the refined solves send every row).
    let first = sol.report.first_working_set.as_ref();
    let (rows, nnz, rounds) = match first.or(sol.report.working_set.as_ref()) {
        Some(ws) => (
            format!("{} of {}", ws.working_rows, ws.full_rows),
            ws.rounds.last().map_or(0, |r| r.jacobian_nonzeros),
            match ws.fallback.describe() {
                Some(d) => format!("{} ({d})", ws.rounds.len()),
                None => ws.rounds.len().to_string(),
            },
        ),
        None => (t.plan.m.to_string(), t.plan.nnz, "1".to_string()),
    };
    // Iterations of the first solve, then of each refined one.
    let refined: usize = sol.refinements.iter().map(|r| r.iterations).sum();
    let mut iterations = (sol.iterations - refined).to_string();
    for r in &sol.refinements {
        iterations += &format!(" + {}", r.iterations);
    }
    let it = sol.iterations.max(1) as f64;
    let families: Vec<String> = sol
        .report
        .families
        .iter()
        .map(|f| format!("{} {:.1e}", f.family, f.worst))
        .collect();
    let outside = sol
        .report
        .working_set
        .as_ref()
        .map(|ws| {
            format!(
                "{} checked, {} violated, tightest {}",
                ws.checked_outside,
                ws.violated_outside,
                ws.tightest_outside
                    .as_ref()
                    .map_or("-".into(), |r| format!("{:.2}", r.relative_slack))
            )
        })
        .unwrap_or_else(|| "-".into());
    println!(
        "| {name} | {mode} | {rows} | {nnz} | {iterations} | {:.3} | {:.3} | {rounds} | {:.1} | {:?} | {:.6} | {} | {outside} |",
        tm.ipopt / it,
        tm.callbacks.hessian / it,
        tm.total,
        sol.status,
        sol.objective,
        families.join(", "),
    );
}

fn main() {
    let mut flags = common::flags(&[]);
    flags.quiet = true;
    println!(
        "| example | working set | rows to Ipopt (on: the first solve's) | Jacobian non-zeros to Ipopt (on: the first solve's) | iterations (first + refined) | Ipopt per iteration (s) | Hessian per iteration (s) | rounds | solve (s) | status | objective | verified worst per family | rows outside the set |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for (name, p) in all::wanted(&flags) {
        let (p, name) = common::apply(p, name, &flags);
        for (mode, ws) in [("off", WorkingSet::Off), ("on", WorkingSet::On)] {
            let mut p = p.clone();
            p.options.working_set = ws;
            match solve(&p, &flags.settings()) {
                Ok(s) => row(&name, mode, &s),
                Err(e) => {
                    eprintln!("{name} ({mode}): {e}");
                    std::process::exit(2);
                }
            }
        }
    }
}
