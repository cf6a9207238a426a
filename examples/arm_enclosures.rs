//! The same time-optimal UR5 motion (rest to rest, free duration, torque limits binding)
//! solved with each enclosure mode, verified densely: guaranteed Bernstein rows against the
//! paper's extrema and against time grids.
//!
//! `cargo run --release --example arm_enclosures`

#[path = "../dsl/tests/common/mod.rs"]
mod common;

use mcmotion::constraints::Family;
use mcmotion::enclosure::Enclosure;
use mcmotion::solve::{solve, SolveSettings};

fn main() {
    println!("| mode | Ipopt status | iterations | solve time (s) | duration T (s) | verified worst torque (rel. to limit, <= 0 holds) | where |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for mode in [
        Enclosure::Bernstein,
        Enclosure::Extrema,
        Enclosure::Grid(3),
        Enclosure::Grid(2),
        Enclosure::Grid(1),
    ] {
        let sol = match solve(&common::arm(mode), &SolveSettings::default()) {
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
