//! The numeric side: pivots of the leaves and hubs, the condensed matrix of `R` (one dense
//! product per hub group), its envelope factorisation, and the solve that undoes the
//! elimination. See [`super::roles`] for what is eliminated and why it is safe.

use super::envelope::{Envelope, Pivots};
use super::pattern::Pattern;
use super::roles::{Roles, NONE};

/// A pivot is zero when it is below this fraction of its row's largest entry.
const TINY_PIVOT: f64 = 1e-13;

/// What a factorisation tells Ipopt.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// Nonsingular with this many negative eigenvalues.
    Inertia(usize),
    /// Singular: this many pivots were zero.
    Singular(usize),
}

/// A KKT matrix's pattern, its elimination plan and its last factorisation.
#[derive(Debug)]
pub(crate) struct Condensed {
    pattern: Pattern,
    roles: Option<Roles>,
    diag: Vec<f64>,
    pair: Vec<f64>,
    /// Pivot of each leaf, then of each hub.
    leaf_pivot: Vec<f64>,
    hub_pivot: Vec<f64>,
    env: Envelope,
    /// Scratch for the group products and the solve.
    m: Vec<f64>,
    c: Vec<f64>,
    rhs_r: Vec<f64>,
    /// Times the roles were (re)computed.
    pub analyses: usize,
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
            m: Vec::new(),
            c: Vec::new(),
            rhs_r: Vec::new(),
            analyses: 0,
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
        self.pattern.gather(values, &mut self.diag, &mut self.pair);
        if self.roles.is_none() || !self.pivots() {
            let roles = Roles::new(&self.pattern, &self.diag, &self.pair);
            self.env = Envelope::new(roles.first.clone());
            self.roles = Some(roles);
            self.analyses += 1;
            let fits = self.pivots();
            debug_assert!(fits, "roles are read off these very values");
        }
        self.assemble();
        let roles = self.roles.as_ref().expect("set above");
        let eliminated_negative = roles.hubs.len();
        match self.env.factor(TINY_PIVOT) {
            Pivots::Negative(k) => Outcome::Inertia(eliminated_negative + k),
            Pivots::Singular(k) => Outcome::Singular(k),
        }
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

    /// The condensed matrix of `R` into the envelope.
    fn assemble(&mut self) {
        let roles = self.roles.as_ref().expect("roles before assembly");
        let env = &mut self.env;
        env.vals.iter_mut().for_each(|v| *v = 0.0);
        for (k, &v) in roles.order.iter().enumerate() {
            let o = env.base(k) + k;
            env.vals[o] = self.diag[v as usize];
        }
        for (i, &(_, u, pr)) in roles.leaves.iter().enumerate() {
            let k = roles.pos[u as usize];
            if k != NONE {
                let a = self.pair[pr as usize];
                let o = env.base(k as usize) + k as usize;
                env.vals[o] -= a * a / self.leaf_pivot[i];
            }
        }
        for &(hi, lo, pr) in &roles.rr {
            let o = env.base(hi as usize) + lo as usize;
            env.vals[o] += self.pair[pr as usize];
        }
        for g in &roles.groups {
            let (rows, k) = (g.hubs.len(), g.support.len());
            if k == 0 {
                continue;
            }
            self.m.resize(rows * k, 0.0);
            self.c.resize(k * k, 0.0);
            for (r, &h) in g.hubs.iter().enumerate() {
                let s = (-1.0 / self.hub_pivot[h as usize]).sqrt();
                let row = &mut self.m[r * k..(r + 1) * k];
                for (m, &(_, pr)) in row.iter_mut().zip(roles.r_of(h as usize)) {
                    *m = s * self.pair[pr as usize];
                }
            }
            // SAFETY: `m` is rows x k and `c` is k x k, both row-major and in bounds.
            unsafe {
                matrixmultiply::dgemm(
                    k,
                    rows,
                    k,
                    1.0,
                    self.m.as_ptr(),
                    1,
                    k as isize,
                    self.m.as_ptr(),
                    k as isize,
                    1,
                    0.0,
                    self.c.as_mut_ptr(),
                    k as isize,
                    1,
                );
            }
            for (a, &pa) in g.support.iter().enumerate() {
                let base = env.base(pa as usize);
                let crow = &self.c[a * k..a * k + a + 1];
                for (&pb, &cv) in g.support[..=a].iter().zip(crow) {
                    env.vals[base + pb as usize] += cv;
                }
            }
        }
    }

    /// Solves with the last factorisation, `b` overwritten by the solution.
    pub fn solve(&mut self, b: &mut [f64]) {
        let roles = self.roles.as_ref().expect("a factorisation before a solve");
        // Leaves: b_u -= a b_l / p_l for the leaf's neighbour (hub or R).
        for (i, &(l, u, pr)) in roles.leaves.iter().enumerate() {
            let t = b[l as usize] / self.leaf_pivot[i];
            b[u as usize] -= self.pair[pr as usize] * t;
        }
        let nr = roles.order.len();
        self.rhs_r.clear();
        self.rhs_r
            .extend(roles.order.iter().map(|&v| b[v as usize]));
        for (h, &hn) in roles.hubs.iter().enumerate() {
            let t = b[hn as usize] / self.hub_pivot[h];
            for &(k, pr) in roles.r_of(h) {
                self.rhs_r[k as usize] -= self.pair[pr as usize] * t;
            }
        }
        debug_assert_eq!(self.rhs_r.len(), nr);
        self.env.solve(&mut self.rhs_r);
        for (k, &v) in roles.order.iter().enumerate() {
            b[v as usize] = self.rhs_r[k];
        }
        for (h, &hn) in roles.hubs.iter().enumerate() {
            let s: f64 = roles
                .r_of(h)
                .iter()
                .map(|&(k, pr)| self.pair[pr as usize] * self.rhs_r[k as usize])
                .sum();
            b[hn as usize] = (b[hn as usize] - s) / self.hub_pivot[h];
        }
        // Leaves last: x_l = (b_l - a x_u) / p_l, b_l untouched so far.
        for (i, &(l, u, pr)) in roles.leaves.iter().enumerate() {
            b[l as usize] =
                (b[l as usize] - self.pair[pr as usize] * b[u as usize]) / self.leaf_pivot[i];
        }
    }
}
