//! Which of Ipopt's tries at a KKT matrix can be answered from the matrix before.
//!
//! Ipopt factorises each new matrix first as it is; where that one is singular it adds `δc`
//! (and `δd`) and tries again, and it corrects a wrong inertia with `δx` (and `δs`)
//! (Wächter and Biegler 2006, Algorithm IC). On a motion the knot rows' slacks are held
//! within `±1e-8`, so their barrier weights reach 1e15, the pivots left after them fall
//! below `1e-13` of their rows, and the first try is singular at every iteration (the Talos
//! walk: 94 of 94); Ipopt's next try is `δc` alone, which bounds those weights by `1 / δc`.
//! So where the matrix before was singular as it was, a new matrix's unperturbed try is
//! answered singular without a factorisation. Where it would not have been, Ipopt only
//! takes a step with `δc` (`1e-8 mu^0.25`) on the rows, which regularises them a little;
//! every fourth new matrix is factorised as it is, so that shows within three iterations.
//! A matrix without inequality rows is never answered. Measured side by side: the Talos walk
//! 266 factorisations in 94 iterations before, 209 (and 63 answers) in 93 after; `sit` 131
//! in 57 before, 96 in 49 after, to the same objectives.
//!
//! Answering a `δc`-only try with a wrong inertia where the matrix before needed `δx` as
//! well was measured and not kept: that try holds often enough that the walk then took 103
//! iterations instead of 93.

use super::condensed::Outcome;

/// New matrices answered in a row at most; the next one's first try is factorised, so a
/// matrix that is no longer singular shows within this many iterations.
const ANSWERED_IN_A_ROW: usize = 3;

/// What the tries at the current matrix and the one before gave.
#[derive(Debug, Default)]
pub(crate) struct Tries {
    /// The current matrix's off-diagonal values.
    pair: Vec<f64>,
    /// The current matrix's first try, once it has one.
    first: Option<Outcome>,
    /// The zero pivots of the matrix before, where it was singular as it was.
    singular_before: Option<usize>,
    /// First tries answered since the last one factorised.
    in_a_row: usize,
}

impl Tries {
    /// Registers a try at the matrix with off-diagonals `pair`; true when that is a new
    /// matrix.
    pub fn start(&mut self, pair: &[f64]) -> bool {
        let new = self.pair != pair;
        if new {
            if !self.pair.is_empty() {
                self.singular_before = match self.first {
                    Some(Outcome::Singular(k)) => Some(k),
                    _ => None,
                };
            }
            self.pair.clear();
            self.pair.extend_from_slice(pair);
            self.first = None;
        }
        new
    }

    /// The answer without a factorisation to the try just started, whose inequality rows
    /// carry `rows_delta` (`δd`) on their diagonal. Only a new matrix's first try with
    /// `δd = 0` is answered: Ipopt starts with `δc` once it has found the Jacobian
    /// degenerate, and a singular answer there would make it add `δx` as well.
    pub fn answer(&mut self, rows_delta: f64) -> Option<Outcome> {
        if self.first.is_some() || rows_delta != 0.0 || self.in_a_row >= ANSWERED_IN_A_ROW {
            return None;
        }
        let answer = Outcome::Singular(self.singular_before?);
        self.first = Some(answer);
        self.in_a_row += 1;
        Some(answer)
    }

    /// Records a factorised try's outcome.
    pub fn record(&mut self, outcome: Outcome) {
        if self.first.is_none() {
            self.first = Some(outcome);
            self.in_a_row = 0;
        }
    }
}
