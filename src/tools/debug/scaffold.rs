//! Debug outputs of the scaffold, arrangement and coverage stages
//! (`--debug-dir`): the scaffold as OBJ points and line segments, the
//! candidate faces as a PLY coloured by coverage ratio, its planes (exact,
//! as corner regularisation left them) and a JSON summary.

use std::io::Write;
use std::path::Path;

use serde::Serialize;

use crate::candidates::arrangement::{Candidates, PlaneArrangement};
use crate::candidates::coverage::Coverage;
use crate::candidates::scaffold::{PlaneKind, Scaffold};
use crate::exact::{Frame, Number};
use crate::mesh::{
    PlyEncoding, PolygonMesh, VertexId, WriteError, WriteErrorKind, atomic_write,
    write_file_atomically, write_ply_with_face_colours,
};

/// The counts written to `scaffold.json`.
#[derive(Clone, Debug, Serialize)]
pub struct DebugSummary {
    /// Region planes.
    pub region_planes: usize,
    /// All planes, the six box planes included.
    pub planes: usize,
    /// Distinct lines.
    pub lines: usize,
    /// Lines with an extent.
    pub lines_with_extent: usize,
    /// Scaffold vertices.
    pub vertices: usize,
    /// Vertices on four planes or more (merged corners).
    pub vertices_on_four_planes_or_more: usize,
    /// Scaffold edges.
    pub edges: usize,
    /// Candidate faces.
    pub candidates: usize,
    /// Candidates with holes.
    pub candidates_with_holes: usize,
    /// Edges by the size of their fan: entry `k` counts edges with `k` candidates (the last entry: `k` or more).
    pub fan_sizes: Vec<usize>,
    /// Each region plane's arrangement figures.
    pub arrangements: Vec<PlaneArrangement>,
}

impl DebugSummary {
    /// The summary of a scaffold and its candidates.
    pub fn new<N: Number>(scaffold: &Scaffold<N>, candidates: &Candidates) -> Self {
        let mut fan_sizes = vec![0; 6];
        for fan in &candidates.fans {
            fan_sizes[fan.len().min(5)] += 1;
        }
        DebugSummary {
            region_planes: scaffold
                .kinds
                .iter()
                .filter(|k| matches!(k, PlaneKind::Region(_)))
                .count(),
            planes: scaffold.planes.len(),
            lines: scaffold.lines.len(),
            lines_with_extent: scaffold.lines.iter().filter(|l| l.extent.is_some()).count(),
            vertices: scaffold.vertices.len(),
            vertices_on_four_planes_or_more: scaffold
                .vertices
                .iter()
                .filter(|v| v.planes.len() >= 4)
                .count(),
            edges: scaffold.edges.len(),
            candidates: candidates.faces.len(),
            candidates_with_holes: candidates
                .faces
                .iter()
                .filter(|f| !f.holes.is_empty())
                .count(),
            fan_sizes,
            arrangements: candidates.arrangements.clone(),
        }
    }
}

/// Writes `scaffold.obj`, `candidates.ply`, `planes.json` (every plane:
/// kind, exact coefficients, f64 unit normal and offset) and
/// `scaffold.json` into `dir` (created if missing); returns the summary.
///
/// Candidates are triangulated (PLY faces have no holes) and coloured from
/// red (uncovered) to green (fully covered) when `coverage` is given, grey
/// otherwise.
///
/// # Errors
/// A [`WriteError`] naming the file that could not be written.
pub fn write_debug_files<N: Number>(
    dir: &Path,
    scaffold: &Scaffold<N>,
    candidates: &Candidates,
    coverage: Option<&[Coverage]>,
) -> Result<DebugSummary, WriteError> {
    let fail = |path: &Path, e: std::io::Error| WriteError {
        path: path.to_path_buf(),
        kind: WriteErrorKind::Io(e),
    };
    std::fs::create_dir_all(dir).map_err(|e| fail(dir, e))?;
    let obj = dir.join("scaffold.obj");
    atomic_write(&obj, |out| write_scaffold_obj(scaffold, out)).map_err(|e| fail(&obj, e))?;
    let (mesh, colours) = candidate_mesh(scaffold, candidates, coverage);
    write_ply_with_face_colours(
        &dir.join("candidates.ply"),
        &mesh,
        &colours,
        PlyEncoding::BinaryLittleEndian,
    )?;
    let planes = dir.join("planes.json");
    let text = serde_json::to_string_pretty(&plane_records(scaffold))
        .map_err(|e| fail(&planes, e.into()))?;
    write_file_atomically(&planes, text.as_bytes())?;
    let summary = DebugSummary::new(scaffold, candidates);
    let json = dir.join("scaffold.json");
    let text = serde_json::to_string_pretty(&summary).map_err(|e| fail(&json, e.into()))?;
    write_file_atomically(&json, text.as_bytes())?;
    Ok(summary)
}

/// One scaffold plane as `planes.json` lists it.
#[derive(Serialize)]
struct PlaneRecord {
    /// Its index in the scaffold.
    index: usize,
    /// A region's supporting plane (after corner regularisation,
    /// [`crate::planes::corners`]) or a face of a box.
    kind: PlaneKind,
    /// The exact coefficients `a, b, c, d` of `a·x + b·y + c·z + d = 0`,
    /// coprime integers in decimal.
    coefficients: [String; 4],
    /// The unit normal, rounded to f64.
    normal: [f64; 3],
    /// The offset for the unit normal, rounded to f64.
    offset: f64,
}

/// Every plane of the scaffold, exactly and in f64.
fn plane_records<N: Number>(scaffold: &Scaffold<N>) -> Vec<PlaneRecord> {
    scaffold
        .planes
        .iter()
        .zip(&scaffold.kinds)
        .enumerate()
        .map(|(index, (plane, kind))| {
            let (normal, offset) = plane.to_f64();
            PlaneRecord {
                index,
                kind: *kind,
                coefficients: plane.coefficients().clone().map(|c| c.to_string()),
                normal,
                offset,
            }
        })
        .collect()
}

fn write_scaffold_obj<N: Number>(
    scaffold: &Scaffold<N>,
    out: &mut impl Write,
) -> std::io::Result<()> {
    writeln!(
        out,
        "# structura scaffold: {} vertices, {} edges",
        scaffold.vertices.len(),
        scaffold.edges.len()
    )?;
    for v in &scaffold.vertices {
        let [x, y, z] = v.rounded;
        writeln!(out, "v {x:?} {y:?} {z:?}")?;
    }
    for i in 1..=scaffold.vertices.len() {
        writeln!(out, "p {i}")?;
    }
    for e in &scaffold.edges {
        writeln!(out, "l {} {}", e.ends[0].0 + 1, e.ends[1].0 + 1)?;
    }
    Ok(())
}

/// The candidates as triangles (earcut in each plane's frame), one colour per triangle.
fn candidate_mesh<N: Number>(
    scaffold: &Scaffold<N>,
    candidates: &Candidates,
    coverage: Option<&[Coverage]>,
) -> (PolygonMesh, Vec<[u8; 3]>) {
    let positions: Vec<[f64; 3]> = scaffold.vertices.iter().map(|v| v.rounded).collect();
    let mut mesh = PolygonMesh {
        positions: positions.clone(),
        ..PolygonMesh::default()
    };
    let mut colours = Vec::new();
    let mut earcut = earcut::Earcut::new();
    let mut triangles: Vec<u32> = Vec::new();
    for (i, face) in candidates.faces.iter().enumerate() {
        let frame = Frame::of(&scaffold.planes[face.plane.index()]);
        let rings: Vec<_> = std::iter::once(&face.outer).chain(&face.holes).collect();
        let ids: Vec<VertexId> = rings
            .iter()
            .flat_map(|r| r.iter().map(|v| VertexId(v.0)))
            .collect();
        let mut starts = Vec::new();
        let mut count = 0u32;
        for r in &rings[..rings.len() - 1] {
            count += r.len() as u32;
            starts.push(count);
        }
        earcut.earcut(
            ids.iter().map(|v| frame.project_f64(&positions[v.index()])),
            &starts,
            &mut triangles,
        );
        let colour = match coverage {
            Some(c) => ratio_colour(c[i].covered_area / face.area),
            None => [160, 160, 160],
        };
        for t in triangles.chunks_exact(3) {
            mesh.push_face([t[0], t[1], t[2]].map(|k| ids[k as usize]));
            colours.push(colour);
        }
    }
    (mesh, colours)
}

/// Red (0) through yellow to green (1).
fn ratio_colour(ratio: f64) -> [u8; 3] {
    let r = ratio.clamp(0.0, 1.0);
    [
        (255.0 * (1.0 - r).min(0.5) * 2.0) as u8,
        (255.0 * r.min(0.5) * 2.0) as u8,
        0,
    ]
}
