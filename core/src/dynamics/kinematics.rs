//! Forward kinematics: the pose of every body, frame and body point.

use super::base::{rpy_of, rpy_rotation};
use super::joint_frame::{
    aligned_axis, dense, is_identity, lin3, mat_mul_axis, mat_mul_const, plane_of,
};
use crate::spatial::{Mat3, Vec3};
use crate::{BaseKind, JointKind, Model, Placement, Scalar};
use nalgebra::Vector3;

/// Poses of every body for one configuration (Pinocchio's `Data` for kinematics).
#[derive(Clone, Debug)]
pub struct Kinematics<S> {
    /// Rotation of body `b` in its parent body (body 0: in the world).
    pub local_rot: Vec<Mat3<S>>,
    /// Origin of body `b` in its parent body (body 0: in the world).
    pub local_trans: Vec<Vec3<S>>,
    /// Rotation world_R_body.
    pub rot: Vec<Mat3<S>>,
    /// Body origin in the world.
    pub trans: Vec<Vec3<S>>,
}

/// World pose of every body at configuration `q` (length `model.nv()`).
pub fn forward_kinematics<S: Scalar>(model: &Model, q: &[S]) -> Kinematics<S> {
    assert_eq!(q.len(), model.nv(), "q has the wrong length");
    let nb = model.nbodies();
    let mut k = Kinematics {
        local_rot: Vec::with_capacity(nb),
        local_trans: Vec::with_capacity(nb),
        rot: Vec::with_capacity(nb),
        trans: Vec::with_capacity(nb),
    };
    let (r0, p0) = match model.base {
        BaseKind::Fixed => (Mat3::identity(), Vec3::zeros()),
        BaseKind::FreeFlyer => (
            rpy_rotation(&q[3..6]),
            Vec3([q[0].clone(), q[1].clone(), q[2].clone()]),
        ),
    };
    k.local_rot.push(r0.clone());
    k.local_trans.push(p0.clone());
    k.rot.push(r0);
    k.trans.push(p0);
    for j in &model.joints {
        let qj = &q[j.idx_v];
        let p = &j.placement.rot;
        let pr = &k.rot[j.parent];
        let t = &j.placement.trans;
        let (rl, pl, rot) = match j.kind {
            JointKind::Revolute { axis, .. } => match aligned_axis(&axis).filter(|_| !dense::<S>())
            {
                Some((ax, sign)) => {
                    // Ra about +-e_ax with exact zeros and one, then L = P Ra and
                    // world_R = (parent_R P) Ra with 4 products per row.
                    let (sn, c) = qj.sin_cos();
                    let sn = if sign < 0.0 { -sn } else { sn };
                    let (i, jj) = plane_of(ax);
                    let mut ra = Mat3::identity();
                    ra.0[i][i] = c.clone();
                    ra.0[jj][jj] = c.clone();
                    ra.0[i][jj] = -sn.clone();
                    ra.0[jj][i] = sn.clone();
                    let (rl, rot) = if is_identity(p) {
                        let rot = mat_mul_axis(pr, ax, &c, &sn);
                        (ra, rot)
                    } else {
                        let rot = mat_mul_axis(&mat_mul_const(pr, p), ax, &c, &sn);
                        (ra.premul_f64(p), rot)
                    };
                    (rl, Vec3::from_f64(t), rot)
                }
                None => {
                    let rl = axis_rotation(&axis, qj).premul_f64(p);
                    let rot = pr.mul_mat(&rl);
                    (rl, Vec3::from_f64(t), rot)
                }
            },
            JointKind::Prismatic { axis } => {
                let ra = p * axis;
                let pl = Vec3(std::array::from_fn(|i| qj.clone() * ra[i] + t[i]));
                (Mat3::from_f64(p), pl, mat_mul_const(pr, p))
            }
        };
        let mut trans = match j.kind {
            JointKind::Revolute { .. } => {
                Vec3(std::array::from_fn(|r| lin3([t[0], t[1], t[2]], &pr.0[r])))
            }
            JointKind::Prismatic { .. } => pr.mul_vec(&pl),
        };
        trans.add_assign(&k.trans[j.parent]);
        k.local_rot.push(rl);
        k.local_trans.push(pl);
        k.rot.push(rot);
        k.trans.push(trans);
    }
    k
}

/// Rotation by angle `q` about the constant unit `axis` (Rodrigues).
fn axis_rotation<S: Scalar>(axis: &Vector3<f64>, q: &S) -> Mat3<S> {
    let (s, c) = q.sin_cos();
    let omc = -(c.clone() - 1.0);
    let k = [
        [0.0, -axis.z, axis.y],
        [axis.z, 0.0, -axis.x],
        [-axis.y, axis.x, 0.0],
    ];
    Mat3(std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let aa = axis[i] * axis[j];
            let mut e = if i == j { c.clone() } else { S::zero() };
            if k[i][j] != 0.0 {
                e.add_scaled_assign(&s, k[i][j]);
            }
            if aa != 0.0 {
                e.add_scaled_assign(&omc, aa);
            }
            e
        })
    }))
}

impl<S: Scalar> Kinematics<S> {
    /// World position of a point given in body `b`'s frame.
    pub fn point(&self, b: usize, local: &Vector3<f64>) -> Vec3<S> {
        self.rot[b]
            .mul_vec(&Vec3::from_f64(local))
            .add(&self.trans[b])
    }
    /// World pose (rotation, origin) of frame `frame_id` of `model`.
    pub fn frame_pose(&self, model: &Model, frame_id: usize) -> (Mat3<S>, Vec3<S>) {
        let f = &model.frames[frame_id];
        let rot = self.rot[f.body].postmul_f64(&f.placement.rot);
        (rot, self.point(f.body, &f.placement.trans))
    }
    /// Pose of frame `frame_id` in the fixed frame `reference` (given in the world): x, y, z
    /// and ZYX Euler angles (a contact's robot frame in its surface frame).
    pub fn frame_pose_in(&self, model: &Model, frame_id: usize, reference: &Placement) -> [S; 6] {
        let rst = reference.rot.transpose();
        let (rot, pos) = self.frame_pose(model, frame_id);
        let p_rel = pos
            .sub(&Vec3::from_f64(&reference.trans))
            .rotated_by_f64(&rst);
        let [roll, pitch, yaw] = rpy_of(&rot.premul_f64(&rst));
        let [x, y, z] = p_rel.0;
        [x, y, z, roll, pitch, yaw]
    }
}
