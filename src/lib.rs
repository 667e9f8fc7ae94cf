//! # structura
//!
//! Structure-aware simplification of dense, noisy building meshes into
//! compact, piecewise-planar, watertight, 2-manifold polygonal models
//! (LOD2-like), after Bouzas, *Structure-aware Building Mesh
//! Simplification* (TU Delft, 2019).
//!
//! The pipeline is a one-way flow of plain data between stages; see
//! `docs/ARCHITECTURE.md` for the module map. What exists today:
//!
//! | stage | module | input → output |
//! |---|---|---|
//! | mesh | [`mesh`] | file → indexed triangle mesh, hygiene counts, adjacency ([`mesh::Topology`]), validity report ([`mesh::MeshReport`]) |
//! | exact kernel | [`exact`] | f64 planes → exact planes, plane-triple points, lines, exact sign predicates (two backends) |
//! | planarity | [`planarity`] | mesh → per-vertex k-ring PCA planarity, per-face mean |
//! | segmentation | [`segment`] | mesh + planarity → planar regions (region growing, refinement, settling, splitting, robust refit) |
//! | structure | [`structure`] | regions → important regions + structure graph (petgraph) + supporting planes (coplanar regions share one, [`regularise`]); [`structure::analyse`] runs these three |
//! | scaffold | [`scaffold`] | supporting planes made exact + adjacency → exact scaffold (plane-triple vertices, merged lines, edges) |
//! | arrangement | [`arrangement`] | scaffold → per-plane candidate faces (with holes) and edge fans |
//! | coverage | [`coverage`] | candidates + the regions' triangles → covered area and support per candidate |
//! | selection | [`selection`] | candidates + coverage → cell labelling by a minimum cut (closed, 2-manifold) and the binary program solved by CBC where it pays → chosen faces |
//! | assembly | [`assembly`] | chosen faces → merged, outward polygons, exact triangulation, certificate, CityJSON |
//! | pipeline | [`simplify`] | mesh → every stage above ([`simplify::simplify`]) |
//! | (test data) | [`synth`] | procedural kind or CityJSON building → dense, perturbed mesh + ground truth ([`synth::Synthetic`]) |
//!
//! # Example
//!
//! ```
//! use structura::mesh::{PolygonMesh, clean, MeshReport, VertexId};
//!
//! // A unit cube with quad faces, as a reader would return it.
//! let mut cube = PolygonMesh::default();
//! for z in [0.0, 1.0] {
//!     for (x, y) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
//!         cube.positions.push([x, y, z]);
//!     }
//! }
//! for quad in [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]] {
//!     cube.push_face(quad.map(VertexId));
//! }
//! let cleaned = clean(&cube).unwrap();
//! assert_eq!(cleaned.counts.polygons_triangulated, 6);
//! let report = MeshReport::new(&cleaned.mesh, &cleaned.counts);
//! assert!(report.watertight && report.manifold && report.consistently_oriented);
//! assert_eq!(report.euler_characteristic, 2);
//! assert!((report.volume.unwrap() - 1.0).abs() < 1e-12);
//! ```
//!
//! Simplifying a building and writing the model, as `structura simplify`
//! does:
//!
//! ```
//! use structura::assembly::cityjson::write_cityjson_to;
//! use structura::mesh::{Format, PlyEncoding, write_mesh_to};
//! use structura::params::Params;
//! use structura::synth::{Kind, SynthParams, generate};
//!
//! // A dense, noisy hip-roofed house and its true model.
//! let house = generate(&SynthParams { kind: Kind::Hip, noise: 0.02, ..SynthParams::default() })?;
//! let result = structura::simplify::simplify(&house.mesh, &Params::default())?;
//! assert!(result.certificate.is_valid()); // watertight, 2-manifold, outward, no self-intersections
//!
//! // Its polygons as OBJ, and as a CityJSON Building with roof, wall and
//! // ground surfaces (use mesh::write_mesh and
//! // assembly::cityjson::write_cityjson for files).
//! let polygons = result.assembled.polygon_mesh(&result.scaffold);
//! assert_eq!(polygons.face_count(), house.model.faces.len()); // 4 roofs, 4 walls, the ground
//! let mut obj = Vec::new();
//! write_mesh_to(&mut obj, &polygons, Format::Obj, PlyEncoding::Ascii)?;
//! let mut city = Vec::new();
//! write_cityjson_to(&mut city, &result.scaffold, &result.assembled, "house", None)?;
//! let doc: serde_json::Value = serde_json::from_slice(&city)?;
//! assert_eq!(doc["CityObjects"]["house"]["type"], "Building");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs, rustdoc::broken_intra_doc_links)]

/// `index()` for id newtypes over `u32`: the id as an index into the arrays it refers to.
macro_rules! id_index {
    ($($t:ty),*) => {$(
        impl $t {
            /// The id as an index into the arrays it refers to.
            #[inline]
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }
    )*};
}

/// Runs `f`, adding its wall-clock time to `time` (the stages' timings).
pub(crate) fn timed<T>(time: &mut std::time::Duration, f: impl FnOnce() -> T) -> T {
    let start = std::time::Instant::now();
    let out = f();
    *time += start.elapsed();
    out
}

pub mod arrangement;
pub mod assembly;
pub mod baseline;
pub mod batch;
pub mod bench;
pub mod corners;
pub mod coverage;
pub mod debug;
pub mod exact;
pub mod input;
pub mod mesh;
pub mod metrics;
pub mod params;
pub mod partition;
mod pca;
pub mod planarity;
pub mod reference;
pub mod regularise;
pub mod regularity;
pub mod scaffold;
pub mod segment;
pub mod selection;
pub mod simplify;
pub mod structure;
pub mod synth;

pub use mesh::error::{ReadError, WriteError};

/// The README's examples, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// Any error of the library, by the stage that raised it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A mesh file could not be read; the error names the file and the place.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// A mesh file could not be written; nothing was left at the destination.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// A synthetic building could not be generated (see [`synth::SynthError`]).
    #[error(transparent)]
    Synth(#[from] synth::SynthError),
    /// Parameters are out of range or a parameter file is unusable (see [`params::ParamsError`]).
    #[error(transparent)]
    Params(#[from] params::ParamsError),
    /// Segmentation failed (see [`segment::SegmentError`]).
    #[error(transparent)]
    Segment(#[from] segment::SegmentError),
    /// The structure graph could not be built (see [`structure::StructureError`]).
    #[error(transparent)]
    Structure(#[from] structure::StructureError),
    /// The scaffold could not be built (see [`scaffold::ScaffoldError`]).
    #[error(transparent)]
    Scaffold(#[from] scaffold::ScaffoldError),
    /// Coverage was given the wrong triangles (see [`coverage::CoverageError`]).
    #[error(transparent)]
    Coverage(#[from] coverage::CoverageError),
    /// No model was selected (see [`selection::SelectionError`]).
    #[error(transparent)]
    Selection(#[from] selection::SelectionError),
    /// The pipeline found no model; the error carries what it found (see [`simplify::NoModel`]).
    #[error(transparent)]
    NoModel(#[from] Box<simplify::NoModel>),
    /// The chosen faces could not be assembled (see [`assembly::AssemblyError`]).
    #[error(transparent)]
    Assembly(#[from] assembly::AssemblyError),
    /// The run's time limit passed before a model was found (see [`simplify::TimeLimit`]).
    #[error(transparent)]
    TimeLimit(#[from] simplify::TimeLimit),
}
