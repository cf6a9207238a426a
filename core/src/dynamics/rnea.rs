//! Recursive Newton-Euler inverse dynamics, with optional external point forces.

use super::base::{euler_rate_matrix, euler_rate_matrix_dot_times};
use super::joint_frame::{
    add_axis_scaled, add_const_cross, add_cross_const_scaled, dense, dot_const, ConstInertia,
    LocalRot,
};
use super::kinematics::Kinematics;
use crate::spatial::{Force, Motion, Vec3};
use crate::{BaseKind, JointKind, Model, Scalar};

/// A force applied to the robot at a point, both in world coordinates.
#[derive(Clone, Debug)]
pub struct PointForce<S> {
    /// Body the force acts on.
    pub body: usize,
    /// Application point, world frame.
    pub point: Vec3<S>,
    /// Force on the robot, world frame.
    pub force: Vec3<S>,
}

/// Result of [`rnea`].
#[derive(Clone, Debug)]
pub struct Rnea<S> {
    /// Generalised forces, length `nv` (base rows first with a free-flyer).
    pub tau: Vec<S>,
    /// With a free-flyer: the wrench the world must apply to the base to produce the motion
    /// (the paper's D2), as moment about the world origin and force, world axes.
    pub base_wrench: Option<Force<S>>,
}

/// Inverse dynamics `tau = M(q) qdd + h(q, qd) - J^T f_ext` for the configuration whose
/// kinematics `kin` were computed from `q`.
pub fn rnea<S: Scalar>(
    model: &Model,
    kin: &Kinematics<S>,
    q: &[S],
    qd: &[S],
    qdd: &[S],
    fext: &[PointForce<S>],
) -> Rnea<S> {
    let nv = model.nv();
    assert!(
        q.len() == nv && qd.len() == nv && qdd.len() == nv,
        "q, qd, qdd must have length nv"
    );
    let nb = model.nbodies();
    let mut v: Vec<Motion<S>> = Vec::with_capacity(nb);
    let mut a: Vec<Motion<S>> = Vec::with_capacity(nb);
    let mut f: Vec<Force<S>> = Vec::with_capacity(nb);
    let (v0, a0) = root_motion(model, kin, q, qd, qdd);
    v.push(v0);
    a.push(a0);
    f.push(body_force(
        &ConstInertia::new(&model.root_inertia),
        &v[0],
        &a[0],
    ));
    for (i, j) in model.joints.iter().enumerate() {
        let b = i + 1;
        let (qdj, qddj) = (&qd[j.idx_v], &qdd[j.idx_v]);
        let (vb, ab) = if dense::<S>() {
            // f64: full 3x3 products vectorise; structure only pays for dual and jet scalars.
            let (rl, pl) = (&kin.local_rot[b], &kin.local_trans[b]);
            dense_step(j, rl, pl, &v[j.parent], &a[j.parent], qdj, qddj)
        } else {
            structured_step(j, kin, b, &v[j.parent], &a[j.parent], qdj, qddj)
        };
        f.push(body_force(&ConstInertia::new(&j.inertia), &vb, &ab));
        v.push(vb);
        a.push(ab);
    }
    apply_point_forces(kin, fext, &mut f);
    let mut tau = vec![S::zero(); nv];
    for (i, j) in model.joints.iter().enumerate().rev() {
        let b = i + 1;
        let fb = std::mem::replace(&mut f[b], Force::zeros());
        tau[j.idx_v] = match j.kind {
            JointKind::Revolute { axis, .. } => dot_const(&axis, &fb.n),
            JointKind::Prismatic { axis } => dot_const(&axis, &fb.f),
        };
        let to_parent = force_to_parent(j, kin, b, fb);
        f[j.parent].add_assign(&to_parent);
    }
    let base_wrench = base_wrench(model, kin, q, &f[0], &mut tau);
    Rnea { tau, base_wrench }
}

/// The root body's twist and spatial acceleration in its own frame, gravity as an upward
/// acceleration of the base (the usual RNEA trick).
fn root_motion<S: Scalar>(
    model: &Model,
    kin: &Kinematics<S>,
    q: &[S],
    qd: &[S],
    qdd: &[S],
) -> (Motion<S>, Motion<S>) {
    let r0 = &kin.rot[0];
    let minus_g = Vec3::<S>::from_f64(&(-model.gravity));
    match model.base {
        BaseKind::Fixed => (
            Motion::zeros(),
            Motion {
                w: Vec3::zeros(),
                v: minus_g,
            },
        ),
        BaseKind::FreeFlyer => {
            let e = euler_rate_matrix(&q[3..6]);
            let w_world = e.mul_vec(&Vec3([qd[3].clone(), qd[4].clone(), qd[5].clone()]));
            let dw_world = e
                .mul_vec(&Vec3([qdd[3].clone(), qdd[4].clone(), qdd[5].clone()]))
                .add(&euler_rate_matrix_dot_times(&q[3..6], &qd[3..6]));
            let w = r0.tr_mul_vec(&w_world);
            let lin = r0.tr_mul_vec(&Vec3([qd[0].clone(), qd[1].clone(), qd[2].clone()]));
            let acc = Vec3([qdd[0].clone(), qdd[1].clone(), qdd[2].clone()]).add(&minus_g);
            let av = r0.tr_mul_vec(&acc).sub(&w.cross(&lin));
            let a0 = Motion {
                w: r0.tr_mul_vec(&dw_world),
                v: av,
            };
            (Motion { w, v: lin }, a0)
        }
    }
}

/// One forward step exploiting the joint's structure (axis-aligned rotation, constant
/// offset), for dual and jet scalars: body `b`'s twist and acceleration from its parent's.
fn structured_step<S: Scalar>(
    j: &crate::Joint,
    kin: &Kinematics<S>,
    b: usize,
    vp: &Motion<S>,
    ap: &Motion<S>,
    qdj: &S,
    qddj: &S,
) -> (Motion<S>, Motion<S>) {
    let lr = LocalRot::new(&j.kind, &j.placement.rot, &kin.local_rot[b]);
    // X v_parent = L^T (v_p + w_p x p), with p constant for a revolute joint.
    let shift = |m: &Motion<S>| -> Vec3<S> {
        match j.kind {
            JointKind::Revolute { .. } => {
                let mut lin = m.v.clone();
                add_const_cross(&mut lin, &(-j.placement.trans), &m.w);
                lin
            }
            JointKind::Prismatic { .. } => m.v.add(&m.w.cross(&kin.local_trans[b])),
        }
    };
    let mut vb = Motion {
        w: lr.tr_mul_vec(vp.w.clone()),
        v: lr.tr_mul_vec(shift(vp)),
    };
    let mut ab = Motion {
        w: lr.tr_mul_vec(ap.w.clone()),
        v: lr.tr_mul_vec(shift(ap)),
    };
    match j.kind {
        JointKind::Revolute { axis, .. } => {
            add_axis_scaled(&mut vb.w, &axis, qdj);
            add_axis_scaled(&mut ab.w, &axis, qddj);
            // v x (S qd) with S = [axis; 0].
            add_cross_const_scaled(&mut ab.w, &vb.w, &axis, qdj);
            add_cross_const_scaled(&mut ab.v, &vb.v, &axis, qdj);
        }
        JointKind::Prismatic { axis } => {
            add_axis_scaled(&mut vb.v, &axis, qdj);
            add_axis_scaled(&mut ab.v, &axis, qddj);
            add_cross_const_scaled(&mut ab.v, &vb.w, &axis, qdj);
        }
    }
    (vb, ab)
}

/// Subtracts each point force (expressed in its body's frame at the body origin) from that
/// body's force: it relieves the joints.
fn apply_point_forces<S: Scalar>(kin: &Kinematics<S>, fext: &[PointForce<S>], f: &mut [Force<S>]) {
    for pf in fext {
        let rb = &kin.rot[pf.body];
        let fl = rb.tr_mul_vec(&pf.force);
        let xl = rb.tr_mul_vec(&pf.point.sub(&kin.trans[pf.body]));
        let fb = &mut f[pf.body];
        fb.n = fb.n.sub(&xl.cross(&fl));
        fb.f = fb.f.sub(&fl);
    }
}

/// Body `b`'s force `fb` expressed in its parent's frame.
fn force_to_parent<S: Scalar>(
    j: &crate::Joint,
    kin: &Kinematics<S>,
    b: usize,
    fb: Force<S>,
) -> Force<S> {
    let (rl, pl) = (&kin.local_rot[b], &kin.local_trans[b]);
    let (ff, nn) = if dense::<S>() {
        let ff = rl.mul_vec(&fb.f);
        let nn = rl.mul_vec(&fb.n).add(&pl.cross(&ff));
        (ff, nn)
    } else {
        let lr = LocalRot::new(&j.kind, &j.placement.rot, rl);
        let ff = lr.mul_vec(fb.f);
        let mut nn = lr.mul_vec(fb.n);
        match j.kind {
            JointKind::Revolute { .. } => add_const_cross(&mut nn, &j.placement.trans, &ff),
            JointKind::Prismatic { .. } => nn.add_assign(&pl.cross(&ff)),
        }
        (ff, nn)
    };
    Force { n: nn, f: ff }
}

/// With a free-flyer: the base rows of `tau` (the generalised forces of the base
/// coordinates) and the base wrench D2 at the world origin from the root body's force `f0`.
fn base_wrench<S: Scalar>(
    model: &Model,
    kin: &Kinematics<S>,
    q: &[S],
    f0: &Force<S>,
    tau: &mut [S],
) -> Option<Force<S>> {
    match model.base {
        BaseKind::Fixed => None,
        BaseKind::FreeFlyer => {
            let r0 = &kin.rot[0];
            let fw = r0.mul_vec(&f0.f);
            let nw = r0.mul_vec(&f0.n);
            let e = euler_rate_matrix(&q[3..6]);
            let tr = e.tr_mul_vec(&nw);
            tau[..3].clone_from_slice(&fw.0);
            tau[3..6].clone_from_slice(&tr.0);
            Some(Force {
                n: nw.add(&kin.trans[0].cross(&fw)),
                f: fw,
            })
        }
    }
}

/// One forward step of the original dense recursion (used for `f64`).
fn dense_step<S: Scalar>(
    j: &crate::Joint,
    rl: &crate::spatial::Mat3<S>,
    pl: &Vec3<S>,
    vp: &Motion<S>,
    ap: &Motion<S>,
    qdj: &S,
    qddj: &S,
) -> (Motion<S>, Motion<S>) {
    let mut vb = Motion {
        w: rl.tr_mul_vec(&vp.w),
        v: rl.tr_mul_vec(&vp.v.add(&vp.w.cross(pl))),
    };
    let mut ab = Motion {
        w: rl.tr_mul_vec(&ap.w),
        v: rl.tr_mul_vec(&ap.v.add(&ap.w.cross(pl))),
    };
    match j.kind {
        JointKind::Revolute { axis, .. } => {
            let sv = Vec3::<S>::from_f64(&axis).scale(qdj);
            vb.w.add_assign(&sv);
            ab.w.add_assign(&Vec3::<S>::from_f64(&axis).scale(qddj));
            ab.w.add_assign(&vb.w.cross(&sv));
            ab.v.add_assign(&vb.v.cross(&sv));
        }
        JointKind::Prismatic { axis } => {
            let sv = Vec3::<S>::from_f64(&axis).scale(qdj);
            vb.v.add_assign(&sv);
            ab.v.add_assign(&Vec3::<S>::from_f64(&axis).scale(qddj));
            ab.v.add_assign(&vb.w.cross(&sv));
        }
    }
    (vb, ab)
}

/// `I a + v x* (I v)`: the net force body `b` needs for its motion.
fn body_force<S: Scalar>(inertia: &ConstInertia, v: &Motion<S>, a: &Motion<S>) -> Force<S> {
    let (n, f) = inertia.apply(&a.w, &a.v);
    let mut fb = Force { n, f };
    let (n, f) = inertia.apply(&v.w, &v.v);
    fb.add_assign(&v.cross_force(&Force { n, f }));
    fb
}

/// Nonlinear effects `h(q, qd) = C(q, qd) qd + g(q)` (RNEA with zero acceleration).
pub fn nonlinear_effects<S: Scalar>(
    model: &Model,
    kin: &Kinematics<S>,
    q: &[S],
    qd: &[S],
) -> Vec<S> {
    let zeros = vec![S::zero(); model.nv()];
    rnea(model, kin, q, qd, &zeros, &[]).tau
}
