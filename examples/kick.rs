//! From the work the paper builds on: a kick with the right foot while standing on the
//! left, solved without and with the left hand leaning on a table (its x and y floating).
//!
//! `cargo run --release --example kick` writes `out/kick/` and `out/kick_hand/` (flags
//! after `--`: those of `mcmotion::cli`, `--quiet`, `--grid`, `--max-iter N`; `--only
//! kick_hand` solves that one only).

#[path = "common/mod.rs"]
mod common;

use common::{frame, hrp2c, standing};
use mcmotion::problem::Problem;

/// The `kick` spec (from the work the paper builds on): shift the weight onto the left
/// foot, swing the right foot back, kick it forward to a target 0.3 m ahead and 0.2 m up,
/// bring it back and put it down where it was. With `hand`, the left hand leans on a
/// table at the robot's left front throughout (its x and y on the table floating).
pub fn kick(hand: bool) -> Problem {
    let m = hrp2c();
    let q0 = standing(&m);
    let [lx, ly, _] = frame(&m, &q0, "l_sole");
    let [rx, ry, _] = frame(&m, &q0, "r_sole");
    let mut p = if hand {
        mcmotion::motion! {
            name "kick_hand";
            robot "../examples/robots/hrp2c.urdf" with free_flyer;
            surface ground at (0.0, 0.0, 0.0) friction 0.8;
            surface table at (0.25, 0.4, 0.7) friction 0.6 extent (0.4, 0.4, 0.7);
            contact left_foot: l_sole on ground, points rectangle(0.23, 0.14), at ({lx}, {ly}, 0.0);
            contact right_foot: r_sole on ground, points rectangle(0.23, 0.14), at ({rx}, {ry}, 0.0);
            contact left_hand: l_hand_tip on table, points rectangle(0.05, 0.04),
                x free(-0.1..0.1), y free(-0.15..0.05);
            phase reach: 0.6..2.0 s, contacts [left_foot, right_foot];
            phase shift: 0.4..2.0 s, contacts [left_foot, right_foot, left_hand];
            phase wind_up: 0.3..1.5 s, contacts [left_foot, left_hand];
            phase kick: 0.2..1.0 s, contacts unchanged;
            phase back: 0.3..1.5 s, contacts unchanged;
            phase settle: 0.5..2.0 s, contacts [left_foot, right_foot, left_hand];
            constraint rest at start of reach;
            constraint rest at end of settle;
            constraint frame r_sole at end of wind_up = ({rx - 0.1}, _, 0.1);
            constraint frame r_sole at end of kick = ({rx + 0.3}, {ry}, 0.2);
            cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
        }
    } else {
        mcmotion::motion! {
            name "kick";
            robot "../examples/robots/hrp2c.urdf" with free_flyer;
            surface ground at (0.0, 0.0, 0.0) friction 0.8;
            contact left_foot: l_sole on ground, points rectangle(0.23, 0.14), at ({lx}, {ly}, 0.0);
            contact right_foot: r_sole on ground, points rectangle(0.23, 0.14), at ({rx}, {ry}, 0.0);
            phase shift: 0.6..2.0 s, contacts [left_foot, right_foot];
            phase wind_up: 0.3..1.5 s, contacts [left_foot];
            phase kick: 0.2..1.0 s, contacts unchanged;
            phase back: 0.3..1.5 s, contacts unchanged;
            phase settle: 0.5..2.0 s, contacts [left_foot, right_foot];
            constraint rest at start of shift;
            constraint rest at end of settle;
            constraint frame r_sole at end of wind_up = ({rx - 0.1}, _, 0.1);
            constraint frame r_sole at end of kick = ({rx + 0.3}, {ry}, 0.2);
            cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
        }
    };
    p.initial_keyframes(q0);
    p
}

#[allow(dead_code)]
fn main() {
    let flags = common::flags(&[]);
    for (hand, name) in [(false, "kick"), (true, "kick_hand")] {
        if !flags.wanted(name) {
            continue;
        }
        let (p, name) = common::apply(kick(hand), name, &flags);
        let sol = common::run(&p, &name, &flags).solution;
        let m = &sol.transcription.resolved.model;
        let phases = &sol.transcription.resolved.phases;
        let k = phases
            .iter()
            .position(|p| p.name == "kick")
            .expect("a kick phase");
        let kick_end = sol.trajectory.phases[k].start + sol.trajectory.phases[k].duration;
        let foot = frame(m, &sol.trajectory.state(kick_end).q, "r_sole");
        println!(
            "{name}: right sole at the kick's end ({kick_end:.3} s): ({:.3}, {:.3}, {:.3}) m",
            foot[0], foot[1], foot[2]
        );
    }
}
