//! Hand-written declarations of Ipopt's C interface (`IpStdCInterface.h`).
//!
//! Only the layout-relevant types differ between versions: Ipopt 3.14 made
//! `Bool` a C99 `bool`; before it was an `int` (see `build.rs`).
#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::{c_char, c_int, c_void};

/// Floating-point type of Ipopt (`Number`).
pub type Number = f64;
/// Index type of Ipopt (`Index`).
pub type Index = c_int;
/// Integer type of Ipopt (`Int`).
pub type Int = c_int;

/// Ipopt's C boolean (`bool` since 3.14).
#[cfg(ipopt_bool_is_c_bool)]
pub type Bool = bool;
/// Ipopt's C boolean (`int` before 3.14).
#[cfg(not(ipopt_bool_is_c_bool))]
pub type Bool = c_int;

/// C `TRUE`.
#[cfg(ipopt_bool_is_c_bool)]
pub const TRUE: Bool = true;
/// C `FALSE`.
#[cfg(ipopt_bool_is_c_bool)]
pub const FALSE: Bool = false;
/// C `TRUE`.
#[cfg(not(ipopt_bool_is_c_bool))]
pub const TRUE: Bool = 1;
/// C `FALSE`.
#[cfg(not(ipopt_bool_is_c_bool))]
pub const FALSE: Bool = 0;

/// Converts a C `Bool` to a Rust `bool`.
#[cfg(ipopt_bool_is_c_bool)]
pub fn to_bool(b: Bool) -> bool {
    b
}
/// Converts a C `Bool` to a Rust `bool`.
#[cfg(not(ipopt_bool_is_c_bool))]
pub fn to_bool(b: Bool) -> bool {
    b != 0
}

/// Converts a Rust `bool` to a C `Bool`.
pub fn from_bool(b: bool) -> Bool {
    if b {
        TRUE
    } else {
        FALSE
    }
}

/// Opaque problem object (`struct IpoptProblemInfo`).
#[repr(C)]
pub struct IpoptProblemInfo {
    _private: [u8; 0],
}

/// Handle to an Ipopt problem.
pub type IpoptProblem = *mut IpoptProblemInfo;
/// User data passed unchanged to every callback.
pub type UserDataPtr = *mut c_void;

/// Objective callback.
pub type Eval_F_CB = Option<
    unsafe extern "C" fn(
        n: Index,
        x: *mut Number,
        new_x: Bool,
        obj_value: *mut Number,
        user_data: UserDataPtr,
    ) -> Bool,
>;
/// Objective-gradient callback.
pub type Eval_Grad_F_CB = Option<
    unsafe extern "C" fn(
        n: Index,
        x: *mut Number,
        new_x: Bool,
        grad_f: *mut Number,
        user_data: UserDataPtr,
    ) -> Bool,
>;
/// Constraint callback.
pub type Eval_G_CB = Option<
    unsafe extern "C" fn(
        n: Index,
        x: *mut Number,
        new_x: Bool,
        m: Index,
        g: *mut Number,
        user_data: UserDataPtr,
    ) -> Bool,
>;
/// Constraint-Jacobian callback (structure when `values` is null).
pub type Eval_Jac_G_CB = Option<
    unsafe extern "C" fn(
        n: Index,
        x: *mut Number,
        new_x: Bool,
        m: Index,
        nele_jac: Index,
        iRow: *mut Index,
        jCol: *mut Index,
        values: *mut Number,
        user_data: UserDataPtr,
    ) -> Bool,
>;
/// Lagrangian-Hessian callback.
pub type Eval_H_CB = Option<
    unsafe extern "C" fn(
        n: Index,
        x: *mut Number,
        new_x: Bool,
        obj_factor: Number,
        m: Index,
        lambda: *mut Number,
        new_lambda: Bool,
        nele_hess: Index,
        iRow: *mut Index,
        jCol: *mut Index,
        values: *mut Number,
        user_data: UserDataPtr,
    ) -> Bool,
>;
/// Per-iteration callback; returning `FALSE` stops the solve.
pub type Intermediate_CB = Option<
    unsafe extern "C" fn(
        alg_mod: Index,
        iter_count: Index,
        obj_value: Number,
        inf_pr: Number,
        inf_du: Number,
        mu: Number,
        d_norm: Number,
        regularization_size: Number,
        alpha_du: Number,
        alpha_pr: Number,
        ls_trials: Index,
        user_data: UserDataPtr,
    ) -> Bool,
>;

extern "C" {
    /// Creates a problem; returns null on invalid input.
    pub fn CreateIpoptProblem(
        n: Index,
        x_L: *mut Number,
        x_U: *mut Number,
        m: Index,
        g_L: *mut Number,
        g_U: *mut Number,
        nele_jac: Index,
        nele_hess: Index,
        index_style: Index,
        eval_f: Eval_F_CB,
        eval_g: Eval_G_CB,
        eval_grad_f: Eval_Grad_F_CB,
        eval_jac_g: Eval_Jac_G_CB,
        eval_h: Eval_H_CB,
    ) -> IpoptProblem;
    /// Frees a problem made by [`CreateIpoptProblem`].
    pub fn FreeIpoptProblem(ipopt_problem: IpoptProblem);
    /// Sets a string option; `FALSE` if rejected.
    pub fn AddIpoptStrOption(
        ipopt_problem: IpoptProblem,
        keyword: *const c_char,
        val: *const c_char,
    ) -> Bool;
    /// Sets a numeric option; `FALSE` if rejected.
    pub fn AddIpoptNumOption(
        ipopt_problem: IpoptProblem,
        keyword: *const c_char,
        val: Number,
    ) -> Bool;
    /// Sets an integer option; `FALSE` if rejected.
    pub fn AddIpoptIntOption(ipopt_problem: IpoptProblem, keyword: *const c_char, val: Int)
        -> Bool;
    /// Opens an extra output file with its own print level.
    pub fn OpenIpoptOutputFile(
        ipopt_problem: IpoptProblem,
        file_name: *const c_char,
        print_level: Int,
    ) -> Bool;
    /// Sets objective, variable and constraint scaling (null: none).
    pub fn SetIpoptProblemScaling(
        ipopt_problem: IpoptProblem,
        obj_scaling: Number,
        x_scaling: *mut Number,
        g_scaling: *mut Number,
    ) -> Bool;
    /// Installs (or with `None` removes) the per-iteration callback.
    pub fn SetIntermediateCallback(
        ipopt_problem: IpoptProblem,
        intermediate_cb: Intermediate_CB,
    ) -> Bool;
    /// Solves; returns an `ApplicationReturnStatus` as its C `int` value.
    pub fn IpoptSolve(
        ipopt_problem: IpoptProblem,
        x: *mut Number,
        g: *mut Number,
        obj_val: *mut Number,
        mult_g: *mut Number,
        mult_x_L: *mut Number,
        mult_x_U: *mut Number,
        user_data: UserDataPtr,
    ) -> c_int;
}

/// `MA27AD` as Ipopt 3.11's `HSLLoader.h` declares it.
#[cfg(ipopt_lsl_ma27)]
pub type Ma27ad = unsafe extern "C" fn(
    *mut c_int,
    *mut c_int,
    *const c_int,
    *const c_int,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut f64,
    *mut c_int,
    *mut f64,
);
/// `MA27BD`.
#[cfg(ipopt_lsl_ma27)]
pub type Ma27bd = unsafe extern "C" fn(
    *mut c_int,
    *mut c_int,
    *const c_int,
    *const c_int,
    *mut f64,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut f64,
    *mut c_int,
);
/// `MA27CD`.
#[cfg(ipopt_lsl_ma27)]
pub type Ma27cd = unsafe extern "C" fn(
    *mut c_int,
    *mut f64,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut f64,
    *mut c_int,
    *mut f64,
    *mut c_int,
    *mut c_int,
    *mut c_int,
    *mut f64,
);
/// `MA27ID`.
#[cfg(ipopt_lsl_ma27)]
pub type Ma27id = unsafe extern "C" fn(*mut c_int, *mut f64);

#[cfg(ipopt_lsl_ma27)]
unsafe extern "C" {
    /// Makes `linear_solver ma27` call these functions (Ipopt 3.11's linear-solver loader).
    pub fn LSL_setMA27(ma27ad: Ma27ad, ma27bd: Ma27bd, ma27cd: Ma27cd, ma27id: Ma27id);
}
