//! The linear solver for Ipopt's KKT systems: every inequality row's slack and multiplier
//! are eliminated in closed form, which leaves a banded matrix of the decision variables
//! and the equality rows, factorised as an envelope `L D Lᵀ` whose pivots give Ipopt the
//! inertia it checks (`roles.rs` says what is eliminated and why that is exact).
//!
//! MUMPS factorises the whole augmented system, slacks and all, with threshold pivoting;
//! on a motion that is hundreds of milliseconds per factorisation, and Ipopt refactorises
//! for every inertia correction. Ipopt 3.11 takes a linear solver in the MA27 calling
//! convention through `LSL_setMA27` (`ma27.rs`), so this one needs no HSL library.

mod condensed;
mod envelope;
#[cfg(ipopt_lsl_ma27)]
mod ma27;
mod pattern;
mod roles;
mod stats;
mod tries;

pub use stats::KktStats;

/// Which linear solver factorises Ipopt's KKT systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LinearSolver {
    /// Ipopt's own choice (MUMPS in Debian's build), or what `linear_solver` says.
    #[default]
    Ipopt,
    /// The condensing solver of this module (needs Ipopt < 3.14, whose C interface takes a
    /// linear solver through `LSL_setMA27`; with a later Ipopt this is [`Self::Ipopt`]).
    Condensed,
}

impl LinearSolver {
    /// Whether the condensing solver can be handed to the linked Ipopt.
    pub const fn condensed_available() -> bool {
        cfg!(ipopt_lsl_ma27)
    }

    /// [`Self::Condensed`] where the linked Ipopt takes it, else [`Self::Ipopt`].
    pub const fn best() -> LinearSolver {
        if Self::condensed_available() {
            LinearSolver::Condensed
        } else {
            LinearSolver::Ipopt
        }
    }
}

/// Hands the condensing solver to Ipopt (once per process) and returns the options that
/// select it; `None` where the linked Ipopt cannot take it.
pub(crate) fn select() -> Option<[(&'static str, &'static str); 2]> {
    #[cfg(ipopt_lsl_ma27)]
    {
        static INSTALL: std::sync::Once = std::sync::Once::new();
        // SAFETY: the four functions have MA27's C signatures as Ipopt 3.11 declares them.
        INSTALL.call_once(|| unsafe {
            super::ffi::LSL_setMA27(ma27::ma27ad, ma27::ma27bd, ma27::ma27cd, ma27::ma27id);
        });
        Some([("linear_solver", "ma27"), ("linear_system_scaling", "none")])
    }
    #[cfg(not(ipopt_lsl_ma27))]
    None
}

/// Ends a solve: frees its factorisations and returns what the solver did.
pub(crate) fn finish() -> KktStats {
    #[cfg(ipopt_lsl_ma27)]
    ma27::release_all();
    stats::take()
}

#[cfg(test)]
mod tests;
