//! A deterministic, human-readable summary of a transcribed problem: what a specification
//! generates (variables by block with their bounds, constraint rows by family and phase with
//! their enclosure modes, Jacobian and Hessian non-zeros, cost terms, phases, Taylor order,
//! Ne). It holds no initial guess values and no floating-point results, so it is stable
//! across machines and suited to snapshot tests: a change to what a spec generates shows up
//! as a diff.
//!
//! ```
//! # use mcmotion::problem::{Duration, Phase, Problem};
//! # use mcmotion::core::{BaseKind, Model};
//! # let model = Model::from_urdf_file("../tests/data/robots/ur5_robot.urdf", BaseKind::Fixed).unwrap();
//! let mut p = Problem::new(model);
//! p.phase(Phase::new("move", Duration::Fixed(1.0), 3, &[]));
//! let text = mcmotion::summary::problem_summary(&p).unwrap();
//! assert!(text.contains("phase `move`: 3 intervals"));
//! ```

use crate::constraints::Family;
use crate::enclosure::{count, Enclosure};
use crate::nlp::Transcription;
use crate::problem::{
    Beta, ContactRows, DiscreteKind, Duration, Friction, Problem, ProblemError, Resolved,
    ResolvedQuantity, COMPONENT_NAMES,
};
use mcmotion_core::BaseKind;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Transcribes `p` and summarises it.
pub fn problem_summary(p: &Problem) -> Result<String, ProblemError> {
    Ok(summary(&Transcription::of(p)?))
}

fn range(lo: f64, hi: f64) -> String {
    let l = if lo == f64::NEG_INFINITY {
        "(-inf".to_string()
    } else {
        format!("[{lo}")
    };
    let h = if hi == f64::INFINITY {
        "inf)".to_string()
    } else {
        format!("{hi}]")
    };
    format!("{l}, {h}")
}

fn enclosure_name(e: Enclosure, order: usize) -> String {
    let n = count(e, order);
    match e {
        Enclosure::Bernstein => {
            format!("Bernstein ({n} coefficients; two bounds: a row each and a margin row)")
        }
        Enclosure::Extrema => format!("extrema ({n} values)"),
        Enclosure::Grid(k) => format!("grid ({k} samples, not guaranteed)"),
    }
}

fn phase_list(names: &[String], phases: &[usize]) -> String {
    if phases.len() == names.len() {
        "all phases".to_string()
    } else {
        let v: Vec<&str> = phases.iter().map(|&j| names[j].as_str()).collect();
        format!("[{}]", v.join(", "))
    }
}

/// The summary of a transcription (see the module documentation).
pub fn summary(t: &Transcription) -> String {
    let mut s = String::new();
    header(&mut s, t);
    environment(&mut s, t);
    phases(&mut s, t);
    variables(&mut s, t);
    constraint_rows(&mut s, t);
    user_constraints(&mut s, t);
    s
}

/// Problem, robot and options.
// Why long: the summary's header lines in print order.
fn header(w: &mut String, t: &Transcription) {
    let r = &t.resolved;
    let o = &r.options;
    let m = &r.model;
    let _ = writeln!(w, "problem `{}`", r.name);
    let base = match m.base {
        BaseKind::Fixed => "fixed",
        BaseKind::FreeFlyer => "free-flyer",
    };
    let _ = writeln!(
        w,
        "robot `{}`: {base} base, {} dofs ({} joints), mass {:.3} kg",
        m.name,
        m.nv(),
        m.joints.len(),
        m.total_mass()
    );
    for warning in &m.source.warnings {
        let _ = writeln!(w, "URDF warning: {warning}");
    }
    let _ = match o.contact_rows {
        ContactRows::Coefficients => writeln!(
            w,
            "Taylor order {}, Ne {} (contact rows on coefficients 0..={}), contact tolerance {}",
            o.order, o.ne, o.ne, o.contact_tolerance
        ),
        ContactRows::Knots => {
            let left_out = match t.resolved.dependent_knots.len() {
                0 => String::new(),
                n => format!("; {n} left out, imposed by the others at the start"),
            };
            writeln!(
                w,
                "Taylor order {}, contact rows at the knots (within +-{:e}{left_out}), drift {} m",
                o.order,
                crate::constraints::KNOT_SLACK,
                o.drift,
            )
        }
    };
    let _ = writeln!(w, "enclosure: {}", enclosure_name(o.enclosure, o.order));
    let on = |b: bool| if b { "on" } else { "off" };
    let _ = writeln!(
        w,
        "URDF limits: position {}, velocity {}, torque {}",
        on(o.position_limits),
        on(o.velocity_limits),
        on(o.torque_limits)
    );
    let _ = match o.beta {
        Beta::Fixed => writeln!(w, "beta: fixed at 1"),
        Beta::Optimised { lower, upper } => writeln!(
            w,
            "beta: optimised in {} (first contact of each phase fixed at 1)",
            range(lower, upper)
        ),
    };
    let _ = writeln!(
        w,
        "cost: {} * total duration + {} * sum_joints int tau^2 dt + {} * sum_dofs int jerk^2 dt",
        o.cost.a, o.cost.b, o.cost.c
    );
    let grid = matches!(o.enclosure, crate::enclosure::Enclosure::Grid(_));
    let _ = match o.refine {
        _ if grid => writeln!(w, "verifier: {} samples per interval", o.verifier_samples),
        0 => writeln!(w, "verifier: {} samples per interval", o.verifier_samples),
        n => writeln!(
            w,
            "verifier: {} samples per interval; phases it finds violated are refined and \
             solved again, up to {n} rounds",
            o.verifier_samples
        ),
    };
    if let Some(p) = &t.projection {
        let _ = writeln!(
            w,
            "start: moved onto the equality rows (worst row {:.1e} -> {:.1e} in {} steps, \
             largest change {:.1e})",
            p.before, p.after, p.steps, p.moved
        );
    }
}

/// Surfaces and contacts.
fn environment(w: &mut String, t: &Transcription) {
    let r = &t.resolved;
    let m = &r.model;
    let _ = writeln!(w, "\nsurfaces ({}):", r.surfaces.len());
    for sf in &r.surfaces {
        let _ = writeln!(w, "  `{}`: friction {}", sf.name, sf.friction);
    }
    let _ = writeln!(w, "contacts ({}):", r.contacts.len());
    for c in &r.contacts {
        let floating: Vec<&str> = (0..6)
            .filter(|&k| c.target[k].is_floating())
            .map(|k| COMPONENT_NAMES[k])
            .collect();
        let _ = writeln!(
            w,
            "  `{}`: frame `{}` on `{}`, {} points, mu {}, floating [{}]",
            c.name,
            m.frames[c.frame].name,
            r.surfaces[c.surface].name,
            c.points.len(),
            c.mu,
            floating.join(", ")
        );
    }
}

/// Phases with their intervals, durations and contacts.
fn phases(w: &mut String, t: &Transcription) {
    let r = &t.resolved;
    let total: usize = t.layout.spans.iter().sum();
    let _ = writeln!(w, "\nphases ({}, {total} intervals):", r.phases.len());
    for (j, p) in r.phases.iter().enumerate() {
        let d = match p.duration {
            Duration::Fixed(v) => format!("fixed {v} s"),
            Duration::Free { lower, upper, init } => {
                format!("free in {} s (initial {init})", range(lower, upper))
            }
        };
        let cs: Vec<&str> = r.phase_contacts[j]
            .iter()
            .map(|&c| r.contacts[c].name.as_str())
            .collect();
        let flight = if cs.is_empty() && r.model.base == BaseKind::FreeFlyer {
            let tol = r.options.flight_tolerance_for(&r.model);
            format!(" (flight: |D2| <= {} N, N m)", three_significant(tol))
        } else {
            fading(r, j)
        };
        let _ = writeln!(
            w,
            "  phase `{}`: {} intervals, duration {d}, contacts [{}]{flight}",
            p.name,
            p.count(),
            cs.join(", ")
        );
    }
}

/// The decision vector's blocks and their bounds.
fn variables(w: &mut String, t: &Transcription) {
    let _ = writeln!(w, "\nvariables: {}", t.layout.n);
    for b in &t.layout.blocks {
        let idx = b.start..b.start + b.len;
        let lo = &t.start.lower[idx.clone()];
        let hi = &t.start.upper[idx];
        let bounded = lo
            .iter()
            .zip(hi)
            .filter(|(l, h)| l.is_finite() || h.is_finite())
            .count();
        let mut line = format!("  {}: {}", b.name, b.len);
        if b.len > 0 {
            let fin_lo = lo.iter().copied().filter(|v| v.is_finite());
            let fin_hi = hi.iter().copied().filter(|v| v.is_finite());
            let min_lo = fin_lo.fold(f64::INFINITY, f64::min);
            let max_hi = fin_hi.fold(f64::NEG_INFINITY, f64::max);
            if bounded == 0 {
                line += ", unbounded";
            } else {
                let _ = write!(
                    line,
                    ", {bounded} bounded, bounds within {}",
                    range(
                        if min_lo.is_finite() {
                            min_lo
                        } else {
                            f64::NEG_INFINITY
                        },
                        if max_hi.is_finite() {
                            max_hi
                        } else {
                            f64::INFINITY
                        }
                    )
                );
            }
        }
        let _ = writeln!(w, "{line}");
    }
}

/// Row counts by family and phase, and the Hessian.
// Why long: the summary's row counts, one line per family, in print order.
fn constraint_rows(w: &mut String, t: &Transcription) {
    let r = &t.resolved;
    let o = &r.options;
    let phase_names: Vec<String> = r.phases.iter().map(|p| p.name.clone()).collect();
    let rows = t.plan.rows();
    let _ = writeln!(
        w,
        "\nconstraint rows: {}, Jacobian non-zeros: {}",
        t.plan.m, t.plan.nnz
    );
    let _ = match &t.hessian {
        Some(h) => writeln!(
            w,
            "Hessian of the Lagrangian: exact, {} non-zeros (lower triangle)",
            h.structure.len()
        ),
        None => writeln!(w, "Hessian of the Lagrangian: limited-memory (L-BFGS)"),
    };
    // (family, phase) -> (rows, intervals with rows, items)
    type Counts = (usize, Vec<usize>, Vec<usize>);
    let mut by: BTreeMap<(Family, usize), Counts> = BTreeMap::new();
    for row in &rows {
        let e = by.entry((row.family, row.phase)).or_default();
        e.0 += 1;
        if let Some(k) = row.interval {
            if !e.1.contains(&k) {
                e.1.push(k);
            }
        }
        if !e.2.contains(&row.item) {
            e.2.push(row.item);
        }
    }
    let mode = |f: Family| -> String {
        match f {
            Family::PositionLimit | Family::VelocityLimit => {
                "control points (B-spline hull)".to_string()
            }
            Family::ContactGeometry | Family::FloatingContact => match o.contact_rows {
                ContactRows::Coefficients => format!(
                    "Taylor coefficients 0..={}, band +-{}",
                    o.ne, o.contact_tolerance
                ),
                ContactRows::Knots => format!(
                    "at the stance's knots and ends within +-{:e}, bands for a drift of {} m: {}",
                    crate::constraints::KNOT_SLACK,
                    o.drift,
                    enclosure_name(o.enclosure, o.order)
                ),
            },
            Family::ContactDrift => format!("through the contact bands, drift {} m", o.drift),
            Family::Discrete => "at an instant".to_string(),
            Family::SeparatingPlane => {
                "|n|^2 <= 1, one per link shape, box and interval".to_string()
            }
            Family::FrictionCone => {
                let model = match o.friction {
                    Friction::Cone => "quadratic cone",
                    Friction::Pyramid => "pyramid, 4 facets per point",
                };
                format!("{model}; {}", enclosure_name(o.enclosure, o.order))
            }
            Family::Torque | Family::Bound | Family::Custom | Family::Clearance => {
                enclosure_name(o.enclosure, o.order)
            }
        }
    };
    for ((f, j), (n, ks, items)) in &by {
        let per = if ks.is_empty() {
            String::new()
        } else {
            format!(" over {} intervals", ks.len())
        };
        let _ = writeln!(
            w,
            "  {} in `{}`: {n} rows{per}, {} items; {}",
            f.name(),
            phase_names[*j],
            items.len(),
            mode(*f)
        );
    }
}

/// Bounds, custom and discrete constraints.
fn user_constraints(w: &mut String, t: &Transcription) {
    let r = &t.resolved;
    let m = &r.model;
    let phase_names: Vec<String> = r.phases.iter().map(|p| p.name.clone()).collect();
    let names = m.dof_names();
    let _ = writeln!(
        w,
        "\nuser constraints: {} bounds, {} custom, {} discrete",
        r.bounds.len(),
        r.customs.len(),
        r.discrete.len()
    );
    for b in &r.bounds {
        let what = match b.quantity {
            ResolvedQuantity::BaseWrench(_) => "base wrench",
            ResolvedQuantity::FramePosition(..) => "frame position",
            ResolvedQuantity::FrameOrientation(..) => "frame orientation",
            ResolvedQuantity::Com(_) => "centre of mass",
            ResolvedQuantity::Dof(_) => "coordinate",
        };
        let _ = writeln!(
            w,
            "  bound ({what}) {} in {} during {}",
            b.label,
            range(b.lower, b.upper),
            phase_list(&phase_names, &b.phases)
        );
    }
    for c in &r.customs {
        let mut used: Vec<String> = Vec::new();
        used.extend(c.names.dofs.iter().map(|(n, _)| format!("dof {n}")));
        used.extend(c.names.frames.iter().map(|(n, _)| format!("frame {n}")));
        used.extend(c.names.contacts.iter().map(|(n, _)| format!("contact {n}")));
        let _ = writeln!(
            w,
            "  custom {} in {} during {} (uses [{}])",
            c.label,
            range(c.lower, c.upper),
            phase_list(&phase_names, &c.phases),
            used.join(", ")
        );
    }
    for d in &r.discrete {
        let what = match &d.kind {
            DiscreteKind::Posture(v) => {
                let l: Vec<String> = v
                    .iter()
                    .map(|(k, val)| format!("{} = {val:.6}", names[*k]))
                    .collect();
                format!(": {}", l.join(", "))
            }
            DiscreteKind::Rest => String::new(),
            DiscreteKind::FrameAt(_, p) => {
                let l: Vec<String> = p
                    .iter()
                    .zip(["x", "y", "z"])
                    .filter_map(|(v, a)| v.map(|v| format!("{a} = {v:.6}")))
                    .collect();
                format!(": {}", l.join(", "))
            }
        };
        let _ = writeln!(w, "  {}{what}", d.label);
    }
}

/// The contacts of phase `j` that fade in or out (`Resolved::fades`), as ` (NAME fades
/// in, ...)`, or nothing.
fn fading(r: &Resolved, j: usize) -> String {
    let words: Vec<String> = (r.phase_contacts[j].iter().zip(&r.fades[j]))
        .filter_map(|(&c, fade)| {
            let how = match *fade {
                (true, true) => "fades in and out",
                (true, false) => "fades in",
                (false, true) => "fades out",
                (false, false) => return None,
            };
            Some(format!("{} {how}", r.contacts[c].name))
        })
        .collect();
    if words.is_empty() {
        String::new()
    } else {
        format!(" ({})", words.join(", "))
    }
}

/// Positive `v` to three significant digits, without trailing zeros (`10`, `9.55`, `0.5`,
/// `0.001`).
fn three_significant(v: f64) -> String {
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::three_significant;

    #[test]
    fn tolerances_print_with_three_significant_digits() {
        let printed: Vec<String> = [10.0, 9.5499, 1.962, 0.5, 0.001, 477.0]
            .iter()
            .map(|&v| three_significant(v))
            .collect();
        assert_eq!(printed, ["10", "9.55", "1.96", "0.5", "0.001", "477"]);
    }
}
