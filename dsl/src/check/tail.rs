//! The Taylor rows' margin against the true tail (issue 33): the enclosure rows bound the
//! order-`K` series `p` of each continuous constraint on an interval and add a margin,
//! `|a_K| w^K` smoothed (`constraints::margin`), for what the series leaves out. The Taylor
//! models of the proof give a rigorous bound of that tail, `max |g(t) - p(t)|` over the
//! interval; where it exceeds the margin, the rows can hold while the constraint does not,
//! which is how a first solve can end unverified.

use super::proved::interval_models;
use crate::constraints::{bound_scale, continuous, margin, BoxMeasure, Continuous, Family};
use crate::enclosure::{enclosure_values, Enclosure};
use crate::interval::presence::fraction_series;
use crate::interval::quantities::quantities;
use crate::nlp::interval::{interval_motion, IntervalInput};
use crate::nlp::Transcription;
use crate::problem::MarginKey;
use crate::trajectory::Trajectory;
use mcmotion_core::bspline::horner;
use mcmotion_core::rigorous::{Iv, ProofModel};
use mcmotion_core::Jet;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// Pieces of the interval over which a tail model's polynomial is bounded.
const PIECES: usize = 16;

/// One family's margins against the proved tails, over every interval of a motion.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TailReport {
    /// Family name.
    pub family: String,
    /// Constraint functions compared (one per item and interval).
    pub functions: usize,
    /// Functions whose proved tail exceeds their margin.
    pub above: usize,
    /// Of those, functions whose rows' room (the enclosure's distance to its bound) is less
    /// than the excess: where the rows could hold over a violation.
    pub could_hide: usize,
    /// Largest proved tail over its margin.
    pub worst_ratio: f64,
    /// Where the largest ratio is: phase, interval.
    pub at: Option<(String, usize)>,
}

/// One constraint function of one interval: its series, margin, proved tail and room.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Family.
    pub family: Family,
    /// Item (as in [`Family`]).
    pub item: usize,
    /// Its place in the phase's list of continuous constraints (`Resolved::margin_floor`).
    pub place: usize,
    /// The series' coefficients in `s = t - t_mid`, `s in [-w, w]`.
    pub series: Vec<f64>,
    /// The rows' margin, `constraints::margin`.
    pub margin: f64,
    /// Proved bound of `|g(t) - p(t)|` over the interval.
    pub tail: f64,
    /// Distance of the rows' enclosure (the Bernstein hull widened by the margin) to the
    /// nearer bound (negative: a row is violated).
    pub room: f64,
    /// Half the distance between the bounds (infinite with one finite bound).
    pub half_band: f64,
}

/// Compares, on every interval of the motion `x` (`traj`), each continuous constraint's
/// margin with the proved bound of its series' tail, per family ([`interval_comparisons`];
/// tails the models cannot bound are left out). Empty unless the order is 4 (the default;
/// the jets' order is a type parameter) and the enclosure Bernstein.
pub fn margin_against_tail(t: &Transcription, x: &[f64], traj: &Trajectory) -> Vec<TailReport> {
    let r = &t.resolved;
    let mut out: Vec<TailReport> = Vec::new();
    for ((j, k), items) in every_comparison(t, x, traj) {
        for c in items.into_iter().filter(|c| c.tail.is_finite()) {
            let name = c.family.name();
            let i = match out.iter().position(|f| f.family == name) {
                Some(i) => i,
                None => {
                    out.push(TailReport {
                        family: name.into(),
                        functions: 0,
                        above: 0,
                        could_hide: 0,
                        worst_ratio: 0.0,
                        at: None,
                    });
                    out.len() - 1
                }
            };
            let f = &mut out[i];
            f.functions += 1;
            if c.tail > c.margin {
                f.above += 1;
                if c.tail - c.margin > c.room {
                    f.could_hide += 1;
                }
            }
            let ratio = c.tail / c.margin;
            if ratio > f.worst_ratio || ratio.is_nan() {
                f.worst_ratio = if ratio.is_nan() { f64::INFINITY } else { ratio };
                f.at = Some((r.phases[j].name.clone(), k));
            }
        }
    }
    out
}

/// A raised margin is this many times the proved tail it covers: the next solve moves the
/// motion, and its tail with it. On the pendulum under a beam (`dsl/tests/refine.rs`) the
/// tails of the margin round's motion stayed within 1.25 of the first motion's.
pub const FLOOR_FACTOR: f64 = 1.25;

/// A raised margin may take at most this share of the half-width between two bounds; a tail
/// larger than that is the interval's length, which refinement halves.
pub const FLOOR_BAND_SHARE: f64 = 0.5;

/// [`interval_comparisons`] of every interval, in parallel, with its (phase, interval); none
/// unless the order is 4 and the enclosure Bernstein.
fn every_comparison(
    t: &Transcription,
    x: &[f64],
    traj: &Trajectory,
) -> Vec<((usize, usize), Vec<Comparison>)> {
    let r = &t.resolved;
    if r.options.order != 4 || r.options.enclosure != Enclosure::Bernstein {
        return Vec::new();
    }
    let jobs: Vec<(usize, usize)> = (0..traj.phases.len())
        .flat_map(|j| (0..t.layout.spans[j]).map(move |k| (j, k)))
        .collect();
    jobs.par_iter()
        .map(|&(j, k)| ((j, k), interval_comparisons(t, x, traj, j, k)))
        .collect()
}

/// The margins to raise after the solve `x` (`traj`) of `t`: every continuous constraint
/// function of the families `wanted` picks whose proved tail exceeds its margin gets
/// [`FLOOR_FACTOR`] times the tail as its least margin (`Resolved::margin_floor`), unless
/// that would take more than [`FLOOR_BAND_SHARE`] of its band. Empty unless the order is 4
/// and the enclosure Bernstein (as [`margin_against_tail`]).
pub fn tail_floors(
    t: &Transcription,
    x: &[f64],
    traj: &Trajectory,
    wanted: impl Fn(Family) -> bool,
) -> BTreeMap<MarginKey, f64> {
    let mut out = BTreeMap::new();
    for ((j, k), items) in every_comparison(t, x, traj) {
        for c in items.into_iter().filter(|c| wanted(c.family)) {
            let floor = FLOOR_FACTOR * c.tail;
            if c.tail.is_finite() && c.tail > c.margin && floor <= FLOOR_BAND_SHARE * c.half_band {
                out.insert((j, k, c.place), floor);
            }
        }
    }
    out
}

/// The comparison of every bounded continuous constraint of interval `k` of phase `j` (at
/// order 4; empty at other orders or where the dynamics do not evaluate). A tail the models
/// cannot bound (a ball against a box without its plane) is infinite.
pub fn interval_comparisons(
    t: &Transcription,
    x: &[f64],
    traj: &Trajectory,
    j: usize,
    k: usize,
) -> Vec<Comparison> {
    // The jets' order is a type parameter: the default's.
    const K: usize = 4;
    let r = &t.resolved;
    if r.options.order != K {
        return Vec::new();
    }
    let ph = &traj.phases[j];
    let input = IntervalInput {
        ctrl: ph
            .ctrl
            .iter()
            .map(|c| std::array::from_fn(|s| c[k + s]))
            .collect(),
        duration: ph.duration,
        betas: t.layout.betas(j, x),
        planes: (t.layout.planes.get(j).and_then(|p| p.get(k)).into_iter())
            .flatten()
            .map(|&v| std::array::from_fn(|i| x[v + i]))
            .collect(),
    };
    let span = ph.spline.centred_span_matrix(k);
    let m = interval_motion::<f64, K>(t.layout.spans[j], &span, &input);
    let betas: Vec<Jet<f64, K>> = input.betas.iter().map(|b| Jet::constant(*b)).collect();
    let fraction = fraction_series::<f64, K>(k, t.layout.spans[j], &input.duration);
    let Ok(qty) = quantities(r, j, &m.q, &m.qd, &m.qdd, &betas, &fraction) else {
        return Vec::new();
    };
    let planes: Vec<[Jet<f64, K>; 6]> = (input.planes.iter())
        .map(|p| p.map(Jet::constant))
        .collect();
    // With each function's place in the phase's list, which keys its margin's floor.
    let (places, series): (Vec<usize>, Vec<Continuous<Jet<f64, K>>>) =
        continuous(r, j, &qty, BoxMeasure::Planes(&planes))
            .into_iter()
            .enumerate()
            .filter(|(_, c)| c.spec.lower.is_finite() || c.spec.upper.is_finite())
            .unzip();
    let margins: Vec<f64> = (series.iter().zip(&places))
        .map(|(c, &i)| {
            let floor = r.margin_floor(j, k, i);
            margin(
                &c.value,
                &m.w,
                bound_scale(c.spec.lower, c.spec.upper),
                floor,
            )
        })
        .collect();
    let coeffs: Vec<Vec<f64>> = series
        .iter()
        .map(|c| c.value.iter().copied().collect())
        .collect();
    let window = Window {
        t,
        x,
        traj,
        j,
        k,
        w: m.w,
        coeffs: &coeffs,
        margins: &margins,
    };
    let tails = window_tails(&window, (0.0, 1.0), 0);
    (series
        .iter()
        .zip(places)
        .zip(coeffs)
        .zip(margins)
        .zip(tails))
    .map(|((((c, place), a), mu), tail)| {
        let mut hull = Vec::new();
        enclosure_values(Enclosure::Bernstein, &a, &m.w, &mut hull);
        let (lo, hi) = (c.spec.lower, c.spec.upper);
        let (bmin, bmax) = (hull.iter()).fold((f64::INFINITY, f64::NEG_INFINITY), |(p, q), v| {
            (p.min(*v), q.max(*v))
        });
        Comparison {
            family: c.spec.family,
            item: c.spec.item,
            place,
            series: a,
            margin: mu,
            tail,
            room: (hi - (bmax + mu)).min((bmin - mu) - lo),
            half_band: 0.5 * (hi - lo),
        }
    })
    .collect()
}

/// Bisection levels of the tail's windows (at most `2^TAIL_DEPTH` per interval): over a
/// whole interval the models' remainder can be far above the margin (25 N m on a
/// `table_lean` torque whose margin is 0.16 N m), and halving a window shrinks it 300-400
/// times (docs/decisions.md, stop 38).
const TAIL_DEPTH: usize = 4;

/// One interval's series, margins and motion, for [`window_tails`].
struct Window<'a> {
    t: &'a Transcription,
    x: &'a [f64],
    traj: &'a Trajectory,
    j: usize,
    k: usize,
    /// Half the interval's length.
    w: f64,
    coeffs: &'a [Vec<f64>],
    margins: &'a [f64],
}

/// The proved tail of every series over the window `u` (fractions of the interval),
/// bisected where a tail is above its margin (`+inf` where the dynamics do not evaluate or
/// a model is unbounded).
fn window_tails(win: &Window, u: (f64, f64), depth: usize) -> Vec<f64> {
    let n = win.coeffs.len();
    let Some(models) = interval_models(win.t, win.x, win.traj, win.j, win.k, u) else {
        return vec![f64::INFINITY; n];
    };
    let models: Vec<&Continuous<ProofModel>> = (models.iter())
        .filter(|c| c.spec.lower.is_finite() || c.spec.upper.is_finite())
        .collect();
    // s = t - t_mid = w (2 u - 1), u = u0 + (u1 - u0) tau over the window.
    let s = ProofModel::from_iv_coeffs(&[
        Iv::point(win.w) * (Iv::point(2.0 * u.0) - Iv::point(1.0)),
        Iv::point(2.0 * win.w) * (Iv::point(u.1) - Iv::point(u.0)),
    ]);
    let mut tails: Vec<f64> = (models.iter().zip(win.coeffs))
        .map(|(g, a)| {
            let p: Vec<ProofModel> = a.iter().map(|v| ProofModel::constant(*v)).collect();
            let b = (g.value - horner(&p, &s)).bound(PIECES);
            if b.lo.is_nan() || b.hi.is_nan() {
                f64::INFINITY
            } else {
                b.lo.abs().max(b.hi.abs())
            }
        })
        .collect();
    let open: Vec<bool> = (tails.iter().zip(win.margins))
        .map(|(tail, mu)| depth < TAIL_DEPTH && tail > mu)
        .collect();
    if open.iter().any(|o| *o) {
        let m = 0.5 * (u.0 + u.1);
        let halves = [(u.0, m), (m, u.1)].map(|h| window_tails(win, h, depth + 1));
        for (i, tail) in tails.iter_mut().enumerate() {
            if open[i] {
                // Both are upper bounds of the same maximum: keep the smaller.
                *tail = tail.min(halves[0][i].max(halves[1][i]));
            }
        }
    }
    tails
}
