//! URDF reader on small inline inputs: the accepted corner cases give the documented model.

use mcmotion_core::model::Mimic;
use mcmotion_core::{BaseKind, JointKind, Limits, Model};
use nalgebra::{Matrix3, Vector3};

fn robot(body: &str) -> Model {
    let xml = format!(r#"<robot name="t">{body}</robot>"#);
    Model::from_urdf_str(&xml, BaseKind::FreeFlyer).unwrap_or_else(|e| panic!("{e}"))
}

fn mass_link(name: &str, mass: f64, com: &str) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{com}"/><mass value="{mass}"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial></link>"#
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, inner: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>{inner}</joint>"#
    )
}

#[test]
fn joint_kinds_axes_and_limits() {
    let lim = r#"<limit lower="-0.5" upper="0.25" effort="7" velocity="3"/>"#;
    let m = robot(
        &[
            mass_link("base", 1.0, "0 0 0"),
            mass_link("a", 1.0, "0 0 0"),
            mass_link("b", 1.0, "0 0 0"),
            mass_link("c", 1.0, "0 0 0"),
            mass_link("d", 1.0, "0 0 0"),
            joint(
                "rev",
                "revolute",
                "base",
                "a",
                &format!(r#"<axis xyz="0 3 4"/>{lim}"#),
            ),
            joint("cont", "continuous", "a", "b", ""),
            joint("cont_lim", "continuous", "b", "c", lim),
            joint(
                "pri",
                "prismatic",
                "c",
                "d",
                &format!(r#"<axis xyz="0 0 -2"/>{lim}"#),
            ),
        ]
        .concat(),
    );
    let kinds: Vec<JointKind> = m.joints.iter().map(|j| j.kind).collect();
    let rev = |x: f64, y: f64, z: f64, continuous| JointKind::Revolute {
        axis: Vector3::new(x, y, z),
        continuous,
    };
    assert_eq!(kinds[0], rev(0.0, 0.6, 0.8, false));
    // No <axis>: the URDF default 1 0 0.
    assert_eq!(kinds[1], rev(1.0, 0.0, 0.0, true));
    assert_eq!(
        kinds[3],
        JointKind::Prismatic {
            axis: Vector3::new(0.0, 0.0, -1.0)
        }
    );
    let given = Limits {
        lower: -0.5,
        upper: 0.25,
        velocity: 3.0,
        effort: 7.0,
    };
    assert_eq!(m.joints[0].limits, given);
    assert_eq!(m.joints[1].limits, Limits::unbounded());
    assert_eq!(
        m.joints[2].limits,
        Limits {
            velocity: 3.0,
            effort: 7.0,
            ..Limits::unbounded()
        }
    );
    assert_eq!(m.joints[3].limits, given);
    assert_eq!(m.gravity, Vector3::new(0.0, 0.0, -9.81));
    assert_eq!(m.nv(), 10);
}

#[test]
fn explicit_all_zero_limit_is_accepted() {
    // The double pendulum's limits: must not be read as a missing <limit>.
    let zero = r#"<limit lower="0" upper="0" effort="0" velocity="0"/>"#;
    let m = robot(
        &[
            mass_link("a", 1.0, "0 0 0"),
            mass_link("b", 1.0, "0 0 0"),
            joint("j", "revolute", "a", "b", zero),
        ]
        .concat(),
    );
    assert_eq!(
        m.joints[0].limits,
        Limits {
            lower: 0.0,
            upper: 0.0,
            velocity: 0.0,
            effort: 0.0
        }
    );
}

#[test]
fn depth_first_order_in_document_order() {
    let lim = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    let links: String = ["r", "a", "a2", "b", "b2"]
        .iter()
        .map(|n| mass_link(n, 1.0, "0 0 0"))
        .collect();
    let m = robot(&format!(
        "{links}{}{}{}{}",
        joint("jb", "revolute", "r", "b", lim),
        joint("ja2", "revolute", "a", "a2", lim),
        joint("ja", "revolute", "r", "a", lim),
        joint("jb2", "revolute", "b", "b2", lim),
    ));
    let order: Vec<(&str, usize, usize)> = m
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j.parent, j.idx_v))
        .collect();
    assert_eq!(
        order,
        [("jb", 0, 6), ("jb2", 1, 7), ("ja", 0, 8), ("ja2", 3, 9)]
    );
    assert_eq!(m.joints[1].child_link, "b2");
}

#[test]
fn fixed_joints_are_merged_and_framed() {
    // base -j (revolute, +1 x)-> arm -tip_joint (fixed, +2 z, yaw 90 deg)-> tip
    let lim = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    let m = robot(
        &[
            mass_link("base", 1.0, "0 0 0"),
            mass_link("arm", 1.0, "0 0 0"),
            mass_link("tip", 3.0, "1 0 0"),
            joint(
                "j",
                "revolute",
                "base",
                "arm",
                &format!(r#"<origin xyz="1 0 0"/>{lim}"#),
            ),
            joint(
                "tip_joint",
                "fixed",
                "arm",
                "tip",
                r#"<origin xyz="0 0 2" rpy="0 0 1.5707963267948966"/>"#,
            ),
        ]
        .concat(),
    );
    assert_eq!(m.joints.len(), 1);
    let inertia = m.joints[0].inertia;
    assert_eq!(inertia.mass, 4.0);
    // tip's com (1 0 0) maps to (0 1 2) in arm; mass-weighted with arm's (0 0 0).
    assert!((inertia.com - Vector3::new(0.0, 0.75, 1.5)).norm() < 1e-15);
    let tip = &m.frames[m.frame_id("tip").unwrap()];
    let tip_joint = &m.frames[m.frame_id("tip_joint").unwrap()];
    assert_eq!(
        (tip.body, tip.is_link, tip_joint.body, tip_joint.is_link),
        (1, true, 1, false)
    );
    assert_eq!(tip.placement, tip_joint.placement);
    assert!((tip.placement.trans - Vector3::new(0.0, 0.0, 2.0)).norm() < 1e-15);
    let rz = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    assert!((tip.placement.rot - rz).norm() < 1e-15);
    // tip's diag(1,2,3) rotated by yaw 90 is diag(2,1,3); plus Steiner terms about the new com:
    // diag(6.75, 6, 6.75) with yz = -1.5.
    let d_arm = Vector3::new(0.0, -0.75, -1.5);
    let d_tip = Vector3::new(0.0, 0.25, 0.5);
    let steiner =
        |m: f64, d: Vector3<f64>| (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * m;
    let expect = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0))
        + Matrix3::from_diagonal(&Vector3::new(2.0, 1.0, 3.0))
        + steiner(1.0, d_arm)
        + steiner(3.0, d_tip);
    assert!((inertia.rot - expect).norm() < 1e-12, "{}", inertia.rot);
    assert_eq!(m.root_inertia.mass, 1.0);
    assert_eq!(m.total_mass(), 5.0);
}

#[test]
fn mimic_is_recorded_not_enforced() {
    let lim = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    let m = robot(
        &[
            mass_link("r", 1.0, "0 0 0"),
            mass_link("a", 1.0, "0 0 0"),
            mass_link("b", 1.0, "0 0 0"),
            joint("lead", "revolute", "r", "a", lim),
            joint(
                "follow",
                "revolute",
                "r",
                "b",
                &format!(r#"{lim}<mimic joint="lead" multiplier="-2" offset="0.5"/>"#),
            ),
        ]
        .concat(),
    );
    assert_eq!(m.joints[0].mimic, None);
    let mimic = Mimic {
        joint: "lead".into(),
        multiplier: -2.0,
        offset: 0.5,
    };
    assert_eq!(m.joints[1].mimic, Some(mimic));
    assert_eq!(m.nv(), 8, "the mimicking joint keeps its own dof");
}

#[test]
fn massless_links_keep_their_rotational_inertia() {
    // As Pinocchio's inertia sum does; `Inertia::merged` alone would drop it.
    let m = robot(
        &[
            mass_link("base", 0.0, "0 0 0"),
            mass_link("sensor", 0.0, "0 0 0"),
            joint("mount", "fixed", "base", "sensor", ""),
        ]
        .concat(),
    );
    assert_eq!(m.root_inertia.mass, 0.0);
    assert_eq!(
        m.root_inertia.rot,
        Matrix3::from_diagonal(&Vector3::new(2.0, 4.0, 6.0))
    );
}
