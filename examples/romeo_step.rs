//! A step forward on Romeo (Aldebaran's 37 kg humanoid, `examples/robots/romeo/`), written
//! the way a new user would and not tuned afterwards: the first spec tried on a robot the
//! project had never solved. Romeo is weak for its size (38 N m at the knee, 26 N m at the
//! ankle, hip yaw at 0.32 rad/s), so its knees are bent only 0.3 rad. Its weight goes onto
//! the left foot, the right foot lifts 5 cm and steps 15 cm ahead, at rest at both ends.
//! Interval counts, durations and the start are mcmotion's choice.
//!
//! `cargo run --release --example romeo_step` writes `out/romeo_step/` (flags after `--`:
//! those of `mcmotion::cli`).

#[path = "common/mod.rs"]
mod common;

use common::frame;
use mcmotion::problem::Problem;
use mcmotion_core::{BaseKind, Model};

/// Romeo on a free-flyer (`examples/robots/romeo/romeo_small.urdf`, 37 dofs).
pub fn romeo() -> Model {
    Model::from_urdf_file(
        common::root().join("examples/robots/romeo/romeo_small.urdf"),
        BaseKind::FreeFlyer,
    )
    .expect("romeo_small.urdf")
}

/// Standing with hips, knees and ankles bent 0.15, 0.3 and 0.15 rad, soles flat on z = 0.
pub fn romeo_standing(m: &Model) -> Vec<f64> {
    let mut q = vec![0.0; m.nv()];
    let mut set = |name: &str, v: f64| q[m.dof_id(name).expect("dof")] = v;
    for leg in ["L", "R"] {
        set(&format!("{leg}HipPitch"), -0.15);
        set(&format!("{leg}KneePitch"), 0.3);
        set(&format!("{leg}AnklePitch"), -0.15);
    }
    let z = frame(m, &q, "l_sole")[2];
    q[2] = -z;
    q
}

/// The `romeo_step` spec.
pub fn romeo_step() -> Problem {
    let m = romeo();
    let q0 = romeo_standing(&m);
    let [lx, ly, _] = frame(&m, &q0, "l_sole");
    let [rx, ry, _] = frame(&m, &q0, "r_sole");
    let mut p = mcmotion::motion! {
        name "romeo_step";
        robot "../examples/robots/romeo/romeo_small.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.7;
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at ({lx}, {ly}, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at ({rx}, {ry}, 0.0);
        contact right_ahead: r_sole on ground, points rectangle(0.16, 0.08),
            at ({rx + 0.15}, {ry}, 0.0);
        phase stand: 0.5..1.5 s, contacts [left_foot, right_foot];
        phase lift: 0.3..1.0 s, contacts [left_foot];
        phase step: 0.3..1.0 s, contacts unchanged;
        phase land: 0.5..1.5 s, contacts [left_foot, right_ahead];
        constraint rest at start of stand;
        constraint rest at end of land;
        constraint frame r_sole at end of lift = (_, _, 0.05);
        cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
    };
    p.initial_keyframes(q0);
    p
}

#[allow(dead_code)]
fn main() {
    let flags = common::flags(&[]);
    let (p, name) = common::apply(romeo_step(), "romeo_step", &flags);
    common::run(&p, &name, &flags);
}
