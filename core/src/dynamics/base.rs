//! Free-flyer base orientation as ZYX Euler angles `[roll, pitch, yaw]`.

use crate::spatial::{Mat3, Vec3};
use crate::Scalar;

/// `R = Rz(yaw) Ry(pitch) Rx(roll)`: world_R_base.
pub fn rpy_rotation<S: Scalar>(rpy: &[S]) -> Mat3<S> {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let spcr = sp.mul_ref(&cr);
    let spsr = sp.mul_ref(&sr);
    Mat3([
        [
            cy.mul_ref(&cp),
            cy.mul_ref(&spsr) - sy.mul_ref(&cr),
            cy.mul_ref(&spcr) + sy.mul_ref(&sr),
        ],
        [
            sy.mul_ref(&cp),
            sy.mul_ref(&spsr) + cy.mul_ref(&cr),
            sy.mul_ref(&spcr) - cy.mul_ref(&sr),
        ],
        [-sp, cp.mul_ref(&sr), cp.mul_ref(&cr)],
    ])
}

/// ZYX Euler angles `[roll, pitch, yaw]` of a rotation matrix, the inverse of
/// [`rpy_rotation`] (pitch in `[-pi/2, pi/2]`, through `atan2` so that it has derivatives).
pub fn rpy_of<S: Scalar>(r: &Mat3<S>) -> [S; 3] {
    let m = &r.0;
    let roll = m[2][1].atan2(&m[2][2]);
    let pitch = (-m[2][0].clone()).atan2(&(m[2][1].sq() + m[2][2].sq()).sqrt());
    let yaw = m[1][0].atan2(&m[0][0]);
    [roll, pitch, yaw]
}

/// `E(rpy)` with `omega_world = E * [roll', pitch', yaw']`.
pub fn euler_rate_matrix<S: Scalar>(rpy: &[S]) -> Mat3<S> {
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let z = S::zero();
    Mat3([
        [cy.mul_ref(&cp), -sy.clone(), z.clone()],
        [sy.mul_ref(&cp), cy, z.clone()],
        [-sp, z, S::one()],
    ])
}

/// `dE/dt * rpy_dot`, the velocity-product term of the base angular acceleration.
pub fn euler_rate_matrix_dot_times<S: Scalar>(rpy: &[S], rpy_dot: &[S]) -> Vec3<S> {
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let (rd, pd, yd) = (&rpy_dot[0], &rpy_dot[1], &rpy_dot[2]);
    // d/dt of the roll column (cy cp, sy cp, -sp) times rd, of the pitch column (-sy, cy, 0) times pd.
    let cpyd = cp.mul_ref(yd);
    let sppd = sp.mul_ref(pd);
    let x = -(sy.mul_ref(&cpyd) + cy.mul_ref(&sppd)) * rd - cy.mul_ref(yd) * pd;
    let y = (cy.mul_ref(&cpyd) - sy.mul_ref(&sppd)) * rd - sy.mul_ref(yd) * pd;
    let z = -(cp.mul_ref(pd) * rd);
    Vec3([x, y, z])
}
