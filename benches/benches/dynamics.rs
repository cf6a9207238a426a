//! Criterion benches of the dynamics hot paths (see `README.md` next to this file).
//!
//! Every "rnea" bench includes the forward-kinematics pass (as Pinocchio's `rnea` does),
//! the "fk" bench is forward kinematics alone. Inputs are built once, outside the timing.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use mcmotion_core::dual::DofOrder;
use mcmotion_core::dynamics::{crba, forward_kinematics, rnea};
use mcmotion_core::{BaseKind, Jet, Model, Scalar, WinDual};
use num_dual::{DualDVec64, DualSVec64};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

/// Stack-dual size for Talos reduced (4 * 38 + 1 = 153 parameters), rounded up to 8.
const NS: usize = 160;

fn talos_path() -> Option<PathBuf> {
    let dir = std::env::var_os("MCMOTION_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/reference")
        });
    let p = dir.join("robots/talos_reduced.urdf");
    if p.is_file() {
        Some(p)
    } else {
        eprintln!(
            "NOTICE: skipping the Talos benches, {} is missing (set MCMOTION_REFERENCE_DIR)",
            p.display()
        );
        None
    }
}

fn talos() -> Option<Model> {
    talos_path().map(|p| Model::from_urdf_file(p, BaseKind::FreeFlyer).unwrap())
}

fn ur5() -> Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/data/robots/ur5_robot.urdf");
    Model::from_urdf_file(p, BaseKind::Fixed).unwrap()
}

/// Deterministic pseudo-random numbers in [-0.5, 0.5).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// A plain state (q, qd, qdd) with a base height of 1 m.
fn state_f64(nv: usize) -> [Vec<f64>; 3] {
    let mut r = Lcg(7);
    let mut q: Vec<f64> = (0..nv).map(|_| r.next()).collect();
    if nv > 6 {
        q[2] = 1.0;
    }
    [
        q,
        (0..nv).map(|_| 2.0 * r.next()).collect(),
        (0..nv).map(|_| 4.0 * r.next()).collect(),
    ]
}

/// Coefficients in `sigma` of the uniform cubic B-spline basis `B_i(s0 + sigma)`, `i = 0..4`.
fn basis_coeffs(s0: f64) -> [[f64; 4]; 4] {
    // B_i(s) = sum_p m[i][p] s^p / 6.
    let m = [
        [1.0, -3.0, 3.0, -1.0],
        [4.0, 0.0, -6.0, 3.0],
        [1.0, 3.0, 3.0, -3.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let binom = [
        [1.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0, 0.0],
        [1.0, 2.0, 1.0, 0.0],
        [1.0, 3.0, 3.0, 1.0],
    ];
    std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            // coefficient of sigma^k in sum_p m_p (s0 + sigma)^p / 6
            (k..4)
                .map(|p| m[i][p] * binom[p][k] * s0.powi((p - k) as i32))
                .sum::<f64>()
                / 6.0
        })
    })
}

/// The realistic optimiser input: jets in time of q, q', q'' on one B-spline span of duration
/// `T`, `q_d(t0 + tau) = sum_i B_i(s0 + tau / T) P_{d,i}`, with `P_{d,i}` parameter `4 d + i`
/// and `T` parameter `4 nv` (created by `var(value, index)`).
fn spline_jets<S: Scalar, const K: usize>(
    nv: usize,
    var: impl Fn(f64, usize) -> S,
) -> [Vec<Jet<S, K>>; 3] {
    let mut r = Lcg(11);
    let b = basis_coeffs(0.37);
    let t = var(0.8, 4 * nv);
    let inv_t = S::one() / &t;
    let mut pow = vec![S::one()];
    for k in 1..=K {
        let p = pow[k - 1].mul_ref(&inv_t);
        pow.push(p);
    }
    let q: Vec<Jet<S, K>> = (0..nv)
        .map(|d| {
            let base = if d == 2 { 1.0 } else { 0.0 };
            let p: Vec<S> = (0..4).map(|i| var(base + r.next(), 4 * d + i)).collect();
            Jet::from_fn(|k| {
                if k >= 4 {
                    return S::zero();
                }
                let mut c = p[0].clone() * b[0][k];
                for i in 1..4 {
                    c.add_scaled_assign(&p[i], b[i][k]);
                }
                c.mul_ref(&pow[k])
            })
        })
        .collect();
    // d/dt = (1/T) d/dsigma is already folded into the powers of 1/T: d/dtau of the jet.
    let qd: Vec<Jet<S, K>> = q.iter().map(|j| j.derivative()).collect();
    let qdd: Vec<Jet<S, K>> = qd.iter().map(|j| j.derivative()).collect();
    [q, qd, qdd]
}

fn inverse_dynamics<S: Scalar>(m: &Model, q: &[S], qd: &[S], qdd: &[S]) -> Vec<S> {
    let kin = forward_kinematics(m, q);
    rnea(m, &kin, q, qd, qdd, &[]).tau
}

fn bench_f64(c: &mut Criterion) {
    let mut g = c.benchmark_group("rnea_f64");
    g.measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    if let Some(m) = talos() {
        let [q, qd, qdd] = state_f64(m.nv());
        g.bench_function("talos_ff", |b| {
            b.iter(|| inverse_dynamics(&m, black_box(&q), &qd, &qdd))
        });
    }
    let m = ur5();
    let [q, qd, qdd] = state_f64(m.nv());
    g.bench_function("ur5", |b| {
        b.iter(|| inverse_dynamics(&m, black_box(&q), &qd, &qdd))
    });
    g.finish();

    let mut g = c.benchmark_group("crba_f64");
    g.measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    if let Some(m) = talos() {
        let [q, _, _] = state_f64(m.nv());
        g.bench_function("talos_ff", |b| {
            b.iter(|| {
                let q = black_box(&q);
                let kin = forward_kinematics(&m, q);
                crba(&m, &kin, q)
            })
        });
    }
    g.finish();
}

fn hrp2c() -> Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/robots/hrp2c.urdf");
    Model::from_urdf_file(p, BaseKind::FreeFlyer).unwrap()
}

/// `WinDual` seeding of the optimiser's parameters (as `mcmotion` does): the duration first,
/// then the control points of every dof in [`DofOrder`] (base and trunk dofs in the head, the
/// limbs' joints after it in DFS order).
fn win_variable(m: &Model) -> impl Fn(f64, usize) -> WinDual {
    let nv = m.nv();
    let np = 4 * nv + 1;
    let order = DofOrder::new(m);
    let mut pos = vec![0; nv];
    for (p, &d) in order.order.iter().enumerate() {
        pos[d] = p;
    }
    let head = 1 + 4 * order.head_dofs();
    move |v, i| {
        let internal = if i == 4 * nv {
            0
        } else {
            1 + 4 * pos[i / 4] + i % 4
        };
        WinDual::variable(v, np, head, internal)
    }
}

/// FK + RNEA (or FK alone) on jets.
fn run<S: Scalar>(m: &Model, rnea_too: bool, q: &[S], qd: &[S], qdd: &[S]) {
    if rnea_too {
        black_box(inverse_dynamics(m, black_box(q), qd, qdd));
    } else {
        black_box(forward_kinematics(m, black_box(q)));
    }
}

fn bench_jets(c: &mut Criterion) {
    let mut robots: Vec<(&str, Model)> = Vec::new();
    if let Some(m) = talos() {
        robots.push(("talos_ff", m));
    }
    robots.push(("hrp2c_ff", hrp2c()));

    let mut g = c.benchmark_group("rnea_jet_f64");
    g.measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    for (name, m) in &robots {
        let [q, qd, qdd] = spline_jets::<f64, 4>(m.nv(), |v, _| v);
        g.bench_function(*name, |b| {
            b.iter(|| inverse_dynamics(m, black_box(&q), &qd, &qdd))
        });
    }
    g.finish();

    for (group, rnea_too) in [("rnea_jet_dual", true), ("fk_jet_dual", false)] {
        let mut g = c.benchmark_group(group);
        g.measurement_time(Duration::from_secs(3))
            .warm_up_time(Duration::from_secs(1))
            .sample_size(20);
        for (name, m) in &robots {
            let nv = m.nv();
            let np = 4 * nv + 1;
            let [q, qd, qdd] = spline_jets::<DualDVec64, 4>(nv, |v, i| {
                mcmotion_core::scalar::dual_variable(v, np, i)
            });
            g.bench_function(BenchmarkId::new(format!("dvec/{name}"), np), |b| {
                b.iter(|| run(m, rnea_too, &q, &qd, &qdd))
            });
            let [q, qd, qdd] = spline_jets::<WinDual, 4>(nv, win_variable(m));
            g.bench_function(BenchmarkId::new(format!("win/{name}"), np), |b| {
                b.iter(|| run(m, rnea_too, &q, &qd, &qdd))
            });
            if *name == "talos_ff" && rnea_too {
                let [q, qd, qdd] = spline_jets::<DualSVec64<NS>, 4>(
                    nv,
                    mcmotion_core::scalar::sdual_variable::<NS>,
                );
                g.bench_function(BenchmarkId::new(format!("svec/{name}"), NS), |b| {
                    b.iter(|| run(m, rnea_too, &q, &qd, &qdd))
                });
            }
        }
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default();
    targets = bench_f64, bench_jets
}
criterion_main!(benches);
