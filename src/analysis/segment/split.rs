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
//! The faces whose own normal is more than the merge angle off their
//! region's plane are grouped into edge-connected sets, each of faces whose
//! normals lie within 1° of its first face's: on a clean plane they agree
//! to rounding, and on a curved surface the sets stay small. (With the
//! merge angle, 10°, instead, a clean but curved mesh of a pig in
//! `../shared/data/bad` gave 41 planes instead of 22 and a binary program
//! CBC did not solve within 60 s.) A set may take faces from several
//! regions: growing often shares a small plane out among its neighbours
//! (a dormer's front wall between the roof and the dormer's top), and no
//! one share is large enough on its own.
//! A set becomes a region of its own when three things hold:
//! - its area is at least a share of an important region's (as `segment`
//!   passes it): half, because settling then gives the new region the rest
//!   of its plane that other regions hold (a noise-free hip end the two
//!   roofs beside it took, 3.0 and 1.5 m² of its 5.1 m², where an
//!   important region needs 3.4 m²); a tenth when every region it takes
//!   from is clean ([`is_clean`]), so that the small walls that close a
//!   dormer or a parapet become regions (the closing planes of
//!   `structure`). On noisy meshes a tenth lets random sets of a few faces
//!   split big planes: measured on `tests/segment.rs`, 22 of 96 cases
//!   failed instead of 18;
//! - its plane, fitted to its vertices, is more than the merge angle off
//!   every region it takes from;
//! - it fits that plane clearly better than each of them: the mean squared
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
//! region (and grouped by the merge angle): 27, 73 and 94. Sets across
//! regions and the tenth for clean ones (2026-12-17), with the closing
//! planes: `tests/segment.rs` unchanged (18 of 96), the one-to-one test of
//! `tests/simplify.rs` 6 → 4 of 48, and 33 instead of 30 of the 36
//! noise-free generator buildings (12 kinds × seeds 1–3) give the true
//! model's vertex count (docs/segmentation-notebook.md).

use std::collections::{BTreeSet, VecDeque};

use crate::analysis::pca::Moments;
use crate::geometry::vector::{add, cross, dot, norm, sub};
use crate::mesh::{FaceId, Point3, Topology, TriangleMesh};

use super::state::{Frame, Partition, RegionState};

/// How much better a set must fit its own plane than its region's (ratio
/// of the mean squared distances of its vertices).
const BETTER_FIT: f64 = 4.0;

/// Greatest angle between the normals of a set's faces and its first
/// face's, in degrees.
const SAME_DEGREES: f64 = 1.0;

/// The least area of a set split off, as a share of an important region's.
const SHARE: f64 = 0.5;

/// As [`SHARE`], for a set whose regions are all clean ([`is_clean`]).
const CLEAN_SHARE: f64 = 0.1;

/// Splits off the planes that regions took whole (see the module docs).
/// `important_area[f]` is the least area of an important region holding
/// face `f`; a set's faces and plane are compared with its regions' by the
/// merge angle `merge_angle_degrees`. Returns whether any region was split.
pub(super) fn split(
    frame: &Frame,
    partition: &mut Partition,
    important_area: &[f64],
    merge_angle_degrees: f64,
) -> bool {
    let min_alignment = merge_angle_degrees.to_radians().cos();
    let same = SAME_DEGREES.to_radians().cos();
    let clean: Vec<bool> = partition
        .regions
        .iter()
        .map(|r| {
            r.as_ref()
                .is_some_and(|r| is_clean(frame.mesh, frame.topology, &r.faces))
        })
        .collect();
    let plane_of = |f: FaceId| {
        let r = partition.label[f.index()] as usize;
        partition.regions[r]
            .as_ref()
            .map(|region| region.plane.normal)
    };
    // Whether a face's own normal is more than the merge angle off its region's plane.
    let off =
        |f: FaceId| plane_of(f).is_some_and(|n| dot(frame.unit_normal(f), n).abs() < min_alignment);
    let mut seen = vec![false; frame.mesh.face_count()];
    let mut found = Vec::new();
    for start in (0..frame.mesh.face_count() as u32).map(FaceId) {
        if seen[start.index()] || !off(start) {
            continue;
        }
        let normal = frame.unit_normal(start);
        seen[start.index()] = true;
        let mut set = vec![start];
        let mut queue = VecDeque::from([start]);
        while let Some(f) = queue.pop_front() {
            for g in frame.topology.face_neighbours(f) {
                let i = g.index();
                if !seen[i] && off(g) && dot(frame.unit_normal(g), normal) >= same {
                    seen[i] = true;
                    set.push(g);
                    queue.push_back(g);
                }
            }
        }
        let mut taken_from: Vec<u32> = set.iter().map(|f| partition.label[f.index()]).collect();
        taken_from.sort_unstable();
        taken_from.dedup();
        let area: f64 = set.iter().map(|&f| frame.mesh.face_area(f)).sum();
        let share = match taken_from.iter().all(|&r| clean[r as usize]) {
            true => CLEAN_SHARE,
            false => SHARE,
        };
        if area < share * important_area[start.index()] {
            continue;
        }
        let Some(own) = own_region(frame, set) else {
            continue;
        };
        let (normal, offset) = (own.plane.normal, own.plane.offset);
        let own_fit = own.moments.mean_square_distance(normal, offset);
        let better = taken_from.iter().all(|&r| {
            let plane = &partition.regions[r as usize]
                .as_ref()
                .expect("a live region")
                .plane;
            dot(normal, plane.normal).abs() < min_alignment
                && BETTER_FIT * own_fit
                    < own.moments.mean_square_distance(plane.normal, plane.offset)
        });
        if better {
            found.push((taken_from, own));
        }
    }
    let any = !found.is_empty();
    for (taken_from, region) in found {
        let label = partition.regions.len() as u32;
        for &f in &region.faces {
            partition.label[f.index()] = label;
            partition.core[f.index()] = true;
        }
        for r in taken_from {
            let old = partition.regions[r as usize]
                .as_mut()
                .expect("a live region");
            old.faces.retain(|f| partition.label[f.index()] == r);
            old.area_vector = old
                .faces
                .iter()
                .fold([0.0; 3], |sum, &f| add(sum, frame.area_vector(f)));
            if old.faces.is_empty() {
                partition.regions[r as usize] = None;
            }
        }
        partition.regions.push(Some(region));
    }
    any
}

/// Whether `faces` come from a clean mesh (CAD, noise-free): faces that
/// share an edge with a face whose normal is within [`SAME_DEGREES`] of
/// their own hold at least half their area. Neighbouring triangles on one
/// plane of a clean mesh have equal normals; at noise, single triangles'
/// normals scatter by more (about σ / edge length radians). A region
/// holding several planes of a clean mesh is clean too.
pub(crate) fn is_clean(mesh: &TriangleMesh, topology: &Topology, faces: &[FaceId]) -> bool {
    let same = SAME_DEGREES.to_radians().cos();
    let (mut paired, mut all) = (0.0, 0.0);
    for &f in faces {
        let area = mesh.face_area(f);
        all += area;
        let normal = unit_normal(mesh, f);
        if topology
            .face_neighbours(f)
            .any(|g| dot(unit_normal(mesh, g), normal) >= same)
        {
            paired += area;
        }
    }
    2.0 * paired >= all
}

/// The unit normal of `f` (zero for a degenerate face).
fn unit_normal(mesh: &TriangleMesh, f: FaceId) -> Point3 {
    let [a, b, c] = mesh.corners(f);
    let n = cross(sub(b, a), sub(c, a));
    let length = norm(n);
    if length > 0.0 {
        n.map(|x| x / length)
    } else {
        n
    }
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
