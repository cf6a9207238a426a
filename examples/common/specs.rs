//! The paper's motions as `motion!` specs on the HRP-2-class humanoid. Feet start where
//! [`standing`] puts them (soles at x = 0.015, y = +-0.075); heights are in metres.

use super::{frame, hrp2c, standing};
use mcmotion::problem::Problem;

/// The `table_lean` spec (paper experiment 1) in the DSL.
pub fn table_lean() -> Problem {
    let m = hrp2c();
    // Standing with bent knees; the feet stay where they stand.
    let q0 = standing(&m);
    let [lx, ly, _] = frame(&m, &q0, "l_sole");
    let [rx, ry, _] = frame(&m, &q0, "r_sole");
    let z0 = q0[2];
    mcmotion::motion! {
        name "table_lean";
        robot "../examples/robots/hrp2c.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        surface desk at (0.55, 0.1, 0.75) friction 0.6 extent (0.5, 0.8, 0.75);
        contact left_foot: l_sole on ground, points rectangle(0.23, 0.14), at ({lx}, {ly}, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.23, 0.14), at ({rx}, {ry}, 0.0);
        contact left_hand: l_hand_tip on desk, points rectangle(0.05, 0.04),
            x free(-0.2..0.05), y free(-0.1..0.3), yaw free(-1.0..1.0);
        phase reach: 0.8..2.5 s, contacts [left_foot, right_foot];
        phase lean: 0.8..2.5 s, contacts [left_foot, right_foot, left_hand];
        constraint rest at start of reach;
        constraint rest at end of lean;
        constraint frame r_hand_tip at end of lean = (0.75, -0.2, 0.85);
        cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
        // The standing posture held throughout: measured better here than keyframes (docs/measurements.md).
        initial posture {
            base_z: {z0},
            LLEG_JOINT2: -0.35, LLEG_JOINT3: 0.7, LLEG_JOINT4: -0.35,
            RLEG_JOINT2: -0.35, RLEG_JOINT3: 0.7, RLEG_JOINT4: -0.35,
            LARM_JOINT1: 0.15, RARM_JOINT1: -0.15, LARM_JOINT3: -0.3, RARM_JOINT3: -0.3,
        };
    }
}

/// Height of the platform of `platform_walk` (m).
pub const PLATFORM_HEIGHT: f64 = 0.15;

/// The `platform_walk` spec (paper experiment 2): the right foot steps onto a 15 cm
/// platform, then the left foot crosses over it to the ground beyond. Via points (frame
/// positions at the end of the first half of each swing) lift the swinging foot clear of
/// the platform's edges, since the model has no collision constraints. With `fz_band`,
/// the base wrench's vertical force stays within that band (the paper's Eq. 16). Like every
/// example, it leaves the interval counts to mcmotion (`mcmotion::nlp::intervals`).
pub fn platform_walk(fz_band: Option<(f64, f64)>) -> Problem {
    let m = hrp2c();
    let q0 = standing(&m);
    let [lx, ly, _] = frame(&m, &q0, "l_sole");
    let [rx, ry, _] = frame(&m, &q0, "r_sole");
    let h = PLATFORM_HEIGHT;
    // Platform 0.25 m deep (x) from x = 0.155 to 0.405, 0.6 m wide.
    let px = 0.28;
    let mut p = mcmotion::motion! {
        name "platform_walk";
        robot "../examples/robots/hrp2c.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        surface platform at ({px}, 0.0, {h}) friction 0.8 extent (0.25, 0.6, {h});
        contact left_foot: l_sole on ground, points rectangle(0.23, 0.14), at ({lx}, {ly}, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.23, 0.14), at ({rx}, {ry}, 0.0);
        contact right_up: r_sole on platform, points rectangle(0.23, 0.14), at (0.0, {ry}, 0.0);
        contact left_beyond: l_sole on ground, points rectangle(0.23, 0.14),
            at ({px + 0.26}, {ly}, 0.0);
        phase stand: 0.6..2.0 s, contacts [left_foot, right_foot];
        phase lift_right: 0.4..1.5 s, contacts [left_foot];
        phase step_up: 0.4..1.5 s, contacts unchanged;
        phase both: 0.4..2.0 s, contacts [left_foot, right_up];
        phase lift_left: 0.4..1.5 s, contacts [right_up];
        phase cross: 0.4..1.5 s, contacts unchanged;
        phase land: 0.6..2.0 s, contacts [right_up, left_beyond];
        constraint rest at start of stand;
        constraint rest at end of land;
        constraint frame r_sole at end of lift_right = (_, _, {h + 0.08});
        constraint frame l_sole at end of lift_left = ({px}, _, {h + 0.1});
        cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
    };
    if let Some((lo, hi)) = fz_band {
        p.constrain(mcmotion::problem::ConstraintSpec::Bound {
            quantity: mcmotion::problem::Quantity::BaseWrench(5),
            lower: lo,
            upper: hi,
            scope: mcmotion::problem::Scope::All,
        });
    }
    p.initial_keyframes(q0);
    p
}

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
