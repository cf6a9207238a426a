//! Golden tests: kinematics, RNEA, CRBA, nonlinear effects, CoM and mass against Pinocchio 4.1
//! reference data (see `../shared/reference/README.md`), for every robot and both base kinds.
//!
//! Pinocchio's free-flyer uses a quaternion and the local body twist; mcmotion uses ZYX Euler
//! angles and their rates. The test converts each sample with
//! `mcmotion_core::dynamics::pinocchio` and compares `T^T tau_pin`, `T^T M_pin T`, and so on.

use crate::support;

use mcmotion_core::dynamics::pinocchio::{base_from_pinocchio, base_velocity_map};
use mcmotion_core::dynamics::{center_of_mass, crba, forward_kinematics, nonlinear_effects, rnea};
use mcmotion_core::{BaseKind, Model};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use serde_json::Value;
use std::path::Path;

const TOL: f64 = 1e-9;

fn vecf(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn close(what: &str, ours: &[f64], theirs: &[f64]) {
    assert_eq!(ours.len(), theirs.len(), "{what}: length");
    let scale = 1.0 + theirs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (i, (a, b)) in ours.iter().zip(theirs).enumerate() {
        assert!(
            (a - b).abs() <= TOL * scale,
            "{what}[{i}]: mcmotion {a} vs pinocchio {b} (diff {:e})",
            (a - b).abs()
        );
    }
}

/// Compares every sample of one reference file; returns how many samples were checked.
fn check_file(json_path: &Path, urdf_path: &Path) -> usize {
    let text = std::fs::read_to_string(json_path).unwrap();
    let j: Value = serde_json::from_str(&text).unwrap();
    let base = match j["base"].as_str().unwrap() {
        "freeflyer" => BaseKind::FreeFlyer,
        _ => BaseKind::Fixed,
    };
    let model = Model::from_urdf_file(urdf_path, base).unwrap();
    let nv = model.nv();
    let pm = &j["model"];
    assert_eq!(pm["nv"].as_u64().unwrap() as usize, nv);
    let nb = model.base.ndof();

    // Pinocchio velocity index -> mcmotion dof index, and the q index of each joint.
    let mut v_map = vec![usize::MAX; nv];
    let mut q_of = vec![usize::MAX; nv];
    for pj in pm["joints"].as_array().unwrap() {
        if pj["kind"] == "free_flyer" {
            for (k, v) in v_map.iter_mut().take(6).enumerate() {
                *v = k;
            }
            continue;
        }
        let ours = model.joints[model.joint_id(pj["name"].as_str().unwrap()).unwrap()].idx_v;
        let iv = pj["idx_v"].as_u64().unwrap() as usize;
        v_map[iv] = ours;
        q_of[ours] = pj["idx_q"].as_u64().unwrap() as usize;
    }
    assert!(v_map.iter().all(|&i| i < nv), "every dof matched by name");

    let mut samples: Vec<&Value> = j["samples"].as_array().unwrap().iter().collect();
    samples.push(&j["neutral_sample"]);
    for s in &samples {
        let (qp, vp, ap) = (vecf(&s["q"]), vecf(&s["v"]), vecf(&s["a"]));
        let mut q = vec![0.0; nv];
        let mut qd = vec![0.0; nv];
        let mut qdd = vec![0.0; nv];
        // T (v_pin = T qd) in mcmotion ordering, and Pinocchio's -> ours permutation P.
        let mut t = DMatrix::<f64>::zeros(nv, nv);
        let mut perm = DMatrix::<f64>::zeros(nv, nv);
        for (iv, &ours) in v_map.iter().enumerate() {
            perm[(ours, iv)] = 1.0;
        }
        if nb == 6 {
            let (bq, bqd, bqdd) = base_from_pinocchio(&qp, &vp, &ap);
            q[..6].copy_from_slice(&bq);
            qd[..6].copy_from_slice(&bqd);
            qdd[..6].copy_from_slice(&bqdd);
            let tb = base_velocity_map(&[bq[3], bq[4], bq[5]]);
            t.view_mut((0, 0), (6, 6)).copy_from(&tb);
        }
        for (iv, &ours) in v_map.iter().enumerate().skip(nb) {
            q[ours] = qp[q_of[ours]];
            qd[ours] = vp[iv];
            qdd[ours] = ap[iv];
            t[(ours, ours)] = 1.0;
        }
        let tau_pin = &perm * DVector::from_vec(vecf(&s["tau"]));
        let h_pin = &perm * DVector::from_vec(vecf(&s["h"]));
        let mrows: Vec<f64> = s["M"].as_array().unwrap().iter().flat_map(vecf).collect();
        let m_pin = &perm * DMatrix::from_row_slice(nv, nv, &mrows) * perm.transpose();
        let idx = s["index"].as_i64().unwrap();

        let kin = forward_kinematics(&model, &q);
        let out = rnea(&model, &kin, &q, &qd, &qdd, &[]);
        let tau_expected = t.transpose() * &tau_pin;
        close(
            &format!("sample {idx} tau"),
            &out.tau,
            tau_expected.as_slice(),
        );

        let m = crba(&model, &kin, &q);
        let m_ours = DMatrix::from_fn(nv, nv, |r, c| m[r][c]);
        let m_expected = t.transpose() * &m_pin * &t;
        close(
            &format!("sample {idx} M"),
            m_ours.as_slice(),
            m_expected.as_slice(),
        );
        let tau_check = &m_ours * DVector::from_vec(qdd.clone())
            + DVector::from_vec(nonlinear_effects(&model, &kin, &q, &qd));
        close(
            &format!("sample {idx} M qdd + h"),
            tau_check.as_slice(),
            out.tau.as_slice(),
        );

        // h: Pinocchio's h at v = T qd, plus M_pin (dT/dt qd), mapped by T^T.
        let mut a0 = DVector::<f64>::zeros(nv);
        if nb == 6 {
            let zero = base_acc_for_zero_qdd(&qp, &vp);
            a0.rows_mut(0, 6).copy_from_slice(&zero);
        }
        let h_expected = t.transpose() * (&h_pin + &m_pin * a0);
        let h = nonlinear_effects(&model, &kin, &q, &qd);
        close(&format!("sample {idx} h"), &h, h_expected.as_slice());

        if nb == 6 {
            // D2: Pinocchio's base spatial force [f; n] (base frame, base origin) at the world origin.
            let r = kin.rot[0].re();
            let p = kin.trans[0].re();
            let tp = vecf(&s["tau"]);
            let fw = r * Vector3::new(tp[0], tp[1], tp[2]);
            let nw = r * Vector3::new(tp[3], tp[4], tp[5]) + p.cross(&fw);
            let w = out.base_wrench.as_ref().unwrap();
            close(
                &format!("sample {idx} D2 moment"),
                w.n.re().as_slice(),
                nw.as_slice(),
            );
            close(
                &format!("sample {idx} D2 force"),
                w.f.re().as_slice(),
                fw.as_slice(),
            );
        }

        let (com, mass) = center_of_mass(&model, &kin);
        close(
            &format!("sample {idx} com"),
            com.re().as_slice(),
            &vecf(&s["com"]),
        );
        close(
            &format!("sample {idx} mass"),
            &[mass],
            &[s["mass"].as_f64().unwrap()],
        );
        close(
            &format!("sample {idx} model mass"),
            &[model.total_mass()],
            &[s["mass"].as_f64().unwrap()],
        );

        for bf in s["body_frames"].as_array().unwrap() {
            let name = bf["name"].as_str().unwrap();
            let (rot, trans) = kin.frame_pose(&model, model.frame_id(name).unwrap());
            let rr: Vec<f64> = bf["rotation"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(vecf)
                .collect();
            let rref = Matrix3::from_row_slice(&rr);
            close(
                &format!("sample {idx} frame {name} translation"),
                trans.re().as_slice(),
                &vecf(&bf["translation"]),
            );
            close(
                &format!("sample {idx} frame {name} rotation"),
                rot.re().as_slice(),
                rref.as_slice(),
            );
        }
    }
    samples.len()
}

/// Pinocchio's `a` (base block) that corresponds to mcmotion `qdd = 0` at the sample's q, v.
fn base_acc_for_zero_qdd(qp: &[f64], vp: &[f64]) -> [f64; 6] {
    use mcmotion_core::dynamics::euler_rate_matrix_dot_times;
    use mcmotion_core::dynamics::pinocchio::quat_xyzw_to_rotation;
    let (bq, bqd, _) = base_from_pinocchio(qp, vp, &[0.0; 6]);
    let r = quat_xyzw_to_rotation(&qp[3..7]);
    let vl = Vector3::new(vp[0], vp[1], vp[2]);
    let wl = Vector3::new(vp[3], vp[4], vp[5]);
    let lin = -wl.cross(&vl);
    let ang = r.transpose() * euler_rate_matrix_dot_times(&bq[3..6], &bqd[3..6]).re();
    [lin.x, lin.y, lin.z, ang.x, ang.y, ang.z]
}

fn local(json: &str, urdf: &str) {
    let dir = support::test_data_dir();
    let n = check_file(&dir.join(json), &dir.join(urdf));
    assert_eq!(n, 21);
}

fn shared(json: &str) {
    let Some(dir) = support::shared_reference_dir() else {
        return;
    };
    let text = std::fs::read_to_string(dir.join(json)).unwrap();
    let j: Value = serde_json::from_str(&text).unwrap();
    let urdf = dir.join(j["urdf"].as_str().unwrap());
    assert_eq!(check_file(&dir.join(json), &urdf), 21);
}

#[test]
fn ur5_fixed_matches_pinocchio() {
    local("ur5_fixed.json", "robots/ur5_robot.urdf");
}
#[test]
fn ur5_freeflyer_matches_pinocchio() {
    local("ur5_freeflyer.json", "robots/ur5_robot.urdf");
}
#[test]
fn double_pendulum_fixed_matches_pinocchio() {
    local(
        "double_pendulum_fixed.json",
        "robots/double_pendulum_simple.urdf",
    );
}
#[test]
fn double_pendulum_freeflyer_matches_pinocchio() {
    local(
        "double_pendulum_freeflyer.json",
        "robots/double_pendulum_simple.urdf",
    );
}
#[test]
fn talos_reduced_matches_pinocchio() {
    shared("talos_reduced_fixed.json");
    shared("talos_reduced_freeflyer.json");
}
#[test]
fn talos_full_matches_pinocchio() {
    shared("talos_full_v2_fixed.json");
    shared("talos_full_v2_freeflyer.json");
}
#[test]
fn romeo_matches_pinocchio() {
    shared("romeo_fixed.json");
    shared("romeo_freeflyer.json");
}
#[test]
fn romeo_small_matches_pinocchio() {
    shared("romeo_small_fixed.json");
    shared("romeo_small_freeflyer.json");
}
#[test]
fn shared_copies_of_local_robots_match_pinocchio() {
    for f in [
        "ur5_fixed.json",
        "ur5_freeflyer.json",
        "double_pendulum_fixed.json",
        "double_pendulum_freeflyer.json",
    ] {
        shared(f);
    }
}
