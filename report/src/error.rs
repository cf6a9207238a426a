//! What can go wrong when writing a report.

/// A plot, page or file that could not be made or written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Writing failed.
    #[error("cannot write {path}: {reason}")]
    Io {
        /// File path.
        path: String,
        /// OS error (or what was wrong with the path).
        reason: String,
    },
    /// A frame the record names is not in the model.
    #[error(transparent)]
    Model(#[from] mcmotion_core::ModelError),
    /// The record cannot be drawn (e.g. a contact frame the model does not have).
    #[error("{0}")]
    Invalid(String),
}
