//! The pattern of a symmetric matrix given as Ipopt's 1-based triplets: each node's diagonal
//! entries and the distinct off-diagonal pairs, with the value slots that add up to each.

/// Off-diagonal pairs and diagonal entries of a symmetric matrix in triplet form.
#[derive(Debug)]
pub(crate) struct Pattern {
    /// Order of the matrix.
    pub n: usize,
    /// `diag_slots[diag_start[v]..diag_start[v + 1]]`: value slots of node `v`'s diagonal.
    diag_start: Vec<u32>,
    diag_slots: Vec<u32>,
    /// Distinct off-diagonal pairs `(lo, hi)`, `lo < hi`, numbered in the order of their
    /// first value slot, so that [`Pattern::gather`] reads Ipopt's values and writes the
    /// pairs front to back (in `(lo, hi)` order it read them scattered: 4.3 ms of a 6-8 ms
    /// condensation on the Talos walk).
    pub pairs: Vec<(u32, u32)>,
    /// The pairs' numbers in `(lo, hi)` order ([`Pattern::sorted_pairs`]).
    sorted: Vec<u32>,
    /// `pair_slots[pair_start[p]..pair_start[p + 1]]`: value slots of pair `p` (duplicates add).
    pair_start: Vec<u32>,
    pair_slots: Vec<u32>,
    /// `adj[adj_start[v]..adj_start[v + 1]]`: `(neighbour, pair)` of node `v`.
    adj_start: Vec<u32>,
    adj: Vec<(u32, u32)>,
    /// Triplets whose index was out of range (ignored, as MA27 does).
    pub out_of_range: usize,
}

impl Pattern {
    /// Reads `rows`/`cols` (1-based, either triangle, duplicates allowed).
    pub fn new(n: usize, rows: &[i32], cols: &[i32]) -> Pattern {
        let mut diag: Vec<(u32, u32)> = Vec::new();
        let mut off: Vec<(u32, u32, u32)> = Vec::with_capacity(rows.len());
        let mut out_of_range = 0;
        for (k, (&r, &c)) in rows.iter().zip(cols).enumerate() {
            let ok = |i: i32| i >= 1 && (i as usize) <= n;
            if !ok(r) || !ok(c) {
                out_of_range += 1;
                continue;
            }
            let (i, j) = ((r - 1) as u32, (c - 1) as u32);
            if i == j {
                diag.push((i, k as u32));
            } else {
                off.push((i.min(j), i.max(j), k as u32));
            }
        }
        diag.sort_unstable();
        let (diag_start, diag_slots) = csr(n, diag.iter().map(|&(v, k)| (v, k)));
        off.sort_unstable();
        // Distinct pairs in (lo, hi) order, each with its slots.
        let mut sorted_pairs: Vec<((u32, u32), std::ops::Range<usize>)> = Vec::new();
        for (i, &(lo, hi, _)) in off.iter().enumerate() {
            match sorted_pairs.last_mut() {
                Some((p, r)) if *p == (lo, hi) => r.end = i + 1,
                _ => sorted_pairs.push(((lo, hi), i..i + 1)),
            }
        }
        // Numbered by first slot (a pair's slots are ascending: `off` is sorted by them last).
        let mut by_slot: Vec<u32> = (0..sorted_pairs.len() as u32).collect();
        by_slot.sort_unstable_by_key(|&q| off[sorted_pairs[q as usize].1.start].2);
        let mut sorted = vec![0u32; sorted_pairs.len()];
        let mut pairs = Vec::with_capacity(sorted_pairs.len());
        let mut pair_start = vec![0u32];
        let mut pair_slots = Vec::with_capacity(off.len());
        for (p, &q) in by_slot.iter().enumerate() {
            let (pair, range) = &sorted_pairs[q as usize];
            sorted[q as usize] = p as u32;
            pairs.push(*pair);
            pair_slots.extend(off[range.clone()].iter().map(|&(_, _, k)| k));
            pair_start.push(pair_slots.len() as u32);
        }
        let mut ends: Vec<(u32, (u32, u32))> = Vec::with_capacity(2 * pairs.len());
        for (p, &(lo, hi)) in pairs.iter().enumerate() {
            ends.push((lo, (hi, p as u32)));
            ends.push((hi, (lo, p as u32)));
        }
        ends.sort_unstable();
        let (adj_start, adj) = csr(n, ends.into_iter());
        Pattern {
            n,
            diag_start,
            diag_slots,
            pairs,
            sorted,
            pair_start,
            pair_slots,
            adj_start,
            adj,
            out_of_range,
        }
    }

    /// `(pair, (lo, hi))` of every pair in `(lo, hi)` order.
    pub fn sorted_pairs(&self) -> impl Iterator<Item = (u32, (u32, u32))> + '_ {
        self.sorted.iter().map(|&p| (p, self.pairs[p as usize]))
    }

    /// `(neighbour, pair)` of node `v`, neighbours ascending.
    pub fn neighbours(&self, v: usize) -> &[(u32, u32)] {
        &self.adj[self.adj_start[v] as usize..self.adj_start[v + 1] as usize]
    }

    /// Sums the value slots into one value per diagonal (`diag`) and per pair (`pair`).
    pub fn gather(&self, values: &[f64], diag: &mut [f64], pair: &mut [f64]) {
        for (v, d) in diag.iter_mut().enumerate() {
            let s = &self.diag_slots[self.diag_start[v] as usize..self.diag_start[v + 1] as usize];
            *d = s.iter().map(|&k| values[k as usize]).sum();
        }
        for (p, a) in pair.iter_mut().enumerate() {
            let s = &self.pair_slots[self.pair_start[p] as usize..self.pair_start[p + 1] as usize];
            *a = if s.len() == 1 {
                values[s[0] as usize]
            } else {
                s.iter().map(|&k| values[k as usize]).sum()
            };
        }
    }
}

/// Compressed rows of `(row, item)` entries sorted by row.
fn csr<T>(n: usize, entries: impl Iterator<Item = (u32, T)>) -> (Vec<u32>, Vec<T>) {
    let mut start = vec![0u32; n + 1];
    let mut items = Vec::new();
    for (row, item) in entries {
        start[row as usize + 1] += 1;
        items.push(item);
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    (start, items)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_add_and_both_triangles_meet() {
        // 3x3: (1,1) twice, (2,1) and (1,2) the same pair, (3,3), one out of range.
        let rows = [1, 1, 2, 1, 3, 4];
        let cols = [1, 1, 1, 2, 3, 1];
        let p = Pattern::new(3, &rows, &cols);
        assert_eq!(p.out_of_range, 1);
        assert_eq!(p.pairs, vec![(0, 1)]);
        let values = [1.0, 2.0, 3.0, 4.0, 5.0, 100.0];
        let (mut d, mut a) = (vec![0.0; 3], vec![0.0; 1]);
        p.gather(&values, &mut d, &mut a);
        assert_eq!(d, vec![3.0, 0.0, 5.0]);
        assert_eq!(a, vec![7.0]);
        assert_eq!(p.neighbours(0), &[(1, 0)]);
        assert_eq!(p.neighbours(1), &[(0, 0)]);
        assert!(p.neighbours(2).is_empty());
    }

    #[test]
    fn pairs_are_numbered_by_first_slot_and_listed_in_lo_hi_order() {
        // Triplets (1-based): (3,1), (2,1), (3,2), (1,3) again the pair (0,2), (2,2).
        let rows = [3, 2, 3, 1, 2];
        let cols = [1, 1, 2, 3, 2];
        let p = Pattern::new(3, &rows, &cols);
        assert_eq!(p.pairs, vec![(0, 2), (0, 1), (1, 2)]);
        let sorted: Vec<(u32, (u32, u32))> = p.sorted_pairs().collect();
        assert_eq!(sorted, vec![(1, (0, 1)), (0, (0, 2)), (2, (1, 2))]);
        let values = [1.0, 2.0, 4.0, 8.0, 16.0];
        let (mut d, mut a) = (vec![0.0; 3], vec![0.0; 3]);
        p.gather(&values, &mut d, &mut a);
        assert_eq!(a, vec![9.0, 2.0, 4.0]);
        assert_eq!(d, vec![0.0, 16.0, 0.0]);
        assert_eq!(p.neighbours(0), &[(1, 1), (2, 0)]);
    }
}
