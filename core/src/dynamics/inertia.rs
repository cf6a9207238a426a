//! Spatial inertia about a frame origin, for composite-body sums.

use crate::spatial::{Force, Mat3, Motion, Vec3};
use crate::{Inertia, Scalar};

/// Mass `m`, first moment `h = m c` and rotational inertia `io` about the frame origin.
#[derive(Clone, Debug)]
pub struct SpatialInertia<S> {
    /// Mass.
    pub m: f64,
    /// First moment of mass (mass times centre of mass).
    pub h: Vec3<S>,
    /// Rotational inertia about the frame origin.
    pub io: Mat3<S>,
}

impl<S: Scalar> SpatialInertia<S> {
    /// From a body's mass properties (constants).
    pub fn from_body(b: &Inertia) -> Self {
        let c = b.com;
        let io = b.rot + (nalgebra::Matrix3::identity() * c.dot(&c) - c * c.transpose()) * b.mass;
        SpatialInertia {
            m: b.mass,
            h: Vec3::from_f64(&(c * b.mass)),
            io: Mat3::from_f64(&io),
        }
    }

    /// `I * [w; v]`: momentum about the origin `io w + h x v` and linear momentum `m v - h x w`.
    pub fn apply(&self, mv: &Motion<S>) -> Force<S> {
        Force {
            n: self.io.mul_vec(&mv.w).add(&self.h.cross(&mv.v)),
            f: mv.v.scale_f64(self.m).sub(&self.h.cross(&mv.w)),
        }
    }

    /// Add this inertia, given in a child frame placed at (`rot`, `trans`) in the parent, to
    /// `parent` (expressed in the parent frame).
    pub fn add_to_parent(&self, rot: &Mat3<S>, trans: &Vec3<S>, parent: &mut SpatialInertia<S>) {
        // io' = R io R^T + (2 hr.p + m |p|^2) 1 - (hr p^T + p hr^T + m p p^T), hr = R h.
        let hr = rot.mul_vec(&self.h);
        let rio = rot.mul_mat(&self.io);
        let mut d = hr.dot(trans) * 2.0;
        d.add_scaled_assign(&trans.dot(trans), self.m);
        for i in 0..3 {
            for j in 0..3 {
                let mut e = rio.0[i][0].mul_ref(&rot.0[j][0]);
                e.add_mul_assign(&rio.0[i][1], &rot.0[j][1]);
                e.add_mul_assign(&rio.0[i][2], &rot.0[j][2]);
                if i == j {
                    e += d.clone();
                }
                e.sub_mul_assign(&hr.0[i], &trans.0[j]);
                e.sub_mul_assign(&trans.0[i], &hr.0[j]);
                e -= trans.0[i].mul_ref(&trans.0[j]) * self.m;
                parent.io.0[i][j] += e;
            }
        }
        parent.h.add_assign(&hr.add(&trans.scale_f64(self.m)));
        parent.m += self.m;
    }
}
