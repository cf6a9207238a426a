//! Numeric validation of URDF elements, with errors that name the link or joint.

use super::invalid;
use crate::model::{Inertia, Limits, ModelError, Placement};
use nalgebra::{Matrix3, Vector3};

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// A URDF `<origin>` as a placement, rejecting NaN and infinity.
pub(super) fn origin(what: &str, pose: &urdf_rs::Pose) -> Result<Placement, ModelError> {
    if !finite3(&pose.xyz) || !finite3(&pose.rpy) {
        return Err(invalid(format!(
            "{what}: origin has a non-finite value (xyz {:?}, rpy {:?})",
            pose.xyz.0, pose.rpy.0
        )));
    }
    Ok(Placement::from_xyz_rpy(pose.xyz.0, pose.rpy.0))
}

/// The link's mass properties in the link frame (a missing `<inertial>` is massless).
pub(super) fn link_inertia(link: &urdf_rs::Link) -> Result<Inertia, ModelError> {
    let name = &link.name;
    let inertial = &link.inertial;
    let mass = inertial.mass.value;
    if !mass.is_finite() {
        return Err(invalid(format!("link `{name}`: mass {mass} is not finite")));
    }
    if mass < 0.0 {
        return Err(invalid(format!("link `{name}`: negative mass {mass}")));
    }
    let i = &inertial.inertia;
    #[rustfmt::skip]
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz,
        i.ixy, i.iyy, i.iyz,
        i.ixz, i.iyz, i.izz,
    );
    if tensor.iter().any(|x| !x.is_finite()) {
        return Err(invalid(format!(
            "link `{name}`: inertia has a non-finite entry (ixx {}, ixy {}, ixz {}, iyy {}, iyz {}, izz {})",
            i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz
        )));
    }
    let eig = tensor.symmetric_eigenvalues();
    let scale = eig.amax();
    // Relative tolerance: URDF numbers are rounded decimals.
    if eig.min() < -1e-10 * scale {
        return Err(invalid(format!(
            "link `{name}`: inertia is not positive semi-definite (eigenvalues {:?})",
            eig.as_slice()
        )));
    }
    let frame = origin(&format!("link `{name}` inertial"), &inertial.origin)?;
    Ok(Inertia {
        mass,
        com: frame.trans,
        rot: frame.rot * tensor * frame.rot.transpose(),
    })
}

/// The joint's unit axis (URDF default `1 0 0` when `<axis>` is absent).
pub(super) fn axis(joint: &urdf_rs::Joint) -> Result<Vector3<f64>, ModelError> {
    let name = &joint.name;
    let a = joint.axis.xyz.0;
    if !finite3(&a) {
        return Err(invalid(format!(
            "joint `{name}`: axis {a:?} has a non-finite value"
        )));
    }
    let v = Vector3::from(a);
    let norm = v.norm();
    if norm == 0.0 {
        return Err(invalid(format!("joint `{name}`: axis is zero")));
    }
    Ok(v / norm)
}

/// Limits of a moving joint. `has_limit` says whether the URDF joint has a `<limit>` element;
/// revolute and prismatic joints need one (as urdfdom requires), continuous ones do not.
pub(super) fn limits(
    joint: &urdf_rs::Joint,
    has_limit: bool,
    continuous: bool,
) -> Result<Limits, ModelError> {
    let name = &joint.name;
    if !has_limit {
        if continuous {
            return Ok(Limits::unbounded());
        }
        return Err(invalid(format!(
            "joint `{name}` ({:?}) has no <limit> element",
            joint.joint_type
        )));
    }
    let l = &joint.limit;
    for (what, v) in [
        ("lower", l.lower),
        ("upper", l.upper),
        ("velocity", l.velocity),
        ("effort", l.effort),
    ] {
        if v.is_nan() {
            return Err(invalid(format!("joint `{name}`: {what} limit is NaN")));
        }
        if (what == "velocity" || what == "effort") && v < 0.0 {
            return Err(invalid(format!(
                "joint `{name}`: negative {what} limit {v}"
            )));
        }
    }
    if continuous {
        // A continuous joint has no position limits, whatever `<limit>` says.
        return Ok(Limits {
            velocity: l.velocity,
            effort: l.effort,
            ..Limits::unbounded()
        });
    }
    if l.lower > l.upper {
        return Err(invalid(format!(
            "joint `{name}`: lower limit {} is above upper limit {}",
            l.lower, l.upper
        )));
    }
    Ok(Limits {
        lower: l.lower,
        upper: l.upper,
        velocity: l.velocity,
        effort: l.effort,
    })
}
