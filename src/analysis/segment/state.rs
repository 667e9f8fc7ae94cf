//! What growing and refinement share: the mesh in local coordinates and
//! the state of one region (its faces, moments and plane).

use crate::analysis::pca::Moments;
use crate::geometry::vector::{cross, dot, norm, sub};
use crate::mesh::{FaceId, Point3, Topology, TriangleMesh, VertexId};

use super::{FittedPlane, Region, RegionId};

/// The mesh seen by segmentation: positions relative to `origin` (the
/// centre of the bounding box), so that fits keep their precision at map
/// coordinates, and the distance threshold.
pub(super) struct Frame<'a> {
    pub mesh: &'a TriangleMesh,
    pub topology: &'a Topology,
    pub origin: Point3,
    pub threshold: f64,
}

/// A plane `normal · x + offset = 0` in the frame's local coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct LocalPlane {
    pub normal: Point3,
    pub offset: f64,
}

impl LocalPlane {
    pub fn distance(&self, p: Point3) -> f64 {
        dot(self.normal, p) + self.offset
    }
}

/// Every face in one region: the state passed from growing to refinement
/// and settling.
#[derive(Clone)]
pub(super) struct Partition {
    /// Regions by label; `None` for labels merged away or emptied.
    pub regions: Vec<Option<RegionState>>,
    /// The region of each face.
    pub label: Vec<u32>,
    /// Whether each face counts in its region's plane fit.
    pub core: Vec<bool>,
}

impl Partition {
    /// The label of each face as a [`RegionId`] (label order).
    pub fn labels(&self) -> Vec<RegionId> {
        self.label.iter().map(|&r| RegionId(r)).collect()
    }

    /// Number of live regions.
    pub fn len(&self) -> usize {
        self.regions.iter().flatten().count()
    }

    /// The regions as the stage outputs them, and the label of every face.
    pub fn into_regions(self, frame: &Frame) -> (Vec<Region>, Vec<RegionId>) {
        output_regions(frame, self.regions.into_iter().flatten())
    }
}

/// One region under construction.
#[derive(Clone, Debug)]
pub(super) struct RegionState {
    pub faces: Vec<FaceId>,
    /// Moments of the region's distinct vertices (local coordinates).
    pub moments: Moments,
    /// Sum of the faces' area vectors (twice the area times the unit normal).
    pub area_vector: Point3,
    pub plane: LocalPlane,
    /// Number of points the plane was fitted to: the plane is refitted to
    /// the region's own vertices once they are at least as many.
    pub support: usize,
}

impl<'a> Frame<'a> {
    pub fn new(mesh: &'a TriangleMesh, topology: &'a Topology, threshold: f64) -> Self {
        Self {
            mesh,
            topology,
            origin: crate::mesh::bounding_box(&mesh.positions).centre(),
            threshold,
        }
    }

    /// Position of `v` in local coordinates.
    pub fn local(&self, v: VertexId) -> Point3 {
        sub(self.mesh.positions[v.index()], self.origin)
    }

    /// Whether all three vertices of `f` lie within the threshold of `plane`.
    pub fn face_within(&self, f: FaceId, plane: &LocalPlane) -> bool {
        self.mesh.triangles[f.index()]
            .iter()
            .all(|&v| plane.distance(self.local(v)).abs() <= self.threshold)
    }

    /// Twice the area times the unit normal of `f`.
    pub fn area_vector(&self, f: FaceId) -> Point3 {
        area_vector(self.mesh, f)
    }

    /// The unit normal of `f` (zero for a degenerate face).
    pub fn unit_normal(&self, f: FaceId) -> Point3 {
        let a = self.area_vector(f);
        let length = norm(a);
        if length > 0.0 {
            a.map(|c| c / length)
        } else {
            a
        }
    }

    /// The plane of `moments`, oriented along `area_vector`; `None` when degenerate.
    pub fn fit(&self, moments: &Moments, area_vector: Point3) -> Option<LocalPlane> {
        let axes = moments.axes()?;
        let sign = if dot(axes.normal, area_vector) < 0.0 {
            -1.0
        } else {
            1.0
        };
        let normal = axes.normal.map(|c| sign * c);
        Some(LocalPlane {
            normal,
            offset: -dot(normal, axes.centroid),
        })
    }

    /// The plane in model coordinates.
    pub fn fitted(&self, plane: &LocalPlane) -> FittedPlane {
        FittedPlane {
            normal: plane.normal,
            offset: plane.offset - dot(plane.normal, self.origin),
        }
    }
}

impl RegionState {
    /// Refits the plane when the region's own vertices are at least as many as the current support.
    pub fn refit(&mut self, frame: &Frame) {
        if self.moments.count() < self.support {
            return;
        }
        if let Some(plane) = frame.fit(&self.moments, self.area_vector) {
            self.plane = plane;
            self.support = self.moments.count();
        }
    }

    /// The region as the stage outputs it.
    pub fn output(&self, frame: &Frame) -> Region {
        let mut faces = self.faces.clone();
        faces.sort_unstable();
        Region {
            plane: frame.fitted(&self.plane),
            area: faces.iter().map(|&f| frame.mesh.face_area(f)).sum(),
            faces,
        }
    }
}

/// Regions in output order (by smallest face id) and the label of every face.
fn output_regions(
    frame: &Frame,
    states: impl Iterator<Item = RegionState>,
) -> (Vec<Region>, Vec<RegionId>) {
    let mut regions: Vec<Region> = states.map(|s| s.output(frame)).collect();
    regions.sort_by_key(|r| r.faces[0]);
    let mut labels = vec![RegionId(u32::MAX); frame.mesh.face_count()];
    for (r, region) in regions.iter().enumerate() {
        for f in &region.faces {
            labels[f.index()] = RegionId(r as u32);
        }
    }
    (regions, labels)
}

/// The mean length of the mesh's distinct edges (0 for a mesh without edges).
pub fn mean_edge_length(mesh: &TriangleMesh, topology: &Topology) -> f64 {
    let total: f64 = topology
        .edges()
        .iter()
        .map(|&[a, b]| norm(sub(mesh.positions[a.index()], mesh.positions[b.index()])))
        .sum();
    total / topology.edge_count().max(1) as f64
}

fn area_vector(mesh: &TriangleMesh, f: FaceId) -> Point3 {
    let [a, b, c] = mesh.corners(f);
    cross(sub(b, a), sub(c, a))
}
