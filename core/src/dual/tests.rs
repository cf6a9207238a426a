//! `WinDual` against num-dual's `DualDVec64` on random expression trees.

use super::WinDual;
use crate::scalar::{dual_gradient, dual_variable};
use crate::Scalar;
use num_dual::DualDVec64;

/// Deterministic pseudo-random numbers.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 11
    }
    fn unit(&mut self) -> f64 {
        self.next() as f64 / (1u64 << 53) as f64 - 0.5
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

type Pair = (WinDual, DualDVec64);

fn check(w: &WinDual, d: &DualDVec64, n: usize, what: &str) {
    assert!(
        (w.re() - d.re).abs() <= 1e-14 * (1.0 + d.re.abs()),
        "{what}: value {} vs {}",
        w.re(),
        d.re
    );
    let gd = dual_gradient(d, n);
    let gw = w.gradient(n);
    let scale = gd.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    for i in 0..n {
        assert!(
            (gw[i] - gd[i]).abs() <= 1e-14 * scale,
            "{what}: d/dx{i} {} vs {} (ranges {:?})",
            gw[i],
            gd[i],
            w.ranges()
        );
    }
}

/// One random operation on operands picked from `pool`.
// Why long: one arm per operation the property test draws.
fn step(r: &mut Lcg, pool: &[Pair]) -> (Pair, &'static str) {
    let (a, da) = &pool[r.below(pool.len())];
    let (b, db) = &pool[r.below(pool.len())];
    let (c, dc) = &pool[r.below(pool.len())];
    let k = 2.0 * r.unit();
    match r.below(30) {
        0 => ((a.clone() + b, da.clone() + db), "add ref"),
        1 => ((a.clone() + b.clone(), da.clone() + db.clone()), "add val"),
        2 => ((a.clone() - b, da.clone() - db), "sub ref"),
        3 => ((a.clone() - b.clone(), da.clone() - db.clone()), "sub val"),
        4 => ((a.clone() * b, da.clone() * db), "mul ref"),
        5 => ((a.clone() * b.clone(), da.clone() * db.clone()), "mul val"),
        6 => {
            let (b2, db2) = (b.clone().sq() + 0.5, Scalar::sq(db) + 0.5);
            ((a.clone() / &b2, da.clone() / &db2), "div ref")
        }
        7 => {
            let (b2, db2) = (b.clone().sq() + 0.5, Scalar::sq(db) + 0.5);
            ((a.clone() / b2, da.clone() / db2), "div val")
        }
        8 => ((a.clone() + k, da.clone() + k), "add f64"),
        9 => ((a.clone() - k, da.clone() - k), "sub f64"),
        10 => ((a.clone() * k, da.clone() * k), "mul f64"),
        11 => ((a.clone() / (k + 2.0), da.clone() / (k + 2.0)), "div f64"),
        12 => ((-a.clone(), -da.clone()), "neg"),
        13 => (
            (
                Scalar::sqrt(&(a.sq() + 0.1)),
                Scalar::sqrt(&(Scalar::sq(da) + 0.1)),
            ),
            "sqrt",
        ),
        14 => ((Scalar::sin(a), Scalar::sin(da)), "sin"),
        15 => ((Scalar::cos(a), Scalar::cos(da)), "cos"),
        16 => {
            let ((s, c), (ds, dc)) = (Scalar::sin_cos(a), Scalar::sin_cos(da));
            ((s * &c, ds * &dc), "sin_cos")
        }
        17 => ((Scalar::atan(a), Scalar::atan(da)), "atan"),
        18 => ((Scalar::atan2(a, b), Scalar::atan2(da, db)), "atan2"),
        19 => (
            (
                Scalar::exp(&(a.clone() * 0.3)),
                Scalar::exp(&(da.clone() * 0.3)),
            ),
            "exp",
        ),
        20 => (
            (
                Scalar::ln(&(a.sq() + 0.2)),
                Scalar::ln(&(Scalar::sq(da) + 0.2)),
            ),
            "ln",
        ),
        21 => {
            let n = r.below(6) as i32 - 1;
            let (a2, da2) = (a.clone() + 3.0, da.clone() + 3.0);
            ((Scalar::powi(&a2, n), Scalar::powi(&da2, n)), "powi")
        }
        22 => ((a.mul_ref(b), da.mul_ref(db)), "mul_ref"),
        23 => {
            let (mut x, mut dx) = (c.clone(), dc.clone());
            x.add_mul_assign(a, b);
            dx.add_mul_assign(da, db);
            ((x, dx), "add_mul_assign")
        }
        24 => {
            let (mut x, mut dx) = (c.clone(), dc.clone());
            x.sub_mul_assign(a, b);
            dx.sub_mul_assign(da, db);
            ((x, dx), "sub_mul_assign")
        }
        25 => {
            let (mut x, mut dx) = (c.clone(), dc.clone());
            x.add_scaled_assign(a, k);
            dx.add_scaled_assign(da, k);
            ((x, dx), "add_scaled_assign")
        }
        26 => {
            let (mut x, mut dx) = (c.clone(), dc.clone());
            x.add_assign_ref(a);
            dx.add_assign_ref(da);
            ((x, dx), "add_assign_ref")
        }
        27 => {
            let (mut x, mut dx) = (c.clone(), dc.clone());
            x += a.clone();
            x -= b;
            x *= k;
            x /= k + 2.0;
            x += k;
            x -= 0.5;
            dx += da.clone();
            dx -= db.clone();
            dx *= k;
            dx /= k + 2.0;
            dx += k;
            dx -= 0.5;
            ((x, dx), "assign ops")
        }
        28 => {
            let (mut x, mut dx) = (c.clone(), dc.clone());
            x *= b.clone();
            x /= a.sq() + 1.0;
            dx *= db.clone();
            dx /= Scalar::sq(da) + 1.0;
            ((x, dx), "mul/div assign")
        }
        _ => ((Scalar::sq(a), Scalar::sq(da)), "sq"),
    }
}

#[test]
fn random_expression_trees_match_num_dual() {
    let n = 24;
    for seed in 0..40u64 {
        let mut r = Lcg(seed + 1);
        let head = r.below(n + 1);
        let mut pool: Vec<Pair> = Vec::new();
        for _ in 0..6 {
            let i = r.below(n);
            let v = r.unit();
            pool.push((WinDual::variable(v, n, head, i), dual_variable(v, n, i)));
        }
        let c = r.unit();
        pool.push((WinDual::from_f64(c), DualDVec64::from_re(c)));
        for _ in 0..300 {
            let ((w, d), what) = step(&mut r, &pool);
            check(&w, &d, n, what);
            if d.re.is_finite() && d.re.abs() < 50.0 {
                if pool.len() > 40 {
                    // Drop an old one (its buffer goes back to the free list).
                    let i = 7 + r.below(pool.len() - 7);
                    pool.swap_remove(i);
                }
                pool.push((w, d));
            }
        }
    }
}

#[test]
fn windows_stay_local() {
    let n = 40;
    let head = 5;
    let t = WinDual::variable(0.8, n, head, 0);
    let a = WinDual::variable(0.3, n, head, 10);
    let b = WinDual::variable(0.4, n, head, 13);
    let far = WinDual::variable(0.4, n, head, 30);
    let x = Scalar::sin(&a).mul_ref(&b) * &t;
    assert_eq!(x.ranges(), (1, 10..14));
    let y = x.clone() + &far;
    assert_eq!(y.ranges(), (1, 10..31));
    assert_eq!(WinDual::zero().ranges(), (0, 0..0));
    assert!(WinDual::zero().is_empty());
    // Reused buffers carry garbage outside the ranges, which is never read.
    drop(y);
    let z = Scalar::cos(&b) + &a;
    assert_eq!(z.gradient(n)[11], 0.0);
    assert_eq!(z.derivative(13), -Scalar::sin(&0.4));
}

#[test]
fn jets_of_win_duals_match_jets_of_heap_duals() {
    use crate::Jet;
    let n = 12;
    let head = 2;
    let wv = |v: f64, i: usize| Jet::<WinDual, 4>::variable(WinDual::variable(v, n, head, i));
    let dv = |v: f64, i: usize| Jet::<DualDVec64, 4>::variable(dual_variable(v, n, i));
    let f = |x: &Jet<WinDual, 4>, y: &Jet<WinDual, 4>| {
        (x.sin() * y + x.atan2(y)) / (y.sq() + 1.0) + x.exp().sqrt() - y.powi(3)
    };
    let g = |x: &Jet<DualDVec64, 4>, y: &Jet<DualDVec64, 4>| {
        (x.sin() * y + x.atan2(y)) / (y.sq() + 1.0) + x.exp().sqrt() - y.powi(3)
    };
    let a = f(&wv(0.3, 0), &wv(-0.7, 7));
    let b = g(&dv(0.3, 0), &dv(-0.7, 7));
    for i in 0..=4 {
        check(a.coeff(i), b.coeff(i), n, "jet");
    }
}

/// Spare buffers of this thread of length `n`.
fn spare(n: usize) -> usize {
    super::POOL.with(|p| p.borrow_mut().list(n).len())
}

#[test]
fn buffers_of_two_lengths_are_both_kept_for_reuse() {
    // A fresh thread: an empty pool whatever the other tests did.
    std::thread::spawn(|| {
        let (a, b) = (
            WinDual::variable(1.0, 10, 0, 3),
            WinDual::variable(2.0, 20, 0, 5),
        );
        drop(a);
        drop(b);
        assert_eq!((spare(10), spare(20)), (1, 1));
        // Reused, not allocated: taking one of each leaves none.
        let (c, d) = (
            WinDual::variable(1.0, 10, 0, 3),
            WinDual::variable(2.0, 20, 0, 5),
        );
        assert_eq!((spare(10), spare(20)), (0, 0));
        assert_eq!(c.gradient(10)[3], 1.0);
        assert_eq!(d.gradient(20)[5], 1.0);
    })
    .join()
    .expect("the pool's thread");
}

#[test]
fn the_pool_forgets_the_least_recently_used_length() {
    let mut p = super::Pool { lists: Vec::new() };
    for n in 1..=super::POOL_LENGTHS {
        p.list(n).push(vec![0.0; n].into_boxed_slice());
    }
    // Length 1 used again: length 2 is now the least recent, and goes for a new one.
    assert_eq!(p.list(1).len(), 1);
    assert!(p.list(99).is_empty());
    let kept: Vec<usize> = p.lists.iter().map(|(n, l)| n * 100 + l.len()).collect();
    assert_eq!(kept, vec![9900, 101, 401, 301]);
}
