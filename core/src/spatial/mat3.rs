//! 3x3 matrices (rotations) over a scalar.

use super::Vec3;
use crate::Scalar;
use nalgebra::Matrix3;

/// A row-major 3x3 matrix over `S`.
#[derive(Clone, Debug, PartialEq)]
pub struct Mat3<S>(pub [[S; 3]; 3]);

impl<S: Scalar> Mat3<S> {
    /// The identity.
    pub fn identity() -> Self {
        Mat3(std::array::from_fn(|i| {
            std::array::from_fn(|j| S::from_f64(if i == j { 1.0 } else { 0.0 }))
        }))
    }
    /// Lift an f64 matrix to constants.
    pub fn from_f64(m: &Matrix3<f64>) -> Self {
        Mat3(std::array::from_fn(|i| {
            std::array::from_fn(|j| S::from_f64(m[(i, j)]))
        }))
    }
    /// Plain values.
    pub fn re(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.0[i][j].re())
    }
    /// `self * v`.
    pub fn mul_vec(&self, v: &Vec3<S>) -> Vec3<S> {
        Vec3(std::array::from_fn(|i| {
            let r = &self.0[i];
            let mut s = r[0].mul_ref(&v.0[0]);
            s.add_mul_assign(&r[1], &v.0[1]);
            s.add_mul_assign(&r[2], &v.0[2]);
            s
        }))
    }
    /// `self^T * v`.
    pub fn tr_mul_vec(&self, v: &Vec3<S>) -> Vec3<S> {
        let m = &self.0;
        Vec3(std::array::from_fn(|i| {
            let mut s = m[0][i].mul_ref(&v.0[0]);
            s.add_mul_assign(&m[1][i], &v.0[1]);
            s.add_mul_assign(&m[2][i], &v.0[2]);
            s
        }))
    }
    /// `self * o`.
    pub fn mul_mat(&self, o: &Self) -> Self {
        Mat3(std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let mut s = self.0[i][0].mul_ref(&o.0[0][j]);
                s.add_mul_assign(&self.0[i][1], &o.0[1][j]);
                s.add_mul_assign(&self.0[i][2], &o.0[2][j]);
                s
            })
        }))
    }
    /// `c * self` for a constant matrix `c`.
    pub fn premul_f64(&self, c: &Matrix3<f64>) -> Self {
        Mat3(std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let mut s = self.0[0][j].clone() * c[(i, 0)];
                s.add_scaled_assign(&self.0[1][j], c[(i, 1)]);
                s.add_scaled_assign(&self.0[2][j], c[(i, 2)]);
                s
            })
        }))
    }
    /// `self * c` for a constant matrix `c`.
    pub fn postmul_f64(&self, c: &Matrix3<f64>) -> Self {
        Mat3(std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let mut s = self.0[i][0].clone() * c[(0, j)];
                s.add_scaled_assign(&self.0[i][1], c[(1, j)]);
                s.add_scaled_assign(&self.0[i][2], c[(2, j)]);
                s
            })
        }))
    }
    /// Column `j`.
    pub fn column(&self, j: usize) -> Vec3<S> {
        Vec3(std::array::from_fn(|i| self.0[i][j].clone()))
    }
}
