//! Checks an [`Nlp`]'s sizes, bounds, start and Jacobian structure before
//! anything reaches Ipopt, so mistakes get a clear error instead of a status.

use super::error::SolverError;
use super::ffi::Index;
use super::nlp::Nlp;

/// Validated problem data, ready for `CreateIpoptProblem`.
pub(super) struct Data {
    pub n: Index,
    pub m: Index,
    pub x_l: Vec<f64>,
    pub x_u: Vec<f64>,
    pub g_l: Vec<f64>,
    pub g_u: Vec<f64>,
    pub x0: Vec<f64>,
    pub rows: Vec<Index>,
    pub cols: Vec<Index>,
    /// Lower-triangle Hessian pattern, when the problem has one.
    pub hessian: Option<(Vec<Index>, Vec<Index>)>,
    /// Warm-start multipliers `(mult_g, mult_x_l, mult_x_u)`, when the problem gives them.
    pub multipliers: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

fn check_finite(what: &'static str, v: &[f64]) -> Result<(), SolverError> {
    match v.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &value)) => Err(SolverError::NonFinite { what, index, value }),
        None => Ok(()),
    }
}

fn index(what: &'static str, len: usize) -> Result<Index, SolverError> {
    Index::try_from(len).map_err(|_| SolverError::TooLarge { what, len })
}

fn check_bounds(what: &'static str, l: &[f64], u: &[f64]) -> Result<(), SolverError> {
    for (i, (&lo, &up)) in l.iter().zip(u).enumerate() {
        let names = if what == "variable" {
            ("x_l", "x_u")
        } else {
            ("g_l", "g_u")
        };
        for (name, v) in [(names.0, lo), (names.1, up)] {
            if v.is_nan() {
                return Err(SolverError::NonFinite {
                    what: name,
                    index: i,
                    value: v,
                });
            }
        }
        if lo > up || lo == f64::INFINITY || up == f64::NEG_INFINITY {
            return Err(SolverError::InconsistentBounds {
                what,
                index: i,
                lower: lo,
                upper: up,
            });
        }
    }
    Ok(())
}

impl Data {
    /// Queries and validates sizes, bounds, start and Jacobian structure.
    /// Arrays start as NaN so entries the problem forgot to fill are caught.
    pub fn new<P: Nlp + ?Sized>(nlp: &P) -> Result<Self, SolverError> {
        let (n, m) = (nlp.n(), nlp.m());
        let (ni, mi) = (index("n", n)?, index("m", m)?);
        let (mut x_l, mut x_u) = (vec![f64::NAN; n], vec![f64::NAN; n]);
        let (mut g_l, mut g_u) = (vec![f64::NAN; m], vec![f64::NAN; m]);
        nlp.bounds(&mut x_l, &mut x_u, &mut g_l, &mut g_u);
        check_bounds("variable", &x_l, &x_u)?;
        check_bounds("constraint", &g_l, &g_u)?;
        let mut x0 = vec![f64::NAN; n];
        nlp.initial_point(&mut x0);
        check_finite("initial point x", &x0)?;
        let (mut mg, mut ml, mut mu) = (vec![f64::NAN; m], vec![f64::NAN; n], vec![f64::NAN; n]);
        let multipliers = if nlp.initial_multipliers(&mut mg, &mut ml, &mut mu) {
            check_finite("initial constraint multipliers", &mg)?;
            check_finite("initial lower-bound multipliers", &ml)?;
            check_finite("initial upper-bound multipliers", &mu)?;
            Some((mg, ml, mu))
        } else {
            None
        };
        let structure = nlp.jacobian_structure();
        index("Jacobian non-zeros", structure.len())?;
        let (mut rows, mut cols) = (Vec::new(), Vec::new());
        for (entry, &(row, col)) in structure.iter().enumerate() {
            if row >= m || col >= n {
                return Err(SolverError::JacobianIndex {
                    entry,
                    row,
                    col,
                    m,
                    n,
                });
            }
            // In range of n, m, hence of Index.
            rows.push(row as Index);
            cols.push(col as Index);
        }
        let hessian = match nlp.hessian_structure() {
            None => None,
            Some(h) => {
                index("Hessian non-zeros", h.len())?;
                let mut seen = std::collections::HashSet::with_capacity(h.len());
                let (mut hr, mut hc) = (Vec::with_capacity(h.len()), Vec::with_capacity(h.len()));
                for (entry, &(row, col)) in h.iter().enumerate() {
                    if row >= n || col > row || !seen.insert((row, col)) {
                        return Err(SolverError::HessianIndex { entry, row, col, n });
                    }
                    hr.push(row as Index);
                    hc.push(col as Index);
                }
                Some((hr, hc))
            }
        };
        Ok(Self {
            n: ni,
            m: mi,
            x_l,
            x_u,
            g_l,
            g_u,
            x0,
            rows,
            cols,
            hessian,
            multipliers,
        })
    }
}
