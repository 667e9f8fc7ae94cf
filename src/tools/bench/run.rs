//! One measured run of the whole pipeline on one mesh file, as a fresh
//! process performs it (`structura bench` starts one process per run, so
//! that peak memory is the mesh's own).

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::memory::{PeakProbe, resident_bytes};
use crate::mesh::{self, PolygonMesh, TriangleMesh, VertexId};
use crate::pipeline::params::Params;
use crate::pipeline::simplify::{Simplified, simplify_with_progress};

/// The measured stages, in pipeline order: reading and hygiene, then the
/// stages of [`crate::pipeline::simplify::Times`].
pub const STAGES: [&str; 7] = [
    "read",
    "analysis",
    "scaffold",
    "arrangement",
    "coverage",
    "selection",
    "assembly",
];

/// What [`crate::pipeline::simplify::simplify_with_progress`] announces as each stage starts, by [`STAGES`] index.
const ANNOUNCED: [(&str, usize); 6] = [
    ("segmentation", 1),
    ("exact scaffold", 2),
    ("arrangements", 3),
    ("coverage", 4),
    ("face selection", 5),
    ("assembly and certificate", 6),
];

/// One stage of one run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StageRun {
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Peak resident memory during the stage, in bytes (None where it cannot be measured).
    pub peak_bytes: Option<u64>,
}

/// Vertex, edge and face counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Vef {
    /// Vertices.
    pub vertices: usize,
    /// Distinct undirected edges.
    pub edges: usize,
    /// Faces.
    pub faces: usize,
}

impl Vef {
    /// The counts of a triangle mesh.
    pub fn of_triangles(mesh: &TriangleMesh) -> Self {
        Vef {
            vertices: mesh.positions.len(),
            edges: edge_count(mesh.triangles.iter().map(|t| &t[..])),
            faces: mesh.triangles.len(),
        }
    }

    /// The counts of a polygon mesh.
    pub fn of_polygons(mesh: &PolygonMesh) -> Self {
        Vef {
            vertices: mesh.positions.len(),
            edges: edge_count(mesh.faces()),
            faces: mesh.face_count(),
        }
    }
}

fn edge_count<'a>(faces: impl Iterator<Item = &'a [VertexId]>) -> usize {
    let mut edges = std::collections::HashSet::new();
    for face in faces {
        for (i, &a) in face.iter().enumerate() {
            let b = face[(i + 1) % face.len()];
            edges.insert((a.0.min(b.0), a.0.max(b.0)));
        }
    }
    edges.len()
}

/// What a run that gave a certified model produced.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelSummary {
    /// Where the polygonal model was written.
    pub path: PathBuf,
    /// Its size in bytes.
    pub bytes: u64,
    /// Counts of the polygonal model (merged polygons; holes as triangles).
    pub polygons: Vef,
    /// Counts of the triangulated model.
    pub triangles: Vef,
    /// Supporting planes (important regions and the ground plane).
    pub planes: usize,
    /// Candidate faces.
    pub candidates: usize,
    /// Variables of the binary program.
    #[serde(default)]
    pub variables: usize,
    /// Independent parts of the binary program.
    #[serde(default)]
    pub parts: usize,
    /// Whether every part was proven optimal.
    #[serde(default)]
    pub optimal: bool,
    /// The parts' gaps added up (0 when all are optimal; unsolved parts not counted).
    #[serde(default)]
    pub gap: f64,
    /// Whose selection the model is (absent from records made before it was recorded).
    #[serde(default)]
    pub answer: Option<crate::selection::Answer>,
    /// Chosen faces.
    pub selected: usize,
    /// Connected components of the model.
    pub components: usize,
    /// Genus (None when undefined).
    pub genus: Option<u64>,
    /// Pairs of self-intersecting triangles.
    pub self_intersections: usize,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// A model was written.
    Model(ModelSummary),
    /// The pipeline gave no certified model; the message says why.
    NoModel(String),
}

/// One run of the pipeline on one file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// The input file.
    pub input: PathBuf,
    /// The input file's size in bytes.
    pub input_bytes: u64,
    /// Counts of the input after hygiene (what the pipeline sees).
    pub input_counts: Vef,
    /// Each of [`STAGES`], timed between the stage announcements of
    /// [`simplify_with_progress`] (a stage not reached has zero time and no peak).
    pub stages: Vec<StageRun>,
    /// Reading plus the pipeline, in seconds (writing the model excluded).
    pub total_seconds: f64,
    /// The process's resident memory before reading, in bytes (the fixed cost: code and libraries).
    pub start_bytes: Option<u64>,
    /// The process's peak resident memory up to the end of the pipeline, in bytes.
    pub peak_bytes: Option<u64>,
    /// The result.
    pub outcome: Outcome,
}

/// Reads `input`, runs the pipeline with `params`, and writes a certified
/// model as polygons to `model` (atomically; nothing on failure).
///
/// # Errors
/// A [`crate::Error::Read`] when `input` is not a usable mesh, a
/// [`crate::Error::Write`] when the model cannot be written. A pipeline that
/// finds no certified model is not an error: it is [`Outcome::NoModel`].
pub fn run(input: &Path, model: &Path, params: &Params) -> Result<Run, crate::Error> {
    let probe = PeakProbe::new();
    let start_bytes = resident_bytes();
    let mut stages = vec![StageRun::default(); STAGES.len()];
    let start = Instant::now();
    let mut stage_start = start;
    let mut current = 0;
    // Closes the current stage's time and peak and opens `next`.
    let mut switch = |stages: &mut [StageRun], next: usize| {
        let now = Instant::now();
        stages[current].seconds += (now - stage_start).as_secs_f64();
        stages[current].peak_bytes = stages[current].peak_bytes.max(probe.take());
        (current, stage_start) = (next, now);
    };
    let loaded = mesh::load(input)?;
    let mesh = &loaded.cleaned.mesh;
    let outcome = simplify_with_progress(mesh, params, &mut |name| {
        let next = ANNOUNCED.iter().find(|(n, _)| *n == name).map(|(_, i)| *i);
        switch(
            &mut stages,
            next.expect("every announced stage is measured"),
        );
    });
    switch(&mut stages, 0);
    let total_seconds = start.elapsed().as_secs_f64();
    let outcome = match outcome {
        Ok(result) => summarise(&result, model)?,
        Err(e) => Outcome::NoModel(e.to_string()),
    };
    Ok(Run {
        input: input.to_path_buf(),
        input_bytes: std::fs::metadata(input).map_or(0, |m| m.len()),
        input_counts: Vef::of_triangles(mesh),
        start_bytes,
        peak_bytes: stages.iter().filter_map(|s| s.peak_bytes).max(),
        stages,
        total_seconds,
        outcome,
    })
}

fn summarise(result: &Simplified, model: &Path) -> Result<Outcome, crate::Error> {
    let c = &result.certificate;
    if !c.is_valid() {
        let r = &c.report;
        return Ok(Outcome::NoModel(format!(
            "the result is not certified (watertight {}, 2-manifold {}, oriented {}, outward {}, self-intersections {})",
            r.watertight, r.manifold, r.consistently_oriented, c.outward, c.self_intersections
        )));
    }
    let polygons = result.assembled.polygon_mesh(&result.scaffold);
    mesh::write_mesh(model, &polygons)?;
    Ok(Outcome::Model(ModelSummary {
        path: model.to_path_buf(),
        bytes: std::fs::metadata(model).map_or(0, |m| m.len()),
        polygons: Vef::of_polygons(&polygons),
        triangles: Vef::of_triangles(&result.mesh),
        planes: result.scaffold.region_count(),
        candidates: result.candidates.faces.len(),
        variables: result.program_size.0,
        parts: result.selection.parts.len(),
        optimal: result.selection.optimal,
        gap: result.selection.parts.iter().filter_map(|p| p.gap).sum(),
        answer: Some(result.selection.answer),
        selected: result.selection.faces.len(),
        components: c.report.components,
        genus: c.report.genus,
        self_intersections: c.self_intersections,
    }))
}
