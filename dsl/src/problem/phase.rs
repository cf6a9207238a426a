//! Phases: contact stances with their durations and interval counts.

/// Duration of a phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Duration {
    /// Fixed duration (s).
    Fixed(f64),
    /// A decision variable within bounds (s).
    Free {
        /// Lower bound, > 0.
        lower: f64,
        /// Upper bound.
        upper: f64,
        /// Initial guess.
        init: f64,
    },
}

impl Duration {
    /// A free duration in `[lower, upper]` starting at the midpoint.
    pub fn free(lower: f64, upper: f64) -> Self {
        Duration::Free {
            lower,
            upper,
            init: 0.5 * (lower + upper),
        }
    }
    /// The fixed value or the initial guess.
    pub fn initial(&self) -> f64 {
        match *self {
            Duration::Fixed(t) => t,
            Duration::Free { init, .. } => init,
        }
    }
}

/// A stance: which contacts are active, for how long, on how many B-spline intervals.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    /// Name.
    pub name: String,
    /// Duration.
    pub duration: Duration,
    /// Number of knot spans (intervals) of the phase's B-splines.
    pub intervals: usize,
    /// Names of the active contacts.
    pub contacts: Vec<String>,
}

impl Phase {
    /// A phase with the given contacts.
    pub fn new(name: &str, duration: Duration, intervals: usize, contacts: &[&str]) -> Self {
        Phase {
            name: name.to_string(),
            duration,
            intervals,
            contacts: contacts.iter().map(|c| c.to_string()).collect(),
        }
    }
}
