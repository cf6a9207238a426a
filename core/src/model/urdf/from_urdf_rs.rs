//! A [`urdf_rs::Robot`] as the model's input (feature `urdf-rs`): the interchange type of the
//! Rust robotics crates (urdf-viz, openrr, k). The robot is turned into the same parts the
//! own reader produces (`parse::Robot` and its shapes), then built, checked and warned about
//! by the same code, so the two paths give the same model. urdf-rs keeps no positions, so
//! messages name the robot, link or joint but no `line:column`.

use super::checks::{self, RawLimit, MAX_FACTOR, MAX_LENGTH};
use super::lenience::{Lenience, UrdfOptions};
use super::parse::{Kind, Link, LinkRef, RawMimic, Robot, UrdfJoint};
use super::{build, Fail};
use crate::model::{BaseKind, Geometry, Inertia, Model, ModelError, Placement, Shape, ShapeRole};
use std::collections::HashMap;

impl Model {
    /// Builds the model of a robot read by urdf-rs, with Pinocchio's conventions as
    /// [`Model::from_urdf_file`]. Errors are [`ModelError::Invalid`] and name the link or
    /// joint; warnings go to [`crate::model::Source::warnings`].
    ///
    /// urdf-rs gives a joint without `<limit>` the limits of an all-zero `<limit>` and cannot
    /// tell the two apart: a continuous joint with them is unbounded (a missing `<limit>`),
    /// a revolute or prismatic one keeps them (an explicit zero `<limit>`, as the own reader
    /// keeps it), where the own reader refuses a missing `<limit>` as urdfdom does.
    pub fn from_urdf_robot(robot: &urdf_rs::Robot, base: BaseKind) -> Result<Model, ModelError> {
        Model::from_urdf_robot_with(robot, base, UrdfOptions::default())
    }

    /// [`Model::from_urdf_robot`] with `options` (see [`Model::from_urdf_file_with`]).
    pub fn from_urdf_robot_with(
        robot: &urdf_rs::Robot,
        base: BaseKind,
        options: UrdfOptions,
    ) -> Result<Model, ModelError> {
        let mut lenience = Lenience::new(options);
        let mut shapes = Vec::new();
        let at = format!("urdf_rs::Robot `{}`", robot.name);
        let mut model = convert(robot, &mut shapes, &mut lenience)
            .and_then(|r| build(&r, base, &mut lenience))
            .map_err(|f| ModelError::Invalid(format!("{at}: {}", f.msg)))?;
        model.shapes = shapes;
        model.source.warnings = (lenience.warnings.iter())
            .map(|(_, msg)| format!("{at}: {msg}"))
            .collect();
        Ok(model)
    }
}

fn placement(pose: &urdf_rs::Pose, what: &str) -> Result<Placement, Fail> {
    checks::origin(what, (pose.xyz.0, 0), (pose.rpy.0, 0))
}

fn convert(
    robot: &urdf_rs::Robot,
    shapes: &mut Vec<Shape>,
    lenience: &mut Lenience,
) -> Result<Robot, Fail> {
    let named: HashMap<&str, [f64; 4]> = (robot.materials.iter())
        .filter_map(|m| m.color.as_ref().map(|c| (m.name.as_str(), c.rgba.0)))
        .collect();
    let links = (robot.links.iter())
        .map(|l| link(l, &named, shapes, lenience))
        .collect::<Result<_, _>>()?;
    let joints = robot.joints.iter().map(joint).collect::<Result<_, _>>()?;
    Ok(Robot {
        name: robot.name.clone(),
        pos: 0,
        links,
        joints,
    })
}

fn link(
    l: &urdf_rs::Link,
    named: &HashMap<&str, [f64; 4]>,
    shapes: &mut Vec<Shape>,
    lenience: &mut Lenience,
) -> Result<Link, Fail> {
    let what = format!("link `{}`", l.name);
    let i = &l.inertial;
    let inertia = {
        let what = format!("{what} <inertial>");
        let frame = placement(&i.origin, &what)?;
        let t = &i.inertia;
        let entries = [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz].map(|v| (v, 0));
        // urdf-rs gives a link without <inertial> an all-zero one, which the own reader
        // reads as a massless link.
        let zero = |v: &[f64]| v.iter().all(|x| *x == 0.0);
        let absent = i.mass.value == 0.0
            && zero(&entries.map(|e| e.0))
            && zero(&i.origin.xyz.0)
            && zero(&i.origin.rpy.0);
        match absent {
            true => Inertia::zero(),
            false => checks::inertia(&what, (i.mass.value, 0), entries, frame, lenience)?,
        }
    };
    let visuals = l.visual.iter().map(|v| {
        (
            ShapeRole::Visual,
            &v.origin,
            &v.geometry,
            v.material.as_ref(),
        )
    });
    let collisions =
        (l.collision.iter()).map(|c| (ShapeRole::Collision, &c.origin, &c.geometry, None));
    for (role, origin, geometry, material) in visuals.chain(collisions) {
        let tag = match role {
            ShapeRole::Visual => "visual",
            ShapeRole::Collision => "collision",
        };
        let what = format!("{what} <{tag}>");
        let rgba = material.and_then(|m| match &m.color {
            Some(c) => Some(c.rgba.0),
            None => named.get(m.name.as_str()).copied(),
        });
        if let Some(c) = rgba {
            for v in c {
                checks::capped(v, MAX_FACTOR, 0, &format!("{what}: colour component"))?;
            }
        }
        shapes.push(Shape {
            link: l.name.clone(),
            role,
            origin: placement(origin, &what)?,
            geometry: shape(geometry, &what)?,
            rgba,
        });
    }
    Ok(Link {
        name: l.name.clone(),
        pos: 0,
        inertia,
    })
}

fn shape(g: &urdf_rs::Geometry, what: &str) -> Result<Geometry, Fail> {
    let len = |v: f64, attr: &str| checks::capped(v, MAX_LENGTH, 0, &format!("{what}: {attr}"));
    Ok(match g {
        urdf_rs::Geometry::Box { size } => {
            for v in size.0 {
                len(v, "size")?;
            }
            Geometry::Box { size: size.0 }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: len(*radius, "radius")?,
            length: len(*length, "length")?,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius: len(*radius, "radius")?,
            length: len(*length, "length")?,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere {
            radius: len(*radius, "radius")?,
        },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.map_or([1.0; 3], |s| s.0);
            for v in scale {
                checks::capped(v, MAX_FACTOR, 0, &format!("{what}: scale"))?;
            }
            Geometry::Mesh {
                filename: filename.clone(),
                scale,
            }
        }
    })
}

fn joint(j: &urdf_rs::Joint) -> Result<UrdfJoint, Fail> {
    use urdf_rs::JointType as T;
    let what = format!("joint `{}`", j.name);
    let kind = match j.joint_type {
        T::Fixed => Kind::Fixed,
        T::Revolute => Kind::Revolute,
        T::Continuous => Kind::Continuous,
        T::Prismatic => Kind::Prismatic,
        T::Floating | T::Planar | T::Spherical => {
            return Err(Fail::invalid(
                0,
                format!(
                    "{what}: type `{}` is not supported (only revolute, continuous, \
                     prismatic and fixed joints)",
                    format!("{:?}", j.joint_type).to_lowercase()
                ),
            ))
        }
    };
    let l = &j.limit;
    // What urdf-rs gives a joint without <limit> (see `Model::from_urdf_robot`).
    let absent = kind == Kind::Continuous && *l == urdf_rs::JointLimit::default();
    let limit = (!absent).then_some(RawLimit {
        pos: 0,
        lower: (l.lower, 0),
        upper: (l.upper, 0),
        velocity: (l.velocity, 0),
        effort: (l.effort, 0),
    });
    let mimic = match &j.mimic {
        None => None,
        Some(m) => {
            let factor = |v: Option<f64>, default: f64, attr: &str| {
                checks::capped(
                    v.unwrap_or(default),
                    MAX_FACTOR,
                    0,
                    &format!("{what}: mimic {attr}"),
                )
            };
            Some(RawMimic {
                joint: m.joint.clone(),
                pos: 0,
                multiplier: factor(m.multiplier, 1.0, "multiplier")?,
                offset: factor(m.offset, 0.0, "offset")?,
            })
        }
    };
    Ok(UrdfJoint {
        name: j.name.clone(),
        pos: 0,
        kind,
        parent: LinkRef {
            link: j.parent.link.clone(),
            pos: 0,
        },
        child: LinkRef {
            link: j.child.link.clone(),
            pos: 0,
        },
        origin: placement(&j.origin, &what)?,
        axis: (j.axis.xyz.0, 0),
        limit,
        mimic,
    })
}
