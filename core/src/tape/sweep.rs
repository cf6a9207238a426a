//! The second-order sweeps of [`Recording::hessian`](super::Recording::hessian), run on a
//! compact program built once per call from the recorded nodes, in `f64` or `f32`
//! ([`SweepFloat`]: the float of the tangents, adjoint tangents and partials; the
//! first-order adjoints stay `f64`).
//!
//! Most of a tape is accumulation chains: `acc += a * b` over the terms of a jet product or
//! a matrix row records one node per term, each passing the previous one through as its
//! accumulator (measured on `table_lean`'s intervals: 47 % of the nodes are such links, 63 %
//! are products). A link used only by the next one needs no tangent and no adjoint tangent
//! of its own: the chain's tangent is carried in registers and its adjoint tangent is the
//! same for every link (the accumulator's derivative is 1). So the program stores one
//! *chain* per visible node, with its terms in order, and tangent storage only for visible
//! nodes. The sweeps are memory-bound (about 13 MB of tape and tangents per interval for a
//! 36-dof humanoid, more than the cache holds); halving what they touch is what pays.
//!
//! Within a chain the sweeps decide only once whether it depends on the input block; its
//! terms then run without a branch, an operand outside the block (or a missing one)
//! reading a zero tangent. Side by side on the criterion bench (hrp2c, 3 x 10 intervals)
//! that took the Hessian from 329 to 243 ms on one thread and from 248 to 168 ms on two,
//! 2.3x one evaluation of the rows and their Jacobian (104 and 73 ms) where it was 3.1x and
//! 3.5x: the per-operand liveness tests were data-dependent branches that cost more than the
//! multiply-adds they saved. A term adds its zero contributions where the node-by-node
//! sweep skipped them, so the two agree to rounding, not bit for bit.

use super::{Node, Recording, TVar, LANES, NONE};
use std::cell::RefCell;
use std::ops::{Add, AddAssign, Mul};

thread_local! {
    /// The sweeps' buffers of the last call on this thread, adjoint tangents all zero.
    static SWEEPS_F64: RefCell<Sweeps<f64>> = const {
        RefCell::new(Sweeps { tan: Vec::new(), bar: Vec::new() })
    };
    /// The same for the single-precision sweeps.
    static SWEEPS_F32: RefCell<Sweeps<f32>> = const {
        RefCell::new(Sweeps { tan: Vec::new(), bar: Vec::new() })
    };
}

/// The float the second-order sweeps run in: `f64`, or `f32`, whose tangents and program
/// take half the memory the memory-bound sweeps stream through.
pub(crate) trait SweepFloat:
    Copy + Default + Add<Output = Self> + Mul<Output = Self> + AddAssign + 'static
{
    /// `v` rounded to this float.
    fn of(v: f64) -> Self;
    /// This value as an `f64`.
    fn to_f64(self) -> f64;
    /// Runs `f` on this thread's buffers of this float.
    fn with_buffers<R>(f: impl FnOnce(&RefCell<Sweeps<Self>>) -> R) -> R;
}

impl SweepFloat for f64 {
    fn of(v: f64) -> f64 {
        v
    }
    fn to_f64(self) -> f64 {
        self
    }
    fn with_buffers<R>(f: impl FnOnce(&RefCell<Sweeps<f64>>) -> R) -> R {
        SWEEPS_F64.with(f)
    }
}

impl SweepFloat for f32 {
    fn of(v: f64) -> f32 {
        v as f32
    }
    fn to_f64(self) -> f64 {
        self as f64
    }
    fn with_buffers<R>(f: impl FnOnce(&RefCell<Sweeps<f32>>) -> R) -> R {
        SWEEPS_F32.with(f)
    }
}

/// The tangents and adjoint tangents of one call's sweeps.
#[derive(Default)]
pub(crate) struct Sweeps<F> {
    pub(super) tan: Vec<[F; LANES]>,
    pub(super) bar: Vec<[F; LANES]>,
}

impl<F: SweepFloat> Sweeps<F> {
    /// Hands the buffers back to this thread, the adjoint tangents cleared: the sweeps
    /// zero every slot's as they read it and the caller the inputs', which leaves the sink.
    pub(super) fn give_back(mut self) {
        if let Some(sink) = self.bar.last_mut() {
            *sink = [F::default(); LANES];
        }
        F::with_buffers(|s| *s.borrow_mut() = self);
    }
}

/// Which compiled copy of the sweep kernel runs ([`Program::block`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kernel {
    /// Plain code, any CPU.
    Portable,
    /// x86-64 with AVX2.
    Avx2,
    /// x86-64 with AVX-512F.
    Avx512,
}

impl Kernel {
    /// Every kernel, widest first.
    pub(crate) const ALL: [Kernel; 3] = [Kernel::Avx512, Kernel::Avx2, Kernel::Portable];

    /// Whether this CPU runs the kernel (checked at run time).
    pub(crate) fn runs(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            match self {
                Kernel::Avx512 => std::is_x86_feature_detected!("avx512f"),
                Kernel::Avx2 => std::is_x86_feature_detected!("avx2"),
                Kernel::Portable => true,
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            self == Kernel::Portable
        }
    }

    /// The widest kernel this CPU runs.
    pub(crate) fn best() -> Kernel {
        Kernel::ALL
            .into_iter()
            .find(|k| k.runs())
            .unwrap_or(Kernel::Portable)
    }
}

/// One term `phi(a, b)` of a chain, with `phi`'s first derivatives and where its second
/// derivatives are (`curv`: their entry in the table, whose first three are those of a
/// linear term, of `a b` and of `-a b`).
#[derive(Clone, Copy, Debug)]
struct Term<F> {
    a: u32,
    b: u32,
    curv: u32,
    da: F,
    db: F,
}

/// A visible node: `acc + sum of terms[start..end]`, its slot and its adjoint.
#[derive(Clone, Copy, Debug)]
struct Chain<F> {
    out: u32,
    acc: u32,
    start: u32,
    end: u32,
    adj: F,
}

/// How a slot's dependence on the input blocks is stored.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Deps {
    /// Bit `b`: depends on an input of block `b` (at most 64 blocks).
    Mask,
    /// `lo | hi << 32`: the lowest and highest block (beyond 64 blocks).
    Range,
}

/// The needed part of a recording as chains over slots (inputs first, then one slot per
/// visible node).
pub(super) struct Program<F> {
    inputs: usize,
    slots: usize,
    chains: Vec<Chain<F>>,
    terms: Vec<Term<F>>,
    /// Second derivatives `[phi_aa, phi_ab, phi_bb]`: linear, `a b`, `-a b`, then those of
    /// the terms that are none of these.
    table: Vec<[F; 3]>,
    kind: Deps,
    deps: Vec<u64>,
}

impl<F: SweepFloat> Program<F> {
    /// The program of the nodes that some output with a non-zero weight depends on; `adj`
    /// holds every node's first-order adjoint.
    // Why long: one pass that finds the needed nodes, one that counts their uses, one that
    // groups them into chains and numbers the slots; each needs the one before.
    pub(super) fn new(rec: &Recording, outputs: &[(TVar, f64)], adj: &[f64]) -> Program<F> {
        let (n, len) = (rec.inputs, rec.nodes.len());
        let mut uses = vec![0u32; len];
        for (y, w) in outputs {
            if y.i != NONE && *w != 0.0 {
                uses[y.i as usize] += 1;
            }
        }
        // Uses by needed nodes only: a node is needed when something needed uses it.
        for k in (n..len).rev() {
            if uses[k] > 0 {
                let nd = &rec.nodes[k];
                for o in [nd.a, nd.b, nd.c] {
                    if o != NONE {
                        uses[o as usize] += 1;
                    }
                }
            }
        }
        let blocks = n.div_ceil(LANES);
        let kind = if blocks <= 64 {
            Deps::Mask
        } else {
            Deps::Range
        };
        let mut slot = vec![NONE; len];
        let mut deps: Vec<u64> = (0..n)
            .map(|i| match kind {
                Deps::Mask => 1 << (i / LANES),
                Deps::Range => ((i / LANES) as u64) * (1 + (1 << 32)),
            })
            .collect();
        for (k, s) in slot.iter_mut().enumerate().take(n) {
            *s = k as u32;
        }
        let join = |x: u64, y: u64| match kind {
            Deps::Mask => x | y,
            Deps::Range => (x & 0xffff_ffff).min(y & 0xffff_ffff) | (x >> 32).max(y >> 32) << 32,
        };
        let mut p = Program {
            inputs: n,
            slots: n,
            chains: Vec::new(),
            terms: Vec::new(),
            table: [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0]]
                .map(|h| h.map(F::of))
                .to_vec(),
            kind,
            deps: Vec::new(),
        };
        let mut dep: Option<u64> = None;
        let mut acc = NONE;
        let mut start = 0;
        for k in n..len {
            if uses[k] == 0 {
                continue;
            }
            let nd = rec.nodes[k];
            // A link continues the chain when its accumulator is the chain's last node.
            let continues = nd.c != NONE && slot[nd.c as usize] == NONE && uses[nd.c as usize] > 0;
            if !continues {
                acc = if nd.c == NONE {
                    NONE
                } else {
                    slot[nd.c as usize]
                };
                start = p.terms.len() as u32;
                dep = (acc != NONE).then(|| deps[acc as usize]);
            }
            let mut d = dep;
            let mut term = |o: u32| {
                if o == NONE {
                    return NONE;
                }
                let s = slot[o as usize];
                d = Some(d.map_or(deps[s as usize], |x| join(x, deps[s as usize])));
                s
            };
            let (a, b) = (term(nd.a), term(nd.b));
            dep = d;
            let curv = p.curvature(&nd);
            p.terms.push(Term {
                a,
                b,
                curv,
                da: F::of(nd.da),
                db: F::of(nd.db),
            });
            // Used once, by the next needed node as its accumulator: an inner link.
            let next = (k + 1..len).find(|&j| uses[j] > 0);
            let inner = uses[k] == 1 && next.is_some_and(|j| rec.nodes[j].c == k as u32);
            if !inner {
                slot[k] = p.slots as u32;
                p.slots += 1;
                deps.push(dep.expect("a needed node depends on an input"));
                p.chains.push(Chain {
                    out: slot[k],
                    acc,
                    start,
                    end: p.terms.len() as u32,
                    adj: F::of(adj[k]),
                });
            }
        }
        p.deps = deps;
        p
    }

    fn curvature(&mut self, nd: &Node) -> u32 {
        match [nd.daa, nd.dab, nd.dbb] {
            [0.0, 0.0, 0.0] => 0,
            [0.0, 1.0, 0.0] => 1,
            [0.0, -1.0, 0.0] => 2,
            h => {
                self.table.push(h.map(F::of));
                self.table.len() as u32 - 1
            }
        }
    }

    #[inline(always)]
    fn second(&self, curv: u32) -> [F; 3] {
        self.table[curv as usize]
    }

    /// Whether slot `s` depends on block `b`, and whether on any block from `b` on.
    #[inline]
    fn live(&self, s: u32, b: usize) -> (bool, bool) {
        let d = self.deps[s as usize];
        match self.kind {
            Deps::Mask => (d >> b & 1 == 1, d >> b != 0),
            Deps::Range => {
                let (lo, hi) = ((d & 0xffff_ffff) as usize, (d >> 32) as usize);
                (lo <= b && b <= hi, hi >= b)
            }
        }
    }

    /// Tangent and adjoint-tangent buffers of the right size: one entry per slot and one
    /// more, the zero slot (`slots`), which stands for "no operand". Its tangent is never
    /// written, so it stays zero; its adjoint tangent is a sink that is never read.
    ///
    /// They are this thread's from the last call ([`Sweeps::give_back`]): a Hessian of the
    /// Talos walk allocated and zeroed 2.8 MB per interval for them. The forward sweep
    /// writes every tangent before it reads it, except the zero slot's, and the adjoint
    /// tangents are zero between calls, so only what grows, and the zero slot, is cleared.
    pub(super) fn buffers(&self) -> Sweeps<F> {
        let zero = [F::default(); LANES];
        let mut s = F::with_buffers(|s| std::mem::take(&mut *s.borrow_mut()));
        s.tan.resize(self.slots + 1, zero);
        s.bar.resize(self.slots + 1, zero);
        s.tan[self.slots] = zero;
        s
    }

    /// `s`, or the zero slot for "no operand".
    #[inline(always)]
    fn slot(&self, s: u32) -> usize {
        if s == NONE {
            self.slots
        } else {
            s as usize
        }
    }

    /// Forward tangents and reverse adjoint tangents for inputs `j0..j0 + LANES`, leaving
    /// `bar` of the inputs from `j0` on (the block's columns of the Hessian, rows `j0..`).
    ///
    /// The forward sweep writes the tangent of every slot: the chains that do not depend on
    /// the block get zero, so that the terms read their operands without asking whether
    /// they are live (a data-dependent branch per operand cost more than the arithmetic it
    /// saved). Only rows `j0..` of the block's columns are kept (the lower triangle and the
    /// diagonal block), so the reverse sweep skips the chains that depend on inputs before
    /// `j0` alone: what they receive flows only to those inputs. Adjoint tangents are taken
    /// (and so zeroed) as they are read; the caller clears the inputs'.
    ///
    /// On x86-64 the same code is compiled for AVX-512 (16 lanes of `f32`, one register)
    /// and for AVX2 (8); `kernel` says which copy runs ([`Kernel::best`] outside tests). The
    /// lanes are independent and no multiply-add is fused, so every copy gives the same
    /// values bit for bit.
    pub(super) fn block(
        &self,
        j0: usize,
        tan: &mut [[F; LANES]],
        bar: &mut [[F; LANES]],
        kernel: Kernel,
    ) {
        // A kernel the CPU lacks runs the portable copy (never an illegal instruction).
        let kernel = if kernel.runs() {
            kernel
        } else {
            Kernel::Portable
        };
        #[cfg(target_arch = "x86_64")]
        match kernel {
            // SAFETY: `kernel.runs()`: the CPU has the features, checked at run time.
            Kernel::Avx512 => return unsafe { self.block_avx512(j0, tan, bar) },
            // SAFETY: as above.
            Kernel::Avx2 => return unsafe { self.block_avx2(j0, tan, bar) },
            Kernel::Portable => {}
        }
        self.block_generic(j0, tan, bar)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn block_avx2(&self, j0: usize, tan: &mut [[F; LANES]], bar: &mut [[F; LANES]]) {
        self.block_generic(j0, tan, bar)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn block_avx512(&self, j0: usize, tan: &mut [[F; LANES]], bar: &mut [[F; LANES]]) {
        self.block_generic(j0, tan, bar)
    }

    // Why long: the Hessian's inner kernel (a forward tangent sweep and a reverse sweep
    // over one input block); split, its loops would lose the locality it is written for.
    #[inline(always)]
    fn block_generic(&self, j0: usize, tan: &mut [[F; LANES]], bar: &mut [[F; LANES]]) {
        let n = self.inputs;
        let b = j0 / LANES;
        let zero = [F::default(); LANES];
        for (i, t) in tan.iter_mut().enumerate().take(n) {
            *t = zero;
            if (j0..j0 + LANES).contains(&i) {
                t[i - j0] = F::of(1.0);
            }
        }
        for ch in &self.chains {
            let out = ch.out as usize;
            if !self.live(ch.out, b).0 {
                tan[out] = zero;
                continue;
            }
            let mut carry = tan[self.slot(ch.acc)];
            for tm in &self.terms[ch.start as usize..ch.end as usize] {
                let (ta, tb) = (&tan[self.slot(tm.a)], &tan[self.slot(tm.b)]);
                let mut t = zero;
                for l in 0..LANES {
                    t[l] = tm.da * ta[l] + tm.db * tb[l] + carry[l];
                }
                carry = t;
            }
            tan[out] = carry;
        }
        bar[self.slots] = zero;
        for ch in self.chains.iter().rev() {
            let g = std::mem::replace(&mut bar[ch.out as usize], zero);
            if !self.live(ch.out, b).1 {
                continue;
            }
            let s = ch.adj;
            let terms = &self.terms[ch.start as usize..ch.end as usize];
            for (i, tm) in terms.iter().enumerate().rev() {
                if i == 0 {
                    let bc = &mut bar[self.slot(ch.acc)];
                    for l in 0..LANES {
                        bc[l] += g[l];
                    }
                }
                let [haa, hab, hbb] = self.second(tm.curv);
                let (a, bb) = (self.slot(tm.a), self.slot(tm.b));
                let (ta, tb) = (tan[a], tan[bb]);
                {
                    let ba = &mut bar[a];
                    for l in 0..LANES {
                        ba[l] += tm.da * g[l] + s * (haa * ta[l] + hab * tb[l]);
                    }
                }
                let bq = &mut bar[bb];
                for l in 0..LANES {
                    bq[l] += tm.db * g[l] + s * (hab * ta[l] + hbb * tb[l]);
                }
            }
        }
    }
}
