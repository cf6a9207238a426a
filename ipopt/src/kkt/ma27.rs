//! The four routines of the MA27 calling convention, as Ipopt 3.11 calls them once they are
//! handed over with `LSL_setMA27` (`linear_solver ma27`; no HSL library is loaded). MA27
//! keeps its factor in the arrays Ipopt owns; ours keeps it in a registry and stores the
//! handle in `IKEEP(1)` (analysis to factorisation) and `IW(1)` (factorisation to solve).
//! No panic crosses back into Ipopt: one becomes an error flag (or a NaN solution).

use super::condensed::{Condensed, Outcome};
use super::stats;
use std::ffi::c_int;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::slice;
use std::sync::Mutex;
use std::time::Instant;

/// Live factorisations of the current solve, by handle - 1.
static REGISTRY: Mutex<Vec<Option<Condensed>>> = Mutex::new(Vec::new());

/// Drops every factorisation (Ipopt never says when it is done with one; a solve is).
pub(crate) fn release_all() {
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner()).clear();
}

fn with_factor<T>(handle: c_int, f: impl FnOnce(&mut Condensed) -> T) -> Option<T> {
    let mut reg = REGISTRY.lock().unwrap_or_else(|e| e.into_inner());
    let slot = usize::try_from(handle).ok()?.checked_sub(1)?;
    reg.get_mut(slot)?.as_mut().map(f)
}

/// `MA27ID`: default controls (Ipopt overwrites the ones it uses).
pub(crate) unsafe extern "C" fn ma27id(icntl: *mut c_int, cntl: *mut f64) {
    let _ = catch_unwind(|| {
        // SAFETY: Ipopt passes ICNTL(30) and CNTL(5).
        unsafe {
            slice::from_raw_parts_mut(icntl, 30).fill(0);
            slice::from_raw_parts_mut(cntl, 5).fill(0.0);
        }
    });
}

/// `MA27AD`: the analysis. Reads the pattern, registers it, and asks for no workspace of
/// Ipopt's beyond the values (`INFO(5) = 0`, `INFO(6) = 1`).
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe extern "C" fn ma27ad(
    n: *mut c_int,
    nz: *mut c_int,
    irn: *const c_int,
    icn: *const c_int,
    _iw: *mut c_int,
    _liw: *mut c_int,
    ikeep: *mut c_int,
    _iw1: *mut c_int,
    nsteps: *mut c_int,
    iflag: *mut c_int,
    _icntl: *mut c_int,
    _cntl: *mut f64,
    info: *mut c_int,
    ops: *mut f64,
) {
    // SAFETY: INFO(20), NSTEPS, IFLAG and OPS are Ipopt's locals.
    let info = unsafe { slice::from_raw_parts_mut(info, 20) };
    info.fill(0);
    let done = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: N, NZ are set; IRN/ICN have NZ entries; IKEEP has 3N.
        unsafe {
            *nsteps = 1;
            *ops = 0.0;
            let (n, nz) = (*n, *nz);
            if n <= 0 {
                return 0;
            }
            let rows = slice::from_raw_parts(irn, nz.max(0) as usize);
            let cols = slice::from_raw_parts(icn, nz.max(0) as usize);
            let c = Condensed::new(n as usize, rows, cols);
            let bad = c.out_of_range();
            let mut reg = REGISTRY.lock().unwrap_or_else(|e| e.into_inner());
            reg.push(Some(c));
            *ikeep = reg.len() as c_int;
            info[5] = 1;
            if bad > 0 {
                info[1] = bad as c_int;
                return 1;
            }
            0
        }
    }));
    info[0] = done.unwrap_or(-1);
    // SAFETY: as above.
    unsafe { *iflag = info[0] };
}

/// `MA27BD`: the factorisation, `INFO(15)` the number of negative eigenvalues; a singular
/// matrix is `INFO(1) = 3` with its rank in `INFO(2)`, as MA27 reports it.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe extern "C" fn ma27bd(
    n: *mut c_int,
    nz: *mut c_int,
    _irn: *const c_int,
    _icn: *const c_int,
    a: *mut f64,
    _la: *mut c_int,
    iw: *mut c_int,
    liw: *mut c_int,
    ikeep: *mut c_int,
    _nsteps: *mut c_int,
    maxfrt: *mut c_int,
    _iw1: *mut c_int,
    _icntl: *mut c_int,
    _cntl: *mut f64,
    info: *mut c_int,
) {
    // SAFETY: INFO(20) and MAXFRT are Ipopt's.
    let info = unsafe { slice::from_raw_parts_mut(info, 20) };
    info.fill(0);
    let done = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: A has at least NZ values; IKEEP and IW (LIW >= 1) are Ipopt's arrays.
        unsafe {
            *maxfrt = 1;
            let n = *n;
            if n <= 0 {
                return Some(0);
            }
            if *liw < 1 {
                return None;
            }
            let values = slice::from_raw_parts(a, (*nz).max(0) as usize);
            let handle = *ikeep;
            let start = Instant::now();
            let outcome = with_factor(handle, |c| {
                let before = c.analyses;
                let o = c.factorize(values);
                (
                    o,
                    c.analyses > before,
                    c.condensed_size(),
                    c.last_split,
                    c.answered,
                )
            })?;
            if outcome.4 {
                stats::answered(start.elapsed());
            } else {
                stats::factorised(start.elapsed(), outcome.1, outcome.2, outcome.3);
            }
            *iw = handle;
            match outcome.0 {
                Outcome::Inertia(neg) => {
                    info[14] = neg as c_int;
                    Some(0)
                }
                Outcome::Singular(zero) => {
                    if !outcome.4 {
                        stats::singular();
                    }
                    info[1] = n - zero as c_int;
                    Some(3)
                }
            }
        }
    }));
    info[0] = done.ok().flatten().unwrap_or(-1);
}

/// `MA27CD`: one solve in place; a failure leaves NaN, which Ipopt's residual test rejects.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe extern "C" fn ma27cd(
    n: *mut c_int,
    _a: *mut f64,
    _la: *mut c_int,
    iw: *mut c_int,
    _liw: *mut c_int,
    _w: *mut f64,
    _maxfrt: *mut c_int,
    rhs: *mut f64,
    _iw1: *mut c_int,
    _nsteps: *mut c_int,
    _icntl: *mut c_int,
    _cntl: *mut f64,
) {
    // SAFETY: N is set and RHS has N entries.
    let (n, rhs) = unsafe {
        let n = (*n).max(0) as usize;
        (n, slice::from_raw_parts_mut(rhs, n))
    };
    if n == 0 {
        return;
    }
    let done = catch_unwind(AssertUnwindSafe(|| {
        let start = Instant::now();
        // SAFETY: IW(1) holds the handle written by MA27BD.
        let handle = unsafe { *iw };
        let ok = with_factor(handle, |c| c.solve(rhs)) == Some(true);
        stats::solved(start.elapsed());
        ok
    }));
    if !matches!(done, Ok(true)) {
        rhs.fill(f64::NAN);
    }
}
