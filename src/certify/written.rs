//! The certificate of a file as written: what its reader gets.
//!
//! The exact certificate ([`crate::certify::Certificate`]) is about the
//! model on the scaffold's rational vertices. Writing rounds them: to f64
//! for OFF, OBJ and PLY, to the 1 mm grid of the CityJSON transform (with
//! welding and sliver dropping), and a reader then merges equal positions
//! and triangulates the polygons again. Any of these can break validity
//! (two corners rounded onto one, a polygon whose rounded corners no
//! longer triangulate into a closed surface). [`certify_bytes`] reads the
//! file's bytes back with structura's own readers (the hygiene and
//! triangulation every command applies, [`crate::io`]) and certifies
//! what they give, its f64 coordinates taken as exact rationals:
//! watertight, 2-manifold, consistently and outwardly oriented, and
//! without self-intersections decided exactly
//! ([`super::certificate::mesh_self_intersections`]). A certificate is
//! topological, and scaling or moving keeps it, so [`misplaced`] checks
//! that the file as read back lies where the model does.

use std::path::Path;

use crate::candidates::scaffold::Scaffold;
use crate::certify::Certificate;
use crate::exact::{Number, Rational, Sign};
use crate::geometry::boxes::bounds;
use crate::io::{CITYJSON_PLANARITY, InputError, InputFormat, building_mesh};
use crate::mesh::{self, HygieneCounts, MeshReport, PolygonMesh, TriangleMesh};

use crate::assembly::Assembled;

/// Why a file as read back does not lie where the model does: its
/// bounding box `read` farther than `step` (the written grid) from the
/// bounding box of the model's `positions` on some axis; None when it
/// lies there. (Welding on the grid moves a corner by less than a step.)
pub fn misplaced(
    read: &mesh::BoundingBox,
    positions: impl IntoIterator<Item = [f64; 3]>,
    step: f64,
) -> Option<String> {
    let [min, max] = bounds(positions);
    let off = (0..3)
        .map(|i| {
            (read.min[i] - min[i])
                .abs()
                .max((read.max[i] - max[i]).abs())
        })
        .fold(0.0, f64::max);
    // Written so that a NaN offset is misplaced too.
    (off.is_nan() || off > step).then(|| {
        format!(
            "the file as read back spans {:?} .. {:?}, the model {min:?} .. {max:?}",
            read.min, read.max
        )
    })
}

/// The CityJSON grid (`cityjson::grid_scale`) of a file holding
/// `positions`: the step [`misplaced`] allows. (Mesh files keep f64
/// coordinates; the step bounds what their check allows too.)
pub fn grid_of(positions: impl IntoIterator<Item = [f64; 3]>) -> f64 {
    let [min, max] = bounds(positions);
    crate::assembly::cityjson::grid_scale((0..3).map(|i| max[i] - min[i]).fold(0.0, f64::max))
}

/// The certificate of a triangle mesh, its coordinates taken as exact.
pub fn certify_mesh(mesh: &TriangleMesh) -> Certificate {
    let topology = mesh::Topology::new(mesh);
    let report = MeshReport::with_topology(mesh, &topology, &HygieneCounts::default());
    let outward = super::mesh_outward_exactly(mesh, &topology, &report);
    let self_intersections = super::certificate::mesh_self_intersections::<Rational>(mesh).len();
    Certificate {
        report,
        outward,
        self_intersections,
    }
}

/// The certificate of the file `path` would hold with these bytes (its
/// format from its extension), as structura's readers read it back: for
/// CityJSON, every building on its own (two buildings may share a
/// corner), the first that fails or else the last.
///
/// # Errors
/// [`InputError`] when the bytes cannot be read back at all.
pub fn certify_bytes(path: &Path, bytes: &[u8]) -> Result<Certificate, InputError> {
    match InputFormat::of(path)? {
        InputFormat::Mesh(format) => {
            let stored = mesh::read_mesh_bytes(path, format, bytes)?;
            let cleaned = mesh::clean(&stored).map_err(|kind| mesh::ReadError {
                path: path.to_path_buf(),
                location: None,
                kind,
            })?;
            Ok(certify_mesh(&cleaned.mesh))
        }
        InputFormat::CityJson | InputFormat::CityJsonSeq => {
            let mut last = certify_mesh(&TriangleMesh::default());
            for (_, certificate) in certify_buildings(path, bytes)? {
                last = certificate?;
                if !last.is_valid() {
                    break;
                }
            }
            Ok(last)
        }
    }
}

/// Each building's certificate in CityJSON bytes, read back as
/// [`certify_bytes`] reads them, or why the building cannot be read.
///
/// # Errors
/// [`InputError`] when the bytes are no CityJSON.
#[allow(clippy::type_complexity)]
pub fn certify_buildings(
    path: &Path,
    bytes: &[u8],
) -> Result<Vec<(String, Result<Certificate, InputError>)>, InputError> {
    // Twice: as written, without repair (what any reader gets: a repair
    // a reader would need is a defect of the file), and as `info`,
    // `compare` and `simplify` read it, with the reader's repairs, which
    // must read the building and certify it too. A 1 cm cube was certified
    // without repair and then unreadable by `info`, whose 1 cm tolerance
    // took its opposite faces for a wall two parts share (issue 34).
    let buildings =
        crate::io::cityjson::read_cityjson_bytes_strict(path, bytes, CITYJSON_PLANARITY)?;
    let lenient = crate::io::cityjson::read_cityjson_bytes(path, bytes, CITYJSON_PLANARITY)?;
    use rayon::prelude::*;
    Ok(buildings
        .par_iter()
        .map(|b| {
            let read_back = lenient
                .iter()
                .find(|l| l.id == b.id)
                .map(|l| building_mesh(path, l, usize::MAX).map(|c| certify_mesh(&c.mesh)));
            let certificate = building_mesh(path, b, usize::MAX).map(|c| certify_mesh(&c.mesh));
            let certificate = match (certificate, read_back) {
                (Ok(c), Some(Ok(r))) if c.is_valid() && !r.is_valid() => Ok(r),
                (Ok(_), Some(Err(e))) => Err(e),
                (c, _) => c,
            };
            (b.id.clone(), certificate)
        })
        .collect())
}

/// What [`weld`] changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Welded {
    /// Vertices at the position of an earlier one, made one with it.
    pub vertices_merged: usize,
    /// Faces left with fewer than three corners, dropped.
    pub faces_dropped: usize,
}

/// Whether `points`, their f64 coordinates taken as exact rationals, lie
/// on one plane (true for fewer than four points, or all on one line).
/// Rounding a polygon's corners to f64 can move them off its plane; a
/// reader then triangulates it its own way, which may cross a neighbour,
/// so such polygons are written as their exact triangles instead.
pub fn exactly_coplanar(points: &[[f64; 3]]) -> bool {
    let exact: Vec<[Rational; 3]> = points
        .iter()
        .map(|p| p.map(|c| Rational::from_f64(c).expect("written coordinates are finite")))
        .collect();
    let Some(a) = exact.first() else {
        return true;
    };
    let minus = |p: &[Rational; 3]| [0, 1, 2].map(|i| p[i].sub(&a[i]));
    let cross = |u: &[Rational; 3], v: &[Rational; 3]| {
        [0, 1, 2].map(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            u[j].mul(&v[k]).sub(&u[k].mul(&v[j]))
        })
    };
    let dot = |u: &[Rational; 3], v: &[Rational; 3]| {
        u[0].mul(&v[0]).add(&u[1].mul(&v[1])).add(&u[2].mul(&v[2]))
    };
    let edges: Vec<[Rational; 3]> = exact[1..].iter().map(minus).collect();
    let Some(normal) = edges.iter().enumerate().find_map(|(i, u)| {
        edges[i + 1..]
            .iter()
            .map(|v| cross(u, v))
            .find(|n| n.iter().any(|c| c.sign() != Sign::Zero))
    }) else {
        return true;
    };
    edges.iter().all(|e| dot(&normal, e).sign() == Sign::Zero)
}

/// `mesh` with the vertices at equal positions made one (distinct exact
/// corners that rounding to f64 put on one point, where four planes
/// nearly meet), faces losing repeated consecutive corners, and faces left
/// with fewer than three dropped: the repair of what rounding collapsed,
/// before the file is certified. Vertices are numbered in order of first
/// use.
pub fn weld(mesh: &PolygonMesh) -> (PolygonMesh, Welded) {
    let mut out = PolygonMesh::default();
    let mut number: std::collections::HashMap<[u64; 3], mesh::VertexId> = Default::default();
    let mut welded = Welded::default();
    let mut seen = vec![false; mesh.positions.len()];
    for f in 0..mesh.offsets.len() - 1 {
        let face = &mesh.indices[mesh.offsets[f]..mesh.offsets[f + 1]];
        let mut ring: Vec<mesh::VertexId> = Vec::with_capacity(face.len());
        for v in face {
            let p = mesh.positions[v.index()];
            let key = p.map(|c| (c + 0.0).to_bits());
            let next = mesh::VertexId(number.len() as u32);
            let id = *number.entry(key).or_insert_with(|| {
                out.positions.push(p);
                next
            });
            if !std::mem::replace(&mut seen[v.index()], true) && id != next {
                welded.vertices_merged += 1;
            }
            if ring.last() != Some(&id) {
                ring.push(id);
            }
        }
        while ring.len() > 1 && ring.first() == ring.last() {
            ring.pop();
        }
        if ring.len() < 3 {
            welded.faces_dropped += 1;
        } else {
            out.push_face(ring);
        }
    }
    (out, welded)
}

/// How a model's faces are written to OFF, OBJ and PLY.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Faces {
    /// Its polygons (one with holes as its triangles: these formats have
    /// no holes).
    Polygons,
    /// Its polygons, those whose rounded corners are not exactly coplanar
    /// ([`exactly_coplanar`]) as their exact triangles.
    Split,
    /// Its exact triangles.
    Triangles,
}

/// A model's mesh file (OFF, OBJ, PLY) as [`mesh_file`] renders it.
#[derive(Debug)]
pub struct MeshFile {
    /// The file's bytes.
    pub bytes: Vec<u8>,
    /// How its faces were written.
    pub faces: Faces,
    /// What welding changed.
    pub welded: Welded,
    /// Polygons without holes written as their exact triangles.
    pub polygons_split: usize,
    /// The certificate of the bytes as read back ([`certify_bytes`]).
    pub certificate: Result<Certificate, InputError>,
}

/// The model's faces as `faces` asks, each position mapped by `to_file`
/// (the output's axes) and welded ([`weld`]), with the number of polygons
/// split.
fn model_mesh<N: Number>(
    assembled: &Assembled,
    scaffold: &Scaffold<N>,
    faces: Faces,
    to_file: impl Fn([f64; 3]) -> [f64; 3],
) -> (PolygonMesh, Welded, usize) {
    let (mut mesh, split) = match faces {
        Faces::Polygons => (assembled.polygon_mesh(scaffold), 0),
        Faces::Split => assembled.polygon_mesh_with(scaffold, |c| !exactly_coplanar(c)),
        Faces::Triangles => (
            PolygonMesh::from_triangles(&assembled.triangle_mesh(scaffold)),
            0,
        ),
    };
    mesh.positions.iter_mut().for_each(|p| *p = to_file(*p));
    let (mesh, welded) = weld(&mesh);
    (mesh, welded, split)
}

/// The model as the mesh file `path` names, certified as read back: its
/// exact triangles when `triangulate`, else its polygons, and when those
/// do not pass, the polygons that rounding bent split into their exact
/// triangles ([`Faces::Split`]; kept only when that file passes). The
/// caller writes the bytes only when the certificate is valid.
///
/// # Errors
/// The writer's error kind (an unknown format, an invalid mesh).
pub fn mesh_file<N: Number>(
    path: &Path,
    assembled: &Assembled,
    scaffold: &Scaffold<N>,
    triangulate: bool,
    to_file: impl Fn([f64; 3]) -> [f64; 3] + Copy,
) -> Result<MeshFile, mesh::WriteError> {
    let render = |faces| -> Result<MeshFile, mesh::WriteError> {
        let (mesh, welded, polygons_split) = model_mesh(assembled, scaffold, faces, to_file);
        let bytes = mesh_bytes(path, &mesh)?;
        let certificate = certify_bytes(path, &bytes);
        Ok(MeshFile {
            bytes,
            faces,
            welded,
            polygons_split,
            certificate,
        })
    };
    if triangulate {
        return render(Faces::Triangles);
    }
    let whole = render(Faces::Polygons)?;
    if whole.certificate.as_ref().is_ok_and(Certificate::is_valid) {
        return Ok(whole);
    }
    let split = render(Faces::Split)?;
    let passes = split.certificate.as_ref().is_ok_and(Certificate::is_valid);
    Ok(if passes && split.polygons_split > 0 {
        split
    } else {
        whole
    })
}

/// The bytes of `mesh` in the format of `path`'s extension, as
/// [`mesh::write_mesh`] writes them.
///
/// # Errors
/// The writer's error kind (an unknown or unwritable format, an invalid mesh).
pub fn mesh_bytes(path: &Path, mesh: &PolygonMesh) -> Result<Vec<u8>, mesh::WriteError> {
    let fail = |kind| mesh::WriteError {
        path: path.to_path_buf(),
        kind,
    };
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_default();
    let format = mesh::Format::from_extension(&extension)
        .ok_or_else(|| fail(mesh::WriteErrorKind::UnknownFormat(extension)))?;
    let mut bytes = Vec::new();
    mesh::write_mesh_to(&mut bytes, mesh, format, mesh::PlyEncoding::default()).map_err(fail)?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::VertexId;

    #[test]
    fn a_file_at_another_scale_is_misplaced() {
        let model = [[100.0, 200.0, 0.0], [109.0, 203.0, 2.5]];
        let at = |min: [f64; 3], max: [f64; 3]| mesh::BoundingBox {
            min,
            max,
            diagonal: 0.0,
        };
        // Rounded to the 1e-4 grid: in place.
        let rounded = at([100.0, 200.0, 0.0], [109.0, 203.00004, 2.49996]);
        assert_eq!(misplaced(&rounded, model, 1e-4), None);
        // Written at a tenth of its size (the 2026-12-17 CityJSON bug).
        let shrunk = at([100.0, 200.0, 0.0], [100.9, 200.3, 0.25]);
        assert!(misplaced(&shrunk, model, 1e-4).is_some());
        // Moved by two grid steps.
        let moved = at([100.0002, 200.0, 0.0], [109.0002, 203.0, 2.5]);
        assert!(misplaced(&moved, model, 1e-4).is_some());
    }

    /// A tetrahedron, outward.
    fn tetrahedron(apex: [f64; 3]) -> TriangleMesh {
        TriangleMesh {
            positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], apex],
            triangles: [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]]
                .map(|t| t.map(VertexId))
                .to_vec(),
        }
    }

    #[test]
    fn a_closed_outward_mesh_is_certified_and_a_flipped_or_crossing_one_is_not() {
        assert!(certify_mesh(&tetrahedron([0.0, 0.0, 1.0])).is_valid());
        let mut flipped = tetrahedron([0.0, 0.0, 1.0]);
        flipped.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        assert!(!certify_mesh(&flipped).outward);
        // Two closed tetrahedra through each other: closed and outward,
        // but their faces cross.
        let mut two = tetrahedron([0.0, 0.0, 1.0]);
        let other = tetrahedron([0.0, 0.0, 1.0]);
        let base = two.positions.len() as u32;
        two.positions.extend(
            other
                .positions
                .iter()
                .map(|p| [p[0] + 0.25, p[1] + 0.25, p[2] - 0.25]),
        );
        two.triangles.extend(
            other
                .triangles
                .iter()
                .map(|t| t.map(|v| VertexId(v.0 + base))),
        );
        let c = certify_mesh(&two);
        assert!(c.report.watertight && c.outward);
        assert!(c.self_intersections > 0);
    }

    /// Issue 34, item 13: outward was the sign of MeshReport's f64 volume.
    /// A tetrahedron of 1e-110 has an f64 volume of 0 (the products
    /// underflow), so it was "not outward"; the exact sum says it is, and
    /// says its mirror image is not.
    #[test]
    fn outward_is_decided_exactly_where_the_f64_volume_underflows() {
        let mut tiny = tetrahedron([0.0, 0.0, 1.0]);
        tiny.positions
            .iter_mut()
            .for_each(|p| *p = p.map(|c| c * 1e-110));
        let report = MeshReport::new(&tiny, &HygieneCounts::default());
        assert_eq!(
            report.volume,
            Some(0.0),
            "the f64 volume this test relies on"
        );
        let c = certify_mesh(&tiny);
        assert!(c.outward && c.is_valid(), "{}", c.verdict());
        tiny.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        assert!(!certify_mesh(&tiny).outward);
        // Each component on its own: one outward, one inward is not outward.
        let mut two = tetrahedron([0.0, 0.0, 1.0]);
        let base = two.positions.len() as u32;
        two.positions
            .extend(tiny.positions.iter().map(|p| [p[0] + 5.0, p[1], p[2]]));
        two.triangles.extend(
            tiny.triangles
                .iter()
                .map(|t| t.map(|v| VertexId(v.0 + base))),
        );
        let c = certify_mesh(&two);
        assert_eq!(c.report.components, 2);
        assert!(!c.outward);
    }

    #[test]
    fn coplanarity_of_rounded_corners_is_decided_exactly() {
        let (x, y) = (5.8e6, 4.0e5);
        let square = [
            [x, y, 10.0],
            [x + 1.0, y, 10.0],
            [x + 1.0, y + 1.0, 11.0],
            [x, y + 1.0, 11.0],
        ];
        assert!(exactly_coplanar(&square));
        // One corner a unit in the last place off the plane.
        let mut off = square;
        off[2][2] = f64::from_bits(off[2][2].to_bits() + 1);
        assert!(!exactly_coplanar(&off));
        // Collinear leading corners, repeated corners and triangles.
        let line = [
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        assert!(exactly_coplanar(&line));
        assert!(exactly_coplanar(&[
            [0.0; 3],
            [0.0; 3],
            [1.0, 2.0, 3.0],
            [1.0, 2.0, 3.0]
        ]));
        assert!(exactly_coplanar(&off[..3]));
        let mut bent = line;
        bent[4][2] = 1e-300;
        assert!(!exactly_coplanar(&bent));
    }

    #[test]
    fn welding_merges_equal_positions_and_drops_collapsed_faces() {
        let mut mesh = PolygonMesh {
            positions: vec![
                [0.0; 3],
                [1.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [-0.0, 0.0, 0.0],
            ],
            ..PolygonMesh::default()
        };
        mesh.push_face([0, 1, 2, 3].map(VertexId));
        mesh.push_face([1, 2, 4].map(VertexId));
        mesh.push_face([4, 2, 3, 0].map(VertexId));
        let (out, welded) = weld(&mesh);
        assert_eq!(
            out.positions,
            vec![[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]]
        );
        assert_eq!(out.indices, [0, 1, 2, 0, 1, 2].map(VertexId).to_vec());
        assert_eq!(out.offsets, vec![0, 3, 6]);
        // Vertex 2 onto 1, and -0 onto 0; the sliver (1, 2, 4) collapses.
        assert_eq!(
            welded,
            Welded {
                vertices_merged: 2,
                faces_dropped: 1
            }
        );
    }

    #[test]
    fn the_bytes_are_certified_as_read_back() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.off");
        let mesh = PolygonMesh::from_triangles(&tetrahedron([0.0, 0.0, 1.0]));
        let bytes = mesh_bytes(&path, &mesh).unwrap();
        assert!(certify_bytes(&path, &bytes).unwrap().is_valid());
        // The apex rounded onto the base's corner: the reader merges
        // them, drops the degenerate triangles, and the rest is open.
        let collapsed = PolygonMesh::from_triangles(&tetrahedron([0.0, 0.0, 0.0]));
        let bytes = mesh_bytes(&path, &collapsed).unwrap();
        let c = certify_bytes(&path, &bytes);
        assert!(c.is_err() || !c.unwrap().is_valid());
    }

    #[test]
    fn a_cityjson_file_that_reads_only_after_repair_is_not_certified() {
        // A unit cube missing its top: the reader closes the gap, the certificate does not.
        let text = r#"{"type":"CityJSON","version":"2.0",
          "vertices":[[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,1],[1,0,1],[1,1,1],[0,1,1]],
          "CityObjects":{"a":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2.2",
            "boundaries":[[[0,3,2,1]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]}]}}}"#;
        let path = Path::new("open.city.json");
        let read = crate::io::cityjson::read_cityjson_bytes(path, text.as_bytes(), 0.01).unwrap();
        assert!(read[0].model.is_ok());
        assert_eq!(read[0].repairs.gaps_closed, 1);
        // The file as written is open: not certified, though `info`'s
        // reading (which closes the gap) would be.
        let c = certify_bytes(path, text.as_bytes()).unwrap();
        assert!(!c.report.watertight && !c.is_valid());
    }
}
