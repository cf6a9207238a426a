//! Which of an interval's dependency columns each of its rows can depend on.
//!
//! Every row is declared over all of its interval's variables unless its family's
//! structure says less. Contact geometry rows do: the pose of a contact frame is forward
//! kinematics, so it depends on the base and the joints between the base and the contact's
//! body only, on the phase's duration (its Taylor coefficients are in time), and on its own
//! floating variable; never on the other limbs, the force weights or the separating planes.
//! Torque rows of a joint that carries no contact of the phase (none on its body or below)
//! do too: the joint's torque is then the inverse dynamics of its subtree alone, which
//! depends on the motion of the joints above it (the base included) and in its subtree,
//! and on the duration. At the Talos walk's start 166 100 of the contact rows' 321 891
//! declared entries and 32 629 of the torque rows' 270 576 were zero (docs/benchmarks.md,
//! stop 52). The entries left out are checked to be exactly zero at every evaluation
//! ([`pack`]): a derivative outside the pattern is an error, never a silently wrong
//! Jacobian.

use super::plan::position;
use crate::constraints::{Family, RowInfo};
use crate::interval::quantities::EvalFailure;
use crate::problem::Resolved;
use std::collections::BTreeMap;

/// The column patterns of an interval's rows.
#[derive(Clone, Debug, Default)]
pub struct RowPatterns {
    /// Sorted positions in the interval's `deps` of each pattern; pattern 0 is every column.
    pub patterns: Vec<Vec<usize>>,
    /// The columns each pattern leaves out (empty for pattern 0).
    pub outside: Vec<Vec<usize>>,
    /// Index in `patterns` of each row's.
    pub of_row: Vec<usize>,
}

impl RowPatterns {
    /// The number of columns of row `i`.
    pub fn len(&self, i: usize) -> usize {
        self.patterns[self.of_row[i]].len()
    }

    /// Whether every row is declared over every column.
    pub fn all_dense(&self) -> bool {
        self.patterns.len() == 1
    }
}

/// The dofs whose values move body `b`: the base's, then the joints from the base to `b`.
fn moving_dofs(r: &Resolved, mut b: usize) -> Vec<usize> {
    let base = r.model.base.ndof();
    let mut dofs: Vec<usize> = (0..base).collect();
    while b > 0 {
        dofs.push(base + b - 1);
        b = r.model.parent(b);
    }
    dofs
}

/// Whether body `b` is body `s` or lies below it.
fn below(r: &Resolved, s: usize, mut b: usize) -> bool {
    loop {
        if b == s {
            return true;
        }
        if b == 0 {
            return false;
        }
        b = r.model.parent(b);
    }
}

/// What a row's columns depend on, where its family's structure says less than all.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Reach {
    /// The pose of the contact in this slot, minus this floating variable.
    Contact(usize, Option<usize>),
    /// The torque of the joint moving this body, which carries no contact.
    FreeJoint(usize),
}

/// The row's [`Reach`] in phase `j`, if its structure is narrower than every column.
fn reach(r: &Resolved, j: usize, row: &RowInfo) -> Option<Reach> {
    row.interval?;
    let base = r.model.base.ndof();
    match row.family {
        Family::ContactGeometry | Family::FloatingContact => {
            Some(Reach::Contact(row.item / 6, row.subtract))
        }
        Family::Torque if row.item >= base => {
            let body = row.item - base + 1;
            let carries = r.phase_contacts[j]
                .iter()
                .any(|&c| below(r, body, r.contacts[c].body));
            (!carries).then_some(Reach::FreeJoint(body))
        }
        _ => None,
    }
}

/// The dofs a [`Reach`] depends on.
fn reach_dofs(r: &Resolved, j: usize, at: Reach) -> Vec<usize> {
    match at {
        Reach::Contact(slot, _) => moving_dofs(r, r.contacts[r.phase_contacts[j][slot]].body),
        Reach::FreeJoint(body) => {
            let base = r.model.base.ndof();
            let mut dofs = moving_dofs(r, body);
            dofs.extend(
                (body + 1..r.model.nbodies())
                    .filter(|&b| below(r, body, b))
                    .map(|b| base + b - 1),
            );
            dofs
        }
    }
}

/// The patterns of interval `(j, _)`'s rows `info` over `deps`, with `ctrl_pos[dof][slot]`
/// the positions of each control point's dependencies and `t_pos` the duration's.
pub fn row_patterns(
    r: &Resolved,
    j: usize,
    deps: &[usize],
    ctrl_pos: &[[Vec<usize>; 4]],
    t_pos: Option<usize>,
    info: &[RowInfo],
) -> RowPatterns {
    let nd = deps.len();
    let mut p = RowPatterns {
        patterns: vec![(0..nd).collect()],
        outside: vec![Vec::new()],
        of_row: Vec::with_capacity(info.len()),
    };
    let mut known: BTreeMap<Reach, usize> = BTreeMap::new();
    for row in info {
        let Some(key) = reach(r, j, row) else {
            p.of_row.push(0);
            continue;
        };
        let at = *known.entry(key).or_insert_with(|| {
            let subtract = match key {
                Reach::Contact(_, v) => v,
                Reach::FreeJoint(_) => None,
            };
            let mut cols: Vec<usize> = reach_dofs(r, j, key)
                .into_iter()
                .flat_map(|d| ctrl_pos[d].iter().flatten().copied())
                .chain(t_pos)
                .chain(subtract.map(|v| position(deps, v)))
                .collect();
            cols.sort_unstable();
            cols.dedup();
            let mut inside = vec![false; nd];
            for &c in &cols {
                inside[c] = true;
            }
            p.outside
                .push((0..nd).filter(|&c| !inside[c]).collect::<Vec<_>>());
            p.patterns.push(cols);
            p.patterns.len() - 1
        });
        p.of_row.push(at);
    }
    p
}

/// Packs an interval's dense Jacobian block (`rows x nd`, row-major) into its rows'
/// patterns, in place, checking that every entry left out is exactly zero.
pub fn pack(
    p: &RowPatterns,
    mut block: Vec<f64>,
    nd: usize,
    (j, k): (usize, usize),
    info: &[RowInfo],
) -> Result<Vec<f64>, EvalFailure> {
    if p.all_dense() {
        return Ok(block);
    }
    // Row `i` is read from `i * nd` on and written from `w <= i * nd` on, its kept columns in
    // increasing order, so no write reaches an entry not yet read.
    let mut w = 0;
    for (i, &at) in p.of_row.iter().enumerate() {
        let start = i * nd;
        if at == 0 {
            block.copy_within(start..start + nd, w);
            w += nd;
            continue;
        }
        if let Some(&c) = p.outside[at].iter().find(|&&c| block[start + c] != 0.0) {
            return Err(EvalFailure(format!(
                "row {i} of interval {k} of phase {j} ({}, item {}) has the derivative {} in \
                 its interval's column {c}, which its declared sparsity leaves out",
                info[i].family.name(),
                info[i].item,
                block[start + c]
            )));
        }
        for &c in &p.patterns[at] {
            block[w] = block[start + c];
            w += 1;
        }
    }
    block.truncate(w);
    Ok(block)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(family: Family) -> RowInfo {
        RowInfo {
            family,
            phase: 0,
            interval: Some(0),
            item: 0,
            index: 0,
            lower: -1.0,
            upper: 1.0,
            subtract: None,
        }
    }

    /// Two rows over three columns: the first dense, the second over columns 0 and 2.
    fn patterns() -> RowPatterns {
        RowPatterns {
            patterns: vec![vec![0, 1, 2], vec![0, 2]],
            outside: vec![vec![], vec![1]],
            of_row: vec![0, 1],
        }
    }

    #[test]
    fn a_block_is_packed_into_its_rows_columns() {
        let rows = [info(Family::Torque), info(Family::ContactGeometry)];
        let dense = vec![1.0, 2.0, 3.0, 4.0, 0.0, 6.0];
        let packed = pack(&patterns(), dense, 3, (0, 0), &rows).unwrap();
        assert_eq!(packed, vec![1.0, 2.0, 3.0, 4.0, 6.0]);
    }

    #[test]
    fn a_derivative_outside_the_declared_columns_is_an_error() {
        let rows = [info(Family::Torque), info(Family::ContactGeometry)];
        let dense = vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let e = pack(&patterns(), dense, 3, (0, 2), &rows).unwrap_err();
        assert!(e.0.contains("row 1 of interval 2 of phase 0"), "{}", e.0);
        assert!(e.0.contains("column 1"), "{}", e.0);
    }
}
