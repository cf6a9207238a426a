//! The numeric side: pivots of the leaves and hubs, the condensed matrix of `R` (one dense
//! product per hub group, groups in parallel), its envelope factorisation, and the solve
//! that undoes the elimination (its loops over the hubs in parallel: on `kick` a solve took
//! 9.2 ms on one thread and 5.7 ms on two, stop 50). See [`super::roles`] for what is
//! eliminated and why.
//!
//! Ipopt refactorises for each inertia correction with only `δx = δs` changed. With
//! `δd = 0` a hub's weight is `w = Σs + δs`, so every weight moves by the same `β` and the
//! condensed matrix by `β Jdᵀ Jd` plus diagonal terms: the second and later factorisations
//! of one matrix start from the first one's condensed matrix and the unweighted Gram
//! `Jdᵀ Jd` (computed once per matrix, at its first correction) instead of condensing again.
//! A new matrix's unperturbed try is answered singular without one where the matrix before
//! was ([`Tries`]).

use super::envelope::{Envelope, Pivots};
use super::pattern::Pattern;
use super::roles::{Group, Roles, NONE};
use super::tries::Tries;
use rayon::prelude::*;
use std::time::Instant;

/// A pivot is zero when it is below this fraction of its row's largest entry.
const TINY_PIVOT: f64 = 1e-13;

/// Groups whose product has at most this many multiply-adds are summed directly (a dense
/// product's set-up costs more; the control-point limit rows are groups of 1 x 3).
const SMALL_PRODUCT: usize = 4096;

/// Hubs per task of the solve's parallel loops. Fixed, so that the hubs' sums are added in
/// the same order on any number of threads.
const SOLVE_CHUNK: usize = 512;

/// Relative spread of the hubs' weight changes within which they count as one shift `β`.
const UNIFORM_SHIFT: f64 = 1e-12;

/// What a factorisation tells Ipopt.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// Nonsingular with this many negative eigenvalues.
    Inertia(usize),
    /// Singular: this many pivots were zero.
    Singular(usize),
}

/// The first factorisation of a matrix, kept for the inertia corrections that follow.
#[derive(Debug, Default)]
struct Base {
    /// Hub weights.
    weight: Vec<f64>,
    /// Diagonal of `R` before the hub products.
    diag_r: Vec<f64>,
    /// The condensed matrix (envelope values).
    matrix: Vec<f64>,
    /// `Σ_h a_h a_hᵀ` in the envelope, once a correction needed it.
    gram: Option<Vec<f64>>,
}

/// A KKT matrix's pattern, its elimination plan and its last factorisation.
#[derive(Debug)]
pub(crate) struct Condensed {
    pattern: Pattern,
    roles: Option<Roles>,
    diag: Vec<f64>,
    pair: Vec<f64>,
    leaf_pivot: Vec<f64>,
    hub_pivot: Vec<f64>,
    env: Envelope,
    base: Option<Base>,
    rhs_r: Vec<f64>,
    /// Times the roles were (re)computed.
    pub analyses: usize,
    /// Factorisations that started from the base's condensed matrix (inertia corrections).
    pub shifted: usize,
    /// Of the last factorisation: condensing time and envelope factorisation time (s).
    pub last_split: (f64, f64),
    tries: Tries,
    /// The last call was answered without a factorisation (there is none to solve with).
    pub answered: bool,
}

impl Condensed {
    /// The pattern of Ipopt's triplets (1-based).
    pub fn new(n: usize, rows: &[i32], cols: &[i32]) -> Condensed {
        let pattern = Pattern::new(n, rows, cols);
        let npairs = pattern.pairs.len();
        Condensed {
            pattern,
            roles: None,
            diag: vec![0.0; n],
            pair: vec![0.0; npairs],
            leaf_pivot: Vec::new(),
            hub_pivot: Vec::new(),
            env: Envelope::default(),
            base: None,
            rhs_r: Vec::new(),
            analyses: 0,
            shifted: 0,
            last_split: (0.0, 0.0),
            tries: Tries::default(),
            answered: false,
        }
    }

    /// Triplets whose indices were out of range.
    pub fn out_of_range(&self) -> usize {
        self.pattern.out_of_range
    }

    /// Order of the condensed matrix and its envelope's length (after a factorisation).
    pub fn condensed_size(&self) -> (usize, usize) {
        (self.env.n(), self.env.vals.len())
    }

    /// Factorises the matrix with these values (one per triplet).
    pub fn factorize(&mut self, values: &[f64]) -> Outcome {
        let start = Instant::now();
        self.pattern.gather(values, &mut self.diag, &mut self.pair);
        if self.tries.start(&self.pair) {
            // A base is of one matrix (its corrections change diagonals only).
            self.base = None;
        }
        // An inequality row's own diagonal is `-δd`.
        let rows_delta = self
            .roles
            .as_ref()
            .and_then(|r| Some(-self.diag[*r.hubs.first()? as usize]));
        self.answered = false;
        if let Some(answer) = rows_delta.and_then(|d| self.tries.answer(d)) {
            self.answered = true;
            self.last_split = (start.elapsed().as_secs_f64(), 0.0);
            return answer;
        }
        if self.roles.is_none() || !self.pivots() {
            let roles = Roles::new(&self.pattern, &self.diag, &self.pair);
            self.env = Envelope::new(roles.first.clone());
            self.roles = Some(roles);
            self.base = None;
            self.analyses += 1;
            let fits = self.pivots();
            debug_assert!(fits, "roles are read off these very values");
        }
        match self.shift() {
            Some(beta) => {
                self.shifted += 1;
                self.assemble_shifted(beta);
            }
            None => self.assemble(),
        }
        let condensed = start.elapsed().as_secs_f64();
        let eliminated_negative = self.hub_pivot.len();
        let pivots = self.env.factor(TINY_PIVOT);
        self.last_split = (condensed, start.elapsed().as_secs_f64() - condensed);
        let outcome = match pivots {
            Pivots::Negative(k) => Outcome::Inertia(eliminated_negative + k),
            Pivots::Singular(k) => Outcome::Singular(k),
        };
        self.tries.record(outcome);
        outcome
    }

    /// Pivots of the leaves and hubs; false when a sign no longer fits the roles.
    fn pivots(&mut self) -> bool {
        let roles = self.roles.as_ref().expect("roles before pivots");
        self.leaf_pivot.clear();
        for &(l, _, _) in &roles.leaves {
            let d = self.diag[l as usize];
            if d.is_nan() || d <= 0.0 {
                return false;
            }
            self.leaf_pivot.push(d);
        }
        self.hub_pivot.clear();
        for (h, &hn) in roles.hubs.iter().enumerate() {
            let mut d = self.diag[hn as usize];
            for &li in roles.leaves_of(h) {
                let a = self.pair[roles.leaves[li as usize].2 as usize];
                d -= a * a / self.leaf_pivot[li as usize];
            }
            if d.is_nan() || d >= 0.0 {
                return false;
            }
            self.hub_pivot.push(d);
        }
        true
    }

    /// The uniform change `β` of every hub weight since the base, when only diagonals moved.
    fn shift(&self) -> Option<f64> {
        let base = self.base.as_ref()?;
        let weights = self.hub_pivot.iter().map(|d| -1.0 / d);
        let mut changes = weights
            .zip(&base.weight)
            .map(|(w, w0)| (w - w0, w.abs().max(w0.abs())));
        let Some((beta, _)) = changes.next() else {
            return Some(0.0);
        };
        changes
            .all(|(dw, scale)| (dw - beta).abs() <= UNIFORM_SHIFT * scale.max(beta.abs()))
            .then_some(beta)
    }

    /// Diagonal of `R` before the hub products: the matrix's own, minus the leaves' updates.
    fn diag_r(&self) -> Vec<f64> {
        let roles = self.roles.as_ref().expect("roles before assembly");
        let mut d: Vec<f64> = roles.order.iter().map(|&v| self.diag[v as usize]).collect();
        for (i, &(_, u, pr)) in roles.leaves.iter().enumerate() {
            let k = roles.pos[u as usize];
            if k != NONE {
                let a = self.pair[pr as usize];
                d[k as usize] -= a * a / self.leaf_pivot[i];
            }
        }
        d
    }

    /// The condensed matrix of `R` into the envelope, kept as the base of corrections.
    fn assemble(&mut self) {
        let roles = self.roles.as_ref().expect("roles before assembly");
        let diag_r = self.diag_r();
        let env = &mut self.env;
        env.vals.iter_mut().for_each(|v| *v = 0.0);
        for (k, d) in diag_r.iter().enumerate() {
            let o = env.base(k) + k;
            env.vals[o] = *d;
        }
        for &(hi, lo, pr) in &roles.rr {
            let o = env.base(hi as usize) + lo as usize;
            env.vals[o] += self.pair[pr as usize];
        }
        let weight: Vec<f64> = self.hub_pivot.iter().map(|d| -1.0 / d).collect();
        add_products(roles, &self.pair, &weight, env);
        self.base = Some(Base {
            weight,
            diag_r,
            matrix: env.vals.clone(),
            gram: None,
        });
    }

    /// The base's condensed matrix moved by `β Jdᵀ Jd` and the new diagonal.
    fn assemble_shifted(&mut self, beta: f64) {
        let roles = self.roles.as_ref().expect("roles before assembly");
        let diag_r = self.diag_r();
        let base = self.base.as_mut().expect("a shift needs a base");
        let env = &mut self.env;
        env.vals.copy_from_slice(&base.matrix);
        if beta != 0.0 {
            let gram = base.gram.get_or_insert_with(|| {
                let mut g = Envelope::new(roles.first.clone());
                add_products(roles, &self.pair, &vec![1.0; roles.hubs.len()], &mut g);
                g.vals
            });
            for (v, g) in env.vals.iter_mut().zip(gram.iter()) {
                *v += beta * g;
            }
        }
        for (k, (d, d0)) in diag_r.iter().zip(&base.diag_r).enumerate() {
            let o = env.base(k) + k;
            env.vals[o] += d - d0;
        }
    }

    /// Solves with the last factorisation, `b` overwritten by the solution; false (and `b`
    /// untouched) when the last call was answered without one.
    pub fn solve(&mut self, b: &mut [f64]) -> bool {
        if self.answered {
            return false;
        }
        let roles = self.roles.as_ref().expect("a factorisation before a solve");
        // Leaves: b_u -= a b_l / p_l for the leaf's neighbour (hub or R).
        for (i, &(l, u, pr)) in roles.leaves.iter().enumerate() {
            let t = b[l as usize] / self.leaf_pivot[i];
            b[u as usize] -= self.pair[pr as usize] * t;
        }
        self.rhs_r.clear();
        self.rhs_r
            .extend(roles.order.iter().map(|&v| b[v as usize]));
        // Hubs: r -= a_h b_h / p_h, each chunk of hubs into its own sum, the sums added in
        // chunk order (so the result does not depend on the number of threads).
        let (pair, hub_pivot, nr) = (&self.pair, &self.hub_pivot, self.rhs_r.len());
        let sums: Vec<Vec<f64>> = roles
            .hubs
            .par_chunks(SOLVE_CHUNK)
            .enumerate()
            .map(|(c, hubs)| {
                let mut r = vec![0.0; nr];
                for (i, &hn) in hubs.iter().enumerate() {
                    let h = c * SOLVE_CHUNK + i;
                    let t = b[hn as usize] / hub_pivot[h];
                    for &(k, pr) in roles.r_of(h) {
                        r[k as usize] += pair[pr as usize] * t;
                    }
                }
                r
            })
            .collect();
        for sum in &sums {
            for (x, v) in self.rhs_r.iter_mut().zip(sum) {
                *x -= v;
            }
        }
        self.env.solve(&mut self.rhs_r);
        for (k, &v) in roles.order.iter().enumerate() {
            b[v as usize] = self.rhs_r[k];
        }
        let rhs_r = &self.rhs_r;
        let dots: Vec<f64> = (0..roles.hubs.len())
            .into_par_iter()
            .with_min_len(SOLVE_CHUNK)
            .map(|h| {
                roles
                    .r_of(h)
                    .iter()
                    .map(|&(k, pr)| pair[pr as usize] * rhs_r[k as usize])
                    .sum()
            })
            .collect();
        for ((&hn, s), p) in roles.hubs.iter().zip(dots).zip(hub_pivot) {
            b[hn as usize] = (b[hn as usize] - s) / p;
        }
        // Leaves last: x_l = (b_l - a x_u) / p_l, b_l untouched so far.
        for (i, &(l, u, pr)) in roles.leaves.iter().enumerate() {
            let x = (b[l as usize] - self.pair[pr as usize] * b[u as usize]) / self.leaf_pivot[i];
            b[l as usize] = x;
        }
        true
    }
}

/// Adds `Σ_h weight_h a_h a_hᵀ` over every hub group to `env`: large groups as dense
/// products `Mᵀ M` (`M` the group's rows scaled by `√w`) computed in parallel, small ones
/// directly.
fn add_products(roles: &Roles, pair: &[f64], weight: &[f64], env: &mut Envelope) {
    let cost = |g: &Group| g.hubs.len() * g.support.len() * g.support.len();
    let large: Vec<&Group> = roles
        .groups
        .iter()
        .filter(|g| cost(g) > SMALL_PRODUCT)
        .collect();
    for g in roles.groups.iter().filter(|g| cost(g) <= SMALL_PRODUCT) {
        for &h in &g.hubs {
            let w = weight[h as usize];
            let entries = roles.r_of(h as usize);
            for (a, &(pa, pra)) in entries.iter().enumerate() {
                let base = env.base(pa as usize);
                let wa = w * pair[pra as usize];
                for &(pb, prb) in &entries[..=a] {
                    env.vals[base + pb as usize] += wa * pair[prb as usize];
                }
            }
        }
    }
    // Products in chunks, so the memory held at once stays bounded.
    for chunk in large.chunks(16) {
        let products: Vec<Vec<f64>> = chunk
            .par_iter()
            .map(|g| product(roles, g, pair, weight))
            .collect();
        for (g, c) in chunk.iter().zip(products) {
            let k = g.support.len();
            for (a, &pa) in g.support.iter().enumerate() {
                let base = env.base(pa as usize);
                for (&pb, &cv) in g.support[..=a].iter().zip(&c[a * k..a * k + a + 1]) {
                    env.vals[base + pb as usize] += cv;
                }
            }
        }
    }
}

/// Column blocks of `Mᵀ M` computed together: only blocks on or below the diagonal are
/// formed, (nb + 1) / 2nb of the full product's multiply-adds for nb blocks.
const PRODUCT_BLOCK: usize = 64;

/// The lower triangle of `Mᵀ M` (row-major `k x k`; above the diagonal only inside the
/// diagonal blocks) of one group, `M` its hubs' rows scaled by `√w`.
fn product(roles: &Roles, g: &Group, pair: &[f64], weight: &[f64]) -> Vec<f64> {
    let (rows, k) = (g.hubs.len(), g.support.len());
    let mut m = vec![0.0; rows * k];
    for (r, &h) in g.hubs.iter().enumerate() {
        let s = weight[h as usize].sqrt();
        for (x, &(_, pr)) in m[r * k..(r + 1) * k].iter_mut().zip(roles.r_of(h as usize)) {
            *x = s * pair[pr as usize];
        }
    }
    let mut c = vec![0.0; k * k];
    for a0 in (0..k).step_by(PRODUCT_BLOCK) {
        let ka = PRODUCT_BLOCK.min(k - a0);
        for b0 in (0..=a0).step_by(PRODUCT_BLOCK) {
            let kb = PRODUCT_BLOCK.min(k - b0);
            // SAFETY: `m` is rows x k and `c` is k x k, both row-major; the block
            // `[a0, a0 + ka) x [b0, b0 + kb)` is in bounds of both.
            unsafe {
                matrixmultiply::dgemm(
                    ka,
                    rows,
                    kb,
                    1.0,
                    m.as_ptr().add(a0),
                    1,
                    k as isize,
                    m.as_ptr().add(b0),
                    k as isize,
                    1,
                    0.0,
                    c.as_mut_ptr().add(a0 * k + b0),
                    k as isize,
                    1,
                );
            }
        }
    }
    c
}
