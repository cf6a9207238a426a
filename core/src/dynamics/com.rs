//! Centre of mass and total mass.

use super::kinematics::Kinematics;
use crate::spatial::Vec3;
use crate::{BaseKind, Model, Scalar};

/// Centre of mass of the moving bodies (world frame) and their total mass. With a fixed base
/// the root body is welded to the world and left out, as Pinocchio does.
pub fn center_of_mass<S: Scalar>(model: &Model, kin: &Kinematics<S>) -> (Vec3<S>, f64) {
    let first = match model.base {
        BaseKind::Fixed => 1,
        BaseKind::FreeFlyer => 0,
    };
    let mut sum = Vec3::zeros();
    let mut mass = 0.0;
    for b in first..model.nbodies() {
        let inertia = model.inertia(b);
        if inertia.mass == 0.0 {
            continue;
        }
        sum.add_assign(&kin.point(b, &inertia.com).scale_f64(inertia.mass));
        mass += inertia.mass;
    }
    if mass > 0.0 {
        sum = sum.scale_f64(1.0 / mass);
    }
    (sum, mass)
}
