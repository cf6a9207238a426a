//! The same time-optimal UR5 motion (rest to rest, free duration, torque limits binding)
//! solved with each enclosure mode, verified densely: guaranteed Bernstein rows against the
//! paper's extrema and against time grids.
//!
//! `cargo run --release --example arm_enclosures [-- --lbfgs] [-- --ipopt name=value ...]`

#[path = "../dsl/tests/common/mod.rs"]
mod common;

use mcmotion::constraints::Family;
use mcmotion::enclosure::Enclosure;
use mcmotion::problem::Hessian;
use mcmotion::solve::{solve, SolveSettings};
use mcmotion::solver::OptionValue;

/// `--lbfgs` (limited-memory Hessian) and `--ipopt name=value` (repeatable).
fn flags() -> (bool, SolveSettings) {
    let mut settings = SolveSettings::default();
    let mut lbfgs = false;
    let mut it = std::env::args().skip(1);
    while let Some(f) = it.next() {
        match f.as_str() {
            "--lbfgs" => lbfgs = true,
            "--ipopt" => {
                let Some((k, v)) = it.next().and_then(|kv| {
                    kv.split_once('=')
                        .map(|(k, v)| (k.to_string(), v.to_string()))
                }) else {
                    eprintln!("--ipopt takes name=value");
                    std::process::exit(2);
                };
                settings.solver = settings.solver.option(&k, OptionValue::parse(&v));
            }
            _ => {
                eprintln!("flags: --lbfgs, --ipopt name=value");
                std::process::exit(2);
            }
        }
    }
    (lbfgs, settings)
}

fn main() {
    let (lbfgs, settings) = flags();
    println!("| mode | Ipopt status | iterations | solve time (s) | duration T (s) | verified worst torque (rel. to limit, <= 0 holds) | where |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for mode in [
        Enclosure::Bernstein,
        Enclosure::Extrema,
        Enclosure::Grid(3),
        Enclosure::Grid(2),
        Enclosure::Grid(1),
    ] {
        let mut p = common::arm(mode);
        // What each mode's rows alone let through: no refinement rounds.
        p.options.refine = 0;
        if lbfgs {
            p.options.hessian = Hessian::LimitedMemory;
        }
        let sol = match solve(&p, &settings) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{mode:?}: {e}");
                std::process::exit(2);
            }
        };
        let t = sol.report.family(Family::Torque).expect("torques verified");
        let at =
            t.at.as_ref()
                .map(|w| format!("{} at t = {:.3} s", w.item, w.t))
                .unwrap_or_default();
        println!(
            "| {mode:?} | {:?} | {} | {:.2} | {:.4} | {:+.2e} | {at} |",
            sol.status,
            sol.iterations,
            sol.solve_time,
            sol.trajectory.duration(),
            t.worst
        );
    }
}
