//! Settling (not in the thesis): faces along region borders move to the
//! neighbouring region whose plane fits them best.
//!
//! The distance threshold of growing lets a region take a band of its
//! neighbour's faces: every face within the threshold of its plane, which
//! near an edge includes the first rows of the neighbouring plane (measured
//! on a generated twin house without noise: a roof region took 30 m² of a
//! 132 m² wall). Such bands make small planes lose most of their faces
//! (so they fall below the importance threshold), cut one plane into
//! separate regions, and shift the borders the candidates' coverage is
//! measured against.
//!
//! Each sweep looks at every face with an edge-neighbour in another region
//! and moves it to the region, among its own and its neighbours', whose
//! plane has the least sum of squared distances to its three vertices.
//! Moves of a sweep are decided on the labels before it and applied
//! together, so the result does not depend on the order faces are visited
//! in. Sweeps repeat until no face moves (each move lowers the face's cost
//! while planes are fixed, so this ends); then every region is rebuilt —
//! split into its edge-connected parts, the plane refitted — and the
//! sweeps start again with the new planes, a bounded number of times.
//!
//! A face that moves stops counting in plane fits: it lay on a border,
//! where normals blend two planes. Tried and measured on the acceptance
//! test of `tests/segment.rs` (96 generated cases): deciding again, for
//! every face, whether it counts (its normal within the fit angle of the
//! region's new plane) tilted a noisy box's wall by 3.6°; keeping the
//! growing's decision for faces that stay did not. Rebuilt regions are
//! refitted to their own vertices however few (growing keeps a small
//! region's seed plane, fitted to the seed's k-ring, which straddles
//! edges: a hip end without noise kept a plane 5.6° off).
//!
//! Only *trusted* regions take faces: those whose plane is fitted to their
//! own vertices with at least half of their faces counting in the fit. A
//! small region seeded at a corner can have a plane far from all of its
//! faces; letting it take faces made it grow across the true plane
//! (measured: a noisy box roof ended in three important regions).
//! A region is trusted too when at least half of its faces have their own
//! normal within the fit angle of its plane: on a clean mesh, the faces of
//! a narrow plane (a dormer's top, about as wide as a vertex's k-ring) lie
//! exactly on it, but their k-ring normals blend in the neighbouring
//! planes, so they do not count in its fit. Measured without splitting (see
//! `split.rs`) on the acceptance test of `tests/segment.rs`, seeds 0–11:
//! 80 → 77 of 288 cases fail; issue 7's one-to-one test with seeds 0–5:
//! 102 → 98 of 288.

use std::collections::VecDeque;

use crate::analysis::pca::Moments;
use crate::geometry::vector::{add, dot};
use crate::mesh::FaceId;

use super::state::{Frame, LocalPlane, Partition, RegionState};

/// Rounds of sweeps with planes refitted between them.
const ROUNDS: usize = 4;
/// Sweeps per round at most (a face moves one row per sweep).
const SWEEPS: usize = 64;

/// Moves border faces to their best-fitting neighbouring region (see the module docs).
pub(super) fn settle(frame: &Frame, partition: &mut Partition, min_alignment: f64) {
    rebuild(frame, partition);
    for _ in 0..ROUNDS {
        let trusted = trusted(frame, partition, min_alignment);
        if !sweep_until_still(frame, partition, &trusted) {
            return;
        }
        rebuild(frame, partition);
    }
}

/// Whether each region's plane may take faces: fitted to its own vertices,
/// with at least half its faces counting in the fit, or at least half of
/// them with their own normal within the fit angle of the plane's
/// (cosine `min_alignment`).
fn trusted(frame: &Frame, partition: &Partition, min_alignment: f64) -> Vec<bool> {
    partition
        .regions
        .iter()
        .map(|r| {
            r.as_ref().is_some_and(|r| {
                let core = r.faces.iter().filter(|f| partition.core[f.index()]).count();
                let aligned = r
                    .faces
                    .iter()
                    .filter(|&&f| dot(frame.unit_normal(f), r.plane.normal).abs() >= min_alignment)
                    .count();
                r.support > 0 && 2 * core.max(aligned) >= r.faces.len()
            })
        })
        .collect()
}

/// Sum of squared distances of `f`'s vertices from `plane`.
fn cost(frame: &Frame, f: FaceId, plane: &LocalPlane) -> f64 {
    frame.mesh.triangles[f.index()]
        .iter()
        .map(|&v| plane.distance(frame.local(v)).powi(2))
        .sum()
}

/// Sweeps until no face moves; whether any did. After the first sweep
/// only moved faces and their neighbours are looked at again: a face whose
/// label and neighbours' labels did not change would decide as before.
fn sweep_until_still(frame: &Frame, partition: &mut Partition, trusted: &[bool]) -> bool {
    let n = frame.mesh.face_count();
    let mut candidates: Vec<FaceId> = (0..n as u32).map(FaceId).collect();
    let mut stamp = vec![0u32; n];
    let mut moved = false;
    for sweep in 1..=SWEEPS as u32 {
        let moves: Vec<(FaceId, u32)> = candidates
            .iter()
            .filter_map(|&f| best_move(frame, partition, trusted, f).map(|r| (f, r)))
            .collect();
        if moves.is_empty() {
            break;
        }
        moved = true;
        candidates.clear();
        for &(f, r) in &moves {
            partition.label[f.index()] = r;
            partition.core[f.index()] = false;
            for g in std::iter::once(f).chain(frame.topology.face_neighbours(f)) {
                if std::mem::replace(&mut stamp[g.index()], sweep) != sweep {
                    candidates.push(g);
                }
            }
        }
        candidates.sort_unstable();
    }
    moved
}

/// The trusted neighbouring region `f` fits strictly better than its own,
/// if any (the best; ties by label).
fn best_move(frame: &Frame, partition: &Partition, trusted: &[bool], f: FaceId) -> Option<u32> {
    let own = partition.label[f.index()];
    let plane = |r: u32| {
        &partition.regions[r as usize]
            .as_ref()
            .expect("a live region")
            .plane
    };
    let mut best: Option<(f64, u32)> = None;
    let mut own_cost = None;
    for g in frame.topology.face_neighbours(f) {
        let r = partition.label[g.index()];
        if r == own || !trusted[r as usize] || best.is_some_and(|(_, b)| b == r) {
            continue;
        }
        let own_cost = *own_cost.get_or_insert_with(|| cost(frame, f, plane(own)));
        let c = cost(frame, f, plane(r));
        let better_than_best = best.is_none_or(|(b, br)| (c, r) < (b, br));
        if c < own_cost && better_than_best {
            best = Some((c, r));
        }
    }
    best.map(|(_, r)| r)
}

/// Rebuilds every region from the labels: edge-connected parts become
/// regions of their own (the largest keeps the label and, like the others,
/// the old plane), core faces are decided against that plane, and the plane
/// is refitted.
fn rebuild(frame: &Frame, partition: &mut Partition) {
    let old: Vec<Option<LocalPlane>> = partition
        .regions
        .iter()
        .map(|r| r.as_ref().map(|r| r.plane))
        .collect();
    let parts = connected_parts(frame, &partition.label);

    // The largest part of each label keeps it (ties: the part found first,
    // which holds the smallest face id).
    let mut keeper: Vec<Option<usize>> = vec![None; old.len()];
    for (i, part) in parts.iter().enumerate() {
        let r = partition.label[part[0].index()] as usize;
        if keeper[r].is_none_or(|k| parts[k].len() < part.len()) {
            keeper[r] = Some(i);
        }
    }
    let mut regions: Vec<Option<RegionState>> = vec![None; old.len()];
    let mut stamp = vec![u32::MAX; frame.mesh.vertex_count()];
    for (i, part) in parts.into_iter().enumerate() {
        let parent = partition.label[part[0].index()] as usize;
        let plane = old[parent].expect("a labelled region is live");
        let r = if keeper[parent] == Some(i) {
            parent
        } else {
            regions.push(None);
            regions.len() - 1
        };
        let mut region = RegionState {
            faces: part,
            moments: Moments::default(),
            area_vector: [0.0; 3],
            plane,
            support: 0,
        };
        for &f in &region.faces {
            partition.label[f.index()] = r as u32;
            region.area_vector = add(region.area_vector, frame.area_vector(f));
            if partition.core[f.index()] {
                for v in frame.mesh.triangles[f.index()] {
                    if std::mem::replace(&mut stamp[v.index()], r as u32) != r as u32 {
                        region.moments.add(frame.local(v));
                    }
                }
            }
        }
        region.refit(frame);
        regions[r] = Some(region);
    }
    partition.regions = regions;
}

/// The edge-connected parts of equally labelled faces, in order of their
/// smallest face; each part's faces in increasing id order.
fn connected_parts(frame: &Frame, label: &[u32]) -> Vec<Vec<FaceId>> {
    let n = frame.mesh.face_count();
    let mut seen = vec![false; n];
    let mut parts = Vec::new();
    let mut queue = VecDeque::new();
    for start in 0..n {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        queue.push_back(FaceId(start as u32));
        let mut part = Vec::new();
        while let Some(f) = queue.pop_front() {
            part.push(f);
            for g in frame.topology.face_neighbours(f) {
                if !seen[g.index()] && label[g.index()] == label[start] {
                    seen[g.index()] = true;
                    queue.push_back(g);
                }
            }
        }
        part.sort_unstable();
        parts.push(part);
    }
    parts
}
