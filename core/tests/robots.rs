//! The project's own robot models: `examples/robots/hrp2c.urdf` (HRP-2-class humanoid) and
//! `tests/data/robots/biped.urdf` (small test biped). Structure, mass, standing geometry,
//! left-right symmetry, joint limits and the dynamics identities on them.
#![allow(clippy::needless_range_loop)]

use mcmotion_core::dynamics::{
    center_of_mass, crba, forward_kinematics, nonlinear_effects, rnea, Kinematics, PointForce,
};
use mcmotion_core::spatial::Vec3;
use mcmotion_core::{BaseKind, Inertia, JointKind, Model};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use std::path::PathBuf;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn repo_path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(rel)
}

const HRP2C: &str = "examples/robots/hrp2c.urdf";
const BIPED: &str = "tests/data/robots/biped.urdf";

fn load(rel: &str) -> Model {
    Model::from_urdf_file(repo_path(rel), BaseKind::FreeFlyer)
        .unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// What a test needs to know about one robot beyond its URDF.
struct Robot {
    model: Model,
    /// Half length (x) and half width (y) of the sole rectangle centred on `l_sole`/`r_sole`.
    sole_half: (f64, f64),
}

impl Robot {
    fn hrp2c() -> Robot {
        Robot {
            model: load(HRP2C),
            sole_half: (0.115, 0.07),
        }
    }
    fn biped() -> Robot {
        Robot {
            model: load(BIPED),
            sole_half: (0.08, 0.04),
        }
    }
    fn both() -> [Robot; 2] {
        [Robot::hrp2c(), Robot::biped()]
    }
    fn name(&self) -> &str {
        &self.model.name
    }
    /// The four sole corners of `sole` in its own frame (the contact points).
    fn corners(&self) -> [Vector3<f64>; 4] {
        let (a, b) = self.sole_half;
        [
            Vector3::new(a, b, 0.0),
            Vector3::new(a, -b, 0.0),
            Vector3::new(-a, -b, 0.0),
            Vector3::new(-a, b, 0.0),
        ]
    }
}

/// World pose (rotation, position) of a named frame at `q`.
fn frame(model: &Model, q: &[f64], name: &str) -> (Matrix3<f64>, Vector3<f64>) {
    let kin = forward_kinematics(model, q);
    let id = model.frame_id(name).unwrap();
    let (r, p) = kin.frame_pose(model, id);
    (r.re(), p.re())
}

/// q = 0 except the base height, chosen so that both soles are at z = 0.
fn standing(model: &Model) -> Vec<f64> {
    let mut q = vec![0.0; model.nv()];
    let (_, sole) = frame(model, &q, "l_sole");
    q[2] = -sole.z;
    q
}

/// Deterministic xorshift64* generator.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    /// A configuration inside the joint limits, base anywhere near the origin.
    fn config(&mut self, model: &Model) -> Vec<f64> {
        let mut q: Vec<f64> = (0..6).map(|_| self.uniform(-0.8, 0.8)).collect();
        q.extend(
            model
                .joints
                .iter()
                .map(|j| self.uniform(j.limits.lower, j.limits.upper)),
        );
        q
    }
    fn vector(&mut self, n: usize, amp: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-amp, amp)).collect()
    }
}

fn assert_close(what: &str, a: f64, b: f64, tol: f64) {
    assert!(
        (a - b).abs() <= tol,
        "{what}: {a} vs {b} (diff {:e}, tol {tol:e})",
        (a - b).abs()
    );
}

fn unit(kind: &JointKind) -> Vector3<f64> {
    match kind {
        JointKind::Revolute { axis, .. } => *axis,
        JointKind::Prismatic { axis } => panic!("unexpected prismatic joint along {axis:?}"),
    }
}

const X: [f64; 3] = [1.0, 0.0, 0.0];
const Y: [f64; 3] = [0.0, 1.0, 0.0];
const Z: [f64; 3] = [0.0, 0.0, 1.0];

/// HRP-2's joint names and the axis each must have (yaw z, roll x, pitch y; gripper x).
fn hrp2c_expected_joints() -> Vec<(String, [f64; 3])> {
    let mut v = Vec::new();
    for side in ["L", "R"] {
        for (i, a) in [Z, X, Y, Y, Y, X].into_iter().enumerate() {
            v.push((format!("{side}LEG_JOINT{i}"), a));
        }
        for (i, a) in [Y, X, Z, Y, Z, Y].into_iter().enumerate() {
            v.push((format!("{side}ARM_JOINT{i}"), a));
        }
        v.push((format!("{side}HAND_JOINT0"), X));
    }
    v.push(("CHEST_JOINT0".into(), Z));
    v.push(("CHEST_JOINT1".into(), Y));
    v.push(("HEAD_JOINT0".into(), Z));
    v.push(("HEAD_JOINT1".into(), Y));
    v
}

fn biped_expected_joints() -> Vec<(String, [f64; 3])> {
    let mut v = Vec::new();
    for side in ["l", "r"] {
        for (n, a) in [
            ("hip_roll", X),
            ("hip_pitch", Y),
            ("knee", Y),
            ("ankle_pitch", Y),
            ("ankle_roll", X),
        ] {
            v.push((format!("{side}_{n}"), a));
        }
    }
    v
}

fn check_structure(
    model: &Model,
    root: &str,
    nv: usize,
    expected: &[(String, [f64; 3])],
    frames: &[&str],
) {
    assert_eq!(model.root_link, root);
    assert_eq!(model.base, BaseKind::FreeFlyer);
    assert_eq!(model.nv(), nv, "{}: nv", model.name);
    assert_eq!(model.joints.len(), expected.len(), "{}: joints", model.name);
    let mut names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    let mut want: Vec<&str> = expected.iter().map(|(n, _)| n.as_str()).collect();
    names.sort_unstable();
    want.sort_unstable();
    assert_eq!(names, want, "{}: joint names", model.name);
    for (name, axis) in expected {
        let j = &model.joints[model.joint_id(name).unwrap()];
        assert!(
            matches!(
                j.kind,
                JointKind::Revolute {
                    continuous: false,
                    ..
                }
            ),
            "{name}: not a revolute joint"
        );
        // At q = 0 every joint frame is parallel to the world, so the axis is a world axis.
        assert!(
            (j.placement.rot - Matrix3::identity()).norm() < 1e-15,
            "{name}: joint frame is rotated"
        );
        assert_eq!(unit(&j.kind), Vector3::from(*axis), "{name}: axis");
    }
    for f in frames {
        let id = model.frame_id(f).unwrap();
        assert!(model.frames[id].is_link, "{f} must be a link frame");
    }
}

#[test]
fn hrp2c_has_30_joints_with_hrp2_names_and_axes() {
    let m = Robot::hrp2c().model;
    check_structure(
        &m,
        "waist",
        36,
        &hrp2c_expected_joints(),
        &["l_sole", "r_sole", "l_hand_tip", "r_hand_tip", "head_top"],
    );
}

#[test]
fn biped_has_10_joints_and_two_soles() {
    let m = Robot::biped().model;
    check_structure(
        &m,
        "torso",
        16,
        &biped_expected_joints(),
        &["l_sole", "r_sole"],
    );
}

#[test]
fn total_masses() {
    for (r, expected) in Robot::both().iter().zip([58.0, 20.0]) {
        let m = r.model.total_mass();
        assert!((m - expected).abs() <= 1.0, "{}: mass {m}", r.name());
        let (_, com_mass) =
            center_of_mass(&r.model, &forward_kinematics(&r.model, &standing(&r.model)));
        assert_close("CoM mass", com_mass, m, 1e-12);
        // No body is massless: every moving link carries a motor or a structure.
        for j in &r.model.joints {
            assert!(
                j.inertia.mass >= 0.05,
                "{}: body of {} has mass {}",
                r.name(),
                j.name,
                j.inertia.mass
            );
        }
    }
}

/// Principal moments positive and obeying the triangle inequality (a physical rigid body).
fn check_physical(what: &str, i: &Inertia) {
    assert!(i.mass > 0.0, "{what}: mass {}", i.mass);
    assert!(
        (i.rot - i.rot.transpose()).norm() < 1e-15,
        "{what}: not symmetric"
    );
    let e = i.rot.symmetric_eigenvalues();
    let (a, b, c) = (e[0], e[1], e[2]);
    assert!(e.min() > 0.0, "{what}: eigenvalues {e:?}");
    let tol = 1e-9 * e.max();
    assert!(
        a <= b + c + tol && b <= a + c + tol && c <= a + b + tol,
        "{what}: triangle inequality fails for {e:?}"
    );
}

#[test]
fn every_body_has_physical_inertia() {
    for r in Robot::both() {
        check_physical(&format!("{} root", r.name()), &r.model.root_inertia);
        for j in &r.model.joints {
            check_physical(&format!("{} body of {}", r.name(), j.name), &j.inertia);
        }
    }
}

#[test]
fn hrp2c_standing_height_and_flat_soles() {
    let m = Robot::hrp2c().model;
    let q = standing(&m);
    let (rl, l) = frame(&m, &q, "l_sole");
    let (rr, r) = frame(&m, &q, "r_sole");
    let (_, top) = frame(&m, &q, "head_top");
    for (name, rot, p) in [("l_sole", rl, l), ("r_sole", rr, r)] {
        assert_close(&format!("{name} z"), p.z, 0.0, 1e-12);
        assert!(
            (rot - Matrix3::identity()).norm() < 1e-12,
            "{name} is not flat, x forward"
        );
    }
    let height = top.z - l.z;
    assert!((1.50..=1.58).contains(&height), "standing height {height}");
    // The root frame is above the hips, and the hands hang below them.
    let (_, hip) = frame(&m, &q, "LLEG_JOINT2");
    assert!(q[2] > hip.z + 0.05, "waist {} vs hip {}", q[2], hip.z);
    let (_, hand) = frame(&m, &q, "l_hand_tip");
    assert!(hand.z > 0.4 && hand.z < hip.z, "hand tip height {}", hand.z);
}

/// Whether `p` (x, y) is inside the convex hull of `pts` (monotone chain).
fn inside_hull(p: (f64, f64), pts: &[(f64, f64)]) -> (bool, f64) {
    let mut s = pts.to_vec();
    s.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(s.iter())
        } else {
            Box::new(s.iter().rev())
        };
        for &pt in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], pt) <= 0.0
            {
                hull.pop();
            }
            hull.push(pt);
        }
        hull.pop();
    }
    // Counter-clockwise hull: inside when left of every edge; report the smallest margin.
    let mut margin = f64::INFINITY;
    for k in 0..hull.len() {
        let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        margin = margin.min(cross(a, b, p) / len);
    }
    (margin > 0.0, margin)
}

#[test]
fn com_height_and_support_polygon_at_standing() {
    for (r, (lo, hi)) in Robot::both().iter().zip([(0.70, 0.80), (0.40, 0.55)]) {
        let m = &r.model;
        let q = standing(m);
        let kin = forward_kinematics(m, &q);
        let com = center_of_mass(m, &kin).0.re();
        assert!(
            (lo..=hi).contains(&com.z),
            "{}: CoM height {}",
            r.name(),
            com.z
        );
        let mut corners = Vec::new();
        let mut y_range = Vec::new();
        for sole in ["l_sole", "r_sole"] {
            let (rot, p) = frame(m, &q, sole);
            let ys: Vec<f64> = r.corners().iter().map(|c| (rot * c + p).y).collect();
            y_range.push((
                ys.iter().cloned().fold(f64::INFINITY, f64::min),
                ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            ));
            corners.extend(r.corners().iter().map(|c| {
                let w = rot * c + p;
                (w.x, w.y)
            }));
        }
        // The feet do not overlap: the left sole is entirely on the left of the right one.
        assert!(
            y_range[0].0 > y_range[1].1,
            "{}: soles overlap {y_range:?}",
            r.name()
        );
        let (inside, margin) = inside_hull((com.x, com.y), &corners);
        assert!(
            inside && margin > 0.05,
            "{}: CoM {com:?} margin {margin}",
            r.name()
        );
        assert_close("CoM y", com.y, 0.0, 1e-12);
    }
}

const SIDES: [(&str, &str); 4] = [
    ("LLEG", "RLEG"),
    ("LARM", "RARM"),
    ("LHAND", "RHAND"),
    ("l_", "r_"),
];

/// The right-side name of a left-side frame, if the name is a left-side one.
fn mirror_name(name: &str) -> Option<String> {
    SIDES
        .iter()
        .find_map(|(l, r)| name.strip_prefix(l).map(|rest| format!("{r}{rest}")))
}

/// The name on the other side (left <-> right); centre-line names map to themselves.
fn other_side(name: &str) -> String {
    SIDES
        .iter()
        .find_map(|(l, r)| {
            name.strip_prefix(l)
                .map(|rest| format!("{r}{rest}"))
                .or_else(|| name.strip_prefix(r).map(|rest| format!("{l}{rest}")))
        })
        .unwrap_or_else(|| name.to_string())
}

fn is_right(name: &str) -> bool {
    SIDES.iter().any(|(_, r)| name.starts_with(r))
}

#[test]
fn left_right_mirror_symmetry() {
    let s = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    let mut rng = Rng(0x5eed_0001);
    for r in Robot::both() {
        let m = &r.model;
        // At q = 0 the root frame is the world frame and the sagittal plane is y = 0.
        let q = vec![0.0; m.nv()];
        let kin = forward_kinematics(m, &q);
        let (mut left, mut right) = (0, 0);
        for f in &m.frames {
            if is_right(&f.name) {
                right += 1;
            }
            let Some(rname) = mirror_name(&f.name) else {
                continue;
            };
            left += 1;
            let (rl, pl) = kin.frame_pose(m, m.frame_id(&f.name).unwrap());
            let (rr, pr) = kin.frame_pose(m, m.frame_id(&rname).unwrap());
            let (rl, pl, rr, pr) = (rl.re(), pl.re(), rr.re(), pr.re());
            assert!(
                (s * pl - pr).norm() < 1e-12,
                "{}: {} {pl:?} vs {rname} {pr:?}",
                r.name(),
                f.name
            );
            assert!(
                (s * rl * s - rr).norm() < 1e-12,
                "{}: {} rotation",
                r.name(),
                f.name
            );
            assert!(
                pl.y > 0.0,
                "{}: left frame {} at y = {}",
                r.name(),
                f.name,
                pl.y
            );
        }
        assert_eq!(left, right, "{}: unpaired side frames", r.name());
        assert!(left >= 10, "{}: only {left} left frames", r.name());

        for (i, j) in m.joints.iter().enumerate() {
            let b = i + 1;
            let com_world = kin.point(b, &j.inertia.com).re();
            let Some(rname) = mirror_name(&j.name) else {
                if !is_right(&j.name) {
                    // Centre-line bodies have their CoM on the sagittal plane.
                    assert_close(&format!("{} CoM y", j.name), com_world.y, 0.0, 1e-12);
                }
                continue;
            };
            let k = m.joint_id(&rname).unwrap();
            let jr = &m.joints[k];
            assert_eq!(
                j.inertia.mass,
                jr.inertia.mass,
                "{}: mass of {}",
                r.name(),
                j.name
            );
            let com_r = kin.point(k + 1, &jr.inertia.com).re();
            assert!(
                (s * com_world - com_r).norm() < 1e-12,
                "{}: CoM of {}",
                r.name(),
                j.name
            );
            let (ri, rr) = (kin.rot[b].re(), kin.rot[k + 1].re());
            let il = ri * j.inertia.rot * ri.transpose();
            let ir = rr * jr.inertia.rot * rr.transpose();
            assert!(
                (s * il * s - ir).norm() < 1e-12,
                "{}: inertia of {}",
                r.name(),
                j.name
            );
            // Mirrored limits: pitch (y) angles map to themselves, roll and yaw to minus.
            let (ll, lr) = (j.limits, jr.limits);
            let (lo, hi) = if unit(&j.kind).y != 0.0 {
                (ll.lower, ll.upper)
            } else {
                (-ll.upper, -ll.lower)
            };
            assert_close(&format!("{rname} lower"), lr.lower, lo, 1e-12);
            assert_close(&format!("{rname} upper"), lr.upper, hi, 1e-12);
            assert_eq!(
                (ll.velocity, ll.effort),
                (lr.velocity, lr.effort),
                "{rname}"
            );
        }
        assert_close("root CoM y", m.root_inertia.com.y, 0.0, 1e-12);

        // Dynamic check of the same symmetry: mirrored motions need mirrored torques.
        let n = m.nv();
        let q = rng.config(m);
        let qd = rng.vector(n, 1.0);
        let qdd = rng.vector(n, 2.0);
        let mirror = |v: &[f64]| -> Vec<f64> {
            // Base: x, -y, z, -roll, pitch, -yaw; joints: swap sides, negate roll/yaw.
            let mut w = vec![v[0], -v[1], v[2], -v[3], v[4], -v[5]];
            w.extend(m.joints.iter().map(|j| {
                let k = m.joint_id(&other_side(&j.name)).unwrap();
                let sign = if unit(&j.kind).y != 0.0 { 1.0 } else { -1.0 };
                sign * v[m.joints[k].idx_v]
            }));
            w
        };
        let tau = rnea(m, &forward_kinematics(m, &q), &q, &qd, &qdd, &[]).tau;
        let (qm, qdm, qddm) = (mirror(&q), mirror(&qd), mirror(&qdd));
        let tau_m = rnea(m, &forward_kinematics(m, &qm), &qm, &qdm, &qddm, &[]).tau;
        let tau_mirrored = mirror(&tau);
        // Base rotational rows are conjugate to Euler rates: only the joint rows are compared.
        for i in 6..n {
            assert_close(
                &format!("{} mirrored tau[{i}]", r.name()),
                tau_m[i],
                tau_mirrored[i],
                1e-9 * (1.0 + tau[i].abs()),
            );
        }
    }
}

#[test]
fn joint_limits_are_parsed_and_plausible() {
    for r in Robot::both() {
        let path = repo_path(if r.name() == "hrp2c" { HRP2C } else { BIPED });
        let revolute = revolute_limits(&std::fs::read_to_string(&path).unwrap());
        assert_eq!(revolute.len(), r.model.joints.len());
        for (name, expected) in revolute {
            let l = r.model.joints[r.model.joint_id(&name).unwrap()].limits;
            assert_eq!([l.lower, l.upper, l.velocity, l.effort], expected, "{name}");
            assert!(
                l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper,
                "{}: {l:?}",
                name
            );
            assert!(
                l.lower <= 0.0 && 0.0 <= l.upper,
                "{}: q = 0 outside {l:?}",
                name
            );
            assert!(
                (1.0..=10.0).contains(&l.velocity),
                "{}: velocity {}",
                name,
                l.velocity
            );
            assert!(
                (5.0..=250.0).contains(&l.effort),
                "{}: effort {}",
                name,
                l.effort
            );
        }
    }
    // Spot values of the hrp2c table in examples/robots/README.md.
    let m = Robot::hrp2c().model;
    let lim = |n: &str| m.joints[m.joint_id(n).unwrap()].limits;
    assert_close("knee lower", lim("LLEG_JOINT3").lower, 0.0, 1e-6);
    assert_close("knee upper", lim("LLEG_JOINT3").upper, 150.0 * DEG, 1e-6);
    assert_close(
        "hip pitch lower",
        lim("RLEG_JOINT2").lower,
        -125.0 * DEG,
        1e-6,
    );
    assert_close(
        "right hip roll upper",
        lim("RLEG_JOINT1").upper,
        20.0 * DEG,
        1e-6,
    );
    assert_close("elbow lower", lim("LARM_JOINT3").lower, -135.0 * DEG, 1e-6);
    assert_eq!(lim("LLEG_JOINT2").effort, 200.0);
    assert_eq!(lim("HEAD_JOINT0").effort, 10.0);
}

#[test]
fn hrp2c_joint_senses() {
    let m = Robot::hrp2c().model;
    let at = |name: &str, v: f64, f: &str| {
        let mut q = vec![0.0; m.nv()];
        q[m.dof_id(name).unwrap()] = v;
        frame(&m, &q, f).1
    };
    let z = vec![0.0; m.nv()];
    let sole0 = frame(&m, &z, "l_sole").1;
    // Knee flexion (positive) moves the foot back and up; hip flexion (negative) forward.
    let knee = at("LLEG_JOINT3", 1.0, "l_sole");
    assert!(
        knee.x < sole0.x - 0.2 && knee.z > sole0.z + 0.1,
        "knee {knee:?}"
    );
    let hip = at("LLEG_JOINT2", -1.0, "l_sole");
    assert!(hip.x > sole0.x + 0.4, "hip flexion {hip:?}");
    // Positive left hip roll is abduction (foot outwards); the right one mirrors it.
    assert!(at("LLEG_JOINT1", 0.3, "l_sole").y > sole0.y + 0.1);
    assert!(at("RLEG_JOINT1", -0.3, "r_sole").y < -sole0.y - 0.1);
    // Shoulder pitch -90 deg raises the arm forward; the elbow's negative range flexes it.
    let hand0 = frame(&m, &z, "l_hand_tip").1;
    let shoulder = frame(&m, &z, "LARM_JOINT0").1;
    let raised = at("LARM_JOINT0", -90.0 * DEG, "l_hand_tip");
    assert!(
        raised.x > shoulder.x + 0.5 && (raised.z - shoulder.z).abs() < 0.01,
        "arm forward {raised:?}"
    );
    let elbow = at("LARM_JOINT3", -90.0 * DEG, "l_hand_tip");
    assert!(elbow.x > hand0.x + 0.3, "elbow {elbow:?}");
    // Positive chest pitch bends forward.
    assert!(at("CHEST_JOINT1", 0.5, "head_top").x > 0.2);
}

#[test]
fn inverse_dynamics_equals_mass_matrix_times_qdd_plus_h() {
    let mut rng = Rng(0x0bad_cafe_1234_5678);
    for r in Robot::both() {
        let m = &r.model;
        let n = m.nv();
        for _ in 0..5 {
            let q = rng.config(m);
            let qd = rng.vector(n, 2.0);
            let qdd = rng.vector(n, 5.0);
            let kin = forward_kinematics(m, &q);
            let tau = rnea(m, &kin, &q, &qd, &qdd, &[]).tau;
            let mm = crba(m, &kin, &q);
            let h = nonlinear_effects(m, &kin, &q, &qd);
            let scale = 1.0 + tau.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            for i in 0..n {
                let mq: f64 = (0..n).map(|k| mm[i][k] * qdd[k]).sum();
                assert_close(
                    &format!("{} tau[{i}]", r.name()),
                    tau[i],
                    mq + h[i],
                    1e-10 * scale,
                );
            }
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let mut rng = Rng(0x1357_9bdf_2468_ace0);
    for r in Robot::both() {
        let m = &r.model;
        let n = m.nv();
        let mut configs = vec![standing(m)];
        configs.extend((0..4).map(|_| rng.config(m)));
        for q in configs {
            let mm = crba(m, &forward_kinematics(m, &q), &q);
            let mat = DMatrix::from_fn(n, n, |i, k| mm[i][k]);
            assert!(
                (&mat - mat.transpose()).amax() < 1e-12,
                "{}: M not symmetric",
                r.name()
            );
            let eig = mat.clone().symmetric_eigenvalues();
            assert!(
                eig.min() > 1e-6,
                "{}: smallest eigenvalue {}",
                r.name(),
                eig.min()
            );
            assert!(mat.cholesky().is_some(), "{}: Cholesky failed", r.name());
            // The translational block is the total mass times the identity.
            for i in 0..3 {
                assert_close("M base", mm[i][i], m.total_mass(), 1e-10);
            }
        }
    }
}

/// Vertical forces at the 8 sole corners (least norm) that carry the weight with the CoM
/// above their centre of pressure.
fn corner_forces(r: &Robot, q: &[f64], com: &Vector3<f64>, weight: f64) -> Vec<PointForce<f64>> {
    let m = &r.model;
    let kin = forward_kinematics(m, q);
    let mut pts = Vec::new();
    for sole in ["l_sole", "r_sole"] {
        let id = m.frame_id(sole).unwrap();
        let (rot, p) = kin.frame_pose(m, id);
        let (rot, p) = (rot.re(), p.re());
        for c in r.corners() {
            pts.push((m.frames[id].body, rot * c + p));
        }
    }
    // Rows: sum f = W, sum f x = W cx, sum f y = W cy.
    let a = DMatrix::from_fn(3, pts.len(), |i, k| match i {
        0 => 1.0,
        1 => pts[k].1.x,
        _ => pts[k].1.y,
    });
    let b = DVector::from_vec(vec![weight, weight * com.x, weight * com.y]);
    let y = (&a * a.transpose()).cholesky().unwrap().solve(&b);
    let f = a.transpose() * y;
    pts.iter()
        .zip(f.iter())
        .map(|(&(body, p), &fz)| {
            assert!(fz > 0.0, "corner {p:?} would pull ({fz} N)");
            PointForce {
                body,
                point: Vec3::from_f64(&p),
                force: Vec3::new(0.0, 0.0, fz),
            }
        })
        .collect()
}

/// Joint values of a crouch with flat feet and an upright trunk: hip -a, knee 2a, ankle -a.
fn crouch(model: &Model, a: f64) -> Vec<f64> {
    let mut q = vec![0.0; model.nv()];
    let pitch_chain: &[(&str, f64)] = if model.name == "hrp2c" {
        &[
            ("LEG_JOINT2", -1.0),
            ("LEG_JOINT3", 2.0),
            ("LEG_JOINT4", -1.0),
        ]
    } else {
        &[("_hip_pitch", -1.0), ("_knee", 2.0), ("_ankle_pitch", -1.0)]
    };
    let sides = if model.name == "hrp2c" {
        ["L", "R"]
    } else {
        ["l", "r"]
    };
    for side in sides {
        for (suffix, k) in pitch_chain {
            q[model.dof_id(&format!("{side}{suffix}")).unwrap()] = k * a;
        }
    }
    q
}

/// The torque joint `i` must supply to hold, at rest, its subtree against gravity and `forces`.
fn static_joint_torque(
    m: &Model,
    kin: &Kinematics<f64>,
    i: usize,
    forces: &[PointForce<f64>],
) -> f64 {
    let top = i + 1;
    let beyond = |b: usize| {
        let mut x = b;
        while x > top {
            x = m.parent(x);
        }
        x == top
    };
    let origin = kin.trans[top].re();
    let axis = kin.rot[top].re() * unit(&m.joints[i].kind);
    let mut moment = Vector3::zeros();
    for b in (top..m.nbodies()).filter(|&b| beyond(b)) {
        let inertia = m.inertia(b);
        let c = kin.point(b, &inertia.com).re();
        moment += (c - origin).cross(&(m.gravity * inertia.mass));
    }
    for pf in forces.iter().filter(|pf| beyond(pf.body)) {
        moment += (pf.point.re() - origin).cross(&pf.force.re());
    }
    -moment.dot(&axis)
}

#[test]
fn static_standing_base_wrench_and_torques() {
    for r in Robot::both() {
        let m = &r.model;
        let n = m.nv();
        let zero = vec![0.0; n];
        for (posture, a) in [("straight", 0.0), ("crouch", 0.4)] {
            let mut q = crouch(m, a);
            let (rot, sole) = frame(m, &q, "l_sole");
            assert!(
                (rot - Matrix3::identity()).norm() < 1e-12,
                "{posture}: sole not flat"
            );
            q[2] = -sole.z;
            let what = format!("{} {posture}", r.name());
            let kin = forward_kinematics(m, &q);
            let (com, mass) = center_of_mass(m, &kin);
            let com = com.re();
            let g = -m.gravity.z;
            let weight = mass * g;

            // No contact: the world must hold the robot with its weight, at the CoM.
            let free = rnea(m, &kin, &q, &zero, &zero, &[]);
            let w = free.base_wrench.expect("free-flyer base wrench");
            let (f, mo) = (w.f.re(), w.n.re());
            assert!(
                (f - Vector3::new(0.0, 0.0, weight)).norm() < 1e-9 * weight,
                "{what}: D2 force {f:?}"
            );
            let expected = com.cross(&Vector3::new(0.0, 0.0, weight));
            assert!(
                (mo - expected).norm() < 1e-9 * weight,
                "{what}: D2 moment {mo:?} vs {expected:?}"
            );
            for j in &m.joints {
                let t = free.tau[j.idx_v];
                assert!(
                    t.abs() < 0.25 * j.limits.effort,
                    "{what}: {} holds {t} N m with the feet in the air",
                    j.name
                );
            }

            // On the 8 sole corners: the contacts cancel D2 and the legs carry the weight.
            let forces = corner_forces(&r, &q, &com, weight);
            let total: f64 = forces.iter().map(|p| p.force.0[2]).sum();
            assert_close("contact weight", total, weight, 1e-9 * weight);
            let stand = rnea(m, &kin, &q, &zero, &zero, &forces);
            let w = stand.base_wrench.unwrap();
            assert!(
                w.f.re().norm() < 1e-9 * weight,
                "{what}: residual force {:?}",
                w.f.re()
            );
            assert!(
                w.n.re().norm() < 1e-9 * weight,
                "{what}: residual moment {:?}",
                w.n.re()
            );
            for j in &m.joints {
                let t = stand.tau[j.idx_v];
                assert!(
                    t.abs() < 0.5 * j.limits.effort,
                    "{what}: {} needs {t} N m of {}",
                    j.name,
                    j.limits.effort
                );
            }
            // Statics, independently of the RNEA: each joint balances the moment, about its
            // axis, of gravity and contact forces on everything beyond it.
            for (i, j) in m.joints.iter().enumerate() {
                let t = static_joint_torque(m, &kin, i, &forces);
                assert_close(
                    &format!("{what}: {} statics", j.name),
                    stand.tau[j.idx_v],
                    t,
                    1e-9 * weight,
                );
            }
            let knee = if m.name == "hrp2c" {
                "LLEG_JOINT3"
            } else {
                "l_knee"
            };
            let tau_knee = stand.tau[m.dof_id(knee).unwrap()];
            if a > 0.0 {
                assert!(tau_knee.abs() > 5.0, "{what}: knee torque {tau_knee}");
            }
            let other = other_side(knee);
            assert_close(
                "knee symmetry",
                stand.tau[m.dof_id(&other).unwrap()],
                tau_knee,
                1e-9 * weight,
            );
        }
    }
}

/// URDF name of the link that is body `b`.
fn body_link(m: &Model, b: usize) -> &str {
    if b == 0 {
        &m.root_link
    } else {
        &m.joints[b - 1].child_link
    }
}

#[test]
fn hrp2c_readme_joint_table_matches_the_urdf() {
    let text = std::fs::read_to_string(repo_path("examples/robots/README.md")).unwrap();
    let m = Robot::hrp2c().model;
    let mut seen = Vec::new();
    for line in text.lines().filter(|l| l.starts_with("| `")) {
        let cols: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let name = cols[0].split('`').nth(1).unwrap();
        let Ok(i) = m.joint_id(name) else {
            continue; // a row of another table
        };
        assert_eq!(cols.len(), 8, "{line}");
        let j = &m.joints[i];
        assert_eq!(
            cols[1],
            format!("`{}`", body_link(&m, j.parent)),
            "{name} parent"
        );
        assert_eq!(cols[2], format!("`{}`", j.child_link), "{name} child");
        let num = |k: usize| cols[k].parse::<f64>().unwrap();
        assert_close(&format!("{name} lower"), num(4) * DEG, j.limits.lower, 1e-8);
        assert_close(&format!("{name} upper"), num(5) * DEG, j.limits.upper, 1e-8);
        assert_eq!(num(6), j.limits.velocity, "{name} velocity");
        assert_eq!(num(7), j.limits.effort, "{name} effort");
        seen.push(name.to_string());
    }
    assert_eq!(seen.len(), 30, "README rows: {seen:?}");
}

/// `(name, [lower, upper, velocity, effort])` of every revolute joint, read with quick-xml
/// directly: an independent check of the loader's limits.
fn revolute_limits(xml: &str) -> Vec<(String, [f64; 4])> {
    use quick_xml::events::Event;
    let attr = |tag: &quick_xml::events::BytesStart, key: &str| {
        tag.try_get_attribute(key)
            .unwrap()
            .map(|a| a.unescape_value().unwrap().into_owned())
    };
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut out = Vec::new();
    let mut joint: Option<String> = None;
    loop {
        match reader.read_event().unwrap() {
            Event::Start(t) if t.name().as_ref() == b"joint" => {
                joint = (attr(&t, "type").as_deref() == Some("revolute"))
                    .then(|| attr(&t, "name").unwrap());
            }
            Event::Empty(t) if t.name().as_ref() == b"limit" => {
                if let Some(name) = joint.take() {
                    let value = |k| attr(&t, k).unwrap().parse::<f64>().unwrap();
                    out.push((
                        name,
                        [
                            value("lower"),
                            value("upper"),
                            value("velocity"),
                            value("effort"),
                        ],
                    ));
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}
