//! A fixed-base arm written in `motion!` as a new user would: the UR5 from rest to rest, its
//! tool at a point at the end, a torque and jerk cost, every count and option left to the
//! defaults. It is verified and proved on its first solve. The same spec with a `solver { .. }`
//! block: its Ipopt options reach Ipopt, and the command line's win over them.

use crate::common;

use mcmotion::cli::Flags;
use mcmotion::problem::Problem;
use mcmotion::solve::{solve, SolveSettings};
use mcmotion::solver::{IpoptStatus, OptionValue};

/// The UR5's tool from rest to rest to a point in 1.5 s, with a spec's `max_iter`.
fn reach_limited() -> Problem {
    mcmotion::motion! {
        robot "../tests/data/robots/ur5_robot.urdf" with fixed_base;
        phase go: 1.5 s, contacts [];
        constraint rest at start of go;
        constraint rest at end of go;
        constraint frame tool0 at end of go = (0.4, 0.3, 0.5);
        cost { torque: 1e-2, jerk: 1e-6 };
        solver { max_iter: 3, tol: 1e-5, mu_strategy: "monotone" };
    }
}

fn quiet() -> SolveSettings {
    SolveSettings {
        progress: false,
        ..SolveSettings::default()
    }
}

#[test]
fn a_ur5_reach_on_the_defaults_is_verified_and_reaches_its_point() {
    let target = [0.4, 0.3, 0.5];
    let [tx, ty, tz] = target;
    let p = mcmotion::motion! {
        name "ur5_reach";
        robot "../tests/data/robots/ur5_robot.urdf" with fixed_base;
        phase go: 1.5 s, contacts [];
        constraint rest at start of go;
        constraint rest at end of go;
        constraint frame tool0 at end of go = ({tx}, {ty}, {tz});
        cost { torque: 1e-2, jerk: 1e-6 };
    };
    let sol = solve(&p, &quiet()).unwrap();
    assert!(sol.succeeded(), "{:?}: {:?}", sol.status, sol.worst_rows);
    assert!(sol.refinements.is_empty(), "refined: {:?}", sol.refinements);
    assert!(sol.report.holds(), "{:?}", sol.report);
    let end = sol.trajectory.state(1.5);
    let tool = common::frame_position(&p.model, &end.q, "tool0");
    for a in 0..3 {
        assert!((tool[a] - target[a]).abs() < 1e-6, "tool0 at {tool:?}");
    }
    // At rest at both ends, and moving in between.
    for t in [0.0, 1.5] {
        let v = sol.trajectory.state(t).qd;
        assert!(v.iter().all(|x| x.abs() < 1e-6), "velocity at {t}: {v:?}");
    }
    let start = sol.trajectory.state(0.0).q;
    assert!(start.iter().zip(&end.q).any(|(a, b)| (a - b).abs() > 0.1));
}

#[test]
fn a_specs_solver_options_reach_ipopt_over_the_settings() {
    let p = reach_limited();
    assert_eq!(
        p.options.solver,
        vec![
            ("max_iter".to_string(), OptionValue::Int(3)),
            ("tol".to_string(), OptionValue::Num(1e-5)),
            (
                "mu_strategy".to_string(),
                OptionValue::Str("monotone".into())
            ),
        ]
    );
    // The default settings say 500 iterations; the spec's 3 win.
    let sol = solve(&p, &quiet()).unwrap();
    assert_eq!(sol.status, IpoptStatus::MaximumIterationsExceeded);
    assert_eq!(sol.iterations, 3);
}

#[test]
fn the_command_lines_ipopt_options_win_over_the_specs() {
    let args = ["--max-iter", "5", "--ipopt", "tol=1e-3"].map(String::from);
    let flags = Flags::parse(args, &[]).unwrap();
    let cli = flags.ipopt_options();
    assert_eq!(
        cli,
        vec![
            ("max_iter".to_string(), OptionValue::Int(5)),
            ("tol".to_string(), OptionValue::Num(1e-3)),
        ]
    );
    // The flags' options go after the spec's.
    let (p, _) = flags.apply(reach_limited(), "reach").unwrap();
    let sol = solve(&p, &quiet()).unwrap();
    assert_eq!(sol.status, IpoptStatus::MaximumIterationsExceeded);
    assert_eq!(sol.iterations, 5);
}

#[test]
fn an_unknown_solver_option_is_a_clear_error() {
    let mut p = reach_limited();
    p.options.solver = vec![("no_such_option".to_string(), OptionValue::Int(1))];
    let e = solve(&p, &quiet()).unwrap_err().to_string();
    assert!(e.contains("no_such_option"), "{e}");
}
