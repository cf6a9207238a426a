//! Conversion between Pinocchio's free-flyer convention and mcmotion's.
//!
//! Pinocchio: `q = [p, quat_xyzw, joints]`, `v = [v_local, w_local, joint rates]` (the body
//! twist of the root link in its own frame), `a = dv/dt`, base rows of tau = `[f; n]` in the
//! base frame. mcmotion: `q = [p, roll, pitch, yaw, joints]` (ZYX Euler, world_R_base =
//! Rz Ry Rx), `qd`, `qdd` their plain time derivatives. With `T(q)` the map `v = T(q) qd`
//! (`T = diag(R^T, R^T E)` on the base block, identity on joints):
//! `tau_mcmotion = T^T tau_pinocchio` and `M_mcmotion = T^T M_pinocchio T`.
//! These functions let a user (and the golden tests) move between the two.

use super::base::{euler_rate_matrix, euler_rate_matrix_dot_times};
use nalgebra::{Matrix3, Vector3};

/// ZYX Euler angles `[roll, pitch, yaw]` of a rotation matrix (pitch in `[-pi/2, pi/2]`).
pub fn rotation_to_rpy(r: &Matrix3<f64>) -> [f64; 3] {
    let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
    let roll = r[(2, 1)].atan2(r[(2, 2)]);
    let yaw = r[(1, 0)].atan2(r[(0, 0)]);
    [roll, pitch, yaw]
}

/// Rotation of a unit quaternion stored `[x, y, z, w]`.
pub fn quat_xyzw_to_rotation(q: &[f64]) -> Matrix3<f64> {
    let uq = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        q[3], q[0], q[1], q[2],
    ));
    uq.to_rotation_matrix().into_inner()
}

/// A free-flyer base state in mcmotion coordinates from Pinocchio's
/// (`q_pin[0..7]`, `v_pin[0..6]`, `a_pin[0..6]`): returns `(q, qd, qdd)` base blocks.
pub fn base_from_pinocchio(
    q_pin: &[f64],
    v_pin: &[f64],
    a_pin: &[f64],
) -> ([f64; 6], [f64; 6], [f64; 6]) {
    let r = quat_xyzw_to_rotation(&q_pin[3..7]);
    let rpy = rotation_to_rpy(&r);
    let e = euler_rate_matrix(&rpy).re();
    let e_inv = e
        .try_inverse()
        .expect("Euler angles at a singularity (pitch = +-pi/2)");
    let vl = Vector3::new(v_pin[0], v_pin[1], v_pin[2]);
    let wl = Vector3::new(v_pin[3], v_pin[4], v_pin[5]);
    let al = Vector3::new(a_pin[0], a_pin[1], a_pin[2]);
    let dwl = Vector3::new(a_pin[3], a_pin[4], a_pin[5]);
    let pd = r * vl;
    let rpyd = e_inv * (r * wl);
    let pdd = r * (al + wl.cross(&vl));
    let edot = euler_rate_matrix_dot_times(&rpy, &[rpyd.x, rpyd.y, rpyd.z]).re();
    let rpydd = e_inv * (r * dwl - edot);
    let q = [q_pin[0], q_pin[1], q_pin[2], rpy[0], rpy[1], rpy[2]];
    let qd = [pd.x, pd.y, pd.z, rpyd.x, rpyd.y, rpyd.z];
    let qdd = [pdd.x, pdd.y, pdd.z, rpydd.x, rpydd.y, rpydd.z];
    (q, qd, qdd)
}

/// The 6x6 base block of `T(q)` (`v_pin = T qd`) at mcmotion base coordinates `rpy`.
pub fn base_velocity_map(rpy: &[f64; 3]) -> nalgebra::Matrix6<f64> {
    let r = super::base::rpy_rotation(rpy).re();
    let e = euler_rate_matrix(rpy).re();
    let mut t = nalgebra::Matrix6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(&r.transpose());
    t.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(r.transpose() * e));
    t
}
