//! Jet recurrences against closed forms, finite differences, quadrature and duals.

// The by-reference operator impls are under test, so the references are deliberate.
#![allow(clippy::op_ref)]

use super::Jet;
use crate::scalar::{dual_gradient, dual_variable, sdual_variable};
use crate::Scalar;
use num_dual::{DualDVec64, DualSVec64};
use std::f64::consts::{FRAC_PI_2, PI};

/// splitmix64: a tiny deterministic generator, so every test sees the same inputs.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn jet<const K: usize>(&mut self, c0: (f64, f64), rest: (f64, f64)) -> Jet<f64, K> {
        Jet::from_fn(|i| {
            if i == 0 {
                self.uniform(c0.0, c0.1)
            } else {
                self.uniform(rest.0, rest.1)
            }
        })
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[track_caller]
fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(close(a, b, tol), "{what}: {a} vs {b} (diff {:e})", a - b);
}

#[track_caller]
fn assert_jets_close<const K: usize>(a: &Jet<f64, K>, b: &Jet<f64, K>, tol: f64, what: &str) {
    for (i, (x, y)) in a.iter().zip(b.iter()).enumerate() {
        assert_close(*x, *y, tol, &format!("{what}, coefficient {i}"));
    }
}

/// `a + b s`.
fn linear<const K: usize>(a: f64, b: f64) -> Jet<f64, K> {
    Jet::from_fn(|i| [a, b, 0.0][i.min(2)])
}

fn factorial(k: usize) -> f64 {
    (1..=k).map(|i| i as f64).product()
}

#[test]
fn constructors_and_accessors() {
    let x = Jet::<f64, 3>::variable(2.5);
    assert_eq!(x.coeffs_f64(), vec![2.5, 1.0, 0.0, 0.0]);
    assert_eq!(
        Jet::<f64, 3>::constant(4.0).coeffs_f64(),
        vec![4.0, 0.0, 0.0, 0.0]
    );
    assert_eq!(Jet::<f64, 2>::from_f64(-1.0), Jet::constant(-1.0));
    let mut y = Jet::<f64, 3>::from_fn(|i| i as f64 * 10.0);
    assert_eq!(*y.coeff(2), 20.0);
    *y.coeff_mut(3) = 7.0;
    assert_eq!(
        y.iter().copied().collect::<Vec<_>>(),
        vec![0.0, 10.0, 20.0, 7.0]
    );
    assert_eq!(*y.value(), 0.0);
    assert_eq!(Jet::<f64, 3>::ORDER, 3);
    assert_eq!(Jet::<f64, 0>::variable(1.5).coeffs_f64(), vec![1.5]);
    // Copy for Copy scalars.
    let z = y;
    assert_eq!(z, y);
    let k = 3.0;
    assert_eq!(y.scale(&k).coeffs_f64(), vec![0.0, 30.0, 60.0, 21.0]);
    assert_eq!(y.add_scalar(&k).coeffs_f64(), vec![3.0, 10.0, 20.0, 7.0]);
}

#[test]
#[should_panic(expected = "coefficient 4 of a jet of order 3")]
fn coefficient_out_of_range_panics() {
    let _ = Jet::<f64, 3>::variable(0.0).coeff(4);
}

#[test]
fn f64_and_jet_arithmetic_agree_with_coefficientwise_rules() {
    let mut rng = Rng(1);
    let x: Jet<f64, 4> = rng.jet((-1.0, 1.0), (-1.0, 1.0));
    let y: Jet<f64, 4> = rng.jet((-1.0, 1.0), (-1.0, 1.0));
    let sum: Vec<f64> = x.iter().zip(y.iter()).map(|(a, b)| a + b).collect();
    let diff: Vec<f64> = x.iter().zip(y.iter()).map(|(a, b)| a - b).collect();
    assert_eq!((x + y).coeffs_f64(), sum);
    assert_eq!((x + &y).coeffs_f64(), sum);
    assert_eq!((&x + y).coeffs_f64(), sum);
    assert_eq!((&x + &y).coeffs_f64(), sum);
    assert_eq!((x - y).coeffs_f64(), diff);
    assert_eq!((&x - y).coeffs_f64(), diff);
    assert_eq!((&x - &y).coeffs_f64(), diff);
    assert_eq!((-x).coeffs_f64(), x.iter().map(|a| -a).collect::<Vec<_>>());
    assert_eq!((-&x).coeffs_f64(), (-x).coeffs_f64());
    assert_eq!((x * 2.0).coeffs_f64(), (2.0 * x).coeffs_f64());
    assert_eq!(
        (x * 2.0).coeffs_f64(),
        x.iter().map(|a| a * 2.0).collect::<Vec<_>>()
    );
    assert_eq!(
        (x / 4.0).coeffs_f64(),
        x.iter().map(|a| a / 4.0).collect::<Vec<_>>()
    );
    assert_eq!((x + 1.5).coeffs_f64()[1..], x.coeffs_f64()[1..]);
    assert_eq!((x + 1.5).coeffs_f64()[0], x.coeffs_f64()[0] + 1.5);
    assert_eq!((1.5 + x), (x + 1.5));
    let rsub = (1.5 - x).coeffs_f64();
    assert_eq!(rsub[0], 1.5 - x.coeff(0));
    assert_eq!(rsub[1..], (-x).coeffs_f64()[1..]);
    let rdiv = 2.0 / x;
    assert_jets_close(&(rdiv * x), &Jet::from_f64(2.0), 1e-13, "f64 / jet");
    assert_eq!((x - 1.5).coeffs_f64()[0], x.coeffs_f64()[0] - 1.5);
    let mut z = x;
    z += &y;
    z -= y;
    z *= &y;
    z /= y;
    z += 1.0;
    z -= 1.0;
    z *= 3.0;
    z /= 3.0;
    assert_jets_close(&z, &x, 1e-13, "assign-op round trip");
    // Products: explicit Cauchy sums, truncated at order 4.
    let p = x * y;
    for k in 0..=4 {
        let want: f64 = (0..=k).map(|i| x.coeff(i) * y.coeff(k - i)).sum();
        assert_close(*p.coeff(k), want, 1e-15, "cauchy product");
    }
    assert_eq!(p, &x * &y);
    assert_eq!(p, x * &y);
    assert_eq!(p, &x * y);
    assert_jets_close(&x.sq(), &(x * x), 1e-15, "sq");
}

#[test]
fn fused_jet_updates_match_plain_arithmetic() {
    let mut rng = Rng(2);
    let a: Jet<f64, 5> = rng.jet((-1.0, 1.0), (-1.0, 1.0));
    let b: Jet<f64, 5> = rng.jet((-1.0, 1.0), (-1.0, 1.0));
    let mut acc: Jet<f64, 5> = rng.jet((-1.0, 1.0), (-1.0, 1.0));
    let plain = acc + a * b - b * b + a * 0.5;
    acc.add_mul_assign(&a, &b);
    acc.sub_mul_assign(&b, &b);
    acc.add_scaled_assign(&a, 0.5);
    assert_jets_close(&acc, &plain, 1e-14, "fused updates");
    assert_eq!(a.mul_ref(&b), a * b);
    assert_eq!(Scalar::re(&a), *a.coeff(0));
}

#[test]
fn exp_of_linear_matches_closed_form() {
    let mut rng = Rng(3);
    for _ in 0..20 {
        let (a, b) = (rng.uniform(-1.0, 1.0), rng.uniform(-2.0, 2.0));
        let e = linear::<8>(a, b).exp();
        for k in 0..=8 {
            let want = a.exp() * b.powi(k as i32) / factorial(k);
            assert_close(*e.coeff(k), want, 1e-14, "exp(a + b s)");
        }
    }
}

#[test]
fn sin_cos_of_linear_match_closed_form() {
    let mut rng = Rng(4);
    for _ in 0..20 {
        let (a, b) = (rng.uniform(-3.0, 3.0), rng.uniform(-2.0, 2.0));
        let x = linear::<8>(a, b);
        let (s, c) = x.sin_cos();
        assert_eq!(s, x.sin());
        assert_eq!(c, x.cos());
        for k in 0..=8 {
            let scale = b.powi(k as i32) / factorial(k);
            let phase = a + k as f64 * FRAC_PI_2;
            assert_close(*s.coeff(k), phase.sin() * scale, 1e-14, "sin(a + b s)");
            assert_close(*c.coeff(k), phase.cos() * scale, 1e-14, "cos(a + b s)");
        }
    }
}

#[test]
fn recip_of_one_minus_bs_is_geometric() {
    let mut rng = Rng(5);
    for _ in 0..20 {
        let b = rng.uniform(-1.5, 1.5);
        let x = linear::<8>(1.0, -b);
        let r = x.recip();
        for k in 0..=8 {
            assert_close(*r.coeff(k), b.powi(k as i32), 1e-14, "1 / (1 - b s)");
        }
        assert_jets_close(&(1.0 / x), &r, 1e-15, "f64 / jet");
        assert_jets_close(&(Jet::from_f64(1.0) / x), &r, 1e-15, "jet / jet");
    }
}

#[test]
fn ln_and_exp_invert_each_other() {
    let mut rng = Rng(6);
    for _ in 0..20 {
        let x: Jet<f64, 6> = rng.jet((0.3, 3.0), (-1.0, 1.0));
        assert_jets_close(&x.ln().exp(), &x, 1e-12, "exp(ln x)");
        let y: Jet<f64, 6> = rng.jet((-2.0, 2.0), (-1.0, 1.0));
        assert_jets_close(&y.exp().ln(), &y, 1e-12, "ln(exp y)");
    }
}

#[test]
fn sqrt_squared_is_identity() {
    let mut rng = Rng(7);
    for _ in 0..20 {
        let x: Jet<f64, 7> = rng.jet((0.2, 4.0), (-1.0, 1.0));
        let r = x.sqrt();
        assert_jets_close(&r.sq(), &x, 1e-12, "sqrt(x)^2");
        assert_jets_close(&(r * r), &x, 1e-12, "sqrt(x) * sqrt(x)");
    }
}

#[test]
fn division_inverts_multiplication() {
    let mut rng = Rng(8);
    for _ in 0..20 {
        let x: Jet<f64, 6> = rng.jet((-2.0, 2.0), (-1.0, 1.0));
        let y: Jet<f64, 6> = rng.jet((0.5, 2.0), (-1.0, 1.0))
            * if rng.uniform(0.0, 1.0) < 0.5 {
                -1.0
            } else {
                1.0
            };
        assert_jets_close(&((x * y) / y), &x, 1e-12, "(x y) / y");
        assert_jets_close(&((x / y) * y), &x, 1e-12, "(x / y) y");
        assert_jets_close(&(x / y), &(x * y.recip()), 1e-12, "x / y == x recip(y)");
    }
}

#[test]
fn atan_inverts_tan() {
    let mut rng = Rng(9);
    for _ in 0..20 {
        let theta: Jet<f64, 6> = rng.jet((-1.2, 1.2), (-1.0, 1.0));
        let (s, c) = theta.sin_cos();
        assert_jets_close(&(s / c).atan(), &theta, 1e-12, "atan(tan theta)");
    }
}

#[test]
fn atan2_recovers_angle_in_all_quadrants() {
    let mut rng = Rng(10);
    for &theta0 in &[0.4, 2.1, 3.05, -3.05, -2.6, -0.9, FRAC_PI_2, -FRAC_PI_2] {
        let mut theta: Jet<f64, 6> = rng.jet((0.0, 0.0), (-1.0, 1.0));
        *theta.coeff_mut(0) = theta0;
        let r: Jet<f64, 6> = rng.jet((0.5, 2.0), (-0.5, 0.5));
        let (s, c) = theta.sin_cos();
        let a = (r * s).atan2(&(r * c));
        assert_jets_close(&a, &theta, 1e-12, &format!("atan2 at theta0 = {theta0}"));
    }
    // The principal branch: angles just past pi come back shifted by -2 pi.
    let theta = Jet::<f64, 3>::variable(PI + 0.1);
    let (s, c) = theta.sin_cos();
    assert_close(*s.atan2(&c).coeff(0), 0.1 - PI, 1e-14, "atan2 branch");
    assert_close(*s.atan2(&c).coeff(1), 1.0, 1e-14, "atan2 branch slope");
}

#[test]
fn powi_matches_repeated_product() {
    let mut rng = Rng(11);
    for _ in 0..10 {
        let x: Jet<f64, 6> = rng.jet((0.5, 2.0), (-1.0, 1.0));
        for n in -3..=5i32 {
            let mut prod = Jet::from_f64(1.0);
            for _ in 0..n.unsigned_abs() {
                prod *= &x;
            }
            let want = if n < 0 { 1.0 / prod } else { prod };
            assert_jets_close(&x.powi(n), &want, 1e-12, &format!("powi({n})"));
        }
        assert_jets_close(&x.powi(13), &(x.powi(6).sq() * x), 1e-12, "powi(13)");
    }
    // Zero constant term: repeated squaring has no division by u_0.
    let s = Jet::<f64, 4>::variable(0.0);
    assert_eq!(s.powi(3).coeffs_f64(), vec![0.0, 0.0, 0.0, 1.0, 0.0]);
    assert_eq!(s.powi(0).coeffs_f64(), vec![1.0, 0.0, 0.0, 0.0, 0.0]);
}

#[test]
fn sin_squared_plus_cos_squared_is_one() {
    let mut rng = Rng(12);
    for _ in 0..20 {
        let x: Jet<f64, 8> = rng.jet((-4.0, 4.0), (-1.5, 1.5));
        let (s, c) = x.sin_cos();
        assert_jets_close(
            &(s.sq() + c.sq()),
            &Jet::from_f64(1.0),
            1e-12,
            "sin^2 + cos^2",
        );
    }
}

/// Written once over `Scalar`: exercises every elementary function and both divisions.
fn composite<S: Scalar>(x: &S) -> S {
    let (s, c) = x.sin_cos();
    let x2 = x.sq();
    s * &x.exp() / (x2.clone() + 1.0)
        + (x2.clone() + 2.0).sqrt()
        + x.atan2(&S::from_f64(2.0))
        + (x2 + 3.0).ln() * c
        + x.powi(3) * 0.1
        - x.powi(-2)
        + x.atan()
}

fn cubic(a: &[f64; 4], s: f64) -> f64 {
    a[0] + s * (a[1] + s * (a[2] + s * a[3]))
}

#[test]
fn composite_matches_finite_differences_and_partial_sums() {
    let mut rng = Rng(13);
    for _ in 0..10 {
        let a = [
            rng.uniform(0.5, 1.5),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ];
        let g = |s: f64| composite(&cubic(&a, s));
        let x = Jet::<f64, 6>::from_fn(|i| if i < 4 { a[i] } else { 0.0 });
        let y = composite(&x);
        assert_close(*y.coeff(0), g(0.0), 1e-14, "c0");
        // Central differences with one Richardson step (error O(h^4), rounding ~1e-10).
        let d1 = |h: f64| (g(h) - g(-h)) / (2.0 * h);
        let d2 = |h: f64| (g(h) - 2.0 * g(0.0) + g(-h)) / (h * h);
        let h = 2e-3;
        let fd1 = (4.0 * d1(h / 2.0) - d1(h)) / 3.0;
        let fd2 = (4.0 * d2(h / 2.0) - d2(h)) / 3.0;
        assert_close(*y.coeff(1), fd1, 1e-6, "c1 vs central difference");
        assert_close(
            *y.coeff(2),
            fd2 / 2.0,
            1e-6,
            "c2 vs second central difference",
        );
        for s in [-0.01, 0.005, 0.01] {
            assert_close(y.eval_f64(s), g(s), 1e-10, "partial sum at small s");
        }
        // Every coefficient up to K: the remainder must shrink like s^(K+1) (a wrong c_j
        // would leave an s^j term, shrinking at most 2^j when s halves).
        let err = |s: f64| (g(s) - y.eval_f64(s)).abs();
        let ratio = err(0.02) / err(0.04);
        assert!(ratio < 0.75 * 0.5f64.powi(6), "remainder ratio {ratio}");
    }
}

#[test]
fn derivative_and_antiderivative_round_trip() {
    let mut rng = Rng(14);
    let x: Jet<f64, 5> = rng.jet((-1.0, 1.0), (-1.0, 1.0));
    let d = x.derivative();
    for k in 0..5 {
        assert_eq!(*d.coeff(k), (k + 1) as f64 * x.coeff(k + 1));
    }
    assert_eq!(*d.coeff(5), 0.0);
    let back = d.antiderivative();
    assert_eq!(*back.coeff(0), 0.0);
    assert_jets_close(
        &(back + *x.coeff(0)),
        &x,
        1e-15,
        "antiderivative(derivative(x)) + c0",
    );
    let a = x.antiderivative();
    assert_eq!(*a.coeff(0), 0.0);
    let da = a.derivative();
    for k in 0..5 {
        assert_close(
            *da.coeff(k),
            *x.coeff(k),
            1e-15,
            "derivative(antiderivative(x))",
        );
    }
    assert_eq!(*da.coeff(5), 0.0, "the dropped s^6 term leaves c_5 at zero");
    assert_eq!(
        Jet::<f64, 3>::variable(2.0).derivative(),
        Jet::from_f64(1.0)
    );
    assert_eq!(
        Jet::<f64, 0>::constant(2.0).derivative(),
        Jet::from_f64(0.0)
    );
    assert_eq!(
        Jet::<f64, 0>::constant(2.0).antiderivative(),
        Jet::from_f64(0.0)
    );
}

#[test]
fn eval_matches_power_sum() {
    let mut rng = Rng(15);
    let x: Jet<f64, 5> = rng.jet((-1.0, 1.0), (-1.0, 1.0));
    for s in [-0.7, 0.0, 0.3, 1.9] {
        let want: f64 = x
            .iter()
            .enumerate()
            .map(|(i, c)| c * s.powi(i as i32))
            .sum();
        assert_close(x.eval(&s), want, 1e-14, "eval");
        assert_close(x.eval_f64(s), want, 1e-14, "eval_f64");
    }
    assert_eq!(Jet::<f64, 0>::constant(3.0).eval(&2.0), 3.0);
    // eval over duals: d/ds of the polynomial at s.
    let sd = dual_variable(0.3, 1, 0);
    let xd = Jet::<DualDVec64, 5>::from_fn(|i| DualDVec64::from_f64(*x.coeff(i)));
    let v = xd.eval(&sd);
    assert_close(v.re, x.eval_f64(0.3), 1e-14, "dual eval value");
    assert_close(
        dual_gradient(&v, 1)[0],
        x.derivative().eval_f64(0.3),
        1e-14,
        "dual eval slope",
    );
}

/// Composite Simpson rule with `n` (even) panels.
fn simpson(f: impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> f64 {
    let h = (hi - lo) / n as f64;
    let inner: f64 = (1..n)
        .map(|i| f(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(lo) + f(hi) + inner) * h / 3.0
}

#[test]
fn integral_of_product_matches_simpson_and_hand_cases() {
    let mut rng = Rng(16);
    for _ in 0..10 {
        let a: Jet<f64, 4> = rng.jet((-1.0, 1.0), (-1.0, 1.0));
        let b: Jet<f64, 4> = rng.jet((-1.0, 1.0), (-1.0, 1.0));
        let lo = rng.uniform(-1.5, 0.0);
        let hi = rng.uniform(0.2, 1.5);
        let want = simpson(|s| a.eval_f64(s) * b.eval_f64(s), lo, hi, 2000);
        assert_close(
            a.integral_of_product(&b, &lo, &hi),
            want,
            1e-11,
            "product integral",
        );
        let w = rng.uniform(0.1, 1.5);
        let want = simpson(|s| a.eval_f64(s).powi(2), -w, w, 2000);
        assert_close(a.integral_of_square(&w), want, 1e-11, "square integral");
        assert_close(
            a.integral_of_square(&w),
            a.integral_of_product(&a, &-w, &w),
            1e-14,
            "sq",
        );
    }
    // (1 + 2s)(3 - s) on [0, 1] = 3 + 5/2 - 2/3.
    let p = Jet::<f64, 1>::from_fn(|i| [1.0, 2.0][i]);
    let q = Jet::<f64, 1>::from_fn(|i| [3.0, -1.0][i]);
    assert_close(
        p.integral_of_product(&q, &0.0, &1.0),
        29.0 / 6.0,
        1e-15,
        "hand case",
    );
    // s * s on [0, 1]: the s^2 term the truncated product would drop.
    let s = Jet::<f64, 1>::variable(0.0);
    assert_close(
        s.integral_of_product(&s, &0.0, &1.0),
        1.0 / 3.0,
        1e-15,
        "untruncated",
    );
    // (1 + s)^2 on [-1, 1] = 2 + 2/3.
    assert_close(
        Jet::<f64, 1>::variable(1.0).integral_of_square(&1.0),
        8.0 / 3.0,
        1e-15,
        "sym",
    );
    // Order 0: plain rectangle.
    let c = Jet::<f64, 0>::constant(3.0);
    assert_close(
        c.integral_of_product(&c, &-1.0, &2.0),
        27.0,
        1e-15,
        "order 0",
    );
    assert_close(c.integral_of_square(&0.5), 9.0, 1e-15, "order 0 sym");
}

/// A parametrised jet pipeline, generic over the coefficient scalar: the input series, its
/// composite, and a cost whose integration bounds depend on the parameters.
fn pipeline<S: Scalar, const K: usize>(p: &[S; 3]) -> (Jet<S, K>, S) {
    let x = Jet::<S, K>::from_fn(|i| match i {
        0 => p[0].clone(),
        1 => p[1].clone(),
        2 => p[0].mul_ref(&p[2]),
        3 => S::from_f64(0.5),
        _ => S::zero(),
    });
    let y = composite(&x);
    let hi = p[1].clone() + 1.0;
    let mut cost = y.integral_of_square(&p[2]);
    cost += x.integral_of_product(&y, &S::from_f64(-0.25), &hi);
    (y, cost)
}

const P0: [f64; 3] = [0.9, -0.4, 0.7];

/// Central differences of every coefficient and of the cost of the f64 pipeline.
fn pipeline_fd<const K: usize>() -> Vec<[f64; 3]> {
    let eps = 1e-6;
    let mut out = vec![[0.0; 3]; K + 2];
    for j in 0..3 {
        let (mut plus, mut minus) = (P0, P0);
        plus[j] += eps;
        minus[j] -= eps;
        let (yp, cp) = pipeline::<f64, K>(&plus);
        let (ym, cm) = pipeline::<f64, K>(&minus);
        for (k, row) in out.iter_mut().take(K + 1).enumerate() {
            row[j] = (yp.coeff(k) - ym.coeff(k)) / (2.0 * eps);
        }
        out[K + 1][j] = (cp - cm) / (2.0 * eps);
    }
    out
}

#[test]
fn jet_over_heap_duals_matches_f64_and_finite_differences() {
    const K: usize = 5;
    let (y, cost) = pipeline::<f64, K>(&P0);
    let pd: [DualDVec64; 3] = std::array::from_fn(|j| dual_variable(P0[j], 3, j));
    let (yd, costd) = pipeline::<DualDVec64, K>(&pd);
    assert_eq!(
        yd.coeffs_f64(),
        y.coeffs_f64(),
        "values equal the f64 jet exactly"
    );
    assert_eq!(costd.re, cost);
    let fd = pipeline_fd::<K>();
    for (k, want) in fd.iter().take(K + 1).enumerate() {
        let g = dual_gradient(yd.coeff(k), 3);
        for j in 0..3 {
            assert_close(g[j], want[j], 1e-6, &format!("d c_{k} / d p_{j}"));
        }
    }
    let g = dual_gradient(&costd, 3);
    for j in 0..3 {
        assert_close(g[j], fd[K + 1][j], 1e-6, &format!("d cost / d p_{j}"));
    }
}

#[test]
fn jet_over_stack_duals_matches_f64_and_finite_differences() {
    const K: usize = 4;
    let (y, cost) = pipeline::<f64, K>(&P0);
    let pd: [DualSVec64<3>; 3] = std::array::from_fn(|j| sdual_variable::<3>(P0[j], j));
    let (yd, costd) = pipeline::<DualSVec64<3>, K>(&pd);
    assert_eq!(
        yd.coeffs_f64(),
        y.coeffs_f64(),
        "values equal the f64 jet exactly"
    );
    assert_eq!(costd.re, cost);
    let fd = pipeline_fd::<K>();
    let grad = |d: &DualSVec64<3>| d.eps.unwrap_generic(nalgebra::Const::<3>, nalgebra::U1);
    for (k, want) in fd.iter().take(K + 1).enumerate() {
        let g = grad(yd.coeff(k));
        for j in 0..3 {
            assert_close(g[j], want[j], 1e-6, &format!("d c_{k} / d p_{j}"));
        }
    }
    let g = grad(&costd);
    for j in 0..3 {
        assert_close(g[j], fd[K + 1][j], 1e-6, &format!("d cost / d p_{j}"));
    }
}

/// The composite at `x0 + s` on order `K`: lower coefficients must not depend on `K`.
fn composite_of_variable<const K: usize>(x0: f64) -> Vec<f64> {
    composite(&Jet::<f64, K>::variable(x0)).coeffs_f64()
}

#[test]
fn generic_code_runs_on_orders_0_1_4_8() {
    let x0 = 0.8;
    let c0 = composite_of_variable::<0>(x0);
    let c1 = composite_of_variable::<1>(x0);
    let c4 = composite_of_variable::<4>(x0);
    let c8 = composite_of_variable::<8>(x0);
    assert_eq!((c0.len(), c1.len(), c4.len(), c8.len()), (1, 2, 5, 9));
    assert_close(c0[0], composite(&x0), 1e-14, "order 0 is the f64 function");
    // Truncation never feeds back into lower orders: identical leading coefficients.
    assert_eq!(c0[..], c8[..1]);
    assert_eq!(c1[..], c8[..2]);
    assert_eq!(c4[..], c8[..5]);
    // Order 1 is a forward-mode derivative: compare with a dual number.
    let d = composite(&sdual_variable::<1>(x0, 0));
    let slope = d.eps.unwrap_generic(nalgebra::Const::<1>, nalgebra::U1)[0];
    assert_close(c1[0], d.re, 1e-15, "order-1 value vs dual");
    assert_close(c1[1], slope, 1e-13, "order-1 jet vs dual");
    // Order 8 against the exact series of a simpler generic function: exp(x0 + s).
    let e = Jet::<f64, 8>::variable(x0).exp();
    for (k, c) in e.iter().enumerate() {
        assert_close(*c, x0.exp() / factorial(k), 1e-14, "exp series");
    }
}
