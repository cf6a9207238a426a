//! Locked joints and left-out subtrees on the public Talos (`examples/robots/talos`): a
//! locked model moves like the full one with those joints held still at their values; a
//! model without a subtree has lost exactly that subtree's mass and names.

use mcmotion_core::dynamics::{center_of_mass, forward_kinematics, rnea};
use mcmotion_core::{BaseKind, Model};
use std::path::PathBuf;

fn talos() -> Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/robots/talos/talos_reduced.urdf");
    Model::from_urdf_file(p, BaseKind::FreeFlyer).unwrap()
}

/// The upper body at Talos's half-sitting values (example-robot-data's `talos.srdf`).
const UPPER: [(&str, f64); 18] = [
    ("torso_1_joint", 0.0),
    ("torso_2_joint", 0.006761),
    ("head_1_joint", 0.0),
    ("head_2_joint", 0.0),
    ("arm_left_1_joint", 0.25847),
    ("arm_left_2_joint", 0.173046),
    ("arm_left_3_joint", -0.0002),
    ("arm_left_4_joint", -0.525366),
    ("arm_left_5_joint", 0.0),
    ("arm_left_6_joint", 0.0),
    ("arm_left_7_joint", 0.1),
    ("arm_right_1_joint", -0.25847),
    ("arm_right_2_joint", -0.173046),
    ("arm_right_3_joint", 0.0002),
    ("arm_right_4_joint", -0.525366),
    ("arm_right_5_joint", 0.0),
    ("arm_right_6_joint", 0.0),
    ("arm_right_7_joint", 0.1),
];

/// A deterministic spread of values in [-a, a].
fn wave(n: usize, a: f64, phase: f64) -> Vec<f64> {
    (0..n).map(|i| a * (1.3 * i as f64 + phase).sin()).collect()
}

#[test]
fn a_locked_model_moves_like_the_full_one_held_at_the_locked_values() {
    let full = talos();
    let locked = full.locked(&UPPER).unwrap();
    assert_eq!(full.nv() - locked.nv(), UPPER.len());
    assert!((locked.total_mass() - full.total_mass()).abs() < 1e-12);
    let names = locked.dof_names();
    // The full model's state: the locked joints at their values and still.
    let (q, qd, qdd) = (
        wave(locked.nv(), 0.4, 0.1),
        wave(locked.nv(), 1.5, 0.7),
        wave(locked.nv(), 3.0, 1.9),
    );
    let embed = |v: &[f64], locked_value: bool| -> Vec<f64> {
        let mut out = vec![0.0; full.nv()];
        for (d, name) in full.dof_names().iter().enumerate() {
            match names.iter().position(|n| n == name) {
                Some(k) => out[d] = v[k],
                None if locked_value => {
                    out[d] = UPPER.iter().find(|(j, _)| j == name).unwrap().1;
                }
                None => {}
            }
        }
        out
    };
    let (qf, qdf, qddf) = (embed(&q, true), embed(&qd, false), embed(&qdd, false));
    let kin_l = forward_kinematics(&locked, &q);
    let kin_f = forward_kinematics(&full, &qf);
    let tau_l = rnea(&locked, &kin_l, &q, &qd, &qdd, &[]).tau;
    let tau_f = rnea(&full, &kin_f, &qf, &qdf, &qddf, &[]).tau;
    for (k, name) in names.iter().enumerate() {
        let d = full.dof_id(name).unwrap();
        assert!(
            (tau_l[k] - tau_f[d]).abs() < 1e-9 * (1.0 + tau_f[d].abs()),
            "{name}: {} against {}",
            tau_l[k],
            tau_f[d]
        );
    }
    // Frames on locked bodies (a hand) stay where the full model puts them, and so the CoM.
    for frame in ["arm_left_7_link", "left_sole_link", "head_2_link"] {
        let (fl, ff) = (
            locked.frame_id(frame).unwrap(),
            full.frame_id(frame).unwrap(),
        );
        let (pl, pf) = (
            kin_l.frame_pose(&locked, fl).1,
            kin_f.frame_pose(&full, ff).1,
        );
        for a in 0..3 {
            assert!((pl.0[a] - pf.0[a]).abs() < 1e-12, "{frame} axis {a}");
        }
    }
    let (cl, cf) = (
        center_of_mass(&locked, &kin_l).0,
        center_of_mass(&full, &kin_f).0,
    );
    for a in 0..3 {
        assert!((cl.0[a] - cf.0[a]).abs() < 1e-12);
    }
    // A locked joint is no dof any more; an unknown or non-finite lock is an error.
    assert!(locked.dof_id("arm_left_1_joint").is_err());
    assert!(full.locked(&[("arm_left_1_jiont", 0.0)]).is_err());
    assert!(full.locked(&[("arm_left_1_joint", f64::NAN)]).is_err());
}

#[test]
fn without_the_upper_body_only_the_legs_are_left() {
    let full = talos();
    let legs = full.without_subtree("torso_1_joint").unwrap();
    assert_eq!(legs.nv(), 6 + 12);
    let upper: f64 = full
        .joints
        .iter()
        .filter(|j| legs.joint_id(&j.name).is_err())
        .map(|j| j.inertia.mass)
        .sum();
    assert!((legs.total_mass() - (full.total_mass() - upper)).abs() < 1e-12);
    assert!(legs.frame_id("arm_left_7_link").is_err() && legs.frame_id("left_sole_link").is_ok());
    assert!(legs.shapes.iter().all(|s| legs.frame_id(&s.link).is_ok()));
    println!(
        "Talos {:.2} kg, without the upper body {:.2} kg",
        full.total_mass(),
        legs.total_mass()
    );
}
