//! Stopping a solve from outside: a [`CancelToken`] that the intermediate callback polls, and
//! the process's SIGINT (Ctrl-C) as one such token.
//!
//! Ipopt calls the intermediate callback once per iteration; when the token is set it returns
//! `false` and Ipopt ends with `User_Requested_Stop`, handing back its current iterate, which
//! the caller can still verify and write. The token stays set once cancelled (a later solve
//! with it stops at its first iteration) until [`CancelToken::reset`].

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use super::error::SolverError;

/// A shared flag that stops every solve it is attached to at the next iteration.
#[derive(Clone, Debug, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    /// A token not yet cancelled.
    pub fn new() -> Self {
        Self::default()
    }
    /// Asks the solves holding this token to stop at their next iteration.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::SeqCst);
    }
    /// Whether [`CancelToken::cancel`] was called (or SIGINT arrived, for [`sigint_token`]).
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
    /// Clears the flag, so that the token can stop another solve.
    pub fn reset(&self) {
        self.0.store(false, Ordering::SeqCst);
    }
}

/// The flag SIGINT sets; read by the signal handler, so set once and never freed.
static SIGINT: OnceLock<CancelToken> = OnceLock::new();

/// The token that SIGINT (Ctrl-C) cancels. The first call installs the handler: a first
/// SIGINT sets the token (the solve stops at its next iteration and its results can still be
/// written); a second one, while the token is still set, exits the process at once with
/// status 130 (the shell's code for an interrupt).
pub fn sigint_token() -> Result<CancelToken, SolverError> {
    let token = SIGINT.get_or_init(CancelToken::new).clone();
    // Installed once; a failure is reported to every caller, not only the first.
    static INSTALLED: OnceLock<Result<(), String>> = OnceLock::new();
    INSTALLED
        .get_or_init(install)
        .clone()
        .map_err(SolverError::Signal)?;
    Ok(token)
}

#[cfg(unix)]
extern "C" fn on_sigint(_: libc::c_int) {
    // Only async-signal-safe work: an atomic swap, write(2) and _exit(2).
    let Some(t) = SIGINT.get() else { return };
    if t.0.swap(true, Ordering::SeqCst) {
        // SAFETY: _exit is async-signal-safe and takes no pointer.
        unsafe { libc::_exit(130) }
    }
    let msg = b"\nmcmotion: interrupt: stopping at the next iteration (again to quit at once)\n";
    // SAFETY: writes a static buffer of the given length to stderr; the result is irrelevant.
    unsafe {
        libc::write(2, msg.as_ptr().cast(), msg.len());
    }
}

#[cfg(unix)]
fn install() -> Result<(), String> {
    // SAFETY: a zeroed sigaction is a valid "no flags, empty mask" value; the handler only
    // does async-signal-safe work and `SIGINT` is initialised before it is installed.
    let ok = unsafe {
        let mut sa: libc::sigaction = std::mem::zeroed();
        sa.sa_sigaction = on_sigint as extern "C" fn(libc::c_int) as usize;
        sa.sa_flags = libc::SA_RESTART;
        libc::sigemptyset(&mut sa.sa_mask);
        libc::sigaction(libc::SIGINT, &sa, std::ptr::null_mut()) == 0
    };
    if ok {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error().to_string())
    }
}

#[cfg(not(unix))]
fn install() -> Result<(), String> {
    Err("SIGINT handling is implemented for Unix only; use CancelToken::cancel".into())
}
