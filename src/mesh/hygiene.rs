//! Input hygiene: a new, clean triangle mesh and a record of every change.
//!
//! 1. Polygons are triangulated ([`super::triangulate`]).
//! 2. Vertices at exactly the same position (bit for bit, with −0 = +0)
//!    are merged into the first of them.
//! 3. Triangles with a repeated vertex or exactly collinear corners (zero
//!    area, decided by exact orientation predicates, not a tolerance) are
//!    dropped.
//! 4. Triangles on the same three vertices as an earlier one, in either
//!    orientation, are dropped.
//! 5. Vertices that no remaining triangle uses are removed.
//!
//! The input is not modified; [`Cleaned`] maps every output vertex and
//! triangle back to the stored ones.

use std::collections::{HashMap, HashSet};

use robust::{Coord, orient2d};

use super::error::ReadErrorKind;
use super::triangulate::Triangulator;
use super::{FaceId, Point3, PolygonMesh, TriangleMesh, VertexId};

/// What hygiene found and changed, for the report.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct HygieneCounts {
    /// Vertices as stored in the file.
    pub stored_vertices: usize,
    /// Faces as stored in the file.
    pub stored_faces: usize,
    /// Stored faces with more than three vertices, triangulated on read.
    pub polygons_triangulated: usize,
    /// Triangles those polygons gave.
    pub triangles_from_polygons: usize,
    /// Vertices merged into an earlier vertex at exactly the same position.
    pub duplicate_vertices_merged: usize,
    /// Vertices used by no remaining triangle (isolated in the file, or left by dropped faces).
    pub unreferenced_vertices_removed: usize,
    /// Triangles dropped for zero area (a repeated vertex or collinear corners).
    pub degenerate_triangles_dropped: usize,
    /// Triangles dropped because an earlier triangle has the same three vertices.
    pub repeated_triangles_dropped: usize,
}

/// A cleaned mesh with the way back to the stored one.
#[derive(Clone, Debug)]
pub struct Cleaned {
    /// The clean triangle mesh.
    pub mesh: TriangleMesh,
    /// What was changed.
    pub counts: HygieneCounts,
    /// For each stored vertex, the vertex of `mesh` it became (None: removed).
    pub vertex_map: Vec<Option<VertexId>>,
    /// For each triangle of `mesh`, the stored face it comes from.
    pub face_origin: Vec<FaceId>,
}

/// Triangulates and cleans a polygon mesh; see the module documentation.
///
/// # Errors
/// [`ReadErrorKind::NonFinite`], [`ReadErrorKind::IndexOutOfRange`] or
/// [`ReadErrorKind::FaceTooSmall`] for a mesh that no reader would return,
/// and [`ReadErrorKind::NoValidFaces`] when no triangle is left.
pub fn clean(input: &PolygonMesh) -> Result<Cleaned, ReadErrorKind> {
    validate(input)?;
    let mut counts = HygieneCounts {
        stored_vertices: input.positions.len(),
        stored_faces: input.face_count(),
        ..HygieneCounts::default()
    };
    let (unique, positions) = merge_duplicates(&input.positions);
    counts.duplicate_vertices_merged = input.positions.len() - positions.len();
    let (triangles, origin) = triangulate(input, &mut counts);
    let (triangles, origin) =
        drop_bad_triangles(&positions, &unique, triangles, origin, &mut counts);
    if triangles.is_empty() {
        return Err(ReadErrorKind::NoValidFaces {
            faces: input.face_count(),
        });
    }
    let (mesh, used) = compact(positions, triangles);
    counts.unreferenced_vertices_removed = used.iter().filter(|u| u.is_none()).count();
    let vertex_map = unique.iter().map(|&u| used[u as usize]).collect();
    Ok(Cleaned {
        mesh,
        counts,
        vertex_map,
        face_origin: origin,
    })
}

fn validate(input: &PolygonMesh) -> Result<(), ReadErrorKind> {
    for (vertex, p) in input.positions.iter().enumerate() {
        super::check_position(p, vertex)?;
    }
    if input.positions.len() > u32::MAX as usize {
        return Err(ReadErrorKind::TooLarge("vertices"));
    }
    let vertices = input.positions.len();
    for (face, f) in input.faces().enumerate() {
        if f.len() < 3 {
            return Err(ReadErrorKind::FaceTooSmall {
                face,
                count: f.len(),
            });
        }
        if let Some(v) = f.iter().find(|v| v.index() >= vertices) {
            return Err(ReadErrorKind::IndexOutOfRange {
                face,
                index: v.0 as i64,
                vertices,
                one_based: false,
            });
        }
    }
    Ok(())
}

/// Maps each stored vertex to the first vertex at its exact position;
/// returns that map and the distinct positions in first-seen order.
fn merge_duplicates(positions: &[Point3]) -> (Vec<u32>, Vec<Point3>) {
    let key = |p: &Point3| p.map(|c| if c == 0.0 { 0u64 } else { c.to_bits() });
    let mut first: HashMap<[u64; 3], u32> = HashMap::with_capacity(positions.len());
    let mut distinct = Vec::with_capacity(positions.len());
    let unique = positions
        .iter()
        .map(|p| {
            *first.entry(key(p)).or_insert_with(|| {
                distinct.push(*p);
                distinct.len() as u32 - 1
            })
        })
        .collect();
    (unique, distinct)
}

/// Triangles on stored vertex ids, with the stored face each comes from.
fn triangulate(
    input: &PolygonMesh,
    counts: &mut HygieneCounts,
) -> (Vec<[VertexId; 3]>, Vec<FaceId>) {
    let mut triangulator = Triangulator::default();
    let mut triangles = Vec::with_capacity(input.face_count());
    let mut origin = Vec::with_capacity(input.face_count());
    for (f, face) in input.faces().enumerate() {
        let before = triangles.len();
        triangulator.triangulate(&input.positions, face, &mut triangles);
        if face.len() > 3 {
            counts.polygons_triangulated += 1;
            counts.triangles_from_polygons += triangles.len() - before;
        }
        origin.resize(triangles.len(), FaceId(f as u32));
    }
    (triangles, origin)
}

fn drop_bad_triangles(
    positions: &[Point3],
    unique: &[u32],
    triangles: Vec<[VertexId; 3]>,
    origin: Vec<FaceId>,
    counts: &mut HygieneCounts,
) -> (Vec<[VertexId; 3]>, Vec<FaceId>) {
    let mut seen = HashSet::with_capacity(triangles.len());
    let mut kept = Vec::with_capacity(triangles.len());
    let mut kept_origin = Vec::with_capacity(triangles.len());
    for (t, o) in triangles.into_iter().zip(origin) {
        let t = t.map(|v| VertexId(unique[v.index()]));
        if is_degenerate(positions, t) {
            counts.degenerate_triangles_dropped += 1;
            continue;
        }
        let mut key = t.map(|v| v.0);
        key.sort_unstable();
        if !seen.insert(key) {
            counts.repeated_triangles_dropped += 1;
            continue;
        }
        kept.push(t);
        kept_origin.push(o);
    }
    (kept, kept_origin)
}

/// Whether a triangle has zero area: a repeated vertex, or corners that are
/// exactly collinear (all three coordinate projections have exactly zero
/// orientation, i.e. the cross product is exactly zero).
pub(crate) fn is_degenerate(positions: &[Point3], [a, b, c]: [VertexId; 3]) -> bool {
    if a == b || b == c || a == c {
        return true;
    }
    let [p, q, r] = [a, b, c].map(|v| positions[v.index()]);
    [(0, 1), (1, 2), (2, 0)].iter().all(|&(u, v)| {
        let at = |p: Point3| Coord { x: p[u], y: p[v] };
        orient2d(at(p), at(q), at(r)) == 0.0
    })
}

/// Removes unreferenced vertices; returns the mesh and, per distinct vertex, its new id.
fn compact(
    positions: Vec<Point3>,
    triangles: Vec<[VertexId; 3]>,
) -> (TriangleMesh, Vec<Option<VertexId>>) {
    let mut used = vec![None; positions.len()];
    for t in &triangles {
        for v in t {
            used[v.index()] = Some(VertexId(0));
        }
    }
    let mut kept = Vec::with_capacity(positions.len());
    for (slot, p) in used.iter_mut().zip(positions) {
        if slot.is_some() {
            *slot = Some(VertexId(kept.len() as u32));
            kept.push(p);
        }
    }
    let triangles = triangles
        .into_iter()
        .map(|t| t.map(|v| used[v.index()].expect("used vertex")))
        .collect();
    (
        TriangleMesh {
            positions: kept,
            triangles,
        },
        used,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mesh(positions: &[Point3], faces: &[&[u32]]) -> PolygonMesh {
        let mut m = PolygonMesh {
            positions: positions.to_vec(),
            ..Default::default()
        };
        for f in faces {
            m.push_face(f.iter().copied().map(VertexId));
        }
        m
    }

    #[test]
    fn merges_exact_duplicates_only() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [-0.0, 1.0, 0.0],
            [1.0 + f64::EPSILON, 0.0, 0.0],
        ];
        let c = clean(&mesh(&p, &[&[0, 1, 2], &[0, 4, 3]])).unwrap();
        assert_eq!(c.counts.duplicate_vertices_merged, 1);
        assert_eq!(c.mesh.positions.len(), 4);
        assert_eq!(c.vertex_map[3], c.vertex_map[2]);
        assert_ne!(c.vertex_map[4], c.vertex_map[1]);
    }

    #[test]
    fn drops_degenerate_and_repeated_triangles_and_isolated_vertices() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 0.0, 0.0],
            [5.0, 5.0, 5.0],
            [0.0, 1.0, 0.0],
        ];
        let faces: &[&[u32]] = &[&[0, 1, 2], &[2, 1, 0], &[0, 1, 3], &[2, 5, 0], &[1, 2, 5]];
        let c = clean(&mesh(&p, faces)).unwrap();
        assert_eq!(c.counts.repeated_triangles_dropped, 1);
        assert_eq!(c.counts.degenerate_triangles_dropped, 3);
        assert_eq!(c.counts.unreferenced_vertices_removed, 2);
        assert_eq!(c.mesh.triangles.len(), 1);
        assert_eq!(c.face_origin, [FaceId(0)]);
        assert_eq!(c.vertex_map[4], None);
    }

    #[test]
    fn collinearity_is_exact() {
        // Nearly collinear in f64 terms, but not exactly: kept.
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 1.0],
            [0.5, 0.5, 0.5 + f64::EPSILON],
        ];
        assert!(!is_degenerate(&p, [0, 1, 2].map(VertexId)));
        // Exactly collinear (p, 3p, 6p with dyadic coordinates), off every axis: dropped.
        let p = [[0.5, 0.25, 1.0], [1.5, 0.75, 3.0], [3.0, 1.5, 6.0]];
        assert!(is_degenerate(&p, [0, 1, 2].map(VertexId)));
    }

    #[test]
    fn nothing_left_is_an_error() {
        let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        assert!(matches!(
            clean(&mesh(&p, &[&[0, 1, 2]])),
            Err(ReadErrorKind::NoValidFaces { faces: 1 })
        ));
    }

    #[test]
    fn polygons_are_counted() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let c = clean(&mesh(&p, &[&[0, 1, 2, 3]])).unwrap();
        assert_eq!(
            (
                c.counts.polygons_triangulated,
                c.counts.triangles_from_polygons
            ),
            (1, 2)
        );
        assert_eq!(c.face_origin, [FaceId(0), FaceId(0)]);
    }
}
