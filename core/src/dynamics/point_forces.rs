//! Generalised forces `J^T F` of point forces applied to the robot.

use super::base::euler_rate_matrix;
use super::kinematics::Kinematics;
use super::rnea::PointForce;
use crate::spatial::{Force, Vec3};
use crate::{BaseKind, JointKind, Model, Scalar};

/// `sum_i J_i(q)^T F_i`: the generalised forces the point forces `fext` exert at the
/// configuration `q` whose kinematics are `kin`, so that
/// `rnea(.., fext).tau == rnea(.., &[]).tau - point_force_torques(.., fext)`. Cheaper than a
/// second RNEA: each body's forces are summed into one wrench at the world origin, and only
/// bodies on a path to a loaded body are visited.
pub fn point_force_torques<S: Scalar>(
    model: &Model,
    kin: &Kinematics<S>,
    q: &[S],
    fext: &[PointForce<S>],
) -> Vec<S> {
    let mut tau = vec![S::zero(); model.nv()];
    let mut w: Vec<Option<Force<S>>> = vec![None; model.nbodies()];
    for pf in fext {
        let add = Force {
            n: pf.point.cross(&pf.force),
            f: pf.force.clone(),
        };
        match &mut w[pf.body] {
            Some(acc) => acc.add_assign(&add),
            slot @ None => *slot = Some(add),
        }
    }
    for b in (1..model.nbodies()).rev() {
        let Some(wb) = w[b].take() else { continue };
        let j = &model.joints[b - 1];
        tau[j.idx_v] = match j.kind {
            JointKind::Revolute { axis, .. } => {
                let aw = kin.rot[b].mul_vec(&Vec3::from_f64(&axis));
                aw.dot(&wb.n.sub(&kin.trans[b].cross(&wb.f)))
            }
            JointKind::Prismatic { axis } => kin.rot[b].mul_vec(&Vec3::from_f64(&axis)).dot(&wb.f),
        };
        match &mut w[j.parent] {
            Some(acc) => acc.add_assign(&wb),
            slot @ None => *slot = Some(wb),
        }
    }
    if let (BaseKind::FreeFlyer, Some(w0)) = (model.base, &w[0]) {
        // Base rows: the force, and the moment about the base origin on the Euler-rate axes.
        let n0 = w0.n.sub(&kin.trans[0].cross(&w0.f));
        tau[..3].clone_from_slice(&w0.f.0);
        tau[3..6].clone_from_slice(&euler_rate_matrix(&q[3..6]).tr_mul_vec(&n0).0);
    }
    tau
}
