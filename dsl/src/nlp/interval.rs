//! One interval, generic over the scalar `S` under the jets: `S = f64` gives values, `S` a
//! dual gives the exact gradient of every row with respect to the interval's local
//! parameters (4 control points per dof, the phase duration, the phase's betas, the interval's
//! separating planes).

use crate::constraints::{
    contact_rows, continuous, discrete_rows, enclosed, instant_rows, plane_rows, BoxMeasure, Row,
};
use crate::interval::cost::interval_cost;
use crate::interval::presence::fraction_series;
use crate::interval::quantities::{quantities, EvalFailure};
use crate::layout::Layout;
use crate::problem::Resolved;
use mcmotion_core::bspline::{span_poly_centred, SpanMatrix, SpanPoly};
use mcmotion_core::{Jet, Scalar};

/// The local parameters of one interval.
#[derive(Clone, Debug)]
pub struct IntervalInput<S> {
    /// The four active control points of every dof.
    pub ctrl: Vec<[S; 4]>,
    /// The phase duration.
    pub duration: S,
    /// Force-distribution weight of each active contact.
    pub betas: Vec<S>,
    /// The separating planes `[n+; n-]` of the interval, in the order of
    /// `Clearances::planes_in` (see `Layout::planes`).
    pub planes: Vec<[S; 6]>,
}

/// The rows and cost of one interval.
#[derive(Clone, Debug)]
pub struct IntervalRows<S> {
    /// Rows in the order [`crate::constraints::structure::interval_structure`] declares them
    /// (a floating contact's variable not yet subtracted: see [`RowInfo::subtract`]).
    ///
    /// [`RowInfo::subtract`]: crate::constraints::RowInfo::subtract
    pub rows: Vec<Row<S>>,
    /// Cost contribution of the interval.
    pub cost: S,
}

/// The motion of one interval as series in `s = t - t_mid`, `s in [-w, w]`: q, q', q'' of
/// every dof as order-`K` jets, and each dof's span polynomial.
pub struct IntervalMotion<S, const K: usize> {
    /// Half the interval's length.
    pub w: S,
    /// Positions.
    pub q: Vec<Jet<S, K>>,
    /// Velocities.
    pub qd: Vec<Jet<S, K>>,
    /// Accelerations.
    pub qdd: Vec<Jet<S, K>>,
    /// The cubic span polynomials.
    pub polys: Vec<SpanPoly<S>>,
}

/// The [`IntervalMotion`] of an interval of a phase of `n` intervals from its local
/// parameters; `span` is the interval's centred basis matrix.
pub fn interval_motion<S: Scalar, const K: usize>(
    n: usize,
    span: &SpanMatrix,
    input: &IntervalInput<S>,
) -> IntervalMotion<S, K> {
    let nv = input.ctrl.len();
    let h = input.duration.clone() / n as f64;
    let mut q = Vec::with_capacity(nv);
    let mut qd = Vec::with_capacity(nv);
    let mut qdd = Vec::with_capacity(nv);
    let mut polys = Vec::with_capacity(nv);
    for d in 0..nv {
        let p = span_poly_centred(span, &input.ctrl[d], &h);
        q.push(Jet::<S, K>::from_fn(|i| {
            p.q.get(i).cloned().unwrap_or_else(S::zero)
        }));
        qd.push(Jet::<S, K>::from_fn(|i| {
            p.dq.get(i).cloned().unwrap_or_else(S::zero)
        }));
        qdd.push(Jet::<S, K>::from_fn(|i| {
            p.ddq.get(i).cloned().unwrap_or_else(S::zero)
        }));
        polys.push(p);
    }
    IntervalMotion {
        w: h * 0.5,
        q,
        qd,
        qdd,
        polys,
    }
}

/// Evaluates span `k` of phase `j` with Taylor order `K`. `span` is the span's centred basis
/// matrix.
pub fn evaluate<S: Scalar, const K: usize>(
    r: &Resolved,
    layout: &Layout,
    j: usize,
    k: usize,
    span: &SpanMatrix,
    input: &IntervalInput<S>,
) -> Result<IntervalRows<S>, EvalFailure> {
    let n = layout.spans[j];
    let IntervalMotion {
        w,
        q,
        qd,
        qdd,
        polys,
    } = interval_motion::<S, K>(n, span, input);
    let h = w.clone() * 2.0;
    let jerk: Vec<S> = polys.iter().map(|p| p.jerk()).collect();
    let betas: Vec<Jet<S, K>> = input
        .betas
        .iter()
        .map(|b| Jet::constant(b.clone()))
        .collect();
    let fraction = fraction_series::<S, K>(k, n, &input.duration);
    let qty = quantities(r, j, &q, &qd, &qdd, &betas, &fraction)?;
    let planes: Vec<[Jet<S, K>; 6]> = input
        .planes
        .iter()
        .map(|p| p.clone().map(Jet::constant))
        .collect();

    let mut rows = Vec::new();
    for (i, c) in continuous(r, j, &qty, BoxMeasure::Planes(&planes))
        .into_iter()
        .enumerate()
    {
        let floor = r.margin_floor(j, k, i);
        enclosed(r.options.enclosure, &c, &w, (j, k), floor, &mut rows);
    }
    contact_rows(r, layout, (j, k), &qty, &w, &mut rows);
    for (at_end, s) in [(false, -w.clone()), (true, w.clone())] {
        if (!at_end && k == 0) || (at_end && k + 1 == n) {
            let qs: Vec<S> = polys.iter().map(|p| p.value(&s)).collect();
            let qds: Vec<S> = polys.iter().map(|p| p.velocity(&s)).collect();
            discrete_rows(r, (j, k), at_end, &qs, &qds, &mut rows);
            if crate::constraints::stance_changes(r, j, at_end) {
                let qdds: Vec<S> = polys.iter().map(|p| p.acceleration(&s)).collect();
                let end = S::from_f64(if at_end { 1.0 } else { 0.0 });
                let at = quantities(r, j, &qs, &qds, &qdds, &input.betas, &end)?;
                instant_rows(r, (j, k), at_end, &at, &mut rows);
            }
        }
    }
    plane_rows(r, (j, k), &input.planes, &mut rows);
    let cost = interval_cost(r, &h, &w, &qty.tau, &jerk);
    Ok(IntervalRows { rows, cost })
}
