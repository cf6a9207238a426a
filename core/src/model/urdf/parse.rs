//! URDF elements read from the XML tree: required attributes, numbers, urdfdom's defaults.
//!
//! Only what the model uses is read; everything else (textures, `<gazebo>`,
//! `<transmission>`, `<calibration>`, `<dynamics>`, unknown elements and attributes) is
//! ignored, as urdfdom does. Where an element appears twice, the first one counts (urdfdom
//! reads with tinyxml2's `FirstChildElement`).

use super::checks::{self, RawLimit, MAX_FACTOR, MAX_LENGTH};
use super::lenience::Lenience;
use super::xml::Element;
use super::Fail;
use crate::model::{Geometry, Inertia, Placement, Shape, ShapeRole};
use std::collections::HashMap;

/// The parts of a `<robot>` the model is built from.
pub(super) struct Robot {
    pub name: String,
    pub pos: usize,
    pub links: Vec<Link>,
    pub joints: Vec<UrdfJoint>,
}

/// A `<link>`: its mass properties in the link frame (its shapes go to [`robot`]'s list).
pub(super) struct Link {
    pub name: String,
    pub pos: usize,
    /// Zero (massless) when the link has no `<inertial>`.
    pub inertia: Inertia,
}

/// The URDF joint types the model supports.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    Fixed,
    Revolute,
    Continuous,
    Prismatic,
}

/// A link named by a joint's `<parent>` or `<child>`, with the element's offset.
pub(super) struct LinkRef {
    pub link: String,
    pub pos: usize,
}

/// A `<mimic>`.
pub(super) struct RawMimic {
    pub joint: String,
    pub pos: usize,
    pub multiplier: f64,
    pub offset: f64,
}

/// A `<joint>`.
pub(super) struct UrdfJoint {
    pub name: String,
    pub pos: usize,
    pub kind: Kind,
    pub parent: LinkRef,
    pub child: LinkRef,
    pub origin: Placement,
    /// `<axis xyz>` with its offset; `(1, 0, 0)` at the joint when absent, as urdfdom.
    pub axis: ([f64; 3], usize),
    pub limit: Option<RawLimit>,
    pub mimic: Option<RawMimic>,
}

/// "`what`: `<el>` has no attribute `attr`" (`what` may be empty when `el` says it all).
fn missing_attr(el: &Element, what: &str, attr: &str) -> Fail {
    let lead = if what.is_empty() {
        String::new()
    } else {
        format!("{what}: ")
    };
    Fail::invalid(
        el.pos,
        format!("{lead}<{}> has no attribute `{attr}`", el.name),
    )
}

fn required<'a>(el: &'a Element, what: &str, attr: &str) -> Result<(&'a str, usize), Fail> {
    el.attr(attr).ok_or_else(|| missing_attr(el, what, attr))
}

/// `text` (one word of attribute `attr` of `el`) as a number.
fn number(el: &Element, text: &str, pos: usize, what: &str, attr: &str) -> Result<f64, Fail> {
    text.trim().parse::<f64>().map_err(|_| {
        Fail::invalid(
            pos,
            format!(
                "{what}: <{}> attribute `{attr}`: {text:?} is not a number",
                el.name
            ),
        )
    })
}

/// Attribute `attr` as a number, `None` when absent.
fn opt_number(el: &Element, what: &str, attr: &str) -> Result<Option<(f64, usize)>, Fail> {
    el.attr(attr)
        .map(|(text, pos)| Ok((number(el, text, pos, what, attr)?, pos)))
        .transpose()
}

fn req_number(el: &Element, what: &str, attr: &str) -> Result<(f64, usize), Fail> {
    opt_number(el, what, attr)?.ok_or_else(|| missing_attr(el, what, attr))
}

/// Attribute `attr` as exactly `N` space-separated numbers, `None` when absent.
fn numbers<const N: usize>(
    el: &Element,
    what: &str,
    attr: &str,
) -> Result<Option<([f64; N], usize)>, Fail> {
    let Some((text, pos)) = el.attr(attr) else {
        return Ok(None);
    };
    let mut out = [0.0; N];
    let mut words = text.split_whitespace();
    for slot in &mut out {
        let word = words
            .next()
            .ok_or_else(|| count_error(el, text, pos, what, attr, N))?;
        *slot = number(el, word, pos, what, attr)?;
    }
    if words.next().is_some() {
        return Err(count_error(el, text, pos, what, attr, N));
    }
    Ok(Some((out, pos)))
}

fn count_error(el: &Element, text: &str, pos: usize, what: &str, attr: &str, n: usize) -> Fail {
    Fail::invalid(
        pos,
        format!(
            "{what}: <{}> attribute `{attr}` = {text:?} must be {n} numbers",
            el.name
        ),
    )
}

/// The first `<origin>` child as a placement; identity when absent.
fn origin(el: &Element, what: &str) -> Result<Placement, Fail> {
    let zero = ([0.0; 3], el.pos);
    let (xyz, rpy) = match el.child("origin") {
        // Through `from_xyz_rpy` as a written zero origin is, to give the same signed zeros.
        None => (zero, zero),
        Some(o) => (
            numbers::<3>(o, what, "xyz")?.unwrap_or(zero),
            numbers::<3>(o, what, "rpy")?.unwrap_or(zero),
        ),
    };
    checks::origin(what, xyz, rpy)
}

/// The robot's named materials with a colour (a texture-only material has none).
fn materials(robot: &Element) -> Result<HashMap<String, [f64; 4]>, Fail> {
    let mut named = HashMap::new();
    for m in robot.children("material") {
        if let (Some((name, _)), Some(rgba)) = (m.attr("name"), color(m, "material")?) {
            named.insert(name.to_string(), rgba);
        }
    }
    Ok(named)
}

/// The `<color rgba>` of a `<material>`, if any.
fn color(material: &Element, what: &str) -> Result<Option<[f64; 4]>, Fail> {
    let Some(c) = material.child("color") else {
        return Ok(None);
    };
    let Some((rgba, pos)) = numbers::<4>(c, what, "rgba")? else {
        return Ok(None);
    };
    for v in rgba {
        checks::capped(v, MAX_FACTOR, pos, &format!("{what}: colour component"))?;
    }
    Ok(Some(rgba))
}

fn length(el: &Element, what: &str, attr: &str) -> Result<f64, Fail> {
    let (v, pos) = req_number(el, what, attr)?;
    checks::capped(v, MAX_LENGTH, pos, &format!("{what}: {attr}"))
}

/// The `<geometry>`'s shape; `None` for an unknown or absent one (the shape is skipped).
fn geometry(el: &Element, what: &str) -> Result<Option<Geometry>, Fail> {
    let Some(g) = el.child("geometry") else {
        return Ok(None);
    };
    for shape in &g.children {
        return Ok(Some(match shape.name.as_str() {
            "box" => {
                let (size, pos) = numbers::<3>(shape, what, "size")?
                    .ok_or_else(|| missing_attr(shape, what, "size"))?;
                for v in size {
                    checks::capped(v, MAX_LENGTH, pos, &format!("{what}: size"))?;
                }
                Geometry::Box { size }
            }
            "cylinder" => Geometry::Cylinder {
                radius: length(shape, what, "radius")?,
                length: length(shape, what, "length")?,
            },
            "capsule" => Geometry::Capsule {
                radius: length(shape, what, "radius")?,
                length: length(shape, what, "length")?,
            },
            "sphere" => Geometry::Sphere {
                radius: length(shape, what, "radius")?,
            },
            "mesh" => {
                let (filename, _) = required(shape, what, "filename")?;
                let (scale, pos) = numbers::<3>(shape, what, "scale")?.unwrap_or(([1.0; 3], 0));
                for v in scale {
                    checks::capped(v, MAX_FACTOR, pos, &format!("{what}: scale"))?;
                }
                Geometry::Mesh {
                    filename: filename.to_string(),
                    scale,
                }
            }
            _ => continue,
        }));
    }
    Ok(None)
}

fn link(
    el: &Element,
    named: &HashMap<String, [f64; 4]>,
    shapes: &mut Vec<Shape>,
    lenience: &mut Lenience,
) -> Result<Link, Fail> {
    let (name, _) = required(el, "", "name")?;
    let what = format!("link `{name}`");
    let inertia = match el.child("inertial") {
        None => Inertia::zero(),
        Some(inertial) => {
            let what = format!("{what} <inertial>");
            let frame = origin(inertial, &what)?;
            let child = |tag: &str| {
                inertial.child(tag).ok_or_else(|| {
                    Fail::invalid(inertial.pos, format!("{what}: missing element <{tag}>"))
                })
            };
            let mass = req_number(child("mass")?, &what, "value")?;
            let i = child("inertia")?;
            let mut entries = [(0.0, 0); 6];
            for (slot, attr) in entries
                .iter_mut()
                .zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
            {
                *slot = req_number(i, &what, attr)?;
            }
            checks::inertia(&what, mass, entries, frame, lenience)?
        }
    };
    for (tag, role) in [
        ("visual", ShapeRole::Visual),
        ("collision", ShapeRole::Collision),
    ] {
        let what = format!("{what} <{tag}>");
        for v in el.children(tag) {
            let origin = origin(v, &what)?;
            let Some(geometry) = geometry(v, &what)? else {
                continue;
            };
            let rgba = match (role, v.child("material")) {
                (ShapeRole::Visual, Some(m)) => match color(m, &what)? {
                    Some(c) => Some(c),
                    None => m.attr("name").and_then(|(n, _)| named.get(n).copied()),
                },
                _ => None,
            };
            shapes.push(Shape {
                link: name.to_string(),
                role,
                origin,
                geometry,
                rgba,
            });
        }
    }
    Ok(Link {
        name: name.to_string(),
        pos: el.pos,
        inertia,
    })
}

fn link_ref(joint: &Element, what: &str, tag: &str) -> Result<LinkRef, Fail> {
    let el = joint
        .child(tag)
        .ok_or_else(|| Fail::invalid(joint.pos, format!("{what}: missing element <{tag}>")))?;
    let (link, _) = required(el, what, "link")?;
    Ok(LinkRef {
        link: link.to_string(),
        pos: el.pos,
    })
}

fn joint(el: &Element) -> Result<UrdfJoint, Fail> {
    let (name, _) = required(el, "", "name")?;
    let what = format!("joint `{name}`");
    let (kind, kind_pos) = required(el, &what, "type")?;
    let kind = match kind {
        "fixed" => Kind::Fixed,
        "revolute" => Kind::Revolute,
        "continuous" => Kind::Continuous,
        "prismatic" => Kind::Prismatic,
        "floating" | "planar" | "spherical" => {
            return Err(Fail::invalid(
                kind_pos,
                format!(
                    "{what}: type `{kind}` is not supported (only revolute, continuous, \
                     prismatic and fixed joints)"
                ),
            ))
        }
        other => {
            return Err(Fail::invalid(
                kind_pos,
                format!(
                    "{what}: unknown type `{other}` (URDF types: revolute, continuous, \
                     prismatic, fixed, floating, planar)"
                ),
            ))
        }
    };
    let axis = match el.child("axis") {
        Some(a) => numbers::<3>(a, &what, "xyz")?.unwrap_or(([1.0, 0.0, 0.0], a.pos)),
        None => ([1.0, 0.0, 0.0], el.pos),
    };
    let limit = match el.child("limit") {
        None => None,
        Some(l) => {
            let zero = (0.0, l.pos);
            Some(RawLimit {
                pos: l.pos,
                lower: opt_number(l, &what, "lower")?.unwrap_or(zero),
                upper: opt_number(l, &what, "upper")?.unwrap_or(zero),
                velocity: req_number(l, &what, "velocity")?,
                effort: req_number(l, &what, "effort")?,
            })
        }
    };
    let mimic = match el.child("mimic") {
        None => None,
        Some(m) => {
            let factor = |attr: &str, default: f64| -> Result<f64, Fail> {
                match opt_number(m, &what, attr)? {
                    None => Ok(default),
                    Some((v, pos)) => {
                        checks::capped(v, MAX_FACTOR, pos, &format!("{what}: mimic {attr}"))
                    }
                }
            };
            Some(RawMimic {
                joint: required(m, &what, "joint")?.0.to_string(),
                pos: m.pos,
                multiplier: factor("multiplier", 1.0)?,
                offset: factor("offset", 0.0)?,
            })
        }
    };
    Ok(UrdfJoint {
        name: name.to_string(),
        pos: el.pos,
        kind,
        parent: link_ref(el, &what, "parent")?,
        child: link_ref(el, &what, "child")?,
        origin: origin(el, &what)?,
        axis,
        limit,
        mimic,
    })
}

/// Reads the links, joints and shapes of a `<robot>` element.
pub(super) fn robot(
    el: &Element,
    shapes: &mut Vec<Shape>,
    lenience: &mut Lenience,
) -> Result<Robot, Fail> {
    let (name, _) = required(el, "", "name")?;
    let named = materials(el)?;
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for child in &el.children {
        match child.name.as_str() {
            "link" => links.push(link(child, &named, shapes, lenience)?),
            "joint" => joints.push(joint(child)?),
            _ => {}
        }
    }
    Ok(Robot {
        name: name.to_string(),
        pos: el.pos,
        links,
        joints,
    })
}
