//! The problem side of the solver: what a nonlinear program must provide.

/// Failure of an evaluation callback; stops the solve and is reported in
/// [`SolveResult::callback_error`](super::SolveResult::callback_error).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct EvalError(pub String);

impl EvalError {
    /// An error with the given message.
    pub fn new(msg: impl Into<String>) -> Self {
        Self(msg.into())
    }
}

/// A smooth nonlinear program
/// `min f(x)  s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u`.
///
/// Indices are 0-based. Infinite bounds are `f64::INFINITY` / `-f64::INFINITY`
/// (Ipopt treats any magnitude >= 1e19 as infinite).
///
/// Every evaluation gets `new_x`: `false` means `x` is the same point as in
/// the previous evaluation call of any kind, so results shared between
/// objective, constraints and Jacobian may be reused from a cache.
pub trait Nlp {
    /// Number of variables.
    fn n(&self) -> usize;
    /// Number of constraints.
    fn m(&self) -> usize;
    /// Fills variable bounds (length `n`) and constraint bounds (length `m`).
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]);
    /// Fills the starting point (length `n`).
    fn initial_point(&self, x: &mut [f64]);
    /// Objective value `f(x)`.
    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError>;
    /// Objective gradient (length `n`).
    fn gradient(&mut self, x: &[f64], new_x: bool, grad: &mut [f64]) -> Result<(), EvalError>;
    /// Constraint values `g(x)` (length `m`).
    fn constraints(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError>;
    /// Sparsity of the constraint Jacobian as `(row, col)` pairs; called once
    /// per solve, its order defines the order of [`Nlp::jacobian_values`].
    fn jacobian_structure(&self) -> Vec<(usize, usize)>;
    /// Jacobian entries in the order of [`Nlp::jacobian_structure`].
    fn jacobian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        vals: &mut [f64],
    ) -> Result<(), EvalError>;

    /// Starting multipliers for a warm start: fills the constraint multipliers (length `m`,
    /// Ipopt's sign convention, as in [`SolveResult::mult_g`](super::SolveResult::mult_g))
    /// and the bound multipliers (length `n` each, `>= 0`) and returns `true`, or returns
    /// `false` (the default) to let Ipopt initialise them. With `true` the solve sets
    /// `warm_start_init_point yes` (the solver's own options may override it).
    fn initial_multipliers(
        &self,
        _mult_g: &mut [f64],
        _mult_x_l: &mut [f64],
        _mult_x_u: &mut [f64],
    ) -> bool {
        false
    }

    /// Lower triangle (`row >= col`) of the sparsity of the Hessian of the Lagrangian, or
    /// `None` when the program provides no second derivatives (the default): Ipopt then uses
    /// its limited-memory approximation. Called once per solve; its order defines the order
    /// of [`Nlp::hessian_values`]. Entries may not repeat.
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        None
    }
    /// Entries of `obj_factor * Hess f(x) + sum_i lambda_i Hess g_i(x)` in the order of
    /// [`Nlp::hessian_structure`].
    fn hessian_values(
        &mut self,
        _x: &[f64],
        _new_x: bool,
        _obj_factor: f64,
        _lambda: &[f64],
        _vals: &mut [f64],
    ) -> Result<(), EvalError> {
        Err(EvalError::new("this program provides no Hessian"))
    }
}
