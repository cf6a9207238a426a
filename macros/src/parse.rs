//! `syn` parsing of the `motion!` grammar into [`crate::model::Spec`].
//!
//! Every item starts with a keyword and ends with `;`. Keywords are plain identifiers compared
//! by text, so names such as `ground` or `stand` never clash with them.

mod clearance;

use crate::model::*;
use mcmotion_core::vocabulary::{PoseComponent, WrenchComponent};
use proc_macro2::Span;
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream};
use syn::{braced, bracketed, parenthesized, Ident, LitFloat, LitInt, LitStr, Result, Token};

/// The item keywords, for "expected one of" messages.
pub const ITEMS: &[&str] = &[
    "name",
    "robot",
    "lock",
    "without",
    "surface",
    "contact",
    "phase",
    "constraint",
    "obstacle",
    "collision",
    "avoid",
    "cost",
    "options",
    "solver",
    "initial",
];

/// Cost keys.
pub const COST_KEYS: &[&str] = &["time", "torque", "jerk"];
/// Option keys.
pub const OPTION_KEYS: &[&str] = &[
    "order",
    "ne",
    "contact_tolerance",
    "flight_tolerance",
    "drift",
    "enclosure",
    "position_limits",
    "velocity_limits",
    "torque_limits",
    "beta",
    "verifier_samples",
    "hessian",
    "friction",
    "contact_rows",
    "working_set",
    "refine",
    "project_start",
    "force_continuity",
];

fn one_of(list: &[&str]) -> String {
    list.iter()
        .map(|k| format!("`{k}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Whether the next token is the identifier `kw`.
fn peek_kw(input: ParseStream, kw: &str) -> bool {
    input.fork().call(Ident::parse_any).is_ok_and(|i| i == kw)
}

/// Consumes the identifier `kw` or fails with "expected `kw`" (and what `ctx` is).
pub(crate) fn kw(input: ParseStream, kw: &str, ctx: &str) -> Result<Span> {
    match input.fork().call(Ident::parse_any) {
        Ok(i) if i == kw => Ok(input.call(Ident::parse_any)?.span()),
        _ => Err(input.error(format!("expected `{kw}` {ctx}"))),
    }
}

/// Consumes `kw` if it is next.
pub(crate) fn opt_kw(input: ParseStream, kw: &str) -> Result<Option<Span>> {
    if peek_kw(input, kw) {
        Ok(Some(input.call(Ident::parse_any)?.span()))
    } else {
        Ok(None)
    }
}

/// An identifier (keywords allowed) or a string literal.
pub(crate) fn ident_or_str(input: ParseStream, what: &str) -> Result<Name> {
    if input.peek(LitStr) {
        let s: LitStr = input.parse()?;
        Ok(Name {
            value: s.value(),
            span: s.span(),
        })
    } else if input.peek(Ident::peek_any) {
        let i = input.call(Ident::parse_any)?;
        Ok(Name {
            value: i.to_string(),
            span: i.span(),
        })
    } else {
        Err(input.error(format!(
            "expected {what} (an identifier or a string literal)"
        )))
    }
}

fn starts_num(input: ParseStream) -> bool {
    input.peek(LitFloat)
        || input.peek(LitInt)
        || input.peek(Token![-])
        || input.peek(syn::token::Brace)
}

fn check_suffix(suffix: &str, span: Span) -> Result<()> {
    if suffix.is_empty() || suffix == "f64" || suffix == "f32" {
        Ok(())
    } else {
        Err(syn::Error::new(
            span,
            format!("unexpected suffix `{suffix}` on a number (write `0.8 s`, with a space, for seconds)"),
        ))
    }
}

/// `1.0`, `-2`, `1e-6` or `{ expr }`.
pub(crate) fn num(input: ParseStream) -> Result<Num> {
    if input.peek(syn::token::Brace) {
        let content;
        braced!(content in input);
        let e: syn::Expr = content.parse()?;
        return Ok(Num::Expr(Box::new(e)));
    }
    let minus: Option<Token![-]> = input.parse()?;
    let (value, end) = if input.peek(LitFloat) {
        let l: LitFloat = input.parse()?;
        check_suffix(l.suffix(), l.span())?;
        (l.base10_parse::<f64>()?, l.span())
    } else if input.peek(LitInt) {
        let l: LitInt = input.parse()?;
        check_suffix(l.suffix(), l.span())?;
        (
            l.base10_digits().parse::<f64>().unwrap_or(f64::NAN),
            l.span(),
        )
    } else {
        return Err(input.error("expected a number (a literal such as `0.5`, or `{ expression }`)"));
    };
    let start = minus.map_or(end, |m| m.span);
    Ok(Num::Lit {
        value: if minus.is_some() { -value } else { value },
        span: Sp(start, end),
    })
}

/// A non-negative integer literal.
fn count(input: ParseStream, what: &str) -> Result<(usize, Span)> {
    if !input.peek(LitInt) {
        return Err(input.error(format!("expected {what} (an integer literal)")));
    }
    let l: LitInt = input.parse()?;
    Ok((l.base10_parse::<usize>()?, l.span()))
}

/// `lo..hi`, `lo..`, `..hi` or `..`, with `lo` already parsed (or absent).
fn range_after(input: ParseStream, lo: Option<Num>) -> Result<Range> {
    let dots: Token![..] = input.parse()?;
    if input.peek(Token![=]) {
        return Err(input
            .error("a range in `motion!` is closed: write `lo..hi` (it means lo <= value <= hi)"));
    }
    let hi = if starts_num(input) {
        Some(num(input)?)
    } else {
        None
    };
    let first = lo
        .as_ref()
        .map_or(Sp(dots.spans[0], dots.spans[1]), Num::span);
    let last = hi
        .as_ref()
        .map_or(Sp(dots.spans[0], dots.spans[1]), Num::span);
    Ok(Range {
        lo,
        hi,
        span: first.to(last),
    })
}

fn range(input: ParseStream) -> Result<Range> {
    let lo = if input.peek(Token![..]) {
        None
    } else {
        Some(num(input)?)
    };
    if !input.peek(Token![..]) {
        return Err(input.error("expected `..` (a range is written `lo..hi`)"));
    }
    range_after(input, lo)
}

/// `(a, b, c)`.
pub(crate) fn vec3(input: ParseStream) -> Result<Vec3> {
    if !input.peek(syn::token::Paren) {
        return Err(input.error("expected `(x, y, z)`"));
    }
    let content;
    let paren = parenthesized!(content in input);
    let span = paren.span.join();
    let mut items = Vec::new();
    while !content.is_empty() {
        items.push(num(&content)?);
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    let items: [Num; 3] = items.try_into().map_err(|v: Vec<Num>| {
        syn::Error::new(
            span,
            format!("expected 3 numbers `(x, y, z)`, found {}", v.len()),
        )
    })?;
    Ok(Vec3 { items, span })
}

/// A comma-separated list of names in brackets.
pub(crate) fn name_list(input: ParseStream, what: &str) -> Result<(Vec<Name>, Span)> {
    if !input.peek(syn::token::Bracket) {
        return Err(input.error(format!("expected `[{what}, ...]`")));
    }
    let content;
    let b = bracketed!(content in input);
    let mut v = Vec::new();
    while !content.is_empty() {
        v.push(ident_or_str(&content, what)?);
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok((v, b.span.join()))
}

/// `{ key: value, ... }` with a value parser per key.
fn map<F>(input: ParseStream, what: &str, mut entry: F) -> Result<Span>
where
    F: FnMut(Name, ParseStream) -> Result<()>,
{
    if !input.peek(syn::token::Brace) {
        return Err(input.error(format!("expected `{{ {what} }}`")));
    }
    let content;
    let b = braced!(content in input);
    while !content.is_empty() {
        let key = ident_or_str(&content, "a key")?;
        content.parse::<Token![:]>()?;
        entry(key, &content)?;
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok(b.span.join())
}

fn dof_values(input: ParseStream) -> Result<Vec<(Name, Num)>> {
    let mut v = Vec::new();
    map(input, "dof: value, ...", |k, c| {
        v.push((k, num(c)?));
        Ok(())
    })?;
    Ok(v)
}

fn semi(input: ParseStream, item: &str) -> Result<()> {
    if input.peek(Token![;]) {
        input.parse::<Token![;]>()?;
        Ok(())
    } else {
        Err(input.error(format!("expected `;` at the end of the `{item}` item")))
    }
}

fn robot(input: ParseStream) -> Result<Robot> {
    if !input.peek(LitStr) {
        return Err(input
            .error("expected the URDF path as a string literal: `robot \"path/to/robot.urdf\"`"));
    }
    let path: LitStr = input.parse()?;
    let base = if opt_kw(input, "with")?.is_some() {
        let b = input.call(Ident::parse_any)?;
        match b.to_string().as_str() {
            "free_flyer" => Base::FreeFlyer,
            "fixed_base" => Base::Fixed,
            _ => {
                return Err(syn::Error::new(
                    b.span(),
                    "expected `free_flyer` or `fixed_base`",
                ))
            }
        }
    } else {
        Base::FreeFlyer
    };
    Ok(Robot { path, base })
}

fn surface(input: ParseStream) -> Result<Surface> {
    let name = ident_or_str(input, "a surface name")?;
    kw(input, "at", "and the surface origin `(x, y, z)`")?;
    let xyz = vec3(input)?;
    let rpy = if opt_kw(input, "rpy")?.is_some() {
        Some(vec3(input)?)
    } else {
        None
    };
    kw(input, "friction", "and the friction coefficient")?;
    let friction = num(input)?;
    let extent = if opt_kw(input, "extent")?.is_some() {
        Some(vec3(input)?)
    } else {
        None
    };
    Ok(Surface {
        name,
        xyz,
        rpy,
        friction,
        extent,
    })
}

fn points(input: ParseStream) -> Result<Points> {
    if opt_kw(input, "rectangle")?.is_some() {
        let content;
        parenthesized!(content in input);
        let lx = num(&content)?;
        content.parse::<Token![,]>()?;
        let ly = num(&content)?;
        if !content.is_empty() {
            return Err(content.error("expected `rectangle(lx, ly)`"));
        }
        let centre = if opt_kw(input, "centred")?.is_some() {
            Some(vec3(input)?)
        } else {
            None
        };
        Ok(Points::Rectangle { lx, ly, centre })
    } else if input.peek(syn::token::Bracket) {
        let content;
        let b = bracketed!(content in input);
        let mut v = Vec::new();
        while !content.is_empty() {
            v.push(vec3(&content)?);
            if content.is_empty() {
                break;
            }
            content.parse::<Token![,]>()?;
        }
        Ok(Points::List(v, b.span.join()))
    } else {
        Err(input.error("expected `rectangle(lx, ly)` or a list `[(x, y, z), ...]`"))
    }
}

fn contact(input: ParseStream) -> Result<Contact> {
    let name = ident_or_str(input, "a contact name")?;
    input.parse::<Token![:]>()?;
    let frame = ident_or_str(input, "the robot frame (a URDF link or joint)")?;
    kw(input, "on", "and the surface the contact is on")?;
    let surface = ident_or_str(input, "a surface name")?;
    input.parse::<Token![,]>()?;
    kw(input, "points", "and the contact points")?;
    let points = points(input)?;
    let mut targets = Vec::new();
    let mut friction = None;
    while input.peek(Token![,]) {
        input.parse::<Token![,]>()?;
        let clause = input.call(Ident::parse_any).map_err(|_| {
            input.error("expected `at`, `rpy`, `friction` or a pose component (`x`, `y`, `z`, `roll`, `pitch`, `yaw`)")
        })?;
        let c = clause.to_string();
        match c.as_str() {
            "at" => targets.push(Target::At(vec3(input)?)),
            "rpy" => targets.push(Target::Rpy(vec3(input)?)),
            "friction" => friction = Some(num(input)?),
            _ => {
                let Some(k) = PoseComponent::from_name(&c).map(PoseComponent::index) else {
                    return Err(syn::Error::new(
                        clause.span(),
                        format!("unknown contact clause `{c}`: expected `at`, `rpy`, `friction` or a pose component (`x`, `y`, `z`, `roll`, `pitch`, `yaw`)"),
                    ));
                };
                if input.peek(Token![=]) {
                    input.parse::<Token![=]>()?;
                    targets.push(Target::Fixed(k, clause.span(), num(input)?));
                } else if opt_kw(input, "free")?.is_some() {
                    let r = if input.peek(syn::token::Paren) {
                        let content;
                        parenthesized!(content in input);
                        let r = range(&content)?;
                        if !content.is_empty() {
                            return Err(content.error("expected `)`"));
                        }
                        Some(r)
                    } else {
                        None
                    };
                    targets.push(Target::Free(k, clause.span(), r));
                } else {
                    return Err(
                        input.error(format!("expected `{c} = value` or `{c} free(lo..hi)`"))
                    );
                }
            }
        }
    }
    Ok(Contact {
        name,
        frame,
        surface,
        points,
        targets,
        friction,
    })
}

fn phase(input: ParseStream) -> Result<Phase> {
    let name = ident_or_str(input, "a phase name")?;
    input.parse::<Token![:]>()?;
    let duration = if input.peek(Token![..]) {
        Duration::Free(range_after(input, None)?)
    } else {
        let lo = num(input)?;
        if input.peek(Token![..]) {
            Duration::Free(range_after(input, Some(lo))?)
        } else {
            Duration::Fixed(lo)
        }
    };
    kw(input, "s", "(seconds) after the duration")?;
    input.parse::<Token![,]>()?;
    // `N intervals,` may be left out: mcmotion then chooses the count.
    let intervals = if input.peek(syn::LitInt) {
        let n = count(input, "the number of intervals")?;
        kw(input, "intervals", "after the number of intervals")?;
        input.parse::<Token![,]>()?;
        Some(n)
    } else {
        None
    };
    kw(
        input,
        "contacts",
        "and the active contacts `[a, b]` (or `unchanged`)",
    )?;
    let contacts = if let Some(s) = opt_kw(input, "unchanged")? {
        PhaseContacts::Unchanged(s)
    } else {
        let (v, s) = name_list(input, "contact")?;
        PhaseContacts::List(v, s)
    };
    Ok(Phase {
        name,
        duration,
        intervals,
        contacts,
    })
}

fn axis(input: ParseStream, names: &[&str], what: &str) -> Result<(usize, Span)> {
    input.parse::<Token![.]>()?;
    let i = input.call(Ident::parse_any)?;
    let s = i.to_string();
    match names.iter().position(|n| *n == s) {
        Some(k) => Ok((k, i.span())),
        None => Err(syn::Error::new(
            i.span(),
            format!("unknown {what} `{s}`: expected one of {}", one_of(names)),
        )),
    }
}

fn instant(input: ParseStream) -> Result<Instant> {
    kw(input, "at", "(`at start of PHASE` or `at end of PHASE`)")?;
    let w = input.call(Ident::parse_any)?;
    let end = match w.to_string().as_str() {
        "start" => false,
        "end" => true,
        _ => return Err(syn::Error::new(w.span(), "expected `start` or `end`")),
    };
    kw(input, "of", "(`at start of PHASE`)")?;
    let phase = ident_or_str(input, "a phase name")?;
    Ok(Instant { end, phase })
}

/// `in lo..hi | >= v | <= v` then `[during [P, ...]]`.
fn bound_tail(input: ParseStream) -> Result<(Range, Option<Vec<Name>>)> {
    let range = if opt_kw(input, "in")?.is_some() {
        range(input)?
    } else if input.peek(Token![>=]) {
        input.parse::<Token![>=]>()?;
        let v = num(input)?;
        Range {
            span: v.span(),
            lo: Some(v),
            hi: None,
        }
    } else if input.peek(Token![<=]) {
        input.parse::<Token![<=]>()?;
        let v = num(input)?;
        Range {
            span: v.span(),
            lo: None,
            hi: Some(v),
        }
    } else {
        return Err(input.error(
            "expected `in lo..hi`, `>= value`, `<= value` or `at start|end of PHASE = value`",
        ));
    };
    let during = if opt_kw(input, "during")?.is_some() {
        Some(name_list(input, "phase")?.0)
    } else {
        None
    };
    Ok((range, during))
}

// Why long: one arm per constraint form of the DSL.
fn constraint(input: ParseStream) -> Result<Constraint> {
    let head = input.call(Ident::parse_any).map_err(|_| {
        input.error("expected `rest`, `posture`, `base_wrench`, `com`, `frame`, `dof` or `custom`")
    })?;
    let h = head.to_string();
    let start = head.span();
    let (quantity, q_end) = match h.as_str() {
        "rest" => return Ok(Constraint::Rest(instant(input)?)),
        "custom" => {
            let path = input.call(syn::Path::parse_mod_style).map_err(|e| {
                syn::Error::new(
                    e.span(),
                    "expected the path of a function registered with `#[mcmotion::constraint]`",
                )
            })?;
            let (range, during) = bound_tail(input)?;
            return Ok(Constraint::Custom {
                path,
                range,
                during,
            });
        }
        "posture" => {
            let at = instant(input)?;
            return Ok(Constraint::Posture(at, dof_values(input)?));
        }
        "base_wrench" => {
            let (k, s) = axis(input, &WrenchComponent::KEYWORDS, "base-wrench component")?;
            (Quantity::BaseWrench(k), s)
        }
        "com" => {
            let (k, s) = axis(input, &PoseComponent::NAMES[..3], "centre-of-mass axis")?;
            (Quantity::Com(k), s)
        }
        "frame" => {
            let f = ident_or_str(input, "a robot frame")?;
            if !input.peek(Token![.]) {
                // `frame F at end of P = (x, _, z)`
                let at = instant(input)?;
                input.parse::<Token![=]>()?;
                let content;
                let paren = parenthesized!(content in input);
                let mut pos: Vec<Option<Num>> = Vec::new();
                while !content.is_empty() {
                    if content.peek(Token![_]) {
                        content.parse::<Token![_]>()?;
                        pos.push(None);
                    } else {
                        pos.push(Some(num(&content)?));
                    }
                    if content.is_empty() {
                        break;
                    }
                    content.parse::<Token![,]>()?;
                }
                let pos: [Option<Num>; 3] = pos.try_into().map_err(|_| {
                    syn::Error::new(
                        paren.span.join(),
                        "expected `(x, y, z)`, with `_` for a free component",
                    )
                })?;
                return Ok(Constraint::FrameAt(at, f, pos));
            }
            let (k, s) = axis(input, &PoseComponent::NAMES, "frame component")?;
            if k < 3 {
                (Quantity::FramePosition(f, k), s)
            } else {
                (Quantity::FrameOrientation(f, k - 3), s)
            }
        }
        "dof" => {
            let d = ident_or_str(input, "a dof name")?;
            let s = d.span;
            (Quantity::Dof(d), s)
        }
        _ => {
            return Err(syn::Error::new(
                start,
                format!("unknown constraint `{h}`: expected `rest`, `posture`, `base_wrench`, `com`, `frame`, `dof` or `custom`"),
            ))
        }
    };
    let quantity_span = Sp(start, q_end);
    if peek_kw(input, "at") {
        let at = instant(input)?;
        input.parse::<Token![=]>()?;
        let v = num(input)?;
        return match quantity {
            Quantity::FramePosition(f, k) => {
                let mut pos = [None, None, None];
                pos[k] = Some(v);
                Ok(Constraint::FrameAt(at, f, pos))
            }
            Quantity::Dof(d) => Ok(Constraint::DofAt(at, d, v)),
            _ => Err(quantity_span.error(
                "only a frame position (`frame F.z`) or a dof (`dof J`) can be fixed at an instant",
            )),
        };
    }
    let (range, during) = bound_tail(input)?;
    Ok(Constraint::Bound {
        quantity,
        quantity_span,
        range,
        during,
    })
}

fn cost(input: ParseStream) -> Result<Cost> {
    let mut c = Cost::default();
    map(input, "time: a, torque: b, jerk: c", |k, v| {
        let slot = match k.value.as_str() {
            "time" => &mut c.time,
            "torque" => &mut c.torque,
            "jerk" => &mut c.jerk,
            other => {
                return Err(syn::Error::new(
                    k.span,
                    format!(
                        "unknown cost term `{other}`: expected one of {}",
                        one_of(COST_KEYS)
                    ),
                ))
            }
        };
        if slot.is_some() {
            return Err(syn::Error::new(
                k.span,
                format!("cost term `{}` is given twice", k.value),
            ));
        }
        *slot = Some(num(v)?);
        Ok(())
    })?;
    Ok(c)
}

fn boolean(input: ParseStream) -> Result<bool> {
    let b: syn::LitBool = input
        .parse()
        .map_err(|_| input.error("expected `true` or `false`"))?;
    Ok(b.value)
}

// Why long: one arm per option key of `options { }`, the table a spec is checked
// against.
fn options(input: ParseStream) -> Result<Options> {
    let mut o = Options::default();
    let mut seen: Vec<String> = Vec::new();
    map(input, "key: value, ...", |k, v| {
        if seen.contains(&k.value) {
            return Err(syn::Error::new(
                k.span,
                format!("option `{}` is given twice", k.value),
            ));
        }
        seen.push(k.value.clone());
        match k.value.as_str() {
            "order" => o.order = Some(count(v, "the Taylor order")?),
            "ne" => o.ne = Some(count(v, "the number of contact coefficients")?),
            "contact_tolerance" => o.contact_tolerance = Some(num(v)?),
            "flight_tolerance" => o.flight_tolerance = Some(num(v)?),
            "drift" => o.drift = Some(num(v)?),
            "verifier_samples" => o.verifier_samples = Some(count(v, "the number of samples")?),
            "refine" => o.refine = Some(count(v, "the number of refinement rounds")?),
            "position_limits" => o.position_limits = Some(boolean(v)?),
            "velocity_limits" => o.velocity_limits = Some(boolean(v)?),
            "torque_limits" => o.torque_limits = Some(boolean(v)?),
            "project_start" => o.project_start = Some(boolean(v)?),
            "force_continuity" => o.force_continuity = Some(boolean(v)?),
            "enclosure" => {
                let i = v.call(Ident::parse_any)?;
                o.enclosure = Some(match i.to_string().as_str() {
                    "bernstein" => Enclosure::Bernstein,
                    "extrema" => Enclosure::Extrema,
                    "grid" => {
                        let content;
                        parenthesized!(content in v);
                        let (n, s) = count(&content, "the number of grid samples")?;
                        Enclosure::Grid(n, s)
                    }
                    _ => {
                        return Err(syn::Error::new(
                            i.span(),
                            "expected `bernstein`, `extrema` or `grid(k)`",
                        ))
                    }
                });
            }
            "hessian" => {
                let i = v.call(Ident::parse_any)?;
                o.hessian = Some(match i.to_string().as_str() {
                    "exact" => Hessian::Exact,
                    "single" => Hessian::Single,
                    "limited_memory" => Hessian::LimitedMemory,
                    _ => {
                        return Err(syn::Error::new(
                            i.span(),
                            "expected `exact`, `single` or `limited_memory`",
                        ))
                    }
                });
            }
            "friction" => {
                let i = v.call(Ident::parse_any)?;
                o.friction = Some(match i.to_string().as_str() {
                    "cone" => Friction::Cone,
                    "pyramid" => Friction::Pyramid,
                    _ => return Err(syn::Error::new(i.span(), "expected `cone` or `pyramid`")),
                });
            }
            "contact_rows" => {
                let i = v.call(Ident::parse_any)?;
                o.contact_rows = Some(match i.to_string().as_str() {
                    "knots" if v.peek(syn::token::Paren) => {
                        return Err(syn::Error::new(
                            i.span(),
                            "`knots` takes no band: the contact points' drift is the option \
                             `drift: NUM` (m)",
                        ))
                    }
                    "knots" => ContactRows::Knots,
                    "coefficients" => ContactRows::Coefficients,
                    _ => {
                        return Err(syn::Error::new(
                            i.span(),
                            "expected `knots` or `coefficients`",
                        ))
                    }
                });
            }
            "working_set" => {
                let i = v.call(Ident::parse_any)?;
                o.working_set = Some(match i.to_string().as_str() {
                    "off" => WorkingSet::Off,
                    "on" => WorkingSet::On,
                    _ => return Err(syn::Error::new(i.span(), "expected `off` or `on`")),
                });
            }
            "beta" => {
                let i = v.call(Ident::parse_any)?;
                o.beta = Some(match i.to_string().as_str() {
                    "fixed" => Beta::Fixed,
                    "free" => {
                        let content;
                        parenthesized!(content in v);
                        Beta::Free(range(&content)?)
                    }
                    _ => {
                        return Err(syn::Error::new(
                            i.span(),
                            "expected `fixed` or `free(lo..hi)`",
                        ))
                    }
                });
            }
            "max_iter" | "tol" | "print_level" => {
                return Err(syn::Error::new(
                    k.span,
                    format!(
                        "`{}` is a solver option: put it in `solver {{ {}: .. }}`",
                        k.value, k.value
                    ),
                ))
            }
            other => {
                let near = nearest(other, OPTION_KEYS);
                return Err(syn::Error::new(
                    k.span,
                    format!("unknown option `{other}`; nearest: {near}"),
                ));
            }
        }
        Ok(())
    })?;
    Ok(o)
}

/// The nearest names, formatted for a message.
pub fn nearest(name: &str, candidates: &[&str]) -> String {
    let near = mcmotion_core::model::nearest(name, candidates.iter().copied());
    if near.is_empty() {
        "(none)".to_string()
    } else {
        near.iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn solver(input: ParseStream) -> Result<Solver> {
    let mut entries = Vec::new();
    map(input, "ipopt_option: value, ...", |k, v| {
        let value = if v.peek(LitStr) {
            SolverValue::Str(v.parse::<LitStr>()?.value())
        } else if v.peek(LitInt) || (v.peek(Token![-]) && v.peek2(LitInt)) {
            let neg = v.parse::<Option<Token![-]>>()?.is_some();
            let i: i64 = v.parse::<LitInt>()?.base10_parse()?;
            SolverValue::Int(if neg { -i } else { i })
        } else {
            match num(v)? {
                Num::Lit { value, .. } => SolverValue::Num(value),
                Num::Expr(e) => {
                    return Err(syn::Error::new_spanned(
                        e,
                        "solver options must be literals",
                    ))
                }
            }
        };
        entries.push((k, value));
        Ok(())
    })?;
    Ok(Solver { entries })
}

fn duplicate(span: Span, item: &str) -> syn::Error {
    syn::Error::new(span, format!("`{item}` is given twice"))
}

impl Parse for Spec {
    // Why long: one arm per top-level statement of `motion!`.
    fn parse(input: ParseStream) -> Result<Self> {
        let mut spec = Spec::default();
        while !input.is_empty() {
            let head = input
                .call(Ident::parse_any)
                .map_err(|_| input.error(format!("expected an item: one of {}", one_of(ITEMS))))?;
            let h = head.to_string();
            match h.as_str() {
                "name" => {
                    if spec.name.is_some() {
                        return Err(duplicate(head.span(), "name"));
                    }
                    spec.name = Some(input.parse()?);
                }
                "robot" => {
                    if spec.robot.is_some() {
                        return Err(duplicate(head.span(), "robot"));
                    }
                    spec.robot = Some(robot(input)?);
                }
                "lock" => {
                    if spec.lock.is_some() {
                        return Err(duplicate(head.span(), "lock"));
                    }
                    let mut v = Vec::new();
                    map(input, "joint: value, ...", |k, c| {
                        v.push((k, num(c)?));
                        Ok(())
                    })?;
                    spec.lock = Some(v);
                }
                "without" => spec.without.extend(name_list(input, "joint")?.0),
                "surface" => spec.surfaces.push(surface(input)?),
                "contact" => spec.contacts.push(contact(input)?),
                "phase" => spec.phases.push(phase(input)?),
                "constraint" => spec.constraints.push(constraint(input)?),
                "obstacle" => spec.obstacles.push(clearance::obstacle(input)?),
                "collision" => spec.collisions.push(clearance::collision(input)?),
                "avoid" => spec.avoids.push(clearance::avoid(input)?),
                "cost" => {
                    if spec.cost.is_some() {
                        return Err(duplicate(head.span(), "cost"));
                    }
                    spec.cost = Some(cost(input)?);
                }
                "options" => {
                    if spec.options.is_some() {
                        return Err(duplicate(head.span(), "options"));
                    }
                    spec.options = Some(options(input)?);
                }
                "solver" => {
                    if spec.solver.is_some() {
                        return Err(duplicate(head.span(), "solver"));
                    }
                    spec.solver = Some(solver(input)?);
                }
                "initial" => {
                    if spec.initial.is_some() {
                        return Err(duplicate(head.span(), "initial"));
                    }
                    if opt_kw(input, "keyframes")?.is_some() {
                        spec.initial_keyframes = true;
                    } else {
                        kw(
                            input,
                            "posture",
                            "(`initial posture { dof: value, ... }` or `initial keyframes { ... }`)",
                        )?;
                    }
                    spec.initial = Some(dof_values(input)?);
                }
                _ => {
                    return Err(syn::Error::new(
                        head.span(),
                        format!("unknown item `{h}`: expected one of {}", one_of(ITEMS)),
                    ))
                }
            }
            semi(input, &h)?;
        }
        Ok(spec)
    }
}
