//! Unit tests of the tape: recorded Hessians against differences of dual-number gradients.

use super::*;
use crate::scalar::{dual_gradient, dual_variable};
use crate::Jet;
use num_dual::DualDVec64;

/// Every operation of the trait, written once.
fn f<S: Scalar>(x: &[S]) -> S {
    let (s, c) = x[0].sin_cos();
    let a = s * &x[1] + c.sq() + x[0].exp().ln() * 2.0 + x[1].atan2(&x[0]);
    let b = (x[0].clone() * &x[0] + 1.0).sqrt() + x[1].powi(3) - x[0].atan() + x[2].cos();
    let mut acc = a / &(b.clone() + 3.0) + (x[2].clone() - 0.5) * &x[1] / 1.7;
    acc.add_mul_assign(&x[0], &x[2]);
    acc.sub_mul_assign(&x[1], &x[1]);
    acc.add_scaled_assign(&b, -0.3);
    acc -= x[2].sin() * 0.25;
    acc *= 1.1;
    -acc + 2.0 - (x[0].clone() * 0.5).powi(-2)
}

/// A Taylor-series expression: products, divisions and functions of jets of the inputs.
fn g<S: Scalar>(x: &[S]) -> S {
    let t: Jet<S, 4> = Jet::from_fn(|i| x[i % x.len()].clone() * (1.0 + i as f64));
    let u: Jet<S, 4> = Jet::from_fn(|i| x[(i + 1) % x.len()].clone() - 0.1 * i as f64);
    let v = (t.sin() * &u + (u.sq() + 2.0).sqrt()) / &(t.cos() + 3.0);
    let w = v.atan2(&(u.clone() + 2.0)).exp();
    w.iter()
        .enumerate()
        .fold(S::zero(), |acc, (i, c)| acc + c.clone() * (0.3 + i as f64))
}

fn dual_grad(h: fn(&[DualDVec64]) -> DualDVec64, x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let xs: Vec<DualDVec64> = (0..n).map(|i| dual_variable(x[i], n, i)).collect();
    dual_gradient(&h(&xs), n)
}

fn check(fv: fn(&[TVar]) -> TVar, fd: fn(&[DualDVec64]) -> DualDVec64, x: &[f64], w: f64) {
    let n = x.len();
    let (y, rec) = record(|| {
        let xs: Vec<TVar> = x.iter().map(|v| TVar::variable(*v)).collect();
        fv(&xs)
    })
    .unwrap();
    assert_eq!(rec.inputs(), n);
    let so = rec.hessian(&[(y, w)]);
    let g = dual_grad(fd, x);
    for (gt, gd) in so.gradient.iter().zip(&g) {
        assert!((gt - w * gd).abs() < 1e-12 * (1.0 + gd.abs()));
    }
    let eps = 1e-5;
    for j in 0..n {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += eps;
        xm[j] -= eps;
        let (gp, gm) = (dual_grad(fd, &xp), dual_grad(fd, &xm));
        for i in 0..n {
            let fdv = w * (gp[i] - gm[i]) / (2.0 * eps);
            let h = so.hessian[i * n + j];
            assert!(
                (h - fdv).abs() < 1e-6 * (1.0 + fdv.abs()),
                "H[{i}][{j}] = {h}, central differences {fdv}"
            );
            assert!((h - so.hessian[j * n + i]).abs() < 1e-12 * (1.0 + h.abs()));
        }
    }
    rec.recycle();
}

#[test]
fn hessian_of_every_operation_matches_differences_of_the_gradient() {
    check(f, f, &[0.7, -1.3, 0.4], 1.0);
    check(f, f, &[-0.2, 0.9, 2.1], -2.5);
}

#[test]
fn hessian_through_jets_spans_several_lane_blocks() {
    // Two blocks of LANES, the second partly filled.
    let x: Vec<f64> = (0..LANES + 3).map(|i| 0.1 * i as f64 - 0.4).collect();
    check(g, g, &x, 0.7);
}

#[test]
fn constants_are_not_recorded_and_shifts_share_nodes() {
    let ((), rec) = record(|| {
        let x = TVar::variable(2.0);
        let c = TVar::constant(3.0) * 4.0 + 1.0;
        assert!(c.is_constant());
        let y = x + 5.0 - 1.0;
        assert_eq!(y.i, x.i);
        assert_eq!(y.value(), 6.0);
    })
    .unwrap();
    assert_eq!(rec.len(), 1);
}

#[test]
fn nested_recordings_are_refused_and_a_panic_frees_the_tape() {
    let (inner, _) = record(|| record(|| ()).map(|_| ())).unwrap();
    assert_eq!(inner, Err(TapeError::Nested));
    let r = std::panic::catch_unwind(|| {
        let _ = record(|| panic!("inside"));
    });
    assert!(r.is_err());
    assert!(record(|| TVar::variable(1.0)).is_ok());
}

#[test]
fn outputs_with_zero_weight_change_nothing() {
    // The working set gives zero weights to the rows it leaves out: their nodes are skipped,
    // and the result is the one of a recording without them, bit for bit.
    let x = [0.3, -0.8, 1.1, 0.5];
    let vars = || x.iter().map(|v| TVar::variable(*v)).collect::<Vec<_>>();
    let ((yf, yg), both) = record(|| {
        let v = vars();
        (g(&v), f(&v[..3]))
    })
    .unwrap();
    let (yf_alone, alone) = record(|| g(&vars())).unwrap();
    let skipped = both.hessian(&[(yf, 0.7), (yg, 0.0)]);
    let reference = alone.hessian(&[(yf_alone, 0.7)]);
    assert_eq!(skipped.gradient, reference.gradient);
    assert_eq!(skipped.hessian, reference.hessian);
    // And the skipped output is not ignored when it has a weight.
    assert_ne!(
        both.hessian(&[(yf, 0.7), (yg, 1.0)]).hessian,
        reference.hessian
    );
}

/// `sum_i x_i x_(i+1)` as one accumulation chain, plus `w / 2 * m^2` where `m` is the
/// chain's partial sum after `cut` terms (so that link is used twice and must keep its own
/// tangent), with the exact Hessian to compare.
fn chain_and_partial(n: usize, cut: usize, w: f64) {
    let x: Vec<f64> = (0..n).map(|i| 0.5 + 0.01 * (i % 17) as f64).collect();
    let ((y, m), rec) = record(|| {
        let v: Vec<TVar> = x.iter().map(|v| TVar::variable(*v)).collect();
        let mut acc = TVar::constant(0.0);
        let mut mid = TVar::constant(0.0);
        for i in 0..n - 1 {
            acc.add_mul_assign(&v[i], &v[i + 1]);
            if i + 1 == cut {
                mid = acc;
            }
        }
        (acc, mid.sq())
    })
    .unwrap();
    let so = rec.hessian(&[(y, 1.0), (m, 0.5 * w)]);
    let partial: f64 = (0..cut).map(|i| x[i] * x[i + 1]).sum();
    // Gradient of the partial sum.
    let dm = |j: usize| {
        let mut d = 0.0;
        if j < cut {
            d += x[j + 1];
        }
        if j >= 1 && j <= cut {
            d += x[j - 1];
        }
        d
    };
    for i in 0..n {
        for j in 0..n {
            let near = if i.abs_diff(j) == 1 { 1.0 } else { 0.0 };
            let inside = if i.abs_diff(j) == 1 && i.max(j) <= cut {
                1.0
            } else {
                0.0
            };
            let exact = near + w * (dm(i) * dm(j) + partial * inside);
            let h = so.hessian[i * n + j];
            assert!(
                (h - exact).abs() < 1e-12 * (1.0 + exact.abs()),
                "n = {n}: H[{i}][{j}] = {h}, exact {exact}"
            );
        }
    }
    rec.recycle();
}

#[test]
fn accumulation_chains_keep_a_link_that_is_used_twice() {
    chain_and_partial(20, 7, 0.8);
    // The link is also what a zero weight leaves unused.
    chain_and_partial(20, 7, 0.0);
}

#[test]
fn more_than_64_lane_blocks_use_input_ranges() {
    // 67 blocks of LANES, beyond the 64 a bit mask holds.
    let n = 66 * LANES + 2;
    assert!(n.div_ceil(LANES) > 64);
    chain_and_partial(n, n * 4 / 7, 0.3);
}

/// Inputs over three lane blocks through jets (chains, every kind of term), and two
/// weighted outputs.
fn jets_recording() -> (Recording, [(TVar, f64); 2]) {
    let x: Vec<f64> = (0..2 * LANES + 3).map(|i| 0.05 * i as f64 - 0.3).collect();
    let ((a, b), rec) = record(|| {
        let v: Vec<TVar> = x.iter().map(|v| TVar::variable(*v)).collect();
        (g(&v), f(&v[4..7]))
    })
    .unwrap();
    (rec, [(a, 0.7), (b, -1.3)])
}

/// Each vector kernel this CPU runs against the portable one, in `f64` and in `f32`: the
/// same gradient and Hessian, bit for bit (on x86-64 with AVX-512, both vector kernels are
/// checked).
#[test]
fn the_vector_kernels_give_the_portable_kernels_bits() {
    let (rec, outputs) = jets_recording();
    let portable = rec.second_order::<f64>(&outputs, Kernel::Portable);
    let single = rec.second_order::<f32>(&outputs, Kernel::Portable);
    assert!(portable.hessian.iter().any(|h| *h != 0.0));
    for k in Kernel::ALL.into_iter().filter(|k| k.runs()) {
        let fast = rec.second_order::<f64>(&outputs, k);
        assert_eq!(fast.gradient, portable.gradient, "{k:?}");
        assert_eq!(fast.hessian, portable.hessian, "{k:?}");
        let fast = rec.second_order::<f32>(&outputs, k);
        assert_eq!(fast.hessian, single.hessian, "{k:?}, f32");
    }
}

/// The sweeps reuse this thread's buffers: a Hessian after a larger one (whose slots leave
/// stale tangents behind) and after a smaller one (the buffers grow) is the same, bit for
/// bit, as the one computed first on a fresh thread.
#[test]
fn reused_sweep_buffers_give_the_same_hessian() {
    fn hess(x: &[f64]) -> Vec<f64> {
        let (y, rec) = record(|| {
            let xs: Vec<TVar> = x.iter().map(|v| TVar::variable(*v)).collect();
            g(&xs)
        })
        .unwrap();
        let h = rec.hessian(&[(y, 0.7)]).hessian;
        rec.recycle();
        h
    }
    let small = [0.3, -0.2, 0.5];
    let large: Vec<f64> = (0..20).map(|i| 0.1 * i as f64 - 0.9).collect();
    let fresh = std::thread::spawn(move || hess(&small)).join().unwrap();
    let fresh_large = {
        let l = large.clone();
        std::thread::spawn(move || hess(&l)).join().unwrap()
    };
    hess(&large);
    assert_eq!(hess(&small), fresh, "after a larger Hessian");
    assert_eq!(hess(&large), fresh_large, "after a smaller one");
    assert_eq!(hess(&small), fresh, "again");
}

/// Single-precision sweeps: the same Hessian to `f32`'s rounding, not the same bits (so
/// the sweeps did run in `f32`), and the gradient, which stays `f64`, bit for bit.
#[test]
fn single_precision_sweeps_agree_with_double_to_f32_rounding() {
    let (rec, outputs) = jets_recording();
    let (double, single) = (rec.hessian(&outputs), rec.hessian_single(&outputs));
    assert_eq!(double.gradient, single.gradient);
    let scale = double.hessian.iter().fold(0.0f64, |m, h| m.max(h.abs()));
    assert!(scale > 0.1, "largest entry {scale}");
    for (i, (d, s)) in double.hessian.iter().zip(&single.hessian).enumerate() {
        assert!(
            (d - s).abs() <= 1e-6 * scale,
            "entry {i}: {s} in f32, {d} in f64"
        );
    }
    assert_ne!(double.hessian, single.hessian);
}

/// A weight beyond `f32`'s range would give infinite entries: the single-precision call
/// sweeps again in `f64` and returns the double-precision Hessian.
#[test]
fn single_precision_falls_back_to_double_beyond_f32s_range() {
    let x = [0.3, -0.8, 1.1, 0.5];
    let (y, rec) = record(|| {
        let v: Vec<TVar> = x.iter().map(|v| TVar::variable(*v)).collect();
        g(&v)
    })
    .unwrap();
    let outputs = [(y, 1e300)];
    assert!(rec
        .second_order::<f32>(&outputs, Kernel::best())
        .hessian
        .iter()
        .any(|h| !h.is_finite()));
    let (single, double) = (rec.hessian_single(&outputs), rec.hessian(&outputs));
    assert!(single.hessian.iter().all(|h| h.is_finite()));
    assert_eq!(single, double);
}
