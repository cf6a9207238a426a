//! From the work the paper builds on: a kick with the right foot while standing on the
//! left, solved without and with the left hand leaning on a table (its x and y floating).
//!
//! `cargo run --release --example kick` writes `out/kick/` and `out/kick_hand/` (flags
//! after `--`: `--quiet`, `--grid`, `--max-iter N`; `--only kick_hand` solves that one only).

mod common;

fn main() {
    let args = common::args();
    for (hand, name) in [(false, "kick"), (true, "kick_hand")] {
        if !args.wanted(name) {
            continue;
        }
        let (p, name) = common::mode(common::kick(hand), name, &args);
        let (sol, _) = common::run(&p, &name, &args);
        let m = &sol.transcription.resolved.model;
        let phases = &sol.transcription.resolved.phases;
        let k = phases
            .iter()
            .position(|p| p.name == "kick")
            .expect("a kick phase");
        let kick_end = sol.trajectory.phases[k].start + sol.trajectory.phases[k].duration;
        let foot = common::frame(m, &sol.trajectory.state(kick_end).q, "r_sole");
        println!(
            "{name}: right sole at the kick's end ({kick_end:.3} s): ({:.3}, {:.3}, {:.3}) m",
            foot[0], foot[1], foot[2]
        );
    }
}
