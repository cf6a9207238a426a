//! One interval, generic over the scalar `S` under the jets: `S = f64` gives values, `S` a
//! dual gives the exact gradient of every row with respect to the interval's local
//! parameters (4 control points per dof, the phase duration, the phase's betas).

use super::quantities::{quantities, EvalFailure};
use crate::constraints::{contact_rows, continuous, discrete_rows, enclosed, Family, RowInfo};
use crate::layout::Layout;
use crate::problem::Resolved;
use mcmotion_core::bspline::{span_poly_centred, SpanMatrix};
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
}

/// The rows and cost of one interval.
#[derive(Clone, Debug)]
pub struct IntervalRows<S> {
    /// Row values (a floating contact's variable not yet subtracted: see `floating`).
    pub values: Vec<S>,
    /// Origin and bounds of each row.
    pub info: Vec<RowInfo>,
    /// `(row, variable)`: rows from which the variable `x[variable]` is to be subtracted.
    pub floating: Vec<(usize, usize)>,
    /// Cost contribution of the interval.
    pub cost: S,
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
    let nv = r.model.nv();
    let n = layout.spans[j];
    let h = input.duration.clone() / n as f64;
    let w = h.clone() * 0.5;
    let mut q = Vec::with_capacity(nv);
    let mut qd = Vec::with_capacity(nv);
    let mut qdd = Vec::with_capacity(nv);
    let mut jerk = Vec::with_capacity(nv);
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
        jerk.push(p.jerk());
        polys.push(p);
    }
    let betas: Vec<Jet<S, K>> = input
        .betas
        .iter()
        .map(|b| Jet::constant(b.clone()))
        .collect();
    let qty = quantities(r, j, &q, &qd, &qdd, &betas)?;

    let mut values = Vec::new();
    let mut info = Vec::new();
    let mut floating = Vec::new();
    let row = |family, item, index, lower, upper| RowInfo {
        family,
        phase: j,
        interval: Some(k),
        item,
        index,
        lower,
        upper,
    };
    let mut enc = Vec::new();
    for c in continuous(r, j, &qty) {
        enc.clear();
        enclosed(r.options.enclosure, &c, &w, &mut enc);
        for (index, (v, lo, hi)) in enc.drain(..).enumerate() {
            values.push(v);
            info.push(row(c.family, c.item, index, lo, hi));
        }
    }
    let mut crows = Vec::new();
    contact_rows(r, layout, j, &qty, &w, &mut crows);
    for c in crows {
        if let Some(var) = c.floating {
            floating.push((values.len(), var));
        }
        values.push(c.value);
        let tol = r.options.contact_tolerance;
        info.push(row(c.family, c.item, c.index, -tol, tol));
    }
    let mut drows = Vec::new();
    for (at_end, s) in [(false, -w.clone()), (true, w.clone())] {
        if (!at_end && k == 0) || (at_end && k + 1 == n) {
            let qs: Vec<S> = polys.iter().map(|p| p.value(&s)).collect();
            let qds: Vec<S> = polys.iter().map(|p| p.velocity(&s)).collect();
            discrete_rows(r, j, at_end, &qs, &qds, &mut drows);
        }
    }
    for (v, lo, hi, item, index) in drows {
        values.push(v);
        info.push(row(Family::Discrete, item, index, lo, hi));
    }

    // Cost (Eq. 15): a h + b sum_joints int Gamma^2 + c sum_dofs int jerk^2 over [-w, w].
    let cw = r.options.cost;
    let base = r.model.base.ndof();
    let mut cost = h * cw.a;
    if cw.b != 0.0 {
        for t in &qty.tau[base..] {
            cost.add_scaled_assign(&t.integral_of_square(&w), cw.b);
        }
    }
    if cw.c != 0.0 {
        let two_w = w.clone() * 2.0;
        for jk in &jerk {
            cost.add_scaled_assign(&jk.sq().mul_ref(&two_w), cw.c);
        }
    }
    Ok(IntervalRows {
        values,
        info,
        floating,
        cost,
    })
}
