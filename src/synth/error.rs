//! Errors of the synthetic-building generator.

use crate::io::cityjson::CityJsonError;
pub use crate::io::model::ModelError;
use crate::mesh::WriteError;

/// Any error of `structura synth`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SynthError {
    /// A parameter is out of range: the message names it and its range.
    #[error("invalid parameter: {0}")]
    InvalidParams(String),
    /// The true model is unusable (see [`ModelError`] for remedies).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A CityJSON file cannot be read, has no such building, or the
    /// building cannot be used (see [`CityJsonError`]).
    #[error(transparent)]
    CityJson(#[from] CityJsonError),
    /// The dense mesh would have more triangles than
    /// [`SynthParams::max_faces`](super::SynthParams::max_faces): raise
    /// the edge length or the limit, or check the model's units (a CityJSON
    /// file without `"transform"` stores integers that are not metres).
    #[error(
        "the dense mesh would have about {estimate:.3e} triangles, more than the limit of {limit} (--max-faces): raise --edge-length or the limit (the model is {size:.4e} across; check its units)"
    )]
    TooLarge {
        /// The estimated triangle count.
        estimate: f64,
        /// The limit.
        limit: usize,
        /// The model's bounding-box diagonal, after scaling.
        size: f64,
    },
    /// An output file could not be written; nothing was left at the destination.
    #[error(transparent)]
    Write(#[from] WriteError),
}
