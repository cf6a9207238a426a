mod common;
use mcmotion::problem::{Duration};
use mcmotion::solve::{default_solver, solve, SolveSettings};
#[test]
fn debug() {
    for case in ["a small", "wide T"] {
        let mut p = common::biped_weight_shift(4);
        if case == "a small" { p.options.cost.a = 0.05; }
        if case == "wide T" { p.phases[0].duration = Duration::free(0.15, 2.0); }
        let s = SolveSettings { solver: default_solver().max_iter(200), progress: false };
        let sol = solve(&p, &s).unwrap();
        println!("{case}: status {:?} iters {} obj {} time {} worst {} drift {} T {}", sol.status, sol.iterations, sol.objective, sol.solve_time, sol.report.worst(), sol.report.max_drift_mm(), sol.trajectory.duration());
    }
}
