//! Splitting (not in the thesis): a plane that a region took whole, or
//! most of, becomes a region of its own.
//!
//! A small plane lying entirely within the distance threshold of a larger
//! neighbour is taken by it as it grows. On a generated chimney-dormer
//! house without noise, the dormer's flat top (1.2 % of the area, about
//! 2 × 2.5 m) lies within the threshold (0.5 m) of the roof it rises from,
//! and the roof region took all of it. Settling cannot give the faces back,
//! because no other region holds them, so the plane was lost.
//!
//! Within each region, the faces whose own normal is more than the merge
//! angle off the region's plane are grouped into edge-connected sets, each
//! of faces whose normals lie within 1° of its first face's: on a clean
//! plane they agree to rounding, and on a curved surface the sets stay
//! small. (With the merge angle, 10°, instead, a clean but curved mesh of
//! a pig in `../shared/data/bad` gave 41 planes instead of 22 and a binary
//! program CBC did not solve within 60 s.)
//! A set becomes a region of its own when three things hold:
//! - its area is at least `min_area`: half that of an important region,
//!   as `segment` calls it, because settling then gives the new region the
//!   rest of its plane that other regions hold (a noise-free hip end the
//!   two roofs beside it took, 3.0 and 1.5 m² of its 5.1 m², where an
//!   important region needs 3.4 m²);
//! - its plane, fitted to its vertices, is more than the merge angle off
//!   the region's;
//! - it fits that plane clearly better than the region's: the mean squared
//!   distance of its vertices is less than a quarter as large.
//!
//! Single triangles' normals scatter widely on noisy meshes, so such sets
//! form on clean ones: CAD models and noise-free generated buildings. The
//! sets are found on the labels before any is split off, so the result does
//! not depend on the order of regions.
//!
//! Measured with settling's trust in faces on their plane (`settle.rs`),
//! on the acceptance test of `tests/segment.rs`: seeds 0–3, 29 → 26 of 96
//! cases fail; seeds 0–11, 80 → 70 of 288. Issue 7's one-to-one test with
//! seeds 0–5: 102 → 84 of 288. With sets at least as large as an important
//! region (and grouped by the merge angle): 27, 73 and 94.

use std::collections::{BTreeSet, VecDeque};

use crate::mesh::{FaceId, Point3};
use crate::pca::Moments;
use crate::synth::geometry::{add, dot, sub};

use super::state::{Frame, Partition, RegionState};

/// How much better a set must fit its own plane than its region's (ratio
/// of the mean squared distances of its vertices).
const BETTER_FIT: f64 = 4.0;

/// Greatest angle between the normals of a set's faces and its first
/// face's, in degrees.
const SAME_DEGREES: f64 = 1.0;

/// Splits off the planes that regions took whole (see the module docs).
/// `min_area[f]` is the least area of a set split off that holds face `f`; a set's faces and
/// plane are compared with the region's by the merge angle
/// `merge_angle_degrees`. Returns whether any region was split.
pub(super) fn split(
    frame: &Frame,
    partition: &mut Partition,
    min_area: &[f64],
    merge_angle_degrees: f64,
) -> bool {
    let min_alignment = merge_angle_degrees.to_radians().cos();
    let same = SAME_DEGREES.to_radians().cos();
    let mut seen = vec![false; frame.mesh.face_count()];
    let mut found = Vec::new();
    for (r, region) in partition.regions.iter().enumerate() {
        let Some(region) = region else { continue };
        let off = |n: Point3| dot(n, region.plane.normal).abs() < min_alignment;
        for &start in &region.faces {
            let normal = frame.unit_normal(start);
            if seen[start.index()] || !off(normal) {
                continue;
            }
            seen[start.index()] = true;
            let mut set = vec![start];
            let mut queue = VecDeque::from([start]);
            while let Some(f) = queue.pop_front() {
                for g in frame.topology.face_neighbours(f) {
                    let i = g.index();
                    if seen[i] || partition.label[i] != r as u32 {
                        continue;
                    }
                    let n = frame.unit_normal(g);
                    if off(n) && dot(n, normal) >= same {
                        seen[i] = true;
                        set.push(g);
                        queue.push_back(g);
                    }
                }
            }
            let area: f64 = set.iter().map(|&f| frame.mesh.face_area(f)).sum();
            if area < min_area[start.index()] {
                continue;
            }
            let Some(own) = own_region(frame, set) else {
                continue;
            };
            let (normal, offset) = (own.plane.normal, own.plane.offset);
            let own_fit = own.moments.mean_square_distance(normal, offset);
            let region_fit = own
                .moments
                .mean_square_distance(region.plane.normal, region.plane.offset);
            if dot(normal, region.plane.normal).abs() < min_alignment
                && BETTER_FIT * own_fit < region_fit
            {
                found.push((r, own));
            }
        }
    }
    let any = !found.is_empty();
    for (r, region) in found {
        let label = partition.regions.len() as u32;
        for &f in &region.faces {
            partition.label[f.index()] = label;
            partition.core[f.index()] = true;
        }
        let old = partition.regions[r].as_mut().expect("a live region");
        old.faces.retain(|f| partition.label[f.index()] == r as u32);
        old.area_vector = sub(old.area_vector, region.area_vector);
        if old.faces.is_empty() {
            partition.regions[r] = None;
        }
        partition.regions.push(Some(region));
    }
    any
}

/// `faces` as a region with the plane of its distinct vertices; `None`
/// when they do not span a plane.
fn own_region(frame: &Frame, mut faces: Vec<FaceId>) -> Option<RegionState> {
    let mut moments = Moments::default();
    let mut vertices = BTreeSet::new();
    let mut area_vector = [0.0; 3];
    for &f in &faces {
        area_vector = add(area_vector, frame.area_vector(f));
        for v in frame.mesh.triangles[f.index()] {
            if vertices.insert(v) {
                moments.add(frame.local(v));
            }
        }
    }
    let plane = frame.fit(&moments, area_vector)?;
    faces.sort_unstable();
    Some(RegionState {
        faces,
        support: moments.count(),
        moments,
        area_vector,
        plane,
    })
}
