//! The clearance items of `motion!`, from parsing to expansion: `obstacle`, `collision` (a
//! shape declared for a link) and `avoid` (a link clear of an obstacle or a surface's extent,
//! or self-collision). The checks name unknown links, obstacles and phases, links without a
//! collision shape or without mass, and negative sizes or clearances.

use crate::check::{non_negative, positive, unknown, Errors, Names};
use crate::model::{Name, Num, Spec, Vec3};
use crate::parse::{ident_or_str, kw, name_list, num, opt_kw, vec3};
use mcmotion_core::model::{Geometry, ShapeRole};
use mcmotion_core::Model;
use proc_macro2::{Span, TokenStream};
use quote::quote;
use syn::parse::ParseStream;
use syn::{parenthesized, Result, Token};

/// `obstacle NAME at (x, y, z) [rpy (r, p, y)] size (lx, ly, lz)`.
#[derive(Clone, Debug)]
pub struct Obstacle {
    /// Name.
    pub name: Name,
    /// Centre in the world.
    pub xyz: Vec3,
    /// Orientation (zero when absent).
    pub rpy: Option<Vec3>,
    /// Edge lengths.
    pub size: Vec3,
}

/// The primitive of a `collision` item.
#[derive(Clone, Debug)]
pub enum Shape {
    /// `sphere(r)`.
    Sphere(Num),
    /// `capsule(r, length)` along the shape frame's z axis.
    Capsule(Num, Num),
    /// `cylinder(r, length)`, covered as the capsule that encloses it.
    Cylinder(Num, Num),
    /// `box(lx, ly, lz)`.
    Box(Vec3),
}

/// `collision LINK: SHAPE [at (x, y, z)] [rpy (r, p, y)]`.
#[derive(Clone, Debug)]
pub struct Collision {
    /// The link.
    pub link: Name,
    /// What it is.
    pub shape: Shape,
    /// Shape frame in the link frame.
    pub at: Option<Vec3>,
    /// See `at`.
    pub rpy: Option<Vec3>,
}

/// An `avoid` item.
#[derive(Clone, Debug)]
pub enum Avoid {
    /// `avoid LINK with OBSTACLE|SURFACE min NUM [during [..]]`.
    With {
        /// The link.
        link: Name,
        /// Obstacle or surface (with an extent).
        other: Name,
        /// Clearance (m).
        min: Num,
        /// Phases (all when absent).
        during: Option<Vec<Name>>,
    },
    /// `avoid self [min NUM] [pairs [(a, b), ..]] [except [(a, b), ..]] [during [..]]`.
    Itself {
        /// Clearance (the runtime default when absent).
        min: Option<Num>,
        /// Link pairs (every non-adjacent pair with shapes when absent).
        pairs: Option<Vec<(Name, Name)>>,
        /// Pairs left out.
        except: Vec<(Name, Name)>,
        /// Phases (all when absent).
        during: Option<Vec<Name>>,
    },
}

/// Parses the rest of an `obstacle` item.
pub fn obstacle(input: ParseStream) -> Result<Obstacle> {
    let name = ident_or_str(input, "an obstacle name")?;
    kw(input, "at", "and the obstacle's centre `(x, y, z)`")?;
    let xyz = vec3(input)?;
    let rpy = opt_kw(input, "rpy")?.map(|_| vec3(input)).transpose()?;
    kw(
        input,
        "size",
        "and the obstacle's edge lengths `(lx, ly, lz)`",
    )?;
    let size = vec3(input)?;
    Ok(Obstacle {
        name,
        xyz,
        rpy,
        size,
    })
}

/// `(a, b)` numbers of a shape.
fn two(input: ParseStream, what: &str) -> Result<(Num, Num)> {
    let content;
    parenthesized!(content in input);
    let a = num(&content)?;
    content
        .parse::<Token![,]>()
        .map_err(|_| content.error(format!("expected `{what}`")))?;
    let b = num(&content)?;
    if !content.is_empty() {
        return Err(content.error(format!("expected `{what}`")));
    }
    Ok((a, b))
}

/// Parses the rest of a `collision` item.
pub fn collision(input: ParseStream) -> Result<Collision> {
    let link = ident_or_str(input, "a link name")?;
    input.parse::<Token![:]>()?;
    let kind = input.call(<syn::Ident as syn::ext::IdentExt>::parse_any).map_err(|_| {
        input.error("expected a shape: `sphere(r)`, `capsule(r, length)`, `cylinder(r, length)` or `box(lx, ly, lz)`")
    })?;
    let shape = match kind.to_string().as_str() {
        "sphere" => {
            let content;
            parenthesized!(content in input);
            let r = num(&content)?;
            if !content.is_empty() {
                return Err(content.error("expected `sphere(r)`"));
            }
            Shape::Sphere(r)
        }
        "capsule" => {
            let (r, l) = two(input, "capsule(r, length)")?;
            Shape::Capsule(r, l)
        }
        "cylinder" => {
            let (r, l) = two(input, "cylinder(r, length)")?;
            Shape::Cylinder(r, l)
        }
        "box" => Shape::Box(vec3(input)?),
        other => {
            return Err(syn::Error::new(
                kind.span(),
                format!(
                    "unknown shape `{other}`: expected `sphere`, `capsule`, `cylinder` or `box`"
                ),
            ))
        }
    };
    let at = opt_kw(input, "at")?.map(|_| vec3(input)).transpose()?;
    let rpy = opt_kw(input, "rpy")?.map(|_| vec3(input)).transpose()?;
    Ok(Collision {
        link,
        shape,
        at,
        rpy,
    })
}

/// `[(a, b), ...]`.
fn pair_list(input: ParseStream) -> Result<Vec<(Name, Name)>> {
    if !input.peek(syn::token::Bracket) {
        return Err(input.error("expected `[(link, link), ...]`"));
    }
    let content;
    syn::bracketed!(content in input);
    let mut out = Vec::new();
    while !content.is_empty() {
        let inner;
        parenthesized!(inner in content);
        let a = ident_or_str(&inner, "a link name")?;
        inner.parse::<Token![,]>()?;
        let b = ident_or_str(&inner, "a link name")?;
        out.push((a, b));
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok(out)
}

fn during(input: ParseStream) -> Result<Option<Vec<Name>>> {
    opt_kw(input, "during")?
        .map(|_| name_list(input, "phase").map(|l| l.0))
        .transpose()
}

/// Parses the rest of an `avoid` item.
pub fn avoid(input: ParseStream) -> Result<Avoid> {
    if opt_kw(input, "self")?.is_some() {
        let min = opt_kw(input, "min")?.map(|_| num(input)).transpose()?;
        let pairs = opt_kw(input, "pairs")?
            .map(|_| pair_list(input))
            .transpose()?;
        let except = match opt_kw(input, "except")? {
            Some(_) => pair_list(input)?,
            None => vec![],
        };
        return Ok(Avoid::Itself {
            min,
            pairs,
            except,
            during: during(input)?,
        });
    }
    let link = ident_or_str(input, "a link name (or `self`)")?;
    kw(
        input,
        "with",
        "and the obstacle or surface to keep clear of",
    )?;
    let other = ident_or_str(input, "an obstacle or surface name")?;
    kw(input, "min", "and the clearance (`min 0.02`)")?;
    let min = num(input)?;
    Ok(Avoid::With {
        link,
        other,
        min,
        during: during(input)?,
    })
}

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

fn string(s: &str) -> TokenStream {
    quote!(::std::string::String::from(#s))
}

fn expr(n: &Num) -> TokenStream {
    crate::expand::num(n)
}

fn v3(v: &Option<Vec3>) -> TokenStream {
    crate::expand::vec3_or_zero(v)
}

fn pairs(list: &[(Name, Name)]) -> TokenStream {
    let items = list.iter().map(|(a, b)| {
        let (a, b) = (string(&a.value), string(&b.value));
        quote!((#a, #b))
    });
    quote!(::std::vec![#(#items),*])
}

/// The builder calls of the clearance items on the problem `p`, in this order: obstacles,
/// collision shapes, then the `avoid` constraints.
pub fn expand(spec: &Spec, p: &proc_macro2::Ident) -> Vec<TokenStream> {
    let mut out = Vec::new();
    for o in &spec.obstacles {
        let name = &o.name.value;
        let (xyz, rpy, size) = (
            v3(&Some(o.xyz.clone())),
            v3(&o.rpy),
            v3(&Some(o.size.clone())),
        );
        out.push(
            quote!(#p.obstacle(::mcmotion::problem::Obstacle::new(#name, #xyz, #rpy, #size));),
        );
    }
    let g = quote!(::mcmotion::core::model::Geometry);
    for c in &spec.collisions {
        let link = string(&c.link.value);
        let geometry = match &c.shape {
            Shape::Sphere(r) => {
                let r = expr(r);
                quote!(#g::Sphere { radius: #r })
            }
            Shape::Capsule(r, l) => {
                let (r, l) = (expr(r), expr(l));
                quote!(#g::Capsule { radius: #r, length: #l })
            }
            Shape::Cylinder(r, l) => {
                let (r, l) = (expr(r), expr(l));
                quote!(#g::Cylinder { radius: #r, length: #l })
            }
            Shape::Box(s) => {
                let s = v3(&Some(s.clone()));
                quote!(#g::Box { size: #s })
            }
        };
        let (at, rpy) = (v3(&c.at), v3(&c.rpy));
        out.push(quote!(#p.collision(::mcmotion::problem::CollisionShape {
            link: #link,
            geometry: #geometry,
            origin: ::mcmotion::core::Placement::from_xyz_rpy(#at, #rpy),
        });));
    }
    let cs = quote!(::mcmotion::problem::ConstraintSpec);
    for a in &spec.avoids {
        let c = match a {
            Avoid::With {
                link,
                other,
                min,
                during,
            } => {
                let (link, with, min) = (string(&link.value), string(&other.value), expr(min));
                let scope = crate::expand::scope(during);
                quote!(#cs::Avoid { link: #link, with: #with, min: #min, scope: #scope })
            }
            Avoid::Itself {
                min,
                pairs: chosen,
                except,
                during,
            } => {
                let min = min
                    .as_ref()
                    .map_or_else(|| quote!(::mcmotion::problem::SELF_CLEARANCE), expr);
                let chosen = match chosen {
                    Some(list) => {
                        let l = pairs(list);
                        quote!(::std::option::Option::Some(#l))
                    }
                    None => quote!(::std::option::Option::None),
                };
                let (except, scope) = (pairs(except), crate::expand::scope(during));
                quote!(#cs::AvoidSelf { min: #min, pairs: #chosen, except: #except, scope: #scope })
            }
        };
        out.push(quote!(#p.constrain(#c);));
    }
    out
}
