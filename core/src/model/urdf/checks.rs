//! Numeric validation of URDF values: finiteness, magnitude caps, inertia and limit sanity.
//!
//! Caps (absolute values): lengths (origins, primitive sizes) 1e3 m, angles 1e3 rad, mass
//! 1e6 kg, inertia entries 1e6 kg m², scale factors (mesh scale, axis components, mimic
//! multiplier and offset) 1e6. Anything larger is a typo or a sentinel that would make the
//! dynamics lose all precision, and is rejected. Joint limits are the exception: URDFs write
//! huge values (`1e16`, `inf`) for "no limit", so limits beyond [`NO_LIMIT`] are read as no
//! limit on that side.

use super::lenience::{nearest_psd, Lenience, NonPhysicalInertia};
use super::Fail;
use crate::model::{Inertia, Limits, Placement};
use nalgebra::{Matrix3, Vector3};

/// Largest accepted length, m.
pub(super) const MAX_LENGTH: f64 = 1e3;
/// Largest accepted angle, rad.
pub(super) const MAX_ANGLE: f64 = 1e3;
/// Largest accepted mass, kg.
pub(super) const MAX_MASS: f64 = 1e6;
/// Largest accepted inertia entry, kg m².
pub(super) const MAX_INERTIA: f64 = 1e6;
/// Largest accepted dimensionless factor (mesh scale, axis component, mimic factor).
pub(super) const MAX_FACTOR: f64 = 1e6;
/// Limits beyond this magnitude (including infinities) mean "no limit" on that side.
pub(super) const NO_LIMIT: f64 = 1e6;

/// Relative part of the PSD tolerance (URDFs print about 6 significant digits).
const PSD_REL: f64 = 1e-6;
/// Absolute part of the PSD tolerance, kg m² (covers round-off like `ixz="2.4e-35"`).
const PSD_ABS: f64 = 1e-12;

/// `v` if finite and `|v| <= cap`; otherwise an error at `pos` naming `what`.
pub(super) fn capped(v: f64, cap: f64, pos: usize, what: &str) -> Result<f64, Fail> {
    if !v.is_finite() {
        return Err(Fail::invalid(pos, format!("{what} {v} is non-finite")));
    }
    if v.abs() > cap {
        return Err(Fail::invalid(
            pos,
            format!("{what} {v:e} is beyond the accepted magnitude {cap:e}"),
        ));
    }
    Ok(v)
}

/// A checked `<origin>`: `xyz` within [`MAX_LENGTH`], `rpy` within [`MAX_ANGLE`].
pub(super) fn origin(
    what: &str,
    xyz: ([f64; 3], usize),
    rpy: ([f64; 3], usize),
) -> Result<Placement, Fail> {
    for v in xyz.0 {
        capped(
            v,
            MAX_LENGTH,
            xyz.1,
            &format!("{what}: origin xyz component"),
        )?;
    }
    for v in rpy.0 {
        capped(
            v,
            MAX_ANGLE,
            rpy.1,
            &format!("{what}: origin rpy component"),
        )?;
    }
    Ok(Placement::from_xyz_rpy(xyz.0, rpy.0))
}

/// The mass properties of an `<inertial>`: `mass` and `i = [ixx, ixy, ixz, iyy, iyz, izz]`
/// (with offsets of their attributes), the inertia expressed at the centre of mass in `frame`.
///
/// The rotational inertia is positive semi-definite up to round-off when its smallest
/// eigenvalue is at least `-(1e-6 * max|eigenvalue| + 1e-12 kg m²)`; one that is not is
/// kept, refused or repaired as `lenience` says. The relative part
/// covers decimals rounded to about 6 significant digits, the absolute floor covers tensors
/// that are zero but for round-off (iCub writes `ixz="2.4e-35"`, eigenvalues ±2.4e-35).
pub(super) fn inertia(
    what: &str,
    mass: (f64, usize),
    i: [(f64, usize); 6],
    frame: Placement,
    lenience: &mut Lenience,
) -> Result<Inertia, Fail> {
    let m = capped(mass.0, MAX_MASS, mass.1, &format!("{what}: mass"))?;
    if m < 0.0 {
        return Err(Fail::invalid(mass.1, format!("{what}: negative mass {m}")));
    }
    const NAMES: [&str; 6] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
    for ((v, pos), name) in i.iter().zip(NAMES) {
        capped(*v, MAX_INERTIA, *pos, &format!("{what}: inertia {name}"))?;
    }
    let [xx, xy, xz, yy, yz, zz] = i.map(|(v, _)| v);
    #[rustfmt::skip]
    let mut tensor = Matrix3::new(
        xx, xy, xz,
        xy, yy, yz,
        xz, yz, zz,
    );
    let eig = tensor.symmetric_eigenvalues();
    if eig.min() < -(PSD_REL * eig.amax() + PSD_ABS) {
        let msg = format!(
            "{what}: inertia is not positive semi-definite (eigenvalues {:?})",
            eig.as_slice()
        );
        match lenience.options.non_physical_inertia {
            NonPhysicalInertia::Refuse => return Err(Fail::invalid(i[0].1, msg)),
            NonPhysicalInertia::Warn => lenience.warn(i[0].1, format!("{msg}; kept as written")),
            NonPhysicalInertia::Nearest => {
                tensor = nearest_psd(&tensor);
                let now = tensor.symmetric_eigenvalues();
                lenience.warn(
                    i[0].1,
                    format!(
                        "{msg}; replaced by the nearest positive semi-definite one (eigenvalues {:?})",
                        now.as_slice()
                    ),
                );
            }
        }
    }
    Ok(Inertia {
        mass: m,
        com: frame.trans,
        rot: frame.rot * tensor * frame.rot.transpose(),
    })
}

/// A moving joint's unit axis: components within [`MAX_FACTOR`], norm at least 1e-9.
pub(super) fn axis(what: &str, xyz: [f64; 3], pos: usize) -> Result<Vector3<f64>, Fail> {
    for v in xyz {
        capped(v, MAX_FACTOR, pos, &format!("{what}: axis component"))?;
    }
    let v = Vector3::from(xyz);
    let norm = v.norm();
    if norm < 1e-9 {
        return Err(Fail::invalid(
            pos,
            format!("{what}: axis is zero (norm {norm:e} below 1e-9)"),
        ));
    }
    Ok(v / norm)
}

/// The attributes of a `<limit>`, as read (`lower`/`upper` default to 0, as in urdfdom).
pub(super) struct RawLimit {
    /// Offset of the `<limit>` element.
    pub pos: usize,
    /// `(value, offset)` of lower, upper, velocity, effort.
    pub lower: (f64, usize),
    pub upper: (f64, usize),
    pub velocity: (f64, usize),
    pub effort: (f64, usize),
}

/// Limits of a moving joint. `limit` is `None` when the joint has no `<limit>` element, which
/// revolute and prismatic joints need (as urdfdom requires) and continuous ones do not. An
/// explicit all-zero `<limit>` is kept as such ([`Limits::position`] reads it as unbounded).
pub(super) fn limits(
    what: &str,
    joint_pos: usize,
    limit: Option<&RawLimit>,
    continuous: bool,
) -> Result<Limits, Fail> {
    let Some(l) = limit else {
        if continuous {
            return Ok(Limits::unbounded());
        }
        return Err(Fail::invalid(
            joint_pos,
            format!("{what}: has no <limit> element (revolute and prismatic joints need one)"),
        ));
    };
    let mut read = [l.lower, l.upper, l.velocity, l.effort];
    for ((v, pos), name) in read
        .iter_mut()
        .zip(["lower", "upper", "velocity", "effort"])
    {
        if v.is_nan() {
            return Err(Fail::invalid(*pos, format!("{what}: {name} limit is NaN")));
        }
        if (name == "velocity" || name == "effort") && *v < 0.0 {
            return Err(Fail::invalid(
                *pos,
                format!("{what}: negative {name} limit {v}"),
            ));
        }
        let unbounded = match name {
            "lower" => *v < -NO_LIMIT,
            _ => *v > NO_LIMIT,
        };
        if unbounded {
            *v = if name == "lower" {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            };
        } else if v.abs() > NO_LIMIT {
            return Err(Fail::invalid(
                *pos,
                format!("{what}: {name} limit {v:e} is beyond the accepted magnitude {NO_LIMIT:e}"),
            ));
        }
    }
    let [(lower, _), (upper, _), (velocity, _), (effort, _)] = read;
    if continuous {
        // A continuous joint has no position limits, whatever `<limit>` says.
        return Ok(Limits {
            velocity,
            effort,
            ..Limits::unbounded()
        });
    }
    if lower > upper {
        return Err(Fail::invalid(
            l.pos,
            format!("{what}: lower limit {lower} is above upper limit {upper}"),
        ));
    }
    Ok(Limits {
        lower,
        upper,
        velocity,
        effort,
    })
}
