//! Region growing (thesis Algorithm 1). Sequential and deterministic:
//! seeds in decreasing planarity, ties by face id; neighbours visited in
//! the topology's order.
//!
//! A face joins by the thesis' distance test alone; whether it also counts
//! in the plane fit (is *core*) is decided when it joins: its normal (the
//! mean of its vertices' k-ring normals) must be within the fit angle of
//! the region's normal at that time.

use crate::analysis::params::AnalysisParams;
use crate::analysis::pca::Moments;
use crate::analysis::planarity::{Planarity, ring_moments};
use crate::geometry::vector::{add, dot, norm};
use crate::mesh::{FaceId, Point3, RingWalker, VertexId};

use super::state::{Frame, LocalPlane, Partition, RegionState};

/// Label of a face no region holds yet.
const UNASSIGNED: u32 = u32::MAX;

/// Scratch space reused across regions.
struct Grower<'f, 'a> {
    frame: &'f Frame<'a>,
    /// Each face's normal from its vertices' k-ring planes.
    face_normal: &'f [Point3],
    /// Cosine of the fit angle.
    min_alignment: f64,
    /// Whether each face counts in its region's plane fit.
    core: Vec<bool>,
    label: Vec<u32>,
    /// The last region that counted each vertex in its moments.
    counted: Vec<u32>,
    walker: RingWalker,
    ring: Vec<VertexId>,
}

/// Grows regions until every face is in one; regions in creation order.
pub(super) fn grow(
    frame: &Frame,
    planarity: &Planarity,
    face_normal: &[Point3],
    params: &AnalysisParams,
) -> Partition {
    let n = frame.mesh.face_count();
    let mut grower = Grower {
        frame,
        face_normal,
        min_alignment: params.fit_angle_degrees.to_radians().cos(),
        core: vec![false; n],
        label: vec![UNASSIGNED; n],
        counted: vec![UNASSIGNED; frame.mesh.vertex_count()],
        walker: RingWalker::new(frame.topology),
        ring: Vec::new(),
    };
    let mut regions = Vec::new();
    for seed in planarity.seed_order() {
        if grower.label[seed.index()] == UNASSIGNED {
            let region = grower.grow_one(seed, regions.len() as u32, params.k_ring);
            regions.push(Some(region));
        }
    }
    Partition {
        regions,
        label: grower.label,
        core: grower.core,
    }
}

/// The unit mean of each face's vertex k-ring normals, each turned to agree with the face.
pub(super) fn face_normals(frame: &Frame, planarity: &Planarity) -> Vec<Point3> {
    (0..frame.mesh.face_count() as u32)
        .map(|f| {
            let f = FaceId(f);
            let av = frame.area_vector(f);
            let sum = frame.mesh.triangles[f.index()]
                .iter()
                .fold([0.0; 3], |acc, v| {
                    let n = planarity.vertex_normal[v.index()];
                    let n = if dot(n, av) < 0.0 { n.map(|c| -c) } else { n };
                    add(acc, n)
                });
            let length = norm(sum);
            if length > 0.0 {
                sum.map(|c| c / length)
            } else {
                sum
            }
        })
        .collect()
}

impl Grower<'_, '_> {
    fn grow_one(&mut self, seed: FaceId, r: u32, k_ring: usize) -> RegionState {
        let mut region = self.seed_region(seed, r, k_ring);
        let mut frontier = vec![seed];
        let mut next = Vec::new();
        loop {
            self.next_ring(&frontier, &region.plane, r, &mut next);
            if next.is_empty() {
                return region;
            }
            for &g in &next {
                self.core[g.index()] = dot(self.face_normal[g.index()], region.plane.normal).abs()
                    >= self.min_alignment;
                self.add_face(&mut region, g, r);
            }
            region.refit(self.frame);
            std::mem::swap(&mut frontier, &mut next);
        }
    }

    /// The seed alone, with the plane of its k-ring.
    fn seed_region(&mut self, seed: FaceId, r: u32, k_ring: usize) -> RegionState {
        let frame = self.frame;
        let corners = frame.mesh.triangles[seed.index()];
        self.walker.vertex_ring_at_most(
            frame.topology,
            &corners,
            k_ring,
            crate::analysis::planarity::MAX_RING_VERTICES,
            &mut self.ring,
        );
        let ring = ring_moments(frame.mesh, &self.ring, frame.origin);
        let area_vector = frame.area_vector(seed);
        let plane = frame.fit(&ring, area_vector).unwrap_or_else(|| {
            let n = norm(area_vector);
            let normal = area_vector.map(|c| c / n);
            LocalPlane {
                normal,
                offset: -dot(normal, frame.local(corners[0])),
            }
        });
        let mut region = RegionState {
            faces: Vec::new(),
            moments: Moments::default(),
            area_vector: [0.0; 3],
            plane,
            support: self.ring.len(),
        };
        self.core[seed.index()] = true;
        self.add_face(&mut region, seed, r);
        region
    }

    /// Unassigned neighbours of `frontier` within the threshold of `plane`, labelled `r`.
    fn next_ring(
        &mut self,
        frontier: &[FaceId],
        plane: &LocalPlane,
        r: u32,
        next: &mut Vec<FaceId>,
    ) {
        next.clear();
        for &f in frontier {
            for g in self.frame.topology.face_neighbours(f) {
                if self.label[g.index()] == UNASSIGNED && self.frame.face_within(g, plane) {
                    self.label[g.index()] = r;
                    next.push(g);
                }
            }
        }
    }

    fn add_face(&mut self, region: &mut RegionState, f: FaceId, r: u32) {
        self.label[f.index()] = r;
        region.faces.push(f);
        let av = self.frame.area_vector(f);
        region.area_vector = add(region.area_vector, av);
        if !self.core[f.index()] {
            return;
        }
        for v in self.frame.mesh.triangles[f.index()] {
            if std::mem::replace(&mut self.counted[v.index()], r) != r {
                region.moments.add(self.frame.local(v));
            }
        }
    }
}
