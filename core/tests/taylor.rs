//! Jet dynamics: RNEA on Taylor series reproduces the reference Taylor coefficients of tau
//! (`taylor_case.json`, UR5), and RNEA on jets of duals gives their exact gradients.

use crate::support;

use mcmotion_core::dynamics::{forward_kinematics, rnea};
use mcmotion_core::scalar::{dual_gradient, dual_variable};
use mcmotion_core::{BaseKind, Jet, Model, Scalar};
use num_dual::DualDVec64;
use serde_json::Value;

struct Case {
    model: Model,
    /// `coef[c][joint]`: trajectory coefficient c (0..4) of each mcmotion dof.
    coef: [Vec<f64>; 4],
    /// mcmotion dof of each reference joint column.
    dof_of: Vec<usize>,
    json: Value,
}

fn load() -> Case {
    let dir = support::test_data_dir();
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("taylor_case.json")).unwrap())
            .unwrap();
    let model =
        Model::from_urdf_file(dir.join(json["urdf"].as_str().unwrap()), BaseKind::Fixed).unwrap();
    let dof_of: Vec<usize> = json["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| model.joints[model.joint_id(n.as_str().unwrap()).unwrap()].idx_v)
        .collect();
    let coef = std::array::from_fn(|c| {
        let col = &json["trajectory"][format!("q{c}")];
        let mut v = vec![0.0; model.nv()];
        for (i, &d) in dof_of.iter().enumerate() {
            v[d] = col[i].as_f64().unwrap();
        }
        v
    });
    Case {
        model,
        coef,
        dof_of,
        json,
    }
}

/// Jets of q, q', q'' of the cubic trajectory expanded at `t0`, from coefficient values `c`.
fn jets<S: Scalar, const K: usize>(c: &[Vec<S>; 4], t0: f64) -> [Vec<Jet<S, K>>; 3] {
    let n = c[0].len();
    let q: Vec<Jet<S, K>> = (0..n)
        .map(|d| {
            // q(t0 + s) = sum_c c_c (t0 + s)^c, expanded in s.
            let t = Jet::<S, K>::variable(S::from_f64(t0));
            let mut acc = Jet::constant(c[0][d].clone());
            let mut p = t.clone();
            for cc in c.iter().skip(1) {
                acc += p.scale(&cc[d]);
                p *= &t;
            }
            acc
        })
        .collect();
    let qd: Vec<Jet<S, K>> = q.iter().map(|j| j.derivative()).collect();
    let qdd: Vec<Jet<S, K>> = qd.iter().map(|j| j.derivative()).collect();
    [q, qd, qdd]
}

fn tau_jets<S: Scalar, const K: usize>(m: &Model, c: &[Vec<S>; 4], t0: f64) -> Vec<Jet<S, K>> {
    let [q, qd, qdd] = jets::<S, K>(c, t0);
    let kin = forward_kinematics(m, &q);
    rnea(m, &kin, &q, &qd, &qdd, &[]).tau
}

fn rel_close(what: &str, a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{what}: {a} vs {b}");
}

#[test]
fn jet_rnea_reproduces_reference_taylor_coefficients() {
    let case = load();
    let tau = tau_jets::<f64, 8>(&case.model, &case.coef, 0.0);
    let rows = case.json["tau_taylor_at_t0"]["coefficients"]
        .as_array()
        .unwrap();
    for (k, row) in rows.iter().enumerate().take(9) {
        for (i, &d) in case.dof_of.iter().enumerate() {
            rel_close(
                &format!("coefficient {k} of joint {i}"),
                *tau[d].coeff(k),
                row[i].as_f64().unwrap(),
                1e-9,
            );
        }
    }
}

#[test]
fn jet_rnea_matches_tau_and_its_derivative_at_every_sample() {
    let case = load();
    for s in case.json["samples"].as_array().unwrap() {
        let t = s["t"].as_f64().unwrap();
        let tau = tau_jets::<f64, 4>(&case.model, &case.coef, t);
        for (i, &d) in case.dof_of.iter().enumerate() {
            rel_close(
                &format!("tau at t={t}"),
                *tau[d].coeff(0),
                s["tau"][i].as_f64().unwrap(),
                1e-9,
            );
            rel_close(
                &format!("dtau/dt at t={t}"),
                *tau[d].coeff(1),
                s["dtau_dt"][i].as_f64().unwrap(),
                1e-9,
            );
        }
    }
}

#[test]
fn jet_of_duals_gives_exact_coefficient_gradients() {
    let case = load();
    let n = case.model.nv();
    let np = 4 * n;
    // Parameters: the 4 trajectory coefficients of every dof.
    let c: [Vec<DualDVec64>; 4] = std::array::from_fn(|k| {
        (0..n)
            .map(|d| dual_variable(case.coef[k][d], np, k * n + d))
            .collect()
    });
    let t0 = 0.2;
    let tau = tau_jets::<DualDVec64, 4>(&case.model, &c, t0);
    let eps = 1e-6;
    for p in 0..np {
        let (k, d) = (p / n, p % n);
        let mut plus = case.coef.clone();
        plus[k][d] += eps;
        let mut minus = case.coef.clone();
        minus[k][d] -= eps;
        let tp = tau_jets::<f64, 4>(&case.model, &plus, t0);
        let tm = tau_jets::<f64, 4>(&case.model, &minus, t0);
        for (j, tj) in tau.iter().enumerate() {
            for order in 0..=4 {
                let g = dual_gradient(tj.coeff(order), np)[p];
                let fd = (tp[j].coeff(order) - tm[j].coeff(order)) / (2.0 * eps);
                assert!(
                    (g - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
                    "d tau[{j}]_{order} / d param {p}: dual {g} vs finite difference {fd}"
                );
            }
        }
    }
    // The values carried by the duals are the f64 jets exactly.
    let plain = tau_jets::<f64, 4>(&case.model, &case.coef, t0);
    for (a, b) in tau.iter().zip(&plain) {
        for order in 0..=4 {
            assert_eq!(a.coeff(order).re, *b.coeff(order));
        }
    }
}
