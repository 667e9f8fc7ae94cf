//! Refinement: merge touching regions on the same plane, smallest first.
//!
//! A priority queue holds one entry per region keyed by its face count
//! (ties by id) and tagged with the region's version; a merge bumps the
//! survivor's version and pushes it again, so stale entries are skipped
//! when popped (lazy invalidation) instead of rescanning all regions. The
//! popped region is merged with its best mergeable neighbour (the most
//! parallel one); the smaller of the two is relabelled into the larger
//! (small-to-large: each face moves O(log F) times), the moments of the
//! distinct vertices are updated incrementally and the plane refitted.
//! Region adjacency (shared mesh edges) is kept up to date. A region that
//! finds no partner waits: if a neighbour changes later, that neighbour is
//! popped again and re-examines it. When the queue is empty no two touching
//! regions satisfy the merge test.

use std::cmp::Reverse;
use std::collections::{BTreeSet, BinaryHeap};

use crate::analysis::params::AnalysisParams;
use crate::geometry::vector::{add, dot};
use crate::mesh::FaceId;

use super::state::{Frame, Partition, RegionState};

/// The merge test of thesis §3.2.2.
pub(super) struct MergeTest {
    /// Cosine of the merge angle: normals must have a larger dot product.
    pub min_alignment: f64,
    pub fraction: f64,
}

impl MergeTest {
    pub fn new(params: &AnalysisParams) -> Self {
        Self {
            min_alignment: params.merge_angle_degrees.to_radians().cos(),
            fraction: params.merge_fraction,
        }
    }

    /// The alignment of `a` and `b` when they may merge.
    pub fn check(&self, frame: &Frame, a: &RegionState, b: &RegionState) -> Option<f64> {
        let alignment = dot(a.plane.normal, b.plane.normal);
        if alignment <= self.min_alignment {
            return None;
        }
        let (small, large) = if a.faces.len() <= b.faces.len() {
            (a, b)
        } else {
            (b, a)
        };
        let on = |x: &RegionState, y: &RegionState| self.enough_within(frame, &x.faces, y);
        (on(small, large) || on(large, small)).then_some(alignment)
    }

    /// Whether at least the fraction of `faces` lies within the threshold of `other`'s plane.
    fn enough_within(&self, frame: &Frame, faces: &[FaceId], other: &RegionState) -> bool {
        let need = ((self.fraction * faces.len() as f64).ceil() as usize).max(1);
        let mut count = 0;
        for (i, &f) in faces.iter().enumerate() {
            count += usize::from(frame.face_within(f, &other.plane));
            if count >= need {
                return true;
            }
            if count + (faces.len() - i - 1) < need {
                return false;
            }
        }
        false
    }
}

struct Refiner<'f, 'a> {
    frame: &'f Frame<'a>,
    core: Vec<bool>,
    test: MergeTest,
    label: Vec<u32>,
    regions: Vec<Option<RegionState>>,
    neighbours: Vec<BTreeSet<u32>>,
    version: Vec<u32>,
    queue: BinaryHeap<Reverse<(usize, u32, u32)>>,
    vertex_stamp: Vec<u32>,
    stamp: u32,
}

/// Merges regions until no two touching ones pass the merge test.
pub(super) fn refine(frame: &Frame, partition: Partition, params: &AnalysisParams) -> Partition {
    let n = partition.regions.len();
    let mut refiner = Refiner {
        frame,
        test: MergeTest::new(params),
        neighbours: adjacency(frame, &partition.label, n),
        label: partition.label,
        core: partition.core,
        regions: partition.regions,
        version: vec![0; n],
        queue: BinaryHeap::with_capacity(n),
        vertex_stamp: vec![0; frame.mesh.vertex_count()],
        stamp: 0,
    };
    for r in 0..n as u32 {
        if refiner.regions[r as usize].is_some() {
            refiner.push(r);
        }
    }
    while let Some(Reverse((_, r, version))) = refiner.queue.pop() {
        let current =
            refiner.regions[r as usize].is_some() && refiner.version[r as usize] == version;
        if let Some(partner) = current.then(|| refiner.best_partner(r)).flatten() {
            refiner.merge(r, partner);
        }
    }
    Partition {
        regions: refiner.regions,
        label: refiner.label,
        core: refiner.core,
    }
}

/// Regions sharing a mesh edge, per region.
pub(super) fn adjacency(frame: &Frame, label: &[u32], n: usize) -> Vec<BTreeSet<u32>> {
    let mut neighbours = vec![BTreeSet::new(); n];
    for e in 0..frame.topology.edge_count() {
        let faces = frame.topology.edge_faces(crate::mesh::EdgeId(e as u32));
        for (i, a) in faces.iter().enumerate() {
            for b in &faces[i + 1..] {
                let (ra, rb) = (label[a.index()], label[b.index()]);
                if ra != rb {
                    neighbours[ra as usize].insert(rb);
                    neighbours[rb as usize].insert(ra);
                }
            }
        }
    }
    neighbours
}

impl Refiner<'_, '_> {
    fn region(&self, r: u32) -> &RegionState {
        self.regions[r as usize].as_ref().expect("a live region")
    }

    fn push(&mut self, r: u32) {
        let size = self.region(r).faces.len();
        self.queue
            .push(Reverse((size, r, self.version[r as usize])));
    }

    /// The most parallel neighbour that passes the merge test (ties by id).
    fn best_partner(&self, r: u32) -> Option<u32> {
        let region = self.region(r);
        let mut best: Option<(f64, u32)> = None;
        for &c in &self.neighbours[r as usize] {
            let alignment = self.test.check(self.frame, region, self.region(c));
            if let Some(a) = alignment.filter(|&a| best.is_none_or(|(b, _)| a > b)) {
                best = Some((a, c));
            }
        }
        best.map(|(_, c)| c)
    }

    /// Merges `a` and `b`: the smaller (ties: the larger id) joins the other.
    fn merge(&mut self, a: u32, b: u32) {
        let (sa, sb) = (self.region(a).faces.len(), self.region(b).faces.len());
        let (keep, gone) = if (sa, Reverse(a)) >= (sb, Reverse(b)) {
            (a, b)
        } else {
            (b, a)
        };
        let absorbed = self.regions[gone as usize].take().expect("a live region");
        self.add_new_vertices(keep, &absorbed);
        for &f in &absorbed.faces {
            self.label[f.index()] = keep;
        }
        let frame = self.frame;
        let survivor = self.regions[keep as usize].as_mut().expect("a live region");
        survivor.faces.extend_from_slice(&absorbed.faces);
        survivor.area_vector = add(survivor.area_vector, absorbed.area_vector);
        if absorbed.support > survivor.support {
            survivor.plane = absorbed.plane;
            survivor.support = absorbed.support;
        }
        survivor.refit(frame);
        self.relink(keep, gone);
        self.version[keep as usize] += 1;
        self.push(keep);
    }

    /// Adds to `keep`'s moments the vertices of `absorbed`'s core faces that `keep`'s core faces lack.
    fn add_new_vertices(&mut self, keep: u32, absorbed: &RegionState) {
        self.stamp += 1;
        let (frame, stamp) = (self.frame, self.stamp);
        let mut fresh = Vec::new();
        for &f in absorbed.faces.iter().filter(|f| self.core[f.index()]) {
            for v in frame.mesh.triangles[f.index()] {
                if std::mem::replace(&mut self.vertex_stamp[v.index()], stamp) != stamp {
                    let shared = frame
                        .topology
                        .vertex_faces(v)
                        .iter()
                        .any(|g| self.label[g.index()] == keep && self.core[g.index()]);
                    if !shared {
                        fresh.push(frame.local(v));
                    }
                }
            }
        }
        let survivor = self.regions[keep as usize].as_mut().expect("a live region");
        fresh.into_iter().for_each(|p| survivor.moments.add(p));
    }

    /// Moves `gone`'s adjacency to `keep`.
    fn relink(&mut self, keep: u32, gone: u32) {
        let old = std::mem::take(&mut self.neighbours[gone as usize]);
        for c in old {
            self.neighbours[c as usize].remove(&gone);
            if c != keep {
                self.neighbours[c as usize].insert(keep);
                self.neighbours[keep as usize].insert(c);
            }
        }
    }
}
