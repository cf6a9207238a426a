//! Errors of the solver front end (Ipopt's own outcome is an `IpoptStatus`).

/// Errors detected before or around the solve (not Ipopt's own status).
#[derive(Debug, thiserror::Error)]
pub enum SolverError {
    /// The SIGINT handler could not be installed.
    #[error("cannot handle SIGINT: {0}")]
    Signal(String),
    /// Ipopt rejected an option (unknown name, wrong type or bad value).
    #[error("Ipopt rejected option `{name}` = {value}")]
    OptionRejected {
        /// Option name.
        name: String,
        /// Rejected value.
        value: String,
    },
    /// A size does not fit Ipopt's `int` indices.
    #[error("{what} = {len} exceeds Ipopt's index range")]
    TooLarge {
        /// Which size.
        what: &'static str,
        /// Its value.
        len: usize,
    },
    /// A NaN (or, for the initial point, infinite) input value.
    #[error("{what}[{index}] = {value} is not a valid number")]
    NonFinite {
        /// Which array.
        what: &'static str,
        /// Entry index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Bounds that admit no value (lower above upper, or an infinite bound
    /// on the wrong side).
    #[error("{what} bounds at index {index} admit no value: lower {lower}, upper {upper}")]
    InconsistentBounds {
        /// `"variable"` or `"constraint"`.
        what: &'static str,
        /// Entry index.
        index: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A Jacobian structure entry outside the `m x n` matrix.
    #[error("Jacobian structure entry {entry} = ({row}, {col}) is outside {m} x {n}")]
    JacobianIndex {
        /// Entry position in the structure.
        entry: usize,
        /// Row index.
        row: usize,
        /// Column index.
        col: usize,
        /// Number of constraints.
        m: usize,
        /// Number of variables.
        n: usize,
    },
    /// A Hessian structure entry outside the lower triangle of `n x n`, or repeated.
    #[error(
        "Hessian structure entry {entry} = ({row}, {col}) is not a new lower-triangle entry of {n} x {n}"
    )]
    HessianIndex {
        /// Entry position in the structure.
        entry: usize,
        /// Row index.
        row: usize,
        /// Column index.
        col: usize,
        /// Number of variables.
        n: usize,
    },
    /// `CreateIpoptProblem` returned null.
    #[error("Ipopt could not create the problem")]
    CreateFailed,
    /// A callback failed while the derivative checker ran.
    #[error("callback failed during derivative check: {0}")]
    Callback(String),
    /// The derivative checker's output could not be read or parsed.
    #[error("derivative checker: {0}")]
    DerivativeCheck(String),
}
