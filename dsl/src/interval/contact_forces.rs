//! Contact point forces from the base wrench D2 (paper Eq. 8-10).
//!
//! With `G_i = [hat(p_i) A_i; A_i]` (the wrench at the world origin of a force given in the
//! contact frame `A_i` at world point `p_i`) and `W_i = diag(beta alpha, beta alpha, beta)`,
//! the weighted least-norm forces that supply D2 are `F_i = W_i^-1 G_i^T Omega^-1 D2` with
//! `Omega = sum_i G_i W_i^-1 G_i^T`. Everything is generic, so it runs on jets of duals.

use mcmotion_core::spatial::{Force, Vec3};
use mcmotion_core::Scalar;
use nalgebra::Vector3;

/// One contact point as the distribution sees it.
#[derive(Clone, Debug)]
pub struct ContactPoint<S> {
    /// World position of the point.
    pub p: Vec3<S>,
    /// Contact frame axes in the world (columns x, y, z = normal), constants.
    pub axes: [Vector3<f64>; 3],
    /// `1 / (beta alpha)`: inverse tangential weight.
    pub inv_wt: S,
    /// `1 / beta`: inverse normal weight.
    pub inv_wn: S,
}

/// Forces (contact-frame components) of every point such that `sum G_i F_i = d2`, or `None`
/// if Omega is not positive definite (a degenerate stance at this configuration).
pub fn distribute<S: Scalar>(d2: &Force<S>, points: &[ContactPoint<S>]) -> Option<Vec<Vec3<S>>> {
    // Omega in blocks [[Ann, Anf], [Anf^T, Aff]] (moment rows first, as D2).
    let mut omega: [[S; 6]; 6] = std::array::from_fn(|_| std::array::from_fn(|_| S::zero()));
    for c in points {
        let u = weight_matrix(c);
        // Rows of hat(p) u, then hat(p) u hat(p)^T = -(hat(p) u) hat(p).
        let pu: [Vec3<S>; 3] = std::array::from_fn(|i| cross_row(&c.p, &u, i));
        for i in 0..3 {
            for j in 0..3 {
                omega[3 + i][3 + j] += u[i].0[j].clone();
                omega[i][3 + j] += pu[i].0[j].clone();
                omega[3 + j][i] += pu[i].0[j].clone();
            }
            // (hat(p) u hat(p)^T)_{ij} = sum_k (hat(p) u)_{ik} hat(p)_{jk}.
            let row = &pu[i];
            for (j, o) in omega[i].iter_mut().take(3).enumerate() {
                *o += hat_row_dot(&c.p, j, row);
            }
        }
    }
    let rhs = [
        d2.n.0[0].clone(),
        d2.n.0[1].clone(),
        d2.n.0[2].clone(),
        d2.f.0[0].clone(),
        d2.f.0[1].clone(),
        d2.f.0[2].clone(),
    ];
    let y = cholesky_solve(omega, rhs)?;
    let yn = Vec3([y[0].clone(), y[1].clone(), y[2].clone()]);
    let yf = Vec3([y[3].clone(), y[4].clone(), y[5].clone()]);
    Some(
        points
            .iter()
            .map(|c| {
                // G^T y = A^T (y_f + y_n x p).
                let g = yf.add(&yn.cross(&c.p));
                Vec3([
                    g.dot_f64(&c.axes[0]).mul_ref(&c.inv_wt),
                    g.dot_f64(&c.axes[1]).mul_ref(&c.inv_wt),
                    g.dot_f64(&c.axes[2]).mul_ref(&c.inv_wn),
                ])
            })
            .collect(),
    )
}

/// The wrench at the world origin of each force (`sum` of these is `sum G_i F_i`).
pub fn total_wrench<S: Scalar>(points: &[ContactPoint<S>], forces: &[Vec3<S>]) -> Force<S> {
    let mut w = Force::zeros();
    for (c, f) in points.iter().zip(forces) {
        let fw = world_force(c, f);
        w.add_assign(&Force {
            n: c.p.cross(&fw),
            f: fw,
        });
    }
    w
}

/// Contact-frame force components to world coordinates.
pub fn world_force<S: Scalar>(c: &ContactPoint<S>, f: &Vec3<S>) -> Vec3<S> {
    let mut out = Vec3::<S>::zeros();
    for k in 0..3 {
        for i in 0..3 {
            out.0[i].add_scaled_assign(&f.0[k], c.axes[k][i]);
        }
    }
    out
}

/// `u = A W^-1 A^T = inv_wt (I - n n^T) + inv_wn n n^T` (isotropic in the tangent plane).
fn weight_matrix<S: Scalar>(c: &ContactPoint<S>) -> [Vec3<S>; 3] {
    let n = c.axes[2];
    let diff = c.inv_wn.clone() - &c.inv_wt;
    std::array::from_fn(|i| {
        Vec3(std::array::from_fn(|j| {
            let mut e = diff.clone() * (n[i] * n[j]);
            if i == j {
                e += c.inv_wt.clone();
            }
            e
        }))
    })
}

/// Row `i` of `hat(p) u`: `sum_k hat(p)_{ik} u_k`.
fn cross_row<S: Scalar>(p: &Vec3<S>, u: &[Vec3<S>; 3], i: usize) -> Vec3<S> {
    // hat(p) rows: (0, -pz, py), (pz, 0, -px), (-py, px, 0).
    let [px, py, pz] = &p.0;
    let comb = |c1: &S, r1: usize, c2: &S, r2: usize| -> Vec3<S> {
        Vec3(std::array::from_fn(|j| {
            let mut e = c1.mul_ref(&u[r1].0[j]);
            e.add_mul_assign(c2, &u[r2].0[j]);
            e
        }))
    };
    match i {
        0 => comb(&(-pz.clone()), 1, py, 2),
        1 => comb(pz, 0, &(-px.clone()), 2),
        _ => comb(&(-py.clone()), 0, px, 1),
    }
}

/// Entry `j` of `row * hat(p)^T`, i.e. `sum_k row_k hat(p)_{jk}`.
fn hat_row_dot<S: Scalar>(p: &Vec3<S>, j: usize, row: &Vec3<S>) -> S {
    let [px, py, pz] = &p.0;
    let [r0, r1, r2] = &row.0;
    match j {
        0 => {
            let mut e = -(pz.mul_ref(r1));
            e.add_mul_assign(py, r2);
            e
        }
        1 => {
            let mut e = pz.mul_ref(r0);
            e.sub_mul_assign(px, r2);
            e
        }
        _ => {
            let mut e = -(py.mul_ref(r0));
            e.add_mul_assign(px, r1);
            e
        }
    }
}

/// Solves `a x = b` for a symmetric positive definite 6x6 `a` (Cholesky, in S arithmetic).
fn cholesky_solve<S: Scalar>(mut a: [[S; 6]; 6], mut b: [S; 6]) -> Option<[S; 6]> {
    let scale = (0..6).map(|i| a[i][i].re().abs()).fold(0.0, f64::max);
    for k in 0..6 {
        for p in 0..k {
            let lkp = a[k][p].clone();
            a[k][k].sub_mul_assign(&lkp, &lkp);
        }
        if !(a[k][k].re() > 1e-14 * scale) {
            return None;
        }
        let d = a[k][k].sqrt();
        a[k][k] = d.clone();
        for i in k + 1..6 {
            for p in 0..k {
                let (aip, akp) = (a[i][p].clone(), a[k][p].clone());
                a[i][k].sub_mul_assign(&aip, &akp);
            }
            a[i][k] = a[i][k].clone() / &d;
        }
    }
    for i in 0..6 {
        for p in 0..i {
            let (l, y) = (a[i][p].clone(), b[p].clone());
            b[i].sub_mul_assign(&l, &y);
        }
        b[i] = b[i].clone() / &a[i][i];
    }
    for i in (0..6).rev() {
        for p in i + 1..6 {
            let (l, y) = (a[p][i].clone(), b[p].clone());
            b[i].sub_mul_assign(&l, &y);
        }
        b[i] = b[i].clone() / &a[i][i];
    }
    Some(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector, Matrix3};

    fn points(betas: &[f64]) -> Vec<ContactPoint<f64>> {
        let tilt = mcmotion_core::model::rpy_matrix([0.1, -0.2, 0.3]);
        let mut v = Vec::new();
        for (i, (x, y)) in [
            (0.1, 0.05),
            (0.1, -0.05),
            (-0.1, -0.05),
            (-0.1, 0.05),
            (0.3, 0.2),
            (0.35, 0.25),
            (0.3, 0.3),
        ]
        .iter()
        .enumerate()
        {
            let (beta, alpha, axes) = if i < 4 {
                (betas[0], 125.0, Matrix3::identity())
            } else {
                (betas[1], 400.0, tilt)
            };
            v.push(ContactPoint {
                p: Vec3::new(*x, *y, 0.02 * i as f64),
                axes: [
                    axes.column(0).into(),
                    axes.column(1).into(),
                    axes.column(2).into(),
                ],
                inv_wt: 1.0 / (beta * alpha),
                inv_wn: 1.0 / beta,
            });
        }
        v
    }

    #[test]
    fn forces_supply_the_wrench_with_least_weighted_norm() {
        let pts = points(&[1.0, 2.5]);
        let d2 = Force {
            n: Vec3::new(3.0, -20.0, 1.5),
            f: Vec3::new(5.0, -3.0, 560.0),
        };
        let f = distribute(&d2, &pts).unwrap();
        let w = total_wrench(&pts, &f);
        assert!((w.n.re() - d2.n.re()).norm() < 1e-9 && (w.f.re() - d2.f.re()).norm() < 1e-9);
        // Independent check: minimise sum F^T W F subject to G F = D2 via the KKT system.
        let n = 3 * pts.len();
        let mut g = DMatrix::zeros(6, n);
        let mut wd = DVector::zeros(n);
        for (i, c) in pts.iter().enumerate() {
            let a = Matrix3::from_columns(&c.axes);
            let ph = c.p.re().cross_matrix() * a;
            for k in 0..3 {
                for r in 0..3 {
                    g[(r, 3 * i + k)] = ph[(r, k)];
                    g[(3 + r, 3 * i + k)] = a[(r, k)];
                }
            }
            wd[3 * i] = 1.0 / c.inv_wt;
            wd[3 * i + 1] = 1.0 / c.inv_wt;
            wd[3 * i + 2] = 1.0 / c.inv_wn;
        }
        let mut kkt = DMatrix::zeros(n + 6, n + 6);
        for i in 0..n {
            kkt[(i, i)] = 2.0 * wd[i];
        }
        kkt.view_mut((0, n), (n, 6)).copy_from(&g.transpose());
        kkt.view_mut((n, 0), (6, n)).copy_from(&g);
        let mut rhs = DVector::zeros(n + 6);
        for k in 0..3 {
            rhs[n + k] = d2.n.0[k];
            rhs[n + 3 + k] = d2.f.0[k];
        }
        let sol = kkt.lu().solve(&rhs).unwrap();
        for (i, fi) in f.iter().enumerate() {
            for k in 0..3 {
                assert!((fi.0[k] - sol[3 * i + k]).abs() < 1e-8 * (1.0 + sol[3 * i + k].abs()));
            }
        }
    }

    #[test]
    fn collinear_points_are_rejected() {
        let pts: Vec<ContactPoint<f64>> = (0..4)
            .map(|i| ContactPoint {
                p: Vec3::new(0.1 * i as f64, 0.0, 0.0),
                axes: [Vector3::x(), Vector3::y(), Vector3::z()],
                inv_wt: 0.01,
                inv_wn: 1.0,
            })
            .collect();
        let d2 = Force {
            n: Vec3::zeros(),
            f: Vec3::new(0.0, 0.0, 100.0),
        };
        assert!(distribute(&d2, &pts).is_none());
    }
}
