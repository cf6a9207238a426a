//! Ordering the dofs of a kinematic tree for [`super::WinDual`] gradients.

use crate::Model;

/// Dofs in the order their parameters should be numbered for [`super::WinDual`]: first the
/// base dofs, then the *trunk* joints (those whose subtree branches: every limb hanging below
/// depends on them), which together form the dense head, then every other joint in
/// depth-first order. Below the trunk the joints form unbranched chains, each contiguous in
/// that order, so a body's quantities depend on the head and its own chain's window only.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DofOrder {
    /// Dof indices (`0..nv`), base dofs first.
    pub order: Vec<usize>,
    /// Number of base dofs (at the front of `order`).
    pub base: usize,
    /// Number of trunk joints' dofs (after the base dofs in `order`).
    pub trunk: usize,
}

impl DofOrder {
    /// The order for `model`.
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        let mut children = vec![0usize; nb];
        for j in &model.joints {
            children[j.parent] += 1;
        }
        // Whether the subtree of each body contains a branching body (children come after
        // their parents, so one reverse sweep suffices).
        let mut branches: Vec<bool> = children.iter().map(|&c| c >= 2).collect();
        for (i, j) in model.joints.iter().enumerate().rev() {
            if branches[i + 1] {
                branches[j.parent] = true;
            }
        }
        let base = model.base.ndof();
        let mut order: Vec<usize> = (0..base).collect();
        let trunk: Vec<usize> = model
            .joints
            .iter()
            .enumerate()
            .filter(|(i, _)| branches[i + 1])
            .map(|(_, j)| j.idx_v)
            .collect();
        order.extend(&trunk);
        order.extend(
            model
                .joints
                .iter()
                .enumerate()
                .filter(|(i, _)| !branches[i + 1])
                .map(|(_, j)| j.idx_v),
        );
        DofOrder {
            order,
            base,
            trunk: trunk.len(),
        }
    }

    /// Number of dofs whose parameters belong in the head.
    pub fn head_dofs(&self) -> usize {
        self.base + self.trunk
    }
}
