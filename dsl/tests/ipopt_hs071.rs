//! Ipopt backend on Hock–Schittkowski problem 71 (limited-memory Hessian).

use mcmotion::solver::{EvalError, IpoptSolver, IpoptStatus, Nlp};

/// How a deliberately broken `Hs071` misbehaves.
#[derive(Clone, Copy, PartialEq)]
enum Fault {
    None,
    /// Scales one Jacobian entry so the derivative checker must flag it.
    WrongJacobian,
    /// Panics in `objective` once the count of all evaluations reaches this.
    PanicAt(usize),
    /// Returns an `EvalError` from `constraints` once the count reaches this.
    ErrorAt(usize),
}

/// min x1 x4 (x1+x2+x3) + x3  s.t.  x1 x2 x3 x4 >= 25,  |x|^2 = 40,  1 <= x <= 5.
struct Hs071 {
    fault: Fault,
    evals: usize,
    /// The rayon worker (if any) each objective evaluation ran on.
    workers: Vec<Option<usize>>,
}

impl Hs071 {
    fn new(fault: Fault) -> Self {
        Self {
            fault,
            evals: 0,
            workers: Vec::new(),
        }
    }
}

impl Nlp for Hs071 {
    fn n(&self) -> usize {
        4
    }
    fn m(&self) -> usize {
        2
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.fill(1.0);
        x_u.fill(5.0);
        g_l.copy_from_slice(&[25.0, 40.0]);
        g_u.copy_from_slice(&[f64::INFINITY, 40.0]);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[1.0, 5.0, 5.0, 1.0]);
    }
    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, EvalError> {
        self.evals += 1;
        self.workers.push(rayon::current_thread_index());
        if let Fault::PanicAt(k) = self.fault {
            assert!(self.evals < k, "boom at evaluation {}", self.evals);
        }
        Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }
    fn gradient(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        let s = x[0] + x[1] + x[2];
        g.copy_from_slice(&[x[3] * (s + x[0]), x[0] * x[3], x[0] * x[3] + 1.0, x[0] * s]);
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        self.evals += 1;
        if let Fault::ErrorAt(k) = self.fault {
            if self.evals >= k {
                return Err(EvalError::new("constraint model out of range"));
            }
        }
        g[0] = x.iter().product();
        g[1] = x.iter().map(|v| v * v).sum();
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        (0..2).flat_map(|r| (0..4).map(move |c| (r, c))).collect()
    }
    fn jacobian_values(&mut self, x: &[f64], _new_x: bool, v: &mut [f64]) -> Result<(), EvalError> {
        for c in 0..4 {
            v[c] = (0..4).filter(|&k| k != c).map(|k| x[k]).product();
            v[4 + c] = 2.0 * x[c];
        }
        if self.fault == Fault::WrongJacobian {
            v[5] *= 1.5;
        }
        Ok(())
    }
}

const F_OPT: f64 = 17.014017145179164;
const X_OPT: [f64; 4] = [1.0, 4.742999643, 3.821149982, 1.379408290];

fn quiet() -> IpoptSolver {
    IpoptSolver::new().print_level(0).option_str("sb", "yes")
}

fn assert_optimal(r: &mcmotion::solver::SolveResult) {
    assert_eq!(r.status, IpoptStatus::SolveSucceeded, "{r:?}");
    assert!(r.status.is_success());
    assert!(
        (r.objective - F_OPT).abs() < 1e-6,
        "objective {}",
        r.objective
    );
    for (xi, ei) in r.x.iter().zip(X_OPT) {
        assert!((xi - ei).abs() < 1e-4, "x = {:?}", r.x);
    }
    assert!(r.callback_error.is_none());
}

#[test]
fn hs071_solves_to_known_optimum() {
    let r = quiet()
        .tol(1e-9)
        .solve(&mut Hs071::new(Fault::None))
        .unwrap();
    assert_optimal(&r);
    // Active constraints at the optimum, with non-zero multipliers.
    assert!(
        (r.g[0] - 25.0).abs() < 1e-6 && (r.g[1] - 40.0).abs() < 1e-6,
        "g = {:?}",
        r.g
    );
    assert!(
        r.mult_g.iter().all(|l| l.abs() > 1e-3),
        "mult_g = {:?}",
        r.mult_g
    );
    // x1 sits on its lower bound: positive lower-bound multiplier.
    assert!(r.mult_x_l[0] > 1e-3, "mult_x_l = {:?}", r.mult_x_l);
    assert!(r.iterations > 0 && r.elapsed.as_nanos() > 0);
}

#[test]
fn derivative_checker_passes_exact_jacobian() {
    let check = quiet()
        .check_derivatives(&mut Hs071::new(Fault::None))
        .unwrap();
    assert_eq!(check.errors, 0, "{}", check.report);
    assert!(check.passed());
    assert!(
        check.report.contains("No errors detected"),
        "{}",
        check.report
    );
}

#[test]
fn derivative_checker_flags_wrong_jacobian() {
    let check = quiet()
        .check_derivatives(&mut Hs071::new(Fault::WrongJacobian))
        .unwrap();
    assert!(check.errors >= 1, "{}", check.report);
    assert!(!check.passed());
    // Entry (row 1, col 1) was corrupted; the report names the Jacobian.
    assert!(check.report.contains("jac_g"), "{}", check.report);
    assert!(check.report.contains("error(s)"), "{}", check.report);
}

#[test]
fn progress_closure_cancels_after_requested_iteration() {
    let mut seen = Vec::new();
    let r = quiet()
        .solve_with_progress(&mut Hs071::new(Fault::None), |p| {
            seen.push((p.iteration, p.elapsed, p.inf_pr));
            p.iteration < 3
        })
        .unwrap();
    assert_eq!(r.status, IpoptStatus::UserRequestedStop);
    assert!(!r.status.is_success());
    assert_eq!(r.iterations, 3);
    assert_eq!(seen.iter().map(|s| s.0).collect::<Vec<_>>(), [0, 1, 2, 3]);
    assert!(
        seen.windows(2).all(|w| w[0].1 <= w[1].1),
        "elapsed not monotone"
    );
    assert!(seen.iter().all(|s| s.2.is_finite()));
    assert!(r.callback_error.is_none());
}

#[test]
fn progress_reports_every_iteration_of_full_solve() {
    let mut last = None;
    let r = quiet()
        .solve_with_progress(&mut Hs071::new(Fault::None), |p| {
            last = Some(*p);
            true
        })
        .unwrap();
    assert_optimal(&r);
    let last = last.unwrap();
    assert_eq!(last.iteration, r.iterations);
    assert!(last.inf_pr < 1e-6 && !last.restoration);
}

/// The statuses Ipopt ends with once our callbacks return false.
fn stopped_by_failure(s: IpoptStatus) -> bool {
    matches!(
        s,
        IpoptStatus::InvalidNumberDetected | IpoptStatus::UserRequestedStop
    )
}

#[test]
fn panicking_objective_is_reported_not_aborting() {
    for at in [1, 6] {
        let r = quiet().solve(&mut Hs071::new(Fault::PanicAt(at))).unwrap();
        assert!(stopped_by_failure(r.status), "at {at}: {:?}", r.status);
        assert!(r.iterations <= 1, "at {at}: did not stop promptly");
        let msg = r.callback_error.expect("panic message");
        assert!(
            msg.contains("objective panicked") && msg.contains("boom"),
            "{msg}"
        );
    }
}

#[test]
fn eval_error_stops_solve_with_message() {
    let r = quiet().solve(&mut Hs071::new(Fault::ErrorAt(8))).unwrap();
    assert!(stopped_by_failure(r.status), "{:?}", r.status);
    assert!(r.iterations <= 3, "did not stop promptly: {}", r.iterations);
    assert_eq!(
        r.callback_error.as_deref(),
        Some("constraints failed: constraint model out of range")
    );
}

#[test]
fn panicking_progress_closure_is_reported() {
    let r = quiet()
        .solve_with_progress(&mut Hs071::new(Fault::None), |p| {
            assert!(p.iteration < 2, "progress boom");
            true
        })
        .unwrap();
    assert_eq!(r.status, IpoptStatus::UserRequestedStop);
    assert_eq!(r.iterations, 2);
    let msg = r.callback_error.unwrap();
    assert!(
        msg.contains("progress callback panicked: progress boom"),
        "{msg}"
    );
}

#[test]
fn concurrent_solves_from_two_threads_succeed() {
    use std::sync::{Barrier, Mutex};
    use std::time::Instant;
    // Per solve: (first, last) instant at which its progress closure ran.
    let spans = Mutex::new(Vec::new());
    let barrier = Barrier::new(2);
    let results: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..2)
            .map(|_| {
                s.spawn(|| {
                    barrier.wait();
                    (0..3)
                        .map(|_| {
                            let mut span: Option<(Instant, Instant)> = None;
                            let r = quiet()
                                .tol(1e-9)
                                .solve_with_progress(&mut Hs071::new(Fault::None), |_| {
                                    let now = Instant::now();
                                    span = Some((span.map_or(now, |s| s.0), now));
                                    true
                                })
                                .unwrap();
                            spans.lock().unwrap().push(span.unwrap());
                            r
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    for r in &results {
        assert_optimal(r);
        assert_eq!(r.x, results[0].x, "solves must be deterministic");
    }
    // Serialised: no two solves' iteration spans overlap.
    let mut spans = spans.into_inner().unwrap();
    spans.sort();
    assert!(
        spans.windows(2).all(|w| w[0].1 < w[1].0),
        "solves overlapped"
    );
}

#[test]
fn callbacks_run_on_a_worker_of_the_rayon_pool() {
    // From a thread outside the pool the solve moves onto a worker, so that the callbacks'
    // parallel regions start where they are reached.
    let mut outside = Hs071::new(Fault::None);
    assert!(rayon::current_thread_index().is_none());
    assert_optimal(&quiet().tol(1e-9).solve(&mut outside).unwrap());
    assert!(outside.evals > 0);
    assert!(
        outside.workers.iter().all(Option::is_some),
        "{:?}",
        outside.workers
    );
    // From a worker it stays on that worker.
    let mut inside = Hs071::new(Fault::None);
    let (worker, r) = rayon::scope(|_| {
        let r = quiet().tol(1e-9).solve(&mut inside).unwrap();
        (rayon::current_thread_index(), r)
    });
    assert_optimal(&r);
    assert!(worker.is_some());
    assert!(
        inside.workers.iter().all(|w| *w == worker),
        "{:?}",
        inside.workers
    );
}

#[test]
fn max_iter_is_honoured() {
    let r = quiet()
        .max_iter(2)
        .solve(&mut Hs071::new(Fault::None))
        .unwrap();
    assert_eq!(r.status, IpoptStatus::MaximumIterationsExceeded);
    assert_eq!(r.iterations, 2);
}

#[test]
fn cancel_token_stops_at_the_next_iteration_with_the_last_iterate() {
    use mcmotion::solver::CancelToken;
    let token = CancelToken::new();
    let solver = quiet().cancel_on(token.clone());
    let r = solver
        .solve_with_progress(&mut Hs071::new(Fault::None), |p| {
            // As a Ctrl-C would, from outside the solve's own decision.
            if p.iteration == 2 {
                token.cancel();
            }
            true
        })
        .unwrap();
    assert_eq!(r.status, IpoptStatus::UserRequestedStop);
    assert!(r.interrupted);
    assert_eq!(r.iterations, 3);
    assert!(r.callback_error.is_none());
    // The last iterate, not the start and not the optimum.
    assert!(r.x.iter().all(|v| v.is_finite()));
    assert_ne!(r.x, [1.0, 5.0, 5.0, 1.0]);
    assert!((r.objective - F_OPT).abs() > 1e-6);
    // Still cancelled: the next solve stops at once; reset re-arms the token.
    let again = solver.solve(&mut Hs071::new(Fault::None)).unwrap();
    assert!(again.interrupted);
    assert_eq!(again.iterations, 0);
    token.reset();
    let done = solver.solve(&mut Hs071::new(Fault::None)).unwrap();
    assert!(!done.interrupted);
    assert_optimal(&done);
}

#[test]
fn a_time_limit_stops_at_the_first_iteration_past_it_with_the_last_iterate() {
    let solver = quiet().time_limit(std::time::Duration::from_millis(20));
    let r = solver
        .solve_with_progress(&mut Hs071::new(Fault::None), |p| {
            // The first iteration outlasts the limit; the next one is not started.
            if p.iteration == 0 {
                std::thread::sleep(std::time::Duration::from_millis(40));
            }
            true
        })
        .unwrap();
    assert_eq!(r.status, IpoptStatus::UserRequestedStop);
    assert!(r.timed_out && !r.interrupted);
    assert_eq!(r.iterations, 1);
    assert!((r.objective - F_OPT).abs() > 1e-6);
    // Without the limit the same solve reaches the optimum.
    let done = quiet().solve(&mut Hs071::new(Fault::None)).unwrap();
    assert!(!done.timed_out);
    assert_optimal(&done);
}

#[test]
fn a_solve_that_waits_for_the_lock_reports_the_wait_apart() {
    use std::sync::mpsc;
    use std::time::Duration;
    let (holding, started) = mpsc::channel();
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(move || {
            quiet()
                .solve_with_progress(&mut Hs071::new(Fault::None), |p| {
                    if p.iteration == 0 {
                        holding.send(()).unwrap();
                        std::thread::sleep(Duration::from_millis(300));
                    }
                    true
                })
                .unwrap()
        });
        started.recv().unwrap();
        let b = quiet().solve(&mut Hs071::new(Fault::None)).unwrap();
        (a.join().unwrap(), b)
    });
    assert_optimal(&a);
    assert_optimal(&b);
    // B waited for most of A's 300 ms pause; that wait is not B's solve time.
    assert!(
        b.lock_wait > Duration::from_millis(100),
        "{:?}",
        b.lock_wait
    );
    assert!(
        b.elapsed < b.lock_wait,
        "{:?} vs {:?}",
        b.elapsed,
        b.lock_wait
    );
    // A's pause is A's own solve time (A may have waited too: the other tests of this binary
    // solve in the same process).
    assert!(a.elapsed >= Duration::from_millis(300), "{:?}", a.elapsed);
}

/// Hs071 from a given point, with optional starting multipliers.
struct Warm {
    inner: Hs071,
    x0: Vec<f64>,
    mult: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

impl Nlp for Warm {
    fn n(&self) -> usize {
        4
    }
    fn m(&self) -> usize {
        2
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        self.inner.bounds(x_l, x_u, g_l, g_u)
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x0);
    }
    fn initial_multipliers(&self, g: &mut [f64], l: &mut [f64], u: &mut [f64]) -> bool {
        let Some((mg, ml, mu)) = &self.mult else {
            return false;
        };
        g.copy_from_slice(mg);
        l.copy_from_slice(ml);
        u.copy_from_slice(mu);
        true
    }
    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError> {
        self.inner.objective(x, new_x)
    }
    fn gradient(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        self.inner.gradient(x, new_x, g)
    }
    fn constraints(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        self.inner.constraints(x, new_x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.inner.jacobian_structure()
    }
    fn jacobian_values(&mut self, x: &[f64], new_x: bool, v: &mut [f64]) -> Result<(), EvalError> {
        self.inner.jacobian_values(x, new_x, v)
    }
}

#[test]
fn a_warm_start_with_the_multipliers_resumes_at_the_optimum() {
    let solved = quiet()
        .tol(1e-9)
        .solve(&mut Hs071::new(Fault::None))
        .unwrap();
    assert_optimal(&solved);
    let warm_solver = quiet()
        .tol(1e-9)
        .option_num("mu_init", 1e-9)
        .option_num("warm_start_bound_push", 1e-9)
        .option_num("warm_start_mult_bound_push", 1e-9)
        .option_num("warm_start_slack_bound_push", 1e-9)
        .option_num("warm_start_bound_frac", 1e-9)
        .option_num("warm_start_slack_bound_frac", 1e-9);
    let problem = |mult| Warm {
        inner: Hs071::new(Fault::None),
        x0: solved.x.clone(),
        mult,
    };
    // The same small barrier parameter from the optimum without its multipliers: Ipopt
    // must first find them.
    let cold = warm_solver.solve(&mut problem(None)).unwrap();
    let warm = warm_solver
        .solve(&mut problem(Some((
            solved.mult_g.clone(),
            solved.mult_x_l.clone(),
            solved.mult_x_u.clone(),
        ))))
        .unwrap();
    assert_optimal(&warm);
    assert!(
        warm.iterations < cold.iterations,
        "warm {} vs cold {} iterations",
        warm.iterations,
        cold.iterations
    );
    for (a, b) in warm.mult_g.iter().zip(&solved.mult_g) {
        assert!((a - b).abs() < 1e-6 * b.abs().max(1.0), "{a} vs {b}");
    }
}

#[test]
fn a_non_finite_starting_multiplier_is_an_error() {
    let mut p = Warm {
        inner: Hs071::new(Fault::None),
        x0: vec![1.0, 5.0, 5.0, 1.0],
        mult: Some((vec![0.0, f64::NAN], vec![0.0; 4], vec![0.0; 4])),
    };
    let e = quiet().solve(&mut p).unwrap_err();
    assert!(
        e.to_string().contains("initial constraint multipliers[1]"),
        "{e}"
    );
}
