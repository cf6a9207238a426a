//! Unit tests of the enclosure modes (Bernstein, Extrema, Grid) and their gradients.

use super::*;
use mcmotion_core::scalar::{dual_gradient, dual_variable};

/// SplitMix64: tiny, deterministic, good enough for test inputs.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Coefficients in `s` from scaled coefficients `c_i` (of `t = s / w`), so shapes stay
/// interesting whatever `w` is.
fn unscale(c: &[f64], w: f64) -> Vec<f64> {
    c.iter()
        .enumerate()
        .map(|(i, ci)| ci / w.powi(i as i32))
        .collect()
}

/// A random polynomial of degree `k` in `s` and a random half-width.
fn random_poly(rng: &mut Rng, k: usize) -> (Vec<f64>, f64) {
    let w = rng.uniform(0.05, 2.0);
    let c: Vec<f64> = (0..=k).map(|_| rng.uniform(-1.0, 1.0)).collect();
    (unscale(&c, w), w)
}

/// Size of the values involved, for relative tolerances.
fn scale(a: &[f64], w: f64) -> f64 {
    1.0 + a
        .iter()
        .enumerate()
        .map(|(i, ai)| (ai * w.powi(i as i32)).abs())
        .sum::<f64>()
}

fn values(mode: Enclosure, a: &[f64], w: f64) -> Vec<f64> {
    let mut out = Vec::new();
    enclosure_values(mode, a, &w, &mut out);
    out
}

fn max_min(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(hi, lo), &x| {
            (hi.max(x), lo.min(x))
        })
}

const SAMPLES: usize = 10_000;

fn sample_time(w: f64, p: usize) -> f64 {
    -w + 2.0 * w * p as f64 / (SAMPLES - 1) as f64
}

/// `(max, min)` over 10k uniform samples.
fn sampled_max_min(a: &[f64], w: f64) -> (f64, f64) {
    let v: Vec<f64> = (0..SAMPLES)
        .map(|p| eval_poly(a, &sample_time(w, p)))
        .collect();
    max_min(&v)
}

/// Maximum of `sign * g` by dense sampling refined with golden-section search around the best
/// sample: independent of the root finder under test.
fn refined_max(a: &[f64], w: f64, sign: f64) -> f64 {
    let f = |s: f64| sign * eval_poly(a, &s);
    let best = (0..SAMPLES)
        .max_by(|&p, &q| f(sample_time(w, p)).total_cmp(&f(sample_time(w, q))))
        .unwrap();
    let (mut l, mut r) = (
        sample_time(w, best.saturating_sub(1)),
        sample_time(w, (best + 1).min(SAMPLES - 1)),
    );
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (x1, x2) = (r - g * (r - l), l + g * (r - l));
        if f(x1) < f(x2) {
            l = x1;
        } else {
            r = x2;
        }
    }
    f(l).max(f(r)).max(f(sample_time(w, best)))
}

// ---------------------------------------------------------------- Bernstein

#[test]
fn bernstein_matrix_k2_by_hand() {
    // b0 = g(-w), b1 = a0 - a2 w^2 (tangents at the ends meet at t = 0), b2 = g(w).
    let m = bernstein_matrix(2);
    assert_eq!(
        m,
        vec![
            vec![1.0, -1.0, 1.0],
            vec![1.0, 0.0, -1.0],
            vec![1.0, 1.0, 1.0]
        ]
    );
    assert_eq!(bernstein_matrix(0), vec![vec![1.0]]);
    assert_eq!(bernstein_matrix(1), vec![vec![1.0, -1.0], vec![1.0, 1.0]]);
}

#[test]
fn bernstein_form_reproduces_polynomial() {
    // The coefficients are the polynomial's exact Bernstein representation, not merely bounds.
    let mut rng = Rng(1);
    for k in 0..=10 {
        let (a, w) = random_poly(&mut rng, k);
        let b = values(Enclosure::Bernstein, &a, w);
        let binom =
            |n: usize, r: usize| (0..r).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64);
        for _ in 0..50 {
            let u = rng.uniform(0.0, 1.0);
            let bern: f64 = b
                .iter()
                .enumerate()
                .map(|(j, bj)| bj * binom(k, j) * u.powi(j as i32) * (1.0 - u).powi((k - j) as i32))
                .sum();
            let g = eval_poly(&a, &(w * (2.0 * u - 1.0)));
            assert!(
                (bern - g).abs() <= 1e-12 * scale(&a, w),
                "k={k}: {bern} vs {g}"
            );
        }
    }
}

#[test]
fn bernstein_coefficients_bound_the_polynomial() {
    let mut rng = Rng(2);
    for k in 1..=8 {
        for _ in 0..20 {
            let (a, w) = random_poly(&mut rng, k);
            let (bmax, bmin) = max_min(&values(Enclosure::Bernstein, &a, w));
            let (gmax, gmin) = sampled_max_min(&a, w);
            let (emax, emin) = max_min_on_interval(&a, w);
            let tol = 1e-13 * scale(&a, w);
            assert!(
                bmax >= gmax - tol && bmin <= gmin + tol,
                "k={k}: hull misses samples"
            );
            assert!(
                bmax >= emax - tol && bmin <= emin + tol,
                "k={k}: hull misses extrema"
            );
        }
    }
}

#[test]
fn bernstein_end_coefficients_are_end_values() {
    for k in 0..=MAX_BERNSTEIN_ORDER {
        let m = bernstein_matrix(k);
        for (i, (first, last)) in m[0].iter().zip(&m[k]).enumerate() {
            assert_eq!(*first, if i % 2 == 0 { 1.0 } else { -1.0 });
            assert_eq!(*last, 1.0);
        }
    }
    let mut rng = Rng(3);
    for k in 1..=8 {
        let (a, w) = random_poly(&mut rng, k);
        let b = values(Enclosure::Bernstein, &a, w);
        let tol = 1e-14 * scale(&a, w);
        assert!((b[0] - eval_poly(&a, &-w)).abs() <= tol);
        assert!((b[k] - eval_poly(&a, &w)).abs() <= tol);
    }
}

#[test]
fn bernstein_of_constant_is_constant() {
    for k in 0..=12 {
        let mut a = vec![0.0; k + 1];
        a[0] = 3.7;
        let b = values(Enclosure::Bernstein, &a, 0.8);
        assert_eq!(b, vec![3.7; k + 1]);
    }
}

// ---------------------------------------------------------------- Extrema

#[test]
fn extrema_equal_true_max_min() {
    let mut rng = Rng(4);
    for k in 1..=8 {
        for _ in 0..20 {
            let (a, w) = random_poly(&mut rng, k);
            let v = values(Enclosure::Extrema, &a, w);
            assert_eq!(v.len(), k + 1);
            let (vmax, vmin) = max_min(&v);
            let tol = 1e-12 * scale(&a, w);
            let (tmax, tmin) = (refined_max(&a, w, 1.0), -refined_max(&a, w, -1.0));
            assert!((vmax - tmax).abs() <= tol, "k={k}: max {vmax} vs {tmax}");
            assert!((vmin - tmin).abs() <= tol, "k={k}: min {vmin} vs {tmin}");
            let (omax, omin) = max_min_on_interval(&a, w);
            assert!((omax - vmax).abs() <= tol && (omin - vmin).abs() <= tol);
        }
    }
}

#[test]
fn extrema_find_all_chebyshev_extrema() {
    // T_K has K - 1 interior extrema at cos(j pi / K), alternating +-1: the maximum count.
    let w = 0.6;
    for k in 1..=10 {
        let (mut t0, mut t1) = (vec![1.0], vec![0.0, 1.0]);
        for _ in 1..k {
            let mut t2 = vec![0.0; t1.len() + 1];
            for (i, c) in t1.iter().enumerate() {
                t2[i + 1] += 2.0 * c;
            }
            for (i, c) in t0.iter().enumerate() {
                t2[i] -= c;
            }
            (t0, t1) = (t1, t2);
        }
        let a = unscale(&t1, w);
        let v = values(Enclosure::Extrema, &a, w);
        // Ascending time: T_K(cos theta) for theta from pi down to 0.
        for (j, vj) in v.iter().enumerate() {
            let expect = if (k - j) % 2 == 0 { 1.0 } else { -1.0 };
            assert!((vj - expect).abs() < 1e-11, "k={k} j={j}: {vj}");
        }
        let mut s = Vec::new();
        stationary_points(&a, w, &mut s);
        assert_eq!(s.len(), k - 1);
        for (j, sj) in s.iter().enumerate() {
            let expect = w * (std::f64::consts::PI * (k - 1 - j) as f64 / k as f64).cos();
            assert!((sj - expect).abs() < 1e-12, "k={k} j={j}: {sj} vs {expect}");
        }
    }
}

#[test]
fn extrema_stationary_point_near_an_end() {
    let w = 0.7;
    for side in [1.0, -1.0] {
        // g(t) = -(t - r)^2, maximum 0 just inside the end; the end value is -1e-12.
        let r = side * (1.0 - 1e-6);
        let a = unscale(&[-r * r, 2.0 * r, -1.0], w);
        let v = values(Enclosure::Extrema, &a, w);
        assert_eq!(v.len(), 3);
        let (vmax, _) = max_min(&v);
        let end = eval_poly(&a, &(side * w));
        assert!(
            vmax.abs() < 1e-15 && vmax > end + 5e-13,
            "{vmax} vs end {end}"
        );
        // Just outside the end: not a stationary point of the interval, ends only.
        let r = side * (1.0 + 1e-6);
        let a = unscale(&[-r * r, 2.0 * r, -1.0], w);
        let mut s = Vec::new();
        stationary_points(&a, w, &mut s);
        assert!(s.is_empty());
        let v = values(Enclosure::Extrema, &a, w);
        let expect = [eval_poly(&a, &-w), eval_poly(&a, &w), eval_poly(&a, &w)];
        assert_eq!(v.len(), 3);
        for (vi, ei) in v.iter().zip(expect) {
            assert!(
                (vi - ei).abs() <= 1e-14 * scale(&a, w),
                "{v:?} vs {expect:?}"
            );
        }
    }
}

#[test]
fn every_mode_returns_count_values() {
    let mut rng = Rng(5);
    let modes = [
        Enclosure::Bernstein,
        Enclosure::Extrema,
        Enclosure::Grid(1),
        Enclosure::Grid(2),
        Enclosure::Grid(7),
    ];
    for k in 0..=8 {
        let (random, w) = random_poly(&mut rng, k);
        let zero = vec![0.0; k + 1];
        let mut constant = zero.clone();
        constant[0] = -2.0;
        let mut linear = zero.clone();
        if k >= 1 {
            linear[1] = 1.5;
        }
        for a in [&random, &zero, &constant, &linear] {
            for mode in modes {
                assert_eq!(values(mode, a, w).len(), count(mode, k), "{mode:?} k={k}");
            }
        }
    }
    assert_eq!(Enclosure::default(), Enclosure::Bernstein);
    assert_eq!(count(Enclosure::Grid(4), 9), 4);
    assert_eq!(count(Enclosure::Extrema, 5), 6);
}

// ---------------------------------------------------------------- Grid

#[test]
fn grid_values_at_uniform_times() {
    let mut rng = Rng(6);
    let (a, w) = random_poly(&mut rng, 5);
    for k in [2, 3, 5, 11] {
        assert!((grid_fraction(k, 0) - (1.0 / k as f64 - 1.0)).abs() < 1e-15);
        assert!((grid_fraction(k, k - 1) - (1.0 - 1.0 / k as f64)).abs() < 1e-15);
        let v = values(Enclosure::Grid(k), &a, w);
        assert_eq!(v.len(), k);
        for (p, vp) in v.iter().enumerate() {
            let s = -w + w * (2 * p + 1) as f64 / k as f64;
            assert!((vp - eval_poly(&a, &s)).abs() <= 1e-13 * scale(&a, w));
        }
    }
    assert_eq!(values(Enclosure::Grid(1), &a, w), vec![a[0]]);
}

#[test]
fn grid_misses_bump_between_samples() {
    // (t^2 - 4/9) t^2 vanishes at Grid(3)'s cell centres t = 0, +-2/3 but reaches 5/9 at the
    // interval ends, which the grid never samples.
    let w = 1.3;
    let a = unscale(&[0.0, 0.0, -4.0 / 9.0, 0.0, 1.0], w);
    let (gmax, _) = max_min(&values(Enclosure::Grid(3), &a, w));
    let (tmax, _) = max_min_on_interval(&a, w);
    assert!(gmax.abs() < 1e-15);
    assert!((tmax - 5.0 / 9.0).abs() < 1e-14);
    // The guaranteed modes do see it.
    assert!(max_min(&values(Enclosure::Bernstein, &a, w)).0 >= 5.0 / 9.0 - 1e-14);
    assert!((max_min(&values(Enclosure::Extrema, &a, w)).0 - 5.0 / 9.0).abs() < 1e-14);
}

// ---------------------------------------------------------------- Gradients

/// Dual gradients w.r.t. every coefficient and `w` equal central differences of the f64 run.
fn check_gradients(mode: Enclosure, a: &[f64], w: f64) {
    let n = a.len() + 1;
    let ad: Vec<_> = a
        .iter()
        .enumerate()
        .map(|(i, &v)| dual_variable(v, n, i))
        .collect();
    let wd = dual_variable(w, n, a.len());
    let mut out = Vec::new();
    enclosure_values(mode, &ad, &wd, &mut out);
    let base = values(mode, a, w);
    assert_eq!(out.len(), base.len());
    for (o, b) in out.iter().zip(&base) {
        assert!((o.re - b).abs() <= 1e-14 * scale(a, w));
    }
    let grads: Vec<Vec<f64>> = out.iter().map(|o| dual_gradient(o, n)).collect();
    let x: Vec<f64> = a.iter().copied().chain([w]).collect();
    for v in 0..n {
        let h = 1e-6 * x[v].abs().max(1.0);
        let run = |d: f64| {
            let mut y = x.clone();
            y[v] += d;
            values(mode, &y[..n - 1], y[n - 1])
        };
        let (plus, minus) = (run(h), run(-h));
        for c in 0..out.len() {
            let fd = (plus[c] - minus[c]) / (2.0 * h);
            let g = grads[c][v];
            assert!(
                (g - fd).abs() <= 1e-6 * g.abs().max(1.0),
                "{mode:?} value {c} var {v}: dual {g} vs fd {fd}"
            );
        }
    }
}

#[test]
fn gradients_match_finite_differences_bernstein_and_grid() {
    let mut rng = Rng(7);
    for k in 0..=7 {
        let (a, w) = random_poly(&mut rng, k);
        let w = w.max(0.3); // keep a_i = c_i / w^i moderate for the differences
        for mode in [Enclosure::Bernstein, Enclosure::Grid(1), Enclosure::Grid(6)] {
            check_gradients(mode, &a, w);
        }
    }
}

#[test]
fn gradients_match_finite_differences_extrema() {
    // g'(t) = 2 (t + 0.55)(t - 0.05)(t - 0.6): three simple interior stationary points.
    let w = 0.8;
    let d = [0.033, -0.655, -0.2, 2.0]; // 2 (t^3 - 0.1 t^2 - 0.3275 t + 0.0165)
    let mut c = vec![0.3];
    c.extend(d.iter().enumerate().map(|(i, di)| di / (i + 1) as f64));
    check_gradients(Enclosure::Extrema, &unscale(&c, w), w);

    // Random polynomials whose stationary points are simple and away from the ends.
    let mut rng = Rng(8);
    let mut checked_with_interior = 0;
    for _ in 0..200 {
        let k = 2 + (rng.next_u64() % 6) as usize;
        let (a, w) = random_poly(&mut rng, k);
        let w = w.max(0.3);
        let mut s = Vec::new();
        stationary_points(&a, w, &mut s);
        let second: Vec<f64> = (2..=k).map(|i| (i * (i - 1)) as f64 * a[i]).collect();
        let non_degenerate = s
            .iter()
            .all(|&si| si.abs() < w * (1.0 - 1e-2) && eval_poly(&second, &si).abs() * w * w > 1e-2);
        if !s.is_empty() && non_degenerate {
            check_gradients(Enclosure::Extrema, &a, w);
            checked_with_interior += 1;
        }
    }
    assert!(
        checked_with_interior >= 50,
        "only {checked_with_interior} cases"
    );
}
