//! URDF -> [`Model`], with Pinocchio's conventions.
//!
//! - Fixed joints are merged: the child link's inertia is added to the moving body above it,
//!   and the link stays addressable as a [`Frame`].
//! - Every link is a frame (`is_link: true`), and so is every joint (`is_link: false`): a
//!   moving joint's frame is its child body's frame, a fixed joint's frame is placed in the
//!   body it is welded into.
//! - `<mimic>` is recorded in [`Joint::mimic`] but not enforced: the mimicking joint keeps an
//!   independent dof, as in Pinocchio's reference data.
//! - Defects Pinocchio loads (a mimic of a missing joint, an inertia that is not positive
//!   semi-definite) load with a warning in [`Source::warnings`], or are refused or repaired
//!   as [`UrdfOptions`] says (`lenience`).
//! - Geometry (`<visual>`, `<collision>`) is kept as [`crate::model::Shape`]s; mesh files are
//!   never opened.
//! - One XML pass (`xml`) keeps the first `<robot>` element as a small tree; `parse` reads
//!   what the model uses with urdfdom's defaults and ignores the rest; `checks` rejects
//!   non-finite and absurd numbers; `tree` checks the kinematic tree. Every error names the
//!   element, link or joint and its `line:column`.

mod checks;
#[cfg(feature = "urdf-rs")]
mod from_urdf_rs;
mod lenience;
mod parse;
mod tree;
mod xml;

use crate::model::{
    BaseKind, Frame, Inertia, Joint, JointKind, Mimic, Model, ModelError, Placement, Source,
};
use lenience::Lenience;
pub use lenience::{MissingMimic, NonPhysicalInertia, UrdfOptions};
use nalgebra::Vector3;
use parse::{Kind, Robot, UrdfJoint};
use std::collections::HashSet;
use std::path::Path;
use tree::Tree;

impl Model {
    /// Reads a URDF file. I/O failures are [`ModelError::Io`], XML syntax errors
    /// [`ModelError::Syntax`], and invalid robots [`ModelError::Invalid`]; the message of
    /// both starts with `path:line:column:` and names the element, link or joint at fault.
    ///
    /// Defects that Pinocchio loads load with a warning ([`Source::warnings`]); see
    /// [`Model::from_urdf_file_with`] to refuse or repair them.
    pub fn from_urdf_file(path: impl AsRef<Path>, base: BaseKind) -> Result<Model, ModelError> {
        Model::from_urdf_file_with(path, base, UrdfOptions::default())
    }

    /// Reads a URDF file as [`Model::from_urdf_file`] does, with `options` saying what to do
    /// with a mimic of a missing joint and an inertia that is not positive semi-definite.
    pub fn from_urdf_file_with(
        path: impl AsRef<Path>,
        base: BaseKind,
        options: UrdfOptions,
    ) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let xml = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        from_xml(&xml, base, Some(path), options)
    }

    /// Reads a URDF document from a string (see [`Model::from_urdf_file`]; messages start
    /// with `<string>:line:column:`).
    pub fn from_urdf_str(xml: &str, base: BaseKind) -> Result<Model, ModelError> {
        from_xml(xml, base, None, UrdfOptions::default())
    }

    /// Reads a URDF document from a string with `options` (see
    /// [`Model::from_urdf_file_with`]).
    pub fn from_urdf_str_with(
        xml: &str,
        base: BaseKind,
        options: UrdfOptions,
    ) -> Result<Model, ModelError> {
        from_xml(xml, base, None, options)
    }
}

/// A reading failure at a byte offset of the document, before the path and line are known.
struct Fail {
    pos: usize,
    msg: String,
    /// XML syntax ([`ModelError::Syntax`]) rather than URDF content ([`ModelError::Invalid`]).
    syntax: bool,
}

impl Fail {
    fn invalid(pos: usize, msg: String) -> Fail {
        Fail {
            pos,
            msg,
            syntax: false,
        }
    }
}

/// `line:column` (both from 1, column in characters) of byte offset `pos` in `text`.
fn line_col(text: &str, pos: usize) -> String {
    let mut pos = pos.min(text.len());
    while !text.is_char_boundary(pos) {
        pos -= 1;
    }
    let before = &text[..pos];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[start..].chars().count() + 1;
    format!("{line}:{column}")
}

fn from_xml(
    xml: &str,
    base: BaseKind,
    path: Option<&Path>,
    options: UrdfOptions,
) -> Result<Model, ModelError> {
    let mut shapes = Vec::new();
    let mut lenience = Lenience::new(options);
    let read = xml::read_robot(xml)
        .and_then(|root| parse::robot(&root, &mut shapes, &mut lenience))
        .and_then(|robot| build(&robot, base, &mut lenience));
    let at = match path {
        Some(p) => p.display().to_string(),
        None => "<string>".to_string(),
    };
    let mut model = read.map_err(|f| {
        let msg = format!("{at}:{}: {}", line_col(xml, f.pos), f.msg);
        if f.syntax {
            ModelError::Syntax(msg)
        } else {
            ModelError::Invalid(msg)
        }
    })?;
    model.shapes = shapes;
    model.source = Source {
        path: path.map(Path::to_path_buf),
        warnings: (lenience.warnings.iter())
            .map(|(pos, msg)| format!("{at}:{}: {msg}", line_col(xml, *pos)))
            .collect(),
    };
    Ok(model)
}

/// Where the tree walk goes next.
enum Visit {
    /// `(link, body, placement)`: a link attached to `body`, link frame in body frame.
    Link(usize, usize, Placement),
    /// `(joint, body, placement)`: a joint whose parent link is attached to `body` there.
    Joint(usize, usize, Placement),
}

fn build(robot: &Robot, base: BaseKind, lenience: &mut Lenience) -> Result<Model, Fail> {
    let tree = Tree::new(robot)?;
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
                body_inertia[body] = body_inertia[body].welded(&x, &robot.links[l].inertia);
                for &j in tree.children[l].iter().rev() {
                    stack.push(Visit::Joint(j, body, x));
                }
            }
            Visit::Joint(j, parent_body, x_parent) => {
                let uj = &robot.joints[j];
                let x = x_parent.compose(&uj.origin);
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
                let what = format!("joint `{}`", uj.name);
                let continuous = uj.kind == Kind::Continuous;
                let body = joints.len() + 1;
                joints.push(Joint {
                    name: uj.name.clone(),
                    kind,
                    parent: parent_body,
                    placement: x,
                    idx_v: base.ndof() + joints.len(),
                    limits: checks::limits(&what, uj.pos, uj.limit.as_ref(), continuous)?,
                    inertia: Inertia::zero(),
                    child_link: robot.links[child].name.clone(),
                    mimic: mimic(uj, &joint_names, lenience)?,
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
        shapes: Vec::new(),
        source: Source::default(),
    })
}

/// The motion of a URDF joint; `None` for a fixed joint.
fn joint_kind(joint: &UrdfJoint) -> Result<Option<JointKind>, Fail> {
    let what = format!("joint `{}`", joint.name);
    let axis = || checks::axis(&what, joint.axis.0, joint.axis.1);
    Ok(Some(match joint.kind {
        Kind::Fixed => return Ok(None),
        Kind::Revolute => JointKind::Revolute {
            axis: axis()?,
            continuous: false,
        },
        Kind::Continuous => JointKind::Revolute {
            axis: axis()?,
            continuous: true,
        },
        Kind::Prismatic => JointKind::Prismatic { axis: axis()? },
    }))
}

fn mimic(
    joint: &UrdfJoint,
    names: &HashSet<&str>,
    lenience: &mut Lenience,
) -> Result<Option<Mimic>, Fail> {
    let Some(m) = &joint.mimic else {
        return Ok(None);
    };
    if !names.contains(m.joint.as_str()) {
        let msg = format!(
            "joint `{}`: mimics joint `{}`, which does not exist",
            joint.name, m.joint
        );
        return match lenience.options.missing_mimic {
            MissingMimic::Refuse => Err(Fail::invalid(m.pos, msg)),
            MissingMimic::Warn => {
                lenience.warn(m.pos, format!("{msg}; the mimic is dropped"));
                Ok(None)
            }
        };
    }
    Ok(Some(Mimic {
        joint: m.joint.clone(),
        multiplier: m.multiplier,
        offset: m.offset,
    }))
}
