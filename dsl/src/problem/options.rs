//! Problem options: Taylor order, enclosure mode, cost weights, built-in families.

use crate::enclosure::Enclosure;

/// Weights of the cost (paper Eq. 15):
/// `a * sum T_j + integral( b * |Gamma|^2 + c * |jerk|^2 ) dt`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostWeights {
    /// Weight on the total duration.
    pub a: f64,
    /// Weight on squared joint torques.
    pub b: f64,
    /// Weight on squared jerks of every coordinate.
    pub c: f64,
}

impl Default for CostWeights {
    fn default() -> Self {
        CostWeights {
            a: 5.0,
            b: 1e-2,
            c: 1e-6,
        }
    }
}

/// How the force-distribution coefficients beta (one per contact per phase) are treated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Beta {
    /// All fixed at 1 (forces are the plain weighted least-norm ones).
    Fixed,
    /// Optimised within `[lower, upper]`; the first contact of each phase stays at 1
    /// because the forces do not change when every beta is scaled alike (with continuous
    /// forces, a contact carried over from the previous phase keeps its beta instead).
    Optimised {
        /// Lower bound (> 0).
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
}

/// The second derivatives Ipopt works with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Hessian {
    /// The exact Hessian of the Lagrangian, recorded per interval (`nlp::hessian`) and
    /// swept in double precision.
    Exact,
    /// The same second derivatives, swept in single precision
    /// ([`mcmotion_core::tape::Recording::hessian_single`]; the default): the sweeps are
    /// memory-bound, and in half the bytes the Hessian took 1.2-1.5x less time per
    /// iteration on the examples, each entry within about `1e-5` of the largest.
    #[default]
    Single,
    /// Ipopt's limited-memory quasi-Newton approximation (L-BFGS).
    LimitedMemory,
}

/// The friction model of the contact points (`F` in the contact frame, `z` the normal).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Friction {
    /// The paper's quadratic cone (Eq. 13), `F_x^2 + F_y^2 <= mu^2 F_z^2` with `F_z >= 0`:
    /// one row per point, but a curved one whose Hessian `diag(2, 2, -2 mu^2)` in the forces
    /// makes the Hessian of the Lagrangian strongly indefinite where forces change fast.
    Cone,
    /// The inscribed four-sided pyramid `|F_x| + |F_y| <= mu F_z` (four rows per point): the
    /// cone itself along the contact frame's axes, `mu / sqrt(2)` on its diagonals, so a
    /// motion that meets it meets the cone. Its rows are linear in the forces.
    #[default]
    Pyramid,
}

/// How the contact equalities (paper Eq. 3-5) become rows (default [`ContactRows::KNOTS`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ContactRows {
    /// The paper's form: Taylor coefficients `0..=ne` of every interval within
    /// `+-contact_tolerance` (those of neighbouring intervals are nearly dependent, and the
    /// pose between them is not bounded: the verifier reports the drift).
    Coefficients,
    /// Per stance and pose component, the pose at every knot of the stance and its velocity
    /// at the stance's first and last instant within `+-KNOT_SLACK` (1e-8; left out where a
    /// `rest` constraint already pins every velocity, or where the other rows impose them),
    /// as many as a cubic spline has coefficients, so independent within a stance; and on
    /// every interval the enclosure of each contact point's motion since the interval's
    /// start knot (`constraints::contact_drift`), so the points stay within
    /// [`Options::drift`] of their place over the whole stance.
    #[default]
    Knots,
}

impl ContactRows {
    /// Knot rows (the default).
    pub const KNOTS: ContactRows = ContactRows::Knots;

    /// Whether these are knot rows.
    pub fn knots(self) -> bool {
        self == ContactRows::Knots
    }
}

/// Default of [`Options::drift`]: 0.3 mm. Measured (docs/benchmarks.md, "Contact drift"):
/// `table_lean` in 52 iterations as with the old 1 mm bands, 84 with 0.1 mm; `kick` in 91
/// (73 with the old bands, 122 with 0.1 mm held by rows on the points); the points then
/// drift by at most 0.074 mm.
pub const DEFAULT_DRIFT: f64 = 3e-4;

/// What Ipopt sees of the enclosure rows (`solve::working_set`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WorkingSet {
    /// Every row, in one solve.
    #[default]
    Off,
    /// An exchange method: Ipopt sees the equality, contact, discrete and control-point rows
    /// and the enclosure rows within a margin of their bound; after each solve every
    /// left-out row is evaluated at the returned point, those violated or within the margin
    /// join, and Ipopt re-solves warm (primal and dual); an exchange that stalls, or in
    /// which Ipopt fails, gives way to the plain solve from the start. The returned point
    /// satisfies every row of the full problem, or the report says which do not.
    On,
}

/// Default of [`Options::working_set_rounds`].
pub const WORKING_SET_ROUNDS: usize = 10;

/// Default of [`Options::working_set_patience`].
pub const WORKING_SET_PATIENCE: usize = 100;

/// Options of a motion problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Order of the per-interval Taylor series (default 4; 3 to 8).
    pub order: usize,
    /// How the contact equalities become rows (default knots).
    pub contact_rows: ContactRows,
    /// Largest distance (m) of a stance contact's points from their place at any instant of
    /// the stance (default [`DEFAULT_DRIFT`], 0.3 mm): a verified family, enclosed in the
    /// solve with knot rows (coefficient rows pin the pose at finitely many points only).
    pub drift: f64,
    /// With [`ContactRows::Coefficients`]: contact equalities hold on Taylor coefficients
    /// `0..=ne` (default 2).
    pub ne: usize,
    /// With [`ContactRows::Coefficients`]: band (m or rad) within which each contact
    /// coefficient row `a_i w^i` must lie (default 1e-4; 0 gives the paper's exact
    /// equalities, see `constraints::contact_rows`).
    pub contact_tolerance: f64,
    /// How "for all t" becomes finite constraints (default Bernstein).
    pub enclosure: Enclosure,
    /// Cost weights.
    pub cost: CostWeights,
    /// Impose the URDF position limits (on control points).
    pub position_limits: bool,
    /// Impose the URDF velocity limits (on velocity control points).
    pub velocity_limits: bool,
    /// Impose the URDF effort limits on the joint torques.
    pub torque_limits: bool,
    /// Beta handling.
    pub beta: Beta,
    /// Samples per interval of the dense verifier.
    pub verifier_samples: usize,
    /// Exact (swept in single or double precision) or limited-memory Hessian (default
    /// exact in single precision).
    pub hessian: Hessian,
    /// Friction model (default the pyramid).
    pub friction: Friction,
    /// Every row to Ipopt, or a working set of them (default off).
    pub working_set: WorkingSet,
    /// With the working set on: exchange rounds before a last round that sends every row
    /// (default [`WORKING_SET_ROUNDS`]; at least 1).
    pub working_set_rounds: usize,
    /// With the working set on: iterations a round may run without its own rows settling
    /// while left-out rows are violated at its iterates before it is cut; after the second
    /// such round the exchange is given up and the plain solve (every row, from the start,
    /// a budget of its own) gives the result (default [`WORKING_SET_PATIENCE`]; at least 1;
    /// `crate::solve::working_set`).
    pub working_set_patience: usize,
    /// Refinement rounds after a solve that passes Ipopt's test but not the verifier: the
    /// phases with violations get twice their intervals and are solved again from the same
    /// motion ([`crate::solve::refine`]; default [`REFINE_ROUNDS`], 0 turns it off; not in Grid
    /// mode).
    pub refine: usize,
    /// Wall-time bound of each refinement round (s): a round still running then stops at
    /// its next iteration and the best motion seen is returned (default `None`:
    /// [`REFINE_TIME_FACTOR`] times the first solve, at least [`REFINE_TIME_FLOOR`]).
    pub refine_time: Option<f64>,
    /// Move a start given as a decision vector ([`InitialGuess::Warm`](crate::problem::InitialGuess::Warm): a user's point, a
    /// jittered start) onto the equality rows (stance contacts at the knots, discrete
    /// constraints) before the solve, by the least change of its control points and floating
    /// components (default on; `nlp::start_projection`). mcmotion's own guesses (a posture,
    /// a line, keyframes) are left as built: projecting them cost 21-58 % more iterations on
    /// `table_lean`, `kick` and the Talos walk (docs/benchmarks.md).
    pub project_start: bool,
    /// In a flight phase (no contact on a free-flyer), each component of the base wrench D2
    /// stays within this of zero, in N and N m. `None` (the default) is
    /// [`FLIGHT_WEIGHT_SHARE`] of the robot's weight, so that it scales with the robot: see
    /// [`Options::flight_tolerance_for`].
    pub flight_tolerance: Option<f64>,
    /// Forces continuous where the stance changes (default on): a contact made or broken at
    /// a phase boundary fades in or out over its phase while the contacts carried across keep
    /// their weights (`interval::presence`), so no contact point's force jumps. Off, each
    /// phase distributes D2 on its own and the forces jump at every change of stance.
    pub force_continuity: bool,
    /// Ipopt options of the problem itself (`solver { .. }` in `motion!`), set over
    /// [`SolveSettings::solver`](crate::solve::SolveSettings) in every Ipopt solve of the
    /// motion: the first, the refined rounds, the working set's. The command-line flags
    /// (`--ipopt`, `--max-iter`) are set over these by
    /// [`Flags::apply`](crate::cli::Flags::apply). Empty by default.
    pub solver: Vec<(String, crate::solver::OptionValue)>,
}

/// The default flight tolerance as a share of the robot's weight `m g` (2 %; the same number
/// in N m for the moments). A residual force of 2 % of the weight moves the centre of mass
/// by `0.01 g T^2`: 2.2 mm over a 0.15 s flight, on any robot. The earlier default, 1 N, was
/// a fiftieth of that on a 10 kg robot and a thousandth of a 90 kg one's weight; on Talos's
/// legs (48.7 kg) the jump in place did not converge at 1 N (docs/decisions.md, stops 43
/// and 45).
pub const FLIGHT_WEIGHT_SHARE: f64 = 0.02;

/// Default of [`Options::refine`]: each round doubles the intervals of the phases it refines,
/// so three rounds allow eight times the truncation-limited interval count (measured:
/// `platform_walk -- --clear` verifies only after a third round takes its short put-down
/// phase to 8 intervals; a motion that holds after fewer rounds takes no more).
pub const REFINE_ROUNDS: usize = 3;

/// Default bound of a refinement round, in first solves: measured rounds took 0.5-2.3 times
/// their first solve's iterations (`platform_walk_band` 132 after 134; the stepping spec of
/// issue 31 255 after 109), so three lets every measured round finish and stops one that
/// stalls (mu stuck) after about three first solves.
pub const REFINE_TIME_FACTOR: f64 = 3.0;

/// Least default bound of a refinement round (s): a first solve of a few seconds leaves the
/// refined round, with twice the intervals of its phases, room for its own start-up.
pub const REFINE_TIME_FLOOR: f64 = 30.0;

impl Options {
    /// The flight tolerance on `model` (N and N m): the stated one, else
    /// [`FLIGHT_WEIGHT_SHARE`] of its weight.
    pub fn flight_tolerance_for(&self, model: &mcmotion_core::Model) -> f64 {
        self.flight_tolerance
            .unwrap_or_else(|| FLIGHT_WEIGHT_SHARE * model.total_mass() * model.gravity.norm())
    }
}

impl Default for Options {
    fn default() -> Self {
        Options {
            order: 4,
            contact_rows: ContactRows::KNOTS,
            drift: DEFAULT_DRIFT,
            ne: 2,
            contact_tolerance: 1e-4,
            enclosure: Enclosure::Bernstein,
            cost: CostWeights::default(),
            position_limits: true,
            velocity_limits: true,
            torque_limits: true,
            beta: Beta::Optimised {
                lower: 0.05,
                upper: 20.0,
            },
            verifier_samples: 200,
            hessian: Hessian::Single,
            friction: Friction::Pyramid,
            working_set: WorkingSet::Off,
            working_set_rounds: WORKING_SET_ROUNDS,
            working_set_patience: WORKING_SET_PATIENCE,
            refine: REFINE_ROUNDS,
            refine_time: None,
            project_start: true,
            force_continuity: true,
            flight_tolerance: None,
            solver: Vec::new(),
        }
    }
}
