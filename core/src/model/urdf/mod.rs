//! URDF -> [`Model`], with Pinocchio's conventions.
//!
//! - Fixed joints are merged: the child link's inertia is added to the moving body above it,
//!   and the link stays addressable as a [`Frame`].
//! - Every link is a frame (`is_link: true`), and so is every joint (`is_link: false`): a
//!   moving joint's frame is its child body's frame, a fixed joint's frame is placed in the
//!   body it is welded into.
//! - `<mimic>` is recorded in [`Joint::mimic`] but not enforced: the mimicking joint keeps an
//!   independent dof, as in Pinocchio's reference data.
//! - Geometry (`<visual>`, `<collision>`) is ignored; mesh files are never opened.

mod checks;
mod scan;
mod tree;

use crate::model::{
    BaseKind, Frame, Inertia, Joint, JointKind, Mimic, Model, ModelError, Placement,
};
use nalgebra::Vector3;
use std::collections::HashSet;
use std::path::Path;
use tree::Tree;

impl Model {
    /// Reads a URDF file. I/O failures are [`ModelError::Io`], XML/URDF syntax errors
    /// [`ModelError::Syntax`], and invalid robots [`ModelError::Invalid`] (both prefixed with
    /// the path).
    pub fn from_urdf_file(path: impl AsRef<Path>, base: BaseKind) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let xml = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        from_xml(&xml, base, Some(path))
    }

    /// Reads a URDF document from a string (see [`Model::from_urdf_file`]).
    pub fn from_urdf_str(xml: &str, base: BaseKind) -> Result<Model, ModelError> {
        from_xml(xml, base, None)
    }
}

fn invalid(msg: String) -> ModelError {
    ModelError::Invalid(msg)
}

fn from_xml(xml: &str, base: BaseKind, path: Option<&Path>) -> Result<Model, ModelError> {
    let at = path.map_or(String::new(), |p| format!("{}: ", p.display()));
    // urdf-rs reports only the XML library's words (e.g. "No elements found"), so say what
    // was being read.
    let robot = urdf_rs::read_from_string(xml).map_err(|e| {
        ModelError::Syntax(format!("{at}not a well-formed URDF <robot> document: {e}"))
    })?;
    build(&robot, &scan::joints_with_limit(xml), base).map_err(|e| match e {
        ModelError::Invalid(msg) => ModelError::Invalid(format!("{at}{msg}")),
        e => e,
    })
}

/// Where the tree walk goes next.
enum Visit {
    /// `(link, body, placement)`: a link attached to `body`, link frame in body frame.
    Link(usize, usize, Placement),
    /// `(joint, body, placement)`: a joint whose parent link is attached to `body` there.
    Joint(usize, usize, Placement),
}

fn build(
    robot: &urdf_rs::Robot,
    has_limit: &HashSet<String>,
    base: BaseKind,
) -> Result<Model, ModelError> {
    let tree = Tree::new(robot)?;
    let link_inertia = robot
        .links
        .iter()
        .map(checks::link_inertia)
        .collect::<Result<Vec<_>, _>>()?;
    let joint_names: HashSet<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();

    let mut joints: Vec<Joint> = Vec::new();
    let mut frames = Vec::with_capacity(robot.links.len() + robot.joints.len());
    let mut body_inertia = vec![Inertia::zero()];
    // Depth-first, children in document order: a stack with siblings pushed in reverse.
    let mut stack = vec![Visit::Link(tree.root, 0, Placement::identity())];
    while let Some(visit) = stack.pop() {
        match visit {
            Visit::Link(l, body, x) => {
                frames.push(Frame {
                    name: robot.links[l].name.clone(),
                    body,
                    placement: x,
                    is_link: true,
                });
                body_inertia[body] = merge(&body_inertia[body], &x, &link_inertia[l]);
                for &j in tree.children[l].iter().rev() {
                    stack.push(Visit::Joint(j, body, x));
                }
            }
            Visit::Joint(j, parent_body, x_parent) => {
                let uj = &robot.joints[j];
                let x = x_parent.compose(&checks::origin(
                    &format!("joint `{}`", uj.name),
                    &uj.origin,
                )?);
                let child = tree.ends[j].1;
                let Some(kind) = joint_kind(uj)? else {
                    frames.push(Frame {
                        name: uj.name.clone(),
                        body: parent_body,
                        placement: x,
                        is_link: false,
                    });
                    stack.push(Visit::Link(child, parent_body, x));
                    continue;
                };
                let continuous = uj.joint_type == urdf_rs::JointType::Continuous;
                let body = joints.len() + 1;
                joints.push(Joint {
                    name: uj.name.clone(),
                    kind,
                    parent: parent_body,
                    placement: x,
                    idx_v: base.ndof() + joints.len(),
                    limits: checks::limits(uj, has_limit.contains(&uj.name), continuous)?,
                    inertia: Inertia::zero(),
                    child_link: robot.links[child].name.clone(),
                    mimic: mimic(uj, &joint_names)?,
                });
                body_inertia.push(Inertia::zero());
                frames.push(Frame {
                    name: uj.name.clone(),
                    body,
                    placement: Placement::identity(),
                    is_link: false,
                });
                stack.push(Visit::Link(child, body, Placement::identity()));
            }
        }
    }
    for (joint, inertia) in joints.iter_mut().zip(&body_inertia[1..]) {
        joint.inertia = *inertia;
    }
    Ok(Model {
        name: robot.name.clone(),
        base,
        root_link: robot.links[tree.root].name.clone(),
        root_inertia: body_inertia[0],
        joints,
        frames,
        gravity: Vector3::new(0.0, 0.0, -9.81),
    })
}

/// `body + x * link`; unlike [`Inertia::merged`] it keeps the rotational inertia of massless
/// links (Pinocchio adds it too).
fn merge(body: &Inertia, x: &Placement, link: &Inertia) -> Inertia {
    if body.mass + link.mass > 0.0 {
        body.merged(x, link)
    } else {
        Inertia {
            rot: body.rot + x.rot * link.rot * x.rot.transpose(),
            ..*body
        }
    }
}

/// The motion of a URDF joint; `None` for a fixed joint.
fn joint_kind(joint: &urdf_rs::Joint) -> Result<Option<JointKind>, ModelError> {
    use urdf_rs::JointType as T;
    Ok(Some(match joint.joint_type {
        T::Fixed => return Ok(None),
        T::Revolute => JointKind::Revolute {
            axis: checks::axis(joint)?,
            continuous: false,
        },
        T::Continuous => JointKind::Revolute {
            axis: checks::axis(joint)?,
            continuous: true,
        },
        T::Prismatic => JointKind::Prismatic {
            axis: checks::axis(joint)?,
        },
        ref t @ (T::Floating | T::Planar | T::Spherical) => {
            return Err(invalid(format!(
                "joint `{}`: type {t:?} is not supported (only revolute, continuous, prismatic \
                 and fixed joints)",
                joint.name
            )))
        }
    }))
}

fn mimic(joint: &urdf_rs::Joint, names: &HashSet<&str>) -> Result<Option<Mimic>, ModelError> {
    let Some(m) = &joint.mimic else {
        return Ok(None);
    };
    if !names.contains(m.joint.as_str()) {
        return Err(invalid(format!(
            "joint `{}`: mimics joint `{}`, which does not exist",
            joint.name, m.joint
        )));
    }
    Ok(Some(Mimic {
        joint: m.joint.clone(),
        multiplier: m.multiplier.unwrap_or(1.0),
        offset: m.offset.unwrap_or(0.0),
    }))
}
