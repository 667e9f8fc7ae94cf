//! Errors of the synthetic-building generator.

use std::path::PathBuf;

use crate::mesh::WriteError;

/// Why a set of polygons is not a usable closed model (for a city model's
/// building: why it cannot be converted).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A ring has fewer than three distinct corners: the face is degenerate in the source.
    #[error("face {face} has a ring with fewer than three distinct corners")]
    TooFewCorners {
        /// Index of the face among the input polygons.
        face: usize,
    },
    /// A face has (almost) no area: remove it from the source.
    #[error("face {face} has no area")]
    Degenerate {
        /// Index of the face.
        face: usize,
    },
    /// Some edges are not shared by exactly two faces: the surface has gaps,
    /// T-junctions (a corner of one face lying on an edge of another) or
    /// more than two faces at an edge. Close or repair the source surface.
    #[error(
        "not closed: {open} edges with one face (gaps or T-junctions), {non_manifold} with more than two"
    )]
    NotClosed {
        /// Edges used by one ring only.
        open: usize,
        /// Edges used by more than two rings.
        non_manifold: usize,
    },
    /// The faces cannot be oriented consistently (a Möbius-like surface, or
    /// two faces using an edge in the same direction after orientation).
    #[error("faces cannot be oriented consistently")]
    NotOrientable,
    /// A face's corners are farther from its fitted plane than the modelling
    /// tolerance: raise `planarity_tolerance` or split the face in the source.
    #[error(
        "face {face} is not planar: a corner lies {deviation:.3e} from its plane (tolerance {tolerance:.3e})"
    )]
    NonPlanar {
        /// Index of the face.
        face: usize,
        /// Largest corner distance from the fitted plane.
        deviation: f64,
        /// The tolerance in force.
        tolerance: f64,
    },
    /// A face's rings cross or touch each other (or two corners coincide)
    /// when seen in the face's plane: fix the face in the source.
    #[error("face {face} is not a simple polygon in its plane")]
    FaceNotSimple {
        /// Index of the face.
        face: usize,
    },
    /// The dense mesh failed its closedness check; for a valid model this is
    /// a bug (please report it with the input).
    #[error("the dense mesh is not a closed outward surface: {0}")]
    MeshCheck(String),
}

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
    /// A CityJSON file cannot be read or is not valid CityJSON: the message
    /// says what is wrong; fix the file or export it again.
    #[error("{}: {message}", path.display())]
    CityJson {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// No city object with this id exists in the file: check the id (the
    /// error lists how many buildings there are).
    #[error("{}: no building with id '{id}' ({count} buildings in the file)", path.display())]
    UnknownBuilding {
        /// The file.
        path: PathBuf,
        /// The id asked for.
        id: String,
        /// Buildings in the file.
        count: usize,
    },
    /// A city model's building cannot be used as ground truth.
    #[error("{}: building '{id}' cannot be used: {reason}", path.display())]
    Unusable {
        /// The file.
        path: PathBuf,
        /// The building's id.
        id: String,
        /// Why.
        reason: super::Unusable,
    },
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
