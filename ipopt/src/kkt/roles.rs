//! Which nodes of an Ipopt KKT matrix are eliminated in closed form, and in which order the
//! rest are factorised.
//!
//! Ipopt's augmented system for `x`, the slacks `s`, and the rows `c` (equalities) and `d`
//! (inequalities) is
//!
//! ```text
//! [ W + Σx + δx    0      Jcᵀ    Jdᵀ ]
//! [ 0            Σs + δs   0     -I  ]
//! [ Jc             0      -δc     0  ]
//! [ Jd            -I       0    -δd  ]
//! ```
//!
//! A slack touches one row only and its pivot `Σs + δs` is positive: it is a *leaf*. Its row
//! (a *hub*) then has the pivot `-δd - 1/(Σs + δs) < 0`, and hubs do not touch one another,
//! so eliminating every leaf, then every hub, leaves `K = W + Σx + δx + Jdᵀ diag(w) Jd`
//! (`w > 0`) bordered by the equality rows: a matrix of the decision variables alone, banded
//! in time for a motion. The roles are read off the pattern and the signs of the first
//! values, not assumed, so the restoration phase's system (whose `n` and `p` variables are
//! leaves of every row) is condensed the same way; the roles are checked at every
//! factorisation and recomputed when a sign no longer fits.
//!
//! The rest `R` (variables and equality rows) is ordered for an envelope factorisation:
//! reverse Cuthill–McKee over the variables, the few that touch most of the matrix
//! (durations, floating values) last, and each equality row right after the last variable
//! it touches, so that its pivot is formed from factorised variables and is negative.

use super::pattern::Pattern;
use std::collections::{HashMap, VecDeque};

/// Marks a node outside `R`.
pub(crate) const NONE: u32 = u32::MAX;

/// A node of `R` whose degree exceeds one of these multiples of the median is ordered last;
/// each gives a candidate order, and the one with the smallest envelope is taken.
const DENSE_DEGREE_FACTORS: [f64; 4] = [3.0, 2.0, 1.5, 1.2];

/// Hubs whose rows touch exactly the same nodes of `R`: one dense product `Mᵀ M` each.
#[derive(Debug)]
pub(crate) struct Group {
    /// Positions in `R`, ascending.
    pub support: Vec<u32>,
    /// Hub indices; each hub's entries in `hub_r` follow `support`.
    pub hubs: Vec<u32>,
}

/// The elimination plan of one KKT pattern.
#[derive(Debug)]
pub(crate) struct Roles {
    /// `(leaf, neighbour, pair)`.
    pub leaves: Vec<(u32, u32, u32)>,
    /// Hub nodes.
    pub hubs: Vec<u32>,
    /// `hub_leaf[hub_leaf_start[h]..hub_leaf_start[h + 1]]`: indices into `leaves`.
    pub hub_leaf_start: Vec<u32>,
    pub hub_leaf: Vec<u32>,
    /// `hub_r[hub_r_start[h]..hub_r_start[h + 1]]`: `(position in R, pair)`, ascending.
    pub hub_r_start: Vec<u32>,
    pub hub_r: Vec<(u32, u32)>,
    /// Nodes of `R` in elimination order.
    pub order: Vec<u32>,
    /// Position in `order` of each node, [`NONE`] outside `R`.
    pub pos: Vec<u32>,
    /// Off-diagonal pairs inside `R`: `(higher position, lower position, pair)`.
    pub rr: Vec<(u32, u32, u32)>,
    /// Hub groups.
    pub groups: Vec<Group>,
    /// First envelope column of each position of `R`.
    pub first: Vec<usize>,
}

impl Roles {
    /// Reads the roles off the pattern and the current diagonal and pair values.
    // Why long: the roles are read off in one order (leaves, their pairs, hub groups,
    // equality-like nodes), each step on the arrays the ones before filled.
    pub fn new(p: &Pattern, diag: &[f64], pair: &[f64]) -> Roles {
        let n = p.n;
        let deg = |v: usize| p.neighbours(v).len();
        let mut is_leaf = vec![false; n];
        for (v, leaf) in is_leaf.iter_mut().enumerate() {
            if deg(v) == 1 && diag[v] > 0.0 {
                let u = p.neighbours(v)[0].0 as usize;
                // Of two leaves that only touch each other, the lower one is eliminated first.
                if deg(u) == 1 && diag[u] > 0.0 && u < v {
                    continue;
                }
                *leaf = true;
            }
        }
        let mut leaves = Vec::new();
        let mut update = vec![0.0; n];
        for v in (0..n).filter(|&v| is_leaf[v]) {
            let (u, pr) = p.neighbours(v)[0];
            update[u as usize] += pair[pr as usize] * pair[pr as usize] / diag[v];
            leaves.push((v as u32, u, pr));
        }
        let mut hub_of = vec![NONE; n];
        let mut hubs = Vec::new();
        let mut candidates: Vec<u32> = leaves.iter().map(|l| l.1).collect();
        candidates.sort_unstable();
        candidates.dedup();
        for &u in &candidates {
            let u = u as usize;
            let fits = !is_leaf[u]
                && diag[u] - update[u] < 0.0
                && p.neighbours(u)
                    .iter()
                    .all(|&(w, _)| hub_of[w as usize] == NONE);
            if fits {
                hub_of[u] = hubs.len() as u32;
                hubs.push(u as u32);
            }
        }
        let mut hub_leaf_lists = vec![Vec::new(); hubs.len()];
        for (i, l) in leaves.iter().enumerate() {
            if hub_of[l.1 as usize] != NONE {
                hub_leaf_lists[hub_of[l.1 as usize] as usize].push(i as u32);
            }
        }
        let (hub_leaf_start, hub_leaf) = flatten(hub_leaf_lists);
        let in_r = |v: usize| !is_leaf[v] && hub_of[v] == NONE;
        let r_nodes: Vec<u32> = (0..n).filter(|&v| in_r(v)).map(|v| v as u32).collect();
        let mut local = vec![NONE; n];
        for (i, &v) in r_nodes.iter().enumerate() {
            local[v as usize] = i as u32;
        }
        // Groups by the exact set of R nodes a hub touches (local indices, ascending).
        let mut group_of: HashMap<Vec<u32>, usize> = HashMap::new();
        let mut group_sets: Vec<Vec<u32>> = Vec::new();
        let mut group_hubs: Vec<Vec<u32>> = Vec::new();
        for (h, &hn) in hubs.iter().enumerate() {
            let mut set: Vec<u32> = p
                .neighbours(hn as usize)
                .iter()
                .filter(|&&(w, _)| in_r(w as usize))
                .map(|&(w, _)| local[w as usize])
                .collect();
            set.sort_unstable();
            let g = *group_of.entry(set.clone()).or_insert_with(|| {
                group_sets.push(set);
                group_hubs.push(Vec::new());
                group_sets.len() - 1
            });
            group_hubs[g].push(h as u32);
        }
        let nr = r_nodes.len();
        let mut direct: Vec<Vec<u32>> = vec![Vec::new(); nr];
        for (_, (a, b)) in p.sorted_pairs() {
            let (a, b) = (a as usize, b as usize);
            if in_r(a) && in_r(b) {
                direct[local[a] as usize].push(local[b]);
                direct[local[b] as usize].push(local[a]);
            }
        }
        let mut member: Vec<Vec<u32>> = vec![Vec::new(); nr];
        for (g, set) in group_sets.iter().enumerate() {
            for &r in set {
                member[r as usize].push(g as u32);
            }
        }
        // Equality-like nodes: no hub touches them and their pivot is not positive.
        let dual: Vec<bool> = r_nodes
            .iter()
            .enumerate()
            .map(|(i, &v)| member[i].is_empty() && diag[v as usize] - update[v as usize] <= 0.0)
            .collect();
        let graph = Graph {
            direct: &direct,
            member: &member,
            sets: &group_sets,
        };
        let order_local = graph.order(&dual);
        let mut pos = vec![NONE; n];
        let order: Vec<u32> = order_local.iter().map(|&i| r_nodes[i as usize]).collect();
        let mut pos_local = vec![0u32; nr];
        for (k, &i) in order_local.iter().enumerate() {
            pos_local[i as usize] = k as u32;
            pos[r_nodes[i as usize] as usize] = k as u32;
        }
        let mut first: Vec<usize> = (0..nr).collect();
        let mut rr = Vec::new();
        for (pr, (a, b)) in p.sorted_pairs() {
            let (pa, pb) = (pos[a as usize], pos[b as usize]);
            if pa != NONE && pb != NONE {
                let (hi, lo) = (pa.max(pb), pa.min(pb));
                first[hi as usize] = first[hi as usize].min(lo as usize);
                rr.push((hi, lo, pr));
            }
        }
        let mut groups = Vec::with_capacity(group_sets.len());
        for (set, hubs_in) in group_sets.iter().zip(group_hubs) {
            let mut support: Vec<u32> = set.iter().map(|&i| pos_local[i as usize]).collect();
            support.sort_unstable();
            if let Some(&m) = support.first() {
                for &s in &support {
                    first[s as usize] = first[s as usize].min(m as usize);
                }
            }
            groups.push(Group {
                support,
                hubs: hubs_in,
            });
        }
        let hub_r_lists: Vec<Vec<(u32, u32)>> = hubs
            .iter()
            .map(|&h| {
                let mut e: Vec<(u32, u32)> = p
                    .neighbours(h as usize)
                    .iter()
                    .filter(|&&(w, _)| pos[w as usize] != NONE)
                    .map(|&(w, pr)| (pos[w as usize], pr))
                    .collect();
                e.sort_unstable();
                e
            })
            .collect();
        let (hub_r_start, hub_r) = flatten(hub_r_lists);
        Roles {
            leaves,
            hubs,
            hub_leaf_start,
            hub_leaf,
            hub_r_start,
            hub_r,
            order,
            pos,
            rr,
            groups,
            first,
        }
    }

    /// Leaf indices of hub `h`.
    pub fn leaves_of(&self, h: usize) -> &[u32] {
        &self.hub_leaf[self.hub_leaf_start[h] as usize..self.hub_leaf_start[h + 1] as usize]
    }

    /// `(position in R, pair)` of hub `h`, ascending.
    pub fn r_of(&self, h: usize) -> &[(u32, u32)] {
        &self.hub_r[self.hub_r_start[h] as usize..self.hub_r_start[h + 1] as usize]
    }
}

/// Compressed lists.
fn flatten<T>(lists: Vec<Vec<T>>) -> (Vec<u32>, Vec<T>) {
    let mut start = vec![0u32];
    let mut items = Vec::new();
    for l in lists {
        items.extend(l);
        start.push(items.len() as u32);
    }
    (start, items)
}

/// The graph of `R` after condensing: direct pairs plus one clique per hub group.
struct Graph<'a> {
    direct: &'a [Vec<u32>],
    member: &'a [Vec<u32>],
    sets: &'a [Vec<u32>],
}

impl Graph<'_> {
    /// Exact degree of every node.
    fn degrees(&self) -> Vec<usize> {
        let nr = self.direct.len();
        let mut mark = vec![usize::MAX; nr];
        (0..nr)
            .map(|v| {
                let mut d = 0;
                mark[v] = v;
                let groups = self.member[v].iter().map(|&g| &self.sets[g as usize]);
                for w in self.direct[v].iter().chain(groups.flatten()) {
                    if mark[*w as usize] != v {
                        mark[*w as usize] = v;
                        d += 1;
                    }
                }
                d
            })
            .collect()
    }

    /// Breadth-first levels from `start` over `allowed` nodes, neighbours by rising degree;
    /// returns the visit order and the last level.
    fn bfs(&self, start: usize, allowed: &[bool], deg: &[usize], seen: &mut [bool]) -> Vec<u32> {
        let mut expanded = vec![false; self.sets.len()];
        let mut order = vec![start as u32];
        let mut queue = VecDeque::from([start]);
        seen[start] = true;
        let mut next = Vec::new();
        while let Some(v) = queue.pop_front() {
            next.clear();
            for &w in &self.direct[v] {
                if allowed[w as usize] && !seen[w as usize] {
                    seen[w as usize] = true;
                    next.push(w);
                }
            }
            for &g in &self.member[v] {
                if !std::mem::replace(&mut expanded[g as usize], true) {
                    for &w in &self.sets[g as usize] {
                        if allowed[w as usize] && !seen[w as usize] {
                            seen[w as usize] = true;
                            next.push(w);
                        }
                    }
                }
            }
            next.sort_by_key(|&w| deg[w as usize]);
            for &w in &next {
                queue.push_back(w as usize);
                order.push(w);
            }
        }
        order
    }

    /// Reverse Cuthill–McKee over the `allowed` nodes, component by component, each from a
    /// pseudo-peripheral start.
    fn rcm(&self, allowed: &[bool], deg: &[usize]) -> Vec<u32> {
        let nr = self.direct.len();
        let mut seen = vec![false; nr];
        let mut cm: Vec<u32> = Vec::with_capacity(nr);
        let mut by_degree: Vec<usize> = (0..nr).filter(|&v| allowed[v]).collect();
        by_degree.sort_by_key(|&v| deg[v]);
        for &s in &by_degree {
            if seen[s] {
                continue;
            }
            // A pseudo-peripheral start: the lowest-degree node of the last level, twice.
            let mut start = s;
            for _ in 0..2 {
                let mut trial = seen.clone();
                let visit = self.bfs(start, allowed, deg, &mut trial);
                start = *visit.last().unwrap_or(&(start as u32)) as usize;
            }
            cm.extend(self.bfs(start, allowed, deg, &mut seen));
        }
        cm.reverse();
        cm
    }

    /// `primal` with every `dual` node right after its last primal neighbour (before all, if
    /// none).
    fn with_duals(&self, primal: &[u32], dual: &[bool]) -> Vec<u32> {
        let nr = self.direct.len();
        let mut rank = vec![usize::MAX; nr];
        for (k, &v) in primal.iter().enumerate() {
            rank[v as usize] = k;
        }
        let mut after: Vec<Vec<u32>> = vec![Vec::new(); primal.len() + 1];
        for v in (0..nr).filter(|&v| dual[v]) {
            let key = self.direct[v]
                .iter()
                .filter(|&&w| !dual[w as usize])
                .map(|&w| rank[w as usize] + 1)
                .max()
                .unwrap_or(0);
            after[key].push(v as u32);
        }
        let mut order = Vec::with_capacity(nr);
        order.extend(after[0].iter().copied());
        for (k, &v) in primal.iter().enumerate() {
            order.push(v);
            order.extend(after[k + 1].iter().copied());
        }
        order
    }

    /// Entries of the envelope of the matrix in `order`: each row from its first neighbour
    /// to the diagonal.
    fn envelope(&self, order: &[u32]) -> usize {
        let nr = self.direct.len();
        let mut pos = vec![0usize; nr];
        for (k, &v) in order.iter().enumerate() {
            pos[v as usize] = k;
        }
        let mut first = pos.clone();
        for (v, ns) in self.direct.iter().enumerate() {
            for &w in ns {
                first[v] = first[v].min(pos[w as usize]);
            }
        }
        for set in self.sets {
            let m = set.iter().map(|&w| pos[w as usize]).min().unwrap_or(0);
            for &w in set {
                first[w as usize] = first[w as usize].min(m);
            }
        }
        (0..nr).map(|v| pos[v] - first[v] + 1).sum()
    }

    /// Elimination order of `R` (local indices): reverse Cuthill–McKee over the ordinary
    /// variables, the dense ones last, every `dual` node after its last neighbour. Which
    /// nodes are dense is tried at each of [`DENSE_DEGREE_FACTORS`] and the order with the
    /// smallest envelope kept: a phase's duration touches about twice as many variables as
    /// a control point, and among the levels it drags every later row back to its column
    /// (measured, envelope entries with the factor 3 alone against the best: `romeo_step`
    /// 261 785 against 166 417, `table_lean` 83 887 against 72 289, `platform_walk`
    /// 305 979 against 290 251).
    fn order(&self, dual: &[bool]) -> Vec<u32> {
        let nr = self.direct.len();
        let deg = self.degrees();
        let mut primal_deg: Vec<usize> = (0..nr).filter(|&v| !dual[v]).map(|v| deg[v]).collect();
        primal_deg.sort_unstable();
        let median = primal_deg.get(primal_deg.len() / 2).copied().unwrap_or(0);
        let mut candidates = Vec::new();
        for factor in DENSE_DEGREE_FACTORS {
            let dense: Vec<bool> = (0..nr)
                .map(|v| !dual[v] && deg[v] as f64 > factor * median.max(1) as f64)
                .collect();
            let allowed: Vec<bool> = (0..nr).map(|v| !dual[v] && !dense[v]).collect();
            let mut dense_nodes: Vec<u32> =
                (0..nr).filter(|&v| dense[v]).map(|v| v as u32).collect();
            dense_nodes.sort_by_key(|&v| deg[v as usize]);
            let mut primal = self.rcm(&allowed, &deg);
            primal.extend(&dense_nodes);
            candidates.push(self.with_duals(&primal, dual));
        }
        candidates
            .into_iter()
            .min_by_key(|order| self.envelope(order))
            .expect("candidates")
    }
}
