//! Ipopt's finite-difference derivative checker, run and read back.

use std::fs;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::error::SolverError;
use super::nlp::Nlp;
use super::options::{IpoptSolver, OptionValue};

/// Verdict of Ipopt's derivative checker.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DerivativeCheck {
    /// Number of gradient/Jacobian entries the checker flagged.
    pub errors: usize,
    /// The checker's section of Ipopt's output (flagged entries and verdict).
    pub report: String,
}

impl DerivativeCheck {
    /// True when no entry was flagged.
    pub fn passed(&self) -> bool {
        self.errors == 0
    }
}

// Lower case: Ipopt's capitalisation of "checker" varies between versions.
const START: &str = "starting derivative checker";
const OK: &str = "no errors detected by derivative checker.";
const BAD: &str = "derivative checker detected ";

/// Finds the checker's verdict in Ipopt's output.
fn parse(text: &str) -> Option<DerivativeCheck> {
    // ASCII lower-casing keeps byte offsets, so indices into `lower` fit `text`.
    let lower = text.to_ascii_lowercase();
    let start = lower.find(START).unwrap_or(0);
    let (body, text) = (&lower[start..], &text[start..]);
    let (errors, end) = if let Some(i) = body.find(OK) {
        (0, i + OK.len())
    } else {
        let i = body.find(BAD)?;
        let rest = &body[i + BAD.len()..];
        let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
        let line_end = rest.find('\n').unwrap_or(rest.len());
        (digits.parse().ok()?, i + BAD.len() + line_end)
    };
    Some(DerivativeCheck {
        errors,
        report: text[..end].trim().to_string(),
    })
}

/// A fresh path in the temp directory, unique within and across processes.
fn temp_path() -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!(
        "mcmotion-ipopt-dcheck-{}-{k}.out",
        std::process::id()
    ))
}

impl IpoptSolver {
    /// Runs Ipopt's first-order derivative checker (gradient and Jacobian
    /// against finite differences, at a perturbation of the initial point)
    /// with this solver's options, without iterating, and returns its verdict.
    pub fn check_derivatives<P: Nlp + Send + ?Sized>(
        &self,
        nlp: &mut P,
    ) -> Result<DerivativeCheck, SolverError> {
        self.check(nlp, "first-order")
    }

    /// Runs Ipopt's derivative checker in second-order mode: the gradient, the Jacobian and
    /// the Hessian of the Lagrangian (objective and each row alone) against finite
    /// differences. The program must provide a Hessian.
    pub fn check_second_derivatives<P: Nlp + Send + ?Sized>(
        &self,
        nlp: &mut P,
    ) -> Result<DerivativeCheck, SolverError> {
        self.check(nlp, "second-order")
    }

    fn check<P: Nlp + Send + ?Sized>(
        &self,
        nlp: &mut P,
        test: &str,
    ) -> Result<DerivativeCheck, SolverError> {
        let path = temp_path();
        let file = path
            .to_str()
            .ok_or_else(|| SolverError::DerivativeCheck(format!("non-UTF-8 path {path:?}")))?;
        let s = |v: &str| OptionValue::Str(v.to_string());
        let extra = [
            ("derivative_test".to_string(), s(test)),
            ("derivative_test_print_all".to_string(), s("no")),
            ("output_file".to_string(), s(file)),
            // The verdict is printed at J_SUMMARY, the flagged entries at J_WARNING.
            ("file_print_level".to_string(), OptionValue::Int(5)),
            ("max_iter".to_string(), OptionValue::Int(0)),
        ];
        let result = self.run(nlp, None, &extra);
        let text = fs::read_to_string(&path);
        let _ = fs::remove_file(&path);
        let result = result?;
        if let Some(e) = result.callback_error {
            return Err(SolverError::Callback(e));
        }
        let text =
            text.map_err(|e| SolverError::DerivativeCheck(format!("reading {file}: {e}")))?;
        parse(&text).ok_or_else(|| {
            SolverError::DerivativeCheck(format!(
                "no verdict in Ipopt output (status {})",
                result.status
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_both_verdicts() {
        let ok = "banner\nStarting derivative checker for first derivatives.\n\n\
                  No errors detected by derivative checker.\n\nmore";
        let r = parse(ok).unwrap();
        assert_eq!(r.errors, 0);
        assert!(r.report.starts_with("Starting derivative checker"));
        assert!(r
            .report
            .ends_with("No errors detected by derivative checker."));
        let bad = "Starting derivative checker for first derivatives.\n\
                   * jac_g [    0,    1] = 1.0 v  ~ 2.0 [ 5.0e-01]\n\
                   \nDerivative checker detected 3 error(s).\n\nrest";
        let r = parse(bad).unwrap();
        assert_eq!(r.errors, 3);
        assert!(r.report.contains("jac_g") && r.report.ends_with("3 error(s)."));
        assert!(parse("nothing here").is_none());
    }
}
