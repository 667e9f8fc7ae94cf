//! The mesh validity report (`structura info`), also used to certify outputs.
//!
//! Definitions, so that figures can be compared with other tools:
//! - *components*: classes of faces connected through shared edges (as
//!   MeshLab counts them); a vertex where components touch counts in each;
//! - *boundary edge*: an edge with one face; *non-manifold edge*: more than two;
//! - *non-manifold vertex*: a vertex whose faces form more than one fan
//!   (faces joined through the edges at that vertex);
//! - *consistently oriented*: every edge with two faces is traversed in
//!   opposite directions by them;
//! - *watertight*: every edge has exactly two faces;
//! - *Euler characteristic* χ = V − E + F; *genus* g = (2 − χ − b) / 2 for a
//!   component with b boundary loops, defined when the component is
//!   manifold and consistently oriented;
//! - *volume*: signed (positive when the faces point outwards), defined
//!   when every component is watertight, manifold and consistently oriented.

use crate::geometry::boxes::bounds;
use crate::geometry::vector::{cross, norm, sub};
use std::fmt;

use super::{EdgeId, FaceId, HygieneCounts, Point3, Topology, TriangleMesh, VertexId};

/// Axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct BoundingBox {
    /// Smallest coordinates.
    pub min: Point3,
    /// Largest coordinates.
    pub max: Point3,
    /// Length of the diagonal.
    pub diagonal: f64,
}

/// Figures of one connected component.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ComponentReport {
    /// Vertices.
    pub vertices: usize,
    /// Edges.
    pub edges: usize,
    /// Faces.
    pub faces: usize,
    /// V − E + F.
    pub euler_characteristic: i64,
    /// Connected pieces of the boundary (loops, for a manifold component).
    pub boundary_loops: usize,
    /// No non-manifold edge or vertex.
    pub manifold: bool,
    /// Every two-face edge traversed in opposite directions.
    pub consistently_oriented: bool,
    /// No boundary edge.
    pub closed: bool,
    /// Genus, where defined (manifold and consistently oriented).
    pub genus: Option<u64>,
    /// Signed volume, where closed, manifold and consistently oriented.
    pub volume: Option<f64>,
}

/// What `structura info` prints: topology, validity and size of a mesh.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MeshReport {
    /// Vertices (after hygiene).
    pub vertices: usize,
    /// Distinct edges.
    pub edges: usize,
    /// Triangles (after hygiene).
    pub faces: usize,
    /// Connected components (faces joined through shared edges).
    pub components: usize,
    /// Edges with one face.
    pub boundary_edges: usize,
    /// Connected pieces of the boundary.
    pub boundary_loops: usize,
    /// Edges with more than two faces.
    pub non_manifold_edges: usize,
    /// Vertices whose faces form more than one fan.
    pub non_manifold_vertices: usize,
    /// V − E + F of the whole mesh.
    pub euler_characteristic: i64,
    /// Sum of the components' genera, where every component has one.
    pub genus: Option<u64>,
    /// Every edge has exactly two faces.
    pub watertight: bool,
    /// No non-manifold edge or vertex.
    pub manifold: bool,
    /// Every two-face edge is traversed in opposite directions.
    pub consistently_oriented: bool,
    /// Bounding box of the vertices.
    pub bounding_box: BoundingBox,
    /// Total triangle area.
    pub surface_area: f64,
    /// Signed enclosed volume, where every component is closed, manifold and oriented.
    pub volume: Option<f64>,
    /// Mean length of the distinct edges.
    pub mean_edge_length: f64,
    /// What input hygiene changed.
    pub hygiene: HygieneCounts,
    /// Per-component figures, in order of each component's first face.
    pub per_component: Vec<ComponentReport>,
}

/// Union–find over `0..n` (petgraph's, with path compression).
type Dsu = petgraph::unionfind::UnionFind<u32>;

impl MeshReport {
    /// Builds the topology of `mesh` and reports on it.
    pub fn new(mesh: &TriangleMesh, hygiene: &HygieneCounts) -> Self {
        Self::with_topology(mesh, &Topology::new(mesh), hygiene)
    }

    /// Reports on `mesh` with its already built topology.
    pub fn with_topology(
        mesh: &TriangleMesh,
        topology: &Topology,
        hygiene: &HygieneCounts,
    ) -> Self {
        let facts = EdgeFacts::new(mesh, topology);
        let mut fans = corner_fans(mesh, topology);
        let non_manifold_vertex = non_manifold_vertices(mesh, topology, &mut fans);
        let components = components(topology);
        let per_component = component_reports(mesh, topology, &facts, &mut fans, &components);
        let genus = per_component.iter().map(|c| c.genus).sum();
        let volume = per_component.iter().map(|c| c.volume).sum();
        let (vertices, edges, faces) = (
            mesh.positions.len(),
            topology.edge_count(),
            mesh.triangles.len(),
        );
        let boundary_edges = facts.faces.iter().filter(|&&n| n == 1).count();
        let non_manifold_edges = facts.faces.iter().filter(|&&n| n > 2).count();
        let non_manifold_vertices = non_manifold_vertex.iter().filter(|&&b| b).count();
        MeshReport {
            vertices,
            edges,
            faces,
            components: per_component.len(),
            boundary_edges,
            boundary_loops: per_component.iter().map(|c| c.boundary_loops).sum(),
            non_manifold_edges,
            non_manifold_vertices,
            euler_characteristic: vertices as i64 - edges as i64 + faces as i64,
            genus,
            watertight: boundary_edges == 0 && non_manifold_edges == 0,
            manifold: non_manifold_edges == 0 && non_manifold_vertices == 0,
            consistently_oriented: facts.inconsistent.iter().all(|&b| !b),
            bounding_box: bounding_box(&mesh.positions),
            surface_area: (0..faces).map(|f| mesh.face_area(FaceId(f as u32))).sum(),
            volume,
            mean_edge_length: mean_edge_length(mesh, topology),
            hygiene: *hygiene,
            per_component,
        }
    }
}

/// Per edge: its number of faces and whether two faces traverse it the same way.
struct EdgeFacts {
    faces: Vec<usize>,
    inconsistent: Vec<bool>,
}

impl EdgeFacts {
    fn new(mesh: &TriangleMesh, topology: &Topology) -> Self {
        let n = topology.edge_count();
        let faces: Vec<usize> = (0..n)
            .map(|e| topology.edge_faces(EdgeId(e as u32)).len())
            .collect();
        let inconsistent = (0..n)
            .map(|e| {
                let e = EdgeId(e as u32);
                match *topology.edge_faces(e) {
                    [f, g] => forward(mesh, topology, f, e) == forward(mesh, topology, g, e),
                    _ => false,
                }
            })
            .collect();
        Self {
            faces,
            inconsistent,
        }
    }
}

/// Whether face `f` traverses edge `e` from its smaller vertex to its larger.
fn forward(mesh: &TriangleMesh, topology: &Topology, f: FaceId, e: EdgeId) -> bool {
    let k = topology
        .face_edges(f)
        .iter()
        .position(|&x| x == e)
        .unwrap_or(0);
    let t = mesh.triangles[f.index()];
    t[k] < t[(k + 1) % 3]
}

/// The fan of every corner (`3 f + k`): corners at one vertex are in one
/// fan when their faces are joined through edges at that vertex.
fn corner_fans(mesh: &TriangleMesh, topology: &Topology) -> Dsu {
    let mut dsu = Dsu::new(mesh.triangles.len() * 3);
    for (e, &[a, b]) in topology.edges().iter().enumerate() {
        let faces = topology.edge_faces(EdgeId(e as u32));
        for &g in &faces[1..] {
            for v in [a, b] {
                dsu.union(corner(mesh, faces[0], v), corner(mesh, g, v));
            }
        }
    }
    dsu
}

/// The corner id of vertex `v` in face `f`.
fn corner(mesh: &TriangleMesh, f: FaceId, v: VertexId) -> u32 {
    let k = mesh.triangles[f.index()]
        .iter()
        .position(|&x| x == v)
        .unwrap_or(0);
    f.0 * 3 + k as u32
}

/// Marks vertices whose faces form more than one fan.
fn non_manifold_vertices(mesh: &TriangleMesh, topology: &Topology, fans: &mut Dsu) -> Vec<bool> {
    (0..mesh.positions.len())
        .map(|v| {
            let v = VertexId(v as u32);
            let mut roots = topology
                .vertex_faces(v)
                .iter()
                .map(|&f| fans.find_mut(corner(mesh, f, v)));
            let first = roots.next();
            roots.any(|r| Some(r) != first)
        })
        .collect()
}

/// Component id of every face (faces joined through shared edges, as
/// MeshLab counts them), numbered in order of first face.
pub(crate) fn components(topology: &Topology) -> Vec<u32> {
    let mut dsu = Dsu::new(topology.face_count());
    for e in 0..topology.edge_count() {
        let faces = topology.edge_faces(EdgeId(e as u32));
        for &g in &faces[1..] {
            dsu.union(faces[0].0, g.0);
        }
    }
    let mut id_of_root = vec![u32::MAX; topology.face_count()];
    let mut next = 0;
    (0..topology.face_count() as u32)
        .map(|f| {
            let r = dsu.find_mut(f) as usize;
            if id_of_root[r] == u32::MAX {
                id_of_root[r] = next;
                next += 1;
            }
            id_of_root[r]
        })
        .collect()
}

fn empty_component() -> ComponentReport {
    ComponentReport {
        vertices: 0,
        edges: 0,
        faces: 0,
        euler_characteristic: 0,
        boundary_loops: 0,
        manifold: true,
        consistently_oriented: true,
        closed: true,
        genus: None,
        volume: None,
    }
}

fn component_reports(
    mesh: &TriangleMesh,
    topology: &Topology,
    facts: &EdgeFacts,
    fans: &mut Dsu,
    component: &[u32],
) -> Vec<ComponentReport> {
    let count = component.iter().max().map_or(0, |&m| m as usize + 1);
    let mut reports = vec![empty_component(); count];
    count_vertices(mesh, topology, fans, component, &mut reports);
    for (e, faces) in facts.faces.iter().enumerate() {
        let r = &mut reports[component[topology.edge_faces(EdgeId(e as u32))[0].index()] as usize];
        r.edges += 1;
        r.manifold &= *faces <= 2;
        r.closed &= *faces != 1;
        r.consistently_oriented &= !facts.inconsistent[e];
    }
    let centre = bounding_box(&mesh.positions).centre();
    let mut volumes = vec![0.0; count];
    for (t, &c) in mesh.triangles.iter().zip(component) {
        reports[c as usize].faces += 1;
        volumes[c as usize] += signed_volume(t.map(|v| mesh.positions[v.index()]), centre);
    }
    let loops = boundary_loops(topology, facts, component, count);
    for (c, r) in reports.iter_mut().enumerate() {
        r.euler_characteristic = r.vertices as i64 - r.edges as i64 + r.faces as i64;
        r.boundary_loops = loops[c];
        let twice = 2 - r.euler_characteristic - r.boundary_loops as i64;
        let orientable = r.manifold && r.consistently_oriented;
        r.genus = (orientable && twice >= 0 && twice % 2 == 0).then_some(twice as u64 / 2);
        r.volume = (orientable && r.closed).then_some(volumes[c]);
    }
    reports
}

/// Counts each vertex once in every component that uses it, and marks a
/// component non-manifold where its own faces form several fans at a vertex.
fn count_vertices(
    mesh: &TriangleMesh,
    topology: &Topology,
    fans: &mut Dsu,
    component: &[u32],
    reports: &mut [ComponentReport],
) {
    let mut seen: Vec<(u32, u32)> = Vec::new();
    for v in 0..mesh.positions.len() {
        let v = VertexId(v as u32);
        seen.clear();
        seen.extend(
            topology
                .vertex_faces(v)
                .iter()
                .map(|&f| (component[f.index()], fans.find_mut(corner(mesh, f, v)))),
        );
        seen.sort_unstable();
        seen.dedup();
        for (i, &(c, _)) in seen.iter().enumerate() {
            let r = &mut reports[c as usize];
            match i.checked_sub(1).map(|j| seen[j].0) {
                Some(previous) if previous == c => r.manifold = false,
                _ => r.vertices += 1,
            }
        }
    }
}

/// Connected pieces of each component's boundary edges (boundary edges of
/// one component joined at shared vertices).
fn boundary_loops(
    topology: &Topology,
    facts: &EdgeFacts,
    component: &[u32],
    count: usize,
) -> Vec<usize> {
    let edge_component = |e: EdgeId| component[topology.edge_faces(e)[0].index()];
    let is_boundary = |e: EdgeId| facts.faces[e.index()] == 1;
    let mut dsu = Dsu::new(topology.edge_count());
    for v in 0..topology.vertex_count() {
        let edges = topology.vertex_edges(VertexId(v as u32));
        let mut boundary = edges.iter().copied().filter(|&e| is_boundary(e));
        if let Some(first) = boundary.next() {
            for e in boundary {
                if edge_component(e) == edge_component(first) {
                    dsu.union(first.0, e.0);
                }
            }
        }
    }
    let mut loops = vec![0; count];
    for e in 0..topology.edge_count() as u32 {
        if is_boundary(EdgeId(e)) && dsu.find_mut(e) == e {
            loops[edge_component(EdgeId(e)) as usize] += 1;
        }
    }
    loops
}

impl BoundingBox {
    /// The centre of the box.
    pub fn centre(&self) -> Point3 {
        [0, 1, 2].map(|i| 0.5 * (self.min[i] + self.max[i]))
    }
}

pub(crate) fn bounding_box(positions: &[Point3]) -> BoundingBox {
    let [mut min, mut max] = bounds(positions.iter().copied());
    if positions.is_empty() {
        (min, max) = ([0.0; 3], [0.0; 3]);
    }
    let diagonal = (0..3)
        .map(|i| (max[i] - min[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    BoundingBox { min, max, diagonal }
}

/// Area of a triangle.
pub(crate) fn triangle_area([p, q, r]: [Point3; 3]) -> f64 {
    0.5 * norm(cross(sub(q, p), sub(r, p)))
}

/// Signed volume of the tetrahedron (centre, p, q, r); the centre is near the
/// mesh to keep the sum well conditioned.
fn signed_volume([p, q, r]: [Point3; 3], centre: Point3) -> f64 {
    let (a, b, c) = (sub(p, centre), sub(q, centre), sub(r, centre));
    let x = cross(b, c);
    (a[0] * x[0] + a[1] * x[1] + a[2] * x[2]) / 6.0
}

fn mean_edge_length(mesh: &TriangleMesh, topology: &Topology) -> f64 {
    let edges = topology.edges();
    if edges.is_empty() {
        return 0.0;
    }
    let total: f64 = edges
        .iter()
        .map(|&[a, b]| norm(sub(mesh.positions[a.index()], mesh.positions[b.index()])))
        .sum();
    total / edges.len() as f64
}

impl fmt::Display for MeshReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let yes = |b: bool| if b { "yes" } else { "no" };
        let h = &self.hygiene;
        writeln!(
            f,
            "  stored            {} vertices, {} faces",
            h.stored_vertices, h.stored_faces
        )?;
        writeln!(
            f,
            "  hygiene           {} polygons triangulated (into {} triangles), {} duplicate vertices merged, {} unreferenced vertices removed, {} degenerate and {} repeated triangles dropped",
            h.polygons_triangulated,
            h.triangles_from_polygons,
            h.duplicate_vertices_merged,
            h.unreferenced_vertices_removed,
            h.degenerate_triangles_dropped,
            h.repeated_triangles_dropped
        )?;
        writeln!(f, "  vertices          {}", self.vertices)?;
        writeln!(f, "  edges             {}", self.edges)?;
        writeln!(f, "  faces             {}", self.faces)?;
        writeln!(f, "  components        {}", self.components)?;
        writeln!(
            f,
            "  boundary edges    {} ({} loops)",
            self.boundary_edges, self.boundary_loops
        )?;
        writeln!(
            f,
            "  non-manifold      {} edges, {} vertices",
            self.non_manifold_edges, self.non_manifold_vertices
        )?;
        writeln!(f, "  euler             {}", self.euler_characteristic)?;
        match self.genus {
            Some(g) => writeln!(f, "  genus             {g}")?,
            None => writeln!(
                f,
                "  genus             undefined (not manifold or not oriented)"
            )?,
        }
        writeln!(f, "  watertight        {}", yes(self.watertight))?;
        writeln!(f, "  2-manifold        {}", yes(self.manifold))?;
        writeln!(f, "  oriented          {}", yes(self.consistently_oriented))?;
        let b = &self.bounding_box;
        writeln!(f, "  bounding box      {:?} .. {:?}", b.min, b.max)?;
        writeln!(f, "  diagonal          {}", b.diagonal)?;
        writeln!(f, "  surface area      {}", self.surface_area)?;
        match self.volume {
            Some(v) => writeln!(f, "  volume            {v}")?,
            None => writeln!(f, "  volume            undefined (not closed)")?,
        }
        write!(f, "  mean edge length  {}", self.mean_edge_length)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(positions: &[Point3], faces: &[[u32; 3]]) -> TriangleMesh {
        TriangleMesh {
            positions: positions.to_vec(),
            triangles: faces.iter().map(|f| f.map(VertexId)).collect(),
        }
    }

    const TETRA: [Point3; 4] = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    const TETRA_FACES: [[u32; 3]; 4] = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];

    #[test]
    fn closed_tetrahedron() {
        let r = MeshReport::new(&tri(&TETRA, &TETRA_FACES), &HygieneCounts::default());
        assert_eq!(
            (r.vertices, r.edges, r.faces, r.euler_characteristic),
            (4, 6, 4, 2)
        );
        assert!(r.watertight && r.manifold && r.consistently_oriented);
        assert_eq!(r.genus, Some(0));
        assert!((r.volume.unwrap() - 1.0 / 6.0).abs() < 1e-15);
        assert_eq!(r.boundary_loops, 0);
    }

    #[test]
    fn flipped_face_breaks_orientation() {
        let mut faces = TETRA_FACES;
        faces[0] = [0, 1, 2];
        let r = MeshReport::new(&tri(&TETRA, &faces), &HygieneCounts::default());
        assert!(r.watertight && !r.consistently_oriented);
        assert_eq!((r.genus, r.volume), (None, None));
    }

    #[test]
    fn open_tetrahedron_has_one_loop_and_genus_zero() {
        let r = MeshReport::new(&tri(&TETRA, &TETRA_FACES[1..]), &HygieneCounts::default());
        assert_eq!(
            (r.boundary_edges, r.boundary_loops, r.genus),
            (3, 1, Some(0))
        );
        assert!(!r.watertight && r.volume.is_none());
    }

    #[test]
    fn two_tetrahedra_sharing_a_vertex() {
        let mut positions = TETRA.to_vec();
        positions.extend([[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]);
        // Second tetrahedron (0, 4, 5, 6), the first mirrored through the origin.
        let faces = [
            TETRA_FACES.to_vec(),
            TETRA_FACES
                .iter()
                .map(|f| f.map(|v| if v == 0 { 0 } else { v + 3 }))
                .collect(),
        ]
        .concat();
        let r = MeshReport::new(&tri(&positions, &faces), &HygieneCounts::default());
        assert_eq!(r.components, 2);
        assert_eq!(r.non_manifold_vertices, 1);
        assert_eq!(r.non_manifold_edges, 0);
        assert!(r.watertight && !r.manifold);
        // Each tetrahedron on its own is a closed manifold sphere.
        assert!(
            r.per_component
                .iter()
                .all(|c| c.manifold && c.vertices == 4 && c.genus == Some(0))
        );
    }

    #[test]
    fn three_faces_on_an_edge() {
        let positions = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let r = MeshReport::new(
            &tri(&positions, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]),
            &HygieneCounts::default(),
        );
        assert_eq!(r.non_manifold_edges, 1);
        assert!(!r.manifold && !r.watertight);
    }

    #[test]
    fn torus_has_genus_one() {
        // A 4 × 4 quad torus, each quad split in two.
        let n = 4u32;
        let mut positions = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (u, v) = (
                    i as f64 * std::f64::consts::TAU / 4.0,
                    j as f64 * std::f64::consts::TAU / 4.0,
                );
                positions.push([
                    (2.0 + v.cos()) * u.cos(),
                    (2.0 + v.cos()) * u.sin(),
                    v.sin(),
                ]);
            }
        }
        let id = |i: u32, j: u32| (i % n) * n + (j % n);
        let mut faces = Vec::new();
        for i in 0..n {
            for j in 0..n {
                faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let r = MeshReport::new(&tri(&positions, &faces), &HygieneCounts::default());
        assert_eq!(r.euler_characteristic, 0);
        assert_eq!(r.genus, Some(1));
        assert!(r.watertight && r.manifold && r.consistently_oriented);
    }
}
