//! Unit tests of the parser, the checks and the expansion, on `proc_macro2` tokens.

use crate::model::{Constraint, Duration, Quantity, Spec};
use quote::quote;
use std::path::Path;

fn manifest() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The expansion as formatted Rust, with the machine's path replaced by `$CARGO_MANIFEST_DIR`.
fn expand_pretty(input: proc_macro2::TokenStream) -> String {
    let tokens = crate::run(input, manifest()).expect("the spec is valid");
    // Replace the path before formatting: line breaking must not depend on where the
    // checkout lives.
    let src = quote!(fn expansion() -> ::mcmotion::problem::Problem #tokens)
        .to_string()
        .replace(env!("CARGO_MANIFEST_DIR"), "$CARGO_MANIFEST_DIR");
    let file: syn::File = syn::parse_str(&src).unwrap();
    prettyplease::unparse(&file)
}

fn error(input: proc_macro2::TokenStream) -> String {
    match crate::run(input, manifest()) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e
            .into_iter()
            .map(|e| e.to_string())
            .collect::<Vec<_>>()
            .join("\n"),
    }
}

#[test]
fn expansion_snapshot() {
    insta::assert_snapshot!(expand_pretty(quote! {
        name "step";
        robot "../tests/data/robots/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        surface step at (0.3, 0.0, 0.15) rpy (0.0, 0.0, 0.1) friction 0.6 extent (0.4, 0.6, 0.15);
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08) centred (0.01, 0.0, 0.0),
            at (0.0, -0.1, 0.0), friction 0.5;
        contact right_on_step: r_sole on step, points rectangle(0.16, 0.08),
            x free(-0.1..0.1), y free, yaw = 0.0;
        phase stand: 0.8 s, 6 intervals, contacts [left_foot, right_foot];
        phase shift: 0.5..2.0 s, 8 intervals, contacts unchanged;
        phase lift: 1.0 s, 8 intervals, contacts [left_foot];
        phase place: { 2.0 * 0.5 } s, 8 intervals, contacts [left_foot, right_on_step];
        constraint base_wrench.fz in 560.0..580.0 during [shift];
        constraint com.z in 0.5..0.7;
        constraint frame torso.pitch <= 0.2;
        constraint rest at start of stand;
        constraint posture at end of shift { l_knee: 0.3 };
        constraint dof r_knee at end of lift = 0.5;
        constraint frame r_sole.z at end of lift = 0.25;
        constraint frame l_sole at end of place = (0.0, _, 0.0);
        cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
        options { order: 4, ne: 2, enclosure: bernstein, beta: fixed, velocity_limits: false };
        initial posture { base_z: 0.8, l_knee: 0.3 };
    }));
}

#[test]
fn parses_into_the_model() {
    let spec: Spec = syn::parse2(quote! {
        robot "x.urdf";
        phase a: ..2.0 s, 3 intervals, contacts [c];
        constraint dof "odd-name" >= -1;
        constraint frame f.yaw in -1.0..;
    })
    .unwrap();
    assert!(matches!(&spec.phases[0].duration, Duration::Free(r) if r.lo.is_none()));
    match &spec.constraints[0] {
        Constraint::Bound {
            quantity: Quantity::Dof(n),
            range,
            ..
        } => {
            assert_eq!(n.value, "odd-name");
            assert_eq!(range.lo.as_ref().unwrap().value(), Some(-1.0));
            assert!(range.hi.is_none());
        }
        c => panic!("{c:?}"),
    }
    assert!(matches!(
        &spec.constraints[1],
        Constraint::Bound { quantity: Quantity::FrameOrientation(f, 2), .. } if f.value == "f"
    ));
}

#[test]
fn solver_options_are_collected() {
    let spec: Spec = syn::parse2(quote! {
        solver { max_iter: 200, tol: 1e-8, print_level: -1, linear_solver: "mumps" };
    })
    .unwrap();
    assert_eq!(
        spec.solver.unwrap().as_strings(),
        [
            ("max_iter", "200"),
            ("tol", "1e-8"),
            ("print_level", "-1"),
            ("linear_solver", "mumps")
        ]
        .map(|(a, b)| (a.to_string(), b.to_string()))
    );
}

#[test]
fn all_errors_are_reported_together() {
    let e = error(quote! {
        robot "../tests/data/robots/biped.urdf";
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left: l_sol on grund, points rectangle(0.1, 0.1);
        phase a: 1.0 s, 0 intervals, contacts [left, right];
    });
    insta::assert_snapshot!(e);
}

#[test]
fn unreadable_urdf() {
    let e = error(quote!(robot "no/such.urdf";));
    assert!(e.starts_with("cannot read the URDF `no/such.urdf`"), "{e}");
    let e = error(quote!(robot "src/lib.rs";));
    assert!(e.starts_with("cannot load the URDF `src/lib.rs`"), "{e}");
}

#[test]
fn parse_errors() {
    for (input, msg) in [
        (
            quote!(robot x.urdf;),
            "expected the URDF path as a string literal",
        ),
        (
            quote!(robot "a" with wheels;),
            "expected `free_flyer` or `fixed_base`",
        ),
        (
            quote!(phase a: 1.0, 2 intervals, contacts [];),
            "expected `s` (seconds)",
        ),
        (
            quote!(surface g at (0.0, 0.0) friction 1.0;),
            "expected 3 numbers `(x, y, z)`, found 2",
        ),
        (
            quote!(constraint com.w in 0.0..1.0;),
            "unknown centre-of-mass axis `w`",
        ),
        (
            quote!(cost { time: 1.0, time: 2.0 };),
            "cost term `time` is given twice",
        ),
        (
            quote!(options { ne: 1, ne: 2 };),
            "option `ne` is given twice",
        ),
        (
            quote!(constraint rest at middle of a;),
            "expected `start` or `end`",
        ),
    ] {
        let e = syn::parse2::<Spec>(input).unwrap_err().to_string();
        assert!(e.starts_with(msg), "{e:?} should start with {msg:?}");
    }
}

#[test]
fn custom_constraints_parse_check_and_expand() {
    let spec: Spec = syn::parse2(quote! {
        robot "x.urdf";
        constraint custom knees::right_knee in 0.0..0.8 during [swing];
        constraint custom torso_height >= 0.4;
    })
    .unwrap();
    match &spec.constraints[0] {
        Constraint::Custom {
            path,
            range,
            during,
        } => {
            assert_eq!(quote!(#path).to_string(), "knees :: right_knee");
            assert_eq!(range.hi.as_ref().unwrap().value(), Some(0.8));
            assert_eq!(during.as_ref().unwrap()[0].value, "swing");
        }
        c => panic!("{c:?}"),
    }
    let out = expand_pretty(quote! {
        robot "../tests/data/robots/biped.urdf";
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left: l_sole on ground, points rectangle(0.16, 0.08);
        phase swing: 1.0 s, 2 intervals, contacts [left];
        constraint custom knees::right_knee in 0.0..0.8 during [swing];
    });
    assert!(
        out.contains("constraint: ::std::sync::Arc::new(knees::right_knee {})"),
        "{out}"
    );
    // Unknown phases and empty ranges are checked as for built-in bounds.
    let e = error(quote! {
        robot "../tests/data/robots/biped.urdf";
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left: l_sole on ground, points rectangle(0.16, 0.08);
        phase swing: 1.0 s, 2 intervals, contacts [left];
        constraint custom knee in 0.8..0.0 during [swng];
        constraint custom knee in ..;
    });
    assert!(e.contains("unknown phase `swng`"), "{e}");
    assert!(e.contains("the range `..` bounds nothing"), "{e}");
    for (input, msg) in [
        (
            quote!(constraint custom in 0.0..1.0;),
            "expected the path of a function registered with `#[mcmotion::constraint]`",
        ),
        (
            quote!(constraint custom 3 in 0.0..1.0;),
            "expected the path of a function registered with `#[mcmotion::constraint]`",
        ),
        (
            quote!(constraint custom k;),
            "expected `in lo..hi`, `>= value`, `<= value`",
        ),
    ] {
        let e = syn::parse2::<Spec>(input).unwrap_err().to_string();
        assert!(e.starts_with(msg), "{e:?} should start with {msg:?}");
    }
}

#[test]
// Why long: one case per way a `#[constraint]` function can be malformed.
fn constraint_attribute_checks_the_function_shape() {
    let ok = crate::attribute::expand(
        quote!(),
        quote!(
            fn knee<S: Scalar>(ctx: &Context<S>) -> S {
                ctx.q("l_knee")
            }
        ),
    )
    .unwrap();
    let file: syn::File = syn::parse2(ok).unwrap();
    let text = prettyplease::unparse(&file);
    assert!(
        text.contains("pub struct knee {}") || text.contains("struct knee {}"),
        "{text}"
    );
    assert!(
        text.contains("const NAME: &'static str = \"knee\";"),
        "{text}"
    );
    assert!(text.contains("knee::<__McmotionScalar>(ctx)"), "{text}");
    for (attr, item, msg) in [
        (
            quote!(x),
            quote!(
                fn k<S: Scalar>(c: &Context<S>) -> S {
                    c.q("a")
                }
            ),
            "takes no arguments",
        ),
        (
            quote!(),
            quote!(
                fn k(c: &Context<f64>) -> f64 {
                    c.q("a")
                }
            ),
            "generic over exactly one type",
        ),
        (
            quote!(),
            quote!(
                fn k<S: Scalar, T>(c: &Context<S>) -> S {
                    c.q("a")
                }
            ),
            "generic over exactly one type",
        ),
        (
            quote!(),
            quote!(
                fn k<S: Scalar>(c: &Context<S>, x: f64) -> S {
                    c.q("a")
                }
            ),
            "exactly one argument",
        ),
        (
            quote!(),
            quote!(
                fn k<S: Scalar>(c: &Context<S>) {}
            ),
            "returns the quantity to bound",
        ),
        (
            quote!(),
            quote!(
                async fn k<S: Scalar>(c: &Context<S>) -> S {
                    c.q("a")
                }
            ),
            "cannot be `async`",
        ),
    ] {
        let e = crate::attribute::expand(attr, item)
            .unwrap_err()
            .to_string();
        assert!(e.contains(msg), "{e:?} should contain {msg:?}");
    }
}
