//! Discrete constraints at an instant (start or end of a phase): a posture, rest (zero
//! velocity), a frame position.

use super::{Family, Row, RowInfo};
use crate::problem::{DiscreteKind, Resolved};
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::Scalar;

/// The declared rows of the discrete constraints of phase `j` at its start (`end == false`)
/// or end, carried by interval `k`: item the constraint's index in `Resolved::discrete`,
/// index the dof or axis within it.
pub fn discrete_specs(r: &Resolved, j: usize, k: usize, end: bool) -> Vec<RowInfo> {
    let nv = r.model.nv();
    let mut out = Vec::new();
    let mut push = |item, index, v: f64| {
        out.push(RowInfo {
            family: Family::Discrete,
            phase: j,
            interval: Some(k),
            item,
            index,
            lower: v,
            upper: v,
            subtract: None,
        })
    };
    for (item, d) in r.discrete.iter().enumerate() {
        if d.phase != j || d.end != end {
            continue;
        }
        match &d.kind {
            DiscreteKind::Posture(dofs) => {
                for (index, (_, v)) in dofs.iter().enumerate() {
                    push(item, index, *v);
                }
            }
            DiscreteKind::Rest => (0..nv).for_each(|index| push(item, index, 0.0)),
            DiscreteKind::FrameAt(_, pos) => {
                for (index, target) in pos.iter().enumerate() {
                    if let Some(t) = target {
                        push(item, index, *t);
                    }
                }
            }
        }
    }
    out
}

/// Appends the rows of [`discrete_specs`] given the exact `q`, `qd` at that instant.
pub fn discrete_rows<S: Scalar>(
    r: &Resolved,
    (j, k): (usize, usize),
    end: bool,
    q: &[S],
    qd: &[S],
    out: &mut Vec<Row<S>>,
) {
    let mut frame_pos: Option<(usize, [S; 3])> = None;
    for info in discrete_specs(r, j, k, end) {
        let value = match &r.discrete[info.item].kind {
            DiscreteKind::Posture(dofs) => q[dofs[info.index].0].clone(),
            DiscreteKind::Rest => qd[info.index].clone(),
            DiscreteKind::FrameAt(frame, _) => {
                if frame_pos
                    .as_ref()
                    .is_none_or(|(item, _)| *item != info.item)
                {
                    let kin = forward_kinematics(&r.model, q);
                    frame_pos = Some((info.item, kin.frame_pose(&r.model, *frame).1 .0));
                }
                frame_pos.as_ref().expect("just set").1[info.index].clone()
            }
        };
        out.push(Row { info, value });
    }
}
