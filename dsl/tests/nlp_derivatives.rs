//! Every constraint family's Jacobian and the cost gradient equal central finite differences
//! at perturbed points, and Ipopt's own derivative checker agrees.

use crate::common;

use mcmotion::constraints::Family;
use mcmotion::enclosure::Enclosure;
use mcmotion::nlp::{MotionNlp, Transcription};
use mcmotion::solver::IpoptSolver;
use std::collections::BTreeMap;

/// Per family: worst relative error of the Jacobian against central differences at a
/// perturbed point, entries above 1e-4, entries checked. The cost gradient is asserted.
fn check(p: &mcmotion::problem::Problem) -> BTreeMap<Family, (f64, usize, usize)> {
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let x = common::perturbed(&t.start.x, 7);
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
    let mut worst: BTreeMap<Family, (f64, usize, usize)> = BTreeMap::new();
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
            let w = worst.entry(rows[r].family).or_default();
            w.0 = w.0.max(err);
            w.1 += usize::from(err > 1e-4);
            w.2 += 1;
        }
    }
    worst
}

#[test]
fn jacobian_of_every_family_matches_finite_differences() {
    for mode in [Enclosure::Bernstein, Enclosure::Extrema, Enclosure::Grid(3)] {
        let mut p = common::biped_all_families(2);
        p.options.enclosure = mode;
        let worst = check(&p);
        for (fam, (w, bad, total)) in &worst {
            match mode {
                // Extrema rows switch when a stationary point crosses an interval end; the
                // finite difference straddles such switches for a few entries.
                Enclosure::Extrema => assert!(
                    *bad * 200 <= *total,
                    "{mode:?} {}: {bad} of {total} entries off, worst {w:e}",
                    fam.name()
                ),
                _ => assert!(
                    *w < 1e-4,
                    "{mode:?} {}: worst relative Jacobian error {w:e}",
                    fam.name()
                ),
            }
        }
        for fam in common::ALL_FAMILIES {
            assert!(
                worst.contains_key(&fam),
                "{mode:?}: family {} not exercised",
                fam.name()
            );
        }
    }
}

#[test]
fn clearance_jacobian_matches_finite_differences() {
    for mode in [Enclosure::Bernstein, Enclosure::Grid(3)] {
        let mut p = common::biped_clearance(2);
        p.options.enclosure = mode;
        let worst = check(&p);
        let (w, _, total) = worst[&Family::Clearance];
        assert!(
            total > 0 && w < 1e-4,
            "{mode:?}: worst relative Jacobian error {w:e}"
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
