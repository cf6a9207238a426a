//! 3-vectors over a scalar.

use crate::Scalar;
use nalgebra::{Matrix3, Vector3};

/// A 3-vector over `S`.
#[derive(Clone, Debug, PartialEq)]
pub struct Vec3<S>(pub [S; 3]);

impl<S: Scalar> Vec3<S> {
    /// The zero vector.
    pub fn zeros() -> Self {
        Vec3([S::zero(), S::zero(), S::zero()])
    }
    /// Build from three components.
    pub fn new(x: S, y: S, z: S) -> Self {
        Vec3([x, y, z])
    }
    /// Lift an f64 vector to constants.
    pub fn from_f64(v: &Vector3<f64>) -> Self {
        Vec3([S::from_f64(v.x), S::from_f64(v.y), S::from_f64(v.z)])
    }
    /// Plain values of the components.
    pub fn re(&self) -> Vector3<f64> {
        Vector3::new(self.0[0].re(), self.0[1].re(), self.0[2].re())
    }
    /// `self + o`.
    pub fn add(&self, o: &Self) -> Self {
        Vec3(std::array::from_fn(|i| self.0[i].clone() + &o.0[i]))
    }
    /// `self - o`.
    pub fn sub(&self, o: &Self) -> Self {
        Vec3(std::array::from_fn(|i| self.0[i].clone() - &o.0[i]))
    }
    /// `self += o`.
    pub fn add_assign(&mut self, o: &Self) {
        for i in 0..3 {
            self.0[i].add_assign_ref(&o.0[i]);
        }
    }
    /// `-self`.
    pub fn neg(&self) -> Self {
        Vec3(std::array::from_fn(|i| -self.0[i].clone()))
    }
    /// `k * self` for a scalar `k`.
    pub fn scale(&self, k: &S) -> Self {
        Vec3(std::array::from_fn(|i| self.0[i].mul_ref(k)))
    }
    /// `k * self` for a constant `k`.
    pub fn scale_f64(&self, k: f64) -> Self {
        Vec3(std::array::from_fn(|i| self.0[i].clone() * k))
    }
    /// Dot product.
    pub fn dot(&self, o: &Self) -> S {
        let mut d = self.0[0].mul_ref(&o.0[0]);
        d.add_mul_assign(&self.0[1], &o.0[1]);
        d.add_mul_assign(&self.0[2], &o.0[2]);
        d
    }
    /// Dot product with a constant vector.
    pub fn dot_f64(&self, o: &Vector3<f64>) -> S {
        let mut d = self.0[0].clone() * o.x;
        d.add_scaled_assign(&self.0[1], o.y);
        d.add_scaled_assign(&self.0[2], o.z);
        d
    }
    /// Cross product `self x o`.
    pub fn cross(&self, o: &Self) -> Self {
        let [a0, a1, a2] = &self.0;
        let [b0, b1, b2] = &o.0;
        let mut x = a1.mul_ref(b2);
        x.sub_mul_assign(a2, b1);
        let mut y = a2.mul_ref(b0);
        y.sub_mul_assign(a0, b2);
        let mut z = a0.mul_ref(b1);
        z.sub_mul_assign(a1, b0);
        Vec3([x, y, z])
    }
    /// Cross product with a constant on the right, `self x c`.
    pub fn cross_f64(&self, c: &Vector3<f64>) -> Self {
        let [a0, a1, a2] = &self.0;
        Vec3([
            a1.clone() * c.z - a2.clone() * c.y,
            a2.clone() * c.x - a0.clone() * c.z,
            a0.clone() * c.y - a1.clone() * c.x,
        ])
    }
    /// `m * self` for a constant matrix.
    pub fn rotated_by_f64(&self, m: &Matrix3<f64>) -> Self {
        Vec3(std::array::from_fn(|i| {
            let mut s = self.0[0].clone() * m[(i, 0)];
            s.add_scaled_assign(&self.0[1], m[(i, 1)]);
            s.add_scaled_assign(&self.0[2], m[(i, 2)]);
            s
        }))
    }
    /// `self + c` for a constant vector.
    pub fn add_f64(&self, c: &Vector3<f64>) -> Self {
        Vec3(std::array::from_fn(|i| self.0[i].clone() + c[i]))
    }
}
