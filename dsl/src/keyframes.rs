//! Initial guess from keyframes: a static posture at every phase boundary, found by inverse
//! kinematics, and each phase moving between its two keyframes with zero velocity at both
//! ends, and zero acceleration too in phases of three or more spans (a smoothstep on the
//! control points).
//!
//! A keyframe satisfies the contacts of both phases it joins (a contact made at a boundary
//! is already at its target there), the frame and posture constraints stated at that
//! instant, and the joint limits; it stays near a reference posture and keeps the centre of
//! mass over the contacts the two phases share (the support at that instant). Starting the
//! motion problem from such a guess, rather than from one posture held throughout, spares
//! Ipopt the first iterations of pulling feet onto platforms and seats.

use crate::interval::quantities::contact_pose_of;
use crate::problem::{Component, DiscreteKind, Resolved};
use crate::solver::{EvalError, IpoptSolver, Nlp};
use mcmotion_core::bspline::{c2_junction, ClampedCubic};
use mcmotion_core::dynamics::{center_of_mass, forward_kinematics};
use mcmotion_core::scalar::{dual_gradient, dual_variable};
use mcmotion_core::Scalar;
use nalgebra::{DMatrix, DVector, Vector3};

/// Weight of the centre-of-mass term (per m^2) against the posture term (per rad^2).
const COM_WEIGHT: f64 = 100.0;
/// Weight of the base's x, y, z and yaw in the posture term: they follow the contacts.
const BASE_FREE_WEIGHT: f64 = 1e-3;

/// What one keyframe must satisfy.
struct Keyframe<'a> {
    r: &'a Resolved,
    /// Contacts that hold at the instant.
    contacts: Vec<usize>,
    /// For each of them, the pose already chosen for its stance at an earlier keyframe
    /// (floating components are shared over a stance).
    pinned: Vec<Option<[f64; 6]>>,
    /// Frame position targets (frame, components).
    frames: Vec<(usize, [Option<f64>; 3])>,
    /// Target of the centre of mass in the horizontal plane.
    com_xy: [f64; 2],
    reference: Vec<f64>,
    weights: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    start: Vec<f64>,
}

impl Keyframe<'_> {
    fn rows_len(&self) -> usize {
        6 * self.contacts.len()
            + self
                .frames
                .iter()
                .map(|(_, c)| c.iter().flatten().count())
                .sum::<usize>()
    }

    /// Objective and rows on any scalar.
    fn eval<S: Scalar>(&self, q: &[S]) -> (S, Vec<S>) {
        let model = &self.r.model;
        let kin = forward_kinematics(model, q);
        let mut f = S::zero();
        for (d, qd) in q.iter().enumerate() {
            let e = qd.clone() - self.reference[d];
            f += e.sq() * self.weights[d];
        }
        let (com, _) = center_of_mass(model, &kin);
        for (a, target) in self.com_xy.iter().enumerate() {
            f += (com.0[a].clone() - *target).sq() * COM_WEIGHT;
        }
        let mut rows = Vec::with_capacity(self.rows_len());
        for &c in &self.contacts {
            rows.extend(contact_pose_of(model, &kin, &self.r.contacts[c]));
        }
        for (frame, comps) in &self.frames {
            let p = kin.frame_pose(model, *frame).1;
            for (a, v) in comps.iter().enumerate() {
                if v.is_some() {
                    rows.push(p.0[a].clone());
                }
            }
        }
        (f, rows)
    }

    fn duals(&self, x: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
        let n = x.len();
        let q: Vec<_> = (0..n).map(|i| dual_variable(x[i], n, i)).collect();
        let (f, rows) = self.eval(&q);
        (
            dual_gradient(&f, n),
            rows.iter().map(|r| dual_gradient(r, n)).collect(),
        )
    }
}

impl Nlp for Keyframe<'_> {
    fn n(&self) -> usize {
        self.start.len()
    }
    fn m(&self) -> usize {
        self.rows_len()
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.copy_from_slice(&self.lower);
        x_u.copy_from_slice(&self.upper);
        let mut i = 0;
        for (&c, pinned) in self.contacts.iter().zip(&self.pinned) {
            for (k, comp) in self.r.contacts[c].target.iter().enumerate() {
                (g_l[i], g_u[i]) = match (*comp, pinned) {
                    (Component::Fixed(v), _) => (v, v),
                    (Component::Floating { .. }, Some(p)) => (p[k], p[k]),
                    (Component::Floating { lower, upper, .. }, None) => (lower, upper),
                };
                i += 1;
            }
        }
        for (_, comps) in &self.frames {
            for v in comps.iter().flatten() {
                (g_l[i], g_u[i]) = (*v, *v);
                i += 1;
            }
        }
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.start);
    }
    fn objective(&mut self, x: &[f64], _: bool) -> Result<f64, EvalError> {
        Ok(self.eval(x).0)
    }
    fn gradient(&mut self, x: &[f64], _: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        grad.copy_from_slice(&self.duals(x).0);
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g.copy_from_slice(&self.eval(x).1);
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let n = self.n();
        (0..self.m())
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .collect()
    }
    fn jacobian_values(&mut self, x: &[f64], _: bool, vals: &mut [f64]) -> Result<(), EvalError> {
        for (i, row) in self.duals(x).1.iter().enumerate() {
            vals[i * x.len()..(i + 1) * x.len()].copy_from_slice(row);
        }
        Ok(())
    }
}

/// World position of contact `c`'s target (floating components at their initial values).
fn target_position(r: &Resolved, c: usize) -> Vector3<f64> {
    let rc = &r.contacts[c];
    let v = |k: usize| rc.target[k].initial();
    rc.surface_pose.rot * Vector3::new(v(0), v(1), v(2)) + rc.surface_pose.trans
}

/// The initial guess: control-point postures and the stances' contact poses.
#[derive(Clone, Debug)]
pub struct Guess {
    /// `controls[j][i]`: posture of control point `i` of phase `j` (all `spans + 3`).
    pub controls: Vec<Vec<Vec<f64>>>,
    /// Pose of each stance's contact in its surface frame, as chosen at its first keyframe.
    pub stance_pose: Vec<Option<[f64; 6]>>,
    /// The static postures at the `phases + 1` phase boundaries.
    pub keyframes: Vec<Vec<f64>>,
    /// Where each keyframe puts the centre of mass in the horizontal plane (its target).
    pub com_targets: Vec<[f64; 2]>,
}

/// Static keyframes at the `phases + 1` boundaries near `reference` (see the module doc),
/// then every interior control point of phase `j` (with `spans[j]` spans) by the same
/// inverse kinematics with the phase's contacts, near the keyframes' blend and with the
/// centre of mass on the blend of their targets. A posture Ipopt cannot make exact is used
/// as Ipopt left it: it is only a guess.
// Why long: the keyframe postures, the interior control points and the stance poses are
// built in one pass over the phases, each from the ones before.
pub fn guess(r: &Resolved, reference: &[f64], spans: &[usize]) -> Guess {
    let model = &r.model;
    let nv = model.nv();
    let base = model.base.ndof();
    let np = r.phases.len();
    let mut weights = vec![1.0; nv];
    if base == 6 {
        for d in [0, 1, 2, 5] {
            weights[d] = BASE_FREE_WEIGHT;
        }
    }
    let (mut lower, mut upper) = (vec![f64::NEG_INFINITY; nv], vec![f64::INFINITY; nv]);
    if r.options.position_limits {
        for d in base..nv {
            if let Some((l, u)) = model.joints[d - base].limits.position() {
                (lower[d], upper[d]) = (l, u);
            }
        }
    }
    let solver = IpoptSolver::new()
        .print_level(0)
        .option_str("sb", "yes")
        .tol(1e-8)
        .max_iter(300)
        // MUMPS spends more on each call's setup than on these small systems (its Fortran
        // string handling was 38 % of the keyframes' time on the Talos walk): 2.5x faster.
        .linear_solver(crate::solver::LinearSolver::best());
    let mut stance_pose: Vec<Option<[f64; 6]>> = vec![None; r.stances.len()];
    let new = |contacts, frames, com_xy, reference, lower, upper, start| Keyframe {
        r,
        pinned: vec![],
        contacts,
        frames,
        com_xy,
        reference,
        weights: weights.clone(),
        lower,
        upper,
        start,
    };
    let mut keys: Vec<Vec<f64>> = Vec::with_capacity(np + 1);
    let mut coms: Vec<[f64; 2]> = Vec::with_capacity(np + 1);
    for b in 0..=np {
        let before = b.checked_sub(1).map(|j| &r.phase_contacts[j]);
        let after = r.phase_contacts.get(b);
        let mut contacts: Vec<usize> = before.into_iter().chain(after).flatten().copied().collect();
        contacts.sort_unstable();
        contacts.dedup();
        // The support at the instant: contacts of both phases, else of the later one.
        let shared: Vec<usize> = match (before, after) {
            (Some(x), Some(y)) => {
                let s: Vec<usize> = x.iter().filter(|c| y.contains(c)).copied().collect();
                if s.is_empty() {
                    y.clone()
                } else {
                    s
                }
            }
            (Some(x), None) | (None, Some(x)) => x.clone(),
            (None, None) => vec![],
        };
        let mut com = Vector3::zeros();
        let mut count = 0.0;
        for &c in &shared {
            let k = r.contacts[c].points.len() as f64;
            com += target_position(r, c) * k;
            count += k;
        }
        let mut start = keys.last().cloned().unwrap_or_else(|| reference.to_vec());
        let (mut lo, mut hi) = (lower.clone(), upper.clone());
        let mut frames = Vec::new();
        for dc in &r.discrete {
            if dc.phase + usize::from(dc.end) != b {
                continue;
            }
            match &dc.kind {
                DiscreteKind::Posture(v) => {
                    for &(d, val) in v {
                        (lo[d], hi[d], start[d]) = (val, val, val);
                    }
                }
                DiscreteKind::FrameAt(f, comps) => frames.push((*f, *comps)),
                DiscreteKind::Rest => {}
            }
        }
        for d in 0..nv {
            start[d] = start[d].clamp(lo[d], hi[d]);
        }
        let com_xy = if count > 0.0 {
            [com.x / count, com.y / count]
        } else {
            let c = center_of_mass(model, &forward_kinematics(model, reference)).0;
            [c.0[0], c.0[1]]
        };
        let kf = new(contacts, frames, com_xy, reference.to_vec(), lo, hi, start);
        keys.push(solve_posture(&solver, kf, b, &mut stance_pose));
        coms.push(com_xy);
    }
    let mut controls = Vec::with_capacity(np);
    for (j, &n_spans) in spans.iter().enumerate() {
        let spline = ClampedCubic::new(n_spans);
        let n = n_spans + 3;
        let (a, b) = (&keys[j], &keys[j + 1]);
        let mut phase = Vec::with_capacity(n);
        for i in 0..n {
            let g = spline.greville(i) / n_spans as f64;
            let s = progress(i, n, g);
            if s == 0.0 || s == 1.0 {
                phase.push(if s == 0.0 { a.clone() } else { b.clone() });
                continue;
            }
            let blend: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + (y - x) * s).collect();
            let com_xy = [0, 1].map(|k| coms[j][k] + (coms[j + 1][k] - coms[j][k]) * s);
            let contacts = r.phase_contacts[j].clone();
            let (lo, hi) = (lower.clone(), upper.clone());
            let kf = new(contacts, vec![], com_xy, blend.clone(), lo, hi, blend);
            phase.push(solve_posture(&solver, kf, j, &mut stance_pose));
        }
        controls.push(phase);
    }
    let durations: Vec<f64> = r.phases.iter().map(|p| p.duration.initial()).collect();
    Guess {
        controls: fit_controls(&controls, spans, &durations),
        stance_pose,
        keyframes: keys,
        com_targets: coms,
    }
}

/// The stance of contact `c` that covers boundary `b` (a stance from phase `first` to
/// `last` holds from boundary `first` to boundary `last + 1`).
fn stance_at(r: &Resolved, c: usize, b: usize) -> Option<usize> {
    r.stances
        .iter()
        .position(|s| s.contact == c && s.first <= b && b <= s.last + 1)
}

/// Solves one posture at boundary (or within phase) `b`: floating components of stances
/// already placed are pinned; stances it opens get their pose recorded.
fn solve_posture(
    solver: &IpoptSolver,
    mut kf: Keyframe,
    b: usize,
    stance_pose: &mut [Option<[f64; 6]>],
) -> Vec<f64> {
    let r = kf.r;
    kf.pinned = kf
        .contacts
        .iter()
        .map(|&c| stance_at(r, c, b).and_then(|s| stance_pose[s]))
        .collect();
    let q = match solver.solve(&mut kf) {
        Ok(res) if res.x.iter().all(|v| v.is_finite()) => res.x,
        _ => kf.start.clone(),
    };
    let kin = forward_kinematics(&r.model, &q);
    for &c in &kf.contacts {
        if let Some(s) = stance_at(r, c, b) {
            stance_pose[s].get_or_insert_with(|| contact_pose_of(&r.model, &kin, &r.contacts[c]));
        }
    }
    q
}

/// The control points closest (least squares) to `targets[j][i]` that the C2 junction
/// allows: the first three of every later phase follow from the phase before, so only the
/// others are free. Fitting all of them at once keeps a phase's end acceleration from
/// throwing the next phase off its targets.
fn fit_controls(
    targets: &[Vec<Vec<f64>>],
    spans: &[usize],
    durations: &[f64],
) -> Vec<Vec<Vec<f64>>> {
    let splines: Vec<ClampedCubic> = spans.iter().map(|&n| ClampedCubic::new(n)).collect();
    let owned: usize = spans
        .iter()
        .enumerate()
        .map(|(j, &n)| if j == 0 { n + 3 } else { n })
        .sum();
    // Each control point as a linear combination of the free ones.
    let mut coeffs: Vec<Vec<DVector<f64>>> = Vec::with_capacity(spans.len());
    let mut next = 0;
    for (j, &n) in spans.iter().enumerate() {
        let mut phase: Vec<DVector<f64>> = Vec::with_capacity(n + 3);
        if j > 0 {
            let prev = &coeffs[j - 1];
            let last = &prev[prev.len() - 3..];
            let mut first = [
                DVector::zeros(owned),
                DVector::zeros(owned),
                DVector::zeros(owned),
            ];
            for k in 0..owned {
                let p = [last[0][k], last[1][k], last[2][k]];
                let c = c2_junction(
                    &splines[j - 1],
                    &p,
                    &durations[j - 1],
                    &splines[j],
                    &durations[j],
                );
                for (f, v) in first.iter_mut().zip(c) {
                    f[k] = v;
                }
            }
            phase.extend(first);
        }
        while phase.len() < n + 3 {
            let mut e = DVector::zeros(owned);
            e[next] = 1.0;
            next += 1;
            phase.push(e);
        }
        coeffs.push(phase);
    }
    let rows: Vec<&DVector<f64>> = coeffs.iter().flatten().collect();
    let a = DMatrix::from_fn(rows.len(), owned, |i, k| rows[i][k]);
    let nv = targets[0][0].len();
    let b = DMatrix::from_fn(rows.len(), nv, |i, d| {
        let (mut j, mut i) = (0, i);
        while i >= targets[j].len() {
            i -= targets[j].len();
            j += 1;
        }
        targets[j][i][d]
    });
    let u = match a.clone().svd(true, true).solve(&b, 1e-10) {
        Ok(u) => u,
        Err(_) => return targets.to_vec(),
    };
    let fitted = &a * &u;
    let mut out = Vec::with_capacity(targets.len());
    let mut row = 0;
    for t in targets {
        out.push(
            (0..t.len())
                .map(|i| (0..nv).map(|d| fitted[(row + i, d)]).collect())
                .collect(),
        );
        row += t.len();
    }
    out
}

/// How far control point `i` of `n` (Greville abscissa `g` in [0, 1]) has moved from the
/// phase's first keyframe to its last: a smoothstep `3 g^2 - 2 g^3`, with the first three
/// and the last three control points on the keyframes where the phase has six or more, so
/// the phase starts and ends at rest with zero acceleration. Then the C2 junction asks
/// nothing of the next phase (the least-squares fit still moves the targets near a phase of
/// two spans, which cannot hold three); with an end acceleration, the junction pushed
/// `sit`'s `seated` posture 0.035 rad past a joint limit.
fn progress(i: usize, n: usize, g: f64) -> f64 {
    let held = if n >= 6 { 3 } else { 2 };
    if i < held {
        0.0
    } else if i + held >= n {
        1.0
    } else {
        let g = g.clamp(0.0, 1.0);
        g * g * (3.0 - 2.0 * g)
    }
}
