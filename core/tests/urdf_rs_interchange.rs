//! `Model::from_urdf_robot` (feature `urdf-rs`): a robot read by urdf-rs gives the model the
//! own reader gives from the same file (masses, inertias, joint axes, placements and limits,
//! frames, shapes), for every robot in the repository that both read; what the model cannot
//! take is refused with the joint or link named.

use mcmotion_core::model::Source;
use mcmotion_core::{BaseKind, Model, UrdfOptions};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every URDF under the repository's robot folders and the shared reference robots.
fn urdfs() -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut dirs = vec![
        repo().join("examples/robots"),
        repo().join("tests/data/robots"),
        repo().join("../shared/reference/robots"),
    ];
    while let Some(d) = dirs.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "urdf") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The model without where it came from (the two paths name their source differently).
fn bare(mut m: Model) -> (Model, usize) {
    let warnings = m.source.warnings.len();
    m.source = Source::default();
    (m, warnings)
}

fn both(path: &Path, base: BaseKind) -> Option<((Model, usize), (Model, usize))> {
    let own = Model::from_urdf_file(path, base).ok()?;
    let robot = urdf_rs::read_file(path).ok()?;
    let other = Model::from_urdf_robot(&robot, base).unwrap_or_else(|e| {
        panic!(
            "{}: the own reader loads it, urdf-rs's path: {e}",
            path.display()
        )
    });
    Some((bare(own), bare(other)))
}

#[test]
fn every_robot_both_read_gives_the_same_model() {
    let mut compared = Vec::new();
    for path in urdfs() {
        for base in [BaseKind::FreeFlyer, BaseKind::Fixed] {
            let Some(((a, wa), (b, wb))) = both(&path, base) else {
                continue;
            };
            assert_eq!(wa, wb, "{}: warnings", path.display());
            assert_eq!(a.joints.len(), b.joints.len(), "{}", path.display());
            // Field by field first, for a message that says where they differ.
            for (ja, jb) in a.joints.iter().zip(&b.joints) {
                assert_eq!(ja, jb, "{}: joint `{}`", path.display(), ja.name);
            }
            assert_eq!(a.root_inertia, b.root_inertia, "{}", path.display());
            assert_eq!(a.frames, b.frames, "{}", path.display());
            assert_eq!(a.shapes, b.shapes, "{}", path.display());
            assert_eq!(a, b, "{}", path.display());
        }
        compared.push(path.file_name().unwrap().to_string_lossy().to_string());
    }
    compared.dedup();
    // The humanoids, the arm, the pendulum, the Tiagos (warned inertias) and Romeo.
    for name in [
        "hrp2c.urdf",
        "talos_reduced.urdf",
        "ur5_robot.urdf",
        "tiago.urdf",
        "romeo_laas_small.urdf",
    ] {
        assert!(
            compared.iter().any(|c| c == name),
            "{name} not compared: {compared:?}"
        );
    }
}

#[test]
fn the_lenience_options_apply_on_the_urdf_rs_path_too() {
    let path = repo().join("tests/data/robots/tiago/tiago.urdf");
    let robot = urdf_rs::read_file(&path).unwrap();
    let warned = Model::from_urdf_robot(&robot, BaseKind::Fixed).unwrap();
    assert!(
        warned
            .source
            .warnings
            .iter()
            .any(|w| w.starts_with("urdf_rs::Robot `tiago`: link `")),
        "{:?}",
        warned.source.warnings
    );
    let e =
        Model::from_urdf_robot_with(&robot, BaseKind::Fixed, UrdfOptions::strict()).unwrap_err();
    assert!(e.to_string().contains("not positive semi-definite"), "{e}");
}

fn arm(joint: &str) -> String {
    format!(
        r#"<robot name="arm">
  <link name="base"/>
  <link name="tip"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  {joint}
</robot>"#
    )
}

#[test]
fn what_the_model_cannot_take_is_refused_with_the_joint_named() {
    for (joint, says) in [
        (
            r#"<joint name="j" type="floating"><parent link="base"/><child link="tip"/></joint>"#,
            "joint `j`: type `floating` is not supported",
        ),
        (
            r#"<joint name="j" type="revolute"><parent link="base"/><child link="nowhere"/><limit effort="1" velocity="1"/></joint>"#,
            "child link `nowhere` does not exist",
        ),
    ] {
        let robot = urdf_rs::read_from_string(&arm(joint)).unwrap();
        let e = Model::from_urdf_robot(&robot, BaseKind::Fixed)
            .unwrap_err()
            .to_string();
        assert!(e.contains("urdf_rs::Robot `arm`: joint `j`: "), "{e}");
        assert!(e.contains(says), "{e}");
    }
    // A continuous joint without <limit> is unbounded, as the own reader reads it.
    let j = r#"<joint name="j" type="continuous"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/></joint>"#;
    let robot = urdf_rs::read_from_string(&arm(j)).unwrap();
    let (a, _) = bare(Model::from_urdf_robot(&robot, BaseKind::Fixed).unwrap());
    let (b, _) = bare(Model::from_urdf_str(&arm(j), BaseKind::Fixed).unwrap());
    assert_eq!(a, b);
    assert!(a.joints[0].limits.effort.is_infinite());
    // A revolute joint without <limit> reads as an explicit zero one (urdf-rs gives both the
    // same limits), which the own reader keeps too.
    let zero = r#"<joint name="j" type="revolute"><parent link="base"/><child link="tip"/><limit lower="0" upper="0" effort="0" velocity="0"/></joint>"#;
    let none =
        r#"<joint name="j" type="revolute"><parent link="base"/><child link="tip"/></joint>"#;
    let robot = urdf_rs::read_from_string(&arm(none)).unwrap();
    let (a, _) = bare(Model::from_urdf_robot(&robot, BaseKind::Fixed).unwrap());
    let (b, _) = bare(Model::from_urdf_str(&arm(zero), BaseKind::Fixed).unwrap());
    assert_eq!(a, b);
    assert!(Model::from_urdf_str(&arm(none), BaseKind::Fixed).is_err());
}
