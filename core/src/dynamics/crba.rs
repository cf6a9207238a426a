//! Composite rigid-body algorithm: the joint-space mass matrix.

use super::base::euler_rate_matrix;
use super::inertia::SpatialInertia;
use super::joint_frame::{add_const_cross, dot_const, LocalRot};
use super::kinematics::Kinematics;
use crate::spatial::{Force, Motion, Vec3};
use crate::{BaseKind, JointKind, Model, Scalar};

/// Mass matrix `M(q)` (row-major, `nv x nv`, symmetric) in the model's coordinates.
pub fn crba<S: Scalar>(model: &Model, kin: &Kinematics<S>, q: &[S]) -> Vec<Vec<S>> {
    let nv = model.nv();
    let nb = model.nbodies();
    let mut ic: Vec<SpatialInertia<S>> = (0..nb)
        .map(|b| SpatialInertia::from_body(model.inertia(b)))
        .collect();
    for b in (1..nb).rev() {
        let (lo, hi) = ic.split_at_mut(b);
        hi[0].add_to_parent(
            &kin.local_rot[b],
            &kin.local_trans[b],
            &mut lo[model.parent(b)],
        );
    }
    let mut m = vec![vec![S::zero(); nv]; nv];
    let base = base_subspace(model, kin, q);
    for (i, j) in model.joints.iter().enumerate() {
        let b = i + 1;
        let mut fb = ic[b].apply(&joint_subspace(&j.kind));
        let col = j.idx_v;
        m[col][col] = dot(&joint_subspace(&j.kind), &fb);
        let mut body = b;
        while body > 0 {
            // fb <- X^* fb (child body to its parent), by the structured local rotation.
            let jb = &model.joints[body - 1];
            let lr = LocalRot::new(&jb.kind, &jb.placement.rot, &kin.local_rot[body]);
            let Force { n, f } = fb;
            let ff = lr.mul_vec(f);
            let mut nn = lr.mul_vec(n);
            match jb.kind {
                JointKind::Revolute { .. } => add_const_cross(&mut nn, &jb.placement.trans, &ff),
                JointKind::Prismatic { .. } => nn.add_assign(&kin.local_trans[body].cross(&ff)),
            }
            fb = Force { n: nn, f: ff };
            body = jb.parent;
            if body > 0 {
                let pj = &model.joints[body - 1];
                let e = match pj.kind {
                    JointKind::Revolute { axis, .. } => dot_const(&axis, &fb.n),
                    JointKind::Prismatic { axis } => dot_const(&axis, &fb.f),
                };
                m[col][pj.idx_v] = e.clone();
                m[pj.idx_v][col] = e;
            } else {
                for (row, s) in &base {
                    let e = dot(s, &fb);
                    m[col][*row] = e.clone();
                    m[*row][col] = e;
                }
            }
        }
    }
    for (ck, sk) in &base {
        let fk = ic[0].apply(sk);
        for (rl, sl) in &base {
            m[*rl][*ck] = dot(sl, &fk);
        }
    }
    m
}

/// The twist of the moving body per unit rate of a 1-dof joint, in the body frame.
fn joint_subspace<S: Scalar>(kind: &JointKind) -> Motion<S> {
    match kind {
        JointKind::Revolute { axis, .. } => Motion {
            w: Vec3::from_f64(axis),
            v: Vec3::zeros(),
        },
        JointKind::Prismatic { axis } => Motion {
            w: Vec3::zeros(),
            v: Vec3::from_f64(axis),
        },
    }
}

/// The base body's twist per unit rate of each base coordinate (its own frame).
fn base_subspace<S: Scalar>(
    model: &Model,
    kin: &Kinematics<S>,
    q: &[S],
) -> Vec<(usize, Motion<S>)> {
    match model.base {
        BaseKind::Fixed => vec![],
        BaseKind::FreeFlyer => {
            let r0 = &kin.rot[0];
            let e = euler_rate_matrix(&q[3..6]);
            let mut s = Vec::with_capacity(6);
            for k in 0..3 {
                // R^T e_k is row k of R.
                let lin = Vec3(r0.0[k].clone());
                s.push((
                    k,
                    Motion {
                        w: Vec3::zeros(),
                        v: lin,
                    },
                ));
            }
            for k in 0..3 {
                s.push((
                    3 + k,
                    Motion {
                        w: r0.tr_mul_vec(&e.column(k)),
                        v: Vec3::zeros(),
                    },
                ));
            }
            s
        }
    }
}

fn dot<S: Scalar>(m: &Motion<S>, f: &Force<S>) -> S {
    m.w.dot(&f.n) + m.v.dot(&f.f)
}
