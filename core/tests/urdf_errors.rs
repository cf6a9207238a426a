//! URDF reader on small inline inputs: every rejected input names its culprit.

use mcmotion_core::{BaseKind, Model, ModelError, UrdfOptions};

const INERTIAL: &str = r#"<inertial><origin xyz="0 0 0.1"/><mass value="2"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial>"#;
const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="10" velocity="2"/>"#;

fn link(name: &str) -> String {
    format!(r#"<link name="{name}">{INERTIAL}</link>"#)
}

/// A joint `name` of `kind` from `parent` to `child`, with extra XML inside.
fn joint(name: &str, kind: &str, parent: &str, child: &str, inner: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>{inner}</joint>"#
    )
}

fn robot(parts: &[String]) -> String {
    format!(
        r#"<?xml version="1.0"?><robot name="t">{}</robot>"#,
        parts.concat()
    )
}

/// A chain `base -> j1 (revolute, with `inner`) -> arm`.
fn one_joint(inner: &str) -> String {
    robot(&[
        link("base"),
        link("arm"),
        joint("j1", "revolute", "base", "arm", inner),
    ])
}

/// The message of the `Invalid` error `xml` must produce with the strict reader (which also
/// refuses what the default one loads with a warning); it must mention every word of `names`.
fn invalid(xml: &str, names: &[&str]) -> String {
    match Model::from_urdf_str_with(xml, BaseKind::Fixed, UrdfOptions::strict()) {
        Err(ModelError::Invalid(msg)) => {
            for name in names {
                assert!(
                    msg.contains(&format!("`{name}`")),
                    "`{name}` not named in: {msg}"
                );
            }
            msg
        }
        other => panic!("expected an Invalid error, got {other:?}"),
    }
}

#[test]
fn dangling_parent_and_child_links() {
    let parent = robot(&[
        link("base"),
        link("arm"),
        joint("j1", "fixed", "ghost", "arm", ""),
    ]);
    assert!(invalid(&parent, &["j1", "ghost"]).contains("parent link"));
    let child = robot(&[link("base"), joint("j1", "fixed", "base", "ghost", "")]);
    assert!(invalid(&child, &["j1", "ghost"]).contains("child link"));
}

#[test]
fn link_with_two_parents() {
    let xml = robot(&[
        link("a"),
        link("b"),
        link("c"),
        joint("ja", "fixed", "a", "c", ""),
        joint("jb", "fixed", "b", "c", ""),
    ]);
    assert!(invalid(&xml, &["c", "ja", "jb"]).contains("two parent joints"));
}

#[test]
fn cycle_beside_a_root() {
    let xml = robot(&[
        link("root"),
        link("a"),
        link("b"),
        joint("jab", "fixed", "a", "b", ""),
        joint("jba", "fixed", "b", "a", ""),
    ]);
    let msg = invalid(&xml, &["a", "b", "jab", "jba", "root"]);
    assert!(msg.contains("kinematic cycle"), "{msg}");
}

#[test]
fn no_root_at_all() {
    let xml = robot(&[
        link("a"),
        link("b"),
        joint("jab", "fixed", "a", "b", ""),
        joint("jba", "fixed", "b", "a", ""),
    ]);
    let msg = invalid(&xml, &["a", "b", "jab", "jba"]);
    assert!(
        msg.contains("no root link") && msg.contains("cycle"),
        "{msg}"
    );
    let self_loop = robot(&[link("a"), joint("jaa", "fixed", "a", "a", "")]);
    invalid(&self_loop, &["a", "jaa"]);
    invalid(&robot(&[]), &[]);
}

#[test]
fn two_roots_are_listed() {
    let xml = robot(&[
        link("r1"),
        link("r2"),
        link("x"),
        joint("j", "fixed", "r1", "x", ""),
    ]);
    let msg = invalid(&xml, &["r1", "r2"]);
    assert!(
        msg.contains("2 root links") && !msg.contains("`x`"),
        "{msg}"
    );
}

#[test]
fn duplicate_names() {
    let links = robot(&[link("a"), link("a")]);
    assert!(invalid(&links, &["a"]).contains("duplicate link"));
    let joints = robot(&[
        link("a"),
        link("b"),
        link("c"),
        joint("j", "fixed", "a", "b", ""),
        joint("j", "fixed", "b", "c", ""),
    ]);
    assert!(invalid(&joints, &["j"]).contains("duplicate joint"));
}

fn with_inertial(mass: &str, inertia: &str, origin: &str) -> String {
    let arm = format!(
        r#"<link name="arm"><inertial><origin {origin}/><mass value="{mass}"/><inertia {inertia}/></inertial></link>"#
    );
    robot(&[
        link("base"),
        arm,
        joint("j1", "revolute", "base", "arm", LIMIT),
    ])
}

const DIAG: &str = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1""#;

#[test]
fn bad_mass() {
    assert!(invalid(&with_inertial("-1", DIAG, ""), &["arm"]).contains("negative mass"));
    assert!(invalid(&with_inertial("nan", DIAG, ""), &["arm"]).contains("non-finite"));
}

#[test]
fn bad_inertia_tensor() {
    let indefinite = r#"ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1""#;
    let msg = invalid(&with_inertial("1", indefinite, ""), &["arm"]);
    assert!(msg.contains("not positive semi-definite"), "{msg}");
    let nan = r#"ixx="nan" ixy="0" ixz="0" iyy="1" iyz="0" izz="1""#;
    assert!(invalid(&with_inertial("1", nan, ""), &["arm"]).contains("non-finite"));
    let origin = r#"xyz="0 inf 0""#;
    assert!(invalid(&with_inertial("1", DIAG, origin), &["arm"]).contains("origin"));
}

#[test]
fn non_finite_joint_origin_and_axis() {
    for origin in [r#"xyz="0 nan 0""#, r#"rpy="0 0 inf""#] {
        let msg = invalid(&one_joint(&format!("<origin {origin}/>{LIMIT}")), &["j1"]);
        assert!(msg.contains("origin"), "{msg}");
    }
    let msg = invalid(
        &one_joint(&format!(r#"<axis xyz="nan 0 1"/>{LIMIT}"#)),
        &["j1"],
    );
    assert!(msg.contains("axis"), "{msg}");
}

#[test]
fn zero_axis() {
    let msg = invalid(
        &one_joint(&format!(r#"<axis xyz="0 0 0"/>{LIMIT}"#)),
        &["j1"],
    );
    assert!(msg.contains("axis is zero"), "{msg}");
    // A fixed joint's axis is unused, so a zero one is fine there (common in the wild).
    let fixed = robot(&[
        link("a"),
        link("b"),
        joint("f", "fixed", "a", "b", r#"<axis xyz="0 0 0"/>"#),
    ]);
    Model::from_urdf_str(&fixed, BaseKind::Fixed).unwrap();
}

#[test]
fn revolute_and_prismatic_need_a_limit() {
    assert!(invalid(&one_joint(""), &["j1"]).contains("no <limit>"));
    let prismatic = robot(&[
        link("base"),
        link("arm"),
        joint("p", "prismatic", "base", "arm", ""),
    ]);
    invalid(&prismatic, &["p"]);
}

#[test]
fn bad_limits() {
    let crossed = r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#;
    assert!(invalid(&one_joint(crossed), &["j1"]).contains("above upper"));
    let velocity = r#"<limit lower="-1" upper="1" effort="1" velocity="-1"/>"#;
    assert!(invalid(&one_joint(velocity), &["j1"]).contains("negative velocity"));
    let effort = r#"<limit lower="-1" upper="1" effort="-1" velocity="1"/>"#;
    assert!(invalid(&one_joint(effort), &["j1"]).contains("negative effort"));
    let nan = r#"<limit lower="nan" upper="1" effort="1" velocity="1"/>"#;
    assert!(invalid(&one_joint(nan), &["j1"]).contains("NaN"));
}

#[test]
fn unsupported_joint_types() {
    for kind in ["floating", "planar"] {
        let xml = robot(&[
            link("base"),
            link("arm"),
            joint("odd", kind, "base", "arm", LIMIT),
        ]);
        assert!(invalid(&xml, &["odd"]).contains("not supported"));
    }
}

#[test]
fn mimic_of_unknown_joint() {
    let xml = one_joint(&format!(r#"{LIMIT}<mimic joint="nobody"/>"#));
    invalid(&xml, &["j1", "nobody"]);
}

#[test]
fn malformed_xml_is_a_syntax_error() {
    for xml in [
        "<robot name=\"t\"><link name=\"a\"></robot>",
        "",
        "not xml at all",
    ] {
        match Model::from_urdf_str(xml, BaseKind::Fixed) {
            Err(ModelError::Syntax(msg)) => assert!(msg.starts_with("<string>:1:"), "{msg}"),
            other => panic!("{xml:?}: expected a Syntax error, got {other:?}"),
        }
    }
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("broken.urdf");
    std::fs::write(&path, "<robot name=\"t\"><link name=\"a\">").unwrap();
    match Model::from_urdf_file(&path, BaseKind::Fixed) {
        Err(ModelError::Syntax(msg)) => assert!(msg.contains("broken.urdf"), "{msg}"),
        other => panic!("expected a Syntax error, got {other:?}"),
    }
}

#[test]
fn invalid_file_error_names_the_path() {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("no_limit.urdf");
    std::fs::write(&path, one_joint("")).unwrap();
    match Model::from_urdf_file(&path, BaseKind::Fixed) {
        Err(ModelError::Invalid(msg)) => {
            assert!(msg.contains("no_limit.urdf") && msg.contains("`j1`"))
        }
        other => panic!("expected an Invalid error, got {other:?}"),
    }
}

#[test]
fn missing_file_is_an_io_error() {
    match Model::from_urdf_file("/nonexistent/robot.urdf", BaseKind::Fixed) {
        Err(ModelError::Io { path, .. }) => assert_eq!(path, "/nonexistent/robot.urdf"),
        other => panic!("expected an Io error, got {other:?}"),
    }
}

#[test]
fn missing_package_mesh_is_ignored() {
    let visual = r#"<link name="arm"><visual><geometry><mesh filename="package://nowhere/meshes/arm.stl" scale="1 1 1"/></geometry></visual>
        <collision><geometry><mesh filename="/no/such/file.dae"/></geometry></collision></link>"#;
    let xml = robot(&[
        link("base"),
        visual.to_string(),
        joint("j1", "revolute", "base", "arm", LIMIT),
    ]);
    let model = Model::from_urdf_str(&xml, BaseKind::Fixed).unwrap();
    assert_eq!(model.joints.len(), 1);
    assert_eq!(model.joints[0].inertia.mass, 0.0);
}
