//! Parsing the clearance items (`obstacle`, `collision`, `avoid`) into
//! [`crate::model::clearance`].

use super::{ident_or_str, kw, name_list, num, opt_kw, vec3};
use crate::model::clearance::{Avoid, Collision, Obstacle, Shape};
use crate::model::{Name, Num};
use syn::parse::ParseStream;
use syn::{parenthesized, Result, Token};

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
