//! Every paper example solved twice in one run, every row to Ipopt (`working_set: off`) and
//! the working-set solve (`working_set: on`), side by side: rows and Jacobian non-zeros sent
//! to Ipopt (the final working set), iterations, Ipopt's own time per iteration (KKT
//! factorisations and solves, line search) and the Hessian's, exchange rounds, total solve
//! time, status, objective and the verifier's worst violation per family.
//!
//! `cargo run --release --example working_set -- --quiet` (full solves, at most 500
//! iterations; `--only NAME` (repeatable) picks examples, `--max-iter N` and
//! `--ipopt name=value` as for every example). Writes no files.

mod common;

use mcmotion::problem::WorkingSet;
use mcmotion::solve::{solve, Solution};

fn row(name: &str, mode: &str, sol: &Solution) {
    let t = &sol.transcription;
    let tm = &sol.timing;
    let (rows, nnz, rounds) = match &sol.report.working_set {
        Some(ws) => (
            ws.working_rows,
            ws.rounds.last().map_or(0, |r| r.jacobian_nonzeros),
            ws.rounds.len(),
        ),
        None => (t.plan.m, t.plan.nnz, 1),
    };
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
        "| {name} | {mode} | {rows} | {nnz} | {} | {:.3} | {:.3} | {rounds} | {:.1} | {:?} | {:.6} | {} | {outside} |",
        sol.iterations,
        tm.ipopt / it,
        tm.callbacks.hessian / it,
        tm.total,
        sol.status,
        sol.objective,
        families.join(", "),
    );
}

fn main() {
    let mut args = common::args();
    args.quiet = true;
    println!(
        "| example | working set | rows to Ipopt | Jacobian non-zeros to Ipopt | iterations | Ipopt per iteration (s) | Hessian per iteration (s) | rounds | solve (s) | status | objective | verified worst per family | rows outside the set |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for (name, p) in common::paper_examples(&args) {
        let (p, name) = common::mode(p, name, &args);
        for (mode, ws) in [("off", WorkingSet::Off), ("on", WorkingSet::On)] {
            let mut p = p.clone();
            p.options.working_set = ws;
            match solve(&p, &common::settings(&args)) {
                Ok(s) => row(&name, mode, &s),
                Err(e) => {
                    eprintln!("{name} ({mode}): {e}");
                    std::process::exit(2);
                }
            }
        }
    }
}
