//! The flags of a motion program (`mcmotion::cli`): each common flag reaches the problem or
//! the solver settings, a program's own flags are read back, and a flag that cannot be read
//! is an error that names it.

use crate::common;

use mcmotion::cli::{Flags, Intervals};
use mcmotion::enclosure::Enclosure;
use mcmotion::problem::{ContactRows, Friction, Hessian, WorkingSet};
use std::path::PathBuf;

fn parse(args: &[&str]) -> Result<Flags, mcmotion::cli::FlagError> {
    Flags::parse(
        args.iter().map(|a| a.to_string()),
        &[("--clear", false), ("--starts", true)],
    )
}

#[test]
fn every_common_flag_reaches_the_problem_or_the_settings() {
    let f = parse(&[
        "--quiet",
        "--grid",
        "--lbfgs",
        "--cone",
        "--coefficients",
        "--working-set",
        "--force-jumps",
        "--keep-start",
        "--refine",
        "0",
        "--max-iter",
        "7",
        "--drift",
        "2e-4",
        "--ipopt",
        "mu_init=1e-3",
        "--intervals",
        "3,5",
        "--only",
        "shift",
        "--out",
        "/tmp/elsewhere",
    ])
    .unwrap();
    assert_eq!(f.intervals, Some(Intervals::Counts(vec![3, 5])));
    assert_eq!(f.out, PathBuf::from("/tmp/elsewhere"));
    assert!(f.wanted("shift") && !f.wanted("kick"));
    let (p, name) = f.apply(common::biped_all_families(2), "biped").unwrap();
    assert_eq!(name, "biped_grid_lbfgs_cone_coef_ws_jumps");
    let o = &p.options;
    assert_eq!(o.enclosure, Enclosure::Grid(o.order + 1));
    assert_eq!(o.hessian, Hessian::LimitedMemory);
    assert_eq!(o.friction, Friction::Cone);
    assert_eq!(o.contact_rows, ContactRows::Coefficients);
    assert_eq!(o.working_set, WorkingSet::On);
    assert_eq!(o.refine, 0);
    assert_eq!(o.drift, 2e-4);
    assert!(!o.project_start);
    assert!(!o.force_continuity);
    let counts: Vec<_> = p.phases.iter().map(|ph| ph.intervals).collect();
    assert_eq!(counts, vec![Some(3), Some(5)]);
    let s = f.settings();
    assert!(!s.progress, "--quiet");
    let shown = format!("{:?}", s.solver);
    assert!(shown.contains("\"mu_init\", Num(0.001)"), "{shown}");
    assert!(shown.contains("\"max_iter\", Int(7)"), "{shown}");

    // No flags: the problem as given, into `out/<name>`, with progress lines.
    let none = parse(&[]).unwrap();
    let given = common::biped_all_families(2);
    let (q, name) = none.apply(given.clone(), "biped").unwrap();
    assert_eq!(name, "biped");
    assert_eq!(q.options, given.options);
    assert_eq!(none.out, PathBuf::from("out"));
    assert!(none.settings().progress && none.wanted("anything"));

    // The double-precision Hessian, alone (with `--lbfgs` there is no Hessian to sweep).
    let double = parse(&["--double-hessian"]).unwrap();
    let (p, name) = double
        .apply(common::biped_all_families(2), "biped")
        .unwrap();
    assert_eq!(name, "biped_double");
    assert_eq!(p.options.hessian, Hessian::Exact);
    assert_eq!(given.options.hessian, Hessian::Single, "the default");
}

#[test]
fn a_programs_own_flags_are_read_back() {
    let f = parse(&["--clear", "--starts", "5", "--quiet"]).unwrap();
    assert!(f.has("--clear") && f.quiet);
    assert_eq!(f.value::<u64>("--starts").unwrap(), Some(5));
    assert_eq!(f.value::<u64>("--jitter").unwrap(), None);
    let bad = parse(&["--starts", "many"]).unwrap();
    let e = bad.value::<u64>("--starts").unwrap_err();
    assert!(e.to_string().contains("--starts"), "{e}");
    assert!(!parse(&[]).unwrap().has("--clear"));
}

#[test]
fn a_flag_that_cannot_be_read_is_named() {
    for (args, says) in [
        (&["--frobnicate"][..], "`--frobnicate`"),
        (&["--max-iter", "x"][..], "--max-iter takes a whole number"),
        (&["--max-iter"][..], "--max-iter takes a whole number"),
        (&["--drift", "thin"][..], "--drift takes a length in m"),
        (&["--ipopt", "tol"][..], "--ipopt takes NAME=VALUE"),
        (&["--intervals", "2,x"][..], "--intervals takes counts"),
        (&["--starts"][..], "--starts takes a value"),
        (&["--out"][..], "--out takes a folder"),
    ] {
        let e = parse(args).unwrap_err().to_string();
        assert!(e.contains(says), "{args:?}: {e}");
    }
    // Interval counts that do not fit the problem's phases.
    let f = parse(&["--intervals", "2,2,2"]).unwrap();
    let e = f.apply(common::biped_all_families(2), "biped").unwrap_err();
    assert!(
        e.to_string().contains("2 phases, --intervals gives 3"),
        "{e}"
    );
}
