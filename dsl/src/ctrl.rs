//! Control points of every dof in every phase, with their derivatives with respect to the
//! decision vector. Owned control points are variables; the first three of each later phase
//! come from the C2 junction and so depend on the previous phase's last three control points
//! and on both phases' durations.

use crate::layout::Layout;
use mcmotion_core::bspline::{c2_junction, ClampedCubic};
use mcmotion_core::Scalar;
use num_dual::DualDVec64;

/// The structural dependencies of every control point: `deps[dof][phase][i]` is the sorted
/// list of variables it depends on. Computed once per problem.
#[derive(Clone, Debug, PartialEq)]
pub struct CtrlDeps {
    /// Per dof, per phase, per control point.
    pub deps: Vec<Vec<Vec<Vec<usize>>>>,
}

impl CtrlDeps {
    /// Derives the dependencies from the layout.
    pub fn new(layout: &Layout) -> Self {
        let phases = layout.spans.len();
        let deps = (0..layout.nv)
            .map(|d| {
                let mut per_phase: Vec<Vec<Vec<usize>>> = Vec::with_capacity(phases);
                for j in 0..phases {
                    let m = layout.n_ctrl(j);
                    let mut pts = Vec::with_capacity(m);
                    for i in 0..m {
                        let dep = match layout.ctrl_var(j, d, i) {
                            Some(v) => vec![v],
                            None => {
                                let prev = &per_phase[j - 1];
                                let mut u: Vec<usize> =
                                    prev[prev.len() - 3..].iter().flatten().copied().collect();
                                u.extend(layout.duration[j - 1]);
                                u.extend(layout.duration[j]);
                                u.sort_unstable();
                                u.dedup();
                                u
                            }
                        };
                        pts.push(dep);
                    }
                    per_phase.push(pts);
                }
                per_phase
            })
            .collect();
        CtrlDeps { deps }
    }
}

/// Values and derivatives of every control point at one decision vector.
#[derive(Clone, Debug, PartialEq)]
pub struct CtrlValues {
    /// `value[dof][phase][i]`.
    pub value: Vec<Vec<Vec<f64>>>,
    /// `grad[dof][phase][i][k]`: derivative with respect to variable `deps[dof][phase][i][k]`.
    pub grad: Vec<Vec<Vec<Vec<f64>>>>,
    /// Phase durations.
    pub durations: Vec<f64>,
}

/// Duration of every phase at `x`.
pub fn durations(layout: &Layout, fixed: &[f64], x: &[f64]) -> Vec<f64> {
    layout
        .duration
        .iter()
        .zip(fixed)
        .map(|(v, t)| v.map_or(*t, |v| x[v]))
        .collect()
}

/// Evaluates every control point at `x` (`fixed[j]` is phase j's duration when not free).
pub fn evaluate(layout: &Layout, deps: &CtrlDeps, fixed: &[f64], x: &[f64]) -> CtrlValues {
    let phases = layout.spans.len();
    let splines: Vec<ClampedCubic> = layout.spans.iter().map(|&n| ClampedCubic::new(n)).collect();
    let durations = durations(layout, fixed, x);
    let mut value = Vec::with_capacity(layout.nv);
    let mut grad = Vec::with_capacity(layout.nv);
    for d in 0..layout.nv {
        // Duals over this dof's own variables only: a few dozen, so this stays cheap.
        let mut local: Vec<usize> = deps.deps[d].iter().flatten().flatten().copied().collect();
        local.sort_unstable();
        local.dedup();
        let n = local.len();
        let seed = |v: usize| -> DualDVec64 {
            let k = local.binary_search(&v).expect("variable in the dof's set");
            DualDVec64::from_re(x[v]).derivative(n, k)
        };
        let t: Vec<DualDVec64> = (0..phases)
            .map(|j| match layout.duration[j] {
                Some(v) if local.binary_search(&v).is_ok() => seed(v),
                _ => DualDVec64::from_f64(durations[j]),
            })
            .collect();
        let mut pts: Vec<Vec<DualDVec64>> = Vec::with_capacity(phases);
        for j in 0..phases {
            let m = layout.n_ctrl(j);
            let mut p: Vec<DualDVec64> = Vec::with_capacity(m);
            if j > 0 {
                let prev = &pts[j - 1];
                let last = [
                    prev[prev.len() - 3].clone(),
                    prev[prev.len() - 2].clone(),
                    prev[prev.len() - 1].clone(),
                ];
                p.extend(c2_junction(
                    &splines[j - 1],
                    &last,
                    &t[j - 1],
                    &splines[j],
                    &t[j],
                ));
            }
            for i in p.len()..m {
                p.push(seed(layout.ctrl_var(j, d, i).expect("owned control point")));
            }
            pts.push(p);
        }
        let mut vd = Vec::with_capacity(phases);
        let mut gd = Vec::with_capacity(phases);
        for (j, p) in pts.iter().enumerate() {
            vd.push(p.iter().map(|c| c.re).collect());
            gd.push(
                p.iter()
                    .enumerate()
                    .map(|(i, c)| {
                        let g = mcmotion_core::scalar::dual_gradient(c, n);
                        deps.deps[d][j][i]
                            .iter()
                            .map(|v| {
                                g[local.binary_search(v).expect("dependency in the dof's set")]
                            })
                            .collect()
                    })
                    .collect(),
            );
        }
        value.push(vd);
        grad.push(gd);
    }
    CtrlValues {
        value,
        grad,
        durations,
    }
}

/// Control points of one dof as functions of the decision vector on any scalar, computed on
/// demand through the C2 junction: what [`evaluate`] gives as values and gradients, here for
/// scalars that record second derivatives (`mcmotion_core::TVar`).
pub struct DofPoints<'a, S, F> {
    layout: &'a Layout,
    dof: usize,
    var: F,
    durations: Vec<S>,
    splines: Vec<ClampedCubic>,
    /// The first three control points of each later phase, once computed.
    junctions: Vec<Option<[S; 3]>>,
}

impl<'a, S: Scalar, F: Fn(usize) -> S> DofPoints<'a, S, F> {
    /// Points of dof `dof`; `var(v)` is decision variable `v` and `durations[j]` phase j's
    /// duration (a variable or a constant).
    pub fn new(layout: &'a Layout, dof: usize, var: F, durations: Vec<S>) -> Self {
        let phases = layout.spans.len();
        DofPoints {
            layout,
            dof,
            var,
            durations,
            splines: layout.spans.iter().map(|&n| ClampedCubic::new(n)).collect(),
            junctions: vec![None; phases],
        }
    }

    /// Control point `i` of phase `j`.
    pub fn point(&mut self, j: usize, i: usize) -> S {
        if let Some(v) = self.layout.ctrl_var(j, self.dof, i) {
            return (self.var)(v);
        }
        if self.junctions[j].is_none() {
            let m = self.layout.n_ctrl(j - 1);
            let last = [
                self.point(j - 1, m - 3),
                self.point(j - 1, m - 2),
                self.point(j - 1, m - 1),
            ];
            let p = c2_junction(
                &self.splines[j - 1],
                &last,
                &self.durations[j - 1],
                &self.splines[j],
                &self.durations[j],
            );
            self.junctions[j] = Some(p);
        }
        self.junctions[j].as_ref().expect("computed above")[i].clone()
    }

    /// Duration of phase `j`.
    pub fn duration(&self, j: usize) -> &S {
        &self.durations[j]
    }
}
