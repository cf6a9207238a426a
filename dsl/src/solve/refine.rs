//! Refinement: the same motion on shorter intervals, where the verifier finds a bound broken
//! that Ipopt's rows say holds.
//!
//! A row encloses the order-`K` Taylor polynomial of its quantity on an interval, plus a
//! margin for the truncation estimated from the last coefficient (`|a_K| w^K`). Where the
//! motion is fast for its interval (a joint turning 4 rad/s on a 0.3 s interval), the terms
//! `a_i w^i` do not decay, the estimate falls short (measured on `platform_walk`: by a factor
//! of up to 1400), and the polynomial at an interval's ends misses the quantity by more than
//! the margin. The dense verifier, which evaluates the motion itself, sees it. Halving every
//! interval of such a phase divides the truncation by about `2^(K+1)`.
//!
//! So after a solve that passes Ipopt's test, the phases with a verified violation of a
//! Taylor-enclosed family (torque, friction, bounds, custom, clearance; above [`VIOLATION`],
//! relative) get twice their intervals: every span's midpoint is inserted as a knot
//! ([`ClampedCubic::refined`]), so the start of the next solve is exactly the motion found
//! (durations, force weights, floating components the same; each separating plane shared by
//! the two halves of its interval), and Ipopt solves again from there. At most
//! `Options::refine` rounds; every round is reported (`Solution::refinements`). A refined
//! solve that fails leaves the converged one, its round reported. Bernstein and Extrema
//! enclosures only: the Grid baseline promises nothing between its samples, and what it lets
//! through there is what it is compared for.

use crate::check::VerifierReport;
use crate::constraints::{Family, RowInfo};
use crate::ctrl;
use crate::layout::Layout;
use crate::nlp::{Duals, Transcription};
use crate::problem::{Problem, ProblemError};
use mcmotion_core::bspline::ClampedCubic;
use serde::Serialize;
use std::collections::HashMap;

/// A verified violation above this (relative, as the verifier reports it) marks its phase
/// for refinement: what Ipopt's own feasibility tolerance can leave is far below it.
pub const VIOLATION: f64 = 1e-6;

/// One refinement round: what was refined and how the solve from there went.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Refinement {
    /// The phases whose intervals were doubled, or whose margins were raised.
    pub phases: Vec<String>,
    /// Intervals of every phase after it.
    pub intervals: Vec<usize>,
    /// Constraint functions whose margins were raised to their proved tails (a margin round,
    /// `solve::refinement`); 0 where the intervals were halved.
    pub margins: usize,
    /// The worst verified violation that called for it (relative).
    pub worst_before: f64,
    /// Ipopt's status of the solve from the refined start.
    pub status: String,
    /// Its iterations.
    pub iterations: usize,
    /// Its wall time (s).
    pub seconds: f64,
    /// Its wall-time bound (s; `Options::refine_time`).
    pub time_limit: f64,
    /// Whether the bound stopped it (its last iterate was then verified and ranked).
    pub timed_out: bool,
    /// Whether its motion is the best seen so far (see [`Solution::refinements`]); when
    /// not, the motion returned is an earlier one.
    ///
    /// [`Solution::refinements`]: crate::solve::Solution::refinements
    pub improved: bool,
}

/// The phases (indices) with a verified violation of a Taylor-enclosed family, in order.
pub fn phases_to_refine(t: &Transcription, report: &VerifierReport) -> Vec<usize> {
    let mut out: Vec<usize> = report
        .violations
        .iter()
        .filter(|v| v.worst > VIOLATION)
        .filter_map(|v| t.resolved.phases.iter().position(|p| p.name == v.phase))
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// `problem` with the intervals of `phases` doubled, starting from the motion that `x`
/// encodes in `t` (the transcription of `problem`), exactly.
pub fn refined(
    problem: &Problem,
    t: &Transcription,
    x: &[f64],
    phases: &[usize],
) -> Result<Problem, ProblemError> {
    let mut p = problem.clone();
    // The counts `t` was transcribed with (chosen by mcmotion where the problem left them).
    for (ph, &n) in p.phases.iter_mut().zip(&t.layout.spans) {
        ph.intervals = Some(n);
    }
    for &j in phases {
        p.phases[j].intervals = Some(2 * t.layout.spans[j]);
    }
    let fine = Layout::new(&p.resolve()?);
    let coarse = &t.layout;
    let cv = ctrl::evaluate(coarse, &t.plan.ctrl_deps, &t.plan.fixed_durations, x);
    let mut y = vec![0.0; fine.n];
    for j in 0..coarse.spans.len() {
        let split = phases.contains(&j);
        for d in 0..coarse.nv {
            let old = &cv.value[d][j];
            let new = match split {
                true => ClampedCubic::new(coarse.spans[j]).refined(old),
                false => old.clone(),
            };
            for (i, v) in new.iter().enumerate() {
                if let Some(var) = fine.ctrl_var(j, d, i) {
                    y[var] = *v;
                }
            }
        }
    }
    for (f, c) in copied_vars(coarse, &fine, phases).iter().enumerate() {
        if let Some(c) = c {
            y[f] = x[*c];
        }
    }
    p.warm_start(y);
    // The refined start is a converged motion: its new knots lie within the contact band, and
    // moving them onto the knot rows would undo what the warm multipliers were for.
    p.options.project_start = false;
    Ok(p)
}

/// For each variable of `fine` that is one of `coarse`'s carried over: force weights,
/// durations, separating planes (each shared by its interval's halves), floating components,
/// and the control points of the phases not refined.
fn copied_vars(coarse: &Layout, fine: &Layout, phases: &[usize]) -> Vec<Option<usize>> {
    let mut from = vec![None; fine.n];
    for j in 0..coarse.spans.len() {
        let split = phases.contains(&j);
        for d in (0..coarse.nv).filter(|_| !split) {
            for i in 0..coarse.n_ctrl(j) {
                if let (Some(f), Some(c)) = (fine.ctrl_var(j, d, i), coarse.ctrl_var(j, d, i)) {
                    from[f] = Some(c);
                }
            }
        }
        for (b, c) in fine.beta[j].iter().zip(&coarse.beta[j]) {
            if let (Some(b), Some(c)) = (b, c) {
                from[*b] = Some(*c);
            }
        }
        if let (Some(f), Some(c)) = (fine.duration[j], coarse.duration[j]) {
            from[f] = Some(c);
        }
        for (k, planes) in fine.planes[j].iter().enumerate() {
            let parent = &coarse.planes[j][if split { k / 2 } else { k }];
            for (f, c) in planes.iter().zip(parent) {
                for o in 0..6 {
                    from[f + o] = Some(c + o);
                }
            }
        }
    }
    for (f, c) in fine.floating.iter().zip(&coarse.floating) {
        for (f, c) in f.iter().zip(c) {
            if let (Some(f), Some(c)) = (f, c) {
                from[*f] = Some(*c);
            }
        }
    }
    from
}

/// Starting multipliers for `fine`, the refinement of `coarse` on `phases`, from `coarse`'s
/// multipliers `duals`. A row of a refined phase's interval takes its parent's multiplier
/// (same family, item and index on the interval it halves), shared equally among the rows
/// that take it, so the pair pulls on the motion as the parent did; a row of another phase
/// takes its own. Bound multipliers follow the variables [`refined`] carries over; rows and
/// variables with no parent (the refined phases' control points and their rows) start at
/// zero.
pub fn refined_duals(
    coarse: &Transcription,
    duals: &Duals,
    fine: &Transcription,
    phases: &[usize],
) -> Duals {
    type Key = (Family, usize, Option<usize>, usize, usize);
    let key = |r: &RowInfo, interval: Option<usize>| (r.family, r.phase, interval, r.item, r.index);
    let coarse_rows = coarse.plan.rows();
    let parents: HashMap<Key, usize> = coarse_rows
        .iter()
        .enumerate()
        .map(|(i, r)| (key(r, r.interval), i))
        .collect();
    let parent: Vec<Option<usize>> = fine
        .plan
        .rows()
        .iter()
        .map(|r| match (phases.contains(&r.phase), r.interval) {
            (false, k) => parents.get(&key(r, k)).copied(),
            (true, Some(k)) => parents.get(&key(r, Some(k / 2))).copied(),
            (true, None) => None,
        })
        .collect();
    let mut shares = vec![0usize; coarse_rows.len()];
    for p in parent.iter().flatten() {
        shares[*p] += 1;
    }
    // Multipliers of another length (not `coarse`'s) give zeros rather than a panic.
    let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
    let g = parent
        .iter()
        .map(|p| p.map_or(0.0, |p| at(&duals.g, p) / shares[p] as f64))
        .collect();
    let from = copied_vars(&coarse.layout, &fine.layout, phases);
    let bound = |v: &[f64]| from.iter().map(|c| c.map_or(0.0, |c| at(v, c))).collect();
    Duals {
        g,
        x_l: bound(&duals.x_l),
        x_u: bound(&duals.x_u),
    }
}
