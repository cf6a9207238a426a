//! Criterion benches of the optimiser's hot path on a 36-dof humanoid (see `README.md`).
//!
//! The problem: hrp2c (free-flyer) standing on both feet, 4 sole corners each, 3 phases of
//! `n` intervals all keeping both feet, at a slightly perturbed start point.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use mcmotion::ctrl;
use mcmotion::nlp::{interval_input, interval_rows, Transcription};
use mcmotion::problem::{At, ConstraintSpec, Contact, Duration, Phase, Problem, Surface};
use mcmotion::solve::working_set::can_leave_out;
use mcmotion_core::dual::DofOrder;
use mcmotion_core::dynamics::forward_kinematics;
use mcmotion_core::scalar::dual_variable;
use mcmotion_core::{BaseKind, Model, WinDual};
use num_dual::DualDVec64;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration as Time;

fn hrp2c() -> Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/robots/hrp2c.urdf");
    Model::from_urdf_file(p, BaseKind::FreeFlyer).unwrap()
}

/// hrp2c on both feet, 3 phases of `n` intervals.
fn problem(n: usize) -> Transcription {
    let m = hrp2c();
    let mut q0 = vec![0.0; m.nv()];
    for side in ["L", "R"] {
        q0[m.dof_id(&format!("{side}LEG_JOINT2")).unwrap()] = -0.3;
        q0[m.dof_id(&format!("{side}LEG_JOINT3")).unwrap()] = 0.6;
        q0[m.dof_id(&format!("{side}LEG_JOINT4")).unwrap()] = -0.3;
    }
    let pos = |q: &[f64], f: &str| {
        let kin = forward_kinematics(&m, q);
        kin.frame_pose(&m, m.frame_id(f).unwrap()).1.re()
    };
    q0[2] = -pos(&q0, "l_sole").z;
    let (l, r) = (pos(&q0, "l_sole"), pos(&q0, "r_sole"));
    let mut p = Problem::new(m.clone());
    p.named("hrp2c_stand").surface(Surface::ground(0.7));
    for (name, frame, at) in [("left", "l_sole", l), ("right", "r_sole", r)] {
        p.contact(
            Contact::new(
                name,
                frame,
                "ground",
                Contact::rectangle([0.0; 3], 0.23, 0.14),
            )
            .at([at.x, at.y, 0.0], [0.0; 3]),
        );
    }
    for ph in ["a", "b", "c"] {
        p.phase(Phase::new(
            ph,
            Duration::free(0.5, 2.0),
            n,
            &["left", "right"],
        ));
    }
    p.constrain(ConstraintSpec::Rest {
        at: At::Start("a".into()),
    })
    .constrain(ConstraintSpec::Rest {
        at: At::End("c".into()),
    })
    .initial_posture(q0);
    Transcription::new(p.resolve().unwrap()).unwrap()
}

/// The start point, perturbed (deterministically) off its symmetric values.
fn point(t: &Transcription) -> Vec<f64> {
    t.start
        .x
        .iter()
        .enumerate()
        .map(|(i, v)| v + 1e-3 * ((i * 7919) % 13) as f64)
        .collect()
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// One interval's rows with gradients: `DualDVec64` (before) against `WinDual` (after).
fn bench_interval(c: &mut Criterion) {
    let t = problem(10);
    let x = point(&t);
    let (r, l) = (&*t.resolved, &t.layout);
    let cv = ctrl::evaluate(l, &t.plan.ctrl_deps, &t.plan.fixed_durations, &x);
    let (j, k) = (1, 5);
    let input = interval_input(l, &cv, j, k, &x);
    let span = &t.plan.span_matrices[j][k];
    let nv = l.nv;
    let nb = input.betas.len();
    let n = 4 * nv + 1 + nb;
    // Natural numbering (what the code did before).
    let dv = mcmotion::nlp::interval::IntervalInput {
        ctrl: input
            .ctrl
            .iter()
            .enumerate()
            .map(|(d, c)| std::array::from_fn(|s| dual_variable(c[s], n, 4 * d + s)))
            .collect::<Vec<[DualDVec64; 4]>>(),
        duration: dual_variable(input.duration, n, 4 * nv),
        betas: (0..nb)
            .map(|i| dual_variable(input.betas[i], n, 4 * nv + 1 + i))
            .collect(),
        planes: vec![],
    };
    // The WinDual numbering of `nlp::eval` (head: duration, base, betas, trunk).
    let order = DofOrder::new(&r.model);
    let mut first = vec![0; nv];
    for (p, &d) in order.order.iter().enumerate() {
        first[d] = 1 + 4 * p + if p < order.base { 0 } else { nb };
    }
    let head = 1 + nb + 4 * order.head_dofs();
    let wv = mcmotion::nlp::interval::IntervalInput {
        ctrl: input
            .ctrl
            .iter()
            .zip(&first)
            .map(|(c, &i)| std::array::from_fn(|s| WinDual::variable(c[s], n, head, i + s)))
            .collect::<Vec<[WinDual; 4]>>(),
        duration: WinDual::variable(input.duration, n, head, 0),
        betas: (0..nb)
            .map(|i| WinDual::variable(input.betas[i], n, head, 1 + 4 * order.base + i))
            .collect(),
        planes: vec![],
    };
    let mut g = c.benchmark_group("interval_rows");
    g.measurement_time(Time::from_secs(4))
        .warm_up_time(Time::from_secs(1))
        .sample_size(20);
    g.bench_function(BenchmarkId::new("dvec", n), |b| {
        b.iter(|| interval_rows(r, l, j, k, span, black_box(&dv)).unwrap())
    });
    g.bench_function(BenchmarkId::new("win", n), |b| {
        b.iter(|| interval_rows(r, l, j, k, span, black_box(&wv)).unwrap())
    });
    g.bench_function("f64", |b| {
        b.iter(|| interval_rows(r, l, j, k, span, black_box(&input)).unwrap())
    });
    g.finish();
}

/// Whole-program evaluation (constraints + Jacobian, and values only) on 1 and 2 threads,
/// and its growth with the number of intervals (1 thread).
fn bench_evaluate(c: &mut Criterion) {
    let mut g = c.benchmark_group("evaluate");
    g.measurement_time(Time::from_secs(5))
        .warm_up_time(Time::from_secs(1))
        .sample_size(10);
    let t = problem(10);
    let x = point(&t);
    for threads in [1, 2] {
        let p = pool(threads);
        g.bench_function(BenchmarkId::new("jac/3x10", format!("t{threads}")), |b| {
            b.iter(|| p.install(|| t.evaluate(black_box(&x), true).unwrap()))
        });
        g.bench_function(
            BenchmarkId::new("values/3x10", format!("t{threads}")),
            |b| b.iter(|| p.install(|| t.evaluate(black_box(&x), false).unwrap())),
        );
    }
    let p = pool(1);
    for n in [4, 20] {
        let t = problem(n);
        let x = point(&t);
        g.bench_function(BenchmarkId::new(format!("jac/3x{n}"), "t1"), |b| {
            b.iter(|| p.install(|| t.evaluate(black_box(&x), true).unwrap()))
        });
    }
    g.finish();
}

/// The exact Hessian of the Lagrangian (every interval recorded and swept) beside the
/// constraint + Jacobian evaluation, on 1 and 2 threads.
fn bench_hessian(c: &mut Criterion) {
    let mut g = c.benchmark_group("hessian");
    g.measurement_time(Time::from_secs(5))
        .warm_up_time(Time::from_secs(1))
        .sample_size(10);
    let t = problem(10);
    let x = point(&t);
    let lambda: Vec<f64> = (0..t.plan.m)
        .map(|i| ((i * 31) % 17) as f64 / 17.0 - 0.5)
        .collect();
    for threads in [1, 2] {
        let p = pool(threads);
        g.bench_function(BenchmarkId::new("jac/3x10", format!("t{threads}")), |b| {
            b.iter(|| p.install(|| t.evaluate(black_box(&x), true).unwrap()))
        });
        g.bench_function(BenchmarkId::new("hess/3x10", format!("t{threads}")), |b| {
            b.iter(|| p.install(|| t.hessian(black_box(&x), 1.0, &lambda).unwrap()))
        });
    }
    // As a working set sends it: zero multipliers on every row it may leave out.
    let rows = t.plan.rows();
    let contact_rows = t.resolved.options.contact_rows;
    let working: Vec<f64> = lambda
        .iter()
        .zip(&rows)
        .map(|(l, r)| {
            if can_leave_out(r, contact_rows) {
                0.0
            } else {
                *l
            }
        })
        .collect();
    let p = pool(2);
    g.bench_function(BenchmarkId::new("hess_working_set/3x10", "t2"), |b| {
        b.iter(|| p.install(|| t.hessian(black_box(&x), 1.0, &working).unwrap()))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default();
    targets = bench_interval, bench_evaluate, bench_hessian
}
criterion_main!(benches);
