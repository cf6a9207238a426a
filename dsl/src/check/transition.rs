//! What happens where the stance changes (issue 34): at every phase boundary whose contacts
//! differ, the largest jump of a contact point's force across the instant (a contact on one
//! side only counts its whole force there: it is made or broken), and the largest speed of
//! a made contact's points at touch-down. Stance contacts hold their place over whole
//! intervals and the motion is C2, so a landing body arrives at the drift's rate (near zero);
//! the force jump is zero where forces are continuous (`Options::force_continuity`), up to
//! the D2 a flight phase next door allows (`Options::flight_tolerance`).

use super::sampled::sample;
use crate::interval::contact_forces::world_force;
use crate::interval::quantities::Quantities;
use crate::nlp::Transcription;
use crate::trajectory::Trajectory;
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::Jet;
use nalgebra::Vector3;
use serde::Serialize;

/// One phase boundary where the stance changes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Transition {
    /// The phase that ends.
    pub from: String,
    /// The phase that starts.
    pub to: String,
    /// Motion time of the boundary (s).
    pub t: f64,
    /// Largest `|F_after - F_before|` of a contact point (N, world frame).
    pub force_jump: f64,
    /// Where it is: contact and point.
    pub jump_at: Option<String>,
    /// Largest speed of a made contact's points at the instant (m/s; `None`: none is made).
    pub touchdown_speed: Option<f64>,
}

/// The [`Transition`] of every boundary of the motion `traj` (encoded by `x`) whose contacts
/// change; a side whose forces do not evaluate (a singular stance) is left out.
pub fn transitions(t: &Transcription, x: &[f64], traj: &Trajectory) -> Vec<Transition> {
    let r = &t.resolved;
    let mut out = Vec::new();
    for j in 0..traj.phases.len().saturating_sub(1) {
        if !crate::constraints::stance_changes(r, j, true) {
            continue;
        }
        let end = traj.phases[j].duration;
        let (before, after) = (traj.state_in(j, end), traj.state_in(j + 1, 0.0));
        let (Ok(qa), Ok(qb)) = (
            sample(t, x, (j, 1.0), &before),
            sample(t, x, (j + 1, 0.0), &after),
        ) else {
            continue;
        };
        let (fa, fb) = (point_forces(t, j, &qa), point_forces(t, j + 1, &qb));
        let mut jump = (0.0f64, None);
        let keys = fa.iter().chain(&fb).map(|(k, _)| *k);
        for key in keys {
            let get = |side: &[((usize, usize), Vector3<f64>)]| {
                side.iter()
                    .find(|(k, _)| *k == key)
                    .map_or(Vector3::zeros(), |(_, f)| *f)
            };
            let d = (get(&fa) - get(&fb)).norm();
            if jump.1.is_none() || d > jump.0 {
                jump = (d, Some(key));
            }
        }
        let made: Vec<usize> = (r.phase_contacts[j + 1].iter())
            .filter(|c| !r.phase_contacts[j].contains(c))
            .copied()
            .collect();
        let touchdown_speed = (!made.is_empty()).then(|| {
            let q: Vec<Jet<f64, 1>> = (after.q.iter().zip(&after.qd))
                .map(|(&q, &v)| Jet::from_fn(|i| if i == 0 { q } else { v }))
                .collect();
            let kin = forward_kinematics(&r.model, &q);
            (made.iter())
                .flat_map(|&c| {
                    let rc = &r.contacts[c];
                    let kin = &kin;
                    rc.points_body.iter().map(move |pb| {
                        let p = kin.point(rc.body, pb);
                        Vector3::from_fn(|a, _| *p.0[a].coeff(1)).norm()
                    })
                })
                .fold(0.0, f64::max)
        });
        out.push(Transition {
            from: r.phases[j].name.clone(),
            to: r.phases[j + 1].name.clone(),
            t: traj.phases[j + 1].start,
            force_jump: jump.0,
            jump_at: jump
                .1
                .map(|(c, p)| format!("{} point {p}", r.contacts[c].name)),
            touchdown_speed,
        });
    }
    out
}

/// Each point's world force in phase `j`, keyed by (contact, point of the contact).
fn point_forces(
    t: &Transcription,
    j: usize,
    q: &Quantities<f64>,
) -> Vec<((usize, usize), Vector3<f64>)> {
    let r = &t.resolved;
    if q.forces.is_empty() {
        return Vec::new();
    }
    (r.phase_contacts[j].iter().enumerate())
        .flat_map(|(slot, &c)| {
            q.slot_points[slot].clone().enumerate().map(move |(p, i)| {
                let f = world_force(&q.points[i], &q.forces[i]);
                ((c, p), Vector3::new(f.0[0], f.0[1], f.0[2]))
            })
        })
        .collect()
}
