//! The program's rows, declared from the resolved problem before anything is evaluated: what
//! every family yields on an interval, in evaluation order (the control-point rows are
//! [`super::limit_structure`]). The plan is built from these; `tests/nlp_structure.rs` checks them against an evaluation of
//! every test spec.

use super::{
    contact_specs, continuous_specs, discrete_specs, enclosure_rows, instant_specs, plane_specs,
    RowInfo,
};
use crate::layout::Layout;
use crate::problem::Resolved;

/// The rows of interval `k` of phase `j`: the continuous families' enclosure rows, the
/// contact rows, the discrete rows and the friction rows of a stance change at the phase's
/// start (first interval) and end (last), then the norm rows of the interval's separating
/// planes.
pub fn interval_structure(r: &Resolved, layout: &Layout, j: usize, k: usize) -> Vec<RowInfo> {
    let (mode, order) = (r.options.enclosure, r.options.order);
    let mut out: Vec<RowInfo> = continuous_specs(r, j)
        .iter()
        .flat_map(|c| enclosure_rows(mode, order, c, (j, k)))
        .collect();
    out.extend(contact_specs(r, layout, j, k));
    if k == 0 {
        out.extend(discrete_specs(r, j, k, false));
        out.extend(instant_specs(r, j, k, false));
    }
    if k + 1 == layout.spans[j] {
        out.extend(discrete_specs(r, j, k, true));
        out.extend(instant_specs(r, j, k, true));
    }
    out.extend(plane_specs(r, j, k));
    out
}
