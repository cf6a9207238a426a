//! The clearance variants of the paper's motions: `platform_walk` without its via points, the
//! swinging feet kept clear of the platform by clearance rows instead, and `table_lean` with
//! the reaching arm kept clear of the desk. The model's URDF has no collision elements, so
//! the shapes are declared here.

use super::{platform_walk, table_lean};
use mcmotion::problem::{CollisionShape, ConstraintSpec, Duration, Phase, Problem, Scope};

/// Clearance of the swinging feet from the platform (m).
pub const FOOT_CLEARANCE: f64 = 0.01;

/// Clearance of the reaching arm from the desk (m).
pub const ARM_CLEARANCE: f64 = 0.03;

fn avoid(link: &str, with: &str, min: f64, phases: &[&str]) -> ConstraintSpec {
    ConstraintSpec::Avoid {
        link: link.into(),
        with: with.into(),
        min,
        scope: Scope::phases(phases),
    }
}

/// [`platform_walk`] without via points. Each sole is a capsule along its length (radius 4
/// cm, the whole sole covered), clear of the platform by [`FOOT_CLEARANCE`] while it swings.
/// A swing ends where the foot lands, on the platform or next to it, closer than any
/// clearance: so each swing ends with a short phase without clearance (`put_right`,
/// `put_left`, the foot starting it clear of the platform).
pub fn platform_walk_clear(fz_band: Option<(f64, f64)>) -> Problem {
    let mut p = platform_walk(fz_band);
    p.name = "platform_walk_clear".into();
    p.constraints
        .retain(|c| !matches!(c, ConstraintSpec::FrameAt { .. }));
    let put = |name: &str, contacts: &[&str]| Phase::auto(name, Duration::free(0.2, 1.0), contacts);
    for (after, name, foot) in [
        ("step_up", "put_right", "left_foot"),
        ("cross", "put_left", "right_up"),
    ] {
        let i = p
            .phases
            .iter()
            .position(|ph| ph.name == after)
            .expect("a phase");
        p.phases.insert(i + 1, put(name, &[foot]));
    }
    for sole in ["l_sole", "r_sole"] {
        p.collision(CollisionShape::capsule(
            sole,
            0.04,
            0.15,
            [0.0, 0.0, 0.045],
            [0.0, std::f64::consts::FRAC_PI_2, 0.0],
        ));
    }
    p.constrain(avoid(
        "r_sole",
        "platform",
        FOOT_CLEARANCE,
        &["lift_right", "step_up"],
    ))
    .constrain(avoid(
        "l_sole",
        "platform",
        FOOT_CLEARANCE,
        &["lift_left", "cross"],
    ));
    p
}

/// [`table_lean`] with the right forearm and hand (capsules of radius 4 cm) clear of the desk
/// by [`ARM_CLEARANCE`] throughout, while the left hand leans on it.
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
        p.constrain(avoid(link, "desk", ARM_CLEARANCE, &["reach", "lean"]));
    }
    p
}
