//! Contact geometry (paper Eq. 3-5): the pose of the contact frame in the surface frame, as
//! x, y, z and ZYX Euler angles. A fixed component has Taylor coefficients `0..=Ne` of
//! `X_k(t) - X^e_k` equal to zero on every interval of the phase; a floating component has
//! coefficient 0 equal to the stance's shared variable (so the contact does not drift between
//! intervals) and coefficients `1..=Ne` zero.

use super::Family;
use crate::interval::quantities::Quantities;
use crate::layout::Layout;
use crate::problem::{Component, Resolved};
use mcmotion_core::{Jet, Scalar};

/// One equality row: `value - x[floating] = 0` (or `value = 0` without a floating variable).
#[derive(Clone, Debug)]
pub struct ContactRow<S> {
    /// Fixed or floating.
    pub family: Family,
    /// `slot * 6 + component`.
    pub item: usize,
    /// Taylor coefficient index.
    pub index: usize,
    /// The coefficient (minus the fixed target for coefficient 0).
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
    out: &mut Vec<ContactRow<S>>,
) {
    let ne = r.options.ne;
    for (slot, &c) in r.phase_contacts[j].iter().enumerate() {
        let stance = r.stance_of[j][slot];
        for (k, comp) in r.contacts[c].target.iter().enumerate() {
            let pose = &q.contact_pose[slot][k];
            for i in 0..=ne {
                let mut value = pose.coeff(i).clone();
                let (family, floating) = match *comp {
                    Component::Fixed(v) => {
                        if i == 0 {
                            value -= v;
                        }
                        (Family::ContactGeometry, None)
                    }
                    Component::Floating { .. } => {
                        (Family::FloatingContact, if i == 0 { layout.floating[stance][k] } else { None })
                    }
                };
                out.push(ContactRow { family, item: slot * 6 + k, index: i, value, floating });
            }
        }
    }
}
