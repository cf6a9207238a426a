//! How much a solve's outcome rests on its exact start: each paper example solved from its
//! documented start and from nearby ones (every control point jittered by a deterministic
//! offset in `[-jitter, jitter]`, `Start::jittered`), with every row sent to Ipopt
//! (`working_set: off`) and with the working set (`on`). One row per start: status,
//! iterations, solve time, objective, the verifier's worst family and whether Ipopt
//! converged. First solves only (`refine 0`): the refined solves start from a converged
//! motion, and the question here is whether the first one gets there (a coarse first solve
//! may converge and still leave a truncation violation that refinement then removes).
//!
//! `cargo run --release --example robustness -- --quiet --max-iter 300 --only
//! platform_walk_band` (`--starts N`, default 3: the documented start and N - 1 jittered
//! ones; `--jitter X`, default 0.01; `--working-set` runs only the working-set mode;
//! `--only NAME` (repeatable) and `--ipopt name=value` as for every example). Writes no
//! files.

mod all;

use all::common;

use mcmotion::nlp::Transcription;
use mcmotion::problem::{Problem, WorkingSet};
use mcmotion::solve::{solve, Solution};

/// One start of `p`: seed 0 is the documented start, others its jittered neighbours.
fn started(p: &Problem, seed: u64, jitter: f64) -> Problem {
    let mut p = common::with_chosen_intervals(p);
    p.options.refine = 0;
    if seed > 0 {
        let t = match p.resolve().and_then(Transcription::new) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("{}: {e}", p.name);
                std::process::exit(2);
            }
        };
        p.warm_start(t.start.jittered(&t.layout, seed, jitter));
    }
    p
}

/// Prints the row of one solve; whether Ipopt converged.
fn row(name: &str, mode: &str, seed: u64, sol: &Solution) -> bool {
    let worst = sol
        .report
        .families
        .iter()
        .max_by(|a, b| a.worst.total_cmp(&b.worst));
    println!(
        "| {name} | {mode} | {} | {:?} | {} | {:.1} | {:.6} | {} | {} |",
        if seed == 0 {
            "documented".to_string()
        } else {
            format!("jittered {seed}")
        },
        sol.status,
        sol.iterations,
        sol.timing.total,
        sol.objective,
        worst.map_or("-".into(), |f| format!("{} {:.1e}", f.family, f.worst)),
        if sol.succeeded() { "yes" } else { "**no**" },
    );
    sol.succeeded()
}

fn main() {
    let mut flags = common::flags(&[("--starts", true), ("--jitter", true)]);
    flags.quiet = true;
    let starts: u64 = flags
        .value("--starts")
        .unwrap_or_else(|e| e.exit())
        .unwrap_or(3);
    let jitter: f64 = flags
        .value("--jitter")
        .unwrap_or_else(|e| e.exit())
        .unwrap_or(0.01);
    let modes: &[(&str, WorkingSet)] = if flags.working_set {
        &[("on", WorkingSet::On)]
    } else {
        &[("off", WorkingSet::Off), ("on", WorkingSet::On)]
    };
    println!("| example | working set | start | status | iterations | solve (s) | objective | worst verified family | converged |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut summary = Vec::new();
    for (name, p) in all::wanted(&flags) {
        let (p, name) = common::apply(p, name, &flags);
        for &(mode, ws) in modes {
            let mut p = p.clone();
            p.options.working_set = ws;
            let mut converged = 0;
            for seed in 0..starts {
                match solve(&started(&p, seed, jitter), &flags.settings()) {
                    Ok(s) => converged += usize::from(row(&name, mode, seed, &s)),
                    Err(e) => {
                        eprintln!("{name} ({mode}, start {seed}): {e}");
                        std::process::exit(2);
                    }
                }
            }
            summary.push(format!(
                "{name}, working set {mode}: {converged} of {starts} starts converge"
            ));
        }
    }
    for s in summary {
        println!("{s}");
    }
}
