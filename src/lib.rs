//! # structura
//!
//! Structure-aware simplification of dense, noisy building meshes into
//! compact, piecewise-planar, watertight, 2-manifold polygonal models
//! (LOD2-like), after Bouzas, *Structure-aware Building Mesh
//! Simplification* (TU Delft, 2019).
//!
//! The pipeline is a one-way flow of plain data between stages; see
//! `docs/ARCHITECTURE.md` for the module map. The modules below are
//! declared in pipeline order, and each imports only from those before it
//! (`tests/layout.rs` checks it):
//!
//! | phase | module | input → output |
//! |---|---|---|
//! | geometry | [`geometry`] | f64 helpers shared by the stages: vectors, boxes, distances, parameter ranges |
//! | exact kernel | [`exact`] | f64 planes → exact planes, plane-triple points, lines, exact sign predicates (two backends) |
//! | mesh | [`mesh`] | file → indexed triangle mesh, hygiene counts, adjacency ([`mesh::Topology`]), validity report ([`mesh::MeshReport`]) |
//! | input | [`io`] | any input the commands take (a mesh file, a CityJSON building) → triangle mesh |
//! | analysis | [`analysis`] | mesh → per-vertex planarity ([`analysis::planarity`]), planar regions ([`analysis::segment`]), important regions + structure graph + supporting planes ([`analysis::structure`], [`analysis::supporting`]); [`analysis::structure::analyse`] runs these |
//! | planes | [`planes`] | supporting planes → exact planes with concurrent corners ([`planes::corners`]) and regular normals ([`planes::regularity`]) |
//! | candidates | [`candidates`] | exact planes → exact scaffold ([`candidates::scaffold`]), candidate faces from per-plane arrangements ([`candidates::arrangement`]) or an adaptive convex partition ([`candidates::partition`]), and their coverage by the input ([`candidates::coverage`]) |
//! | selection | [`selection`] | candidates + coverage → cell labelling by a minimum cut (closed, 2-manifold) and the binary program solved by CBC where it pays → chosen faces |
//! | assembly | [`assembly`] | chosen faces → merged, outward polygons, exact triangulation, CityJSON |
//! | certificate | [`certify`] | the model → its exact certificate; a written file → the certificate of what its reader gets |
//! | pipeline | [`pipeline`] | mesh + [`pipeline::params::Params`] → every stage above ([`pipeline::simplify::simplify`]) |
//! | (test data) | [`synth`] | procedural kind or CityJSON building → dense, perturbed mesh + ground truth ([`synth::Synthetic`]) |
//! | tools | [`tools`] | batch runs, benchmarks, baselines, metrics, reference documents, debug output |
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
//! use structura::assembly::cityjson::{Carried, write_cityjson_to};
//! use structura::mesh::{Format, PlyEncoding, write_mesh_to};
//! use structura::pipeline::params::Params;
//! use structura::synth::{Kind, SynthParams, generate};
//!
//! // A dense, noisy hip-roofed house and its true model.
//! let house = generate(&SynthParams { kind: Kind::Hip, noise: 0.02, ..SynthParams::default() })?;
//! let result = structura::pipeline::simplify::simplify(&house.mesh, &Params::default())?;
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
//! let carried = Carried::default(); // no reference system, attributes or lineage
//! write_cityjson_to(&mut city, &result.scaffold, &result.assembled, "house", &carried)?;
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

// Plain f64 geometry shared by the stages: vectors, boxes, distances, parameter ranges.
pub mod geometry;
// The exact kernel: rational planes, points and lines, exact predicates.
pub mod exact;
// Meshes: reading, hygiene, topology, validity reports and writing.
pub mod mesh;
// Input: a mesh file, or a CityJSON building read into a polygonal model.
pub mod io;
// Analysis (f64): planarity, segmentation, supporting planes, structure graph.
pub mod analysis;
// Exact planes: concurrent corners and regular normals.
pub mod planes;
// Candidate faces: scaffold, arrangements or partition, and coverage.
pub mod candidates;
// Face selection: the cell labelling and the binary program.
pub mod selection;
// Assembly: merged, oriented, triangulated polygons; CityJSON output.
pub mod assembly;
// Certificates of the model and of the file written.
pub mod certify;
// The whole pipeline under one budget, and its parameters.
pub mod pipeline;
// Test data: synthetic buildings with their ground truth.
pub mod synth;
// Tools: batch, benchmarks, baselines, metrics, reference, debug output.
pub mod tools;

// The paths of the flat layout before issue 31, kept for one release.
#[doc(hidden)]
pub use analysis::{planarity, segment, structure, supporting as regularise};
#[doc(hidden)]
pub use candidates::{arrangement, coverage, partition, scaffold};
#[doc(hidden)]
pub use io as input;
#[doc(hidden)]
pub use pipeline::{params, simplify};
#[doc(hidden)]
pub use planes::{corners, regularity};
#[doc(hidden)]
pub use tools::{baseline, batch, bench, debug, metrics, reference};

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
    /// Parameters are out of range or a parameter file is unusable (see [`pipeline::params::ParamsError`]).
    #[error(transparent)]
    Params(#[from] pipeline::params::ParamsError),
    /// Segmentation failed (see [`analysis::segment::SegmentError`]).
    #[error(transparent)]
    Segment(#[from] analysis::segment::SegmentError),
    /// The structure graph could not be built (see [`analysis::structure::StructureError`]).
    #[error(transparent)]
    Structure(#[from] analysis::structure::StructureError),
    /// The scaffold could not be built (see [`candidates::scaffold::ScaffoldError`]).
    #[error(transparent)]
    Scaffold(#[from] candidates::scaffold::ScaffoldError),
    /// Coverage was given the wrong triangles (see [`candidates::coverage::CoverageError`]).
    #[error(transparent)]
    Coverage(#[from] candidates::coverage::CoverageError),
    /// No model was selected (see [`selection::SelectionError`]).
    #[error(transparent)]
    Selection(#[from] selection::SelectionError),
    /// The pipeline found no model; the error carries what it found (see [`pipeline::simplify::NoModel`]).
    #[error(transparent)]
    NoModel(#[from] Box<pipeline::simplify::NoModel>),
    /// The chosen faces could not be assembled (see [`assembly::AssemblyError`]).
    #[error(transparent)]
    Assembly(#[from] assembly::AssemblyError),
    /// The run's time limit passed before a model was found (see [`pipeline::simplify::TimeLimit`]).
    #[error(transparent)]
    TimeLimit(#[from] pipeline::simplify::TimeLimit),
}

/// A stage's parameter out of range is an [`Error::Params`], as it is
/// from [`pipeline::params::Params::validate`].
impl From<geometry::OutOfRange> for Error {
    fn from(e: geometry::OutOfRange) -> Self {
        Error::Params(e.into())
    }
}
