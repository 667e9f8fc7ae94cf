//! Stage 2: planarity of every vertex and face (thesis §3.2.1).
//!
//! The planarity of a vertex is `p = 1 − λ0 / λ1`, with `λ0 ≤ λ1` the two
//! smallest eigenvalues of the covariance of the vertices in its k-ring
//! ([`Params::k_ring`](crate::pipeline::params::Params::k_ring) edges away): 1 where the neighbourhood is flat, lower
//! at edges and corners. A face's planarity is the mean of its three
//! vertices'. Segmentation seeds regions at the most planar faces.
//!
//! Vertices are processed in parallel (rayon); each value depends only on
//! its own neighbourhood, summed in breadth-first order, so results are
//! identical for any number of threads.
//!
//! ```
//! use structura::mesh::Topology;
//! use structura::analysis::AnalysisParams;
//! use structura::synth::{generate, Kind, SynthParams};
//!
//! let house = generate(&SynthParams { kind: Kind::Box, ..SynthParams::default() }).unwrap();
//! let topology = Topology::new(&house.mesh);
//! let p = structura::analysis::planarity::compute(&house.mesh, &topology, &AnalysisParams::default());
//! assert!(p.face.iter().all(|&q| (0.0..=1.0).contains(&q)));
//! assert!(p.face.iter().filter(|&&q| q > 1.0 - 1e-9).count() > house.mesh.face_count() / 2);
//! ```

use rayon::prelude::*;

use crate::analysis::params::AnalysisParams;
use crate::analysis::pca::Moments;
use crate::mesh::{FaceId, Point3, RingWalker, Topology, TriangleMesh, VertexId};

/// Per-vertex and per-face planarity, in [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct Planarity {
    /// Planarity of each vertex of the mesh (0 for a vertex with too few neighbours).
    pub vertex: Vec<f64>,
    /// Planarity of each triangle: the mean of its corners'.
    pub face: Vec<f64>,
    /// Unit normal of each vertex's k-ring plane (sign arbitrary; zero when degenerate).
    pub vertex_normal: Vec<Point3>,
    /// The k-ring size used.
    pub k_ring: usize,
}

/// The most vertices a k-ring holds for a planarity or a seed's plane: the
/// first 512 in breadth-first order. A 3-ring of an ordinary mesh holds
/// about 40 (up to a few hundred on irregular ones), so this changes
/// nothing there, and it keeps the cost linear in the faces at the centres
/// of CAD fans, where every 2-ring would hold the whole fan (a cylinder of
/// 20,000 sides took 7.9 s in planarity without it).
pub const MAX_RING_VERTICES: usize = 512;

/// Vertices processed by one ring walker at least (its buffers are O(V)).
const MIN_VERTICES_PER_JOB: usize = 2048;

/// Computes the planarity of every vertex and face of `mesh`.
///
/// `params` should be validated ([`Params::validate`](crate::pipeline::params::Params::validate)); a `k_ring` of 0 gives
/// planarity 0 everywhere.
pub fn compute(mesh: &TriangleMesh, topology: &Topology, params: &AnalysisParams) -> Planarity {
    let k = params.k_ring;
    let (vertex, vertex_normal): (Vec<f64>, Vec<Point3>) = (0..mesh.vertex_count())
        .into_par_iter()
        .with_min_len(MIN_VERTICES_PER_JOB)
        .map_init(
            || (RingWalker::new(topology), Vec::new()),
            |(walker, ring), v| {
                vertex_planarity(mesh, topology, walker, ring, VertexId(v as u32), k)
            },
        )
        .unzip();
    let face = mesh
        .triangles
        .iter()
        .map(|t| t.iter().map(|v| vertex[v.index()]).sum::<f64>() / 3.0)
        .collect();
    Planarity {
        vertex,
        face,
        vertex_normal,
        k_ring: k,
    }
}

fn vertex_planarity(
    mesh: &TriangleMesh,
    topology: &Topology,
    walker: &mut RingWalker,
    ring: &mut Vec<VertexId>,
    v: VertexId,
    k: usize,
) -> (f64, Point3) {
    walker.vertex_ring_at_most(topology, &[v], k, MAX_RING_VERTICES, ring);
    let origin = mesh.positions[v.index()];
    ring_moments(mesh, ring, origin)
        .axes()
        .map_or((0.0, [0.0; 3]), |a| (a.planarity(), a.normal))
}

/// Moments of the positions of `vertices`, relative to `origin`.
pub(crate) fn ring_moments(mesh: &TriangleMesh, vertices: &[VertexId], origin: Point3) -> Moments {
    let mut m = Moments::default();
    for w in vertices {
        let p = mesh.positions[w.index()];
        m.add([p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]]);
    }
    m
}

impl Planarity {
    /// Faces in seeding order: decreasing planarity, ties by increasing id.
    pub fn seed_order(&self) -> Vec<FaceId> {
        let mut order: Vec<FaceId> = (0..self.face.len() as u32).map(FaceId).collect();
        order.sort_by(|a, b| {
            self.face[b.index()]
                .total_cmp(&self.face[a.index()])
                .then(a.cmp(b))
        });
        order
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::{Kind, SynthParams, generate};

    #[test]
    fn flat_interiors_are_one_and_corners_less() {
        let params = SynthParams {
            kind: Kind::Box,
            ..SynthParams::default()
        };
        let s = generate(&params).unwrap();
        let topology = Topology::new(&s.mesh);
        let p = compute(&s.mesh, &topology, &AnalysisParams::default());
        let (lo, _) = s.model.bounds();
        // The vertex nearest a bottom corner of the box sees three planes.
        let corner = (0..s.mesh.vertex_count())
            .min_by(|&a, &b| {
                let d = |v: usize| {
                    (0..3)
                        .map(|i| (s.mesh.positions[v][i] - lo[i]).powi(2))
                        .sum::<f64>()
                };
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        assert!(p.vertex[corner] < 0.8, "{}", p.vertex[corner]);
        let flat = p.vertex.iter().filter(|&&q| (q - 1.0).abs() < 1e-9).count();
        assert!(flat > s.mesh.vertex_count() / 2, "{flat}");
        let order = p.seed_order();
        assert!(p.face[order[0].index()] >= p.face[order[order.len() - 1].index()]);
    }
}
