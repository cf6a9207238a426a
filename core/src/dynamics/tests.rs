//! Self-consistency of the dynamics on a hand-built tree (the Pinocchio golden tests are in
//! `core/tests/golden.rs`): external forces, `J^T F`, the base wrench, `M qdd + h`.
#![allow(clippy::needless_range_loop)]

use super::*;
use crate::model::{Frame, Joint, Mimic};
use crate::spatial::Vec3;
use crate::{BaseKind, Inertia, JointKind, Limits, Model, Placement};
use nalgebra::{Matrix3, Vector3};

fn inertia(m: f64, c: [f64; 3], d: [f64; 3]) -> Inertia {
    Inertia {
        mass: m,
        com: Vector3::new(c[0], c[1], c[2]),
        rot: Matrix3::new(d[0], 0.01, 0.0, 0.01, d[1], -0.02, 0.0, -0.02, d[2]),
    }
}

fn joint(
    name: &str,
    kind: JointKind,
    parent: usize,
    xyz: [f64; 3],
    rpy: [f64; 3],
    idx: usize,
    i: Inertia,
) -> Joint {
    Joint {
        name: name.into(),
        kind,
        parent,
        placement: Placement::from_xyz_rpy(xyz, rpy),
        idx_v: idx,
        limits: Limits::unbounded(),
        inertia: i,
        child_link: format!("{name}_link"),
        mimic: None::<Mimic>,
    }
}

/// A free-flyer with two branches: revolute (aligned and skew axes) and a prismatic joint.
fn tree(base: BaseKind) -> Model {
    let o = base.ndof();
    let skew = Vector3::new(0.3, -0.5, 0.8).normalize();
    let joints = vec![
        joint(
            "a",
            JointKind::Revolute {
                axis: Vector3::z(),
                continuous: false,
            },
            0,
            [0.1, 0.0, 0.2],
            [0.1, 0.2, 0.3],
            o,
            inertia(2.0, [0.0, 0.1, 0.3], [0.2, 0.3, 0.1]),
        ),
        joint(
            "b",
            JointKind::Revolute {
                axis: skew,
                continuous: true,
            },
            1,
            [0.0, 0.3, 0.1],
            [-0.2, 0.0, 0.5],
            o + 1,
            inertia(1.5, [0.1, 0.0, -0.2], [0.1, 0.2, 0.15]),
        ),
        joint(
            "c",
            JointKind::Prismatic { axis: Vector3::x() },
            2,
            [0.2, 0.0, 0.0],
            [0.0, 0.4, 0.0],
            o + 2,
            inertia(0.7, [0.05, 0.02, 0.0], [0.05, 0.04, 0.03]),
        ),
        joint(
            "d",
            JointKind::Revolute {
                axis: Vector3::y(),
                continuous: false,
            },
            0,
            [-0.1, 0.0, -0.3],
            [0.0, 0.0, 0.0],
            o + 3,
            inertia(1.1, [0.0, 0.0, -0.2], [0.08, 0.08, 0.02]),
        ),
    ];
    let frames = vec![Frame {
        name: "tip".into(),
        body: 3,
        placement: Placement::from_xyz_rpy([0.1, 0.05, -0.02], [0.3, 0.0, 0.1]),
        is_link: true,
    }];
    Model {
        name: "tree".into(),
        base,
        root_link: "root".into(),
        root_inertia: inertia(4.0, [0.02, -0.01, 0.05], [0.3, 0.4, 0.5]),
        joints,
        frames,
        gravity: Vector3::new(0.0, 0.0, -9.81),
        shapes: Vec::new(),
        source: Default::default(),
    }
}

fn state(nv: usize, seed: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let f = |k: usize, s: f64| ((k as f64 + 1.0) * (seed + s)).sin();
    (
        (0..nv).map(|k| f(k, 0.3)).collect(),
        (0..nv).map(|k| f(k, 1.7)).collect(),
        (0..nv).map(|k| f(k, 2.9)).collect(),
    )
}

#[test]
fn external_forces_equal_jacobian_transpose() {
    let m = tree(BaseKind::FreeFlyer);
    let (q, qd, qdd) = state(m.nv(), 0.4);
    let kin = forward_kinematics(&m, &q);
    let pf = |body: usize, p: [f64; 3], f: [f64; 3]| PointForce {
        body,
        point: kin.point(body, &Vector3::new(p[0], p[1], p[2])),
        force: Vec3::new(f[0], f[1], f[2]),
    };
    let fext = vec![
        pf(3, [0.1, 0.0, 0.2], [3.0, -1.0, 20.0]),
        pf(4, [0.0, 0.1, -0.3], [-2.0, 1.5, 30.0]),
        pf(0, [0.1, 0.1, 0.0], [0.5, 0.2, -1.0]),
    ];
    let with = rnea(&m, &kin, &q, &qd, &qdd, &fext).tau;
    let without = rnea(&m, &kin, &q, &qd, &qdd, &[]).tau;
    let jtf = point_force_torques(&m, &kin, &q, &fext);
    for k in 0..m.nv() {
        assert!((with[k] - (without[k] - jtf[k])).abs() < 1e-12, "dof {k}");
    }
    // J^T F against finite differences of the point positions: tau_k = sum F . d p / d q_k.
    for k in 0..m.nv() {
        let eps = 1e-6;
        let mut fd = 0.0;
        for (i, f) in fext.iter().enumerate() {
            let local = [
                Vector3::new(0.1, 0.0, 0.2),
                Vector3::new(0.0, 0.1, -0.3),
                Vector3::new(0.1, 0.1, 0.0),
            ][i];
            let mut qp = q.clone();
            qp[k] += eps;
            let mut qm = q.clone();
            qm[k] -= eps;
            let dp = (forward_kinematics(&m, &qp).point(f.body, &local).re()
                - forward_kinematics(&m, &qm).point(f.body, &local).re())
                / (2.0 * eps);
            fd += dp.dot(&f.force.re());
        }
        assert!((jtf[k] - fd).abs() < 1e-7, "dof {k}: {} vs {fd}", jtf[k]);
    }
}

#[test]
fn static_base_wrench_carries_the_weight() {
    let m = tree(BaseKind::FreeFlyer);
    let (q, _, _) = state(m.nv(), 1.1);
    let z = vec![0.0; m.nv()];
    let kin = forward_kinematics(&m, &q);
    let w = rnea(&m, &kin, &q, &z, &z, &[]).base_wrench.unwrap();
    let (com, mass) = center_of_mass(&m, &kin);
    let weight = Vector3::new(0.0, 0.0, mass * 9.81);
    assert!((w.f.re() - weight).norm() < 1e-12);
    assert!((w.n.re() - com.re().cross(&weight)).norm() < 1e-12);
    assert!((mass - m.total_mass()).abs() < 1e-12);
}

#[test]
fn mass_matrix_is_consistent_with_rnea() {
    for base in [BaseKind::Fixed, BaseKind::FreeFlyer] {
        let m = tree(base);
        let nv = m.nv();
        let (q, qd, qdd) = state(nv, 0.8);
        let kin = forward_kinematics(&m, &q);
        let mm = crba(&m, &kin, &q);
        let h = nonlinear_effects(&m, &kin, &q, &qd);
        let tau = rnea(&m, &kin, &q, &qd, &qdd, &[]).tau;
        for r in 0..nv {
            let mq: f64 = (0..nv).map(|c| mm[r][c] * qdd[c]).sum();
            assert!((mq + h[r] - tau[r]).abs() < 1e-11, "{base:?} row {r}");
            for c in 0..nv {
                assert!((mm[r][c] - mm[c][r]).abs() < 1e-12);
            }
        }
        // Kinetic energy 0.5 qd^T M qd equals the sum over bodies (independent of CRBA).
        let ke: f64 = (0..nv)
            .map(|r| (0..nv).map(|c| qd[r] * mm[r][c] * qd[c]).sum::<f64>())
            .sum::<f64>()
            * 0.5;
        let ke_fd = kinetic_energy_fd(&m, &q, &qd);
        assert!(
            (ke - ke_fd).abs() < 1e-6 * (1.0 + ke),
            "{base:?}: {ke} vs {ke_fd}"
        );
    }
}

/// Kinetic energy from finite-difference body velocities: sum 0.5 m |v_c|^2 + 0.5 w^T I w.
fn kinetic_energy_fd(m: &Model, q: &[f64], qd: &[f64]) -> f64 {
    let eps = 1e-6;
    let qp: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + eps * b).collect();
    let qm: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a - eps * b).collect();
    let (kp, km, k0) = (
        forward_kinematics(m, &qp),
        forward_kinematics(m, &qm),
        forward_kinematics(m, q),
    );
    let first = if m.base == BaseKind::Fixed { 1 } else { 0 };
    let mut e = 0.0;
    for b in first..m.nbodies() {
        let i = m.inertia(b);
        let vc = (kp.point(b, &i.com).re() - km.point(b, &i.com).re()) / (2.0 * eps);
        let rdot = (kp.rot[b].re() - km.rot[b].re()) / (2.0 * eps);
        let r = k0.rot[b].re();
        let wx = r.transpose() * rdot; // body-frame angular velocity, skew
        let w = Vector3::new(wx[(2, 1)], wx[(0, 2)], wx[(1, 0)]);
        e += 0.5 * i.mass * vc.dot(&vc) + 0.5 * w.dot(&(i.rot * w));
    }
    e
}

#[test]
fn frame_pose_composes_the_body_pose() {
    let m = tree(BaseKind::FreeFlyer);
    let (q, _, _) = state(m.nv(), 0.2);
    let kin = forward_kinematics(&m, &q);
    let (r, p) = kin.frame_pose(&m, 0);
    let f = &m.frames[0];
    assert!((p.re() - (kin.rot[3].re() * f.placement.trans + kin.trans[3].re())).norm() < 1e-14);
    assert!((r.re() - kin.rot[3].re() * f.placement.rot).norm() < 1e-14);
    assert!((r.re().transpose() * r.re() - Matrix3::identity()).norm() < 1e-12);
}

/// The structured (axis-aligned, constant-placement) paths that non-f64 scalars take agree
/// with the dense f64 path, on every joint kind of the tree (skew, prismatic, rotated frames)
/// and with external forces.
#[test]
fn structured_scalar_paths_match_f64() {
    use crate::{Jet, Scalar};
    for base in [BaseKind::Fixed, BaseKind::FreeFlyer] {
        let m = tree(base);
        let (q, qd, qdd) = state(m.nv(), 0.8);
        let lift =
            |x: &[f64]| -> Vec<Jet<f64, 1>> { x.iter().map(|&v| Jet::from_f64(v)).collect() };
        let (qj, qdj, qddj) = (lift(&q), lift(&qd), lift(&qdd));
        let kin = forward_kinematics(&m, &q);
        let kinj = forward_kinematics(&m, &qj);
        for b in 0..m.nbodies() {
            assert!((kin.rot[b].re() - kinj.rot[b].re()).norm() < 1e-13);
            assert!((kin.trans[b].re() - kinj.trans[b].re()).norm() < 1e-13);
            assert!((kin.local_rot[b].re() - kinj.local_rot[b].re()).norm() < 1e-13);
        }
        let last = m.nbodies() - 1;
        let pf = PointForce {
            body: last,
            point: kin.point(last, &Vector3::new(0.1, -0.2, 0.05)),
            force: Vec3::from_f64(&Vector3::new(3.0, -1.0, 20.0)),
        };
        let pfj = PointForce {
            body: last,
            point: Vec3::from_f64(&pf.point.re()),
            force: Vec3::from_f64(&pf.force.re()),
        };
        let t = rnea(&m, &kin, &q, &qd, &qdd, &[pf]).tau;
        let tj = rnea(&m, &kinj, &qj, &qdj, &qddj, &[pfj]).tau;
        let mm = crba(&m, &kin, &q);
        let mj = crba(&m, &kinj, &qj);
        for r in 0..m.nv() {
            assert!(
                (t[r] - tj[r].re()).abs() < 1e-11,
                "tau[{r}]: {} vs {}",
                t[r],
                tj[r].re()
            );
            for c in 0..m.nv() {
                assert!((mm[r][c] - mj[r][c].re()).abs() < 1e-12, "M[{r}][{c}]");
            }
        }
    }
}
