//! Input validation and option handling of the Ipopt backend.

use mcmotion::solver::{EvalError, IpoptSolver, IpoptStatus, Nlp, OptionValue, SolverError};

/// min (x0-1)^2 + (x1-2)^2  s.t.  x0 + x1 <= 2; optimum (0.5, 1.5).
/// Fields let tests break one input at a time.
struct Quad {
    x0: [f64; 2],
    x_l: [f64; 2],
    structure: Vec<(usize, usize)>,
    fill_g_bounds: bool,
}

impl Default for Quad {
    fn default() -> Self {
        Self {
            x0: [0.0, 0.0],
            x_l: [-10.0, -f64::INFINITY],
            structure: vec![(0, 0), (0, 1)],
            fill_g_bounds: true,
        }
    }
}

impl Nlp for Quad {
    fn n(&self) -> usize {
        2
    }
    fn m(&self) -> usize {
        1
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.copy_from_slice(&self.x_l);
        x_u.fill(f64::INFINITY);
        if self.fill_g_bounds {
            g_l[0] = -f64::INFINITY;
            g_u[0] = 2.0;
        }
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x0);
    }
    fn objective(&mut self, x: &[f64], _: bool) -> Result<f64, EvalError> {
        Ok((x[0] - 1.0).powi(2) + (x[1] - 2.0).powi(2))
    }
    fn gradient(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g.copy_from_slice(&[2.0 * (x[0] - 1.0), 2.0 * (x[1] - 2.0)]);
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0] + x[1];
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.structure.clone()
    }
    fn jacobian_values(&mut self, _: &[f64], _: bool, v: &mut [f64]) -> Result<(), EvalError> {
        v.fill(1.0);
        Ok(())
    }
}

fn quiet() -> IpoptSolver {
    IpoptSolver::new().print_level(0).option_str("sb", "yes")
}

#[test]
fn baseline_problem_solves() {
    let r = quiet().solve(&mut Quad::default()).unwrap();
    assert_eq!(r.status, IpoptStatus::SolveSucceeded);
    assert!(
        (r.x[0] - 0.5).abs() < 1e-6 && (r.x[1] - 1.5).abs() < 1e-6,
        "{:?}",
        r.x
    );
    assert!((r.objective - 0.5).abs() < 1e-6, "{}", r.objective);
}

#[test]
fn unknown_option_is_an_error_naming_it() {
    let err = quiet()
        .option_str("no_such_option_xyz", "yes")
        .solve(&mut Quad::default())
        .unwrap_err();
    assert!(
        matches!(&err, SolverError::OptionRejected { name, .. } if name == "no_such_option_xyz"),
        "{err:?}"
    );
    assert!(err.to_string().contains("no_such_option_xyz"), "{err}");
}

#[test]
fn bad_option_value_or_type_is_rejected() {
    let bad_value = quiet().option_str("hessian_approximation", "bogus");
    let err = bad_value.solve(&mut Quad::default()).unwrap_err();
    assert!(err.to_string().contains("hessian_approximation"), "{err}");
    // `tol` is numeric: passing it as a string must not be silently accepted.
    let wrong_type = quiet().option_str("tol", "1e-3");
    let err = wrong_type.solve(&mut Quad::default()).unwrap_err();
    assert!(err.to_string().contains("`tol`"), "{err}");
}

#[test]
fn later_option_replaces_earlier() {
    let s = IpoptSolver::new().max_iter(5).max_iter(7);
    let max_iters: Vec<_> = s
        .options()
        .iter()
        .filter(|(n, _)| n == "max_iter")
        .collect();
    assert_eq!(max_iters.len(), 1);
    assert_eq!(max_iters[0].1, OptionValue::Int(7));
    // The Hessian follows the program, not a default option.
    assert!(!s
        .options()
        .iter()
        .any(|(n, _)| n == "hessian_approximation"));
}

#[test]
fn nan_initial_point_is_rejected() {
    let mut p = Quad {
        x0: [0.0, f64::NAN],
        ..Quad::default()
    };
    let err = quiet().solve(&mut p).unwrap_err();
    assert!(
        matches!(
            err,
            SolverError::NonFinite {
                what: "initial point x",
                index: 1,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("initial point x[1]"), "{err}");
}

#[test]
fn nan_or_inconsistent_bounds_are_rejected() {
    let mut p = Quad {
        x_l: [f64::NAN, 0.0],
        ..Quad::default()
    };
    let err = quiet().solve(&mut p).unwrap_err();
    assert!(err.to_string().contains("x_l[0]"), "{err}");
    let mut p = Quad {
        x_l: [0.0, f64::INFINITY],
        ..Quad::default()
    };
    let err = quiet().solve(&mut p).unwrap_err();
    assert!(
        matches!(err, SolverError::InconsistentBounds { index: 1, .. }),
        "{err:?}"
    );
}

#[test]
fn unfilled_constraint_bounds_are_rejected() {
    let mut p = Quad {
        fill_g_bounds: false,
        ..Quad::default()
    };
    let err = quiet().solve(&mut p).unwrap_err();
    assert!(err.to_string().contains("g_l[0]"), "{err}");
}

#[test]
fn jacobian_structure_out_of_range_is_rejected() {
    for bad in [(1, 0), (0, 2)] {
        let mut p = Quad {
            structure: vec![(0, 0), bad],
            ..Quad::default()
        };
        let err = quiet().solve(&mut p).unwrap_err();
        assert!(
            matches!(err, SolverError::JacobianIndex { entry: 1, .. }),
            "{err:?}"
        );
        assert!(err.to_string().contains("outside 1 x 2"), "{err}");
    }
}
