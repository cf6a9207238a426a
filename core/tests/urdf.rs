//! URDF reader against Pinocchio 4.1.0 reference data (see `tests/data/README.md`).

use crate::support;

use mcmotion_core::model::{Frame, JointKind};
use mcmotion_core::{BaseKind, Model, Placement};
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::Path;

const TOL: f64 = 1e-12;

fn vec3(v: &Value) -> Vector3<f64> {
    Vector3::from_iterator((0..3).map(|i| v[i].as_f64().expect("number")))
}

fn mat3(v: &Value) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| v[r][c].as_f64().expect("number"))
}

fn close(what: &str, a: f64, b: f64, tol: f64) {
    let ok = a == b || (a - b).abs() <= tol * (1.0 + b.abs());
    assert!(ok, "{what}: {a} vs reference {b}");
}

fn close_slice(what: &str, a: &[f64], b: &[f64]) {
    for (x, y) in a.iter().zip(b) {
        close(what, *x, *y, TOL);
    }
}

fn check_placement(what: &str, p: &Placement, reference: &Value) {
    close_slice(
        &format!("{what} translation"),
        p.trans.as_slice(),
        vec3(&reference["translation"]).as_slice(),
    );
    close_slice(
        &format!("{what} rotation"),
        p.rot.as_slice(),
        mat3(&reference["rotation"]).as_slice(),
    );
}

/// Name of the joint that moves body `b`, as Pinocchio names it.
fn body_joint_name(model: &Model, b: usize) -> String {
    match (b, model.base) {
        (0, BaseKind::Fixed) => "universe".into(),
        (0, BaseKind::FreeFlyer) => "root_joint".into(),
        _ => model.joints[b - 1].name.clone(),
    }
}

fn check_inertia(what: &str, ours: &mcmotion_core::Inertia, reference: &Value) {
    close(
        &format!("{what} mass"),
        ours.mass,
        reference["mass"].as_f64().unwrap(),
        TOL,
    );
    close_slice(
        &format!("{what} com"),
        ours.com.as_slice(),
        vec3(&reference["lever"]).as_slice(),
    );
    close_slice(
        &format!("{what} rotational inertia"),
        ours.rot.as_slice(),
        mat3(&reference["rotational_inertia_at_com"]).as_slice(),
    );
}

/// Reads the reference `json` (its `urdf` field is relative to it) and checks the model built
/// from that URDF joint by joint and frame by frame.
fn check_against_reference(json: &Path) {
    let text = std::fs::read_to_string(json).unwrap_or_else(|e| panic!("{}: {e}", json.display()));
    let r: Value = serde_json::from_str(&text).unwrap();
    let base = match r["base"].as_str().unwrap() {
        "fixed" => BaseKind::Fixed,
        "freeflyer" => BaseKind::FreeFlyer,
        other => panic!("unknown base {other}"),
    };
    let urdf = json.parent().unwrap().join(r["urdf"].as_str().unwrap());
    let model = Model::from_urdf_file(&urdf, base).unwrap_or_else(|e| panic!("{e}"));
    let rm = &r["model"];
    let ctx = json.display();

    assert_eq!(model.nv() as u64, rm["nv"].as_u64().unwrap(), "{ctx}: nv");
    assert_eq!(
        model.root_link,
        rm["root_link"].as_str().unwrap(),
        "{ctx}: root link"
    );
    close(
        "total mass",
        model.total_mass(),
        rm["total_mass"].as_f64().unwrap(),
        TOL,
    );

    let ref_names: BTreeSet<&str> = rm["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .filter(|&n| n != "root_joint")
        .collect();
    let names: BTreeSet<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names.len(),
        model.joints.len(),
        "{ctx}: duplicate joint names"
    );
    assert_eq!(names, ref_names, "{ctx}: moving joint names");

    for rj in rm["joints"].as_array().unwrap() {
        let name = rj["name"].as_str().unwrap();
        if rj["kind"] == "free_flyer" {
            check_inertia(
                &format!("{ctx} root body"),
                &model.root_inertia,
                &rj["inertia"],
            );
            continue;
        }
        let i = model.joint_id(name).unwrap();
        let j = &model.joints[i];
        let what = format!("{ctx} joint {name}");
        assert_eq!(
            body_joint_name(&model, j.parent),
            rj["parent"].as_str().unwrap(),
            "{what}: parent"
        );
        check_placement(&what, &j.placement, &rj["placement"]);
        let JointKind::Revolute {
            axis,
            continuous: false,
        } = j.kind
        else {
            panic!("{what}: expected a revolute joint, got {:?}", j.kind);
        };
        close_slice(
            &format!("{what} axis"),
            axis.as_slice(),
            vec3(&rj["axis"]).as_slice(),
        );
        check_inertia(&what, &j.inertia, &rj["inertia"]);
        let limit = |key: &str| rj[key][0].as_f64().unwrap();
        close(
            &format!("{what} lower"),
            j.limits.lower,
            limit("lower"),
            0.0,
        );
        close(
            &format!("{what} upper"),
            j.limits.upper,
            limit("upper"),
            0.0,
        );
        close(
            &format!("{what} velocity"),
            j.limits.velocity,
            limit("velocity_limit"),
            0.0,
        );
        close(
            &format!("{what} effort"),
            j.limits.effort,
            limit("effort_limit"),
            0.0,
        );
        assert_eq!(j.idx_v, base.ndof() + i, "{what}: idx_v");
        assert_eq!(
            j.child_link,
            model
                .frames
                .iter()
                .find(|f| f.is_link && f.body == i + 1 && f.placement == Placement::identity())
                .unwrap()
                .name,
            "{what}: child link frame"
        );
    }

    let links: Vec<&Frame> = model.frames.iter().filter(|f| f.is_link).collect();
    let ref_frames = rm["body_frames"].as_array().unwrap();
    assert_eq!(
        links.len(),
        ref_frames.len(),
        "{ctx}: number of link frames"
    );
    for rf in ref_frames {
        let name = rf["name"].as_str().unwrap();
        let f = links
            .iter()
            .find(|f| f.name == name)
            .unwrap_or_else(|| panic!("{ctx}: no frame {name}"));
        let what = format!("{ctx} frame {name}");
        assert_eq!(
            body_joint_name(&model, f.body),
            rf["parent_joint"].as_str().unwrap(),
            "{what}: body"
        );
        check_placement(&what, &f.placement, &rf["placement"]);
    }
    // Every joint is a frame too; a moving joint's is its body's frame.
    let joint_frames = model.frames.iter().filter(|f| !f.is_link).count();
    assert_eq!(model.frames.len(), links.len() + joint_frames);
    for (i, j) in model.joints.iter().enumerate() {
        let f = &model.frames[model.frame_id(&j.name).unwrap()];
        assert_eq!(
            (f.body, f.placement, f.is_link),
            (i + 1, Placement::identity(), false),
            "{ctx}: joint frame {}",
            j.name
        );
    }
}

fn check_robot(dir: &Path, robot: &str) {
    for base in ["fixed", "freeflyer"] {
        check_against_reference(&dir.join(format!("{robot}_{base}.json")));
    }
}

#[test]
fn ur5_matches_pinocchio() {
    check_robot(&support::test_data_dir(), "ur5");
}

#[test]
fn double_pendulum_matches_pinocchio() {
    check_robot(&support::test_data_dir(), "double_pendulum");
}

macro_rules! shared_robot_tests {
    ($($test:ident => $robot:literal),* $(,)?) => {$(
        #[test]
        fn $test() {
            if let Some(dir) = support::shared_reference_dir() {
                check_robot(&dir, $robot);
            }
        }
    )*};
}

shared_robot_tests! {
    shared_talos_full_v2_matches_pinocchio => "talos_full_v2",
    shared_talos_reduced_matches_pinocchio => "talos_reduced",
    shared_romeo_matches_pinocchio => "romeo",
    shared_romeo_small_matches_pinocchio => "romeo_small",
    shared_ur5_matches_pinocchio => "ur5",
    shared_double_pendulum_matches_pinocchio => "double_pendulum",
}
