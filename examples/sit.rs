//! From the work the paper builds on: sit on a chair with both hands on a table. The hands'
//! x and y on the table and the pelvis' x on the seat are floating.
//!
//! `cargo run --release --example sit` writes `out/sit/` (flags after `--`: `--quiet`,
//! `--grid`, `--max-iter N`).

mod common;

fn main() {
    let args = common::args();
    let (p, name) = common::mode(common::sit(), "sit", &args);
    let (sol, _) = common::run(&p, &name, &args);
    let m = &sol.transcription.resolved.model;
    let end = sol.trajectory.state(sol.trajectory.duration());
    let pelvis = common::frame(m, &end.q, "waist");
    println!(
        "pelvis (waist frame) at the end: ({:.3}, {:.3}, {:.3}) m",
        pelvis[0], pelvis[1], pelvis[2]
    );
}
