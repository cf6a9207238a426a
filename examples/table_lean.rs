//! Paper experiment 1: the humanoid leans its left hand on a desk to reach a box behind it
//! with the right hand. The left hand's x, y and yaw on the desk top are floating: the
//! optimiser chooses where to lean.
//!
//! `cargo run --release --example table_lean` (add `-- --quiet` to drop the progress lines).

mod common;

use mcmotion::problem::{
    At, Component, ConstraintSpec, Contact, Duration, Phase, Problem, Surface,
};

fn main() {
    let m = common::hrp2c();
    let q0 = common::standing(&m);
    let l = common::frame(&m, &q0, "l_sole");
    let r = common::frame(&m, &q0, "r_sole");
    let mut p = Problem::new(m);
    let feet = |name: &str, frame: &str, at: [f64; 3]| {
        Contact::new(
            name,
            frame,
            "ground",
            Contact::rectangle([0.0; 3], 0.23, 0.14),
        )
        .at([at[0], at[1], 0.0], [0.0; 3])
    };
    p.named("table_lean")
        .surface(Surface::ground(0.8))
        .surface(
            Surface::new("desk", [0.55, 0.1, 0.75], [0.0; 3], 0.6).with_extent([0.5, 0.8, 0.75]),
        )
        .contact(feet("left_foot", "l_sole", l))
        .contact(feet("right_foot", "r_sole", r))
        .contact(
            Contact::new(
                "left_hand",
                "l_hand_tip",
                "desk",
                Contact::rectangle([0.0; 3], 0.05, 0.04),
            )
            .target(0, Component::free(-0.2, 0.05))
            .target(1, Component::free(-0.1, 0.3))
            .target(5, Component::free(-1.0, 1.0)),
        )
        .phase(Phase::new(
            "reach",
            Duration::free(0.8, 2.5),
            5,
            &["left_foot", "right_foot"],
        ))
        .phase(Phase::new(
            "lean",
            Duration::free(0.8, 2.5),
            5,
            &["left_foot", "right_foot", "left_hand"],
        ))
        .constrain(ConstraintSpec::Rest {
            at: At::Start("reach".into()),
        })
        .constrain(ConstraintSpec::Rest {
            at: At::End("lean".into()),
        })
        .constrain(ConstraintSpec::FrameAt {
            at: At::End("lean".into()),
            frame: "r_hand_tip".into(),
            position: [Some(0.75), Some(-0.2), Some(0.85)],
        })
        .initial_posture(q0);
    let sol = common::run(&p, "table_lean");
    let end = sol.trajectory.state(sol.trajectory.duration());
    let hand = common::frame(&sol.transcription.resolved.model, &end.q, "l_hand_tip");
    println!(
        "left hand landed at x = {:.4} m, y = {:.4} m (world), yaw = {:.4} rad (desk frame)",
        hand[0],
        hand[1],
        sol.floating
            .iter()
            .find(|f| f.component == "yaw")
            .map_or(f64::NAN, |f| f.value)
    );
}
