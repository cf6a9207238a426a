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

    /// The fixed value or the lower bound: the shortest the phase can last.
    pub fn shortest(&self) -> f64 {
        match *self {
            Duration::Fixed(t) => t,
            Duration::Free { lower, .. } => lower,
        }
    }
}

/// Width (s) of a phase's intervals at its shortest duration that a phase leaving out its
/// interval count starts from, before the start motion's truncation is checked
/// (`mcmotion::nlp::intervals`), and what [`Problem::resolve`](super::Problem::resolve)
/// alone gives it. The examples' phases, tuned by hand, ran 0.05-0.27 s.
pub const AUTO_WIDTH: f64 = 0.25;

/// Fewest intervals of a phase that leaves its count out: a later phase owns only its last
/// `n` control points per dof (the first three follow from the phase before), and with one
/// `kick_hand`'s `kick` phase (0.2 s at its shortest) kept its first solve from converging
/// in 300 iterations (objective 320 against 17 on two).
pub const AUTO_FEWEST: usize = 2;

/// A stance: which contacts are active, for how long, on how many B-spline intervals.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    /// Name.
    pub name: String,
    /// Duration.
    pub duration: Duration,
    /// Number of knot spans (intervals) of the phase's B-splines; `None` leaves it to
    /// mcmotion, which chooses it from the start motion when it transcribes the problem.
    pub intervals: Option<usize>,
    /// Names of the active contacts.
    pub contacts: Vec<String>,
}

impl Phase {
    /// A phase with the given contacts on `intervals` intervals.
    pub fn new(name: &str, duration: Duration, intervals: usize, contacts: &[&str]) -> Self {
        Phase {
            intervals: Some(intervals),
            ..Phase::auto(name, duration, contacts)
        }
    }

    /// A phase whose interval count mcmotion chooses.
    pub fn auto(name: &str, duration: Duration, contacts: &[&str]) -> Self {
        Phase {
            name: name.to_string(),
            duration,
            intervals: None,
            contacts: contacts.iter().map(|c| c.to_string()).collect(),
        }
    }

    /// The interval count (a resolved problem's phases all have one; 0 for one left to
    /// mcmotion before it is chosen).
    pub fn count(&self) -> usize {
        self.intervals.unwrap_or(0)
    }

    /// The count a phase without one starts from: intervals of at most [`AUTO_WIDTH`] at
    /// its shortest duration, at least [`AUTO_FEWEST`].
    pub fn floor_count(&self) -> usize {
        let t = self.duration.shortest();
        if t.is_finite() && t > 0.0 {
            ((t / AUTO_WIDTH).ceil() as usize).clamp(AUTO_FEWEST, 1 << 16)
        } else {
            AUTO_FEWEST
        }
    }
}
