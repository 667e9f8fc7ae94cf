//! The ground-truth JSON of a synthetic building.
//!
//! Format (`"format": "structura-synth-truth"`, `"version": 1`):
//! `source` (procedural kind and dimensions, or CityJSON file and id),
//! `params` (every [`SynthParams`] field), `rotation_degrees`, `size`
//! (bounding-box diagonal of the model), `area` and `volume` of the model,
//! `planes` (`id`, outward unit `normal`, `offset` with `normal · x =
//! offset`, `area`, `semantic` roof / wall / ground, `max_deviation` of the
//! model's corners, `in_mesh`: whether the mesh has triangles on it), the
//! true `model` (`vertices`, `faces` with `outer`, `holes` and `plane`), and
//! `triangle_planes`: the true plane of each triangle of the mesh, in order.

use std::path::Path;

use serde::Serialize;

use super::{Plane, PlaneId, PolygonalModel, Source, SynthParams, Synthetic};
use crate::mesh::{StagedFile, WriteError, WriteErrorKind, stage_bytes};

/// A plane of the truth file.
#[derive(Clone, Debug, Serialize)]
pub struct TruthPlane<'a> {
    /// Its id (index in `planes`).
    pub id: PlaneId,
    /// The plane.
    #[serde(flatten)]
    pub plane: &'a Plane,
    /// Whether any triangle of the mesh lies on it.
    pub in_mesh: bool,
}

/// The ground truth of a [`Synthetic`], as written to JSON.
#[derive(Clone, Debug, Serialize)]
pub struct Truth<'a> {
    /// Always `"structura-synth-truth"`.
    pub format: &'static str,
    /// Format version (1).
    pub version: u32,
    /// Where the model came from.
    pub source: &'a Source,
    /// The parameters used.
    pub params: &'a SynthParams,
    /// The rotation applied, in degrees.
    pub rotation_degrees: f64,
    /// Bounding-box diagonal of the model.
    pub size: f64,
    /// Surface area of the model.
    pub area: f64,
    /// Volume of the model.
    pub volume: f64,
    /// The true planes.
    pub planes: Vec<TruthPlane<'a>>,
    /// The true polygonal model.
    pub model: &'a PolygonalModel,
    /// The true plane of each mesh triangle.
    pub triangle_planes: &'a [PlaneId],
}

impl<'a> Truth<'a> {
    /// The truth of `synthetic`.
    pub fn new(synthetic: &'a Synthetic) -> Self {
        let model = &synthetic.model;
        let mut in_mesh = vec![false; model.planes.len()];
        for p in &synthetic.triangle_planes {
            in_mesh[p.index()] = true;
        }
        Truth {
            format: "structura-synth-truth",
            version: 1,
            source: &synthetic.source,
            params: &synthetic.params,
            rotation_degrees: synthetic.rotation_degrees,
            size: model.size(),
            area: model.area(),
            volume: model.volume(),
            planes: model
                .planes
                .iter()
                .enumerate()
                .map(|(i, plane)| TruthPlane {
                    id: PlaneId(i as u32),
                    plane,
                    in_mesh: in_mesh[i],
                })
                .collect(),
            model,
            triangle_planes: &synthetic.triangle_planes,
        }
    }
}

/// Writes the truth of `synthetic` to `path` as JSON, atomically.
///
/// # Errors
/// [`WriteError`] when the file cannot be written (nothing is left behind).
pub fn write_truth(path: &Path, synthetic: &Synthetic) -> Result<(), WriteError> {
    stage_truth(path, synthetic)?.commit()
}

/// As [`write_truth`], leaving the file under a temporary name until
/// [`StagedFile::commit`] (or [`crate::mesh::commit_all`]) puts it in place.
///
/// # Errors
/// [`WriteError`] when the temporary file cannot be written.
pub fn stage_truth(path: &Path, synthetic: &Synthetic) -> Result<StagedFile, WriteError> {
    let mut text = serde_json::to_vec_pretty(&Truth::new(synthetic)).map_err(|e| WriteError {
        path: path.to_path_buf(),
        kind: WriteErrorKind::Io(e.into()),
    })?;
    text.push(b'\n');
    stage_bytes(path, &text)
}
