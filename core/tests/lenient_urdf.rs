//! Defects that Pinocchio loads load here too, with a warning naming the link or joint
//! (`UrdfOptions`); refused or repaired on request. The fixtures are example-robot-data
//! 6.0.0's files, verbatim (`tests/data/robots/{tiago,romeo}/`, with their notices).

use mcmotion_core::model::{MissingMimic, NonPhysicalInertia};
use mcmotion_core::JointKind;
use mcmotion_core::{BaseKind, Model, ModelError, UrdfOptions};
use std::path::PathBuf;

fn fixture(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data/robots")
        .join(rel)
}

fn with(options: UrdfOptions, rel: &str) -> Result<Model, ModelError> {
    Model::from_urdf_file_with(fixture(rel), BaseKind::FreeFlyer, options)
}

fn nearest() -> UrdfOptions {
    UrdfOptions {
        non_physical_inertia: NonPhysicalInertia::Nearest,
        ..UrdfOptions::default()
    }
}

#[test]
fn robots_with_a_non_physical_inertia_load_with_a_warning_naming_the_link() {
    let antennas = ["base_antenna_left_link", "base_antenna_right_link"];
    for (rel, links) in [
        ("tiago/tiago.urdf", &antennas[..]),
        ("tiago/tiago_dual.urdf", &antennas),
        ("tiago/tiago_no_hand.urdf", &antennas),
        (
            "romeo/romeo_laas_small.urdf",
            &["body", "LHipPitch_link", "RHipPitch_link"],
        ),
    ] {
        let m = with(UrdfOptions::default(), rel).unwrap();
        let w = &m.source.warnings;
        assert_eq!(w.len(), links.len(), "{rel}: {w:#?}");
        for (w, link) in w.iter().zip(links) {
            assert!(w.contains(&format!("link `{link}` <inertial>")), "{w}");
            assert!(w.contains("not positive semi-definite") && w.contains("kept as written"));
        }
        // `path:line:column:` first, as in an error.
        assert!(
            w[0].starts_with(&fixture(rel).display().to_string()),
            "{}",
            w[0]
        );
        // Refused on request, with the same message.
        match with(UrdfOptions::strict(), rel) {
            Err(ModelError::Invalid(msg)) => {
                assert!(msg.contains("not positive semi-definite"), "{msg}")
            }
            other => panic!("{rel}: {other:?}"),
        }
        // Repaired on request: every inertia positive semi-definite, masses unchanged.
        let r = with(nearest(), rel).unwrap();
        assert_eq!(r.source.warnings.len(), w.len());
        assert!(r
            .source
            .warnings
            .iter()
            .all(|w| w.contains("replaced by the nearest")));
        assert_eq!(r.total_mass(), m.total_mass());
        assert_ne!(inertias(&r), inertias(&m), "{rel}");
        assert_eq!((r.nv(), r.frames.len()), (m.nv(), m.frames.len()));
    }
}

/// Every body's mass properties.
fn inertias(m: &Model) -> Vec<mcmotion_core::Inertia> {
    std::iter::once(m.root_inertia)
        .chain(m.joints.iter().map(|j| j.inertia))
        .collect()
}

/// A base and one revolute link `arm` whose inertia is `ixx ixy ...`, and `inner` in the joint.
fn arm(tensor: &str, inner: &str) -> String {
    format!(
        r#"<?xml version="1.0"?><robot name="t"><link name="base"/>
<link name="arm"><inertial><mass value="2"/><inertia {tensor}/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
<limit lower="-1" upper="1" effort="10" velocity="2"/>{inner}</joint></robot>"#
    )
}

#[test]
fn the_nearest_physical_inertia_clips_the_negative_eigenvalue_only() {
    // Eigenvalues 3, -1, 1 about the axes (1, 1, 0)/sqrt 2, (1, -1, 0)/sqrt 2, z.
    let xml = arm(r#"ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1""#, "");
    let kept = Model::from_urdf_str(&xml, BaseKind::Fixed).unwrap();
    let w = &kept.source.warnings[0];
    assert!(w.starts_with("<string>:2:54: link `arm` <inertial>"), "{w}");
    let e = kept.joints[0].inertia.rot.symmetric_eigenvalues();
    assert!((e.min() + 1.0).abs() < 1e-12, "{e}");
    let r = Model::from_urdf_str_with(&xml, BaseKind::Fixed, nearest()).unwrap();
    let i = r.joints[0].inertia.rot;
    // (3 + 0)/2 on the diagonal of x and y, 3/2 off it, z untouched.
    let want = nalgebra::Matrix3::new(1.5, 1.5, 0.0, 1.5, 1.5, 0.0, 0.0, 0.0, 1.0);
    assert!((i - want).amax() < 1e-12, "{i}");
    assert_eq!(r.joints[0].inertia.mass, 2.0);
    assert!(Model::from_urdf_str_with(&xml, BaseKind::Fixed, UrdfOptions::strict()).is_err());
}

#[test]
fn a_mimic_of_a_missing_joint_is_dropped_with_a_warning_or_refused() {
    let xml = arm(
        r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1""#,
        r#"<mimic joint="nobody" multiplier="2"/>"#,
    );
    let m = Model::from_urdf_str(&xml, BaseKind::Fixed).unwrap();
    assert!(m.joints[0].mimic.is_none());
    assert!(matches!(m.joints[0].kind, JointKind::Revolute { .. }));
    assert_eq!(m.source.warnings.len(), 1);
    let w = &m.source.warnings[0];
    assert!(
        w.starts_with("<string>:4:55: joint `j1`: mimics joint `nobody`, which does not exist"),
        "{w}"
    );
    let refuse = UrdfOptions {
        missing_mimic: MissingMimic::Refuse,
        ..UrdfOptions::default()
    };
    match Model::from_urdf_str_with(&xml, BaseKind::Fixed, refuse) {
        Err(ModelError::Invalid(msg)) => assert!(msg.contains("`nobody`"), "{msg}"),
        other => panic!("{other:?}"),
    }
}
