//! A reverse-mode tape for exact second derivatives: [`TVar`] records every operation on a
//! thread-local tape, with the first and second partial derivatives of the operation with
//! respect to its (at most two) operands; [`Recording::hessian`] then computes the gradient
//! and the dense Hessian of any weighted sum of recorded outputs.
//!
//! The Hessian comes from forward-over-reverse (second-order adjoints, as in ADOL-C and
//! CasADi): one reverse sweep gives the adjoints `a_k` of every node; then, for a block of
//! [`LANES`] input directions at a time, a forward sweep gives each node's tangents `t_k` and
//! a reverse sweep the adjoint tangents `b_k`:
//!
//! ```text
//! node k = phi(u, v):   t_k = phi_u t_u + phi_v t_v
//!                       b_u += phi_u b_k + a_k (phi_uu t_u + phi_uv t_v)
//!                       b_v += phi_v b_k + a_k (phi_uv t_u + phi_vv t_v)
//! ```
//!
//! so that `b` at the inputs is the block's columns of the Hessian. Constants are not
//! recorded, `x + c` shares the node of `x` (same derivatives), and `acc += u * v` is one
//! node `phi(u, v) + acc` with `acc` passed through, which keeps the tape short. The sweeps
//! run on a compact program built from the tape (`sweep.rs`): accumulation chains carry
//! their tangent in registers, and chains whose inputs all lie outside a block are
//! skipped (their tangents set to zero, so the others' terms need no test). Because
//! [`TVar`] implements [`Scalar`], every generic routine of the crate (jets, kinematics,
//! RNEA, splines) runs on it unchanged.

mod ops;
mod sweep;
#[cfg(test)]
mod tests;

use crate::Scalar;
use std::cell::RefCell;
use sweep::{Kernel, Program, SweepFloat};

/// Index of "no operand": the value is a constant.
const NONE: u32 = u32::MAX;

/// Input directions processed together by [`Recording::hessian`] (one SIMD-friendly block).
/// Sixteen since the sweeps run in `f32` (stop 50): a block's tangent is then one cache
/// line, and the program's terms are streamed half as often as with eight (the criterion
/// bench `hessian/hess/3x10/t1`, binaries alternated: 186-247 ms against 194-298 ms, medians
/// 216 and 288 ms). In `f64` sixteen had measured the same as eight (stops 37 and 44).
pub const LANES: usize = 16;

/// One recorded operation `phi(a, b) + c`: operand indices, the partial derivatives of
/// `phi`, and an optional accumulator `c` passed through with derivative 1 (so that
/// `acc += x * y`, the inner step of every jet product, is one node rather than two).
#[derive(Clone, Copy, Debug)]
struct Node {
    a: u32,
    b: u32,
    c: u32,
    da: f64,
    db: f64,
    daa: f64,
    dab: f64,
    dbb: f64,
}

thread_local! {
    /// The tape of the recording running on this thread (`None` outside [`record`]).
    static TAPE: RefCell<Option<Vec<Node>>> = const { RefCell::new(None) };
    /// Buffer kept between recordings on this thread, so a tape's memory is reused.
    static SPARE: RefCell<Vec<Node>> = const { RefCell::new(Vec::new()) };
}

/// A scalar whose operations are recorded on the current thread's tape.
///
/// Outside [`record`] a `TVar` can only be a constant; creating a variable there panics.
#[derive(Clone, Copy, Debug)]
pub struct TVar {
    v: f64,
    i: u32,
}

/// Why a recording could not be made.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TapeError {
    /// [`record`] was called while a recording was already running on this thread.
    #[error("a tape recording is already running on this thread")]
    Nested,
    /// More than `u32::MAX - 1` operations.
    #[error("the tape outgrew its index range")]
    TooLong,
}

/// The operations recorded by one [`record`] call.
#[derive(Debug)]
pub struct Recording {
    nodes: Vec<Node>,
    inputs: usize,
}

/// Runs `f` with a fresh tape on this thread and returns its result and the recording.
/// Inside `f`, [`TVar::variable`] creates the inputs, which must all be created before any
/// other operation is recorded (they are nodes `0..n`).
pub fn record<R>(f: impl FnOnce() -> R) -> Result<(R, Recording), TapeError> {
    let nested = TAPE.with(|t| t.borrow().is_some());
    if nested {
        return Err(TapeError::Nested);
    }
    let mut buf = SPARE.with(|s| std::mem::take(&mut *s.borrow_mut()));
    buf.clear();
    TAPE.with(|t| *t.borrow_mut() = Some(buf));
    // Take the tape back even if `f` panics, so the thread can record again.
    struct Reset;
    impl Drop for Reset {
        fn drop(&mut self) {
            TAPE.with(|t| t.borrow_mut().take());
        }
    }
    let reset = Reset;
    let out = f();
    let nodes = TAPE
        .with(|t| t.borrow_mut().take())
        .expect("set above for this recording");
    drop(reset);
    if nodes.len() >= NONE as usize {
        return Err(TapeError::TooLong);
    }
    let inputs = nodes
        .iter()
        .take_while(|n| n.a == NONE && n.b == NONE)
        .count();
    Ok((out, Recording { nodes, inputs }))
}

fn push(node: Node) -> u32 {
    TAPE.with(|t| {
        let mut t = t.borrow_mut();
        let tape = t
            .as_mut()
            .expect("a TVar operation on variables outside mcmotion_core::tape::record");
        // Saturate rather than wrap: `record` reports an over-long tape.
        let i = u32::try_from(tape.len()).unwrap_or(NONE - 1).min(NONE - 1);
        tape.push(node);
        i
    })
}

impl TVar {
    /// A new input of the recording with value `v`.
    ///
    /// # Panics
    /// Outside [`record`].
    pub fn variable(v: f64) -> TVar {
        let i = push(Node {
            a: NONE,
            b: NONE,
            c: NONE,
            da: 0.0,
            db: 0.0,
            daa: 0.0,
            dab: 0.0,
            dbb: 0.0,
        });
        TVar { v, i }
    }

    /// A constant.
    pub fn constant(v: f64) -> TVar {
        TVar { v, i: NONE }
    }

    /// The value.
    pub fn value(&self) -> f64 {
        self.v
    }

    /// Whether the value depends on no input.
    pub fn is_constant(&self) -> bool {
        self.i == NONE
    }

    /// `phi(self)` with value `v`, derivative `d` and second derivative `dd`.
    #[inline]
    pub(crate) fn unary(&self, v: f64, d: f64, dd: f64) -> TVar {
        if self.i == NONE {
            return TVar::constant(v);
        }
        let i = push(Node {
            a: self.i,
            b: NONE,
            c: NONE,
            da: d,
            db: 0.0,
            daa: dd,
            dab: 0.0,
            dbb: 0.0,
        });
        TVar { v, i }
    }

    /// `phi(self, o)` with value `v` and partials `[da, db]`, `[daa, dab, dbb]`.
    #[inline]
    pub(crate) fn binary(&self, o: &TVar, v: f64, d: [f64; 2], dd: [f64; 3]) -> TVar {
        match (self.i == NONE, o.i == NONE) {
            (true, true) => TVar::constant(v),
            (false, true) => self.unary(v, d[0], dd[0]),
            (true, false) => o.unary(v, d[1], dd[2]),
            (false, false) => {
                let i = push(Node {
                    a: self.i,
                    b: o.i,
                    c: NONE,
                    da: d[0],
                    db: d[1],
                    daa: dd[0],
                    dab: dd[1],
                    dbb: dd[2],
                });
                TVar { v, i }
            }
        }
    }

    /// `self + phi(a, b)` as one node, `phi` with value `v` and partials `d`, `dd` (`b`
    /// absent for a unary `phi`).
    #[inline]
    pub(crate) fn accumulate(
        &self,
        a: &TVar,
        b: Option<&TVar>,
        v: f64,
        d: [f64; 2],
        dd: [f64; 3],
    ) -> TVar {
        let total = self.v + v;
        let b_var = b.filter(|b| b.i != NONE);
        let phi = match (a.i != NONE, b_var) {
            (false, None) => return self.shifted(total),
            _ if self.i == NONE => {
                let phi = match b {
                    Some(b) => a.binary(b, v, d, dd),
                    None => a.unary(v, d[0], dd[0]),
                };
                return phi.shifted(total);
            }
            (true, None) => (a.i, NONE, d[0], 0.0, dd[0], 0.0, 0.0),
            (false, Some(b)) => (b.i, NONE, d[1], 0.0, dd[2], 0.0, 0.0),
            (true, Some(b)) => (a.i, b.i, d[0], d[1], dd[0], dd[1], dd[2]),
        };
        let i = push(Node {
            a: phi.0,
            b: phi.1,
            c: self.i,
            da: phi.2,
            db: phi.3,
            daa: phi.4,
            dab: phi.5,
            dbb: phi.6,
        });
        TVar { v: total, i }
    }

    /// The same derivatives with another value (`x + c` for a constant `c`).
    #[inline]
    pub(crate) fn shifted(&self, v: f64) -> TVar {
        TVar { v, i: self.i }
    }
}

/// Gradient and dense Hessian of a weighted sum of a recording's outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct SecondOrder {
    /// Number of inputs `n`.
    pub n: usize,
    /// Gradient (length `n`).
    pub gradient: Vec<f64>,
    /// Hessian, row-major `n x n` (symmetric up to round-off).
    pub hessian: Vec<f64>,
}

impl Recording {
    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Number of recorded operations (inputs included).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Gradient and Hessian of `sum_k w_k y_k` for `(y_k, w_k)` in `outputs` with respect to
    /// the inputs. Constant outputs contribute nothing.
    pub fn hessian(&self, outputs: &[(TVar, f64)]) -> SecondOrder {
        self.second_order::<f64>(outputs, Kernel::best())
    }

    /// [`Recording::hessian`] with the second-order sweeps in single precision (`f32`
    /// tangents, adjoint tangents and partial derivatives; the gradient stays `f64`): the
    /// sweeps are memory-bound, and in half the bytes they took 1.2-1.5x less time on the
    /// examples' intervals (docs/benchmarks.md, stop 49), each entry within about `1e-5`
    /// of the Hessian's largest. Where an entry comes out non-finite (beyond `f32`'s
    /// range), the whole Hessian is swept again in `f64`.
    pub fn hessian_single(&self, outputs: &[(TVar, f64)]) -> SecondOrder {
        let so = self.second_order::<f32>(outputs, Kernel::best());
        if so.hessian.iter().all(|h| h.is_finite()) {
            so
        } else {
            self.hessian(outputs)
        }
    }

    /// [`Recording::hessian`] in the float `F`, with the sweep kernel `kernel`.
    fn second_order<F: SweepFloat>(&self, outputs: &[(TVar, f64)], kernel: Kernel) -> SecondOrder {
        let (n, len) = (self.inputs, self.nodes.len());
        let mut adj = vec![0.0; len];
        for (y, w) in outputs {
            if y.i != NONE {
                adj[y.i as usize] += w;
            }
        }
        for k in (n..len).rev() {
            let s = adj[k];
            if s == 0.0 {
                continue;
            }
            let nd = &self.nodes[k];
            adj[nd.a as usize] += nd.da * s;
            if nd.b != NONE {
                adj[nd.b as usize] += nd.db * s;
            }
            if nd.c != NONE {
                adj[nd.c as usize] += s;
            }
        }
        let program = Program::<F>::new(self, outputs, &adj);
        let mut hessian = vec![0.0; n * n];
        let mut sweeps = program.buffers();
        let (tan, bar) = (&mut sweeps.tan, &mut sweeps.bar);
        for j0 in (0..n).step_by(LANES) {
            program.block(j0, tan, bar, kernel);
            // Rows from `j0` on are exact (see `Program::block`); the others come by symmetry.
            for (i, b) in bar.iter().enumerate().take(n).skip(j0) {
                for (l, v) in b.iter().enumerate() {
                    if j0 + l < n {
                        hessian[i * n + j0 + l] = v.to_f64();
                    }
                }
            }
            // The block's terms write into every input's adjoint tangent, rows before `j0` too.
            bar[..n].fill([F::default(); LANES]);
        }
        sweeps.give_back();
        for i in 0..n {
            for j in i + 1..n {
                hessian[i * n + j] = hessian[j * n + i];
            }
        }
        SecondOrder {
            n,
            gradient: adj[..n].to_vec(),
            hessian,
        }
    }
}

impl Recording {
    /// Hands the tape's buffer back to this thread for the next recording.
    pub fn recycle(self) {
        let nodes = self.nodes;
        SPARE.with(|s| {
            let mut s = s.borrow_mut();
            if s.capacity() < nodes.capacity() {
                *s = nodes;
            }
        });
    }
}

impl Scalar for TVar {
    #[inline]
    fn from_f64(v: f64) -> Self {
        TVar::constant(v)
    }
    #[inline]
    fn re(&self) -> f64 {
        self.v
    }
    #[inline]
    fn sqrt(&self) -> Self {
        let r = self.v.sqrt();
        self.unary(r, 0.5 / r, -0.25 / (r * self.v))
    }
    #[inline]
    fn sin(&self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.unary(s, c, -s)
    }
    #[inline]
    fn cos(&self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.unary(c, -s, -c)
    }
    #[inline]
    fn sin_cos(&self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.unary(s, c, -s), self.unary(c, -s, -c))
    }
    #[inline]
    fn atan(&self) -> Self {
        let x = self.v;
        let d = 1.0 / (1.0 + x * x);
        self.unary(x.atan(), d, -2.0 * x * d * d)
    }
    #[inline]
    fn atan2(&self, x: &Self) -> Self {
        // atan2(y, x): d/dy = x / r2, d/dx = -y / r2; second derivatives from those.
        let (y, xv) = (self.v, x.v);
        let r2 = y * y + xv * xv;
        let r4 = r2 * r2;
        self.binary(
            x,
            y.atan2(xv),
            [xv / r2, -y / r2],
            [
                -2.0 * xv * y / r4,
                (y * y - xv * xv) / r4,
                2.0 * xv * y / r4,
            ],
        )
    }
    #[inline]
    fn exp(&self) -> Self {
        let e = self.v.exp();
        self.unary(e, e, e)
    }
    #[inline]
    fn ln(&self) -> Self {
        let x = self.v;
        self.unary(x.ln(), 1.0 / x, -1.0 / (x * x))
    }
    #[inline]
    fn powi(&self, n: i32) -> Self {
        match n {
            0 => TVar::constant(1.0),
            1 => *self,
            _ => {
                let x = self.v;
                let nf = f64::from(n);
                self.unary(
                    x.powi(n),
                    nf * x.powi(n - 1),
                    nf * (nf - 1.0) * x.powi(n - 2),
                )
            }
        }
    }
    #[inline]
    fn sq(&self) -> Self {
        let x = self.v;
        self.unary(x * x, 2.0 * x, 2.0)
    }
    #[inline]
    fn mul_ref(&self, rhs: &Self) -> Self {
        *self * *rhs
    }
    #[inline]
    fn add_mul_assign(&mut self, a: &Self, b: &Self) {
        *self = self.accumulate(a, Some(b), a.v * b.v, [b.v, a.v], [0.0, 1.0, 0.0]);
    }
    #[inline]
    fn sub_mul_assign(&mut self, a: &Self, b: &Self) {
        *self = self.accumulate(a, Some(b), -a.v * b.v, [-b.v, -a.v], [0.0, -1.0, 0.0]);
    }
    #[inline]
    fn add_scaled_assign(&mut self, a: &Self, k: f64) {
        *self = self.accumulate(a, None, a.v * k, [k, 0.0], [0.0; 3]);
    }
    #[inline]
    fn add_assign_ref(&mut self, a: &Self) {
        *self += *a;
    }
}
