//! Contact geometry (paper Eq. 3-5): the pose of the contact frame in the surface frame, as
//! x, y, z and ZYX Euler angles. A fixed component has Taylor coefficients `0..=Ne` of
//! `X_k(t) - X^e_k` equal to zero on every interval of the phase; a floating component has
//! coefficient 0 equal to the stance's shared variable (so the contact does not drift between
//! intervals) and coefficients `1..=Ne` zero.
//!
//! Rows are `a_i w^i` (the coefficient's contribution over the half-width `w`, in metres or
//! radians) within `+-Options::contact_tolerance`. Exact equalities (tolerance 0) are the
//! paper's form, but the equalities of consecutive intervals are linearly dependent (each
//! pose component is locally a spline with `n + 3` coefficients, constrained at `(Ne + 1) n`
//! points) and for multi-contact stances they outnumber the variables, which Ipopt rejects
//! as having too few degrees of freedom; a small band keeps the problem regular, and the
//! verifier reports the resulting drift.

use super::{Family, Row, RowInfo};
use crate::interval::quantities::Quantities;
use crate::layout::Layout;
use crate::problem::{Component, Resolved};
use mcmotion_core::{Jet, Scalar};

/// The declared rows of phase `j`'s contacts on interval `k`, in evaluation order: per slot,
/// per pose component, coefficients `0..=Ne`; item `slot * 6 + component`, index the
/// coefficient; coefficient 0 of a floating component subtracts the stance's variable.
pub fn contact_specs(r: &Resolved, layout: &Layout, j: usize, k: usize) -> Vec<RowInfo> {
    let tol = r.options.contact_tolerance;
    let mut out = Vec::new();
    for (slot, &c) in r.phase_contacts[j].iter().enumerate() {
        let stance = r.stance_of[j][slot];
        for (comp, target) in r.contacts[c].target.iter().enumerate() {
            for index in 0..=r.options.ne {
                let (family, subtract) = match target {
                    Component::Fixed(_) => (Family::ContactGeometry, None),
                    Component::Floating { .. } => (
                        Family::FloatingContact,
                        layout.floating[stance][comp].filter(|_| index == 0),
                    ),
                };
                out.push(RowInfo {
                    family,
                    phase: j,
                    interval: Some(k),
                    item: slot * 6 + comp,
                    index,
                    lower: -tol,
                    upper: tol,
                    subtract,
                });
            }
        }
    }
    out
}

/// Appends the contact rows of interval `k` of phase `j` ([`contact_specs`]): `a_i w^i`, minus
/// the fixed target for coefficient 0 of a fixed component.
pub fn contact_rows<S: Scalar, const K: usize>(
    r: &Resolved,
    layout: &Layout,
    (j, k): (usize, usize),
    q: &Quantities<Jet<S, K>>,
    w: &S,
    out: &mut Vec<Row<S>>,
) {
    let mut wi = Vec::with_capacity(r.options.ne + 1);
    wi.push(S::one());
    for i in 1..=r.options.ne {
        wi.push(wi[i - 1].mul_ref(w));
    }
    for info in contact_specs(r, layout, j, k) {
        let (slot, comp, i) = (info.item / 6, info.item % 6, info.index);
        let mut value = q.contact_pose[slot][comp].coeff(i).mul_ref(&wi[i]);
        if let (Component::Fixed(v), 0) = (r.contacts[r.phase_contacts[j][slot]].target[comp], i) {
            value -= v;
        }
        out.push(Row { info, value });
    }
}
