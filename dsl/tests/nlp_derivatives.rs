//! Every constraint family's Jacobian and the cost gradient equal central finite differences
//! at perturbed points, and Ipopt's own derivative checker agrees.

mod common;

use mcmotion::constraints::Family;
use mcmotion::nlp::{MotionNlp, Transcription};
use mcmotion::solver::IpoptSolver;
use std::collections::BTreeMap;

fn perturbed(x: &[f64], seed: u64) -> Vec<f64> {
    let mut s = seed;
    x.iter()
        .map(|v| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
            v + 0.02 * u
        })
        .collect()
}

#[test]
fn jacobian_of_every_family_matches_finite_differences() {
    let t = Transcription::new(common::biped_weight_shift(3).resolve().unwrap()).unwrap();
    let x = perturbed(&t.start.x, 7);
    let e = t.evaluate(&x, true).unwrap();
    let structure = t.plan.jacobian_structure();
    let jac = e.jac.as_ref().unwrap();
    let rows = t.plan.rows();
    let n = t.layout.n;
    let h = 1e-6;
    let mut dense = vec![vec![0.0; n]; t.plan.m];
    for (&(r, c), v) in structure.iter().zip(jac) {
        dense[r][c] += v;
    }
    let mut worst: BTreeMap<Family, f64> = BTreeMap::new();
    let mut seen: BTreeMap<Family, usize> = BTreeMap::new();
    for c in 0..n {
        let mut xp = x.clone();
        xp[c] += h;
        let mut xm = x.clone();
        xm[c] -= h;
        let (gp, gm) = (
            t.evaluate(&xp, false).unwrap(),
            t.evaluate(&xm, false).unwrap(),
        );
        let fd_obj = (gp.objective - gm.objective) / (2.0 * h);
        let g_obj = e.grad.as_ref().unwrap()[c];
        assert!(
            (fd_obj - g_obj).abs() <= 1e-5 * (1.0 + fd_obj.abs()),
            "cost gradient {c}: {g_obj} vs {fd_obj}"
        );
        for r in 0..t.plan.m {
            let fd = (gp.g[r] - gm.g[r]) / (2.0 * h);
            let err = (fd - dense[r][c]).abs() / (1.0 + fd.abs());
            let fam = rows[r].family;
            *seen.entry(fam).or_default() += 1;
            let w = worst.entry(fam).or_default();
            *w = w.max(err);
        }
    }
    for (fam, w) in &worst {
        assert!(
            *w < 1e-5,
            "{}: worst relative Jacobian error {w:e}",
            fam.name()
        );
    }
    for fam in [
        Family::Torque,
        Family::FrictionCone,
        Family::ContactGeometry,
        Family::Discrete,
        Family::VelocityLimit,
    ] {
        assert!(
            seen.contains_key(&fam),
            "family {} not exercised",
            fam.name()
        );
    }
}

#[test]
fn ipopt_derivative_checker_passes() {
    let t = Transcription::new(common::biped_weight_shift(2).resolve().unwrap()).unwrap();
    let mut nlp = MotionNlp::new(t);
    // Ipopt perturbs the start point by up to 10 by default (joint angles of +-10 rad); check
    // near the realistic start instead.
    let solver = IpoptSolver::new().option_num("point_perturbation_radius", 0.01);
    let check = solver.check_derivatives(&mut nlp).unwrap();
    assert!(check.passed(), "{} errors:\n{}", check.errors, check.report);
}
