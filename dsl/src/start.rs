//! The start point and the variable bounds of the decision vector ([`Layout`]): control
//! points from the initial guess (a posture, a line between two postures, keyframes by
//! inverse kinematics, or a warm start), betas at 1, durations and floating components at
//! their initial values; owned control points carry the joints' position limits; separating
//! planes in `[0, 1]`, started from the motion of the initial guess (see
//! `Layout::start_planes`).

use crate::ctrl::{self, CtrlDeps};
use crate::layout::Layout;
use crate::problem::{Beta, Component, Duration, InitialGuess, ProblemError, Resolved};
use mcmotion_core::bspline::{span_poly_centred, ClampedCubic};
use mcmotion_core::collision::initial_plane;
use mcmotion_core::dynamics::{forward_kinematics, Kinematics};
use nalgebra::Vector3;

/// Instants of an interval (in half-widths from its middle) where a plane's start is chosen.
const PLANE_SAMPLES: [f64; 5] = [-1.0, -0.5, 0.0, 0.5, 1.0];

/// Initial point and variable bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    /// Initial decision vector.
    pub x: Vec<f64>,
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
}

impl Start {
    /// `x` with every owned control point moved by a deterministic pseudo-random offset,
    /// uniform in `[-scale, scale]` (rad or m), then clamped to its bounds; durations, betas,
    /// floating components and planes unchanged. Seed 0 gives `x` itself. A start this near
    /// the guess is as good a guess: whether a solve's outcome survives it says how much the
    /// outcome rests on the exact start (`examples/robustness.rs`).
    pub fn jittered(&self, layout: &Layout, seed: u64, scale: f64) -> Vec<f64> {
        let mut x = self.x.clone();
        if seed == 0 {
            return x;
        }
        // splitmix64: small, deterministic, and the same on every machine.
        let mut state = seed;
        let mut next = move || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64
        };
        for (_, _, _, v) in layout.owned_ctrl() {
            let u = 2.0 * next() - 1.0;
            x[v] = (x[v] + scale * u).clamp(self.lower[v], self.upper[v]);
        }
        x
    }
}

impl Layout {
    /// The initial decision vector and the variable bounds.
    // Why long: each block of the decision vector gets its start and bounds in layout
    // order.
    pub fn initial(&self, r: &Resolved) -> Result<Start, ProblemError> {
        let mut x = vec![0.0; self.n];
        let mut lo = vec![f64::NEG_INFINITY; self.n];
        let mut hi = vec![f64::INFINITY; self.n];
        let base = r.model.base.ndof();
        let durations: Vec<f64> = r.phases.iter().map(|p| p.duration.initial()).collect();
        let total: f64 = durations.iter().sum();
        let guess = match &r.initial {
            InitialGuess::Keyframes(q) => Some(crate::keyframes::guess(r, q, &self.spans)),
            _ => None,
        };
        let mut start = 0.0;
        for (j, &spans) in self.spans.iter().enumerate() {
            let spline = mcmotion_core::bspline::ClampedCubic::new(spans);
            for d in 0..self.nv {
                for i in 0..self.n_ctrl(j) {
                    if let Some(v) = self.ctrl_var(j, d, i) {
                        match &r.initial {
                            InitialGuess::Posture(q) => x[v] = q[d],
                            InitialGuess::Interpolate(a, b) => {
                                // Control points at their Greville abscissae give the line.
                                let g = spline.greville(i);
                                let tau = (start + g * durations[j] / spans as f64) / total;
                                x[v] = a[d] + (b[d] - a[d]) * tau;
                            }
                            InitialGuess::Keyframes(_) => {
                                x[v] = guess.as_ref().expect("computed above").controls[j][i][d];
                            }
                            InitialGuess::Warm(_) => {}
                        }
                        // A clamped B-spline stays in the hull of its control points, so
                        // bounding owned control points bounds the trajectory exactly.
                        if r.options.position_limits && d >= base {
                            if let Some((l, u)) = r.model.joints[d - base].limits.position() {
                                lo[v] = l;
                                hi[v] = u;
                            }
                        }
                    }
                }
            }
            start += durations[j];
        }
        for row in &self.beta {
            for v in row.iter().flatten() {
                x[*v] = 1.0;
                if let Beta::Optimised { lower, upper } = r.options.beta {
                    lo[*v] = lower;
                    hi[*v] = upper;
                }
            }
        }
        for (j, v) in self.duration.iter().enumerate() {
            if let (Some(v), Duration::Free { lower, upper, init }) = (v, r.phases[j].duration) {
                x[*v] = init;
                lo[*v] = lower;
                hi[*v] = upper;
            }
        }
        for (s, comps) in self.floating.iter().enumerate() {
            let target = &r.contacts[r.stances[s].contact].target;
            for (k, v) in comps.iter().enumerate() {
                if let (Some(v), Component::Floating { lower, upper, init }) = (v, target[k]) {
                    x[*v] = init;
                    lo[*v] = lower;
                    hi[*v] = upper;
                }
            }
        }
        if let Some(guess) = &guess {
            // Floating components start where the keyframe opening the stance put them.
            for (s, comps) in self.floating.iter().enumerate() {
                if let Some(pose) = guess.stance_pose[s] {
                    for (k, v) in comps.iter().enumerate() {
                        if let Some(v) = v {
                            x[*v] = pose[k];
                        }
                    }
                }
            }
        }
        for v in self.planes.iter().flatten().flatten() {
            lo[*v..*v + 6].fill(0.0);
            hi[*v..*v + 6].fill(1.0);
        }
        self.start_planes(r, &mut x);
        if let InitialGuess::Warm(w) = &r.initial {
            if w.len() != self.n {
                return Err(ProblemError::Invalid(format!(
                    "warm start has {} values, the problem has {} variables",
                    w.len(),
                    self.n
                )));
            }
            x.clone_from(w);
        }
        for k in 0..self.n {
            x[k] = x[k].clamp(lo[k], hi[k]);
        }
        Ok(Start {
            x,
            lower: lo,
            upper: hi,
        })
    }

    /// Each separating plane at the motion that `x` encodes (its control points and
    /// durations): the direction that [`initial_plane`] picks for the shape's balls at
    /// [`PLANE_SAMPLES`] of the interval, towards their centroid at its middle.
    fn start_planes(&self, r: &Resolved, x: &mut [f64]) {
        let warm = matches!(r.initial, InitialGuess::Warm(_));
        if warm || self.planes.iter().flatten().all(Vec::is_empty) {
            return;
        }
        let fixed: Vec<f64> = r.phases.iter().map(|p| p.duration.initial()).collect();
        let cv = ctrl::evaluate(self, &CtrlDeps::new(self), &fixed, x);
        for (j, spans) in self.planes.iter().enumerate() {
            let ids = r.clearance.planes_in(j);
            let matrices = ClampedCubic::new(self.spans[j]).centred_span_matrices();
            let h = cv.durations[j] / self.spans[j] as f64;
            for (k, planes) in spans.iter().enumerate() {
                let kins: Vec<_> = PLANE_SAMPLES
                    .iter()
                    .map(|s| {
                        let q: Vec<f64> = (0..self.nv)
                            .map(|d| {
                                let c = std::array::from_fn(|i| cv.value[d][j][k + i]);
                                span_poly_centred(&matrices[k], &c, &h).value(&(s * h / 2.0))
                            })
                            .collect();
                        forward_kinematics(&r.model, &q)
                    })
                    .collect();
                for (&id, &v) in ids.iter().zip(planes) {
                    if let Some(plane) = start_plane(r, id, &kins) {
                        x[v..v + 6].copy_from_slice(&plane);
                    }
                }
            }
        }
    }
}

/// The start of plane `id` (in `Clearances::planes`) on one interval from the kinematics at
/// [`PLANE_SAMPLES`], from its shape's balls.
fn start_plane(r: &Resolved, id: usize, kins: &[Kinematics<f64>]) -> Option<[f64; 6]> {
    let mut balls = Vec::new();
    let mut mid = Vec::new();
    for t in r.clearance.terms.iter().filter(|t| t.plane == Some(id)) {
        for (i, kin) in kins.iter().enumerate() {
            let c = kin.point(t.body, &t.ball.center).re();
            balls.push((c, t.ball.radius));
            if PLANE_SAMPLES[i] == 0.0 {
                mid.push(c);
            }
        }
    }
    if mid.is_empty() {
        return None;
    }
    let centroid = mid.iter().sum::<Vector3<f64>>() / mid.len() as f64;
    Some(initial_plane(
        &balls,
        &[centroid],
        &r.clearance.planes[id].cuboid,
    ))
}
