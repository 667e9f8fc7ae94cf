//! Adjacency of a triangle mesh, non-manifold configurations included.
//!
//! Edges are the distinct unordered vertex pairs of the triangles, sorted,
//! so edge ids are deterministic. Every relation is stored in compressed
//! rows (an offsets array and a flat array), so an edge may have any number
//! of faces: 1 (boundary), 2 (manifold) or more (non-manifold).

use super::{EdgeId, FaceId, TriangleMesh, VertexId};

/// Edge, face and vertex adjacency of a [`TriangleMesh`].
#[derive(Clone, Debug)]
pub struct Topology {
    edges: Vec<[VertexId; 2]>,
    edge_face_offsets: Vec<u32>,
    edge_faces: Vec<FaceId>,
    face_edges: Vec<[EdgeId; 3]>,
    vertex_face_offsets: Vec<u32>,
    vertex_faces: Vec<FaceId>,
    neighbour_offsets: Vec<u32>,
    neighbours: Vec<VertexId>,
    neighbour_edges: Vec<EdgeId>,
}

/// Compressed rows from (row, value) pairs, rows in `0..rows`, keeping input order within a row.
fn rows<T: Copy + Default>(
    rows: usize,
    pairs: impl Iterator<Item = (usize, T)> + Clone,
) -> (Vec<u32>, Vec<T>) {
    let mut offsets = vec![0u32; rows + 1];
    for (r, _) in pairs.clone() {
        offsets[r + 1] += 1;
    }
    for i in 0..rows {
        offsets[i + 1] += offsets[i];
    }
    let mut fill = offsets.clone();
    let mut values = vec![T::default(); offsets[rows] as usize];
    for (r, v) in pairs {
        values[fill[r] as usize] = v;
        fill[r] += 1;
    }
    (offsets, values)
}

impl Topology {
    /// Builds the adjacency in O(F log F).
    ///
    /// Triangles should have three distinct vertices (as [`super::clean`]
    /// guarantees); a repeated vertex gives a loop edge but no panic.
    pub fn new(mesh: &TriangleMesh) -> Self {
        let nv = mesh.positions.len();
        let mut half: Vec<(u64, u32)> = Vec::with_capacity(mesh.triangles.len() * 3);
        for (f, t) in mesh.triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k].0, t[(k + 1) % 3].0);
                half.push((
                    (a.min(b) as u64) << 32 | a.max(b) as u64,
                    (f * 3 + k) as u32,
                ));
            }
        }
        half.sort_unstable();
        let mut edges = Vec::new();
        let mut face_edges = vec![[EdgeId(0); 3]; mesh.triangles.len()];
        let mut edge_of_half = Vec::with_capacity(half.len());
        for (i, &(key, fk)) in half.iter().enumerate() {
            if i == 0 || half[i - 1].0 != key {
                edges.push([VertexId((key >> 32) as u32), VertexId(key as u32)]);
            }
            let e = EdgeId(edges.len() as u32 - 1);
            face_edges[fk as usize / 3][fk as usize % 3] = e;
            edge_of_half.push(e);
        }
        let (edge_face_offsets, edge_faces) = rows(
            edges.len(),
            half.iter()
                .zip(&edge_of_half)
                .map(|(&(_, fk), e)| (e.index(), FaceId(fk / 3))),
        );
        let corners = mesh
            .triangles
            .iter()
            .enumerate()
            .flat_map(|(f, t)| t.iter().map(move |v| (v.index(), FaceId(f as u32))));
        let (vertex_face_offsets, vertex_faces) = rows(nv, corners);
        let ends = edges.iter().enumerate().flat_map(|(e, [a, b])| {
            let e = EdgeId(e as u32);
            [(a.index(), (*b, e)), (b.index(), (*a, e))]
        });
        let (neighbour_offsets, pairs) = rows(nv, ends);
        let (neighbours, neighbour_edges) = pairs.into_iter().unzip();
        Self {
            edges,
            edge_face_offsets,
            edge_faces,
            face_edges,
            vertex_face_offsets,
            vertex_faces,
            neighbour_offsets,
            neighbours,
            neighbour_edges,
        }
    }

    /// Number of distinct edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Number of vertices (used or not).
    pub fn vertex_count(&self) -> usize {
        self.vertex_face_offsets.len() - 1
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.face_edges.len()
    }

    /// The two vertices of edge `e`, smaller id first.
    pub fn edge(&self, e: EdgeId) -> [VertexId; 2] {
        self.edges[e.index()]
    }

    /// All edges, in id order.
    pub fn edges(&self) -> &[[VertexId; 2]] {
        &self.edges
    }

    /// The faces on edge `e`, in increasing id order.
    pub fn edge_faces(&self, e: EdgeId) -> &[FaceId] {
        let i = e.index();
        &self.edge_faces[self.edge_face_offsets[i] as usize..self.edge_face_offsets[i + 1] as usize]
    }

    /// The edges of face `f`: edge `k` joins corners `k` and `k + 1`.
    pub fn face_edges(&self, f: FaceId) -> [EdgeId; 3] {
        self.face_edges[f.index()]
    }

    /// The faces around vertex `v`, in increasing id order.
    pub fn vertex_faces(&self, v: VertexId) -> &[FaceId] {
        let i = v.index();
        &self.vertex_faces
            [self.vertex_face_offsets[i] as usize..self.vertex_face_offsets[i + 1] as usize]
    }

    /// The vertices joined to `v` by an edge, in increasing id order.
    pub fn neighbours(&self, v: VertexId) -> &[VertexId] {
        let i = v.index();
        &self.neighbours[self.neighbour_offsets[i] as usize..self.neighbour_offsets[i + 1] as usize]
    }

    /// The edges at `v`, aligned with [`Topology::neighbours`].
    pub fn vertex_edges(&self, v: VertexId) -> &[EdgeId] {
        let i = v.index();
        &self.neighbour_edges
            [self.neighbour_offsets[i] as usize..self.neighbour_offsets[i + 1] as usize]
    }

    /// The edge joining `a` and `b`, if any.
    pub fn find_edge(&self, a: VertexId, b: VertexId) -> Option<EdgeId> {
        let i = self.neighbours(a).binary_search(&b).ok()?;
        Some(self.vertex_edges(a)[i])
    }

    /// Faces sharing an edge with `f` (each once, `f` excluded).
    pub fn face_neighbours(&self, f: FaceId) -> impl Iterator<Item = FaceId> + '_ {
        self.face_edges(f)
            .into_iter()
            .flat_map(move |e| self.edge_faces(e).iter().copied().filter(move |&g| g != f))
    }
}

/// Breadth-first k-ring neighbourhoods with reusable buffers.
///
/// The vertex k-ring of a set of seed vertices is every vertex within `k`
/// edges of a seed (seeds included). The face k-ring of a face `f` is `f`
/// for `k = 0`, and for `k ≥ 1` every face with a corner in the vertex
/// (k − 1)-ring of `f`'s corners: the 1-ring is the faces sharing a vertex
/// with `f`. Results come in breadth-first order and are deterministic.
pub struct RingWalker {
    vertex_mark: Vec<u32>,
    face_mark: Vec<u32>,
    stamp: u32,
    frontier: Vec<VertexId>,
}

impl RingWalker {
    /// A walker for meshes with the topology's numbers of vertices and faces.
    pub fn new(topology: &Topology) -> Self {
        Self {
            vertex_mark: vec![0; topology.vertex_count()],
            face_mark: vec![0; topology.face_count()],
            stamp: 0,
            frontier: Vec::new(),
        }
    }

    fn next_stamp(&mut self) -> u32 {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.vertex_mark.fill(0);
            self.face_mark.fill(0);
            self.stamp = 1;
        }
        self.stamp
    }

    /// Writes the vertex `k`-ring of `seeds` into `out` (cleared first).
    pub fn vertex_ring(
        &mut self,
        topology: &Topology,
        seeds: &[VertexId],
        k: usize,
        out: &mut Vec<VertexId>,
    ) {
        self.vertex_ring_at_most(topology, seeds, k, usize::MAX, out);
    }

    /// As [`vertex_ring`](Self::vertex_ring), stopping once `out` holds
    /// `max` vertices (the seeds always count in full): the first `max` in
    /// breadth-first order, so the work is at most about `max` whatever the
    /// valences. Near the centre of a fan of 20,000 triangles every 2-ring
    /// would otherwise hold the whole fan.
    pub fn vertex_ring_at_most(
        &mut self,
        topology: &Topology,
        seeds: &[VertexId],
        k: usize,
        max: usize,
        out: &mut Vec<VertexId>,
    ) {
        let stamp = self.next_stamp();
        out.clear();
        for &s in seeds {
            if std::mem::replace(&mut self.vertex_mark[s.index()], stamp) != stamp {
                out.push(s);
            }
        }
        let mut start = 0;
        for _ in 0..k {
            let end = out.len();
            for i in start..end {
                for &w in topology.neighbours(out[i]) {
                    if out.len() >= max {
                        return;
                    }
                    if std::mem::replace(&mut self.vertex_mark[w.index()], stamp) != stamp {
                        out.push(w);
                    }
                }
            }
            if out.len() == end {
                break;
            }
            start = end;
        }
    }

    /// Writes the face `k`-ring of face `f` into `out` (cleared first).
    pub fn face_ring(
        &mut self,
        topology: &Topology,
        mesh: &TriangleMesh,
        f: FaceId,
        k: usize,
        out: &mut Vec<FaceId>,
    ) {
        out.clear();
        if k == 0 {
            out.push(f);
            return;
        }
        let mut ring = std::mem::take(&mut self.frontier);
        self.vertex_ring(topology, &mesh.triangles[f.index()], k - 1, &mut ring);
        let stamp = self.stamp;
        out.push(f);
        self.face_mark[f.index()] = stamp;
        for &v in &ring {
            for &g in topology.vertex_faces(v) {
                if std::mem::replace(&mut self.face_mark[g.index()], stamp) != stamp {
                    out.push(g);
                }
            }
        }
        self.frontier = ring;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 × 2 grid of squares, each cut into two triangles (9 vertices, 8 faces).
    fn grid() -> TriangleMesh {
        let positions = (0..9)
            .map(|i| [(i % 3) as f64, (i / 3) as f64, 0.0])
            .collect();
        let mut triangles = Vec::new();
        for y in 0..2u32 {
            for x in 0..2u32 {
                let v = y * 3 + x;
                triangles.push([v, v + 1, v + 4].map(VertexId));
                triangles.push([v, v + 4, v + 3].map(VertexId));
            }
        }
        TriangleMesh {
            positions,
            triangles,
        }
    }

    #[test]
    fn counts_edges_and_incidences() {
        let mesh = grid();
        let t = Topology::new(&mesh);
        assert_eq!(t.edge_count(), 16);
        let boundary = (0..16)
            .filter(|&e| t.edge_faces(EdgeId(e)).len() == 1)
            .count();
        assert_eq!(boundary, 8);
        assert_eq!(t.vertex_faces(VertexId(4)).len(), 6);
        assert_eq!(t.neighbours(VertexId(4)), [0, 1, 3, 5, 7, 8].map(VertexId));
        let e = t.find_edge(VertexId(4), VertexId(0)).unwrap();
        assert_eq!(t.edge(e), [VertexId(0), VertexId(4)]);
        assert_eq!(t.edge_faces(e), [FaceId(0), FaceId(1)]);
        assert_eq!(t.find_edge(VertexId(0), VertexId(8)), None);
    }

    #[test]
    fn non_manifold_edges_keep_all_faces() {
        let positions = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let triangles = vec![
            [0, 1, 2].map(VertexId),
            [1, 0, 3].map(VertexId),
            [0, 1, 4].map(VertexId),
        ];
        let t = Topology::new(&TriangleMesh {
            positions,
            triangles,
        });
        let e = t.find_edge(VertexId(0), VertexId(1)).unwrap();
        assert_eq!(t.edge_faces(e).len(), 3);
        assert_eq!(t.face_neighbours(FaceId(0)).count(), 2);
    }

    #[test]
    fn rings_grow_by_one_edge_per_step() {
        let mesh = grid();
        let t = Topology::new(&mesh);
        let mut walker = RingWalker::new(&t);
        let mut ring = Vec::new();
        walker.vertex_ring(&t, &[VertexId(0)], 0, &mut ring);
        assert_eq!(ring, [VertexId(0)]);
        walker.vertex_ring(&t, &[VertexId(0)], 1, &mut ring);
        assert_eq!(ring, [0, 1, 3, 4].map(VertexId));
        walker.vertex_ring(&t, &[VertexId(0)], 2, &mut ring);
        assert_eq!(ring.len(), 9);
        let mut first = Vec::new();
        walker.vertex_ring_at_most(&t, &[VertexId(0)], 2, 5, &mut first);
        assert_eq!(first, ring[..5]);
        walker.vertex_ring_at_most(&t, &[VertexId(0), VertexId(8)], 2, 1, &mut first);
        assert_eq!(first, [0, 8].map(VertexId), "the seeds count in full");
        let mut faces = Vec::new();
        walker.face_ring(&t, &mesh, FaceId(0), 1, &mut faces);
        faces.sort();
        // Faces with a corner in face 0 = (0, 1, 4): all but (3, 7, 6).
        assert_eq!(faces, [0, 1, 2, 3, 4, 6, 7].map(FaceId));
        walker.face_ring(&t, &mesh, FaceId(7), 0, &mut faces);
        assert_eq!(faces, [FaceId(7)]);
    }
}
