//! Human-readable names of rows, for reports and errors.

use super::Transcription;
use crate::constraints::{Family, KnotRow, RowInfo};
use crate::problem::{ContactRows, COMPONENT_NAMES};

/// Human-readable description of a row.
pub fn describe(t: &Transcription, row: &RowInfo) -> String {
    let r = &t.resolved;
    let names = r.model.dof_names();
    let phase = &r.phases[row.phase].name;
    let at = match row.interval {
        Some(k) => format!("phase `{phase}` interval {k}"),
        None => format!("phase `{phase}` control point {}", row.index),
    };
    let item = match row.family {
        Family::PositionLimit | Family::VelocityLimit | Family::Torque => {
            names.get(row.item).cloned().unwrap_or_default()
        }
        Family::FrictionCone => match crate::constraints::friction_point(r, row.item) {
            (p, None) => format!("contact point {p}"),
            (p, Some(f)) => format!("contact point {p} {}", crate::constraints::facet_name(f)),
        },
        Family::ContactGeometry | Family::FloatingContact => {
            let c = &r.contacts[r.phase_contacts[row.phase][row.item / 6]];
            let comp = COMPONENT_NAMES[row.item % 6];
            match r.options.contact_rows {
                ContactRows::Coefficients => {
                    format!("{} {comp} coefficient {}", c.name, row.index)
                }
                ContactRows::Knots => {
                    format!("{} {comp} {}", c.name, KnotRow::of(row.index).name())
                }
            }
        }
        Family::Bound => r.bounds[row.item].label.clone(),
        Family::Discrete => r.discrete[row.item].label.clone(),
        Family::Custom => r.customs[row.item].label.clone(),
        Family::ContactDrift => format!("contact drift item {}", row.item),
        Family::Clearance => r.clearance.label(row.item),
        Family::SeparatingPlane => r.clearance.plane_label(row.item),
    };
    let instant = match row.index {
        crate::constraints::AT_START if row.family == Family::FrictionCone => {
            ", at the phase's start instant"
        }
        crate::constraints::AT_END if row.family == Family::FrictionCone => {
            ", at the phase's end instant"
        }
        _ => "",
    };
    format!("{}: {at}, {item}{instant}", row.family.name())
}
