//! Paper experiment 1: the humanoid leans its left hand on a desk to reach a box behind it
//! with the right hand. The left hand's x, y and yaw on the desk top are floating: the
//! optimiser chooses where to lean.
//!
//! `cargo run --release --example table_lean` (flags after `--`: `--quiet` drops the
//! progress lines, `--grid` solves in Grid mode into `out/table_lean_grid/`, `--grid-warm`
//! likewise from the Bernstein optimum, `--clear` keeps the reaching arm clear of the desk,
//! into `out/table_lean_clear/`).

mod common;

fn main() {
    let args = common::args();
    let (spec, name) = match args.clear {
        true => (common::clear_specs::table_lean_clear(), "table_lean_clear"),
        false => (common::table_lean(), "table_lean"),
    };
    let (p, name) = common::mode(spec, name, &args);
    let (sol, _) = common::run(&p, &name, &args);
    let end = sol.trajectory.state(sol.trajectory.duration());
    let hand = common::frame(&sol.transcription.resolved.model, &end.q, "l_hand_tip");
    let yaw = sol
        .floating
        .iter()
        .find(|f| f.component == "yaw")
        .map_or(f64::NAN, |f| f.value);
    println!(
        "left hand landed at x = {:.4} m, y = {:.4} m (world), yaw = {yaw:.4} rad (desk frame)",
        hand[0], hand[1]
    );
}
