//! What the reader does with defects that Pinocchio loads without a word: a `<mimic>` that
//! names a joint the file does not have, and a rotational inertia that is not positive
//! semi-definite beyond round-off. Both are found in example-robot-data (`alex_psyonic_hands`;
//! `tiago`'s antenna links, `romeo_laas_small`'s `body`), so by default they load with a
//! warning that names the joint or link and its `line:column`; [`UrdfOptions`] refuses them
//! instead, or replaces such an inertia by the nearest physical one.

use nalgebra::{Matrix3, SymmetricEigen};

/// A `<mimic>` of a joint that does not exist.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MissingMimic {
    /// Drop the `<mimic>` (the joint keeps its own dof, as every mimic joint does) and warn.
    #[default]
    Warn,
    /// Refuse the file ([`ModelError::Invalid`](crate::model::ModelError)).
    Refuse,
}

/// A rotational inertia with an eigenvalue below zero beyond round-off.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NonPhysicalInertia {
    /// Keep it as written and warn (what Pinocchio computes with).
    #[default]
    Warn,
    /// Refuse the file ([`ModelError::Invalid`](crate::model::ModelError)).
    Refuse,
    /// Replace it by the nearest positive semi-definite tensor (in the Frobenius norm: the
    /// negative eigenvalues set to zero, the principal axes kept) and warn.
    Nearest,
}

/// How lenient the URDF reader is ([`Model::from_urdf_file_with`](crate::Model)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UrdfOptions {
    /// A `<mimic>` of a joint that does not exist.
    pub missing_mimic: MissingMimic,
    /// A rotational inertia that is not positive semi-definite.
    pub non_physical_inertia: NonPhysicalInertia,
}

impl UrdfOptions {
    /// Every defect refused: the reader as strict as it was before it warned.
    pub fn strict() -> UrdfOptions {
        UrdfOptions {
            missing_mimic: MissingMimic::Refuse,
            non_physical_inertia: NonPhysicalInertia::Refuse,
        }
    }
}

/// The reader's options and the warnings it has given, at byte offsets of the document.
pub(super) struct Lenience {
    pub options: UrdfOptions,
    pub warnings: Vec<(usize, String)>,
}

impl Lenience {
    pub fn new(options: UrdfOptions) -> Lenience {
        Lenience {
            options,
            warnings: Vec::new(),
        }
    }

    pub fn warn(&mut self, pos: usize, msg: String) {
        self.warnings.push((pos, msg));
    }
}

/// The positive semi-definite tensor nearest `t` (symmetric) in the Frobenius norm.
pub(super) fn nearest_psd(t: &Matrix3<f64>) -> Matrix3<f64> {
    let e = SymmetricEigen::new(*t);
    let clipped = e.eigenvalues.map(|v| v.max(0.0));
    let r = e.eigenvectors * Matrix3::from_diagonal(&clipped) * e.eigenvectors.transpose();
    // Symmetric to the last bit, as a URDF tensor is.
    (r + r.transpose()) * 0.5
}
