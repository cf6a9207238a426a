//! Smaller models of the same robot: joints locked at a value (Pinocchio's
//! `buildReducedModel`), or a subtree left out (as Crocoddyl's legs-only Talos drops the
//! upper body). Both rebuild the tree: a locked joint's body is welded to its parent at the
//! joint's value (its mass properties, frames and shapes move there), a left-out joint's
//! body and everything below it are gone.

use super::{Joint, JointKind, Model, ModelError, Placement};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

/// The transform a 1-dof joint adds at coordinate `q`.
fn motion(kind: &JointKind, q: f64) -> Placement {
    match *kind {
        JointKind::Revolute { axis, .. } => Placement {
            rot: Rotation3::from_axis_angle(&Unit::new_normalize(axis), q).into_inner(),
            trans: Vector3::zeros(),
        },
        JointKind::Prismatic { axis } => Placement {
            rot: Matrix3::identity(),
            trans: axis * q,
        },
    }
}

/// What becomes of each old body: welded into a new body at a placement, or gone.
#[derive(Clone, Copy)]
enum Fate {
    Body(usize, Placement),
    Gone,
}

impl Model {
    /// This model with each joint of `locked` welded at its value (radians or metres): the
    /// joint's dof disappears, its body joins its parent with its mass properties, frames
    /// and shapes placed at that value. The dynamics of the other dofs are those of the full
    /// model with the locked joints held still at their values.
    pub fn locked(&self, locked: &[(&str, f64)]) -> Result<Model, ModelError> {
        let mut value = vec![None; self.joints.len()];
        for &(name, v) in locked {
            let i = self.joint_id(name)?;
            if !v.is_finite() {
                return Err(ModelError::Invalid(format!(
                    "joint `{name}` is locked at {v}, which is not a finite value"
                )));
            }
            value[i] = Some(v);
        }
        Ok(self.rebuilt(|i| match value[i] {
            Some(v) => Keep::Weld(v),
            None => Keep::Move,
        }))
    }

    /// This model without the body that `joint` moves and every body below it (their mass,
    /// frames and shapes removed).
    pub fn without_subtree(&self, joint: &str) -> Result<Model, ModelError> {
        let cut = self.joint_id(joint)?;
        let mut gone = vec![false; self.joints.len()];
        for (i, j) in self.joints.iter().enumerate() {
            // Topological order: a joint is below `cut` when its parent body is.
            gone[i] = i == cut || (j.parent > 0 && gone[j.parent - 1]);
        }
        Ok(self.rebuilt(|i| if gone[i] { Keep::Drop } else { Keep::Move }))
    }

    fn rebuilt(&self, keep: impl Fn(usize) -> Keep) -> Model {
        let mut fate = vec![Fate::Body(0, Placement::identity())];
        let mut joints: Vec<Joint> = Vec::new();
        let mut root_inertia = self.root_inertia;
        for (i, j) in self.joints.iter().enumerate() {
            let Fate::Body(parent, x_parent) = fate[j.parent] else {
                fate.push(Fate::Gone);
                continue;
            };
            let x = x_parent.compose(&j.placement);
            match keep(i) {
                Keep::Drop => fate.push(Fate::Gone),
                Keep::Weld(v) => {
                    let x = x.compose(&motion(&j.kind, v));
                    let into = if parent == 0 {
                        &mut root_inertia
                    } else {
                        &mut joints[parent - 1].inertia
                    };
                    *into = into.welded(&x, &j.inertia);
                    fate.push(Fate::Body(parent, x));
                }
                Keep::Move => {
                    let mut nj = j.clone();
                    nj.parent = parent;
                    nj.placement = x;
                    nj.idx_v = self.base.ndof() + joints.len();
                    joints.push(nj);
                    fate.push(Fate::Body(joints.len(), Placement::identity()));
                }
            }
        }
        let frames = self
            .frames
            .iter()
            .filter_map(|f| match fate[f.body] {
                Fate::Body(b, x) => Some(super::Frame {
                    body: b,
                    placement: x.compose(&f.placement),
                    ..f.clone()
                }),
                Fate::Gone => None,
            })
            .collect::<Vec<_>>();
        let shapes = self
            .shapes
            .iter()
            .filter(|s| frames.iter().any(|f| f.is_link && f.name == s.link))
            .cloned()
            .collect();
        Model {
            name: self.name.clone(),
            base: self.base,
            root_link: self.root_link.clone(),
            root_inertia,
            joints,
            frames,
            gravity: self.gravity,
            shapes,
            source: self.source.clone(),
        }
    }
}

/// What [`Model::rebuilt`] does with a joint.
enum Keep {
    Move,
    Weld(f64),
    Drop,
}
