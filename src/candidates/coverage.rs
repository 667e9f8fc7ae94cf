//! Stage: how much of each candidate face the input mesh covers.
//!
//! For a candidate on the supporting plane of region `r`, the triangles of
//! `r` are projected orthogonally onto the plane (in the plane's 2D frame,
//! so 2D areas times the frame's area factor are true areas on the plane).
//! - *Covered area* = Σ area(candidate ∩ projected triangle): each
//!   triangle clips the candidate's outer ring and holes (Sutherland–Hodgman
//!   against the triangle's three edges, which gives the exact area of the
//!   intersection for any ring, convex or not), holes counting negatively.
//!   This is right for non-convex candidates and for triangles that contain
//!   candidate vertices, unlike the convex hull of inside points the
//!   original implementation used.
//! - *Support* = the number of `r`'s triangles whose projected centroid lies
//!   inside the candidate (inside the outer ring and in no hole).
//!
//! Coverage is a score, so it is computed in f64 from the exact vertices
//! (`../shared/DESIGN.md`). Triangles are found through an R-tree of their
//! 2D bounding boxes (rstar), so the cost is near-linear in the number of
//! triangles plus the number of (candidate, triangle) overlaps.

use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{AABB, RTree};
use serde::Serialize;

use crate::candidates::arrangement::Candidates;
use crate::candidates::scaffold::{PointId, Scaffold};
use crate::exact::{Frame, Number};
use crate::mesh::Point3;

/// Coverage of one candidate face.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Coverage {
    /// Area of the candidate covered by its region's projected triangles.
    pub covered_area: f64,
    /// Number of its region's triangles whose projected centroid lies inside it.
    pub support: usize,
}

/// The triangles given do not match the scaffold's region planes.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[error("{given} triangle lists given for {regions} region planes: give one list per region plane")]
pub struct CoverageError {
    /// Lists given.
    pub given: usize,
    /// Region planes of the scaffold.
    pub regions: usize,
}

type Point2 = [f64; 2];

/// The coverage of every candidate, given each region plane's triangles
/// (`triangles[i]` for region plane `i`).
///
/// # Errors
/// [`CoverageError`] when `triangles` has not one list per region plane.
pub fn coverage<N: Number>(
    scaffold: &Scaffold<N>,
    candidates: &Candidates,
    triangles: &[Vec<[Point3; 3]>],
) -> Result<Vec<Coverage>, CoverageError> {
    let regions = scaffold.region_count();
    if triangles.len() != regions {
        return Err(CoverageError {
            given: triangles.len(),
            regions,
        });
    }
    Ok(coverage_with(scaffold, candidates, |p, visit| {
        triangles[p].iter().for_each(|&t| visit(t));
    }))
}

/// As [`coverage`], with region plane `p`'s triangles handed one by one to
/// the visitor by `triangles_of(p, visitor)` when that plane's turn comes.
/// Planes are indexed one at a time and triangles projected as they come,
/// so only one plane's projected triangles and R-tree are held at once: at
/// 1M input faces (measured 2026-12-14, `structura simplify` of a generated
/// l-hip), copies of every plane's triangles in 3D and all planes' R-trees
/// held together had raised the process's peak from 247 MB to 386 MB.
pub fn coverage_with<N: Number>(
    scaffold: &Scaffold<N>,
    candidates: &Candidates,
    mut triangles_of: impl FnMut(usize, &mut dyn FnMut([Point3; 3])),
) -> Vec<Coverage> {
    let regions = scaffold.region_count();
    let positions: Vec<Point3> = scaffold.vertices.iter().map(|v| v.rounded).collect();
    let mut by_plane: Vec<Vec<usize>> = vec![Vec::new(); regions];
    for (i, face) in candidates.faces.iter().enumerate() {
        by_plane[face.plane.index()].push(i);
    }
    let mut result = vec![Coverage::default(); candidates.faces.len()];
    for (p, faces) in by_plane.iter().enumerate() {
        if faces.is_empty() {
            continue;
        }
        let frame = Frame::of(&scaffold.planes[p]);
        let mut projected = Vec::new();
        triangles_of(p, &mut |t| projected.push(project(&frame, t)));
        let index = PlaneTriangles::new(projected);
        for &i in faces {
            let face = &candidates.faces[i];
            let ring = |r: &[PointId]| {
                r.iter()
                    .map(|v| frame.project_f64(&positions[v.index()]))
                    .collect::<Vec<Point2>>()
            };
            let rings: Vec<Vec<Point2>> = std::iter::once(ring(&face.outer))
                .chain(face.holes.iter().map(|h| ring(h)))
                .collect();
            result[i] = index.cover(&rings, frame.area_factor());
        }
    }
    result
}

/// One plane's projected triangles (counter-clockwise) and their R-tree.
struct PlaneTriangles {
    triangles: Vec<[Point2; 3]>,
    tree: RTree<GeomWithData<Rectangle<Point2>, usize>>,
}

/// Triangle `t` in `frame`'s 2D coordinates, counter-clockwise.
fn project(frame: &Frame, t: [Point3; 3]) -> [Point2; 3] {
    let [a, b, c] = t.map(|p| frame.project_f64(&p));
    if cross(a, b, c) < 0.0 {
        [a, c, b]
    } else {
        [a, b, c]
    }
}

impl PlaneTriangles {
    fn new(triangles: Vec<[Point2; 3]>) -> Self {
        let boxes = triangles
            .iter()
            .enumerate()
            .map(|(i, t)| GeomWithData::new(Rectangle::from_aabb(envelope(t)), i))
            .collect();
        PlaneTriangles {
            triangles,
            tree: RTree::bulk_load(boxes),
        }
    }

    fn cover(&self, rings: &[Vec<Point2>], area_factor: f64) -> Coverage {
        let mut covered = 0.0;
        let mut support = 0;
        for hit in self
            .tree
            .locate_in_envelope_intersecting(&envelope(&rings[0]))
        {
            let t = &self.triangles[hit.data];
            covered += rings.iter().map(|r| signed_area(&clip(r, t))).sum::<f64>();
            let centroid = [
                (t[0][0] + t[1][0] + t[2][0]) / 3.0,
                (t[0][1] + t[1][1] + t[2][1]) / 3.0,
            ];
            if inside(&rings[0], centroid) && !rings[1..].iter().any(|h| inside(h, centroid)) {
                support += 1;
            }
        }
        Coverage {
            covered_area: covered.max(0.0) * area_factor,
            support,
        }
    }
}

fn envelope(points: &[Point2]) -> AABB<Point2> {
    AABB::from_points(points.iter())
}

fn cross(a: Point2, b: Point2, c: Point2) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn signed_area(ring: &[Point2]) -> f64 {
    0.5 * crate::exact::twice_area_f64(ring.iter().copied())
}

/// The part of `ring` left of each edge of the counter-clockwise triangle `t`.
fn clip(ring: &[Point2], t: &[Point2; 3]) -> Vec<Point2> {
    let mut out = ring.to_vec();
    for k in 0..3 {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        let input = std::mem::take(&mut out);
        for (i, &p) in input.iter().enumerate() {
            let q = input[(i + 1) % input.len()];
            let (sp, sq) = (cross(a, b, p), cross(a, b, q));
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let s = sp / (sp - sq);
                out.push([p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])]);
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

/// Whether `q` lies inside the ring (crossing number).
fn inside(ring: &[Point2], q: Point2) -> bool {
    let mut inside = false;
    for i in 0..ring.len() {
        let (p, r) = (ring[i], ring[(i + 1) % ring.len()]);
        if (p[1] > q[1]) != (r[1] > q[1])
            && q[0] < p[0] + (q[1] - p[1]) / (r[1] - p[1]) * (r[0] - p[0])
        {
            inside = !inside;
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_a_non_convex_ring_gives_the_intersection_area() {
        // An L-shaped ring (area 3) against a triangle covering its notch corner.
        let l = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let t = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]];
        assert!((signed_area(&clip(&l, &t)) - 3.0).abs() < 1e-12);
        // A triangle inside the notch covers nothing.
        let notch = [[1.2, 1.2], [1.9, 1.2], [1.2, 1.9]];
        assert!(signed_area(&clip(&l, &notch)).abs() < 1e-12);
        // A triangle (area 2) containing the reflex vertex (1, 1) and reaching
        // past the L: minus the notch part (0.5) and two corners past x = 2 and y = 2 (0.125 each).
        let over = [[0.5, 0.5], [2.5, 0.5], [0.5, 2.5]];
        assert!((signed_area(&clip(&l, &over)) - 1.25).abs() < 1e-12);
    }
}
