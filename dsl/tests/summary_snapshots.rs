//! Snapshots of what each test specification generates (`mcmotion::summary`): a change to a
//! spec's variables, rows, enclosures or cost shows up as a snapshot diff.

use crate::common;

use mcmotion::constraints::Context;
use mcmotion::core::Scalar;
use mcmotion::enclosure::Enclosure;
use mcmotion::problem::{ConstraintSpec, Problem, Scope};
use mcmotion::summary::problem_summary;

/// The right knee angle (rad).
#[mcmotion::constraint]
fn right_knee<S: Scalar>(ctx: &Context<S>) -> S {
    ctx.q("r_knee")
}

/// Torso height above the mean sole height (m).
#[mcmotion::constraint]
fn torso_height<S: Scalar>(ctx: &Context<S>) -> S {
    let [l, r] = [ctx.frame_position("l_sole"), ctx.frame_position("r_sole")];
    ctx.frame_position("torso")[2].clone() - (l[2].clone() + r[2].clone()) * 0.5
}

fn snapshot(name: &str, p: &Problem) {
    insta::assert_snapshot!(name, problem_summary(p).expect("transcribes"));
}

#[test]
fn biped_weight_shift() {
    snapshot("biped_weight_shift", &common::biped_weight_shift(4));
}

#[test]
fn biped_weight_shift_with_custom_constraints() {
    let mut p = common::biped_weight_shift(4);
    p.constrain(ConstraintSpec::custom(
        right_knee {},
        f64::NEG_INFINITY,
        0.15,
        Scope::phases(&["shift"]),
    ))
    .constrain(ConstraintSpec::custom(
        torso_height {},
        0.4,
        0.9,
        Scope::All,
    ));
    snapshot("biped_weight_shift_custom", &p);
}

#[test]
fn ur5_arm() {
    snapshot("ur5_bernstein", &common::arm(Enclosure::Bernstein));
    snapshot("ur5_grid3", &common::arm(Enclosure::Grid(3)));
}

#[test]
fn motion_macro_platform_step() {
    let p = mcmotion::motion! {
        name "platform step";
        robot "../tests/data/robots/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        surface platform at (0.35, -0.1, 0.15) friction 0.6 extent (0.4, 0.6, 0.15);
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
        contact right_up: r_sole on platform, points rectangle(0.16, 0.08),
            x free(-0.1..0.1), y free(-0.1..0.1), yaw free(-0.3..0.3);
        phase stand: 0.8 s, 6 intervals, contacts [left_foot, right_foot];
        phase shift: 0.5..2.0 s, 8 intervals, contacts unchanged;
        phase swing: 0.5..1.5 s, 8 intervals, contacts [left_foot];
        phase land: 1.0 s, 6 intervals, contacts [left_foot, right_up];
        constraint base_wrench.fz in 300.0..400.0 during [shift];
        constraint com.z in 0.5..0.9;
        constraint frame torso.pitch <= 0.3;
        constraint dof l_knee in 0.0..2.0 during [swing, land];
        constraint custom right_knee <= 1.2 during [swing];
        constraint rest at start of stand;
        constraint posture at end of shift { l_knee: 0.3, r_knee: 0.3 };
        constraint frame r_sole.z at end of swing = 0.25;
        cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
        options { order: 4, ne: 2, enclosure: extrema };
        initial posture { base_z: 0.75 };
    };
    snapshot("motion_platform_step", &p);
}
