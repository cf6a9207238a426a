//! End-to-end solve cost of every paper example, with where the time goes: the interval
//! jets (kinematics, RNEA, contact forces, rows and their gradients), the Jacobian assembly
//! (chain rule to the decision vector, scatter, control-point rows, copies) and Ipopt itself
//! (KKT factorisations and solves, line search, L-BFGS).
//!
//! `cargo run --release --example solve_times` (default 50 iterations per example, so the
//! per-iteration costs compare; `-- --max-iter N` changes it, `--only NAME` picks examples,
//! `--working-set` solves with the working set, though the table's rows and non-zeros stay
//! the full problem's: `examples/working_set.rs` compares the two). Writes no files.

mod all;

use all::common;

use mcmotion::solve::solve;

fn main() {
    let mut flags = common::flags(&[]);
    flags.quiet = true;
    flags.max_iter.get_or_insert(50);
    println!(
        "| example | variables | rows | Jacobian non-zeros | intervals | iterations | solve (s) | per iteration (s) | interval jets | Jacobian assembly | Hessian | Ipopt |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for (name, p) in all::wanted(&flags) {
        let (p, name) = common::apply(p, name, &flags);
        let sol = match solve(&p, &flags.settings()) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(2);
            }
        };
        let t = &sol.transcription;
        let tm = &sol.timing;
        let (si, sa, sh, sp) = tm.shares();
        println!(
            "| {name} | {} | {} | {} | {} | {} | {:.1} | {:.3} | {si:.0} % | {sa:.0} % | {sh:.0} % | {sp:.0} % |",
            t.layout.n,
            t.plan.m,
            t.plan.nnz,
            t.plan.intervals.len(),
            sol.iterations,
            tm.total,
            tm.total / sol.iterations.max(1) as f64,
        );
    }
}
