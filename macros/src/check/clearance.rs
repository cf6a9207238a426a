//! Checks of the clearance items against the URDF: unknown links, obstacles and phases,
//! links without a collision shape or without mass, negative sizes or clearances.

use super::{non_negative, positive, unknown, Errors, Names};
use crate::model::clearance::{Avoid, Shape};
use crate::model::{Name, Spec};
use mcmotion_core::model::{Geometry, ShapeRole};
use mcmotion_core::Model;
use proc_macro2::Span;

/// Whether `link` (a link frame) has a collision shape: declared in the spec, or a URDF
/// primitive; `Err` says what it lacks.
fn has_shape(spec: &Spec, model: &Model, link: &str) -> std::result::Result<(), String> {
    if spec.collisions.iter().any(|c| c.link.value == link) {
        return Ok(());
    }
    let urdf: Vec<&Geometry> = (model.shapes.iter())
        .filter(|s| s.role == ShapeRole::Collision && s.link == link)
        .map(|s| &s.geometry)
        .collect();
    let declare = format!("declare one: `collision {link}: sphere(r) at (x, y, z);`");
    if urdf.is_empty() {
        Err(format!("link `{link}` has no collision shape; {declare}"))
    } else if urdf.iter().all(|g| matches!(g, Geometry::Mesh { .. })) {
        Err(format!(
            "link `{link}` has only mesh collision shapes, which are not covered; {declare}"
        ))
    } else {
        Ok(())
    }
}

/// A link name of the model (not a joint frame).
fn link_ok(e: &mut Errors, model: &Model, n: &Name) -> bool {
    let links: Vec<&str> = (model.frames.iter().filter(|f| f.is_link))
        .map(|f| f.name.as_str())
        .collect();
    let ok = links.contains(&n.value.as_str());
    if !ok {
        e.0.push(unknown("link", n, &links));
    }
    ok
}

/// Every check of the clearance items.
// Why long: one check per rule of `avoid` and `collision`, each pointing at the user's
// span.
pub fn check(e: &mut Errors, spec: &Spec, model: &Model, names: &Names) {
    // Surfaces among themselves are checked with the surfaces.
    for (i, o) in spec.obstacles.iter().enumerate() {
        let earlier = spec.obstacles[..i].iter().map(|p| &p.name);
        if (earlier.chain(spec.surfaces.iter().map(|s| &s.name))).any(|n| n.value == o.name.value) {
            e.at(
                o.name.span,
                format!("duplicate obstacle or surface `{}`", o.name.value),
            );
        }
    }
    for o in &spec.obstacles {
        for n in &o.size.items {
            positive(e, n, "an obstacle size");
        }
    }
    for c in &spec.collisions {
        if !link_ok(e, model, &c.link) {
            continue;
        }
        let body = model.frames[model.frame_id(&c.link.value).expect("a link")].body;
        if model.inertia(body).mass <= 0.0 {
            e.at(
                c.link.span,
                format!("link `{}` has no mass (nor does any link welded to it): a collision shape belongs on a part of the robot that moves", c.link.value),
            );
        }
        match &c.shape {
            Shape::Sphere(r) => positive(e, r, "a sphere radius"),
            Shape::Capsule(r, l) | Shape::Cylinder(r, l) => {
                positive(e, r, "a radius");
                non_negative(e, l, "a length");
            }
            Shape::Box(s) => s.items.iter().for_each(|n| positive(e, n, "a box size")),
        }
    }
    let shaped = |e: &mut Errors, n: &Name| {
        if link_ok(e, model, n) {
            if let Err(msg) = has_shape(spec, model, &n.value) {
                e.at(n.span, msg);
            }
        }
    };
    let phases = |e: &mut Errors, during: &Option<Vec<Name>>| {
        if let Some(list) = during {
            if list.is_empty() {
                e.at(Span::call_site(), "`during []` names no phase");
            }
            list.iter().for_each(|p| names.phase_ok(e, p));
        }
    };
    for a in &spec.avoids {
        match a {
            Avoid::With {
                link,
                other,
                min,
                during,
            } => {
                shaped(e, link);
                let obstacle = spec.obstacles.iter().any(|o| o.name.value == other.value);
                match spec.surfaces.iter().find(|s| s.name.value == other.value) {
                    _ if obstacle => {}
                    Some(s) if s.extent.is_none() => e.at(
                        other.span,
                        format!("surface `{}` has no extent to keep clear of; give it `extent (lx, ly, lz)` or declare an obstacle", other.value),
                    ),
                    Some(_) => {}
                    None => {
                        let all: Vec<&str> = (spec.obstacles.iter().map(|o| o.name.value.as_str()))
                            .chain(spec.surfaces.iter().map(|s| s.name.value.as_str()))
                            .collect();
                        e.0.push(unknown("obstacle or surface", other, &all));
                    }
                }
                non_negative(e, min, "a clearance");
                phases(e, during);
            }
            Avoid::Itself {
                min,
                pairs,
                except,
                during,
            } => {
                if let Some(m) = min {
                    non_negative(e, m, "a clearance");
                }
                for (a, b) in pairs.iter().flatten() {
                    shaped(e, a);
                    shaped(e, b);
                }
                for (a, b) in except {
                    link_ok(e, model, a);
                    link_ok(e, model, b);
                }
                phases(e, during);
            }
        }
    }
}
