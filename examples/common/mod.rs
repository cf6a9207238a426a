//! What the examples share beside their specs: the HRP-2-class humanoid and its standing
//! posture, Talos's legs and half-sitting (where the specs put the feet), the repository
//! root, and small helpers of the programs that solve several examples (`benchmark`,
//! `robustness`, ...). Each example's `motion!` spec is in the example's own file; its run is
//! `mcmotion::cli`.
#![allow(dead_code)]

use mcmotion::output::MotionRecord;
use mcmotion::problem::Problem;
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::{BaseKind, Model};
use std::path::{Path, PathBuf};

/// Repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The HRP-2-class humanoid (`examples/robots/hrp2c.urdf`, 36 dofs with the free-flyer).
pub fn hrp2c() -> Model {
    Model::from_urdf_file(
        root().join("examples/robots/hrp2c.urdf"),
        BaseKind::FreeFlyer,
    )
    .expect("hrp2c.urdf")
}

/// Standing with knees slightly bent, arms a little apart, soles flat on z = 0.
pub fn standing(m: &Model) -> Vec<f64> {
    let mut q = vec![0.0; m.nv()];
    let mut set = |name: &str, v: f64| q[m.dof_id(name).expect("dof")] = v;
    for leg in ["LLEG", "RLEG"] {
        set(&format!("{leg}_JOINT2"), -0.35);
        set(&format!("{leg}_JOINT3"), 0.7);
        set(&format!("{leg}_JOINT4"), -0.35);
    }
    set("LARM_JOINT1", 0.15);
    set("RARM_JOINT1", -0.15);
    set("LARM_JOINT3", -0.3);
    set("RARM_JOINT3", -0.3);
    let z = frame(m, &q, "l_sole")[2];
    q[2] = -z;
    q
}

/// Talos without its upper body (Crocoddyl's legs-only model, 48.7 kg): example-robot-data's
/// `talos_reduced.urdf` with the subtree from `torso_1_joint` left out. Its legs are the
/// locked model's legs, so it also says where the locked model's feet stand.
pub fn talos_legs() -> Model {
    talos_reduced()
        .without_subtree("torso_1_joint")
        .expect("talos_reduced.urdf, with a torso")
}

/// The reduced Talos of example-robot-data, whole (32 joints, 90.3 kg).
pub fn talos_reduced() -> Model {
    Model::from_urdf_file(
        root().join("examples/robots/talos/talos_reduced.urdf"),
        BaseKind::FreeFlyer,
    )
    .expect("talos_reduced.urdf")
}

/// Half-sitting of Talos's legs (example-robot-data's `talos.srdf`), the soles on z = 0;
/// on any Talos model that has the legs (the other joints at 0).
pub fn talos_half_sitting(m: &Model) -> Vec<f64> {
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
    q[2] = -frame(m, &q, "left_sole_link")[2];
    q
}

/// Half-sitting of a Talos model with arms (example-robot-data's `talos.srdf`): the legs of
/// [`talos_half_sitting`], the arms and the torso's pitch; the other joints at 0.
pub fn talos_half_sitting_with_arms(m: &Model) -> Vec<f64> {
    let mut q = talos_half_sitting(m);
    for (side, s) in [("left", 1.0), ("right", -1.0)] {
        for (k, v) in [
            (1, 0.25847 * s),
            (2, 0.173046 * s),
            (3, -0.0002 * s),
            (4, -0.525366),
            (7, 0.1),
        ] {
            q[m.dof_id(&format!("arm_{side}_{k}_joint"))
                .expect("an arm joint")] = v;
        }
    }
    q[m.dof_id("torso_2_joint").expect("the torso")] = 0.006761;
    q
}

/// World position of a frame at posture `q`.
pub fn frame(m: &Model, q: &[f64], name: &str) -> [f64; 3] {
    let kin = forward_kinematics(m, q);
    let p = kin.frame_pose(m, m.frame_id(name).expect("frame")).1.re();
    [p.x, p.y, p.z]
}

/// Flags for a run into the repository's `out/` (unless `--out` says otherwise), with the
/// program's own flags `extra`.
pub fn flags(extra: &[mcmotion::cli::Extra]) -> mcmotion::cli::Flags {
    let mut f = mcmotion::cli::Flags::from_env(extra);
    if f.out == Path::new("out") {
        f.out = root().join("out");
    }
    f
}

/// [`mcmotion::cli::run`], exiting with a message on failure.
pub fn run(p: &Problem, name: &str, flags: &mcmotion::cli::Flags) -> mcmotion::cli::Run {
    mcmotion::cli::run(p, name, flags).unwrap_or_else(|e| {
        eprintln!("{name}: {e}");
        std::process::exit(2)
    })
}

/// `flags.apply`, exiting with the usage on a flag that does not fit the problem.
pub fn apply(p: Problem, name: &str, flags: &mcmotion::cli::Flags) -> (Problem, String) {
    flags.apply(p, name).unwrap_or_else(|e| e.exit())
}

/// `p` with the interval counts mcmotion chooses for it written in, so that a start built on
/// its transcription (a jittered one) fits the problem that is solved.
pub fn with_chosen_intervals(p: &Problem) -> Problem {
    let mut p = p.clone();
    match mcmotion::nlp::intervals::with_intervals(&p) {
        Ok(q) => p.phases = q.phases,
        Err(e) => {
            eprintln!("{}: {e}", p.name);
            std::process::exit(2);
        }
    }
    p
}

/// Smallest and largest D2 F_z over the record's samples, in percent of the weight m g.
pub fn fz_range_percent(rec: &MotionRecord, model: &Model) -> (f64, f64) {
    let w = model.total_mass() * model.gravity.norm();
    rec.samples
        .iter()
        .filter_map(|s| s.d2.map(|d| 100.0 * d[5] / w))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
}
