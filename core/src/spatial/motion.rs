//! Spatial motion (twist) and force (wrench) vectors, expressed in a frame at its origin.

use super::Vec3;
use crate::Scalar;

/// A twist: angular velocity `w` and linear velocity `v` of the frame origin.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion<S> {
    /// Angular part.
    pub w: Vec3<S>,
    /// Linear part (at the frame origin).
    pub v: Vec3<S>,
}

/// A wrench: moment `n` about the frame origin and force `f`.
#[derive(Clone, Debug, PartialEq)]
pub struct Force<S> {
    /// Moment about the frame origin.
    pub n: Vec3<S>,
    /// Force.
    pub f: Vec3<S>,
}

impl<S: Scalar> Motion<S> {
    /// The zero twist.
    pub fn zeros() -> Self {
        Motion {
            w: Vec3::zeros(),
            v: Vec3::zeros(),
        }
    }
    /// Motion cross product `self x m`.
    pub fn cross_motion(&self, m: &Motion<S>) -> Motion<S> {
        Motion {
            w: self.w.cross(&m.w),
            v: self.w.cross(&m.v).add(&self.v.cross(&m.w)),
        }
    }
    /// Force cross product `self x* f`.
    pub fn cross_force(&self, f: &Force<S>) -> Force<S> {
        Force {
            n: self.w.cross(&f.n).add(&self.v.cross(&f.f)),
            f: self.w.cross(&f.f),
        }
    }
}

impl<S: Scalar> Force<S> {
    /// The zero wrench.
    pub fn zeros() -> Self {
        Force {
            n: Vec3::zeros(),
            f: Vec3::zeros(),
        }
    }
    /// `self += o`.
    pub fn add_assign(&mut self, o: &Force<S>) {
        self.n.add_assign(&o.n);
        self.f.add_assign(&o.f);
    }
}
