//! Unit tests of the B-splines: basis, junctions, knot insertion and their derivatives.

use super::*;
use crate::scalar::{dual_gradient, dual_variable};
use num_dual::DualDVec64;

/// SplitMix64: a tiny deterministic generator, so the tests need no dependency.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn ctrl(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.range(-1.0, 1.0)).collect()
    }
}

const SPAN_COUNTS: [usize; 5] = [1, 2, 3, 4, 7];

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a: f64, b| a.max(b.abs()))
}

/// Natural magnitude of derivative `order` of a spline: `max|P| / h^order`.
fn scale(ctrl: &[f64], h: f64, order: usize) -> f64 {
    max_abs(ctrl).max(1.0) / h.powi(order as i32)
}

#[test]
fn knots_and_span_lookup() {
    let s = ClampedCubic::new(4);
    assert_eq!(s.n_spans(), 4);
    assert_eq!(s.n_ctrl(), 7);
    assert_eq!(
        s.unit_knots(),
        vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 4.0, 4.0, 4.0]
    );
    let t_end = 1.3;
    let h = t_end / 4.0;
    let knots = s.knots(&t_end);
    assert_eq!(knots.len(), 11);
    assert_eq!(&knots[..4], &[0.0; 4]);
    assert_eq!(&knots[7..], &[t_end; 4]);
    for j in 1..4 {
        assert_eq!(knots[3 + j], h * j as f64);
        // A knot starts its span; just below it is the previous span.
        assert_eq!(s.span_of(knots[3 + j], t_end), j);
        assert_eq!(s.span_of(knots[3 + j] * (1.0 - 1e-15), t_end), j - 1);
    }
    assert_eq!(s.span_of(0.0, t_end), 0);
    assert_eq!(s.span_of(-1.0, t_end), 0);
    assert_eq!(s.span_of(t_end, t_end), 3);
    assert_eq!(s.span_of(2.0 * t_end, t_end), 3);
    assert_eq!(s.span_of(0.5 * h, t_end), 0);
    assert_eq!(s.span_of(2.5 * h, t_end), 2);
    assert!((s.span_mid(2, &t_end) - 2.5 * h).abs() < 1e-15);
    assert_eq!(
        ClampedCubic::new(1).unit_knots(),
        vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]
    );
    // Knots stay exact multiples of h on generic scalars too.
    let kd = s.knots(&DualDVec64::from_re(t_end));
    assert_eq!(kd.iter().map(|k| k.re).collect::<Vec<_>>(), knots);
}

#[test]
#[should_panic(expected = "at least one span")]
fn zero_spans_rejected() {
    ClampedCubic::new(0);
}

#[test]
fn partition_of_unity_and_clamped_ends() {
    let mut rng = Rng(1);
    for n in SPAN_COUNTS {
        let s = ClampedCubic::new(n);
        let t_end = rng.range(0.5, 2.5);
        let knots = s.knots(&t_end);
        // Random times plus every knot (including both ends).
        let ts: Vec<f64> = (0..50)
            .map(|_| rng.range(0.0, t_end))
            .chain(knots.iter().copied())
            .collect();
        for &t in &ts {
            let (_, b) = s.basis(t_end, t);
            assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-14, "n={n} t={t}");
            assert!(b.iter().all(|&v| v >= -1e-15), "negative basis at t={t}");
            for order in 1..=3 {
                let (_, d) = s.basis_deriv(t_end, t, order);
                let sc = (n as f64 / t_end).powi(order as i32);
                assert!(
                    d.iter().sum::<f64>().abs() < 1e-12 * sc,
                    "n={n} order={order}"
                );
            }
            assert_eq!(s.basis_deriv(t_end, t, 4).1, [0.0; 4]);
        }
        let ctrl = rng.ctrl(s.n_ctrl());
        assert!((s.eval(&ctrl, t_end, 0.0) - ctrl[0]).abs() < 1e-15);
        assert!((s.eval(&ctrl, t_end, t_end) - ctrl[n + 2]).abs() < 1e-15);
        assert!((s.eval_deriv(&ctrl, t_end, 0.0, 0) - ctrl[0]).abs() < 1e-15);
        assert!((s.eval_deriv(&ctrl, t_end, t_end, 0) - ctrl[n + 2]).abs() < 1e-15);
    }
}

#[test]
fn de_boor_matches_cox_de_boor() {
    let mut rng = Rng(2);
    for n in SPAN_COUNTS {
        let s = ClampedCubic::new(n);
        let t_end = rng.range(0.5, 2.5);
        let ctrl = rng.ctrl(s.n_ctrl());
        for t in (0..100)
            .map(|_| rng.range(0.0, t_end))
            .chain(s.knots(&t_end))
        {
            let a = s.eval(&ctrl, t_end, t);
            let b = s.eval_deriv(&ctrl, t_end, t, 0);
            assert!((a - b).abs() < 1e-14, "n={n} t={t}: {a} vs {b}");
        }
    }
}

#[test]
fn eval_deriv_matches_finite_differences() {
    let mut rng = Rng(3);
    for n in SPAN_COUNTS {
        let s = ClampedCubic::new(n);
        let t_end = rng.range(0.5, 2.5);
        let h = t_end / n as f64;
        let ctrl = rng.ctrl(s.n_ctrl());
        let eps = 1e-6 * h;
        for _ in 0..100 {
            // Well inside a span, so t ± eps stays on the same cubic.
            let k = (rng.unit() * n as f64) as usize;
            let t = (k as f64 + rng.range(0.05, 0.95)) * h;
            for order in 1..=3 {
                let f = |t| s.eval_deriv(&ctrl, t_end, t, order - 1);
                let fd = (f(t + eps) - f(t - eps)) / (2.0 * eps);
                let d = s.eval_deriv(&ctrl, t_end, t, order);
                let tol = 1e-6 * d.abs().max(scale(&ctrl, h, order) * 1e-2);
                assert!((d - fd).abs() < tol, "n={n} order={order}: {d} vs {fd}");
            }
            let fd = (s.eval(&ctrl, t_end, t + eps) - s.eval(&ctrl, t_end, t - eps)) / (2.0 * eps);
            let d = s.eval_deriv(&ctrl, t_end, t, 1);
            assert!((d - fd).abs() < 1e-6 * d.abs().max(1e-2), "{d} vs {fd}");
        }
    }
}

#[test]
fn span_matrices_derive_from_knots() {
    for n in 1..=9 {
        let s = ClampedCubic::new(n);
        for k in 0..n {
            let b = s.derive_span_matrix(k);
            // Partition of unity on every span: constant row sums to 1, the others to 0.
            for (i, row) in b.iter().enumerate() {
                let want = if i == 0 { 1.0 } else { 0.0 };
                assert!((row.iter().sum::<f64>() - want).abs() < 1e-14);
            }
            if s.is_interior_span(k) {
                for (r, u) in b.iter().zip(&UNIFORM_SPAN_MATRIX) {
                    for (x, y) in r.iter().zip(u) {
                        assert!((x - y).abs() < 1e-15, "n={n} k={k}");
                    }
                }
            } else {
                assert_ne!(b, UNIFORM_SPAN_MATRIX, "end span n={n} k={k} is special");
            }
            assert_eq!(
                s.span_matrix(k),
                if s.is_interior_span(k) {
                    UNIFORM_SPAN_MATRIX
                } else {
                    b
                }
            );
        }
        assert_eq!(s.centred_span_matrices().len(), n);
    }
    // n = 1 is the cubic Bezier curve: Bernstein polynomials.
    let bez = ClampedCubic::new(1).span_matrix(0);
    let want = [
        [1.0, 0.0, 0.0, 0.0],
        [-3.0, 3.0, 0.0, 0.0],
        [3.0, -6.0, 3.0, 0.0],
        [-1.0, 3.0, -3.0, 1.0],
    ];
    assert_eq!(bez, want);
    // Interior spans exist exactly for 2 <= k <= n-3.
    let s = ClampedCubic::new(7);
    let interior: Vec<bool> = (0..7).map(|k| s.is_interior_span(k)).collect();
    assert_eq!(interior, [false, false, true, true, true, false, false]);
}

#[test]
fn span_polynomials_match_reference() {
    let mut rng = Rng(4);
    for n in SPAN_COUNTS {
        let s = ClampedCubic::new(n);
        for _ in 0..3 {
            let t_end = rng.range(0.3, 3.0);
            let h = t_end / n as f64;
            let ctrl = rng.ctrl(s.n_ctrl());
            for k in 0..n {
                let poly = s.span_poly(k, &ctrl, &t_end);
                let mid = s.span_mid(k, &t_end);
                // u = 0 (the knot starting the span), random interior points, and u = 1
                // (the next knot, where the jerk of the reference belongs to span k+1
                // unless it is the end T).
                let us: Vec<f64> = [0.0, 1.0]
                    .into_iter()
                    .chain((0..30).map(|_| rng.unit()))
                    .collect();
                for u in us {
                    let t = if u == 1.0 && k + 1 == n {
                        t_end
                    } else {
                        (k as f64 + u) * h
                    };
                    let sl = t - mid;
                    let ours = [
                        poly.value(&sl),
                        poly.velocity(&sl),
                        poly.acceleration(&sl),
                        poly.jerk(),
                    ];
                    let max_order = if u == 1.0 && k + 1 < n { 2 } else { 3 };
                    for (order, ours) in ours.iter().enumerate().take(max_order + 1) {
                        let reference = s.eval_deriv(&ctrl, t_end, t, order);
                        let tol = 1e-12 * scale(&ctrl, h, order);
                        assert!(
                            (ours - reference).abs() < tol,
                            "n={n} k={k} u={u} order={order}: {ours} vs {reference}"
                        );
                    }
                    let db = s.eval(&ctrl, t_end, t);
                    assert!((poly.value(&sl) - db).abs() < 1e-12 * scale(&ctrl, h, 0));
                }
            }
        }
    }
}

#[test]
fn span_polynomial_coefficients_are_consistent() {
    // dq and ddq are the exact derivatives of q, in real time.
    let s = ClampedCubic::new(5);
    let ctrl = Rng(5).ctrl(8);
    let p = s.span_poly(1, &ctrl, &0.9);
    for i in 0..3 {
        assert_eq!(p.dq[i], p.q[i + 1] * (i + 1) as f64);
    }
    assert_eq!(p.ddq, [p.q[2] * 2.0, p.q[3] * 6.0]);
    assert_eq!(horner::<f64>(&[], &2.0), 0.0);
    assert_eq!(horner(&[1.0, 2.0, 3.0], &2.0), 17.0);
}

#[test]
fn velocity_and_acceleration_ctrl_give_derivative_splines() {
    let mut rng = Rng(6);
    for n in SPAN_COUNTS {
        let s = ClampedCubic::new(n);
        let t_end = rng.range(0.3, 3.0);
        let h = t_end / n as f64;
        let ctrl = rng.ctrl(s.n_ctrl());
        let vel = s.velocity_ctrl(&ctrl, &t_end);
        let acc = s.accel_ctrl(&ctrl, &t_end);
        assert_eq!(vel.len(), n + 2);
        assert_eq!(acc.len(), n + 1);
        let knots = s.knots(&t_end);
        let vel_knots = &knots[1..knots.len() - 1];
        let acc_knots = &knots[2..knots.len() - 2];
        for t in (0..100)
            .map(|_| rng.range(0.0, t_end))
            .chain(knots.iter().copied())
        {
            let dq = de_boor(2, vel_knots, &vel, t);
            let ddq = de_boor(1, acc_knots, &acc, t);
            let want_dq = s.eval_deriv(&ctrl, t_end, t, 1);
            let want_ddq = s.eval_deriv(&ctrl, t_end, t, 2);
            assert!(
                (dq - want_dq).abs() < 1e-12 * scale(&ctrl, h, 1),
                "n={n} t={t}"
            );
            assert!(
                (ddq - want_ddq).abs() < 1e-12 * scale(&ctrl, h, 2),
                "n={n} t={t}"
            );
        }
        // Clamped ends of the derivative splines.
        assert!((vel[0] - s.eval_deriv(&ctrl, t_end, 0.0, 1)).abs() < 1e-12 * scale(&ctrl, h, 1));
        assert!((acc[n] - s.eval_deriv(&ctrl, t_end, t_end, 2)).abs() < 1e-12 * scale(&ctrl, h, 2));
    }
}

#[test]
fn derivatives_lie_in_hull_of_local_derivative_ctrl() {
    let mut rng = Rng(7);
    for n in SPAN_COUNTS {
        let s = ClampedCubic::new(n);
        let t_end = rng.range(0.3, 3.0);
        let h = t_end / n as f64;
        let ctrl = rng.ctrl(s.n_ctrl());
        let vel = s.velocity_ctrl(&ctrl, &t_end);
        let acc = s.accel_ctrl(&ctrl, &t_end);
        let hull = |v: &[f64]| {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        };
        for k in 0..n {
            let (vlo, vhi) = hull(&vel[k..k + 3]);
            let (alo, ahi) = hull(&acc[k..k + 2]);
            for i in 0..=40 {
                let t = (k as f64 + i as f64 / 40.0) * h;
                let t = if k + 1 == n && i == 40 {
                    t_end
                } else {
                    t.min(t_end)
                };
                let dq = s.eval_deriv(&ctrl, t_end, t, 1);
                let ddq = s.eval_deriv(&ctrl, t_end, t, 2);
                let tv = 1e-12 * scale(&ctrl, h, 1);
                let ta = 1e-12 * scale(&ctrl, h, 2);
                assert!(
                    dq >= vlo - tv && dq <= vhi + tv,
                    "n={n} k={k}: {dq} not in [{vlo}, {vhi}]"
                );
                assert!(
                    ddq >= alo - ta && ddq <= ahi + ta,
                    "n={n} k={k}: {ddq} not in [{alo}, {ahi}]"
                );
            }
        }
    }
}

#[test]
fn end_derivatives_match_reference() {
    let mut rng = Rng(8);
    for n in [1, 2, 3, 4, 5, 9] {
        let s = ClampedCubic::new(n);
        let t_end = rng.range(0.3, 3.0);
        let h = t_end / n as f64;
        let ctrl = rng.ctrl(s.n_ctrl());
        let m = s.n_ctrl();
        let first = [ctrl[0], ctrl[1], ctrl[2]];
        let last = [ctrl[m - 3], ctrl[m - 2], ctrl[m - 1]];
        let start = s.start_derivs(&first, &t_end);
        let end = s.end_derivs(&last, &t_end);
        for order in 0..3 {
            let tol = 1e-12 * scale(&ctrl, h, order);
            assert!((start[order] - s.eval_deriv(&ctrl, t_end, 0.0, order)).abs() < tol);
            assert!((end[order] - s.eval_deriv(&ctrl, t_end, t_end, order)).abs() < tol);
        }
        // start_ctrl inverts start_derivs.
        let back = s.start_ctrl(&start, &t_end);
        for (a, b) in back.iter().zip(&first) {
            assert!((a - b).abs() < 1e-13, "n={n}");
        }
    }
}

#[test]
fn c2_junction_is_continuous() {
    let mut rng = Rng(9);
    let counts = [1, 2, 3, 5];
    for &np in &counts {
        for &nn in &counts {
            for (tp, tn) in [(0.7, 1.9), (1.6, 0.45), (1.0, 1.0)] {
                let prev = ClampedCubic::new(np);
                let next = ClampedCubic::new(nn);
                let cp = rng.ctrl(prev.n_ctrl());
                let mut cn = rng.ctrl(next.n_ctrl());
                let m = prev.n_ctrl();
                let last = [cp[m - 3], cp[m - 2], cp[m - 1]];
                let first = c2_junction(&prev, &last, &tp, &next, &tn);
                cn[..3].copy_from_slice(&first);
                for order in 0..3 {
                    let a = prev.eval_deriv(&cp, tp, tp, order);
                    let b = next.eval_deriv(&cn, tn, 0.0, order);
                    assert!(
                        (a - b).abs() < 1e-12 * a.abs().max(1.0),
                        "np={np} nn={nn} T=({tp},{tn}) order={order}: {a} vs {b}"
                    );
                }
                // Not trivially satisfied: the jerk generally jumps at the junction.
                let ja = prev.eval_deriv(&cp, tp, tp, 3);
                let jb = next.eval_deriv(&cn, tn, 0.0, 3);
                assert!((ja - jb).abs() > 1e-6);
            }
        }
    }
}

/// Central finite-difference gradient of `f` at `x`.
fn fd_gradient(f: impl Fn(&[f64]) -> f64, x: &[f64]) -> Vec<f64> {
    (0..x.len())
        .map(|i| {
            let eps = 1e-6 * x[i].abs().max(1.0);
            let mut xp = x.to_vec();
            let mut xm = x.to_vec();
            xp[i] += eps;
            xm[i] -= eps;
            (f(&xp) - f(&xm)) / (2.0 * eps)
        })
        .collect()
}

fn assert_gradient_close(g: &[f64], fd: &[f64], what: &str) {
    for (i, (a, b)) in g.iter().zip(fd).enumerate() {
        assert!(
            (a - b).abs() < 1e-6 * a.abs().max(1.0),
            "{what} d/dx{i}: {a} vs {b}"
        );
    }
}

/// The 9 coefficients of q, q', q'' flattened.
fn flat<S: Clone>(p: &SpanPoly<S>) -> Vec<S> {
    p.q.iter().chain(&p.dq).chain(&p.ddq).cloned().collect()
}

#[test]
fn span_poly_dual_gradients_match_finite_differences() {
    let mut rng = Rng(10);
    for n in [1, 2, 5] {
        let s = ClampedCubic::new(n);
        for k in 0..n {
            let bc = s.centred_span_matrix(k);
            // Variables: the 4 control points, then h.
            let x: Vec<f64> = rng
                .ctrl(4)
                .into_iter()
                .chain([rng.range(0.1, 0.8)])
                .collect();
            let nv = x.len();
            let vars: Vec<DualDVec64> = x
                .iter()
                .enumerate()
                .map(|(i, &v)| dual_variable(v, nv, i))
                .collect();
            let p: [DualDVec64; 4] = std::array::from_fn(|j| vars[j].clone());
            let dual = flat(&span_poly_centred(&bc, &p, &vars[4]));
            let plain = |x: &[f64]| flat(&span_poly_centred(&bc, &[x[0], x[1], x[2], x[3]], &x[4]));
            for (c, d) in dual.iter().enumerate() {
                assert!((d.re - plain(&x)[c]).abs() < 1e-14);
                let fd = fd_gradient(|y| plain(y)[c], &x);
                let g = dual_gradient(d, nv);
                assert_gradient_close(&g, &fd, &format!("n={n} k={k} coefficient {c}"));
                // The h-derivative of q[i] is -i q[i] / h: a nonzero check when q[i] is.
                if c < 4 {
                    let want = -(c as f64) * d.re / x[4];
                    assert!((g[4] - want).abs() < 1e-12 * want.abs().max(1.0));
                }
            }
            // Through the spline-level call, the duration is the variable.
            let ctrl: Vec<DualDVec64> = rng
                .ctrl(s.n_ctrl())
                .into_iter()
                .map(DualDVec64::from_re)
                .collect();
            let t_end = rng.range(0.5, 2.0);
            let dp = s.span_poly(k, &ctrl, &dual_variable(t_end, 1, 0));
            let ctrl_re: Vec<f64> = ctrl.iter().map(|c| c.re).collect();
            for (c, d) in flat(&dp).iter().enumerate() {
                let fd = fd_gradient(|y| flat(&s.span_poly(k, &ctrl_re, &y[0]))[c], &[t_end]);
                assert_gradient_close(&dual_gradient(d, 1), &fd, &format!("dT n={n} k={k} c={c}"));
            }
        }
    }
}

#[test]
fn junction_dual_gradients_match_finite_differences() {
    let mut rng = Rng(11);
    for (np, nn) in [(1, 1), (1, 5), (5, 2), (3, 3)] {
        let prev = ClampedCubic::new(np);
        let next = ClampedCubic::new(nn);
        // Variables: last 3 control points of the previous phase, both durations.
        let x: Vec<f64> = rng
            .ctrl(3)
            .into_iter()
            .chain([rng.range(0.4, 2.0), rng.range(0.4, 2.0)])
            .collect();
        let nv = x.len();
        let v: Vec<DualDVec64> = x
            .iter()
            .enumerate()
            .map(|(i, &a)| dual_variable(a, nv, i))
            .collect();
        let last = [v[0].clone(), v[1].clone(), v[2].clone()];
        let dual = c2_junction(&prev, &last, &v[3], &next, &v[4]);
        let plain = |x: &[f64]| c2_junction(&prev, &[x[0], x[1], x[2]], &x[3], &next, &x[4]);
        for (c, d) in dual.iter().enumerate() {
            assert!((d.re - plain(&x)[c]).abs() < 1e-14);
            let fd = fd_gradient(|y| plain(y)[c], &x);
            assert_gradient_close(&dual_gradient(d, nv), &fd, &format!("({np},{nn}) P{c}"));
        }
    }
}

#[test]
fn velocity_ctrl_generic_over_duals() {
    let s = ClampedCubic::new(3);
    let ctrl: Vec<f64> = Rng(12).ctrl(6);
    let t_end = 1.2;
    let dual = s.velocity_ctrl(
        &ctrl
            .iter()
            .map(|&c| DualDVec64::from_re(c))
            .collect::<Vec<_>>(),
        &dual_variable(t_end, 1, 0),
    );
    let plain = s.velocity_ctrl(&ctrl, &t_end);
    for (d, p) in dual.iter().zip(&plain) {
        // Q scales with 1/T, so dQ/dT = -Q/T.
        assert!((d.re - p).abs() < 1e-15);
        assert!((dual_gradient(d, 1)[0] + p / t_end).abs() < 1e-12);
    }
}

#[test]
fn refinement_keeps_the_curve_and_its_derivatives() {
    let mut rng = Rng(41);
    let duration = 1.7;
    for &n in &SPAN_COUNTS {
        let (coarse, fine) = (ClampedCubic::new(n), ClampedCubic::new(2 * n));
        let ctrl = rng.ctrl(coarse.n_ctrl());
        let refined = coarse.refined(&ctrl);
        assert_eq!(refined.len(), fine.n_ctrl());
        // The end points are kept (clamped), the rest moves.
        assert_eq!((refined[0], refined[2 * n + 2]), (ctrl[0], ctrl[n + 2]));
        for i in 0..=400 {
            let t = duration * i as f64 / 400.0;
            for d in 0..=3 {
                let a = coarse.eval_deriv(&ctrl, duration, t, d);
                let b = fine.eval_deriv(&refined, duration, t, d);
                // Jerk is piecewise constant: compare it inside the coarse spans only.
                if d == 3 && (t / (duration / n as f64)).fract().abs() < 1e-9 {
                    continue;
                }
                assert!(
                    (a - b).abs() <= 1e-9 * (1.0 + a.abs()),
                    "n {n}, t {t}, derivative {d}: {a} vs {b}"
                );
            }
        }
    }
}
