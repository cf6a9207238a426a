//! Counters of the condensed KKT solver over one solve.

use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::time::Duration;

static FACTORISATIONS: AtomicU64 = AtomicU64::new(0);
static ANALYSES: AtomicU64 = AtomicU64::new(0);
static SINGULAR: AtomicU64 = AtomicU64::new(0);
static ANSWERED: AtomicU64 = AtomicU64::new(0);
static SOLVES: AtomicU64 = AtomicU64::new(0);
static FACTOR_NS: AtomicU64 = AtomicU64::new(0);
static SOLVE_NS: AtomicU64 = AtomicU64::new(0);
static ORDER: AtomicU64 = AtomicU64::new(0);
static ENVELOPE: AtomicU64 = AtomicU64::new(0);
static CONDENSE_NS: AtomicU64 = AtomicU64::new(0);
static LDLT_NS: AtomicU64 = AtomicU64::new(0);

/// What the condensed KKT solver did during one solve.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KktStats {
    /// Factorisations (Ipopt refactorises for every inertia correction).
    pub factorisations: u64,
    /// Of them, those that (re)computed the elimination plan.
    pub analyses: u64,
    /// Factorisations that found the matrix singular.
    pub singular: u64,
    /// Tries answered without a factorisation, as the last matrix's went (not counted in
    /// `factorisations`).
    pub answered: u64,
    /// Solves (right-hand sides, iterative refinement included).
    pub solves: u64,
    /// Time in factorisations (s).
    pub factor_time: f64,
    /// Time in solves (s).
    pub solve_time: f64,
    /// Of `factor_time`: condensing (gathering values, pivots, the dense products).
    pub condense_time: f64,
    /// Of `factor_time`: the envelope `L D Lᵀ` of the condensed matrix.
    pub ldlt_time: f64,
    /// Order of the largest condensed matrix (variables and equality rows).
    pub condensed_order: u64,
    /// Entries of its envelope.
    pub envelope: u64,
}

impl KktStats {
    /// Sums two solves' counters (the largest sizes of both); `None` where neither has any.
    pub fn merge(a: Option<KktStats>, b: Option<KktStats>) -> Option<KktStats> {
        match (a, b) {
            (Some(a), Some(b)) => Some(KktStats {
                factorisations: a.factorisations + b.factorisations,
                analyses: a.analyses + b.analyses,
                singular: a.singular + b.singular,
                answered: a.answered + b.answered,
                solves: a.solves + b.solves,
                factor_time: a.factor_time + b.factor_time,
                solve_time: a.solve_time + b.solve_time,
                condense_time: a.condense_time + b.condense_time,
                ldlt_time: a.ldlt_time + b.ldlt_time,
                condensed_order: a.condensed_order.max(b.condensed_order),
                envelope: a.envelope.max(b.envelope),
            }),
            (a, b) => a.or(b),
        }
    }
}

pub(crate) fn factorised(
    t: Duration,
    analysed: bool,
    (order, envelope): (usize, usize),
    (condense, ldlt): (f64, f64),
) {
    CONDENSE_NS.fetch_add((condense * 1e9) as u64, Relaxed);
    LDLT_NS.fetch_add((ldlt * 1e9) as u64, Relaxed);
    FACTORISATIONS.fetch_add(1, Relaxed);
    ANALYSES.fetch_add(u64::from(analysed), Relaxed);
    FACTOR_NS.fetch_add(t.as_nanos() as u64, Relaxed);
    ORDER.fetch_max(order as u64, Relaxed);
    ENVELOPE.fetch_max(envelope as u64, Relaxed);
}

/// A try answered without a factorisation; its time (the values' gathering) counts as
/// factorisation time.
pub(crate) fn answered(t: Duration) {
    ANSWERED.fetch_add(1, Relaxed);
    FACTOR_NS.fetch_add(t.as_nanos() as u64, Relaxed);
    CONDENSE_NS.fetch_add(t.as_nanos() as u64, Relaxed);
}

pub(crate) fn singular() {
    SINGULAR.fetch_add(1, Relaxed);
}

pub(crate) fn solved(t: Duration) {
    SOLVES.fetch_add(1, Relaxed);
    SOLVE_NS.fetch_add(t.as_nanos() as u64, Relaxed);
}

/// Reads and resets the counters (called by the solve that holds Ipopt's lock).
pub(crate) fn take() -> KktStats {
    let s = |a: &AtomicU64| a.swap(0, Relaxed);
    KktStats {
        factorisations: s(&FACTORISATIONS),
        analyses: s(&ANALYSES),
        singular: s(&SINGULAR),
        answered: s(&ANSWERED),
        solves: s(&SOLVES),
        factor_time: s(&FACTOR_NS) as f64 * 1e-9,
        solve_time: s(&SOLVE_NS) as f64 * 1e-9,
        condense_time: s(&CONDENSE_NS) as f64 * 1e-9,
        ldlt_time: s(&LDLT_NS) as f64 * 1e-9,
        condensed_order: s(&ORDER),
        envelope: s(&ENVELOPE),
    }
}
