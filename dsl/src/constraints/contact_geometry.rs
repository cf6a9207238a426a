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

use super::Family;
use crate::interval::quantities::Quantities;
use crate::layout::Layout;
use crate::problem::{Component, Resolved};
use mcmotion_core::{Jet, Scalar};

/// One row: `value - x[floating]` (or `value` without a floating variable) within the contact
/// tolerance.
#[derive(Clone, Debug)]
pub struct ContactRow<S> {
    /// Fixed or floating.
    pub family: Family,
    /// `slot * 6 + component`.
    pub item: usize,
    /// Taylor coefficient index.
    pub index: usize,
    /// `a_i w^i` (for coefficient 0: minus the fixed target).
    pub value: S,
    /// The floating variable subtracted from coefficient 0.
    pub floating: Option<usize>,
}

/// Appends the contact rows of phase `j`.
pub fn contact_rows<S: Scalar, const K: usize>(
    r: &Resolved,
    layout: &Layout,
    j: usize,
    q: &Quantities<Jet<S, K>>,
    w: &S,
    out: &mut Vec<ContactRow<S>>,
) {
    let ne = r.options.ne;
    let mut wi = Vec::with_capacity(ne + 1);
    wi.push(S::one());
    for i in 1..=ne {
        wi.push(wi[i - 1].mul_ref(w));
    }
    for (slot, &c) in r.phase_contacts[j].iter().enumerate() {
        let stance = r.stance_of[j][slot];
        for (k, comp) in r.contacts[c].target.iter().enumerate() {
            let pose = &q.contact_pose[slot][k];
            for (i, wpow) in wi.iter().enumerate() {
                let mut value = pose.coeff(i).mul_ref(wpow);
                let (family, floating) = match *comp {
                    Component::Fixed(v) => {
                        if i == 0 {
                            value -= v;
                        }
                        (Family::ContactGeometry, None)
                    }
                    Component::Floating { .. } => (
                        Family::FloatingContact,
                        if i == 0 {
                            layout.floating[stance][k]
                        } else {
                            None
                        },
                    ),
                };
                out.push(ContactRow {
                    family,
                    item: slot * 6 + k,
                    index: i,
                    value,
                    floating,
                });
            }
        }
    }
}
