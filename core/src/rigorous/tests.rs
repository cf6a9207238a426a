//! Directed rounding against error-free transformations, known functions on dense samples,
//! random compositions, extrema, unbounded propagation and the generic kinematics.

use super::{Iv, TaylorModel};
use crate::dynamics::forward_kinematics;
use crate::{BaseKind, Jet, Model, Scalar};

type Tm = TaylorModel<8>;

/// Samples are computed in f64 and carry a few ulps of their own error, while an enclosure is
/// of the exact real function: samples are compared with this relative slack.
const SAMPLE_SLACK: f64 = 1e-13;

/// The exact polynomial `c0 + c1 tau + c2 tau^2 + c3 tau^3`.
fn cubic_model(c: &[f64; 4]) -> Tm {
    Tm::from_coeffs([c[0], c[1], c[2], c[3], 0.0, 0.0, 0.0, 0.0])
}

/// The same cubic in f64.
fn cubic(c: &[f64; 4], t: f64) -> f64 {
    ((c[3] * t + c[2]) * t + c[1]) * t + c[0]
}

/// The model of `tau` itself.
fn tau() -> Tm {
    cubic_model(&[0.0, 1.0, 0.0, 0.0])
}

/// Whether `v` lies in `iv` up to the relative sample slack `slack`.
fn near_in(iv: Iv, v: f64, slack: f64) -> bool {
    let s = slack * (1.0 + v.abs());
    iv.lo - s <= v && v <= iv.hi + s
}

/// Whether the exact real `s + e` lies in `iv`, for an error-free pair (`|e|` at most half
/// the spacing of floats at `s`, so `s + e` is strictly between `s`'s neighbours).
fn holds_exact(iv: Iv, (s, e): (f64, f64)) -> bool {
    (iv.lo < s || (iv.lo == s && e >= 0.0)) && (iv.hi > s || (iv.hi == s && e <= 0.0))
}

/// Knuth's TwoSum: `a + b = s + e` exactly.
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// TwoProduct by fma: `a b = p + e` exactly (no underflow).
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

#[test]
fn directed_rounding_encloses_exact_sums_and_products() {
    let (c1, c2) = (Tm::constant(0.1), Tm::constant(0.2));
    let sum = two_sum(0.1, 0.2);
    assert!(sum.1 != 0.0, "0.1 + 0.2 is inexact");
    assert!(holds_exact(Iv::point(0.1) + Iv::point(0.2), sum));
    assert!(holds_exact((c1 + 0.2).eval(0.0), sum) && holds_exact((c1 + c2).eval(0.7), sum));
    // The remainder itself must hold f - p = e (an evaluation's widening would hide it).
    assert!((c1 + c2).remainder().contains(sum.1) && (c1 + 0.2).remainder().contains(sum.1));
    assert!(holds_exact(
        Iv::point(1.0) - Iv::point(1e-17),
        two_sum(1.0, -1e-17)
    ));

    // 1 + 2^-53 + 2^-53 rounds to 1 twice (ties to even); the exact sum is 1 + 2^-52.
    let h = 2f64.powi(-53);
    assert_eq!(1.0 + h + h, 1.0);
    assert!(((Iv::point(1.0) + Iv::point(h)) + Iv::point(h)).contains(1.0 + 2.0 * h));
    assert!(((Tm::constant(1.0) + h) + h)
        .eval(0.3)
        .contains(1.0 + 2.0 * h));
    // Eight roundings down: more than an evaluation's one-ulp widening covers.
    let tm8 = (0..8).fold(Tm::constant(1.0), |m, _| m + h);
    let iv8 = (0..8).fold(Iv::point(1.0), |m, _| m + Iv::point(h));
    assert!(tm8.eval(0.0).contains(1.0 + 8.0 * h) && iv8.contains(1.0 + 8.0 * h));

    let mut inexact = 0;
    for (a, b) in [
        (0.1, 0.3),
        (1.0 / 3.0, 3.0),
        (std::f64::consts::PI, 0.7),
        (-0.7, 1.1),
    ] {
        let pe @ (_, e) = two_prod(a, b);
        inexact += usize::from(e != 0.0);
        let (ca, cb) = (Tm::constant(a), Tm::constant(b));
        assert!(holds_exact(Iv::point(a) * Iv::point(b), pe), "{a} * {b}");
        assert!(holds_exact((ca * b).eval(0.0), pe) && holds_exact((ca * cb).eval(1.0), pe));
        assert!(holds_exact((tau() * a * b).eval(1.0), pe));
        assert!((ca * cb).remainder().contains(e) && (ca * b).remainder().contains(e));
        // Four coefficients err by e each; at tau = 1 the errors add up.
        let q = cubic_model(&[a; 4]) * cb;
        assert!(q.remainder().contains(4.0 * e));
    }
    assert!(inexact >= 3, "the pairs exercise rounding");

    // Quotient and square root: the sign of the exact residual says where the truth is.
    let q = Iv::point(1.0) / Iv::point(3.0);
    let m = q.mid();
    assert!(if (-m).mul_add(3.0, 1.0) > 0.0 {
        q.hi > m
    } else {
        q.lo < m
    });
    let (s, x) = (Iv::point(2.0).sqrt(), 2f64.sqrt());
    assert!(if (-x).mul_add(x, 2.0) > 0.0 {
        s.hi > x
    } else {
        s.lo < x
    });
    // An underflowing product is not rounded to a silent zero.
    assert!((Iv::point(1e-300) * Iv::point(1e-300)).hi > 0.0);
}

#[test]
fn interval_operations_are_outward_and_nan_safe() {
    let a = Iv::new(-1.0, 2.0);
    assert!(a.sqr().lo == 0.0 && a.sqr().hi >= 4.0 && Iv::new(-2.0, -1.0).sqr().lo < 1.0);
    assert_eq!([a.sqrt(), Iv::point(1.0) / a, a.recip()], [Iv::ENTIRE; 3]);
    let w = Iv::new(0.1, 0.7);
    let (m, r) = (w.mid(), w.rad());
    assert!(m - r <= 0.1 && m + r >= 0.7 && w.contains(m));
    assert!(Iv::ENTIRE.mid() == 0.0 && Iv::ENTIRE.rad() == f64::INFINITY);
    assert_eq!(
        [Iv::point(f64::NAN), Iv::new(f64::NAN, 1.0)],
        [Iv::ENTIRE; 2]
    );
    let nan = Iv {
        lo: f64::NAN,
        hi: 1.0,
    };
    let outs = [
        nan + w,
        nan * w,
        w / nan,
        nan.sqr(),
        nan.sqrt(),
        nan.hull(w),
        -nan,
    ];
    assert_eq!(outs, [Iv::ENTIRE; 7]);
    assert_eq!(nan.mag(), f64::INFINITY);
    // 0 * inf is not a number: the product is unbounded rather than NaN.
    assert_eq!(Iv::ZERO * Iv::ENTIRE, Iv::ENTIRE);
    assert!(w.hull(Iv::point(3.0)).contains(3.0) && Iv::new(-3.0, 2.0).mag() == 3.0);
    assert!(Iv::point(0.5).is_finite() && !Iv::ENTIRE.is_finite());
}

#[test]
fn constructors_keep_every_coefficient_interval() {
    let ivs = [Iv::new(1.0, 1.5), Iv::new(-0.25, 0.25), Iv::point(0.5)];
    // Fewer coefficients than N, and more (the excess goes into the remainder).
    let few = TaylorModel::<2>::from_iv_coeffs(&ivs);
    let many = Tm::from_iv_coeffs(&ivs);
    for i in 0..=100 {
        let t = i as f64 / 100.0;
        for (a, b) in [(1.0, -0.25), (1.0, 0.25), (1.5, -0.25), (1.5, 0.25)] {
            let v = a + b * t + 0.5 * t * t;
            assert!(near_in(few.eval(t), v, 1e-15) && near_in(many.eval(t), v, 1e-15));
        }
    }
    assert_eq!(many.coeffs()[2], 0.5);
    let m = Tm::with_remainder([1.0; 8], Iv::new(-0.5, 0.25));
    assert_eq!(m.remainder(), Iv::new(-0.5, 0.25));
    // At tau = 1 the model is [7.5, 8.25]; times [2, 3] that is [15, 24.75].
    let k = m.scale_iv(Iv::new(2.0, 3.0)).eval(1.0);
    assert!(k.lo <= 15.0 && k.hi >= 24.75);
    assert!(m.add_iv(Iv::new(-1.0, 1.0)).eval(0.0).contains(-0.5));
}

/// A known function of `x(tau) = a + b tau + c tau^2`: name, `[a, b, c]`, the model and the
/// f64 function of `(x, tau)`, and the tightness asked of `bound(64)`.
type Case = (
    &'static str,
    [f64; 3],
    fn(&Tm, &Tm) -> Tm,
    fn(f64, f64) -> f64,
    f64,
);

#[test]
fn known_functions_contain_dense_samples_and_are_tight() {
    // Linear arguments: tight to 1e-9. Quadratic ones: their tau^8 content (the truncation
    // of degree >= 8, bounded without cancellation) is ~1e-7. Then the other atan2 branches.
    #[rustfmt::skip]
    let cases: [Case; 22] = [
        ("sin", [0.2, 0.3, 0.0], |x, _| x.sin(), |x, _| x.sin(), 1e-9),
        ("cos", [0.2, 0.3, 0.0], |x, _| x.cos(), |x, _| x.cos(), 1e-9),
        ("exp", [0.2, 0.3, 0.0], |x, _| x.exp(), |x, _| x.exp(), 1e-9),
        ("ln", [2.0, 0.3, 0.0], |x, _| x.ln(), |x, _| x.ln(), 1e-9),
        ("sqrt", [2.0, 0.3, 0.0], |x, _| x.sqrt(), |x, _| x.sqrt(), 1e-9),
        ("atan", [2.0, 0.3, 0.0], |x, _| x.atan(), |x, _| x.atan(), 1e-9),
        ("recip", [3.0, 0.3, 0.0], |x, _| x.recip(), |x, _| 1.0 / x, 1e-9),
        ("div", [3.0, 0.3, 0.0], |x, _| Tm::constant(1.0) / *x, |x, _| 1.0 / x, 1e-9),
        ("atan2", [0.2, 0.3, 0.0], |x, _| x.atan2(&Tm::constant(3.0)), |x, _| x.atan2(3.0), 1e-9),
        ("powi3", [0.5, 0.3, 0.0], |x, _| x.powi(3), |x, _| x.powi(3), 1e-9),
        ("powi-2", [5.0, 0.3, 0.0], |x, _| x.powi(-2), |x, _| x.powi(-2), 1e-9),
        ("powi0", [3.0, 0.3, 0.0], |x, _| x.powi(0), |_, _| 1.0, 1e-15),
        ("sin2", [0.2, 0.3, 0.02], |x, _| x.sin(), |x, _| x.sin(), 1e-6),
        ("cos2", [0.2, 0.3, -0.02], |x, _| x.cos(), |x, _| x.cos(), 1e-6),
        ("exp2", [0.2, 0.3, 0.02], |x, _| x.exp(), |x, _| x.exp(), 1e-6),
        ("ln2", [2.0, 0.3, 0.02], |x, _| x.ln(), |x, _| x.ln(), 1e-6),
        ("sqrt2", [2.0, 0.3, 0.02], |x, _| x.sqrt(), |x, _| x.sqrt(), 1e-6),
        ("atan2q", [2.0, 0.3, 0.02], |x, _| x.atan(), |x, _| x.atan(), 1e-6),
        ("atan2 x<0 y>0", [2.0, 0.3, 0.0], |x, _| Tm::constant(0.7).atan2(&-*x), |x, _| 0.7f64.atan2(-x), 1e-6),
        ("atan2 x<0 y<0", [2.0, 0.3, 0.0], |x, _| Tm::constant(-0.7).atan2(&-*x), |x, _| (-0.7f64).atan2(-x), 1e-6),
        ("atan2 y>0", [2.0, 0.3, 0.0], |y, t| y.atan2(&(*t * 0.2 - 0.1)), |y, t| y.atan2(0.2 * t - 0.1), 1e-5),
        ("atan2 y<0", [-2.0, -0.3, 0.0], |y, t| y.atan2(&(*t * 0.2 - 0.1)), |y, t| y.atan2(0.2 * t - 0.1), 1e-5),
    ];
    for (name, [a, b, c], model, f, tight) in cases {
        let m = model(&cubic_model(&[a, b, c, 0.0]), &tau());
        assert!(m.is_bounded(), "{name}: unbounded");
        let bound = m.bound(64);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..=1000 {
            let t = i as f64 / 1000.0;
            let v = f(cubic(&[a, b, c, 0.0], t), t);
            (lo, hi) = (lo.min(v), hi.max(v));
            assert!(
                near_in(m.eval(t), v, SAMPLE_SLACK),
                "{name}({t}) = {v} not in eval"
            );
            assert!(
                near_in(bound, v, SAMPLE_SLACK),
                "{name}({t}) = {v} not in {bound:?}"
            );
        }
        let excess = (bound.hi - bound.lo) - (hi - lo);
        assert!(
            excess < tight,
            "{name}: bound exceeds samples by {excess:e}"
        );
        let e = m.eval(0.5);
        assert!(e.hi - e.lo < tight, "{name}: eval width {:e}", e.hi - e.lo);
    }
}

#[test]
fn lagrange_derivative_bounds_hold_on_jets() {
    // The remainders assume |f^(k)(x)| / k! <= g_k(x); jets give f^(k)(x) / k!.
    let close = |a: f64, e: f64| (a - e).abs() <= 1e-12 * e.abs();
    for x in [-3.0, -0.4, 0.0, 0.3, 1.0, 2.5] {
        let c = Jet::<f64, 9>::variable(x).atan();
        for k in 1..=9 {
            let g = 1.0 / (k as f64 * (1.0 + x * x).powf(k as f64 / 2.0));
            assert!(
                c.coeff(k).abs() <= g * (1.0 + 1e-12),
                "atan x = {x} k = {k}"
            );
        }
    }
    for x in [0.2, 1.0, 3.0] {
        let v = Jet::<f64, 9>::variable(x);
        let (ln, sq, rc) = (v.ln(), v.sqrt(), v.recip());
        let mut b = 1.0; // binom(1/2, k)
        for k in 1..=9 {
            let kf = k as f64;
            b *= (1.5 - kf) / kf;
            assert!(
                close(ln.coeff(k).abs(), 1.0 / (kf * x.powf(kf))),
                "ln {x} {k}"
            );
            assert!(close(*sq.coeff(k), b * x.powf(0.5 - kf)), "sqrt {x} {k}");
            assert!(close(rc.coeff(k).abs(), x.powf(-kf - 1.0)), "recip {x} {k}");
        }
    }
}

/// The proptest's composite: sin, cos, products, a quotient, sqrt and atan2 of three motions.
fn composite<S: Scalar>(q1: &S, q2: &S, q3: &S) -> S {
    q1.sin() * q2.cos() + q3.clone() * q3 / (q1.clone() + 2.0) + (q2.clone() + 1.5).sqrt()
        - (q1.clone() + 3.0).atan2(&(q2.clone() + 1.0))
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config::with_cases(96))]
    #[test]
    fn random_motions_through_a_composite_are_enclosed(
        c1 in proptest::array::uniform4(-1.0f64..1.0),
        c2 in proptest::array::uniform4(-1.0f64..1.0),
        c3 in proptest::array::uniform4(-1.0f64..1.0),
    ) {
        let m = composite(&cubic_model(&c1), &cubic_model(&c2), &cubic_model(&c3));
        let b = m.bound(256);
        for i in 0..=1000 {
            let t = i as f64 / 1000.0;
            let v = composite(&cubic(&c1, t), &cubic(&c2, t), &cubic(&c3, t));
            if v.is_finite() {
                // f64 sample error: a few ulps per operation, amplified by at most the local
                // slope; 1e-12 relative is far above that and far below any real miss.
                proptest::prop_assert!(near_in(m.eval(t), v, 1e-12), "{} at {}", v, t);
                proptest::prop_assert!(near_in(b, v, 1e-12), "{} at {} not in {:?}", v, t, b);
            } else {
                // Undefined in f64 (sqrt of a negative, 1/0): no finite enclosure is right.
                proptest::prop_assert!(!b.is_finite());
            }
        }
    }
}

#[test]
fn extrema_are_enclosed_tightly() {
    let t = tau();
    let p = (t - 0.3) * (t - 0.3);
    let top = (1.0 - 0.3f64) * (1.0 - 0.3);
    for pieces in [1, 7, 64, 1000] {
        let b = p.bound(pieces);
        assert!(b.lo <= 0.0 && b.lo >= -1e-6, "{pieces}: {b:?}");
        assert!(
            b.hi >= top - 1e-15 && b.hi <= top + 1e-12,
            "{pieces}: {b:?}"
        );
    }
    assert!(p.bound_on(0.25, 0.35).lo >= -1e-6 && p.bound_on(0.5, 0.5).contains(0.04));
    assert_eq!(p.bound_on(0.5, 0.4), Iv::ENTIRE);
    let q = -((t - 0.37) * (t - 0.37)) + 0.5;
    let ub = q.upper_bound_adaptive(0.0, 20);
    assert!((0.5..=0.5 + 1e-9).contains(&ub), "{ub}");
    // Proved below a target above the maximum; depth 0 is the single-piece bound.
    assert!(q.upper_bound_adaptive(0.6, 20) <= 0.6 && q.upper_bound_adaptive(0.0, 0) >= ub);
}

#[test]
fn unbounded_and_nan_inputs_propagate() {
    let (e, x, t, nan) = (Tm::entire(), tau() * 0.3 + 0.5, tau(), f64::NAN);
    let bad_remainder = Tm::with_remainder([0.0; 8], Iv { lo: nan, hi: 0.0 });
    #[rustfmt::skip]
    let groups = [
        [e, e.sin(), e.cos(), e.exp(), e.ln(), e.sqrt(), e.atan(), e.recip()],
        [e.powi(3), e.powi(-2), e.atan2(&x), x.atan2(&e), e * x, x + e, x - e, x / e],
        [e * 0.0, (e * x + 1.0).sin() * 0.0, composite(&e, &x, &x), x * nan, x + nan, x / nan,
            x / 0.0, x.scale_iv(Iv::ENTIRE)],
        [Tm::constant(nan), Tm::constant(f64::INFINITY), Tm::from_coeffs([nan; 8]), bad_remainder,
            e, e, e, e],
        // ln, sqrt and 1/x of a range reaching 0; atan2 across the branch cut, at the origin.
        [t.ln(), t.sqrt(), t.recip(), Tm::constant(1.0) / t, (t - 0.5).ln(), (-t).sqrt(),
            (t - 0.5).atan2(&Tm::constant(-1.0)), (t - 0.5).atan2(&(t - 0.5))],
    ];
    for (i, m) in groups.iter().flatten().enumerate() {
        assert!(
            !m.is_bounded() && !m.bound(16).is_finite() && !m.range().is_finite(),
            "{i}"
        );
        assert!(
            !m.eval(0.5).is_finite() && m.upper_bound_adaptive(0.0, 5).is_infinite(),
            "{i}"
        );
    }
    assert!(!x.eval(1.5).is_finite() && !x.eval(nan).is_finite());
    let one = x.powi(0).bound(1);
    assert!(x.is_bounded() && one.contains(1.0) && one.hi - one.lo < 1e-15);
}

#[test]
fn forward_kinematics_runs_on_taylor_models() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/robots/ur5_robot.urdf"
    );
    let model = Model::from_urdf_file(path, BaseKind::Fixed).unwrap();
    let frame = model.frame_id("tool0").unwrap();
    // A gentle swing of every joint (about 0.1 rad): larger cubic terms put tau^8 content
    // above 1e-6, which a degree-7 model can only bound, not represent.
    let swing = |s: f64| {
        [
            0.4 - 0.3 * s,
            0.1 - 0.03 * s,
            0.004 * (s - 2.0),
            0.001 * s - 0.004,
        ]
    };
    let cubics: Vec<[f64; 4]> = (0..model.nv()).map(|j| swing(j as f64)).collect();
    let q: Vec<Tm> = cubics.iter().map(cubic_model).collect();
    let pos = forward_kinematics(&model, &q).frame_pose(&model, frame).1;
    let bounds = pos.0.map(|p| p.bound(64));
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    // 2001 samples (more than 201) so the sampled range is itself within 1e-8 of the true one.
    for i in 0..=2000 {
        let t = i as f64 / 2000.0;
        let qt: Vec<f64> = cubics.iter().map(|c| cubic(c, t)).collect();
        let p = forward_kinematics(&model, &qt).frame_pose(&model, frame).1;
        for (a, &v) in p.0.iter().enumerate() {
            (lo[a], hi[a]) = (lo[a].min(v), hi[a].max(v));
            assert!(
                near_in(pos.0[a].eval(t), v, SAMPLE_SLACK),
                "axis {a} at {t}"
            );
            assert!(near_in(bounds[a], v, SAMPLE_SLACK), "axis {a} at {t}");
        }
    }
    for (a, b) in bounds.iter().enumerate() {
        assert!(
            b.lo >= lo[a] - 1e-6 && b.hi <= hi[a] + 1e-6,
            "axis {a}: {b:?}"
        );
    }
}
