//! Structure of a joint's local transform `L = P Ra(q)`, exploited for speed.
//!
//! `P` (the joint placement's rotation) is an f64 constant, so products with it are scalings
//! (and mere copies when it is the identity); a revolute joint about a coordinate axis `+-e_k`
//! rotates only two coordinates, so applying `Ra` costs 4 products instead of 9. The general
//! case (skew axis) falls back to the full matrix computed by forward kinematics.

use crate::spatial::{Mat3, Vec3};
use crate::{JointKind, Scalar};
use nalgebra::{Matrix3, Vector3};

/// `(i, j)` with `(i, j, k)` a cyclic permutation: a rotation about `e_k` maps
/// `e_i -> c e_i + s e_j` and `e_j -> -s e_i + c e_j`.
#[inline]
pub(super) fn plane_of(k: usize) -> (usize, usize) {
    ((k + 1) % 3, (k + 2) % 3)
}

/// `Some((k, sign))` when `axis == sign * e_k` exactly.
#[inline]
pub(super) fn aligned_axis(axis: &Vector3<f64>) -> Option<(usize, f64)> {
    let mut found = None;
    for i in 0..3 {
        if axis[i] != 0.0 {
            if found.is_some() || axis[i].abs() != 1.0 {
                return None;
            }
            found = Some((i, axis[i]));
        }
    }
    found
}

/// Whether `p` is exactly the identity.
#[inline]
pub(super) fn is_identity(p: &Matrix3<f64>) -> bool {
    *p == Matrix3::identity()
}

/// True for plain `f64`, where a multiplication is cheaper than a mispredicted branch on a
/// zero constant (folded at compile time; every other scalar skips zero terms).
#[inline(always)]
pub(super) fn dense<S: 'static>() -> bool {
    std::any::TypeId::of::<S>() == std::any::TypeId::of::<f64>()
}

/// `sum_m coef[m] * v[m]`, skipping zero coefficients and copying for a single unit one.
#[inline]
pub(super) fn lin3<S: Scalar>(coef: [f64; 3], v: &[S; 3]) -> S {
    if dense::<S>() {
        let mut acc = v[0].clone() * coef[0];
        acc.add_scaled_assign(&v[1], coef[1]);
        acc.add_scaled_assign(&v[2], coef[2]);
        return acc;
    }
    let mut acc: Option<S> = None;
    for (m, &c) in coef.iter().enumerate() {
        if c == 0.0 {
            continue;
        }
        match &mut acc {
            None => {
                acc = Some(if c == 1.0 {
                    v[m].clone()
                } else {
                    v[m].clone() * c
                })
            }
            Some(a) => a.add_scaled_assign(&v[m], c),
        }
    }
    acc.unwrap_or_else(S::zero)
}

/// `p * v` for a constant matrix (zero entries skipped).
#[inline]
pub(super) fn const_mul<S: Scalar>(p: &Matrix3<f64>, v: &Vec3<S>) -> Vec3<S> {
    Vec3(std::array::from_fn(|i| {
        lin3([p[(i, 0)], p[(i, 1)], p[(i, 2)]], &v.0)
    }))
}

/// `p^T * v` for a constant matrix (zero entries skipped).
#[inline]
pub(super) fn const_tr_mul<S: Scalar>(p: &Matrix3<f64>, v: &Vec3<S>) -> Vec3<S> {
    Vec3(std::array::from_fn(|i| {
        lin3([p[(0, i)], p[(1, i)], p[(2, i)]], &v.0)
    }))
}

/// `Ra v` for the rotation about `e_k` with cosine `c` and sine `s`.
#[inline]
pub(super) fn axis_mul<S: Scalar>(k: usize, c: &S, s: &S, mut v: Vec3<S>) -> Vec3<S> {
    let (i, j) = plane_of(k);
    let mut vi = v.0[i].mul_ref(c);
    vi.sub_mul_assign(s, &v.0[j]);
    let mut vj = v.0[i].mul_ref(s);
    vj.add_mul_assign(c, &v.0[j]);
    v.0[i] = vi;
    v.0[j] = vj;
    v
}

/// `Ra^T v` for the rotation about `e_k` with cosine `c` and sine `s`.
#[inline]
pub(super) fn axis_tr_mul<S: Scalar>(k: usize, c: &S, s: &S, mut v: Vec3<S>) -> Vec3<S> {
    let (i, j) = plane_of(k);
    let mut vi = v.0[i].mul_ref(c);
    vi.add_mul_assign(s, &v.0[j]);
    let mut vj = v.0[j].mul_ref(c);
    vj.sub_mul_assign(s, &v.0[i]);
    v.0[i] = vi;
    v.0[j] = vj;
    v
}

/// `m * Ra` for the rotation about `e_k` with cosine `c` and sine `s` (columns `i`, `j` mix).
#[inline]
pub(super) fn mat_mul_axis<S: Scalar>(m: &Mat3<S>, k: usize, c: &S, s: &S) -> Mat3<S> {
    let (i, j) = plane_of(k);
    Mat3(std::array::from_fn(|r| {
        let row = &m.0[r];
        let mut a = row[i].mul_ref(c);
        a.add_mul_assign(&row[j], s);
        let mut b = row[j].mul_ref(c);
        b.sub_mul_assign(&row[i], s);
        let mut out: [S; 3] = std::array::from_fn(|_| S::zero());
        out[i] = a;
        out[j] = b;
        out[k] = row[k].clone();
        out
    }))
}

/// `m * p` for a constant `p` (zero entries skipped, copies for an identity `p`).
#[inline]
pub(super) fn mat_mul_const<S: Scalar>(m: &Mat3<S>, p: &Matrix3<f64>) -> Mat3<S> {
    if is_identity(p) {
        return m.clone();
    }
    Mat3(std::array::from_fn(|r| {
        std::array::from_fn(|j| lin3([p[(0, j)], p[(1, j)], p[(2, j)]], &m.0[r]))
    }))
}

/// The rotation part of a joint's local transform, in a form that is cheap to apply.
pub(super) enum LocalRot<'a, S: Clone> {
    /// Constant (prismatic joint): `P`.
    Const(&'a Matrix3<f64>),
    /// `P Ra` with `Ra` about `e_k` (cosine `c`, sine `s`); `P = None` is the identity.
    Axis {
        p: Option<&'a Matrix3<f64>>,
        k: usize,
        c: std::borrow::Cow<'a, S>,
        s: std::borrow::Cow<'a, S>,
    },
    /// Anything else: the full matrix.
    Full(&'a Mat3<S>),
}

impl<'a, S: Scalar> LocalRot<'a, S> {
    /// Recover the structure of `local = P Ra(q)` for joint `kind` with placement `p`.
    pub(super) fn new(kind: &JointKind, p: &'a Matrix3<f64>, local: &'a Mat3<S>) -> Self {
        use std::borrow::Cow;
        if dense::<S>() {
            // f64: the full 3x3 product vectorises and has no data-dependent branch.
            return LocalRot::Full(local);
        }
        match kind {
            JointKind::Prismatic { .. } => LocalRot::Const(p),
            JointKind::Revolute { axis, .. } => match aligned_axis(axis) {
                None => LocalRot::Full(local),
                Some((k, _)) => {
                    let (i, j) = plane_of(k);
                    if is_identity(p) {
                        LocalRot::Axis {
                            p: None,
                            k,
                            c: Cow::Borrowed(&local.0[i][i]),
                            s: Cow::Borrowed(&local.0[j][i]),
                        }
                    } else {
                        // Ra = P^T L: c = (P^T L)_{ii}, s = (P^T L)_{ji}.
                        let col = [
                            local.0[0][i].clone(),
                            local.0[1][i].clone(),
                            local.0[2][i].clone(),
                        ];
                        LocalRot::Axis {
                            p: Some(p),
                            k,
                            c: Cow::Owned(lin3([p[(0, i)], p[(1, i)], p[(2, i)]], &col)),
                            s: Cow::Owned(lin3([p[(0, j)], p[(1, j)], p[(2, j)]], &col)),
                        }
                    }
                }
            },
        }
    }

    /// `L v`.
    #[inline]
    pub(super) fn mul_vec(&self, v: Vec3<S>) -> Vec3<S> {
        match self {
            LocalRot::Const(p) => const_mul(p, &v),
            LocalRot::Axis { p, k, c, s } => {
                let r = axis_mul(*k, c.as_ref(), s.as_ref(), v);
                match p {
                    None => r,
                    Some(p) => const_mul(p, &r),
                }
            }
            LocalRot::Full(m) => m.mul_vec(&v),
        }
    }

    /// `L^T v`.
    #[inline]
    pub(super) fn tr_mul_vec(&self, v: Vec3<S>) -> Vec3<S> {
        match self {
            LocalRot::Const(p) => const_tr_mul(p, &v),
            LocalRot::Axis { p, k, c, s } => {
                let v = match p {
                    None => v,
                    Some(p) => const_tr_mul(p, &v),
                };
                axis_tr_mul(*k, c.as_ref(), s.as_ref(), v)
            }
            LocalRot::Full(m) => m.tr_mul_vec(&v),
        }
    }
}

/// `v += a * x` for a constant vector `a` (zero components skipped).
#[inline]
pub(super) fn add_axis_scaled<S: Scalar>(v: &mut Vec3<S>, a: &Vector3<f64>, x: &S) {
    for i in 0..3 {
        if dense::<S>() || a[i] != 0.0 {
            v.0[i].add_scaled_assign(x, a[i]);
        }
    }
}

/// `a . v` for a constant vector `a` (zero components skipped).
#[inline]
pub(super) fn dot_const<S: Scalar>(a: &Vector3<f64>, v: &Vec3<S>) -> S {
    lin3([a[0], a[1], a[2]], &v.0)
}

/// `target += (w x a) * x` for a constant vector `a` (zero terms skipped).
#[inline]
pub(super) fn add_cross_const_scaled<S: Scalar>(
    target: &mut Vec3<S>,
    w: &Vec3<S>,
    a: &Vector3<f64>,
    x: &S,
) {
    // (w x a)_r = w_{r+1} a_{r+2} - w_{r+2} a_{r+1}.
    for r in 0..3 {
        let (r1, r2) = plane_of(r);
        if dense::<S>() || a[r2] != 0.0 {
            target.0[r].add_scaled_assign(&w.0[r1].mul_ref(x), a[r2]);
        }
        if dense::<S>() || a[r1] != 0.0 {
            target.0[r].add_scaled_assign(&w.0[r2].mul_ref(x), -a[r1]);
        }
    }
}

/// `target += c x v` for a constant vector `c` (zero terms skipped).
#[inline]
pub(super) fn add_const_cross<S: Scalar>(target: &mut Vec3<S>, c: &Vector3<f64>, v: &Vec3<S>) {
    // (c x v)_r = c_{r+1} v_{r+2} - c_{r+2} v_{r+1}.
    for r in 0..3 {
        let (r1, r2) = plane_of(r);
        if dense::<S>() || c[r1] != 0.0 {
            target.0[r].add_scaled_assign(&v.0[r2], c[r1]);
        }
        if dense::<S>() || c[r2] != 0.0 {
            target.0[r].add_scaled_assign(&v.0[r1], -c[r2]);
        }
    }
}

/// A body's constant spatial inertia about its frame origin, as f64.
pub(super) struct ConstInertia {
    m: f64,
    h: Vector3<f64>,
    io: Matrix3<f64>,
}

impl ConstInertia {
    pub(super) fn new(b: &crate::Inertia) -> Self {
        let c = b.com;
        ConstInertia {
            m: b.mass,
            h: c * b.mass,
            io: b.rot + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * b.mass,
        }
    }

    /// `I [w; v] = [io w + h x v; m v - h x w]`, by scalings only.
    #[inline]
    pub(super) fn apply<S: Scalar>(&self, w: &Vec3<S>, v: &Vec3<S>) -> (Vec3<S>, Vec3<S>) {
        let mut n = const_mul(&self.io, w);
        add_const_cross(&mut n, &self.h, v);
        let mut f = v.scale_f64(self.m);
        add_const_cross(&mut f, &(-self.h), w);
        (n, f)
    }
}
