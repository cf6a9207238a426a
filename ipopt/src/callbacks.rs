//! `extern "C"` trampolines from Ipopt into an [`Nlp`].
//!
//! No panic may unwind into C++: every call into user code goes through
//! [`guarded`], which turns a panic or an [`EvalError`] into a recorded
//! message and a `FALSE` return. Once an error is recorded, every later
//! callback returns `FALSE` at once, so the solve stops promptly.

use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::slice;
use std::time::Instant;

use super::cancel::CancelToken;
use super::ffi::{self, Bool, Index, Number, UserDataPtr, FALSE, TRUE};
use super::nlp::{EvalError, Nlp};
use super::progress::Progress;

/// Everything the trampolines need, passed to Ipopt as user data.
pub(super) struct Ctx<'a, P: ?Sized> {
    pub nlp: &'a mut P,
    pub progress: Option<&'a mut super::solve::Callback<'a>>,
    /// Polled once per iteration.
    pub cancel: Option<CancelToken>,
    /// Set when `cancel` stopped the solve.
    pub interrupted: bool,
    /// Wall time after which the solve stops at its next iteration.
    pub time_limit: Option<std::time::Duration>,
    /// Set when `time_limit` stopped the solve.
    pub timed_out: bool,
    pub n: usize,
    pub m: usize,
    pub rows: Vec<Index>,
    pub cols: Vec<Index>,
    /// Hessian pattern (empty without one).
    pub hess_rows: Vec<Index>,
    pub hess_cols: Vec<Index>,
    pub start: Instant,
    /// Last iteration number reported by Ipopt.
    pub iterations: usize,
    /// First callback failure, if any.
    pub error: Option<String>,
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "non-string panic payload".to_string()
    }
}

/// Runs user code `f`, recording its failure as `"{what}: ..."`.
fn guarded<T>(
    error: &mut Option<String>,
    what: &str,
    f: impl FnOnce() -> Result<T, EvalError>,
) -> Option<T> {
    if error.is_some() {
        return None;
    }
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => Some(v),
        Ok(Err(e)) => {
            *error = Some(format!("{what} failed: {e}"));
            None
        }
        Err(p) => {
            *error = Some(format!("{what} panicked: {}", panic_message(p.as_ref())));
            None
        }
    }
}

/// # Safety
/// `ud` must point to a live `Ctx<P>` not otherwise borrowed.
unsafe fn ctx<'b, 'a, P: ?Sized>(ud: UserDataPtr) -> &'b mut Ctx<'a, P> {
    // SAFETY: upheld by the caller (Ipopt passes back our pointer).
    unsafe { &mut *ud.cast::<Ctx<'a, P>>() }
}

/// # Safety
/// `p` must be null or valid for `len` reads.
unsafe fn view<'b>(p: *const Number, len: usize) -> &'b [Number] {
    if p.is_null() || len == 0 {
        &[]
    } else {
        // SAFETY: upheld by the caller.
        unsafe { slice::from_raw_parts(p, len) }
    }
}

/// # Safety
/// `p` must be null or valid for `len` writes.
unsafe fn view_mut<'b, T>(p: *mut T, len: usize) -> &'b mut [T] {
    if p.is_null() || len == 0 {
        &mut []
    } else {
        // SAFETY: upheld by the caller.
        unsafe { slice::from_raw_parts_mut(p, len) }
    }
}

fn ok(r: Option<()>) -> Bool {
    ffi::from_bool(r.is_some())
}

pub(super) unsafe extern "C" fn eval_f<P: Nlp + ?Sized>(
    _n: Index,
    x: *mut Number,
    new_x: Bool,
    obj: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    // SAFETY: Ipopt passes our context and arrays of the declared sizes.
    let (c, x) = unsafe {
        let c = ctx::<P>(ud);
        let n = c.n;
        (c, view(x, n))
    };
    let r = guarded(&mut c.error, "objective", || {
        c.nlp.objective(x, ffi::to_bool(new_x))
    });
    match r {
        Some(v) => {
            // SAFETY: `obj` points to one Number.
            unsafe { *obj = v };
            TRUE
        }
        None => FALSE,
    }
}

pub(super) unsafe extern "C" fn eval_grad_f<P: Nlp + ?Sized>(
    _n: Index,
    x: *mut Number,
    new_x: Bool,
    grad: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    // SAFETY: as in `eval_f`.
    let (c, x, grad) = unsafe {
        let c = ctx::<P>(ud);
        let n = c.n;
        (c, view(x, n), view_mut(grad, n))
    };
    ok(guarded(&mut c.error, "gradient", || {
        c.nlp.gradient(x, ffi::to_bool(new_x), grad)
    }))
}

pub(super) unsafe extern "C" fn eval_g<P: Nlp + ?Sized>(
    _n: Index,
    x: *mut Number,
    new_x: Bool,
    _m: Index,
    g: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    // SAFETY: as in `eval_f`.
    let (c, x, g) = unsafe {
        let c = ctx::<P>(ud);
        let (n, m) = (c.n, c.m);
        (c, view(x, n), view_mut(g, m))
    };
    ok(guarded(&mut c.error, "constraints", || {
        c.nlp.constraints(x, ffi::to_bool(new_x), g)
    }))
}

pub(super) unsafe extern "C" fn eval_jac_g<P: Nlp + ?Sized>(
    _n: Index,
    x: *mut Number,
    new_x: Bool,
    _m: Index,
    nele: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    // SAFETY: as in `eval_f`; `nele` is the count we gave Ipopt.
    let c = unsafe { ctx::<P>(ud) };
    let nele = usize::try_from(nele).unwrap_or(0);
    if values.is_null() {
        // Structure request: copy the validated, precomputed indices.
        // SAFETY: Ipopt provides index arrays of length `nele`.
        let (rows, cols) = unsafe { (view_mut(i_row, nele), view_mut(j_col, nele)) };
        rows.copy_from_slice(&c.rows[..nele]);
        cols.copy_from_slice(&c.cols[..nele]);
        return TRUE;
    }
    // SAFETY: as above.
    let (x, vals) = unsafe { (view(x, c.n), view_mut(values, nele)) };
    ok(guarded(&mut c.error, "jacobian_values", || {
        c.nlp.jacobian_values(x, ffi::to_bool(new_x), vals)
    }))
}

/// The Hessian of the Lagrangian; fails when the program has none (Ipopt 3.11 rejects a
/// null `eval_h`, and only calls it when `hessian_approximation` is `exact`).
pub(super) unsafe extern "C" fn eval_h<P: Nlp + ?Sized>(
    _n: Index,
    x: *mut Number,
    new_x: Bool,
    obj_factor: Number,
    _m: Index,
    lambda: *mut Number,
    _new_lambda: Bool,
    nele_hess: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    // SAFETY: as in `eval_f`; `nele_hess` is the count we gave Ipopt.
    let c = unsafe { ctx::<P>(ud) };
    let nele = usize::try_from(nele_hess).unwrap_or(0);
    if nele != c.hess_rows.len() {
        return FALSE;
    }
    if values.is_null() {
        // SAFETY: Ipopt provides index arrays of length `nele`.
        let (rows, cols) = unsafe { (view_mut(i_row, nele), view_mut(j_col, nele)) };
        rows.copy_from_slice(&c.hess_rows);
        cols.copy_from_slice(&c.hess_cols);
        return TRUE;
    }
    // SAFETY: as above; `lambda` has `m` entries.
    let (x, lambda, vals) = unsafe { (view(x, c.n), view(lambda, c.m), view_mut(values, nele)) };
    ok(guarded(&mut c.error, "hessian_values", || {
        c.nlp
            .hessian_values(x, ffi::to_bool(new_x), obj_factor, lambda, vals)
    }))
}

pub(super) unsafe extern "C" fn intermediate<P: Nlp + ?Sized>(
    alg_mod: Index,
    iter_count: Index,
    obj_value: Number,
    inf_pr: Number,
    inf_du: Number,
    mu: Number,
    d_norm: Number,
    _regularization_size: Number,
    alpha_du: Number,
    alpha_pr: Number,
    ls_trials: Index,
    ud: UserDataPtr,
) -> Bool {
    // SAFETY: as in `eval_f`.
    let c = unsafe { ctx::<P>(ud) };
    c.iterations = usize::try_from(iter_count).unwrap_or(0);
    if c.error.is_some() {
        return FALSE;
    }
    if c.cancel.as_ref().is_some_and(CancelToken::is_cancelled) {
        c.interrupted = true;
        return FALSE;
    }
    if c.time_limit.is_some_and(|l| c.start.elapsed() > l) {
        c.timed_out = true;
        return FALSE;
    }
    let Some(cb) = c.progress.as_mut() else {
        return TRUE;
    };
    let p = Progress {
        iteration: c.iterations,
        objective: obj_value,
        inf_pr,
        inf_du,
        mu,
        d_norm,
        alpha_pr,
        alpha_du,
        ls_trials: usize::try_from(ls_trials).unwrap_or(0),
        restoration: alg_mod == 1,
        elapsed: c.start.elapsed(),
    };
    let keep_going = guarded(&mut c.error, "progress callback", || Ok(cb(&p)));
    ffi::from_bool(keep_going.unwrap_or(false))
}
