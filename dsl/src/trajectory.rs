//! The solved motion as plain B-splines: q, q', q'', q''' of every dof at any time, by f64
//! Cox-de Boor evaluation (independent of the per-interval Taylor machinery).

use crate::ctrl;
use crate::nlp::Transcription;
use mcmotion_core::bspline::ClampedCubic;

/// One phase's splines.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseSpline {
    /// Start time of the phase in the motion.
    pub start: f64,
    /// Duration.
    pub duration: f64,
    /// The spline shape (span count).
    pub spline: ClampedCubic,
    /// `ctrl[dof]`: control points of each dof.
    pub ctrl: Vec<Vec<f64>>,
}

/// The whole motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Phases in time order.
    pub phases: Vec<PhaseSpline>,
}

/// Position, velocity, acceleration and jerk of every dof at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// q.
    pub q: Vec<f64>,
    /// q'.
    pub qd: Vec<f64>,
    /// q''.
    pub qdd: Vec<f64>,
    /// q'''.
    pub jerk: Vec<f64>,
}

impl Trajectory {
    /// The motion encoded by decision vector `x`.
    pub fn from_x(t: &Transcription, x: &[f64]) -> Trajectory {
        let cv = ctrl::evaluate(&t.layout, &t.plan.ctrl_deps, &t.plan.fixed_durations, x);
        let mut start = 0.0;
        let phases = (0..t.layout.spans.len())
            .map(|j| {
                let p = PhaseSpline {
                    start,
                    duration: cv.durations[j],
                    spline: ClampedCubic::new(t.layout.spans[j]),
                    ctrl: (0..t.layout.nv).map(|d| cv.value[d][j].clone()).collect(),
                };
                start += p.duration;
                p
            })
            .collect();
        Trajectory { phases }
    }

    /// Total duration.
    pub fn duration(&self) -> f64 {
        self.phases.last().map_or(0.0, |p| p.start + p.duration)
    }

    /// Phase containing time `t` (clamped to the motion) and the time within it.
    pub fn locate(&self, t: f64) -> (usize, f64) {
        let t = t.clamp(0.0, self.duration());
        for (j, p) in self.phases.iter().enumerate() {
            if t < p.start + p.duration || j + 1 == self.phases.len() {
                return (j, (t - p.start).clamp(0.0, p.duration));
            }
        }
        (0, 0.0)
    }

    /// State at time `tl` within phase `j`.
    pub fn state_in(&self, j: usize, tl: f64) -> State {
        let p = &self.phases[j];
        let d = |order: usize| -> Vec<f64> {
            p.ctrl
                .iter()
                .map(|c| p.spline.eval_deriv(c, p.duration, tl, order))
                .collect()
        };
        State {
            q: d(0),
            qd: d(1),
            qdd: d(2),
            jerk: d(3),
        }
    }

    /// State at motion time `t`.
    pub fn state(&self, t: f64) -> State {
        let (j, tl) = self.locate(t);
        self.state_in(j, tl)
    }
}
