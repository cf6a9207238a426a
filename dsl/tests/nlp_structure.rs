//! The declared program structure (`constraints::structure`, `Plan::new`, which evaluates
//! nothing) against what an evaluation actually yields, on every test spec and every example
//! spec, in every enclosure mode: the same rows (origin, bounds, subtracted variable) in the
//! same order on every interval, and the same control-point rows touching the same variables.

use crate::common;
use crate::examples;

use mcmotion::constraints::{limit_rows, Context, Family};
use mcmotion::core::Scalar;
use mcmotion::enclosure::Enclosure;
use mcmotion::nlp::{interval_input, interval_rows, Transcription};
use mcmotion::problem::{ConstraintSpec, Duration, Phase, Problem, Scope};
use std::collections::{BTreeMap, BTreeSet};

#[mcmotion::constraint]
fn knee_times_com<S: Scalar>(ctx: &Context<S>) -> S {
    ctx.q("l_knee") * ctx.com()[2].clone()
}

/// Declared vs evaluated at `x`; returns the families seen.
fn check_at(t: &Transcription, x: &[f64], what: &str) -> Vec<Family> {
    let (r, l, plan) = (&t.resolved, &t.layout, &t.plan);
    let cv = mcmotion::ctrl::evaluate(l, &plan.ctrl_deps, &plan.fixed_durations, x);
    let mut families = Vec::new();
    let mut next_row = 0;
    for ip in &plan.intervals {
        let (j, k) = (ip.phase, ip.span);
        assert_eq!(
            ip.row_start, next_row,
            "{what}: rows of phase {j} interval {k} start"
        );
        let input = interval_input(l, &cv, j, k, x);
        let out = interval_rows(r, l, j, k, &plan.span_matrices[j][k], &input).unwrap();
        let evaluated: Vec<_> = out.rows.iter().map(|row| row.info).collect();
        assert_eq!(evaluated, ip.info, "{what}: phase {j} interval {k}");
        let floating: Vec<(usize, usize)> = ip
            .info
            .iter()
            .enumerate()
            .filter_map(|(i, info)| info.subtract.map(|v| (i, v)))
            .collect();
        let planned: Vec<(usize, usize)> =
            ip.floating.iter().map(|&(i, p)| (i, ip.deps[p])).collect();
        assert_eq!(floating, planned, "{what}: subtracted variables");
        families.extend(ip.info.iter().map(|i| i.family));
        next_row += ip.info.len();
    }
    assert_eq!(plan.limit_start, next_row, "{what}");
    let limits = limit_rows(r, l, &plan.ctrl_deps, &cv);
    assert_eq!(
        limits.len(),
        plan.limits.len(),
        "{what}: control-point rows"
    );
    for (lr, (info, deps)) in limits.iter().zip(&plan.limits) {
        assert_eq!((&lr.info, &lr.deps), (info, deps), "{what}");
        families.push(info.family);
    }
    assert_eq!(plan.m, plan.limit_start + plan.limits.len(), "{what}");
    assert_eq!(plan.jacobian_structure().len(), plan.nnz, "{what}");
    // Every derivative lies in its row's declared columns: the evaluation checks that the
    // entries a row's sparsity leaves out are zero (`nlp::sparsity`).
    let e = t
        .evaluate(x, true)
        .unwrap_or_else(|e| panic!("{what}: {e:?}"));
    assert_eq!(e.jac.map(|j| j.len()), Some(plan.nnz), "{what}");
    families.sort();
    families.dedup();
    families
}

fn check(p: &Problem, what: &str) -> Vec<Family> {
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let families = check_at(&t, &t.start.x, what);
    // Elsewhere than the start: the structure must not depend on the values.
    let x = common::perturbed(&t.start.x, 7);
    assert_eq!(check_at(&t, &x, what), families);
    families
}

const MODES: [Enclosure; 3] = [Enclosure::Bernstein, Enclosure::Extrema, Enclosure::Grid(3)];

#[test]
fn declared_structure_matches_evaluation_on_the_test_specs() {
    let mut seen = Vec::new();
    for mode in MODES {
        let mut p = common::biped_all_families(2);
        p.options.enclosure = mode;
        p.constrain(ConstraintSpec::custom(
            knee_times_com {},
            f64::NEG_INFINITY,
            0.5,
            Scope::phases(&["shift"]),
        ));
        seen.extend(check(&p, &format!("biped, all families, {mode:?}")));
        seen.extend(check(&common::arm(mode), &format!("arm, {mode:?}")));
        let mut w = common::biped_weight_shift(3);
        w.options.enclosure = mode;
        seen.extend(check(&w, &format!("biped weight shift, {mode:?}")));
        let mut c = common::biped_clearance(2);
        c.options.enclosure = mode;
        seen.extend(check(&c, &format!("biped clearance, {mode:?}")));
    }
    seen.sort();
    seen.dedup();
    for f in common::ALL_FAMILIES
        .iter()
        .chain([&Family::Custom, &Family::Clearance])
    {
        assert!(seen.contains(f), "no spec exercises {f:?}");
    }
}

#[test]
fn declared_structure_matches_evaluation_on_the_example_specs() {
    let specs = [
        ("table_lean", examples::table_lean()),
        (
            "platform_walk",
            examples::platform_walk(Some((560.0, 580.0))),
        ),
        ("kick", examples::kick(false)),
        ("kick_hand", examples::kick(true)),
        ("sit", examples::sit()),
        ("table_lean_clear", examples::table_lean_clear()),
        ("platform_walk_clear", examples::platform_walk_clear(None)),
    ];
    for (name, p) in specs {
        let families = check(&p, name);
        assert_eq!(
            families.contains(&Family::Clearance),
            name.ends_with("_clear"),
            "{name}"
        );
    }
}

/// A contact row is declared over the base's dofs, the joints from the base to its foot and
/// the duration only; a torque row of the lifted leg over the base and that leg (it carries
/// no contact); every other row over all of its interval's columns.
#[test]
fn rows_are_declared_over_the_joints_that_move_them() {
    let mut p = common::biped_weight_shift(3);
    p.phase(Phase::new("lift", Duration::free(0.3, 1.0), 2, &["left"]));
    let t = Transcription::new(p.resolve().unwrap()).unwrap();
    let (r, plan) = (&t.resolved, &t.plan);
    let dof_of: BTreeMap<usize, usize> = t.layout.owned_ctrl().map(|(_, d, _, v)| (v, d)).collect();
    let base = r.model.base.ndof();
    let side = |s: &str| -> BTreeSet<usize> {
        (0..r.model.nv())
            .filter(|&d| d < base || r.model.joints[d - base].name.starts_with(s))
            .collect()
    };
    let (mut contact, mut torque) = (0, 0);
    for ip in &plan.intervals {
        for (i, info) in ip.info.iter().enumerate() {
            let cols = &ip.sparsity.patterns[ip.sparsity.of_row[i]];
            let dofs: BTreeSet<usize> = cols
                .iter()
                .filter_map(|&c| dof_of.get(&ip.deps[c]).copied())
                .collect();
            let lifted = ip.phase == 1;
            let expected = match info.family {
                Family::ContactGeometry => {
                    let name = &r.contacts[r.phase_contacts[ip.phase][info.item / 6]].name;
                    contact += 1;
                    side(if name == "left" { "l_" } else { "r_" })
                }
                Family::Torque
                    if lifted && r.model.joints[info.item - base].name.starts_with("r_") =>
                {
                    torque += 1;
                    side("r_")
                }
                _ => {
                    assert_eq!(cols.len(), ip.deps.len(), "{info:?}");
                    continue;
                }
            };
            assert_eq!(dofs, expected, "{info:?}");
            // The free duration is among the columns (the Taylor coefficients are in time).
            assert!(ip.t_pos.is_some_and(|p| cols.contains(&p)), "{info:?}");
        }
    }
    assert!(
        contact > 0 && torque > 0,
        "{contact} contact rows, {torque} torque rows"
    );
    let dense: usize = plan
        .intervals
        .iter()
        .map(|ip| ip.info.len() * ip.deps.len())
        .sum::<usize>()
        + plan.limits.iter().map(|(_, d)| d.len()).sum::<usize>();
    assert!(plan.nnz < dense, "{} declared of {dense}", plan.nnz);
    // Every derivative lies in its row's columns, at the start and elsewhere.
    for x in [t.start.x.clone(), common::perturbed(&t.start.x, 3)] {
        t.evaluate(&x, true).unwrap();
    }
}
