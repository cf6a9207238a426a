//! What a working-set solve did (`crate::solve::working_set`), and its check of the rows
//! Ipopt did not see: part of the solution's report, beside the sampled verifier's.

use serde::Serialize;

/// One Ipopt solve of the exchange.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Round {
    /// Rows sent to Ipopt.
    pub rows: usize,
    /// Jacobian non-zeros sent to Ipopt.
    pub jacobian_nonzeros: usize,
    /// Ipopt iterations.
    pub iterations: usize,
    /// Ipopt's status.
    pub status: String,
    /// Wall time of the solve (s).
    pub seconds: f64,
    /// Left-out rows violated at the returned point.
    pub violated: usize,
    /// Rows that joined the working set after it.
    pub added: usize,
    /// Whether the round stopped before Ipopt's own end, for violated left-out rows.
    pub stopped_early: bool,
    /// The rows that joined after it, family by family (in `Family` order).
    pub joined: Vec<Joined>,
}

/// Rows of one family that joined the working set after a round.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Joined {
    /// The family's name, as in the verifier report.
    pub family: &'static str,
    /// Rows that joined.
    pub rows: usize,
    /// Of those, violated at the round's returned point.
    pub violated: usize,
}

/// The tightest row outside the final working set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TightestRow {
    /// The row (as in the worst-row report).
    pub what: String,
    /// Room left to its bound relative to its scale (< 0: violated).
    pub relative_slack: f64,
    /// Room left in the row's units.
    pub slack: f64,
}

/// What the working-set solve did and the check of the rows Ipopt did not see.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorkingSetReport {
    /// Rows of the full problem.
    pub full_rows: usize,
    /// Jacobian non-zeros of the full problem.
    pub full_jacobian_nonzeros: usize,
    /// Rows in the final working set.
    pub working_rows: usize,
    /// Rows outside it, each evaluated at the returned point.
    pub checked_outside: usize,
    /// Of those, violated at the returned point (0: every row of the full problem holds
    /// outside the working set).
    pub violated_outside: usize,
    /// The tightest row outside the working set (none when every row was sent).
    pub tightest_outside: Option<TightestRow>,
    /// The Ipopt solves, in order.
    pub rounds: Vec<Round>,
    /// Whether, and how, the last round sent every row.
    pub fallback: Fallback,
}

/// How a working-set solve ended up sending every row, if it did.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Fallback {
    /// The exchange settled: the last round's set is a working set.
    None,
    /// Left-out rows were still violated after `Options::working_set_rounds` rounds: the
    /// last round sent every row, warm from the round before.
    Warm,
    /// The exchange stalled (`solve::working_set::STALLED_ROUNDS` rounds) or Ipopt failed in it (not by the iteration
    /// budget): the last round is the plain solve from the start, the one the working set
    /// off runs.
    Cold,
}

impl Fallback {
    /// What the last round was, for reports (`None` when the exchange settled).
    pub fn describe(self) -> Option<&'static str> {
        match self {
            Fallback::None => None,
            Fallback::Warm => Some("the last with every row"),
            Fallback::Cold => {
                Some("the exchange gave up; the last is the plain solve, from the start")
            }
        }
    }
}
