//! Errors from reading and querying a robot model.

use thiserror::Error;

/// Why a URDF could not become a [`crate::Model`], or a name was not found in one.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The file could not be read.
    #[error("cannot read URDF file {path}: {reason}")]
    Io {
        /// File path.
        path: String,
        /// OS error text.
        reason: String,
    },
    /// The text is not well-formed XML or has no `<robot>` element. The message starts with
    /// `path:line:column:` (`<string>:line:column:` for [`crate::Model::from_urdf_str`]).
    #[error("malformed URDF: {0}")]
    Syntax(String),
    /// A name that does not exist.
    #[error("unknown {what} `{name}`; nearest: {}", near.join(", "))]
    UnknownName {
        /// "link", "joint", "frame" or "dof".
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The closest existing names.
        near: Vec<String>,
    },
    /// Something in the URDF is not a valid or supported robot. The message starts with
    /// `path:line:column:` and names the link, joint or element at fault.
    #[error("invalid URDF: {0}")]
    Invalid(String),
}
