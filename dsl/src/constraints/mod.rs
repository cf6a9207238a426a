//! Constraint families, one file each. Continuous families yield a quantity `g(t)` with
//! bounds; the optimiser turns each into finite rows with an
//! [`Enclosure`](crate::enclosure::Enclosure) (see [`enclosed`]), the verifier samples it
//! densely.
//!
//! Every family emits the one row type [`Row`] (origin, bounds, the variable it subtracts,
//! value), and declares its rows from the resolved problem alone ([`structure`]): the
//! program's structure is known before anything is evaluated.

mod clearance;
mod contact_changes;
mod contact_geometry;
pub mod custom;
mod discrete;
mod enclosed;
mod friction_cone;
mod joint_limits;
mod quantity_bounds;
pub mod structure;
mod torque_limits;

pub use clearance::{
    clearance_specs, clearances, plane_rows, plane_specs, term_distance, BoxMeasure,
};
pub use contact_changes::{instant_rows, instant_specs, stance_changes, AT_END, AT_START};
pub use contact_geometry::{
    component_band, contact_rows, contact_specs, knot_key, KnotRow, KNOT_ACCURACY, KNOT_SLACK,
};
pub use custom::{custom_constraints, custom_specs, Context, CustomConstraint};
pub use discrete::{discrete_rows, discrete_specs};
pub use enclosed::{
    bound_scale, enclosed, enclosed_at_scale, enclosure_bounds, enclosure_rows, margin,
};
pub use friction_cone::{
    facet_name, friction_cone, friction_cones, friction_facet, friction_point, friction_specs,
    reference_force, FACETS,
};
pub use joint_limits::{limit_rows, limit_structure, limit_values, LimitRow};
pub use quantity_bounds::{bound_specs, quantity_bounds};
pub use torque_limits::{torque_limits, torque_specs};

use crate::interval::quantities::Quantities;
use crate::problem::Resolved;
use mcmotion_core::Scalar;

/// What a constraint row belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Family {
    /// Joint position limits on control points (item: dof).
    PositionLimit,
    /// Joint velocity limits on velocity control points (item: dof).
    VelocityLimit,
    /// Joint torque limits (item: dof).
    Torque,
    /// Friction cone of a contact point (item: point of the phase).
    FrictionCone,
    /// Fixed contact pose component (item: slot * 6 + component).
    ContactGeometry,
    /// Floating contact pose component (item: slot * 6 + component).
    FloatingContact,
    /// A user bound (item: index in `Resolved::bounds`).
    Bound,
    /// A discrete constraint at an instant (item: index in `Resolved::discrete`).
    Discrete,
    /// A user-defined constraint type (item: index in `Resolved::customs`).
    Custom,
    /// Clearance of a ball pair (item: index in `Resolved::clearance.terms`).
    Clearance,
    /// The norm row `|n|^2 <= 1` of a separating plane on an interval (item: index in
    /// `Resolved::clearance.pairs`).
    SeparatingPlane,
    /// A stance contact point's distance from its place, checked by the verifier; the solve
    /// bounds it through the contact bands (`ContactGeometry`, `FloatingContact`).
    ContactDrift,
}

impl Family {
    /// Short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Family::PositionLimit => "joint position limits",
            Family::VelocityLimit => "joint velocity limits",
            Family::Torque => "torque limits",
            Family::FrictionCone => "friction cones",
            Family::ContactGeometry => "contact geometry",
            Family::FloatingContact => "floating contacts",
            Family::Bound => "bounds",
            Family::Discrete => "discrete constraints",
            Family::Custom => "custom constraints",
            Family::Clearance => "clearance",
            Family::SeparatingPlane => "separating planes",
            Family::ContactDrift => "contact drift",
        }
    }
}

/// Where a constraint row comes from and its bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowInfo {
    /// Family.
    pub family: Family,
    /// Phase.
    pub phase: usize,
    /// Interval within the phase (None for control-point rows).
    pub interval: Option<usize>,
    /// Family-specific item (dof, point, slot component, bound index).
    pub item: usize,
    /// Coefficient, sample or control-point index within the item.
    pub index: usize,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// A decision variable subtracted from the value (a floating contact's stance variable),
    /// beyond the interval's own parameters.
    pub subtract: Option<usize>,
}

/// One constraint row as every family emits it: where it comes from, its bounds, and its
/// value on the scalar of the evaluation (`f64`, a dual, a recording scalar).
#[derive(Clone, Debug)]
pub struct Row<S> {
    /// Origin, bounds and subtracted variable (the declared part, see [`structure`]).
    pub info: RowInfo,
    /// Value, before `subtract` is subtracted.
    pub value: S,
}

/// A continuous constraint's declared part: family, item and bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuousSpec {
    /// Family.
    pub family: Family,
    /// Item (see [`Family`]).
    pub item: usize,
    /// Lower bound (may be `-inf`).
    pub lower: f64,
    /// Upper bound (may be `inf`).
    pub upper: f64,
}

impl ContinuousSpec {
    /// The quantity with this spec.
    pub fn with<T>(self, value: T) -> Continuous<T> {
        Continuous { spec: self, value }
    }
}

/// A continuous quantity with its bounds, before enclosure.
#[derive(Clone, Debug)]
pub struct Continuous<T> {
    /// Family, item and bounds.
    pub spec: ContinuousSpec,
    /// The quantity.
    pub value: T,
}

/// Every continuous inequality of phase `j` at the given quantities, in the order of
/// [`continuous_specs`]; clearance against boxes measured as `boxes` says.
pub fn continuous<T: Scalar>(
    r: &Resolved,
    j: usize,
    q: &Quantities<T>,
    boxes: BoxMeasure<'_, T>,
) -> Vec<Continuous<T>> {
    let mut out = Vec::new();
    torque_limits(r, q, &mut out);
    friction_cones(r, j, q, &mut out);
    quantity_bounds(r, j, q, &mut out);
    custom_constraints(r, j, q, &mut out);
    clearances(r, j, q, boxes, &mut out);
    out
}

/// The declared part of every continuous inequality of phase `j`.
pub fn continuous_specs(r: &Resolved, j: usize) -> Vec<ContinuousSpec> {
    let mut out = torque_specs(r);
    out.extend(friction_specs(r, j));
    out.extend(bound_specs(r, j));
    out.extend(custom_specs(r, j));
    out.extend(clearance_specs(r, j));
    out
}
