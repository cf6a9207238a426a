//! Expansion of a checked [`Spec`] into builder calls on `mcmotion::problem::Problem`.

mod clearance;

use crate::check::Checked;
use crate::model::*;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

fn f64_tokens(v: f64) -> TokenStream {
    if v.is_infinite() {
        return if v > 0.0 {
            quote!(f64::INFINITY)
        } else {
            quote!(f64::NEG_INFINITY)
        };
    }
    let lit = Literal::f64_unsuffixed(v.abs());
    if v.is_sign_negative() {
        quote!(-#lit)
    } else {
        quote!(#lit)
    }
}

pub(crate) fn num(n: &Num) -> TokenStream {
    match n {
        Num::Lit { value, .. } => f64_tokens(*value),
        // `identity::<f64>` types the expression without a cast or conversion lint.
        Num::Expr(e) => quote!(::std::convert::identity::<f64>(#e)),
    }
}

fn opt_num(n: &Option<Num>, missing: f64) -> TokenStream {
    n.as_ref().map_or_else(|| f64_tokens(missing), num)
}

fn vec3(v: &Vec3) -> TokenStream {
    let [a, b, c] = &v.items;
    let (a, b, c) = (num(a), num(b), num(c));
    quote!([#a, #b, #c])
}

pub(crate) fn vec3_or_zero(v: &Option<Vec3>) -> TokenStream {
    v.as_ref().map_or_else(|| quote!([0.0, 0.0, 0.0]), vec3)
}

fn bounds(r: &Range) -> (TokenStream, TokenStream) {
    (
        opt_num(&r.lo, f64::NEG_INFINITY),
        opt_num(&r.hi, f64::INFINITY),
    )
}

fn usize_lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

fn string(s: &str) -> TokenStream {
    quote!(::std::string::String::from(#s))
}

fn at(i: &Instant) -> TokenStream {
    let p = string(&i.phase.value);
    if i.end {
        quote!(::mcmotion::problem::At::End(#p))
    } else {
        quote!(::mcmotion::problem::At::Start(#p))
    }
}

fn dofs(list: &[(Name, Num)]) -> TokenStream {
    let items = list.iter().map(|(n, v)| {
        let n = string(&n.value);
        let v = num(v);
        quote!((#n, #v))
    });
    quote!(::std::vec![#(#items),*])
}

fn contact(c: &Contact) -> TokenStream {
    let (name, frame, surface) = (&c.name.value, &c.frame.value, &c.surface.value);
    let points = match &c.points {
        Points::Rectangle { lx, ly, centre, .. } => {
            let (lx, ly, centre) = (num(lx), num(ly), vec3_or_zero(centre));
            quote!(::mcmotion::problem::Contact::rectangle(#centre, #lx, #ly))
        }
        Points::List(v, _) => {
            let items = v.iter().map(|p| {
                let p = vec3(p);
                quote!(::std::convert::Into::into(#p))
            });
            quote!(::std::vec![#(#items),*])
        }
    };
    let mut out = quote!(::mcmotion::problem::Contact::new(#name, #frame, #surface, #points));
    let xyz = c.targets.iter().rev().find_map(|t| match t {
        Target::At(v) => Some(v.clone()),
        _ => None,
    });
    let rpy = c.targets.iter().rev().find_map(|t| match t {
        Target::Rpy(v) => Some(v.clone()),
        _ => None,
    });
    if xyz.is_some() || rpy.is_some() {
        let (xyz, rpy) = (vec3_or_zero(&xyz), vec3_or_zero(&rpy));
        out = quote!(#out.at(#xyz, #rpy));
    }
    for t in &c.targets {
        match t {
            Target::Fixed(k, _, v) => {
                let (k, v) = (usize_lit(*k), num(v));
                out = quote!(#out.target(#k, ::mcmotion::problem::Component::Fixed(#v)));
            }
            Target::Free(k, _, r) => {
                let k = usize_lit(*k);
                let (lo, hi) = match r {
                    Some(r) => bounds(r),
                    None => (f64_tokens(f64::NEG_INFINITY), f64_tokens(f64::INFINITY)),
                };
                out = quote!(#out.target(#k, ::mcmotion::problem::Component::free(#lo, #hi)));
            }
            Target::At(_) | Target::Rpy(_) => {}
        }
    }
    if let Some(mu) = &c.friction {
        let mu = num(mu);
        out = quote!(#out.friction(#mu));
    }
    out
}

fn quantity(q: &Quantity) -> TokenStream {
    let q_ = quote!(::mcmotion::problem::Quantity);
    match q {
        Quantity::BaseWrench(k) => {
            let k = usize_lit(*k);
            quote!(#q_::BaseWrench(#k))
        }
        Quantity::Com(k) => {
            let k = usize_lit(*k);
            quote!(#q_::Com(#k))
        }
        Quantity::FramePosition(f, k) | Quantity::FrameOrientation(f, k) => {
            let f = string(&f.value);
            let k = usize_lit(*k);
            if matches!(q, Quantity::FramePosition(..)) {
                quote!(#q_::FramePosition { frame: #f, axis: #k })
            } else {
                quote!(#q_::FrameOrientation { frame: #f, axis: #k })
            }
        }
        Quantity::Dof(d) => {
            let d = string(&d.value);
            quote!(#q_::Dof(#d))
        }
    }
}

pub(crate) fn scope(during: &Option<Vec<Name>>) -> TokenStream {
    match during {
        None => quote!(::mcmotion::problem::Scope::All),
        Some(list) => {
            let names = list.iter().map(|n| string(&n.value));
            quote!(::mcmotion::problem::Scope::Phases(::std::vec![#(#names),*]))
        }
    }
}

fn constraint(c: &Constraint) -> TokenStream {
    let cs = quote!(::mcmotion::problem::ConstraintSpec);
    match c {
        Constraint::Bound {
            quantity: q,
            range,
            during,
            ..
        } => {
            let q = quantity(q);
            let (lower, upper) = bounds(range);
            let scope = scope(during);
            quote!(#cs::Bound { quantity: #q, lower: #lower, upper: #upper, scope: #scope })
        }
        Constraint::Custom {
            path,
            range,
            during,
        } => {
            let (lower, upper) = bounds(range);
            let scope = scope(during);
            quote!(#cs::Custom {
                constraint: ::std::sync::Arc::new(#path {}),
                lower: #lower,
                upper: #upper,
                scope: #scope,
            })
        }
        Constraint::Rest(i) => {
            let at = at(i);
            quote!(#cs::Rest { at: #at })
        }
        Constraint::Posture(i, list) => {
            let (at, dofs) = (at(i), dofs(list));
            quote!(#cs::Posture { at: #at, dofs: #dofs })
        }
        Constraint::DofAt(i, d, v) => {
            let (at, dofs) = (at(i), dofs(&[(d.clone(), v.clone())]));
            quote!(#cs::Posture { at: #at, dofs: #dofs })
        }
        Constraint::FrameAt(i, f, pos) => {
            let at = at(i);
            let f = string(&f.value);
            let pos = pos.iter().map(|p| match p {
                Some(v) => {
                    let v = num(v);
                    quote!(::std::option::Option::Some(#v))
                }
                None => quote!(::std::option::Option::None),
            });
            quote!(#cs::FrameAt { at: #at, frame: #f, position: [#(#pos),*] })
        }
    }
}

// Why long: one field per option key, as `parse::options` reads them.
fn options(
    cost: &Option<Cost>,
    o: &Option<Options>,
    solver: &Option<Solver>,
) -> Option<TokenStream> {
    if cost.is_none() && o.is_none() && solver.is_none() {
        return None;
    }
    let mut fields = Vec::new();
    if let Some(s) = solver {
        let ov = quote!(::mcmotion::solver::OptionValue);
        let entries = s.entries.iter().map(|(name, v)| {
            let name = &name.value;
            let v = match v {
                SolverValue::Int(i) => {
                    let i = i32::try_from(*i).expect("checked: in i32's range");
                    quote!(#ov::Int(#i))
                }
                SolverValue::Num(x) => {
                    let x = Literal::f64_suffixed(*x);
                    quote!(#ov::Num(#x))
                }
                SolverValue::Str(t) => quote!(#ov::Str(::std::string::String::from(#t))),
            };
            quote!((::std::string::String::from(#name), #v))
        });
        fields.push(quote!(solver: ::std::vec![#(#entries),*]));
    }
    if let Some(c) = cost {
        let mut w = Vec::new();
        for (name, v) in [("a", &c.time), ("b", &c.torque), ("c", &c.jerk)] {
            if let Some(v) = v {
                let name = Ident::new(name, Span::call_site());
                let v = num(v);
                w.push(quote!(#name: #v));
            }
        }
        let rest = (w.len() < 3).then(|| quote!(..::std::default::Default::default()));
        fields.push(quote!(cost: ::mcmotion::problem::CostWeights { #(#w,)* #rest }));
    }
    if let Some(o) = o {
        for (name, v) in [
            ("order", o.order),
            ("ne", o.ne),
            ("verifier_samples", o.verifier_samples),
            ("refine", o.refine),
        ] {
            if let Some((v, _)) = v {
                let name = Ident::new(name, Span::call_site());
                let v = usize_lit(v);
                fields.push(quote!(#name: #v));
            }
        }
        for (name, v) in [
            ("position_limits", o.position_limits),
            ("velocity_limits", o.velocity_limits),
            ("torque_limits", o.torque_limits),
            ("project_start", o.project_start),
            ("force_continuity", o.force_continuity),
        ] {
            if let Some(v) = v {
                let name = Ident::new(name, Span::call_site());
                fields.push(quote!(#name: #v));
            }
        }
        if let Some(t) = &o.contact_tolerance {
            let t = num(t);
            fields.push(quote!(contact_tolerance: #t));
        }
        if let Some(t) = &o.flight_tolerance {
            let t = num(t);
            fields.push(quote!(flight_tolerance: ::core::option::Option::Some(#t)));
        }
        if let Some(d) = &o.drift {
            let d = num(d);
            fields.push(quote!(drift: #d));
        }
        if let Some(enc) = &o.enclosure {
            let e = quote!(::mcmotion::enclosure::Enclosure);
            let v = match enc {
                Enclosure::Bernstein => quote!(#e::Bernstein),
                Enclosure::Extrema => quote!(#e::Extrema),
                Enclosure::Grid(k, _) => {
                    let k = usize_lit(*k);
                    quote!(#e::Grid(#k))
                }
            };
            fields.push(quote!(enclosure: #v));
        }
        if let Some(h) = o.hessian {
            let hs = quote!(::mcmotion::problem::Hessian);
            let v = match h {
                Hessian::Exact => quote!(#hs::Exact),
                Hessian::Single => quote!(#hs::Single),
                Hessian::LimitedMemory => quote!(#hs::LimitedMemory),
            };
            fields.push(quote!(hessian: #v));
        }
        if let Some(f) = o.friction {
            let fs = quote!(::mcmotion::problem::Friction);
            let v = match f {
                Friction::Cone => quote!(#fs::Cone),
                Friction::Pyramid => quote!(#fs::Pyramid),
            };
            fields.push(quote!(friction: #v));
        }
        if let Some(c) = &o.contact_rows {
            let cs = quote!(::mcmotion::problem::ContactRows);
            let v = match c {
                ContactRows::Knots => quote!(#cs::Knots),
                ContactRows::Coefficients => quote!(#cs::Coefficients),
            };
            fields.push(quote!(contact_rows: #v));
        }
        if let Some(w) = o.working_set {
            let ws = quote!(::mcmotion::problem::WorkingSet);
            let v = match w {
                WorkingSet::Off => quote!(#ws::Off),
                WorkingSet::On => quote!(#ws::On),
            };
            fields.push(quote!(working_set: #v));
        }
        if let Some(b) = &o.beta {
            let v = match b {
                Beta::Fixed => quote!(::mcmotion::problem::Beta::Fixed),
                Beta::Free(r) => {
                    let (lower, upper) = bounds(r);
                    quote!(::mcmotion::problem::Beta::Optimised { lower: #lower, upper: #upper })
                }
            };
            fields.push(quote!(beta: #v));
        }
    }
    // Fields the DSL has no key for (and any the runtime adds later) keep their defaults.
    Some(quote!(::mcmotion::problem::Options {
        #(#fields,)* ..::std::default::Default::default()
    }))
}

/// The expression that builds the problem.
// Why long: one quoted block per part of the problem, in the builder's order.
pub fn expand(spec: &Spec, checked: &Checked) -> TokenStream {
    let p = Ident::new("__motion_problem", Span::mixed_site());
    let robot = spec.robot.as_ref().expect("checked: the robot is present");
    let urdf = checked.urdf.display().to_string();
    let shown = robot.path.value();
    let base = match robot.base {
        Base::FreeFlyer => quote!(::mcmotion::core::BaseKind::FreeFlyer),
        Base::Fixed => quote!(::mcmotion::core::BaseKind::Fixed),
    };
    let expect = format!("motion!: the URDF `{shown}` no longer loads");
    // The names were checked against the reduced model at compile time.
    let mut reduce = Vec::new();
    for n in &spec.without {
        let j = &n.value;
        let why = format!("motion!: `without [{j}]` no longer applies");
        reduce.push(quote!(model = model.without_subtree(#j).expect(#why);));
    }
    if let Some(list) = &spec.lock {
        let (names, values): (Vec<&String>, Vec<TokenStream>) =
            list.iter().map(|(n, v)| (&n.value, num(v))).unzip();
        reduce.push(quote!(
            model = model
                .locked(&[#((#names, #values)),*])
                .expect("motion!: a `lock` no longer applies");
        ));
    }
    let mut body = Vec::new();
    if let Some(name) = &spec.name {
        body.push(quote!(#p.named(#name);));
    }
    for s in &spec.surfaces {
        let name = &s.name.value;
        let (xyz, rpy, mu) = (vec3(&s.xyz), vec3_or_zero(&s.rpy), num(&s.friction));
        let mut e = quote!(::mcmotion::problem::Surface::new(#name, #xyz, #rpy, #mu));
        if let Some(x) = &s.extent {
            let x = vec3(x);
            e = quote!(#e.with_extent(#x));
        }
        body.push(quote!(#p.surface(#e);));
    }
    for c in &spec.contacts {
        let c = contact(c);
        body.push(quote!(#p.contact(#c);));
    }
    for (ph, contacts) in spec.phases.iter().zip(&checked.phase_contacts) {
        let name = &ph.name.value;
        let d = match &ph.duration {
            Duration::Fixed(t) => {
                let t = num(t);
                quote!(::mcmotion::problem::Duration::Fixed(#t))
            }
            Duration::Free(r) => {
                let (lo, hi) = bounds(r);
                quote!(::mcmotion::problem::Duration::free(#lo, #hi))
            }
        };
        let phase = match ph.intervals {
            Some((n, _)) => {
                let n = usize_lit(n);
                quote!(::mcmotion::problem::Phase::new(#name, #d, #n, &[#(#contacts),*]))
            }
            None => quote!(::mcmotion::problem::Phase::auto(#name, #d, &[#(#contacts),*])),
        };
        body.push(quote!(#p.phase(#phase);));
    }
    for c in &spec.constraints {
        let c = constraint(c);
        body.push(quote!(#p.constrain(#c);));
    }
    body.extend(clearance::expand(spec, &p));
    if let Some(o) = options(&spec.cost, &spec.options, &spec.solver) {
        body.push(quote!(#p.with_options(#o);));
    }
    if let Some(list) = &spec.initial {
        let q = Ident::new("__motion_q", Span::mixed_site());
        let nv = usize_lit(checked.nv);
        let sets = list.iter().zip(&checked.initial).map(|((_, v), k)| {
            let k = usize_lit(*k);
            let v = num(v);
            quote!(#q[#k] = #v;)
        });
        let set = if spec.initial_keyframes {
            quote!(initial_keyframes)
        } else {
            quote!(initial_posture)
        };
        body.push(quote!(#p.#set({
            let mut #q = ::std::vec![0.0; #nv];
            #(#sets)*
            #q
        });));
    }
    quote!({
        let mut #p = ::mcmotion::problem::Problem::new({
            let mut model =
                ::mcmotion::core::Model::from_urdf_str(::std::include_str!(#urdf), #base)
                    .expect(#expect);
            #(#reduce)*
            // Where relative and `package://` mesh names resolve (the viewer).
            model.source.path = ::std::option::Option::Some(::std::path::PathBuf::from(#urdf));
            model
        });
        #(#body)*
        #p
    })
}
