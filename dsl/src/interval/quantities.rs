//! Everything a constraint or the cost needs at one configuration, generic over the scalar:
//! on `Jet<Dual, K>` it gives Taylor series with exact gradients (the optimiser), on `f64` the
//! plain values at one instant (the dense verifier), on Taylor models enclosures over a
//! window of an interval (the proof).

use super::contact_forces::{distribute, world_force, ContactPoint};
use super::presence::{blended_forces, presence};
use crate::problem::{Resolved, ResolvedQuantity};
use mcmotion_core::dynamics::{
    center_of_mass, forward_kinematics, point_force_torques, rnea, Kinematics, PointForce,
};
use mcmotion_core::spatial::{Force, Vec3};
use mcmotion_core::Scalar;
use std::ops::Range;

/// Derived quantities of one phase at one configuration (or one interval, as series).
#[derive(Clone, Debug)]
pub struct Quantities<T> {
    /// Kinematics of every body.
    pub kin: Kinematics<T>,
    /// Generalised forces with the contact forces applied: joint torques (base rows are the
    /// balance residual, zero up to round-off).
    pub tau: Vec<T>,
    /// Base wrench D2 at the world origin (free-flyer only).
    pub d2: Option<Force<T>>,
    /// Contact points of the phase, slot after slot.
    pub points: Vec<ContactPoint<T>>,
    /// Force of each point in its contact frame (x, y tangential, z normal).
    pub forces: Vec<Vec3<T>>,
    /// Where a contact of the phase fades in or out: each point's share, its force per unit
    /// presence (`interval::presence`); empty otherwise (the shares are the forces).
    pub shares: Vec<Vec3<T>>,
    /// Points of each slot (active contact) in `points`.
    pub slot_points: Vec<Range<usize>>,
    /// Pose of each slot's robot frame in its surface frame: x, y, z, roll, pitch, yaw.
    pub contact_pose: Vec<[T; 6]>,
    /// Value of each bound active in the phase, in `Resolved::bounds` order (filtered).
    pub bound_values: Vec<T>,
    /// Coordinates, velocities and accelerations, kept only when a custom constraint covers
    /// the phase (empty otherwise).
    pub q: Vec<T>,
    /// See `q`.
    pub qd: Vec<T>,
    /// See `q`.
    pub qdd: Vec<T>,
}

/// Why a configuration could not be evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalFailure(pub String);

pub use mcmotion_core::dynamics::rpy_of;

impl<T> Quantities<T> {
    /// The share of point `p` (its force per unit presence): what the friction rows bound.
    pub fn share(&self, p: usize) -> &Vec3<T> {
        self.shares.get(p).unwrap_or(&self.forces[p])
    }
}

/// Pose of contact `rc`'s robot frame in its surface frame: x, y, z and ZYX Euler angles.
pub fn contact_pose_of<T: Scalar>(
    model: &mcmotion_core::Model,
    kin: &Kinematics<T>,
    rc: &crate::problem::ResolvedContact,
) -> [T; 6] {
    kin.frame_pose_in(model, rc.frame, &rc.surface_pose)
}

/// Bounds of `r` active in phase `j`, as indices into `r.bounds`.
pub fn phase_bounds(r: &Resolved, j: usize) -> Vec<usize> {
    (0..r.bounds.len())
        .filter(|&b| r.bounds[b].phases.contains(&j))
        .collect()
}

/// Evaluates phase `j`'s quantities at `q, qd, qdd` with force-distribution weights `betas`
/// (one per active contact), at the phase fraction `s` (0 at its start, 1 at its end; it
/// matters only where a contact fades in or out).
// Why long: one Taylor pass over the interval in dependency order: splines, kinematics,
// RNEA, contact forces, torques.
pub fn quantities<T: Scalar>(
    r: &Resolved,
    j: usize,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    betas: &[T],
    s: &T,
) -> Result<Quantities<T>, EvalFailure> {
    let model = &r.model;
    let presence = presence(r, j, s);
    let fades = presence.iter().any(Option::is_some);
    let kin = forward_kinematics(model, q);
    let out = rnea(model, &kin, q, qd, qdd, &[]);
    let mut tau = out.tau;
    let mut points = Vec::new();
    let mut slot_points = Vec::new();
    let mut contact_pose = Vec::new();
    for (slot, &c) in r.phase_contacts[j].iter().enumerate() {
        let rc = &r.contacts[c];
        let rs = rc.surface_pose.rot;
        let axes = [
            rs.column(0).into(),
            rs.column(1).into(),
            rs.column(2).into(),
        ];
        let inv_wn = T::one() / &betas[slot];
        let inv_wt = inv_wn.clone() * (1.0 / rc.alpha);
        let start = points.len();
        for pb in &rc.points_body {
            points.push(ContactPoint {
                p: kin.point(rc.body, pb),
                axes,
                inv_wt: inv_wt.clone(),
                inv_wn: inv_wn.clone(),
            });
        }
        slot_points.push(start..points.len());
        contact_pose.push(contact_pose_of(model, &kin, rc));
    }
    let (forces, shares) = match &out.base_wrench {
        Some(d2) if !points.is_empty() => {
            let singular = || {
                EvalFailure(format!(
                    "phase `{}`: the contact points cannot carry the base wrench (Omega is singular)",
                    r.phases[j].name
                ))
            };
            let (f, shares) = if fades {
                blended_forces(d2, &points, &slot_points, &presence).ok_or_else(singular)?
            } else {
                (distribute(d2, &points).ok_or_else(singular)?, Vec::new())
            };
            let fext: Vec<PointForce<T>> = r.phase_contacts[j]
                .iter()
                .enumerate()
                .flat_map(|(slot, &c)| {
                    slot_points[slot]
                        .clone()
                        .map(move |i| (i, r.contacts[c].body))
                })
                .map(|(i, body)| PointForce {
                    body,
                    point: points[i].p.clone(),
                    force: world_force(&points[i], &f[i]),
                })
                .collect();
            let jtf = point_force_torques(model, &kin, q, &fext);
            for (t, g) in tau.iter_mut().zip(jtf) {
                *t -= g;
            }
            (f, shares)
        }
        _ => (vec![], vec![]),
    };
    let mut bound_values = Vec::new();
    for b in phase_bounds(r, j) {
        let v = match &r.bounds[b].quantity {
            ResolvedQuantity::BaseWrench(k) => {
                let d2 = out.base_wrench.as_ref().expect("checked: free-flyer");
                if *k < 3 {
                    d2.n.0[*k].clone()
                } else {
                    d2.f.0[*k - 3].clone()
                }
            }
            ResolvedQuantity::FramePosition(f, a) => kin.frame_pose(model, *f).1 .0[*a].clone(),
            ResolvedQuantity::FrameOrientation(f, a) => {
                rpy_of(&kin.frame_pose(model, *f).0)[*a].clone()
            }
            ResolvedQuantity::Com(a) => center_of_mass(model, &kin).0 .0[*a].clone(),
            ResolvedQuantity::Dof(d) => q[*d].clone(),
        };
        bound_values.push(v);
    }
    let keep = r.customs.iter().any(|c| c.phases.contains(&j));
    let copy = |v: &[T]| if keep { v.to_vec() } else { Vec::new() };
    Ok(Quantities {
        q: copy(q),
        qd: copy(qd),
        qdd: copy(qdd),
        kin,
        tau,
        d2: out.base_wrench,
        points,
        forces,
        shares,
        slot_points,
        contact_pose,
        bound_values,
    })
}
