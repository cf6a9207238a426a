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
    /// Distinct off-diagonal pairs `(lo, hi)`, `lo < hi`, sorted.
    pub pairs: Vec<(u32, u32)>,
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
        let mut pairs = Vec::new();
        let mut pair_start = vec![0u32];
        let mut pair_slots = Vec::with_capacity(off.len());
        for (i, &(lo, hi, k)) in off.iter().enumerate() {
            if i == 0 || (off[i - 1].0, off[i - 1].1) != (lo, hi) {
                if i > 0 {
                    pair_start.push(pair_slots.len() as u32);
                }
                pairs.push((lo, hi));
            }
            pair_slots.push(k);
        }
        if !pairs.is_empty() {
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
            pair_start,
            pair_slots,
            adj_start,
            adj,
            out_of_range,
        }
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
}
