//! Crocoddyl's Talos walk (its `SimpleBipedGaitProblem` walking example) as `motion!`
//! specs: the public Talos with its upper body locked at half-sitting, and without it.

use mcmotion::problem::Problem;
use mcmotion_core::dynamics::forward_kinematics;

/// Half-sitting of the legs (example-robot-data's `talos.srdf`) and the base height that
/// puts the soles on the ground.
fn half_sitting(m: &mcmotion_core::Model) -> Vec<f64> {
    let mut q = vec![0.0; m.nv()];
    for side in ["left", "right"] {
        for (k, v) in [
            (3, -0.411354),
            (4, 0.859395),
            (5, -0.448041),
            (6, -0.001708),
        ] {
            q[m.dof_id(&format!("leg_{side}_{k}_joint"))
                .expect("a leg joint")] = v;
        }
    }
    let sole = sole(m, &q, "left_sole_link");
    q[2] = -sole[2];
    q
}

fn sole(m: &mcmotion_core::Model, q: &[f64], frame: &str) -> [f64; 3] {
    let kin = forward_kinematics(m, q);
    let p = kin
        .frame_pose(m, m.frame_id(frame).expect("a sole frame"))
        .1;
    [p.0[0], p.0[1], p.0[2]]
}

/// The walk on the locked (`legs == false`) or legs-only Talos.
pub fn talos_walk(legs: bool) -> Problem {
    let mut p = if legs {
        mcmotion::motion! {
            name "talos_walk_legs";
            robot "../examples/robots/talos/talos_reduced.urdf" with free_flyer;
            without [torso_1_joint];
            surface ground at (0.0, 0.0, 0.0) friction 0.7;
            contact left_foot: left_sole_link on ground, points rectangle(0.205, 0.122);
            contact right_foot: right_sole_link on ground, points rectangle(0.205, 0.122);
            phase start: 0.3 s, contacts [left_foot, right_foot];
            phase right_up: 0.525 s, contacts [left_foot];
            phase right_down: 0.525 s, contacts unchanged;
            phase shift: 0.3 s, contacts [left_foot, right_foot];
            phase left_up: 0.525 s, contacts [right_foot];
            phase left_down: 0.525 s, contacts unchanged;
            constraint rest at start of start;
            cost { time: 0.0, torque: 1e-2, jerk: 1e-6 };
        }
    } else {
        mcmotion::motion! {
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
            contact left_foot: left_sole_link on ground, points rectangle(0.205, 0.122);
            contact right_foot: right_sole_link on ground, points rectangle(0.205, 0.122);
            phase start: 0.3 s, contacts [left_foot, right_foot];
            phase right_up: 0.525 s, contacts [left_foot];
            phase right_down: 0.525 s, contacts unchanged;
            phase shift: 0.3 s, contacts [left_foot, right_foot];
            phase left_up: 0.525 s, contacts [right_foot];
            phase left_down: 0.525 s, contacts unchanged;
            constraint rest at start of start;
            cost { time: 0.0, torque: 1e-2, jerk: 1e-6 };
        }
    };
    // Where the feet stand, and step to, from the half-sitting posture of this model.
    let q0 = half_sitting(&p.model);
    let (l, r) = (
        sole(&p.model, &q0, "left_sole_link"),
        sole(&p.model, &q0, "right_sole_link"),
    );
    let at = |c: &mut mcmotion::problem::Contact, x: f64, y: f64| {
        *c = c.clone().at([x, y, 0.0], [0.0; 3]);
    };
    // The right foot's second stance (from `shift`) is another contact 0.30 m ahead; the left
    // foot lands 0.60 m ahead at the end.
    let mut right_ahead = p.contacts[1].clone();
    right_ahead.name = "right_ahead".into();
    at(&mut p.contacts[0], l[0], l[1]);
    at(&mut p.contacts[1], r[0], r[1]);
    at(&mut right_ahead, r[0] + 0.3, r[1]);
    p.contact(right_ahead);
    p.phases[3].contacts = vec!["left_foot".into(), "right_ahead".into()];
    p.phases[4].contacts = vec!["right_ahead".into()];
    p.phases[5].contacts = vec!["right_ahead".into()];
    use mcmotion::problem::{At, ConstraintSpec};
    let frame_at = |phase: &str, frame: &str, position| ConstraintSpec::FrameAt {
        at: At::End(phase.into()),
        frame: frame.into(),
        position,
    };
    // Mid-swing 0.1 m up, half-way; the left foot lands flat 0.60 m ahead.
    p.constrain(frame_at(
        "right_up",
        "right_sole_link",
        [Some(r[0] + 0.15), None, Some(0.1)],
    ))
    .constrain(frame_at(
        "right_down",
        "right_sole_link",
        [Some(r[0] + 0.3), Some(r[1]), Some(0.0)],
    ))
    .constrain(frame_at(
        "left_up",
        "left_sole_link",
        [Some(l[0] + 0.3), None, Some(0.1)],
    ))
    .constrain(frame_at(
        "left_down",
        "left_sole_link",
        [Some(l[0] + 0.6), Some(l[1]), Some(0.0)],
    ));
    p.initial_keyframes(q0);
    p
}
