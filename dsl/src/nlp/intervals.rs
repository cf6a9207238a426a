//! The interval count of a phase that leaves it out, chosen from the start motion.
//!
//! A row encloses the order-`K` Taylor polynomial of its quantity on an interval plus a
//! margin `sqrt((a_K w^K)² + (1e-3 scale)²)` for the omitted tail (`constraints::margin`).
//! Where the true tail is larger, a solution on the bound is violated between the optimiser's
//! rows, the verifier sees it, and refinement solves again on halved intervals. So before
//! the first solve each phase starts on intervals of at most
//! [`AUTO_WIDTH`](crate::problem::AUTO_WIDTH) at its shortest duration, and every interval
//! of the start motion (at its initial durations) is checked: each torque, friction facet,
//! user bound and custom quantity is evaluated exactly at [`SAMPLES`] points and compared
//! with its polynomial. A phase whose tail anywhere exceeds [`TAIL_SHARE`] of the margin, by
//! the ratio `r`, gets `sqrt(r)` times the intervals: the ratio falls as `h` for a bare
//! margin, as `h^(K+1)` where the floor dominates; measured on the examples' starts it fell
//! as about `h^2.3` (`kick`'s `kick` phase: 55 on 1 interval, 0.49 on 8).
//!
//! One check, not a loop: a start's postures come from inverse kinematics at each control
//! point, and on finer intervals their differences become jerks that no interval count
//! removes (measured: the ratios near the phase boundaries of `kick_hand` grew from 2-90 to
//! 30-570 as the counts went from 2 to 64), so only the coarsest start says something about
//! the motion. A start that stands still (`initial posture`) shows no tail: its phases keep
//! the floor. Clearance rows are not part of the check (against boxes their quantity is a
//! separating plane's, not a polynomial of the motion).

use super::eval::interval_input;
use super::plan::Plan;
use crate::constraints::{bound_scale, custom_constraints, friction_cones, quantity_bounds};
use crate::constraints::{torque_limits, Continuous};
use crate::ctrl;
use crate::interval::presence::fraction_series;
use crate::interval::quantities::{quantities, Quantities};
use crate::layout::Layout;
use crate::problem::{Problem, ProblemError, Resolved};
use mcmotion_core::bspline::span_poly_centred;
use mcmotion_core::{BaseKind, Jet, Scalar};

/// Exact evaluations per interval for the check (both ends included).
pub const SAMPLES: usize = 7;
/// Share of the margin the start motion's tail may take: the solution moves otherwise than
/// the start, so the check keeps a factor of 2 in hand.
pub const TAIL_SHARE: f64 = 0.5;
/// Most intervals the check gives a phase.
pub const MOST: usize = 64;
/// Relative width of the margin's floor (as in `constraints::enclosed`).
const MARGIN_FLOOR: f64 = 1e-3;
/// Fewest intervals of a flight phase and of the phases on either side of it. A phase's
/// first three control points per dof come from its C2 junction with the phase before, so
/// on two spans it keeps two free ones: too few for a landing that must stop the robot
/// (measured on the hopper of `tests/flight_phases.rs`: Ipopt finds the problem infeasible
/// on 2 intervals per phase; on 3 it solves it in 13 iterations to an objective of 117.72,
/// on 4 in 14 to 113.20, and 4 leaves a humanoid's landing one more free point).
pub const FLIGHT_FEWEST: usize = 4;

/// `problem` with every phase's interval count: the given ones kept, the others chosen.
pub fn with_intervals(problem: &Problem) -> Result<Problem, ProblemError> {
    let auto: Vec<bool> = problem
        .phases
        .iter()
        .map(|p| p.intervals.is_none())
        .collect();
    let mut p = problem.clone();
    for ph in &mut p.phases {
        if ph.intervals.is_none() {
            ph.intervals = Some(ph.floor_count());
        }
    }
    if p.model.base == BaseKind::FreeFlyer {
        let flight: Vec<bool> = p.phases.iter().map(|ph| ph.contacts.is_empty()).collect();
        for (j, ph) in p.phases.iter_mut().enumerate() {
            let near = |i: Option<usize>| i.is_some_and(|i| flight.get(i) == Some(&true));
            if auto[j] && (flight[j] || near(j.checked_sub(1)) || near(Some(j + 1))) {
                ph.intervals = ph.intervals.map(|n| n.max(FLIGHT_FEWEST));
            }
        }
    }
    if !auto.contains(&true) {
        return Ok(p);
    }
    let ratios = tail_ratios(&p.resolve()?, &auto)?;
    if std::env::var("MCMOTION_INTERVALS_DEBUG").is_ok() {
        let counts: Vec<usize> = p.phases.iter().map(|ph| ph.count()).collect();
        eprintln!("intervals {counts:?} tail ratios {ratios:.3?}");
    }
    for (j, ratio) in ratios.into_iter().enumerate() {
        let n = p.phases[j].count();
        if auto[j] && ratio > 1.0 {
            let more = (n as f64 * ratio.sqrt()).ceil() as usize;
            p.phases[j].intervals = Some(more.clamp(n, MOST.max(n)));
        }
    }
    Ok(p)
}

/// Per phase (0 where not checked): the largest tail over `TAIL_SHARE` times the margin of
/// any checked quantity on any interval of the start motion.
fn tail_ratios(r: &Resolved, auto: &[bool]) -> Result<Vec<f64>, ProblemError> {
    let layout = Layout::new(r);
    let x = layout.initial(r)?.x;
    let plan = Plan::new(r, &layout);
    let cv = ctrl::evaluate(&layout, &plan.ctrl_deps, &plan.fixed_durations, &x);
    let mut out = vec![0.0f64; r.phases.len()];
    for ip in &plan.intervals {
        let (j, k) = (ip.phase, ip.span);
        if !auto[j] {
            continue;
        }
        let input = interval_input(&layout, &cv, j, k, &x);
        let ratio = match r.options.order {
            3 => interval_ratio::<3>(r, &layout, &plan, j, k, &input),
            4 => interval_ratio::<4>(r, &layout, &plan, j, k, &input),
            5 => interval_ratio::<5>(r, &layout, &plan, j, k, &input),
            6 => interval_ratio::<6>(r, &layout, &plan, j, k, &input),
            7 => interval_ratio::<7>(r, &layout, &plan, j, k, &input),
            _ => interval_ratio::<8>(r, &layout, &plan, j, k, &input),
        };
        // A start the physics cannot evaluate is reported by the transcription itself.
        out[j] = out[j].max(ratio.unwrap_or(0.0));
    }
    Ok(out)
}

/// The quantities the check compares, in one order for series and values.
fn checked<T: Scalar>(r: &Resolved, j: usize, q: &Quantities<T>) -> Vec<Continuous<T>> {
    let mut out = Vec::new();
    torque_limits(r, q, &mut out);
    friction_cones(r, j, q, &mut out);
    quantity_bounds(r, j, q, &mut out);
    custom_constraints(r, j, q, &mut out);
    out
}

fn interval_ratio<const K: usize>(
    r: &Resolved,
    layout: &Layout,
    plan: &Plan,
    j: usize,
    k: usize,
    input: &super::interval::IntervalInput<f64>,
) -> Option<f64> {
    let h = input.duration / layout.spans[j] as f64;
    let w = 0.5 * h;
    let span = &plan.span_matrices[j][k];
    let polys: Vec<_> = input
        .ctrl
        .iter()
        .map(|c| span_poly_centred(span, c, &h))
        .collect();
    let jet = |c: &[f64]| Jet::<f64, K>::from_fn(|i| c.get(i).copied().unwrap_or(0.0));
    let q: Vec<_> = polys.iter().map(|p| jet(&p.q)).collect();
    let qd: Vec<_> = polys.iter().map(|p| jet(&p.dq)).collect();
    let qdd: Vec<_> = polys.iter().map(|p| jet(&p.ddq)).collect();
    let betas: Vec<Jet<f64, K>> = input.betas.iter().map(|b| Jet::constant(*b)).collect();
    let n = layout.spans[j];
    let fraction = fraction_series::<f64, K>(k, n, &input.duration);
    let series = checked(
        r,
        j,
        &quantities(r, j, &q, &qd, &qdd, &betas, &fraction).ok()?,
    );
    let mut worst = 0.0f64;
    for i in 0..SAMPLES {
        let s = -w + 2.0 * w * i as f64 / (SAMPLES - 1) as f64;
        let qs: Vec<f64> = polys.iter().map(|p| p.value(&s)).collect();
        let qds: Vec<f64> = polys.iter().map(|p| p.velocity(&s)).collect();
        let qdds: Vec<f64> = polys.iter().map(|p| p.acceleration(&s)).collect();
        let at = (k as f64 + 0.5) / n as f64 + s / input.duration;
        let exact = checked(
            r,
            j,
            &quantities(r, j, &qs, &qds, &qdds, &input.betas, &at).ok()?,
        );
        for (c, e) in series.iter().zip(&exact) {
            let a = &c.value;
            let poly = (0..=K).rev().fold(0.0, |acc, i| acc * s + a.coeff(i));
            let top = a.coeff(K) * w.powi(K as i32);
            let floor = MARGIN_FLOOR * bound_scale(c.spec.lower, c.spec.upper);
            let margin = (top * top + floor * floor).sqrt();
            worst = worst.max((e.value - poly).abs() / (TAIL_SHARE * margin));
        }
    }
    Some(worst)
}
