//! The condensing solver against dense linear algebra on KKT matrices of Ipopt's shape.

use super::condensed::{Condensed, Outcome};
use nalgebra::{DMatrix, DVector};

/// A deterministic generator (64-bit LCG) of numbers in [-1, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// Triplets (1-based) of a symmetric matrix built entry by entry, lower triangle.
#[derive(Default)]
struct Triplets {
    rows: Vec<i32>,
    cols: Vec<i32>,
    vals: Vec<f64>,
}

impl Triplets {
    fn push(&mut self, i: usize, j: usize, v: f64) {
        self.rows.push(i as i32 + 1);
        self.cols.push(j as i32 + 1);
        self.vals.push(v);
    }

    fn dense(&self, n: usize) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(n, n);
        for ((&i, &j), &v) in self.rows.iter().zip(&self.cols).zip(&self.vals) {
            let (i, j) = (i as usize - 1, j as usize - 1);
            a[(i, j)] += v;
            if i != j {
                a[(j, i)] += v;
            }
        }
        a
    }
}

/// How a test KKT matrix is made.
struct Shape {
    nx: usize,
    nc: usize,
    nd: usize,
    /// Added to W's diagonal (negative: an indefinite Hessian).
    w_shift: f64,
    /// The restoration phase's `n`, `p` variables on every row.
    resto: bool,
    delta_c: f64,
}

/// Ipopt's augmented system `[x, (n, p), s, c, d]`: banded rows over the variables as a
/// motion's intervals are.
fn kkt(shape: &Shape, seed: u64) -> (usize, Triplets) {
    let mut r = Rng(seed);
    let Shape { nx, nc, nd, .. } = *shape;
    let np = if shape.resto { 2 * (nc + nd) } else { 0 };
    let (x0, s0) = (0, nx + np);
    let c0 = s0 + nd;
    let d0 = c0 + nc;
    let n = d0 + nd;
    let mut t = Triplets::default();
    let band = 6.min(nx);
    for i in 0..nx {
        t.push(x0 + i, x0 + i, 4.0 + r.next() + shape.w_shift);
        for j in i.saturating_sub(band)..i {
            t.push(x0 + i, x0 + j, 0.5 * r.next());
        }
    }
    // Duplicated diagonal entries (D_x added to W's diagonal as Ipopt does).
    for i in 0..nx {
        t.push(x0 + i, x0 + i, 0.5 + 0.5 * r.next().abs());
    }
    for i in 0..np {
        t.push(nx + i, nx + i, 1.0 + r.next().abs());
    }
    let row = |t: &mut Triplets, r: &mut Rng, row: usize, k: usize, of: usize| {
        let lo = (k * nx) / of.max(1);
        for j in lo..(lo + band).min(nx) {
            t.push(row, x0 + j, r.next());
        }
    };
    for k in 0..nc {
        row(&mut t, &mut r, c0 + k, k, nc);
        t.push(c0 + k, c0 + k, -shape.delta_c);
    }
    for k in 0..nd {
        row(&mut t, &mut r, d0 + k, k, nd);
        t.push(s0 + k, s0 + k, 10f64.powf(4.0 * r.next()));
        t.push(d0 + k, s0 + k, -1.0);
        t.push(d0 + k, d0 + k, 0.0);
    }
    if shape.resto {
        for k in 0..nc + nd {
            let rowk = if k < nc { c0 + k } else { d0 + k - nc };
            t.push(rowk, nx + 2 * k, 1.0);
            t.push(rowk, nx + 2 * k + 1, -1.0);
        }
    }
    (n, t)
}

fn negative_eigenvalues(a: &DMatrix<f64>) -> usize {
    a.clone()
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .filter(|&&e| e < 0.0)
        .count()
}

fn check(shape: &Shape, seed: u64) -> usize {
    let (n, t) = kkt(shape, seed);
    let a = t.dense(n);
    let mut c = Condensed::new(n, &t.rows, &t.cols);
    let Outcome::Inertia(neg) = c.factorize(&t.vals) else {
        panic!("a nonsingular matrix came out singular");
    };
    assert_eq!(neg, negative_eigenvalues(&a), "inertia");
    let x_true = DVector::from_fn(n, |i, _| (i as f64 * 0.37).sin());
    let b = &a * &x_true;
    let mut x = b.as_slice().to_vec();
    c.solve(&mut x);
    let x = DVector::from_vec(x);
    let err = (&x - &x_true).norm() / x_true.norm();
    assert!(err < 1e-8, "relative error {err:e}");
    neg
}

#[test]
fn a_convex_kkt_matrix_has_ipopts_inertia_and_solves() {
    let shape = Shape {
        nx: 40,
        nc: 6,
        nd: 60,
        w_shift: 0.0,
        resto: false,
        delta_c: 0.0,
    };
    for seed in 1..6 {
        assert_eq!(check(&shape, seed), shape.nc + shape.nd);
    }
}

#[test]
fn an_indefinite_hessian_shows_in_the_inertia() {
    let shape = Shape {
        nx: 30,
        nc: 4,
        nd: 10,
        w_shift: -9.0,
        resto: false,
        delta_c: 1e-8,
    };
    for seed in 1..6 {
        assert!(check(&shape, seed) > shape.nc + shape.nd);
    }
}

#[test]
fn the_restoration_phase_condenses_every_row() {
    let shape = Shape {
        nx: 25,
        nc: 5,
        nd: 30,
        w_shift: 0.0,
        resto: true,
        delta_c: 0.0,
    };
    for seed in 1..4 {
        assert_eq!(check(&shape, seed), shape.nc + shape.nd);
    }
}

/// A matrix whose second equality row repeats the first (12 variables, 2 equality rows, 5
/// inequality rows), and the triplets of its rows' diagonals `(c rows, d rows)`.
fn repeated_row(seed: u64) -> (Shape, usize, Triplets, Vec<usize>, Vec<usize>) {
    let shape = Shape {
        nx: 12,
        nc: 2,
        nd: 5,
        w_shift: 0.0,
        resto: false,
        delta_c: 0.0,
    };
    let (n, mut t) = kkt(&shape, seed);
    // Copy the first equality row's entries onto the second (same columns, same values).
    let (c0, c1) = (12 + 5, 12 + 5 + 1);
    let first: Vec<(i32, f64)> = t
        .rows
        .iter()
        .zip(&t.cols)
        .zip(&t.vals)
        .filter(|((&r, &col), _)| r as usize == c0 + 1 && col as usize <= 12)
        .map(|((_, &col), &v)| (col, v))
        .collect();
    for k in 0..t.rows.len() {
        if t.rows[k] as usize == c1 + 1 && (t.cols[k] as usize) <= 12 {
            t.vals[k] = 0.0;
        }
    }
    for (col, v) in first {
        t.push(c1, col as usize - 1, v);
    }
    let diagonal = |lo: usize, hi: usize| -> Vec<usize> {
        (0..t.rows.len())
            .filter(|&k| t.rows[k] == t.cols[k] && (lo..hi).contains(&(t.rows[k] as usize - 1)))
            .collect()
    };
    let d0 = c0 + shape.nc;
    let (c_diag, d_diag) = (diagonal(c0, d0), diagonal(d0, n));
    (shape, n, t, c_diag, d_diag)
}

/// Ipopt's answer to a singular matrix: `-δc` on the equality rows' diagonal and `-δd` on
/// the inequality rows'.
fn regularise(t: &mut Triplets, (c_diag, d_diag): (&[usize], &[usize]), delta: f64) {
    for &k in c_diag.iter().chain(d_diag) {
        t.vals[k] = -delta;
    }
}

#[test]
fn a_repeated_equality_row_is_singular_until_ipopt_regularises_it() {
    let (shape, n, mut t, c_diag, d_diag) = repeated_row(7);
    let mut c = Condensed::new(n, &t.rows, &t.cols);
    assert_eq!(c.factorize(&t.vals), Outcome::Singular(1));
    regularise(&mut t, (&c_diag, &d_diag), 1e-8);
    assert_eq!(c.factorize(&t.vals), Outcome::Inertia(shape.nc + shape.nd));
}

/// Ipopt's unperturbed try at a new matrix is answered singular, without a factorisation,
/// where the matrix before was singular as it was; every other try is factorised.
#[test]
fn a_new_matrix_is_answered_singular_where_the_one_before_was() {
    let (shape, n, mut t, c_diag, d_diag) = repeated_row(7);
    let rows = (c_diag.as_slice(), d_diag.as_slice());
    let mut c = Condensed::new(n, &t.rows, &t.cols);
    assert_eq!(c.factorize(&t.vals), Outcome::Singular(1));
    assert!(!c.answered);
    regularise(&mut t, rows, 1e-8);
    assert_eq!(c.factorize(&t.vals), Outcome::Inertia(shape.nc + shape.nd));
    // The next iteration: new values, the same repeated row, unperturbed again.
    let next = |t: &mut Triplets, f: f64| {
        for k in 0..t.rows.len() {
            if t.rows[k] != t.cols[k] && (t.cols[k] as usize) <= shape.nx {
                t.vals[k] *= f;
            }
        }
    };
    next(&mut t, 1.1);
    regularise(&mut t, rows, 0.0);
    assert_eq!(c.factorize(&t.vals), Outcome::Singular(1));
    assert!(c.answered);
    let mut b = vec![1.0; n];
    assert!(!c.solve(&mut b), "no factor to solve with");
    assert_eq!(b, vec![1.0; n]);
    // Ipopt's next try is factorised, and solves.
    regularise(&mut t, rows, 1e-8);
    assert_eq!(c.factorize(&t.vals), Outcome::Inertia(shape.nc + shape.nd));
    assert!(!c.answered);
    solves_like_dense(&mut c, &t, n);
    // A first try that already carries `δd` (Ipopt found the Jacobian degenerate) is
    // factorised.
    next(&mut t, 1.1);
    assert_eq!(c.factorize(&t.vals), Outcome::Inertia(shape.nc + shape.nd));
    assert!(!c.answered);
    // The matrix before was not singular as it was: the next first try is factorised too.
    next(&mut t, 1.1);
    regularise(&mut t, rows, 0.0);
    assert_eq!(c.factorize(&t.vals), Outcome::Singular(1));
    assert!(!c.answered);
    // Matrices without the repeated row after a singular one: answered singular (the
    // rule's cost, a step with `δc`) three times in a row at most, then factorised.
    let (_, _, mut independent, _, _) = repeated_row(7);
    let c1 = 12 + 5 + 1;
    let k = (0..independent.rows.len())
        .find(|&k| {
            independent.rows[k] as usize == c1 + 1
                && (independent.cols[k] as usize) <= 12
                && independent.vals[k] != 0.0
        })
        .expect("an entry of the repeated row");
    independent.vals[k] += 1.0;
    let expected = Outcome::Inertia(negative_eigenvalues(&independent.dense(n)));
    for answered in [true, true, true, false] {
        next(&mut independent, 1.1);
        regularise(&mut independent, rows, 0.0);
        let outcome = c.factorize(&independent.vals);
        assert_eq!(c.answered, answered);
        if answered {
            assert_eq!(outcome, Outcome::Singular(1));
            regularise(&mut independent, rows, 1e-8);
            assert!(matches!(
                c.factorize(&independent.vals),
                Outcome::Inertia(_)
            ));
        } else {
            assert_eq!(outcome, expected);
        }
    }
    solves_like_dense(&mut c, &independent, n);
}

#[test]
fn a_slack_pivot_that_changes_sign_recomputes_the_roles() {
    let shape = Shape {
        nx: 10,
        nc: 1,
        nd: 8,
        w_shift: 0.0,
        resto: false,
        delta_c: 0.0,
    };
    let (n, mut t) = kkt(&shape, 3);
    let mut c = Condensed::new(n, &t.rows, &t.cols);
    assert!(matches!(c.factorize(&t.vals), Outcome::Inertia(_)));
    assert_eq!(c.analyses, 1);
    // The first slack's diagonal turns negative: it is no leaf any more.
    let s0 = 10 + 1;
    let k = (0..t.rows.len())
        .find(|&k| t.rows[k] as usize == s0 && t.cols[k] as usize == s0)
        .expect("the slack's diagonal");
    t.vals[k] = -2.0;
    let a = t.dense(n);
    let Outcome::Inertia(neg) = c.factorize(&t.vals) else {
        panic!("singular");
    };
    assert_eq!(c.analyses, 2);
    assert_eq!(neg, negative_eigenvalues(&a));
}

/// Adds `delta` to the first diagonal triplet of each index in `range` (the pattern stays).
fn shift_diagonal(t: &mut Triplets, range: std::ops::Range<usize>, delta: f64) {
    let mut done = vec![false; range.end];
    for k in 0..t.rows.len() {
        let i = t.rows[k] as usize - 1;
        if t.rows[k] == t.cols[k] && range.contains(&i) && !done[i] {
            done[i] = true;
            t.vals[k] += delta;
        }
    }
}

fn solves_like_dense(c: &mut Condensed, t: &Triplets, n: usize) {
    let a = t.dense(n);
    let x_true = DVector::from_fn(n, |i, _| (i as f64 * 0.37).cos());
    let b = &a * &x_true;
    let mut x = b.as_slice().to_vec();
    c.solve(&mut x);
    let err = (DVector::from_vec(x) - &x_true).norm() / x_true.norm();
    assert!(err < 1e-8, "relative error {err:e}");
}

#[test]
fn inertia_corrections_start_from_the_first_condensed_matrix() {
    let shape = Shape {
        nx: 30,
        nc: 4,
        nd: 40,
        w_shift: -9.0,
        resto: false,
        delta_c: 0.0,
    };
    let (n, mut t) = kkt(&shape, 5);
    let (nx, nd) = (shape.nx, shape.nd);
    let mut c = Condensed::new(n, &t.rows, &t.cols);
    let Outcome::Inertia(first) = c.factorize(&t.vals) else {
        panic!("singular");
    };
    assert!(
        first > shape.nc + nd,
        "the test needs a wrong inertia first"
    );
    // Ipopt's correction: the same delta on the variables' and the slacks' diagonals.
    let mut delta = 0.0;
    for step in [1e-4, 1e-2, 1.0, 100.0] {
        shift_diagonal(&mut t, 0..nx, step - delta);
        shift_diagonal(&mut t, nx..nx + nd, step - delta);
        delta = step;
        let Outcome::Inertia(neg) = c.factorize(&t.vals) else {
            panic!("singular");
        };
        assert_eq!(neg, negative_eigenvalues(&t.dense(n)), "delta {step}");
        solves_like_dense(&mut c, &t, n);
    }
    assert_eq!((c.shifted, c.analyses), (4, 1));
    // A regularised Jacobian (delta_d > 0) moves each weight differently: condensed again.
    shift_diagonal(&mut t, nx + nd + shape.nc..n, -1e-6);
    let before = c.shifted;
    assert!(matches!(c.factorize(&t.vals), Outcome::Inertia(_)));
    assert_eq!(c.shifted, before);
    solves_like_dense(&mut c, &t, n);
}

/// A motion's KKT matrix as mcmotion lays it out: `dofs` control-point sequences of `steps`
/// points, dof by dof; each interval (4 consecutive points of every dof) a dense Hessian
/// block and inequality rows over it; each of three phases a duration on its intervals,
/// which touches about twice as many variables as a control point does. The condensed
/// envelope comes out at most the time-major order's, whatever the variable numbering
/// (measured 0.98 of it; plain reverse Cuthill-McKee, with the durations among its levels,
/// gave 1.14).
#[test]
fn a_motion_is_ordered_by_time_not_by_dof() {
    let (dofs, steps, phases) = (20, 30, 3);
    let nx = dofs * steps + phases;
    let var = |d: usize, i: usize| d * steps + i;
    let mut r = Rng(7);
    let mut t = Triplets::default();
    let intervals = steps - 3;
    let rows_per = 5;
    let nd = intervals * rows_per;
    let (s0, d0) = (nx, nx + nd);
    let n = d0 + nd;
    for v in 0..nx {
        t.push(v, v, 50.0 + r.next());
    }
    for k in 0..intervals {
        let mut window: Vec<usize> = (0..dofs)
            .flat_map(|d| (k..k + 4).map(move |i| var(d, i)))
            .collect();
        window.push(dofs * steps + k * phases / intervals);
        window.sort_unstable();
        for (a, &va) in window.iter().enumerate() {
            for &vb in &window[..a] {
                t.push(va, vb, 0.01 * r.next());
            }
        }
        for q in 0..rows_per {
            let row = d0 + k * rows_per + q;
            for &v in &window {
                t.push(row, v, r.next());
            }
            t.push(
                s0 + k * rows_per + q,
                s0 + k * rows_per + q,
                1.0 + r.next().abs(),
            );
            t.push(row, s0 + k * rows_per + q, -1.0);
            t.push(row, row, 0.0);
        }
    }
    let a = t.dense(n);
    let mut c = Condensed::new(n, &t.rows, &t.cols);
    let Outcome::Inertia(neg) = c.factorize(&t.vals) else {
        panic!("singular");
    };
    assert_eq!(neg, negative_eigenvalues(&a));
    // Each interval's group spans 81 nodes, two blocks of the blocked product.
    solves_like_dense(&mut c, &t, n);
    // Time-major: point i of dof d reaches back to point i - 3 of dof 0; the durations last.
    let ideal: usize = (0..steps)
        .flat_map(|i| (0..dofs).map(move |d| i.min(3) * dofs + d + 1))
        .sum::<usize>()
        + phases * nx;
    let (order, envelope) = c.condensed_size();
    assert_eq!(order, nx);
    assert!(
        envelope as f64 <= 1.05 * ideal as f64,
        "envelope {envelope} against {ideal} time-major"
    );
}

#[test]
fn many_hubs_solve_alike_on_one_thread_and_two() {
    // More inequality rows than one task of the solve's hub loops takes.
    let shape = Shape {
        nx: 200,
        nc: 10,
        nd: 1300,
        w_shift: 0.0,
        resto: false,
        delta_c: 0.0,
    };
    let (n, t) = kkt(&shape, 7);
    let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
    let mut b = vec![0.0; n];
    for ((&i, &j), &v) in t.rows.iter().zip(&t.cols).zip(&t.vals) {
        let (i, j) = (i as usize - 1, j as usize - 1);
        b[i] += v * x_true[j];
        if i != j {
            b[j] += v * x_true[i];
        }
    }
    let solve = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        pool.install(|| {
            let mut c = Condensed::new(n, &t.rows, &t.cols);
            assert_eq!(c.factorize(&t.vals), Outcome::Inertia(shape.nc + shape.nd));
            let mut x = b.clone();
            assert!(c.solve(&mut x));
            x
        })
    };
    let (one, two) = (solve(1), solve(2));
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&one), bits(&two));
    let err = one
        .iter()
        .zip(&x_true)
        .map(|(x, t)| (x - t).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-8, "largest error {err:e}");
}
