//! URDF reader errors carry `line:column` and name the culprit; what urdfdom ignores is
//! ignored; caps, defaults and the inertia tolerance behave as documented.

use mcmotion_core::{BaseKind, JointKind, Model, ModelError, UrdfOptions};

const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="10" velocity="2"/>"#;

/// A two-link robot, one line per element, with `joint_inner` inside the revolute joint
/// `knee` (line 5 onwards) and `extra` after it (before `</robot>`).
fn robot(joint_inner: &str, extra: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n<link name=\"thigh\"/>\n<link name=\"shin\"/>\n\
         <joint name=\"knee\" type=\"revolute\">\n<parent link=\"thigh\"/>\n<child link=\"shin\"/>\n\
         {joint_inner}\n</joint>\n{extra}\n</robot>\n"
    )
}

/// The strict reader: what the default one loads with a warning is an error here too.
fn load(xml: &str) -> Result<Model, ModelError> {
    Model::from_urdf_str_with(xml, BaseKind::Fixed, UrdfOptions::strict())
}

/// The message of the error `xml` gives, which must be `kind`, start at `line:col` and
/// contain every string of `words`.
fn error(xml: &str, syntax: bool, at: &str, words: &[&str]) -> String {
    let msg = match load(xml) {
        Err(ModelError::Syntax(m)) if syntax => m,
        Err(ModelError::Invalid(m)) if !syntax => m,
        other => panic!(
            "expected a {} error, got {other:?}",
            if syntax { "syntax" } else { "invalid" }
        ),
    };
    assert!(
        msg.starts_with(&format!("<string>:{at}: ")),
        "not at {at}: {msg}"
    );
    for w in words {
        assert!(msg.contains(w), "{w:?} missing from: {msg}");
    }
    msg
}

#[test]
fn syntax_errors_have_positions_and_plain_words() {
    let mismatched = robot(LIMIT, "<link name=\"x\">\n  </joint>");
    let msg = error(&mismatched, true, "11:3", &["</joint>", "<link>"]);
    assert!(!msg.contains("Token") && !msg.contains("Syntax("), "{msg}");
    error(
        &robot("<origin xyz=\"0 0 0/>", ""),
        true,
        "8:1",
        &["closing quote"],
    );
    error(&robot("<origin xyz=0/>", ""), true, "8:13", &["quoted"]);
    error(
        &robot("<origin xyz=\"1\" xyz=\"2\"/>", ""),
        true,
        "8:17",
        &["twice"],
    );
    error(&robot("<!-- never closed", ""), true, "8:1", &["comment"]);
    error(
        &robot("<origin xyz=\"&nbsp;\"/>", ""),
        true,
        "8:9",
        &["`xyz`", "&amp;"],
    );
    let unclosed = "<robot name=\"t\">\n  <link name=\"a\">\n";
    error(unclosed, true, "3:1", &["<link>", "2:3", "not closed"]);
    error("", true, "1:1", &["no <robot>"]);
    error("<robot", true, "1:1", &["not closed"]);
}

#[test]
fn content_around_the_robot_is_read_as_urdfdom_does() {
    let valid = robot(LIMIT, "");
    // tinyxml2 accepts these after the root (urdfdom then reads the first <robot>).
    for trailer in [
        "<gazebo><x y=\"é\"/></gazebo>",
        "</foo>",
        "<!-- é -->\n",
        "<robot name=\"second\"><link name=\"z\"/></robot>",
    ] {
        let model = load(&format!("{valid}{trailer}")).unwrap();
        assert_eq!(
            (model.name.as_str(), model.joints.len()),
            ("t", 1),
            "{trailer}"
        );
    }
    let model = load(&format!("\u{feff}<other/>\n{valid}")).unwrap();
    assert_eq!(model.name, "t");
    // ... and rejects these, as tinyxml2 does; the old tag scanner could panic on them.
    error(
        &format!("{valid}garbage é"),
        true,
        "12:1",
        &["text outside"],
    );
    error(&format!("{valid}<é"), true, "12:1", &[]);
    error(&format!("{valid}<a></b>"), true, "12:4", &["</b>", "<a>"]);
    error(
        &format!("{valid}<joint name=\"knee\">"),
        true,
        "12:20",
        &["not closed"],
    );
}

#[test]
fn urdf_errors_name_the_element_and_its_line() {
    let no_parent = robot(LIMIT, "").replace("<parent link=\"thigh\"/>", "<parent/>");
    error(
        &no_parent,
        false,
        "6:1",
        &["joint `knee`", "<parent>", "`link`"],
    );
    let no_parent = robot(LIMIT, "").replace("<parent link=\"thigh\"/>", "");
    error(
        &no_parent,
        false,
        "5:1",
        &["joint `knee`", "missing element <parent>"],
    );
    let ghost = robot(LIMIT, "").replace("<parent link=\"thigh\"", "<parent link=\"ghost\"");
    error(
        &ghost,
        false,
        "6:1",
        &["joint `knee`", "parent link `ghost`"],
    );
    let no_name = robot(LIMIT, "").replace("<link name=\"shin\"/>", "<link/>");
    error(&no_name, false, "4:1", &["<link> has no attribute `name`"]);
    let unnamed_robot = robot(LIMIT, "").replace(" name=\"t\"", "");
    error(
        &unnamed_robot,
        false,
        "2:1",
        &["<robot> has no attribute `name`"],
    );
    error(
        &robot("", ""),
        false,
        "5:1",
        &["joint `knee`", "no <limit>"],
    );
    let no_velocity = r#"<limit lower="-1" upper="1" effort="1"/>"#;
    error(
        &robot(no_velocity, ""),
        false,
        "8:1",
        &["joint `knee`", "`velocity`"],
    );
    let hinge = robot(LIMIT, "").replace("revolute", "hinge");
    error(
        &hinge,
        false,
        "5:20",
        &["joint `knee`", "unknown type `hinge`"],
    );
    let word = format!(r#"{LIMIT}<origin xyz="0 0 abc"/>"#);
    error(
        &robot(&word, ""),
        false,
        "8:63",
        &["joint `knee`", "<origin>", "\"abc\""],
    );
    let short = format!(r#"{LIMIT}<axis xyz="0 1"/>"#);
    error(
        &robot(&short, ""),
        false,
        "8:61",
        &["joint `knee`", "<axis>", "3 numbers"],
    );
    let dup = robot(LIMIT, "<link name=\"thigh\"/>");
    error(&dup, false, "10:1", &["duplicate link name `thigh`"]);
    let mimic = format!(r#"{LIMIT}<mimic joint="nobody"/>"#);
    error(
        &robot(&mimic, ""),
        false,
        "8:55",
        &["joint `knee`", "`nobody`"],
    );
    let crossed = r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#;
    error(
        &robot(crossed, ""),
        false,
        "8:1",
        &["joint `knee`", "above upper"],
    );
}

#[test]
fn columns_count_characters_and_files_give_their_path() {
    let xml = "<robot name=\"é\">\n<link name=\"日本\"><inertial><mass value=\"x\"/></inertial></link>\n</robot>";
    error(xml, false, "2:33", &["link `日本`", "\"x\""]);
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("positions.urdf");
    std::fs::write(&path, robot("", "")).unwrap();
    match Model::from_urdf_file(&path, BaseKind::Fixed) {
        Err(ModelError::Invalid(msg)) => {
            assert!(
                msg.starts_with(&format!("{}:5:1: joint `knee`", path.display())),
                "{msg}"
            )
        }
        other => panic!("expected an Invalid error, got {other:?}"),
    }
}

fn inertial(mass: &str, inertia: &str) -> String {
    format!(
        "<link name=\"body\"><inertial><mass value=\"{mass}\"/><inertia {inertia}/></inertial></link>\n\
         <joint name=\"weld\" type=\"fixed\"><parent link=\"shin\"/><child link=\"body\"/></joint>"
    )
}

const DIAG: &str = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1""#;

#[test]
fn magnitudes_are_capped() {
    let heavy = robot(LIMIT, &inertial("1e308", DIAG));
    error(&heavy, false, "10:35", &["link `body`", "mass", "beyond"]);
    let overflow = robot(LIMIT, &inertial("1e400", DIAG));
    error(
        &overflow,
        false,
        "10:35",
        &["link `body`", "mass inf", "non-finite"],
    );
    let spin = robot(
        LIMIT,
        &inertial("1", &DIAG.replace("iyy=\"1\"", "iyy=\"1e7\"")),
    );
    error(&spin, false, "10:79", &["link `body`", "iyy", "beyond"]);
    let far = format!(r#"{LIMIT}<origin xyz="0 0 1e4"/>"#);
    error(
        &robot(&far, ""),
        false,
        "8:63",
        &["joint `knee`", "origin xyz", "beyond"],
    );
    let big_box =
        r#"<link name="body"><visual><geometry><box size="1 1 1e9"/></geometry></visual></link>"#;
    let big_box = format!("{big_box}\n{}", inertial("1", DIAG).lines().nth(1).unwrap());
    error(
        &robot(LIMIT, &big_box),
        false,
        "10:42",
        &["link `body`", "size", "beyond"],
    );
    let axis = format!(r#"{LIMIT}<axis xyz="1e300 0 0"/>"#);
    error(&robot(&axis, ""), false, "8:61", &["joint `knee`", "axis"]);
}

#[test]
fn huge_limits_mean_no_limit() {
    let placeholder = r#"<limit lower="-1e16" upper="1e16" effort="1e16" velocity="inf"/>"#;
    let l = load(&robot(placeholder, "")).unwrap().joints[0].limits;
    assert_eq!(
        [l.lower, l.upper, l.velocity, l.effort],
        [
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::INFINITY,
            f64::INFINITY
        ]
    );
    let one_sided = r#"<limit lower="-1e9" upper="2" effort="1e6" velocity="3"/>"#;
    let l = load(&robot(one_sided, "")).unwrap().joints[0].limits;
    assert_eq!(
        [l.lower, l.upper, l.velocity, l.effort],
        [f64::NEG_INFINITY, 2.0, 3.0, 1e6]
    );
    let absurd = r#"<limit lower="1e9" upper="1e10" effort="1" velocity="1"/>"#;
    error(
        &robot(absurd, ""),
        false,
        "8:8",
        &["joint `knee`", "lower limit", "beyond"],
    );
    // An explicit all-zero <limit> is not a missing one.
    let zero = r#"<limit effort="0" velocity="0"/>"#;
    let l = load(&robot(zero, "")).unwrap().joints[0].limits;
    assert_eq!([l.lower, l.upper, l.velocity, l.effort], [0.0; 4]);
}

#[test]
fn inertia_round_off_is_accepted_indefinite_is_not() {
    // iCub's `ixz="2.4e-35"` on an otherwise zero tensor: eigenvalues ±2.4e-35.
    let icub = r#"ixx="0" ixy="0" ixz="2.4e-35" iyy="0" iyz="0" izz="0""#;
    load(&robot(LIMIT, &inertial("0.1", icub))).unwrap();
    // A rounded thin rod: smallest eigenvalue -1e-7 of 1 (relative 1e-7 < 1e-6).
    let rod = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="-1e-7""#;
    load(&robot(LIMIT, &inertial("1", rod))).unwrap();
    let indefinite = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="-1e-5""#;
    error(
        &robot(LIMIT, &inertial("1", indefinite)),
        false,
        "10:55",
        &["link `body`", "positive semi-definite"],
    );
    let tiny = r#"ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="-1e-11""#;
    error(
        &robot(LIMIT, &inertial("1", tiny)),
        false,
        "10:55",
        &["link `body`", "positive semi-definite"],
    );
}

#[test]
fn what_dynamics_does_not_use_is_ignored() {
    let extras = r#"<material name="skin"><texture/></material>
<material name="red"><color rgba="1 0 0 1"/></material>
<gazebo reference="shin"><mu1>é</mu1></gazebo>
<transmission name="t"><joint name="knee"><hardwareInterface/></joint></transmission>
<link name="body" unknown="1"><visual><geometry><cone/></geometry></visual>
<visual><geometry><mesh filename="package://x/y.stl"/></geometry><material name="red"/></visual>
<collision><origin xyz="0 0 0.5"/><geometry><sphere radius="0.1"/></geometry></collision></link>
<joint name="weld" type="fixed"><parent link="shin"/><child link="body"/><axis xyz="0 0 0"/></joint>"#;
    let inner = format!(
        r#"{LIMIT}<calibration rising="0"/><dynamics damping="0.1"/><mimic joint="weld"/>"#
    );
    let model = load(&robot(&inner, extras)).unwrap();
    let knee = &model.joints[0];
    // Missing <axis> is x, missing origin identity, mimic factors 1 and 0.
    assert!(
        matches!(knee.kind, JointKind::Revolute { axis, .. } if axis == nalgebra::Vector3::x())
    );
    assert_eq!(knee.placement.trans, nalgebra::Vector3::zeros());
    let mimic = knee.mimic.as_ref().unwrap();
    assert_eq!((mimic.multiplier, mimic.offset), (1.0, 0.0));
    // The cone is skipped; the mesh keeps its default scale and the named colour.
    assert_eq!(model.shapes.len(), 2, "{:?}", model.shapes);
    assert_eq!(model.shapes[0].rgba, Some([1.0, 0.0, 0.0, 1.0]));
    assert_eq!(model.shapes[1].origin.trans.z, 0.5);
}

#[test]
fn malformed_attributes_are_errors_anywhere() {
    let deep = "<link name=\"x\"><visual><geometry><box size=\"1 1 1\"><a><b c=d/></a></box></geometry></visual></link>";
    error(&robot(LIMIT, deep), true, "10:60", &["quoted"]);
    error(
        &format!("{}<gazebo a=\"1\" a=\"2\"/>", robot(LIMIT, "")),
        true,
        "12:15",
        &["twice"],
    );
}
