//! The dense verifier: a check at many instants of every interval, not only where the
//! optimiser looked. Every interval is resampled (default 200 points) with plain f64 B-spline
//! evaluation and f64 dynamics (no Taylor series), every constraint is recomputed, and the
//! worst violation of each family is reported with where it happens. The proof over every t
//! ([`super::proved`]) then gives each family its verdict.

use crate::constraints::{continuous, BoxMeasure, Continuous, ContinuousSpec, Family};
use crate::interval::quantities::{quantities, Quantities};
use crate::nlp::Transcription;
use crate::problem::{Component, DiscreteKind, Resolved};
use crate::trajectory::{State, Trajectory};
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::Placement;
use serde::Serialize;

/// How far (relative) an equality at an instant may be off for [`VerifierReport::holds`]:
/// Ipopt's `constr_viol_tol` of the default solver, what it promises for every row.
pub const EQUALITY_TOLERANCE: f64 = 1e-6;

/// Where a worst value was found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Where {
    /// Phase name.
    pub phase: String,
    /// Interval within the phase.
    pub interval: usize,
    /// Motion time (s).
    pub t: f64,
    /// Dof, contact point or bound the value belongs to.
    pub item: String,
}

/// The worst violation of one constraint family.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FamilyReport {
    /// Family name.
    pub family: String,
    /// Worst violation relative to its bound (`(v - upper) / max(1, |upper|)` or the lower
    /// counterpart); `<= 0` means satisfied everywhere, and how much room was left.
    pub worst: f64,
    /// The same in the quantity's units.
    pub worst_abs: f64,
    /// Where.
    pub at: Option<Where>,
    /// Number of checked values.
    pub checked: usize,
    /// The proved bound over every t (`None`: the family has no enclosure).
    pub proved: Option<super::ProvedBound>,
    /// Proved, holds at samples, or violated.
    pub verdict: super::Verdict,
}

/// How far a contact's points moved from their targets.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DriftReport {
    /// Contact name.
    pub contact: String,
    /// Phase name.
    pub phase: String,
    /// Largest distance of a contact point from its target (mm).
    pub max_mm: f64,
    /// When (motion time, s).
    pub t: f64,
}

/// The smallest distance of one clearance pair (`avoid`) over the samples.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClearanceReport {
    /// The pair: `link / obstacle` or `link / link`.
    pub pair: String,
    /// Its clearance `min` (m).
    pub min: f64,
    /// The smallest distance found (m; between the robot's covering balls and the box, exact,
    /// or between two robot balls, see [`mcmotion_core::collision`]); below `min` is a
    /// violation, below 0 a penetration.
    pub distance: f64,
    /// Where (the item names the ball pair).
    pub at: Option<Where>,
    /// The smallest of the pair's rows at the point (m; what the optimiser held above `min`:
    /// enclosure coefficients or samples of the separating-plane or ball-ball rows), when the
    /// point evaluates; its gap to `distance` is what the formulation gave away.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub row: Option<f64>,
}

/// The verifier's findings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VerifierReport {
    /// Samples per interval.
    pub samples_per_interval: usize,
    /// Time the samples took (s, wall clock).
    pub sampled_seconds: f64,
    /// Time the proof took (s, wall clock, parallel over intervals).
    pub proof_seconds: f64,
    /// Per family.
    pub families: Vec<FamilyReport>,
    /// Per contact and phase.
    pub drift: Vec<DriftReport>,
    /// Per phase boundary where the stance changes: the force jump and touch-down speed.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub transitions: Vec<super::transition::Transition>,
    /// Largest `|sum_i G_i F_i - D2|` over the samples (N or N m): the forces balance D2.
    pub balance_residual: f64,
    /// The cost recomputed by Simpson quadrature of the sampled torques and jerks.
    pub cost: f64,
    /// Per clearance pair, the smallest distance (empty without `avoid` constraints).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub clearance: Vec<ClearanceReport>,
    /// With a working-set solve (`Options::working_set`): the rows Ipopt saw and the exact
    /// check of the others at the returned point (`None` when every row was sent).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub working_set: Option<super::working_set::WorkingSetReport>,
    /// With refinement rounds after a working-set first solve: that solve's exchange (a
    /// refined solve sends every row, so `working_set` is then one round of every row).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_working_set: Option<super::working_set::WorkingSetReport>,
    /// Every interval where a Taylor-enclosed family (torque, friction, bounds, custom,
    /// clearance) is violated, with its worst (what refinement acts on, [`crate::solve::refine`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub violations: Vec<IntervalViolation>,
}

/// The worst violation of the Taylor-enclosed families on one interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct IntervalViolation {
    /// Phase name.
    pub phase: String,
    /// Interval index in the phase.
    pub interval: usize,
    /// Worst relative violation (> 0) and where.
    pub worst: f64,
    /// Its family.
    pub family: String,
}

impl VerifierReport {
    /// The report of a family, if it was checked.
    pub fn family(&self, f: Family) -> Option<&FamilyReport> {
        self.families.iter().find(|r| r.family == f.name())
    }
    /// Worst relative violation over every family (<= 0: all satisfied).
    pub fn worst(&self) -> f64 {
        self.families
            .iter()
            .map(|f| f.worst)
            .fold(f64::NEG_INFINITY, f64::max)
    }
    /// Whether the motion is verified: every inequality family at or below its bounds, and
    /// the equalities at instants (discrete constraints) within [`EQUALITY_TOLERANCE`].
    pub fn holds(&self) -> bool {
        self.families.iter().all(|f| {
            let allowed = if f.family == Family::Discrete.name() {
                EQUALITY_TOLERANCE
            } else {
                0.0
            };
            f.worst <= allowed
        })
    }
    /// Largest contact drift (mm).
    pub fn max_drift_mm(&self) -> f64 {
        self.drift.iter().map(|d| d.max_mm).fold(0.0, f64::max)
    }
}

struct Acc {
    fams: Vec<FamilyReport>,
    pairs: Vec<ClearanceReport>,
    violations: Vec<IntervalViolation>,
}

impl Acc {
    fn record(
        &mut self,
        f: Family,
        v: f64,
        lo: f64,
        hi: f64,
        scale: f64,
        at: impl FnOnce() -> Where,
    ) -> f64 {
        let (rel, abs) = {
            let side = |excess: f64, bound: f64| {
                if bound.is_finite() {
                    excess / scale.max(bound.abs()).max(1.0)
                } else {
                    f64::NEG_INFINITY
                }
            };
            let up = side(v - hi, hi);
            let dn = side(lo - v, lo);
            if up >= dn {
                (up, v - hi)
            } else {
                (dn, lo - v)
            }
        };
        let idx = match self.fams.iter().position(|r| r.family == f.name()) {
            Some(i) => i,
            None => {
                self.fams.push(FamilyReport {
                    family: f.name().into(),
                    worst: f64::NEG_INFINITY,
                    worst_abs: f64::NEG_INFINITY,
                    at: None,
                    checked: 0,
                    proved: None,
                    verdict: super::Verdict::HoldsAtSamples,
                });
                self.fams.len() - 1
            }
        };
        let r = &mut self.fams[idx];
        r.checked += 1;
        if rel > r.worst {
            r.worst = rel;
            r.worst_abs = abs;
            r.at = Some(at());
        }
        rel
    }

    /// Keeps the worst violation `rel > 0` of `family` on the interval of `at`.
    fn violated(&mut self, family: Family, rel: f64, at: Where) {
        let last = self
            .violations
            .last_mut()
            .filter(|v| v.phase == at.phase && v.interval == at.interval);
        match last {
            Some(v) if v.worst >= rel => {}
            Some(v) => (v.worst, v.family) = (rel, family.name().into()),
            None => self.violations.push(IntervalViolation {
                phase: at.phase,
                interval: at.interval,
                worst: rel,
                family: family.name().into(),
            }),
        }
    }
}

/// Target placement (surface frame composed with the target pose) of a contact's frame.
pub fn target_placement(t: &Transcription, x: &[f64], stance: usize) -> Placement {
    let r = &t.resolved;
    let c = &r.contacts[r.stances[stance].contact];
    let v = |k: usize| match c.target[k] {
        Component::Fixed(v) => v,
        Component::Floating { .. } => x[t.layout.floating[stance][k].expect("floating variable")],
    };
    c.surface_pose.compose(&Placement::from_xyz_rpy(
        [v(0), v(1), v(2)],
        [v(3), v(4), v(5)],
    ))
}

/// Quantities of phase `j` at an instant, `fraction` of the way through the phase.
pub fn sample(
    t: &Transcription,
    x: &[f64],
    (j, fraction): (usize, f64),
    s: &State,
) -> Result<Quantities<f64>, String> {
    let betas = t.layout.betas(j, x);
    quantities(&t.resolved, j, &s.q, &s.qd, &s.qdd, &betas, &fraction).map_err(|e| e.0)
}

/// Verifies the motion encoded by `x` with `samples` points per interval.
pub fn verify(t: &Transcription, x: &[f64], samples: usize) -> VerifierReport {
    verify_trajectory(t, x, &Trajectory::from_x(t, x), samples)
}

/// [`verify`], given the motion `traj` that `x` encodes (`Trajectory::from_x(t, x)`).
// Why long: every family is checked at each sample of each interval in one pass, which
// shares the sample's dynamics.
pub fn verify_trajectory(
    t: &Transcription,
    x: &[f64],
    traj: &Trajectory,
    samples: usize,
) -> VerifierReport {
    let clock = std::time::Instant::now();
    let r = &t.resolved;
    let names = r.model.dof_names();
    let base = r.model.base.ndof();
    let mut acc = Acc {
        fams: Vec::new(),
        violations: Vec::new(),
        pairs: (r.clearance.pairs.iter())
            .map(|p| ClearanceReport {
                pair: p.label.clone(),
                min: p.min,
                distance: f64::INFINITY,
                at: None,
                row: None,
            })
            .collect(),
    };
    smallest_rows(t, x, &mut acc.pairs);
    let mut drift: Vec<DriftReport> = Vec::new();
    let mut balance: f64 = 0.0;
    let cw = r.options.cost;
    let mut cost = cw.a * traj.duration();
    for (j, ph) in traj.phases.iter().enumerate() {
        let n = t.layout.spans[j];
        let h = ph.duration / n as f64;
        let targets: Vec<Placement> = r.stance_of[j]
            .iter()
            .map(|&st| target_placement(t, x, st))
            .collect();
        let mut slot_drift = vec![(0.0f64, 0.0f64); targets.len()];
        for k in 0..n {
            let mut integrand = Vec::with_capacity(samples);
            for i in 0..samples {
                let tl = h * (k as f64 + i as f64 / (samples - 1) as f64);
                let time = ph.start + tl;
                let st = traj.state_in(j, tl);
                let at = |item: String| Where {
                    phase: r.phases[j].name.clone(),
                    interval: k,
                    t: time,
                    item,
                };
                joint_limits_at(&mut acc, r, &names, &st, &at);
                let qty = match sample(t, x, (j, tl / ph.duration), &st) {
                    Ok(q) => q,
                    Err(e) => {
                        acc.record(Family::FrictionCone, f64::INFINITY, 0.0, 0.0, 1.0, || at(e));
                        continue;
                    }
                };
                continuous_at(&mut acc, r, j, &qty, &names, &at);
                balance = balance.max(balance_residual(&qty));
                drift_at(&mut acc, r, j, &qty, &targets, (time, &mut slot_drift), &at);
                let tau2: f64 = qty.tau[base..].iter().map(|v| v * v).sum();
                let jerk2: f64 = st.jerk.iter().map(|v| v * v).sum();
                integrand.push(cw.b * tau2 + cw.c * jerk2);
            }
            cost += simpson(&integrand, h);
        }
        for (slot, &c) in r.phase_contacts[j].iter().enumerate() {
            drift.push(DriftReport {
                contact: r.contacts[c].name.clone(),
                phase: r.phases[j].name.clone(),
                max_mm: slot_drift[slot].0,
                t: slot_drift[slot].1,
            });
        }
    }
    discrete_at(&mut acc, t, traj);
    let mut report = VerifierReport {
        samples_per_interval: samples,
        sampled_seconds: clock.elapsed().as_secs_f64(),
        proof_seconds: 0.0,
        families: acc.fams,
        drift,
        transitions: super::transition::transitions(t, x, traj),
        balance_residual: balance,
        cost,
        clearance: acc.pairs,
        working_set: None,
        first_working_set: None,
        violations: acc.violations,
    };
    let clock = std::time::Instant::now();
    super::proved::prove(t, x, traj, &mut report);
    report.proof_seconds = clock.elapsed().as_secs_f64();
    report
}

/// Each clearance pair's smallest row at `x` (left `None` if `x` does not evaluate).
fn smallest_rows(t: &Transcription, x: &[f64], pairs: &mut [ClearanceReport]) {
    let r = &t.resolved;
    if pairs.is_empty() {
        return;
    }
    let Ok(e) = t.evaluate(x, false) else {
        return;
    };
    for (row, v) in t.plan.rows().iter().zip(&e.g) {
        if row.family == Family::Clearance {
            let p = &mut pairs[r.clearance.terms[row.item].pair];
            p.row = Some(p.row.map_or(*v, |m| m.min(*v)));
        }
    }
}

/// The URDF position and velocity limits at one sample.
fn joint_limits_at(
    acc: &mut Acc,
    r: &Resolved,
    names: &[String],
    st: &State,
    at: &dyn Fn(String) -> Where,
) {
    for (family, dof, lo, hi) in limit_items(r) {
        let v = if family == Family::PositionLimit {
            st.q[dof]
        } else {
            st.qd[dof]
        };
        acc.record(family, v, lo, hi, 1.0, || at(names[dof].clone()));
    }
}

/// The URDF limits the verifier checks (the samples and the proof): family, dof, lower and
/// upper.
pub(super) fn limit_items(r: &Resolved) -> Vec<(Family, usize, f64, f64)> {
    let base = r.model.base.ndof();
    let mut out = Vec::new();
    for (d, joint) in r.model.joints.iter().enumerate() {
        let l = joint.limits;
        if let (true, Some((lo, hi))) = (r.options.position_limits, l.position()) {
            out.push((Family::PositionLimit, base + d, lo, hi));
        }
        if let (true, Some(v)) = (r.options.velocity_limits, l.velocity_limit()) {
            out.push((Family::VelocityLimit, base + d, -v, v));
        }
    }
    out
}

/// Every continuous family (torque, friction, bounds, custom) at one sample of phase `j`.
fn continuous_at(
    acc: &mut Acc,
    r: &Resolved,
    j: usize,
    qty: &Quantities<f64>,
    names: &[String],
    at: &dyn Fn(String) -> Where,
) {
    // Against boxes the exact distance, not the planes: the samples check the geometry itself.
    for Continuous { spec: c, value } in continuous(r, j, qty, BoxMeasure::Exact) {
        let label = item_label(r, j, &c, names);
        let scale = match c.family {
            Family::FrictionCone => {
                // Relative to the normal force's own cone radius where it exceeds the point's
                // weight share (`record` divides by at least 1; cone rows are scaled by
                // F_ref^2, pyramid rows by F_ref).
                let (point, facet) = crate::constraints::friction_point(r, c.item);
                let fz = qty.share(point).0[2];
                let slot = slot_of(qty, point);
                let mu = r.contacts[r.phase_contacts[j][slot]].mu;
                let radius = mu * fz / crate::constraints::reference_force(r, j);
                if facet.is_none() {
                    radius.powi(2)
                } else {
                    radius
                }
            }
            _ => 1.0,
        };
        // A NaN (a custom constraint asking for an unknown name) is a violation.
        let v = if value.is_nan() { f64::INFINITY } else { value };
        if c.family == Family::Clearance {
            let pair = &mut acc.pairs[r.clearance.terms[c.item].pair];
            if value.is_nan() || value < pair.distance {
                pair.distance = if value.is_nan() {
                    f64::NEG_INFINITY
                } else {
                    value
                };
                pair.at = Some(at(label.clone()));
            }
        }
        let rel = acc.record(c.family, v, c.lower, c.upper, scale, || at(label));
        if rel > 0.0 {
            acc.violated(c.family, rel, at(String::new()));
        }
    }
}

/// The slot (active contact) of point `point` of a phase.
fn slot_of<T>(qty: &Quantities<T>, point: usize) -> usize {
    (qty.slot_points.iter())
        .position(|rg| rg.contains(&point))
        .unwrap_or(0)
}

/// The name reports give item `c` of phase `j`: a dof, a contact point (and facet), a bound.
pub fn item_label(r: &Resolved, j: usize, c: &ContinuousSpec, names: &[String]) -> String {
    match c.family {
        Family::Torque => names[c.item].clone(),
        Family::FrictionCone => {
            let (point, facet) = crate::constraints::friction_point(r, c.item);
            let mut start = 0;
            for &contact in &r.phase_contacts[j] {
                let rc = &r.contacts[contact];
                if point < start + rc.points.len() {
                    let p = point - start;
                    return match facet {
                        None => format!("{} point {p}", rc.name),
                        Some(f) => format!(
                            "{} point {p} {}",
                            rc.name,
                            crate::constraints::facet_name(f)
                        ),
                    };
                }
                start += rc.points.len();
            }
            format!("point {point}")
        }
        Family::Custom => r.customs[c.item].label.clone(),
        Family::Clearance => r.clearance.label(c.item),
        _ => r.bounds[c.item].label.clone(),
    }
}

/// `|sum_i G_i F_i - D2|` (largest component) at one sample; 0 without a free-flyer.
fn balance_residual(qty: &Quantities<f64>) -> f64 {
    let Some(d2) = &qty.d2 else {
        return 0.0;
    };
    let w = crate::interval::contact_forces::total_wrench(&qty.points, &qty.forces);
    (w.n.re() - d2.n.re())
        .abs()
        .max()
        .max((w.f.re() - d2.f.re()).abs().max())
}

/// The contact drift family at one sample (each point's distance from its place, against
/// `Options::drift`), and the largest distance (mm) of each active contact's points so far.
fn drift_at(
    acc: &mut Acc,
    r: &Resolved,
    j: usize,
    qty: &Quantities<f64>,
    targets: &[Placement],
    (time, slot_drift): (f64, &mut [(f64, f64)]),
    at: &dyn Fn(String) -> Where,
) {
    for (slot, &c) in r.phase_contacts[j].iter().enumerate() {
        let rc = &r.contacts[c];
        for (pi, pl) in rc.points.iter().enumerate() {
            let robot = qty.points[qty.slot_points[slot].start + pi].p.re();
            let target = targets[slot].rot * pl + targets[slot].trans;
            let d = (robot - target).norm();
            let label = || at(format!("{} point {pi}", rc.name));
            let (lo, hi) = (f64::NEG_INFINITY, r.options.drift);
            let rel = acc.record(Family::ContactDrift, d, lo, hi, 1.0, label);
            if rel > 0.0 {
                acc.violated(Family::ContactDrift, rel, label());
            }
            if 1000.0 * d > slot_drift[slot].0 {
                slot_drift[slot] = (1000.0 * d, time);
            }
        }
    }
}

/// The discrete constraints at their instants.
fn discrete_at(acc: &mut Acc, t: &Transcription, traj: &Trajectory) {
    let r = &t.resolved;
    for d in &r.discrete {
        let ph = &traj.phases[d.phase];
        let tl = if d.end { ph.duration } else { 0.0 };
        let st = traj.state_in(d.phase, tl);
        let at = || Where {
            phase: r.phases[d.phase].name.clone(),
            interval: if d.end {
                t.layout.spans[d.phase] - 1
            } else {
                0
            },
            t: ph.start + tl,
            item: d.label.clone(),
        };
        match &d.kind {
            DiscreteKind::Posture(dofs) => {
                for (dof, v) in dofs {
                    acc.record(Family::Discrete, st.q[*dof], *v, *v, 1.0, at);
                }
            }
            DiscreteKind::Rest => {
                for v in &st.qd {
                    acc.record(Family::Discrete, *v, 0.0, 0.0, 1.0, at);
                }
            }
            DiscreteKind::FrameAt(f, pos) => {
                let kin = forward_kinematics(&r.model, &st.q);
                let p = kin.frame_pose(&r.model, *f).1.re();
                for (a, v) in pos.iter().enumerate() {
                    if let Some(v) = v {
                        acc.record(Family::Discrete, p[a], *v, *v, 1.0, at);
                    }
                }
            }
        }
    }
}

/// Composite Simpson (trapezoid for an even count) of uniformly spaced samples over `width`.
fn simpson(y: &[f64], width: f64) -> f64 {
    let n = y.len();
    if n < 2 {
        return 0.0;
    }
    let h = width / (n - 1) as f64;
    if n % 2 == 1 {
        let mut s = y[0] + y[n - 1];
        for (i, v) in y.iter().enumerate().take(n - 1).skip(1) {
            s += if i % 2 == 1 { 4.0 * v } else { 2.0 * v };
        }
        s * h / 3.0
    } else {
        y.windows(2).map(|w| 0.5 * (w[0] + w[1]) * h).sum()
    }
}
