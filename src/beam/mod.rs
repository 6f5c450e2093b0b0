//! Geometrically-exact beam (displacement based, Geradin & Cardona).

/// Errors of beam model construction and solution.
#[derive(Debug, thiserror::Error)]
pub enum BeamError {
    /// The model description is inconsistent.
    #[error("invalid beam model: {0}")]
    InvalidModel(String),
}
