//! URDF -> [`Model`], with Pinocchio's conventions.
//!
//! - Fixed joints are merged: the child link's inertia is added to the moving body above it,
//!   and the link stays addressable as a [`Frame`].
//! - Every link is a frame (`is_link: true`), and so is every joint (`is_link: false`): a
//!   moving joint's frame is its child body's frame, a fixed joint's frame is placed in the
//!   body it is welded into.
//! - `<mimic>` is recorded in [`Joint::mimic`] but not enforced: the mimicking joint keeps an
//!   independent dof, as in Pinocchio's reference data.
//! - Geometry (`<visual>`, `<collision>`) is kept as [`Shape`]s; mesh files are never opened.

mod checks;
mod scan;
mod tree;

use crate::model::{
    BaseKind, Frame, Geometry, Inertia, Joint, JointKind, Mimic, Model, ModelError, Placement,
    Shape, ShapeRole, Source,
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
    let mut model = build(&robot, &scan::joints_with_limit(xml), base).map_err(|e| match e {
        ModelError::Invalid(msg) => ModelError::Invalid(format!("{at}{msg}")),
        e => e,
    })?;
    model.shapes = shapes(&robot)?;
    model.source = Source {
        path: path.map(Path::to_path_buf),
    };
    Ok(model)
}

/// Every `<visual>` and `<collision>` of every link, materials resolved by name.
fn shapes(robot: &urdf_rs::Robot) -> Result<Vec<Shape>, ModelError> {
    let rgba = |c: &urdf_rs::Color| c.rgba.0;
    let named: std::collections::HashMap<&str, [f64; 4]> = robot
        .materials
        .iter()
        .filter_map(|m| m.color.as_ref().map(|c| (m.name.as_str(), rgba(c))))
        .collect();
    let geometry = |g: &urdf_rs::Geometry| match g {
        urdf_rs::Geometry::Box { size } => Geometry::Box { size: size.0 },
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh {
            filename: filename.clone(),
            scale: scale.map_or([1.0; 3], |s| s.0),
        },
    };
    let mut out = Vec::new();
    for link in &robot.links {
        let what = format!("link `{}` visual", link.name);
        for v in &link.visual {
            out.push(Shape {
                link: link.name.clone(),
                role: ShapeRole::Visual,
                origin: checks::origin(&what, &v.origin)?,
                geometry: geometry(&v.geometry),
                rgba: v.material.as_ref().and_then(|m| {
                    m.color
                        .as_ref()
                        .map(rgba)
                        .or_else(|| named.get(m.name.as_str()).copied())
                }),
            });
        }
        let what = format!("link `{}` collision", link.name);
        for c in &link.collision {
            out.push(Shape {
                link: link.name.clone(),
                role: ShapeRole::Collision,
                origin: checks::origin(&what, &c.origin)?,
                geometry: geometry(&c.geometry),
                rgba: None,
            });
        }
    }
    Ok(out)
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
        shapes: Vec::new(),
        source: Source::default(),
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
