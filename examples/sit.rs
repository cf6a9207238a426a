//! From the work the paper builds on: sit on a chair with both hands on a table. The hands'
//! x and y on the table and the pelvis' x on the seat are floating.
//!
//! `cargo run --release --example sit` writes `out/sit/` (flags after `--`: those of
//! `mcmotion::cli`, `--quiet`, `--grid`, `--max-iter N`, ...).

#[path = "common/mod.rs"]
mod common;

use common::{frame, hrp2c, standing};
use mcmotion::problem::Problem;

/// The `sit` spec (from the work the paper builds on): reach both hands to a table in
/// front, then, leaning on it, lower the pelvis onto a chair behind and sit. The hands' x
/// and y on the table and the pelvis' x on the seat are floating. The seat contact points
/// are the corners of the bottom face of the `waist` link's box (0.10 m below its frame).
pub fn sit() -> Problem {
    let m = hrp2c();
    let q0 = standing(&m);
    let [lx, ly, _] = frame(&m, &q0, "l_sole");
    let [rx, ry, _] = frame(&m, &q0, "r_sole");
    let mut p = mcmotion::motion! {
        name "sit";
        robot "../examples/robots/hrp2c.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        surface table at (0.5, 0.0, 0.7) friction 0.6 extent (0.4, 1.0, 0.7);
        surface chair at (-0.15, 0.0, 0.45) friction 0.6 extent (0.35, 0.4, 0.45);
        contact left_foot: l_sole on ground, points rectangle(0.23, 0.14), at ({lx}, {ly}, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.23, 0.14), at ({rx}, {ry}, 0.0);
        contact left_hand: l_hand_tip on table, points rectangle(0.05, 0.04),
            x free(-0.25..0.05), y free(0.1..0.35);
        contact right_hand: r_hand_tip on table, points rectangle(0.05, 0.04),
            x free(-0.25..0.05), y free(-0.35..-0.1);
        contact seat: waist on chair,
            points [(0.05, 0.07, -0.1), (0.05, -0.07, -0.1), (-0.05, -0.07, -0.1), (-0.05, 0.07, -0.1)],
            at (0.0, 0.0, 0.1), x free(-0.05..0.1);
        phase reach: 0.8..2.5 s, contacts [left_foot, right_foot];
        phase lower: 0.8..3.0 s,
            contacts [left_foot, right_foot, left_hand, right_hand];
        phase seated: 0.5..2.0 s,
            contacts [left_foot, right_foot, left_hand, right_hand, seat];
        constraint rest at start of reach;
        constraint rest at end of seated;
        cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
    };
    p.initial_keyframes(q0);
    p
}

#[allow(dead_code)]
fn main() {
    let flags = common::flags(&[]);
    let (p, name) = common::apply(sit(), "sit", &flags);
    let sol = common::run(&p, &name, &flags).solution;
    let m = &sol.transcription.resolved.model;
    let end = sol.trajectory.state(sol.trajectory.duration());
    let pelvis = frame(m, &end.q, "waist");
    println!(
        "pelvis (waist frame) at the end: ({:.3}, {:.3}, {:.3}) m",
        pelvis[0], pelvis[1], pelvis[2]
    );
}
