//! Stage 1: mesh input, hygiene, adjacency and the validity report.
//!
//! Data flow: a file is read by a format reader into a [`PolygonMesh`]
//! exactly as stored; [`clean`] triangulates its polygons and applies the
//! input hygiene, returning a new [`TriangleMesh`] plus the counts of what
//! it changed (the input is never modified); [`Topology`] holds the
//! adjacency of a triangle mesh, non-manifold configurations included; and
//! [`MeshReport`] summarises it (`structura info`). [`load`] runs read and
//! clean in one call.
//!
//! **Invariant.** A [`TriangleMesh`] returned by [`clean`] has no two
//! vertices at the same position, no triangle with a repeated vertex or
//! exactly collinear corners, no two triangles on the same vertex set, and
//! no vertex that no triangle uses.

/// The six faces of the cube whose corner `i` has coordinates `(i & 1,
/// i >> 1 & 1, i >> 2 & 1)`, counter-clockwise seen from outside (the
/// library's and the integration tests build their boxes from it).
pub const CUBE_QUADS: [[usize; 4]; 6] = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
];

mod destination;
pub mod error;
mod format;
mod hygiene;
mod obj;
mod off;
mod ply;
mod report;
mod stl;
mod text;
mod topology;
mod triangulate;
pub(crate) use triangulate::Triangulator;
mod write;

use std::path::Path;

pub use destination::{
    DestinationError, case_collision, check_destinations, file_name_of_id, folds_case,
    id_of_file_name, resolve_destination,
};
pub use error::{Location, ReadError, ReadErrorKind, WriteError, WriteErrorKind};
pub use format::{Format, PlyEncoding};
pub use hygiene::{Cleaned, HygieneCounts, clean};
pub use report::{BoundingBox, ComponentReport, MeshReport};
pub(crate) use report::{bounding_box, components as face_components};
pub use topology::{RingWalker, Topology};
pub(crate) use write::atomic_write;
pub use write::{
    StagedFile, WriteOptions, commit_all, stage_bytes, stage_empty, stage_mesh_with,
    write_file_atomically, write_mesh, write_mesh_to, write_mesh_with, write_ply_with_face_colours,
};

/// The largest coordinate magnitude the readers accept, 1e100 (in the
/// file's units). Beyond about 1.4e154 the square of a coordinate
/// overflows f64, and with it every area, plane fit and volume; 1e100
/// leaves room for cubes and sums of many squares, and lies far beyond any
/// physical scale (the observable universe is about 1e27 m across).
pub const COORDINATE_LIMIT: f64 = 1e100;

/// Checks that a vertex's coordinates are finite and within
/// ±[`COORDINATE_LIMIT`].
pub(crate) fn check_position(p: &[f64; 3], vertex: usize) -> Result<(), ReadErrorKind> {
    if !p.iter().all(|c| c.is_finite()) {
        return Err(ReadErrorKind::NonFinite { vertex });
    }
    match p.iter().find(|c| c.abs() > COORDINATE_LIMIT) {
        Some(&value) => Err(ReadErrorKind::TooFar { vertex, value }),
        None => Ok(()),
    }
}

/// Index of a vertex in a mesh's position array.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[repr(transparent)]
pub struct VertexId(pub u32);

/// Index of a triangle of a [`TriangleMesh`] (or a face of a [`PolygonMesh`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[repr(transparent)]
pub struct FaceId(pub u32);

/// Index of an undirected edge of a [`Topology`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[repr(transparent)]
pub struct EdgeId(pub u32);

id_index!(VertexId, FaceId, EdgeId);

/// A point in model coordinates.
pub type Point3 = [f64; 3];

/// An indexed triangle mesh: the representation every later stage reads.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions, all finite.
    pub positions: Vec<Point3>,
    /// Triangles as counter-clockwise (as stored) vertex triples.
    pub triangles: Vec<[VertexId; 3]>,
}

impl TriangleMesh {
    /// The three corner positions of triangle `f`.
    #[inline]
    pub fn corners(&self, f: FaceId) -> [Point3; 3] {
        self.triangles[f.index()].map(|v| self.positions[v.index()])
    }

    /// The area of triangle `f`.
    pub fn face_area(&self, f: FaceId) -> f64 {
        report::triangle_area(self.corners(f))
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn face_count(&self) -> usize {
        self.triangles.len()
    }
}

/// A mesh with polygonal faces, as stored in a file or as written out.
///
/// Faces are kept in one flat index array: face `f` is
/// `indices[offsets[f]..offsets[f + 1]]`. Nothing here is validated:
/// readers guarantee indices in range and at least three per face, and
/// writers check it again.
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonMesh {
    /// Vertex positions.
    pub positions: Vec<Point3>,
    /// Concatenated vertex indices of all faces.
    pub indices: Vec<VertexId>,
    /// Start of each face in `indices`, plus a final entry equal to `indices.len()`.
    pub offsets: Vec<usize>,
}

impl Default for PolygonMesh {
    fn default() -> Self {
        Self {
            positions: Vec::new(),
            indices: Vec::new(),
            offsets: vec![0],
        }
    }
}

impl PolygonMesh {
    /// Appends a face given by its vertex indices.
    pub fn push_face(&mut self, face: impl IntoIterator<Item = VertexId>) {
        self.indices.extend(face);
        self.offsets.push(self.indices.len());
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The vertex indices of face `f`.
    pub fn face(&self, f: usize) -> &[VertexId] {
        &self.indices[self.offsets[f]..self.offsets[f + 1]]
    }

    /// All faces in order.
    pub fn faces(&self) -> impl ExactSizeIterator<Item = &[VertexId]> + '_ {
        self.offsets.windows(2).map(|w| &self.indices[w[0]..w[1]])
    }

    /// A polygon mesh holding the triangles of `mesh`.
    pub fn from_triangles(mesh: &TriangleMesh) -> Self {
        let mut out = Self {
            positions: mesh.positions.clone(),
            ..Self::default()
        };
        out.indices.reserve(mesh.triangles.len() * 3);
        out.offsets.reserve(mesh.triangles.len());
        for t in &mesh.triangles {
            out.push_face(*t);
        }
        out
    }
}

/// A mesh read from a file and cleaned: what [`load`] returns.
#[derive(Clone, Debug)]
pub struct LoadedMesh {
    /// The format the file was read as.
    pub format: Format,
    /// The cleaned triangle mesh and the record of what cleaning changed.
    pub cleaned: Cleaned,
}

/// Reads a mesh file in any supported format (see [`Format`]) as stored.
///
/// The format is chosen by the file's extension and confirmed by its
/// content.
///
/// # Errors
/// A [`ReadError`] naming the file and, where it applies, the line (text
/// formats) or byte offset (binary formats) and what is wrong there.
pub fn read_mesh(path: &Path) -> Result<(Format, PolygonMesh), ReadError> {
    read_mesh_limited(path, usize::MAX)
}

/// As [`read_mesh`], reading at most the bytes `max_faces` faces can need
/// ([`read_bounded`]), so that a huge file or an endless stream is refused
/// while reading rather than after.
///
/// # Errors
/// As [`read_mesh`], and [`ReadErrorKind::FileTooLarge`].
pub fn read_mesh_limited(
    path: &Path,
    max_faces: usize,
) -> Result<(Format, PolygonMesh), ReadError> {
    let format = Format::from_path(path)?;
    let bytes = read_bounded(path, max_faces)?;
    let mesh = read_mesh_bytes(path, format, &bytes)?;
    Ok((format, mesh))
}

/// Bytes a mesh file may hold for each face of a face limit, beyond
/// [`HEADER_ALLOWANCE`]: far more than any format needs (binary STL takes
/// 50 bytes a face, OBJ with normals and texture coordinates about 150).
pub const BYTES_PER_FACE: u64 = 1024;

/// Bytes a mesh file may hold whatever its face limit, for headers and
/// comments: 64 KiB.
pub const HEADER_ALLOWANCE: u64 = 64 * 1024;

/// The most that is read from a stream or device, whose size is not known
/// up front (a pipe, `/dev/stdin`, a link to `/dev/zero`): 1 GiB.
pub const STREAM_LIMIT: u64 = 1 << 30;

/// Reads a whole file, refusing one of more than
/// [`HEADER_ALLOWANCE`] + `max_faces` × [`BYTES_PER_FACE`] bytes, or a
/// stream of more than [`STREAM_LIMIT`], without reading past the limit.
///
/// # Errors
/// [`ReadErrorKind::Io`] when the file cannot be read,
/// [`ReadErrorKind::FileTooLarge`] past the limit.
pub fn read_bounded(path: &Path, max_faces: usize) -> Result<Vec<u8>, ReadError> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| ReadError::io(path, e))?;
    let metadata = file.metadata().map_err(|e| ReadError::io(path, e))?;
    let by_faces = (max_faces != usize::MAX).then(|| {
        HEADER_ALLOWANCE.saturating_add((max_faces as u64).saturating_mul(BYTES_PER_FACE))
    });
    let stream = !metadata.is_file();
    let limit = if stream {
        Some(by_faces.unwrap_or(STREAM_LIMIT).min(STREAM_LIMIT))
    } else {
        by_faces
    };
    let too_large =
        |limit| ReadError::new(path, None, ReadErrorKind::FileTooLarge { limit, stream });
    let Some(limit) = limit else {
        // Reserved with a fallible call: a sparse file claiming a terabyte
        // is an error here, not an aborted allocation.
        let mut bytes = Vec::new();
        bytes
            .try_reserve_exact(metadata.len() as usize)
            .map_err(|e| {
                ReadError::io(
                    path,
                    std::io::Error::new(std::io::ErrorKind::OutOfMemory, e),
                )
            })?;
        (&file)
            .read_to_end(&mut bytes)
            .map_err(|e| ReadError::io(path, e))?;
        return Ok(bytes);
    };
    if !stream && metadata.len() > limit {
        return Err(too_large(limit));
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| ReadError::io(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(too_large(limit));
    }
    Ok(bytes)
}

/// Parses `bytes` as `format`; `path` is only used to name the file in errors.
///
/// # Errors
/// As [`read_mesh`], except for I/O errors.
pub fn read_mesh_bytes(
    path: &Path,
    format: Format,
    bytes: &[u8],
) -> Result<PolygonMesh, ReadError> {
    // Windows editors start text files with a UTF-8 byte-order mark; the
    // line-based formats skip it (their errors name lines, which it does
    // not move). A binary STL header may start with any bytes.
    const BOM: &[u8] = b"\xEF\xBB\xBF";
    let text = matches!(format, Format::Off | Format::Obj)
        || (format == Format::Stl && !format::is_binary_stl(bytes));
    let bytes = match bytes.strip_prefix(BOM) {
        Some(rest) if text => rest,
        _ => bytes,
    };
    format::confirm(path, format, bytes)?;
    let mesh = match format {
        Format::Off => off::read(bytes),
        Format::Obj => obj::read(bytes),
        Format::Ply => ply::read(bytes),
        Format::Stl => stl::read(bytes),
    }
    .map_err(|e| e.in_file(path))?;
    if mesh.positions.is_empty() || mesh.face_count() == 0 {
        let kind = ReadErrorKind::Empty {
            vertices: mesh.positions.len(),
            faces: mesh.face_count(),
        };
        return Err(ReadError::new(path, None, kind));
    }
    Ok(mesh)
}

/// Reads a mesh file and cleans it: [`read_mesh`] followed by [`clean`].
///
/// # Errors
/// Any [`ReadError`] of [`read_mesh`], and [`ReadErrorKind::NoValidFaces`]
/// when hygiene leaves no triangle.
pub fn load(path: &Path) -> Result<LoadedMesh, ReadError> {
    load_limited(path, usize::MAX)
}

/// As [`load`], refusing a mesh of more than `max_faces` faces as stored,
/// or triangles after hygiene (polygons may triangulate into more), before
/// any later stage runs.
///
/// # Errors
/// As [`load`], and [`ReadErrorKind::TooManyFaces`].
pub fn load_limited(path: &Path, max_faces: usize) -> Result<LoadedMesh, ReadError> {
    let too_many = |faces: usize| {
        let kind = ReadErrorKind::TooManyFaces {
            faces,
            limit: max_faces,
        };
        ReadError::new(path, None, kind)
    };
    let (format, polygons) = read_mesh_limited(path, max_faces)?;
    if polygons.face_count() > max_faces {
        return Err(too_many(polygons.face_count()));
    }
    let cleaned = clean(&polygons).map_err(|kind| ReadError::new(path, None, kind))?;
    if cleaned.mesh.face_count() > max_faces {
        return Err(too_many(cleaned.mesh.face_count()));
    }
    Ok(LoadedMesh { format, cleaned })
}
