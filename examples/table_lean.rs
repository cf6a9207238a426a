//! Paper experiment 1: the humanoid leans its left hand on a desk to reach a box behind it
//! with the right hand. The left hand's x, y and yaw on the desk top are floating: the
//! optimiser chooses where to lean.
//!
//! `cargo run --release --example table_lean` writes `out/table_lean/`. Flags after `--`:
//! those of `mcmotion::cli` (`--quiet`, `--grid`, `--max-iter N`, ...), and `--clear`, which
//! keeps the reaching arm clear of the desk, into `out/table_lean_clear/`.

#[path = "common/mod.rs"]
mod common;

use common::{frame, hrp2c, standing};
use mcmotion::problem::{CollisionShape, ConstraintSpec, Problem, Scope};

/// The spec: two phases (reach, then lean on the desk), rest at both ends, the right hand
/// at the box at the end.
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

/// Clearance of the reaching arm from the desk (m).
pub const ARM_CLEARANCE: f64 = 0.03;

/// [`table_lean`] with the right forearm and hand (capsules of radius 4 cm) clear of the desk
/// by [`ARM_CLEARANCE`] throughout, while the left hand leans on it. The model's URDF has no
/// collision elements, so the shapes are declared here.
pub fn table_lean_clear() -> Problem {
    let mut p = table_lean();
    p.name = "table_lean_clear".into();
    p.collision(CollisionShape::capsule(
        "RARM_LINK3",
        0.04,
        0.11,
        [0.0, 0.0, -0.075],
        [0.0; 3],
    ))
    .collision(CollisionShape::capsule(
        "RARM_LINK5",
        0.04,
        0.1,
        [0.0, 0.0, -0.07],
        [0.0; 3],
    ));
    for link in ["RARM_LINK3", "RARM_LINK5"] {
        p.constrain(ConstraintSpec::Avoid {
            link: link.into(),
            with: "desk".into(),
            min: ARM_CLEARANCE,
            scope: Scope::phases(&["reach", "lean"]),
        });
    }
    p
}

#[allow(dead_code)]
fn main() {
    let flags = common::flags(&[("--clear", false)]);
    let (spec, name) = match flags.has("--clear") {
        true => (table_lean_clear(), "table_lean_clear"),
        false => (table_lean(), "table_lean"),
    };
    let (p, name) = common::apply(spec, name, &flags);
    let sol = common::run(&p, &name, &flags).solution;
    let end = sol.trajectory.state(sol.trajectory.duration());
    let hand = frame(&sol.transcription.resolved.model, &end.q, "l_hand_tip");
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
