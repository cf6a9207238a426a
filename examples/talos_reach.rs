//! A reach on the whole Talos (`talos_full_v2.urdf`, 50 dofs with the free flyer): standing
//! on both feet from rest, the right gripper goes 25 cm forward and 25 cm up in 1 s, then
//! the robot comes to rest in 0.5 s. The grippers' 14 joints (12 of them `<mimic>` joints,
//! which mcmotion, like Pinocchio, treats as joints of their own) are locked open; the
//! torso, head and both arms are free. A spec written as a new user would, on a model the
//! project had not solved before, with the automatic interval counts.
//!
//! `cargo run --release --example talos_reach` writes `out/talos_reach/` (the flags of
//! `mcmotion::cli` after `--`).

#[path = "common/mod.rs"]
mod common;

use mcmotion::problem::Problem;
use mcmotion_core::{BaseKind, Model};

/// The whole Talos.
pub fn talos_full() -> Model {
    Model::from_urdf_file(
        common::root().join("examples/robots/talos/talos_full_v2.urdf"),
        BaseKind::FreeFlyer,
    )
    .expect("talos_full_v2.urdf")
}

/// The reach, the target 25 cm ahead of and above the gripper's half-sitting place.
pub fn talos_reach() -> Problem {
    let m = talos_full();
    let q = common::talos_half_sitting_with_arms(&m);
    let [lx, ly, _] = common::frame(&m, &q, "left_sole_link");
    let [rx, ry, _] = common::frame(&m, &q, "right_sole_link");
    let [hx, hy, hz] = common::frame(&m, &q, "gripper_right_base_link");
    let (tx, tz) = (hx + 0.25, hz + 0.25);
    let mut p = mcmotion::motion! {
        name "talos_reach";
        robot "../examples/robots/talos/talos_full_v2.urdf" with free_flyer;
        lock {
            gripper_left_joint: 0.0, gripper_left_inner_double_joint: 0.0,
            gripper_left_fingertip_1_joint: 0.0, gripper_left_fingertip_2_joint: 0.0,
            gripper_left_motor_single_joint: 0.0, gripper_left_inner_single_joint: 0.0,
            gripper_left_fingertip_3_joint: 0.0,
            gripper_right_joint: 0.0, gripper_right_inner_double_joint: 0.0,
            gripper_right_fingertip_1_joint: 0.0, gripper_right_fingertip_2_joint: 0.0,
            gripper_right_motor_single_joint: 0.0, gripper_right_inner_single_joint: 0.0,
            gripper_right_fingertip_3_joint: 0.0,
        };
        surface ground at (0.0, 0.0, 0.0) friction 0.7;
        contact left_foot: left_sole_link on ground, points rectangle(0.205, 0.122),
            at ({lx}, {ly}, 0.0);
        contact right_foot: right_sole_link on ground, points rectangle(0.205, 0.122),
            at ({rx}, {ry}, 0.0);
        phase reach: 1.0 s, contacts [left_foot, right_foot];
        phase hold: 0.5 s, contacts unchanged;
        constraint rest at start of reach;
        constraint rest at end of hold;
        constraint frame gripper_right_base_link at end of reach = ({tx}, {hy}, {tz});
        cost { torque: 1e-2, jerk: 1e-6 };
    };
    let q0 = common::talos_half_sitting_with_arms(&p.model);
    p.initial_keyframes(q0);
    p
}

#[allow(dead_code)]
fn main() {
    let flags = common::flags(&[]);
    let (p, name) = common::apply(talos_reach(), "talos_reach", &flags);
    common::run(&p, &name, &flags);
}
