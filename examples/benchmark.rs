//! The benchmark: every example on the defaults, alone, one after the other (automatic
//! interval counts, exact Hessian, the condensed KKT solver, refinement where the verifier
//! asks for it), and the table the README shows: what Ipopt saw, how the solve went, where
//! the time went, and what the verifier found. With `--starts N`, each example again from N
//! jittered starts (`Start::jittered`, jitter `--jitter X`, default 0.01; the default path
//! from there, refinement included), with whether each was verified and how far its
//! objective is from the default start's, and how many of the verified ones end within
//! [`WITHIN_BEST`] of the best verified objective (the default start's included). A second
//! table gives the proof over every t: each family's verdict, its sampled worst and proved
//! bound (relative to its limit), and the seconds of the samples and of the proof, and at
//! the changes of stance the largest jump of a contact point's force and the fastest
//! touch-down (`check::transition`). A third compares the Taylor rows' margins with the
//! proved tails of their series (`check::tail`). Rows are printed as they come and the
//! tables are rewritten after every example.
//!
//! `cargo run --release --example benchmark` (`-- --only NAME` for some, `--max-iter N`,
//! `--starts 5`). Writes `out/benchmark.md`; solves the examples, so run it alone.

mod all;

use all::common;

use mcmotion::solve::{solve, Solution};

/// The table's header.
const HEADER: &str = "| example | intervals (chosen) | rows / Jacobian nnz | rounds | iterations | factorisations per iteration | jets / Hessian / Ipopt (KKT) s | total (s) | from the spec (s) | objective | verified worst per family | drift (mm) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";

/// One row of the main table; `wall` is the whole call from the spec to the verified result
/// (intervals chosen, keyframes, start, every round, the verifier), where `total` is Ipopt's
/// rounds alone.
fn row(name: &str, sol: &Solution, wall: f64) -> String {
    let t = &sol.transcription;
    let tm = &sol.timing;
    let families: Vec<String> = sol
        .report
        .families
        .iter()
        .map(|f| format!("{} {:.1e}", short(&f.family), f.worst))
        .collect();
    let verdict = if sol.report.holds() {
        "holds"
    } else {
        "**violated**"
    };
    let iterations = std::iter::once(sol.iterations - refined_iterations(sol))
        .chain(sol.refinements.iter().map(|r| r.iterations))
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(" + ");
    format!(
        "| {name} | {:?} | {} / {} | {} | {iterations} ({:?}) | {:.2} | {:.1} / {:.1} / {:.1} ({:.1}) | {:.1} | {wall:.1} | {:.6} | {verdict}: {} | {:.2} |\n",
        t.layout.spans,
        t.plan.m,
        t.plan.nnz,
        sol.refinements.len(),
        sol.status,
        tm.kkt.factorisations as f64 / sol.iterations.max(1) as f64,
        tm.callbacks.intervals + tm.callbacks.assembly,
        tm.callbacks.hessian,
        tm.ipopt,
        tm.kkt.factor_time + tm.kkt.solve_time,
        sol.solve_time,
        sol.objective,
        families.join(", "),
        sol.report.max_drift_mm(),
    )
}

/// The proof table's header.
const PROOF_HEADER: &str = "\n| example | samples / proof (s) | largest force jump (N) / touch-down speed (mm/s) at a change of stance | per family: verdict (sampled worst / proved bound) |\n| --- | --- | --- | --- |\n";

/// One row of the proof table.
fn proof_row(name: &str, sol: &Solution) -> String {
    let r = &sol.report;
    let families: Vec<String> = (r.families.iter())
        .map(|f| {
            let bound = f
                .proved
                .as_ref()
                .map_or("-".into(), |p| format!("{:.1e}", p.bound));
            format!(
                "{} {} ({:.1e} / {bound})",
                short(&f.family),
                f.verdict.label(),
                f.worst
            )
        })
        .collect();
    let jump = (r.transitions.iter())
        .map(|t| t.force_jump)
        .reduce(f64::max)
        .map_or("-".into(), |v| format!("{v:.1e}"));
    let landing = (r.transitions.iter())
        .filter_map(|t| t.touchdown_speed)
        .reduce(f64::max)
        .map_or("-".into(), |v| format!("{:.2}", 1e3 * v));
    format!(
        "| {name} | {:.2} / {:.2} | {jump} / {landing} | {} |\n",
        r.sampled_seconds,
        r.proof_seconds,
        families.join(", ")
    )
}

/// The margin table's header.
const TAIL_HEADER: &str = "\n| example | per family: functions, tail above the margin, of them where the rows' room is smaller, largest tail / margin (where) |\n| --- | --- |\n";

/// One row of the margin table: the Taylor rows' margins against the proved tails.
fn tail_row(name: &str, sol: &Solution) -> String {
    let tails = mcmotion::check::margin_against_tail(&sol.transcription, &sol.x, &sol.trajectory);
    let families: Vec<String> = (tails.iter())
        .map(|f| {
            let at =
                f.at.as_ref()
                    .map_or(String::new(), |(p, k)| format!(" ({p} {k})"));
            format!(
                "{} {}, {}, {}, {:.2}{at}",
                short(&f.family),
                f.functions,
                f.above,
                f.could_hide,
                f.worst_ratio
            )
        })
        .collect();
    format!("| {name} | {} |\n", families.join("; "))
}

/// A family's name in a table cell: `torque limits` -> `torque`.
fn short(family: &str) -> &str {
    match family {
        "joint position limits" => "position",
        "joint velocity limits" => "velocity",
        "torque limits" => "torque",
        "friction cones" => "friction",
        "discrete constraints" => "discrete",
        "custom constraints" => "custom",
        other => other,
    }
}

fn refined_iterations(sol: &Solution) -> usize {
    sol.refinements.iter().map(|r| r.iterations).sum()
}

fn main() {
    let mut flags = common::flags(&[("--starts", true), ("--jitter", true)]);
    flags.quiet = true;
    let starts: Option<u64> = flags.value("--starts").unwrap_or_else(|e| e.exit());
    let jitter: f64 = flags
        .value("--jitter")
        .unwrap_or_else(|e| e.exit())
        .unwrap_or(0.01);
    let settings = flags.settings();
    let mut table = String::from(HEADER);
    let mut proof = String::new();
    let mut tails = String::new();
    let mut robust = String::new();
    print!("{HEADER}");
    let path = common::root().join("out/benchmark.md");
    let _ = std::fs::create_dir_all(common::root().join("out"));
    // Written after every example, so that a stopped run keeps the rows it has.
    let write = |table: &str, proof: &str, tails: &str, robust: &str| {
        let mut text = format!("{table}{PROOF_HEADER}{proof}{TAIL_HEADER}{tails}");
        if !robust.is_empty() {
            text.push_str(&format!("{ROBUST_HEADER}{robust}"));
        }
        mcmotion::report::atomic::write_atomic(&path, text.as_bytes())
    };
    for (name, p) in all::wanted(&flags) {
        // The flags that change the problem (`--keep-start`, `--refine N`, ...), not its name.
        let (p, _) = common::apply(p, name, &flags);
        let clock = std::time::Instant::now();
        let sol = match solve(&p, &settings) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(2);
            }
        };
        let r = row(name, &sol, clock.elapsed().as_secs_f64());
        print!("{r}");
        table.push_str(&r);
        let pr = proof_row(name, &sol);
        print!("{PROOF_HEADER}{pr}");
        proof.push_str(&pr);
        let tr = tail_row(name, &sol);
        print!("{TAIL_HEADER}{tr}");
        tails.push_str(&tr);
        if let Some(n) = starts {
            print!("{ROBUST_HEADER}");
            robust.push_str(&jittered(name, &p, &sol, n, jitter, &settings));
        }
        if let Err(e) = write(&table, &proof, &tails, &robust) {
            eprintln!("benchmark: {e}");
        }
    }
    println!("\nwritten to {}", path.display());
}

/// The robustness table's header.
const ROBUST_HEADER: &str = "\n| example | start | status | iterations | total (s) | objective | against the default start | verified |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";

/// The robustness target: a verified objective at most 1 % above the best verified
/// one of the example's starts.
const WITHIN_BEST: f64 = 0.01;

/// How many of `objectives` are within [`WITHIN_BEST`] of `best`.
fn within_best(objectives: &[f64], best: f64) -> usize {
    let limit = best + WITHIN_BEST * best.abs();
    objectives.iter().filter(|&&o| o <= limit).count()
}

/// Rows of `n` solves of `p` from jittered starts (its own chosen intervals).
fn jittered(
    name: &str,
    p: &mcmotion::problem::Problem,
    best: &Solution,
    n: u64,
    jitter: f64,
    settings: &mcmotion::solve::SolveSettings,
) -> String {
    let mut out = String::new();
    let mut verified = 0;
    let mut objectives = Vec::new();
    for seed in 1..=n {
        let mut q = common::with_chosen_intervals(p);
        let t = match mcmotion::nlp::Transcription::of(&q) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(2);
            }
        };
        q.warm_start(t.start.jittered(&t.layout, seed, jitter));
        let s = match solve(&q, settings) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{name} (start {seed}): {e}");
                continue;
            }
        };
        let ok = s.succeeded() && s.report.holds();
        verified += usize::from(ok);
        if ok {
            objectives.push(s.objective);
        }
        let line = format!(
            "| {name} | jittered {seed} | {:?} | {} | {:.1} | {:.6} | {:+.2} % | {} |\n",
            s.status,
            s.iterations,
            s.solve_time,
            s.objective,
            100.0 * (s.objective - best.objective) / best.objective.abs().max(1e-12),
            if ok { "yes" } else { "**no**" }
        );
        // Each row as it comes: a run of five slow starts is long.
        print!("{line}");
        let _ = std::io::Write::flush(&mut std::io::stdout());
        out.push_str(&line);
    }
    let default_start = (best.succeeded() && best.report.holds()).then_some(best.objective);
    let lowest = (objectives.iter().copied())
        .chain(default_start)
        .fold(f64::INFINITY, f64::min);
    let last = format!(
        "| {name} | {verified} of {n} verified, {} of them within {:.0} % of the best verified \
         objective ({lowest:.6}, the default start's included) | | | | | | |\n",
        within_best(&objectives, lowest),
        100.0 * WITHIN_BEST
    );
    print!("{last}");
    out.push_str(&last);
    out
}
