//! How an interval's local parameters are numbered inside the [`WinDual`] gradients of its
//! evaluation (the plan keeps one per interval, the evaluation seeds and reads with it).

use mcmotion_core::dual::DofOrder;
use mcmotion_core::WinDual;

/// Numbering of an interval's local parameters inside [`WinDual`] gradients: the duration,
/// the base dofs' control points, the betas, the trunk joints' points and the separating
/// planes form the dense head (the planes last, so only clearance rows carry them); the
/// limbs' joints follow in depth-first order, so a body's gradients span the head and its own
/// chain only (see [`DofOrder`]). `local` below is the natural order `4 d + s`, `4 nv`, the
/// betas, then the planes' variables.
#[derive(Clone, Debug)]
pub(crate) struct Seeding {
    /// Internal index of control point 0 of each dof.
    pub(super) dof: Vec<usize>,
    /// Internal index of beta 0.
    pub(super) beta: usize,
    /// Internal index of the first plane variable.
    pub(super) plane: usize,
    /// Number of parameters.
    pub(super) n: usize,
    /// Head length.
    pub(super) head: usize,
    /// Natural index of each internal index.
    natural: Vec<usize>,
}

impl Seeding {
    pub(crate) fn new(model: &mcmotion_core::Model, nbetas: usize, nplanes: usize) -> Seeding {
        let nv = model.nv();
        let order = DofOrder::new(model);
        let np = 6 * nplanes;
        let n = 4 * nv + 1 + nbetas + np;
        let head_dofs = order.head_dofs();
        let mut dof = vec![0; nv];
        for (p, &d) in order.order.iter().enumerate() {
            let after = if p < order.base { 0 } else { nbetas };
            dof[d] = 1 + 4 * p + after + if p < head_dofs { 0 } else { np };
        }
        let beta = 1 + 4 * order.base;
        let plane = 1 + nbetas + 4 * head_dofs;
        let mut natural = vec![0; n];
        natural[0] = 4 * nv;
        for (d, &i) in dof.iter().enumerate() {
            for s in 0..4 {
                natural[i + s] = 4 * d + s;
            }
        }
        for b in 0..nbetas {
            natural[beta + b] = 4 * nv + 1 + b;
        }
        for i in 0..np {
            natural[plane + i] = 4 * nv + 1 + nbetas + i;
        }
        Seeding {
            dof,
            beta,
            plane,
            n,
            head: plane + np,
            natural,
        }
    }

    /// The gradient of `v` in natural order into `local` (length `n`).
    pub(super) fn local_gradient(&self, v: &WinDual, local: &mut [f64]) {
        local.fill(0.0);
        v.for_each_entry(|i, g| local[self.natural[i]] = g);
    }
}
