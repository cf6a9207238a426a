//! Discrete constraints at an instant (start or end of a phase): a posture, rest (zero
//! velocity), a frame position.

use crate::problem::{DiscreteKind, Resolved};
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::Scalar;

/// Appends `(value, lower, upper, item, index)` for the discrete constraints of phase `j` at
/// its start (`end == false`) or end, given the exact `q`, `qd` there.
pub fn discrete_rows<S: Scalar>(
    r: &Resolved,
    j: usize,
    end: bool,
    q: &[S],
    qd: &[S],
    out: &mut Vec<(S, f64, f64, usize, usize)>,
) {
    for (item, d) in r.discrete.iter().enumerate() {
        if d.phase != j || d.end != end {
            continue;
        }
        match &d.kind {
            DiscreteKind::Posture(dofs) => {
                for (index, (dof, v)) in dofs.iter().enumerate() {
                    out.push((q[*dof].clone(), *v, *v, item, index));
                }
            }
            DiscreteKind::Rest => {
                for (index, v) in qd.iter().enumerate() {
                    out.push((v.clone(), 0.0, 0.0, item, index));
                }
            }
            DiscreteKind::FrameAt(frame, pos) => {
                let kin = forward_kinematics(&r.model, q);
                let p = kin.frame_pose(&r.model, *frame).1;
                for (index, target) in pos.iter().enumerate() {
                    if let Some(t) = target {
                        out.push((p.0[index].clone(), *t, *t, item, index));
                    }
                }
            }
        }
    }
}
