//! Crocoddyl's Talos walk (its `SimpleBipedGaitProblem` walking example) in `motion!`: from
//! half-sitting, 0.3 s on both feet, a 1.05 s step of the right foot 0.30 m ahead with 0.1 m
//! of foot clearance, 0.3 s on both feet, a 1.05 s step of the left foot to 0.60 m ahead.
//! Friction 0.7, the real sole rectangle (0.205 x 0.122 m), torque and joint limits from
//! the URDF. The public Talos (`examples/robots/talos`, example-robot-data) with its torso,
//! arms and head locked at their half-sitting values (Pinocchio's reduced model, 90.3 kg);
//! `talos_walk_legs` leaves the upper body out instead, which is the 48.7 kg model
//! Crocoddyl's example walks.
//!
//! `cargo run --release --example talos_walk` solves both and writes `out/talos_walk/` and
//! `out/talos_walk_legs/` (`--only talos_walk` or `--only talos_walk_legs` for one; the
//! flags of `mcmotion::cli` after `--`). `--only talos_walk_arms` solves a third, not run by
//! default for its minutes: the same walk with the torso, arms and head free (only the two
//! grippers locked, 36 dofs), as a user who did not think of locking them would write it.

#[path = "common/mod.rs"]
mod common;

use mcmotion::problem::Problem;

/// The walk on the locked (`legs == false`) or legs-only Talos: the feet where half-sitting
/// puts them, the right foot 0.30 m ahead, then the left 0.60 m ahead, each swing 0.1 m up
/// half-way.
pub fn talos_walk(legs: bool) -> Problem {
    let m = common::talos_legs();
    let q = common::talos_half_sitting(&m);
    let [lx, ly, _] = common::frame(&m, &q, "left_sole_link");
    let [rx, ry, _] = common::frame(&m, &q, "right_sole_link");
    let (r_mid, r_end, l_mid, l_end) = (rx + 0.15, rx + 0.3, lx + 0.3, lx + 0.6);
    let mut p = mcmotion::motion! {
        name "talos_walk";
        robot "../examples/robots/talos/talos_reduced.urdf" with free_flyer;
        lock {
            torso_1_joint: 0.0, torso_2_joint: 0.006761, head_1_joint: 0.0, head_2_joint: 0.0,
            arm_left_1_joint: 0.25847, arm_left_2_joint: 0.173046, arm_left_3_joint: -0.0002,
            arm_left_4_joint: -0.525366, arm_left_5_joint: 0.0, arm_left_6_joint: 0.0,
            arm_left_7_joint: 0.1, gripper_left_joint: 0.0,
            arm_right_1_joint: -0.25847, arm_right_2_joint: -0.173046,
            arm_right_3_joint: 0.0002, arm_right_4_joint: -0.525366, arm_right_5_joint: 0.0,
            arm_right_6_joint: 0.0, arm_right_7_joint: 0.1, gripper_right_joint: 0.0,
        };
        surface ground at (0.0, 0.0, 0.0) friction 0.7;
        contact left_foot: left_sole_link on ground, points rectangle(0.205, 0.122),
            at ({lx}, {ly}, 0.0);
        contact right_foot: right_sole_link on ground, points rectangle(0.205, 0.122),
            at ({rx}, {ry}, 0.0);
        contact right_ahead: right_sole_link on ground, points rectangle(0.205, 0.122),
            at ({r_end}, {ry}, 0.0);
        phase start: 0.3 s, contacts [left_foot, right_foot];
        phase right_up: 0.525 s, contacts [left_foot];
        phase right_down: 0.525 s, contacts unchanged;
        phase shift: 0.3 s, contacts [left_foot, right_ahead];
        phase left_up: 0.525 s, contacts [right_ahead];
        phase left_down: 0.525 s, contacts unchanged;
        constraint rest at start of start;
        constraint frame right_sole_link at end of right_up = ({r_mid}, _, 0.1);
        constraint frame right_sole_link at end of right_down = ({r_end}, {ry}, 0.0);
        constraint frame left_sole_link at end of left_up = ({l_mid}, _, 0.1);
        constraint frame left_sole_link at end of left_down = ({l_end}, {ly}, 0.0);
        cost { time: 0.0, torque: 1e-2, jerk: 1e-6 };
    };
    if legs {
        // The same walk on the model without the upper body (every name it uses is a leg's).
        p.model = std::sync::Arc::new(m);
        p.name = "talos_walk_legs".into();
    }
    let q0 = common::talos_half_sitting(&p.model);
    p.initial_keyframes(q0);
    p
}

/// The walk with the upper body free: the whole reduced Talos but its grippers.
pub fn talos_walk_arms() -> Problem {
    let mut p = talos_walk(false);
    let m = common::talos_reduced()
        .locked(&[("gripper_left_joint", 0.0), ("gripper_right_joint", 0.0)])
        .expect("Talos's grippers");
    p.initial_keyframes(common::talos_half_sitting_with_arms(&m));
    p.model = std::sync::Arc::new(m);
    p.name = "talos_walk_arms".into();
    p
}

#[allow(dead_code)]
fn main() {
    let flags = common::flags(&[]);
    for base in ["talos_walk", "talos_walk_legs", "talos_walk_arms"] {
        // The arms-free walk takes minutes: only when named.
        let named = flags.only.iter().any(|o| o == base);
        if !(named || flags.only.is_empty() && base != "talos_walk_arms") {
            continue;
        }
        let spec = match base {
            "talos_walk_arms" => talos_walk_arms(),
            b => talos_walk(b == "talos_walk_legs"),
        };
        println!(
            "{base}: Talos with {} dofs, {:.1} kg",
            spec.model.nv(),
            spec.model.total_mass()
        );
        let (p, name) = common::apply(spec, base, &flags);
        common::run(&p, &name, &flags);
    }
}
