//! The proof over every t: each interval's motion as Taylor models (a polynomial in local time
//! plus a rigorous remainder, [`mcmotion_core::rigorous`]) run through the same generic code as
//! the optimiser and the dense verifier, so that every quantity's enclosure holds for every
//! instant of the interval, rounding included. Items: the URDF limits, every continuous
//! constraint, and each contact point's distance from its place (the drift).
//!
//! An interval whose bound cannot decide is bisected (at most [`DECIDE_DEPTH`] levels, and
//! [`MAX_DEPTH`] where a bound near its limit only needs to be tight): the models of a
//! shorter window have a smaller remainder, and their polynomials a tighter range. What
//! the enclosure cannot reach (a ball against a box without a separating plane: the exact
//! distance branches on the nearest feature) keeps an infinite bound and so, at best, holds
//! at samples.

use super::sampled::{
    item_label, limit_items, target_placement, VerifierReport, EQUALITY_TOLERANCE,
};
use crate::constraints::{
    bound_scale, continuous, continuous_specs, BoxMeasure, Continuous, ContinuousSpec, Family,
};
use crate::interval::quantities::quantities;
use crate::nlp::Transcription;
use crate::problem::{DiscreteKind, Obstruction};
use crate::trajectory::{PhaseSpline, Trajectory};
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::rigorous::{Iv, ProofModel};
use nalgebra::Vector3;
use rayon::prelude::*;
use serde::Serialize;

type Tm = ProofModel;

/// Bisection levels of an interval where a bound lies near its limit or may be loose (at
/// most `2^MAX_DEPTH` windows).
pub const MAX_DEPTH: usize = 3;
/// Bisection levels of the windows where a bound is still above its limit (only there: a
/// window whose bound decides stops), so that a constraint the samples hold to within a
/// hair is proved where it holds.
pub const DECIDE_DEPTH: usize = 8;
/// Pieces of a window over which every model's polynomial is first bounded.
const PIECES: usize = 8;
/// An item whose bound comes within this fraction of its limit's scale (`max(1, |limit|)`),
/// or may be looser than that, is refined too: active constraints get a tight bound, not only
/// a decided one.
pub const TIGHT: f64 = 1e-3;
/// Levels of the adaptive bound of a model whose first bound is above its limit.
const ADAPTIVE_DEPTH: usize = 14;

/// What the verifier can say of one family.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The proved bound of the violation is `<= 0` over the whole motion.
    Proved,
    /// Every sample holds, but the enclosure could not exclude a violation.
    HoldsAtSamples,
    /// A sample is violated.
    Violated,
}

impl Verdict {
    /// The words of reports.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Proved => "proved",
            Verdict::HoldsAtSamples => "holds at samples",
            Verdict::Violated => "violated",
        }
    }
}

/// The proved bound of one family over the whole motion.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ProvedBound {
    /// Upper bound of the violation relative to its limit (divided by `max(1, |limit|)`, as
    /// the samples' worst is for every family but friction, whose samples are divided by the
    /// cone's radius where that exceeds 1); `<= 0` is a proof.
    pub bound: f64,
    /// The same item's bound of the violation (in the quantity's units, `value - upper` or
    /// `lower - value`) at every instant of every interval; `<= 0` is a proof.
    pub bound_abs: f64,
    /// Where the largest bound is: phase, interval, item.
    pub at: Option<(String, usize, String)>,
}

/// One checked item of an interval: its family, a label and its proved excess.
struct Item {
    family: Family,
    label: String,
    excess: f64,
    /// `max(1, |limit|)`.
    scale: f64,
    /// What [`TIGHT`] is a fraction of: `scale`, or for the drift its tolerance.
    tight_scale: f64,
}

/// Proves what can be proved of the motion `traj` (encoded by `x`) and fills in the verdict
/// and bound of every family of `report` (whose samples are already in).
pub fn prove(t: &Transcription, x: &[f64], traj: &Trajectory, report: &mut VerifierReport) {
    let r = &t.resolved;
    let violated: Vec<String> = (report.families.iter())
        .filter(|f| f.worst > 0.0)
        .map(|f| f.family.clone())
        .collect();
    let refine = |f: Family| !violated.iter().any(|v| v == f.name());
    let jobs: Vec<(usize, usize)> = (0..traj.phases.len())
        .flat_map(|j| (0..t.layout.spans[j]).map(move |k| (j, k)))
        .collect();
    let per_interval: Vec<Vec<Item>> = jobs
        .par_iter()
        .map(|&(j, k)| interval_items(t, x, traj, j, k, &refine))
        .collect();
    let mut bounds: Vec<(Family, ProvedBound)> = Vec::new();
    let mut note = |family: Family, excess: f64, scale: f64, at: (String, usize, String)| {
        let excess = if excess.is_nan() {
            f64::INFINITY
        } else {
            excess
        };
        let new = ProvedBound {
            bound: excess / scale,
            bound_abs: excess,
            at: Some(at),
        };
        match bounds.iter_mut().find(|(f, _)| *f == family) {
            Some((_, b)) if b.bound >= new.bound => {}
            Some((_, b)) => *b = new,
            None => bounds.push((family, new)),
        }
    };
    for (&(j, k), items) in jobs.iter().zip(per_interval) {
        for it in items {
            let at = (r.phases[j].name.clone(), k, it.label);
            note(it.family, it.excess, it.scale, at);
        }
    }
    for (d, excess) in discrete_excess(t, traj) {
        let dc = &r.discrete[d];
        let k = if dc.end {
            t.layout.spans[dc.phase] - 1
        } else {
            0
        };
        let at = (r.phases[dc.phase].name.clone(), k, dc.label.clone());
        note(Family::Discrete, excess, 1.0, at);
    }
    for fam in &mut report.families {
        let b = bounds.iter().find(|(f, _)| f.name() == fam.family);
        let allowed = if fam.family == Family::Discrete.name() {
            EQUALITY_TOLERANCE
        } else {
            0.0
        };
        fam.proved = b.map(|(_, b)| b.clone());
        fam.verdict = if fam.worst > allowed {
            Verdict::Violated
        } else if b.is_some_and(|(_, b)| b.bound <= allowed) {
            Verdict::Proved
        } else {
            Verdict::HoldsAtSamples
        };
    }
}

/// One interval to prove: the motion, its items, and where each item is refined.
struct Job<'a> {
    t: &'a Transcription,
    x: &'a [f64],
    ph: &'a PhaseSpline,
    j: usize,
    k: usize,
    /// The URDF limits: family, dof, lower, upper.
    limits: Vec<(Family, usize, f64, f64)>,
    /// The continuous constraints of the phase.
    specs: Vec<ContinuousSpec>,
    /// Each contact point of the phase (slot, point of the contact) and its place.
    places: Vec<(usize, usize, Vector3<f64>)>,
    /// Per item (limits, specs, then places): [`TIGHT`] times its scale; bisect while its excess is
    /// above minus this or may be looser than this (`+inf`: never).
    tight: Vec<f64>,
}

/// Every item of interval `k` of phase `j` with its proved excess, bisecting windows where an
/// item's bound cannot decide or lies within [`TIGHT`] of its limit.
fn interval_items(
    t: &Transcription,
    x: &[f64],
    traj: &Trajectory,
    j: usize,
    k: usize,
    refine: &dyn Fn(Family) -> bool,
) -> Vec<Item> {
    let r = &t.resolved;
    let names = r.model.dof_names();
    let specs = continuous_specs(r, j);
    let limits = limit_items(r);
    let places = places(t, x, j);
    let item = |family, label, scale| Item {
        family,
        label,
        excess: f64::INFINITY,
        scale,
        tight_scale: scale,
    };
    let mut items: Vec<Item> = (limits.iter())
        .map(|&(family, dof, lo, hi)| item(family, names[dof].clone(), bound_scale(lo, hi)))
        .chain(specs.iter().map(|c| {
            let label = item_label(r, j, c, &names);
            item(c.family, label, bound_scale(c.lower, c.upper))
        }))
        .chain(places.iter().map(|&(slot, p, _)| Item {
            tight_scale: r.options.drift,
            ..item(
                Family::ContactDrift,
                format!("{} point {p}", r.contacts[r.phase_contacts[j][slot]].name),
                bound_scale(f64::NEG_INFINITY, r.options.drift),
            )
        }))
        .collect();
    let tight = (items.iter())
        .map(|it| {
            if refine(it.family) {
                TIGHT * it.tight_scale
            } else {
                f64::INFINITY
            }
        })
        .collect();
    let job = Job {
        t,
        x,
        ph: &traj.phases[j],
        j,
        k,
        limits,
        specs,
        places,
        tight,
    };
    for (it, e) in items.iter_mut().zip(window_excess(&job, (0.0, 1.0), 0)) {
        it.excess = e.0;
    }
    items
}

/// The proved excess of every item on the window `w` of the interval and how loose it may be,
/// refined by bisection.
fn window_excess(job: &Job, w: (f64, f64), depth: usize) -> Vec<(f64, f64)> {
    let mut e = window_once(job, w);
    let open: Vec<bool> = (e.iter().zip(&job.tight))
        .map(|(&(v, loose), &tight)| {
            tight.is_finite()
                && ((depth < MAX_DEPTH && (v > -tight || loose > tight))
                    || (depth < DECIDE_DEPTH && v > 0.0))
        })
        .collect();
    if open.iter().any(|o| *o) {
        let m = 0.5 * (w.0 + w.1);
        let halves = [(w.0, m), (m, w.1)].map(|h| window_excess(job, h, depth + 1));
        for (i, v) in e.iter_mut().enumerate() {
            if open[i] {
                // Both are upper bounds of the same maximum: keep the smaller.
                let split = (
                    halves[0][i].0.max(halves[1][i].0),
                    halves[0][i].1.max(halves[1][i].1),
                );
                if split.0 < v.0 {
                    *v = split;
                }
            }
        }
    }
    e
}

/// The excess of every item over the window `w` (fractions of the interval), without
/// refinement: `+inf` where the window does not evaluate.
fn window_once(job: &Job, w: (f64, f64)) -> Vec<(f64, f64)> {
    let r = &job.t.resolved;
    let (q, qd, values) = window_models(job.t, job.x, job.ph, (job.j, job.k), w, &job.places);
    let mut out: Vec<(f64, f64)> = (job.limits.iter())
        .map(|&(f, dof, lo, hi)| {
            let m = if f == Family::PositionLimit {
                &q[dof]
            } else {
                &qd[dof]
            };
            excess(m, lo, hi)
        })
        .collect();
    let Some((values, moved)) = values else {
        let n = job.specs.len() + job.places.len();
        out.extend((0..n).map(|_| (f64::INFINITY, f64::INFINITY)));
        return out;
    };
    for c in values {
        let provable = c.spec.family != Family::Clearance || {
            let term = &r.clearance.terms[c.spec.item];
            !matches!(term.other, Obstruction::Box(_)) || term.plane.is_some()
        };
        out.push(if provable {
            excess(&c.value, c.spec.lower, c.spec.upper)
        } else {
            (f64::INFINITY, f64::INFINITY)
        });
    }
    out.extend(moved.iter().map(|m| drift_excess(m, r.options.drift)));
    out
}

/// Each contact point of phase `j` (slot, point of the contact) and its place in the world.
fn places(t: &Transcription, x: &[f64], j: usize) -> Vec<(usize, usize, Vector3<f64>)> {
    let r = &t.resolved;
    (r.phase_contacts[j].iter().enumerate())
        .flat_map(|(slot, &c)| {
            let target = target_placement(t, x, r.stance_of[j][slot]);
            (r.contacts[c].points.iter().enumerate())
                .map(move |(p, pl)| (slot, p, target.rot * pl + target.trans))
        })
        .collect()
}

/// The excess of a point's distance from its place over `drift`, from the model of its
/// squared distance (and how loose it may be, as [`excess`] says): `sqrt` is increasing, so
/// the root of a bound of the square bounds the distance.
fn drift_excess(squared: &Tm, drift: f64) -> (f64, f64) {
    let d2 = drift * drift;
    let (e, loose) = excess(squared, f64::NEG_INFINITY, d2);
    if !e.is_finite() {
        return (f64::INFINITY, f64::INFINITY);
    }
    // One ulp of the sum and a few of the root, upwards.
    let root_up = |v: f64| (v.max(0.0) * (1.0 + 4.0 * f64::EPSILON)).sqrt() * (1.0 + f64::EPSILON);
    let bound = root_up(e + d2) - drift;
    let seen = ((e - loose) + d2).max(0.0).sqrt() - drift;
    (bound, (bound - seen).max(0.0))
}

/// The models of one window: q, q', and (`None` where the dynamics do not evaluate) every
/// continuous constraint and each contact point's squared distance from its place.
type WindowModels = (Vec<Tm>, Vec<Tm>, Option<(Vec<Continuous<Tm>>, Vec<Tm>)>);

/// The [`WindowModels`] of the window `w` of interval `k` of phase `j`, as models in
/// `tau in [0, 1]`, with the squared distances of the contact points `places` ([`places`]).
fn window_models(
    t: &Transcription,
    x: &[f64],
    ph: &PhaseSpline,
    (j, k): (usize, usize),
    w: (f64, f64),
    places: &[(usize, usize, Vector3<f64>)],
) -> WindowModels {
    let r = &t.resolved;
    let (q, qd, qdd) = span_models(ph, k, w);
    let betas: Vec<Tm> = (t.layout.betas(j, x).into_iter())
        .map(Tm::constant)
        .collect();
    // The phase fraction (k + u) / n over the window, u its share of the interval.
    let n = Iv::point(ph.spline.n_spans() as f64);
    let u = Tm::from_iv_coeffs(&[Iv::point(w.0), Iv::point(w.1) - Iv::point(w.0)]);
    let fraction = u.add_iv(Iv::point(k as f64)).scale_iv(Iv::point(1.0) / n);
    let values = quantities(r, j, &q, &qd, &qdd, &betas, &fraction)
        .ok()
        .map(|qty| {
            let planes = planes_on(t, x, j, k);
            let moved = (places.iter())
                .map(|&(slot, p, place)| {
                    let at = &qty.points[qty.slot_points[slot].start + p].p;
                    (0..3).fold(Tm::constant(0.0), |s, a| {
                        let d = at.0[a] - Tm::constant(place[a]);
                        s + d * d
                    })
                })
                .collect();
            (continuous(r, j, &qty, BoxMeasure::Planes(&planes)), moved)
        });
    (q, qd, values)
}

/// Every continuous constraint of interval `k` of phase `j` of the motion `x` as a Taylor
/// model over the window `w` of the interval (`(0, 1)` is all of it; `tau = 0` is the
/// window's start, `1` its end; `None` where the dynamics do not evaluate). Against a box,
/// clearance is the separating plane's row, a lower bound of the distance.
pub fn interval_models(
    t: &Transcription,
    x: &[f64],
    traj: &Trajectory,
    j: usize,
    k: usize,
    w: (f64, f64),
) -> Option<Vec<Continuous<ProofModel>>> {
    window_models(t, x, &traj.phases[j], (j, k), w, &[])
        .2
        .map(|v| v.0)
}

/// Upper bound of `max(m - hi, lo - m)` over the window: a cheap bound first, the adaptive
/// one only where the cheap one is positive.
///
/// Also how loose it may be: the bound minus the largest excess proved at the window's ends
/// and middle (a lower bound of the true largest excess).
fn excess(m: &Tm, lo: f64, hi: f64) -> (f64, f64) {
    let b = m.bound(PIECES);
    let at = [0.0, 0.5, 1.0].map(|tau| m.eval(tau));
    let mut up = if hi.is_finite() {
        b.hi - hi
    } else {
        f64::NEG_INFINITY
    };
    if up > 0.0 {
        up = m.upper_bound_adaptive(hi, ADAPTIVE_DEPTH) - hi;
    }
    let up_seen = at
        .iter()
        .map(|e| e.lo - hi)
        .fold(f64::NEG_INFINITY, f64::max);
    let mut dn = if lo.is_finite() {
        lo - b.lo
    } else {
        f64::NEG_INFINITY
    };
    if dn > 0.0 {
        dn = lo + (-*m).upper_bound_adaptive(-lo, ADAPTIVE_DEPTH);
    }
    let dn_seen = at
        .iter()
        .map(|e| lo - e.hi)
        .fold(f64::NEG_INFINITY, f64::max);
    let (e, seen) = if up >= dn {
        (up, up_seen)
    } else {
        (dn, dn_seen)
    };
    if e.is_nan() || seen.is_nan() {
        (f64::INFINITY, f64::INFINITY)
    } else {
        (e, e - seen)
    }
}

/// q, q', q'' of every dof on the window `w` of span `k`, as models in `tau in [0, 1]`
/// (`u = w.0 + (w.1 - w.0) tau`, `u` the span's normalised time).
fn span_models(ph: &PhaseSpline, k: usize, w: (f64, f64)) -> (Vec<Tm>, Vec<Tm>, Vec<Tm>) {
    // The span matrix in interval arithmetic: the f64 matrices round `1/6` and the end spans'
    // quotients, the enclosure holds the exact rationals.
    let b = ph.spline.derive_span_matrix_in(k, Iv::point);
    let u = Tm::from_iv_coeffs(&[Iv::point(w.0), Iv::point(w.1) - Iv::point(w.0)]);
    // 1/h = n / T, enclosed.
    let inv_h = Iv::point(ph.spline.n_spans() as f64) / Iv::point(ph.duration);
    let horner = |c: &[Iv]| {
        let mut acc = Tm::constant(0.0);
        for ci in c.iter().rev() {
            acc = (acc * u).add_iv(*ci);
        }
        acc
    };
    let mut q = Vec::with_capacity(ph.ctrl.len());
    let mut qd = Vec::with_capacity(ph.ctrl.len());
    let mut qdd = Vec::with_capacity(ph.ctrl.len());
    for ctrl in &ph.ctrl {
        let c: [Iv; 4] = std::array::from_fn(|i| {
            (0..4).fold(Iv::ZERO, |s, jj| s + b[i][jj] * Iv::point(ctrl[k + jj]))
        });
        q.push(horner(&c));
        let d1 = [c[1], c[2] * Iv::point(2.0), c[3] * Iv::point(3.0)];
        qd.push(horner(&d1).scale_iv(inv_h));
        let d2 = [c[2] * Iv::point(2.0), c[3] * Iv::point(6.0)];
        qdd.push(horner(&d2).scale_iv(inv_h * inv_h));
    }
    (q, qd, qdd)
}

/// The separating planes of interval `k` of phase `j` as constants, scaled down where needed
/// so that `n+, n- >= 0` and `|n+ - n-| <= 1` hold exactly: then each ball's plane row is at
/// most its distance from the box (support-function duality), whatever the optimiser left.
fn planes_on(t: &Transcription, x: &[f64], j: usize, k: usize) -> Vec<[Tm; 6]> {
    let Some(starts) = t.layout.planes.get(j).and_then(|s| s.get(k)) else {
        return Vec::new();
    };
    starts
        .iter()
        .map(|&v| {
            let mut p: [f64; 6] = std::array::from_fn(|i| x[v + i].max(0.0));
            for _ in 0..4 {
                let n2 = (0..3).fold(Iv::ZERO, |s, i| {
                    s + (Iv::point(p[i]) - Iv::point(p[i + 3])).sqr()
                });
                if n2.hi <= 1.0 {
                    break;
                }
                // Scale by a little less than 1/|n| (rounded products may land a hair above).
                let s = (1.0 / n2.hi.sqrt()) * (1.0 - 1e-12);
                p = p.map(|v| v * s);
            }
            p.map(Tm::constant)
        })
        .collect()
}

/// The proved deviation (relative, like the samples') of every discrete constraint at its
/// instant, from the models of its interval at that instant.
fn discrete_excess(t: &Transcription, traj: &Trajectory) -> Vec<(usize, f64)> {
    let r = &t.resolved;
    (r.discrete.iter().enumerate())
        .map(|(i, d)| {
            let ph = &traj.phases[d.phase];
            let n = t.layout.spans[d.phase];
            let (k, tau) = if d.end { (n - 1, 1.0) } else { (0, 0.0) };
            // A window of one instant: the models are constants, their remainders rounding only.
            let (q, qd, _) = span_models(ph, k, (tau, tau));
            let dev = |m: &Tm, v: f64| {
                let e = m.eval(tau);
                let d = (e.hi - v).max(v - e.lo) / v.abs().max(1.0);
                if d.is_nan() {
                    f64::INFINITY
                } else {
                    d
                }
            };
            let worst = match &d.kind {
                DiscreteKind::Posture(dofs) => dofs
                    .iter()
                    .map(|(dof, v)| dev(&q[*dof], *v))
                    .fold(0.0, f64::max),
                DiscreteKind::Rest => qd.iter().map(|m| dev(m, 0.0)).fold(0.0, f64::max),
                DiscreteKind::FrameAt(f, pos) => {
                    let kin = forward_kinematics(&r.model, &q);
                    let p = kin.frame_pose(&r.model, *f).1;
                    (pos.iter().enumerate())
                        .filter_map(|(a, v)| v.map(|v| dev(&p.0[a], v)))
                        .fold(0.0, f64::max)
                }
            };
            (i, worst)
        })
        .collect()
}
