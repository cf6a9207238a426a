//! The rows of user-defined constraint types (the trait, its context and the scalars are in
//! [`crate::custom`], re-exported here under their former paths): the view of one phase's
//! quantities that a constraint reads, and its value as a continuous quantity.

pub use crate::custom::{
    evaluate_on, AnyContext, AnyValue, ConstraintFn, Context, CustomConstraint, JetContext,
    JetValue, Names,
};

use super::{Continuous, ContinuousSpec, Family};
use crate::custom::{ContactView, View};
use crate::interval::quantities::Quantities;
use crate::problem::Resolved;
use mcmotion_core::Scalar;

/// One spec per custom constraint covering phase `j` (item: index in `Resolved::customs`).
pub fn custom_specs(r: &Resolved, j: usize) -> Vec<ContinuousSpec> {
    r.customs
        .iter()
        .enumerate()
        .filter(|(_, rc)| rc.phases.contains(&j))
        .map(|(item, rc)| ContinuousSpec {
            family: Family::Custom,
            item,
            lower: rc.lower,
            upper: rc.upper,
        })
        .collect()
}

/// Every contact of `r` as phase `j`'s custom constraints see it at `q`.
fn contact_views<'a, T>(r: &'a Resolved, j: usize, q: &Quantities<T>) -> Vec<ContactView<'a>> {
    r.contacts
        .iter()
        .enumerate()
        .map(|(c, rc)| ContactView {
            name: &rc.name,
            frame: rc.frame,
            surface: &rc.surface_pose,
            points: r.phase_contacts[j]
                .iter()
                .position(|&a| a == c)
                .and_then(|slot| q.slot_points.get(slot).cloned()),
        })
        .collect()
}

/// Appends the value of every custom constraint covering phase `j`, in [`custom_specs`] order
/// (`q` must carry `q`, `qd` and `qdd`).
pub fn custom_constraints<T: Scalar>(
    r: &Resolved,
    j: usize,
    q: &Quantities<T>,
    out: &mut Vec<Continuous<T>>,
) {
    let specs = custom_specs(r, j);
    if specs.is_empty() {
        return;
    }
    let contacts = contact_views(r, j, q);
    let view = View {
        model: &r.model,
        phase: &r.phases[j].name,
        q: &q.q,
        qd: &q.qd,
        qdd: &q.qdd,
        tau: &q.tau,
        kin: &q.kin,
        d2: q.d2.as_ref(),
        forces: &q.forces,
        contacts: &contacts,
    };
    for spec in specs {
        let ctx = Context::new(view, &r.customs[spec.item].names);
        let value = evaluate_on(&*r.customs[spec.item].constraint, &ctx).unwrap_or_else(|| {
            panic!(
                "custom constraints: the scalar `{}` is not in the `scalar_kinds!` list of mcmotion::custom",
                std::any::type_name::<T>()
            )
        });
        out.push(spec.with(value));
    }
}
