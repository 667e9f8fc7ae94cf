//! Inspection outputs of planarity, segmentation and structure (`--debug-dir`).
//!
//! Into a directory: `planarity.ply` (faces from blue, planarity 0, to red,
//! 1), `grown.ply` and `regions.ply` (a colour per region before and after
//! refinement), `important.ply` (a colour per important region, the rest
//! grey), `graph.obj` (the structure graph as line segments between the
//! important regions' centroids) and `summary.json`. Every file is written
//! atomically. The later stages' outputs are [`scaffold`]'s.

pub mod scaffold;

use std::path::Path;

use serde::Serialize;

use crate::analysis::segment::RegionId;
use crate::analysis::structure::{Analysis, ImportantRegion, StageTimes};
use crate::mesh::{
    PlyEncoding, PolygonMesh, TriangleMesh, WriteError, WriteErrorKind, write_ply_with_face_colours,
};

/// Writes every inspection file of `analysis` into `dir` (created if missing).
///
/// # Errors
/// A [`WriteError`] naming the file that could not be written.
pub fn write_debug(dir: &Path, mesh: &TriangleMesh, analysis: &Analysis) -> Result<(), WriteError> {
    std::fs::create_dir_all(dir).map_err(|e| WriteError {
        path: dir.to_path_buf(),
        kind: WriteErrorKind::Io(e),
    })?;
    let polygons = PolygonMesh::from_triangles(mesh);
    let ramp: Vec<[u8; 3]> = analysis.planarity.face.iter().map(|&p| heat(p)).collect();
    write_ply_with_face_colours(
        &dir.join("planarity.ply"),
        &polygons,
        &ramp,
        PlyEncoding::BinaryLittleEndian,
    )?;
    let by_region =
        |labels: &[RegionId]| -> Vec<[u8; 3]> { labels.iter().map(|r| palette(r.0)).collect() };
    let seg = &analysis.segmentation;
    write_ply_with_face_colours(
        &dir.join("grown.ply"),
        &polygons,
        &by_region(&seg.grown_face_region),
        PlyEncoding::BinaryLittleEndian,
    )?;
    write_ply_with_face_colours(
        &dir.join("regions.ply"),
        &polygons,
        &by_region(&seg.face_region),
        PlyEncoding::BinaryLittleEndian,
    )?;
    let mut important = vec![[160, 160, 160]; mesh.face_count()];
    for (n, region) in analysis.structure.regions().enumerate() {
        region
            .faces
            .iter()
            .for_each(|f| important[f.index()] = palette(n as u32));
    }
    write_ply_with_face_colours(
        &dir.join("important.ply"),
        &polygons,
        &important,
        PlyEncoding::BinaryLittleEndian,
    )?;
    write_graph(&dir.join("graph.obj"), mesh, analysis)?;
    write_summary(&dir.join("summary.json"), analysis)
}

/// Blue (0) to red (1).
fn heat(p: f64) -> [u8; 3] {
    let t = p.clamp(0.0, 1.0);
    [(255.0 * t) as u8, 0, (255.0 * (1.0 - t)) as u8]
}

/// A distinct colour per index (golden-ratio hues).
fn palette(i: u32) -> [u8; 3] {
    let h = (i as f64 * 0.618_033_988_75).fract() * 6.0;
    let x = (1.0 - (h % 2.0 - 1.0).abs()) * 200.0 + 55.0;
    let (hi, lo) = (255.0, 55.0);
    let rgb = match h as u32 {
        0 => [hi, x, lo],
        1 => [x, hi, lo],
        2 => [lo, hi, x],
        3 => [lo, x, hi],
        4 => [x, lo, hi],
        _ => [hi, lo, x],
    };
    rgb.map(|c| c as u8)
}

fn centroid(mesh: &TriangleMesh, region: &ImportantRegion) -> [f64; 3] {
    let mut sum = [0.0; 3];
    for &f in &region.faces {
        for p in mesh.corners(f) {
            (0..3).for_each(|i| sum[i] += p[i] / 3.0);
        }
    }
    sum.map(|c| c / region.faces.len() as f64)
}

fn io_error(path: &Path) -> impl Fn(std::io::Error) -> WriteError + '_ {
    move |e| WriteError {
        path: path.to_path_buf(),
        kind: WriteErrorKind::Io(e),
    }
}

fn write_graph(path: &Path, mesh: &TriangleMesh, analysis: &Analysis) -> Result<(), WriteError> {
    use std::io::Write;
    let graph = &analysis.structure.graph;
    crate::mesh::atomic_write(path, |out| {
        writeln!(
            out,
            "# structure graph: a vertex per important region (its centroid), a line per edge"
        )?;
        for region in graph.node_weights() {
            let [x, y, z] = centroid(mesh, region);
            writeln!(out, "v {x:?} {y:?} {z:?}")?;
        }
        for e in graph.edge_indices() {
            let (a, b) = graph.edge_endpoints(e).expect("an edge");
            writeln!(out, "l {} {}", a.index() + 1, b.index() + 1)?;
        }
        Ok(())
    })
    .map_err(io_error(path))
}

/// What `summary.json` holds.
#[derive(Serialize)]
struct Summary<'a> {
    faces: usize,
    mean_edge_length: f64,
    distance: f64,
    grown_regions: usize,
    regions: usize,
    surface_area: f64,
    min_area: f64,
    important: Vec<&'a ImportantSummary>,
    /// The supporting planes (coplanar important regions share one): normal and offset.
    supporting_planes: Vec<([f64; 3], f64)>,
    edges: Vec<(usize, usize, f64)>,
    times_seconds: Times,
}

#[derive(Serialize)]
struct ImportantSummary {
    region: RegionId,
    faces: usize,
    area: f64,
    normal: [f64; 3],
    offset: f64,
    /// Index of its supporting plane in `supporting_planes`.
    support: usize,
    /// A closing plane: under the importance threshold, clean, bordering an important region.
    closing: bool,
}

#[derive(Serialize)]
struct Times {
    topology: f64,
    planarity: f64,
    segmentation: f64,
    structure: f64,
}

impl From<StageTimes> for Times {
    fn from(t: StageTimes) -> Self {
        Self {
            topology: t.topology.as_secs_f64(),
            planarity: t.planarity.as_secs_f64(),
            segmentation: t.segmentation.as_secs_f64(),
            structure: t.structure.as_secs_f64(),
        }
    }
}

fn write_summary(path: &Path, analysis: &Analysis) -> Result<(), WriteError> {
    let (seg, structure) = (&analysis.segmentation, &analysis.structure);
    let important: Vec<ImportantSummary> = structure
        .regions()
        .map(|r| ImportantSummary {
            region: r.region,
            faces: r.faces.len(),
            area: r.area,
            normal: r.plane.normal,
            offset: r.plane.offset,
            support: r.support,
            closing: r.closing,
        })
        .collect();
    let graph = &structure.graph;
    let summary = Summary {
        faces: seg.face_region.len(),
        mean_edge_length: seg.mean_edge_length,
        distance: seg.distance,
        grown_regions: seg.grown_count,
        regions: seg.regions.len(),
        surface_area: structure.surface_area,
        min_area: structure.min_area,
        important: important.iter().collect(),
        supporting_planes: structure
            .planes
            .iter()
            .map(|p| (p.normal, p.offset))
            .collect(),
        edges: graph
            .edge_indices()
            .map(|e| {
                let (a, b) = graph.edge_endpoints(e).expect("an edge");
                (a.index(), b.index(), graph[e])
            })
            .collect(),
        times_seconds: analysis.times.into(),
    };
    crate::mesh::atomic_write(path, |out| {
        serde_json::to_writer_pretty(&mut *out, &summary).map_err(std::io::Error::other)
    })
    .map_err(io_error(path))
}
