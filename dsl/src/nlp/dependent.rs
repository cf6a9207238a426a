//! Knot contact rows that the other rows already impose, found at transcription and left out.
//!
//! Knot rows ([`ContactRows::Knots`](crate::problem::ContactRows)) are independent within a
//! stance (a cubic's complete-interpolation conditions), not across stances: on a robot whose
//! legs have no yaw joint, both soles' yaw at a knot is the base's yaw, so two stances' yaw
//! rows are nearly one row, and Ipopt's multipliers on them run away (measured on the test
//! biped: normalised singular values 1.5e-6 to 1.5e-5, multipliers 2.6e8, regularisation at
//! every step). So the equality rows' Jacobian at the start point, fixed variables removed, is
//! orthogonalised row by row (modified Gram-Schmidt, twice over, each row normalised): every
//! other equality row first, then the knot rows in row order; a knot row whose residual is
//! below [`DEPENDENT`] is left out. Its component stays within the band over every interval
//! of the stance (the band's rows stay), so the guarantee is unchanged: what goes is an exact
//! pin at one knot that the kept rows give up to second order.

use super::{evaluate, Plan};
use crate::constraints::{knot_key, RowInfo};
use crate::interval::quantities::EvalFailure;
use crate::layout::Layout;
use crate::problem::{KnotKey, Resolved};
use crate::start::Start;
use std::collections::BTreeSet;

/// A knot row whose normalised residual against the rows before it is below this is left out.
/// Measured at the start points: the test biped's second yaw rows 1e-17 (its standing start
/// is symmetric; 1.5e-6 to 1.5e-5 at later iterates); the smallest residual of any knot row
/// on the HRP-2 examples 1.2e-2 (`sit`), 3.7e-2 (`table_lean`), above 5e-2 on the others.
pub const DEPENDENT: f64 = 1e-3;

/// What [`dependent_knot_rows`] found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DependentKnots {
    /// The knot rows to leave out.
    pub left_out: BTreeSet<KnotKey>,
    /// Every knot row's normalised residual against the rows before it, in the order tested.
    pub residuals: Vec<(KnotKey, f64)>,
}

/// The knot rows of `plan` that the equality rows before them impose at the start point.
pub fn dependent_knot_rows(
    r: &Resolved,
    layout: &Layout,
    plan: &Plan,
    start: &Start,
) -> Result<DependentKnots, EvalFailure> {
    let e = evaluate(r, layout, plan, &start.x, true)?;
    let jac = e.jac.expect("with derivatives");
    let rows = plan.rows();
    let offsets = plan.row_offsets();
    let cols: Vec<usize> = plan.jacobian_structure().iter().map(|&(_, c)| c).collect();
    let free: Vec<bool> = (0..layout.n)
        .map(|c| start.lower[c] != start.upper[c])
        .collect();
    let equality = |i: &RowInfo| i.lower == i.upper;
    // Other equality rows first (never left out), then the knot rows.
    let mut order: Vec<(usize, Option<KnotKey>)> = rows
        .iter()
        .enumerate()
        .filter(|(_, i)| equality(i) && knot_key(r, i).is_none())
        .map(|(row, _)| (row, None))
        .collect();
    order.extend(
        rows.iter()
            .enumerate()
            .filter_map(|(row, i)| knot_key(r, i).map(|key| (row, Some(key)))),
    );
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut dropped = BTreeSet::new();
    let mut residuals = Vec::new();
    for (row, key) in order {
        let mut v = vec![0.0; layout.n];
        for at in offsets[row]..offsets[row + 1] {
            if free[cols[at]] {
                v[cols[at]] += jac[at];
            }
        }
        let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        let residual = if norm > 0.0 {
            v.iter_mut().for_each(|a| *a /= norm);
            for _ in 0..2 {
                for b in &basis {
                    let d = dot(&v, b);
                    v.iter_mut().zip(b).for_each(|(a, b)| *a -= d * b);
                }
            }
            v.iter().map(|a| a * a).sum::<f64>().sqrt()
        } else {
            0.0
        };
        if let Some(key) = key {
            residuals.push((key, residual));
            if residual < DEPENDENT {
                dropped.insert(key);
                continue;
            }
        }
        // A row the basis already spans to rounding adds no direction, only noise.
        if residual > 1e-8 {
            v.iter_mut().for_each(|a| *a /= residual);
            basis.push(v);
        }
    }
    Ok(DependentKnots {
        left_out: dropped,
        residuals,
    })
}

/// `a . b` in eight partial sums, which the compiler turns into vector instructions: a single
/// running sum waits on each addition, and these dot products were two thirds of the time
/// here (1.7 s of `kick_hand`'s setup). The order differs from a plain sum only by rounding,
/// far below what [`DEPENDENT`] tells apart.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = (ca.remainder().iter())
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..8 {
            acc[l] += x[l] * y[l];
        }
    }
    acc.iter().sum::<f64>() + tail
}
