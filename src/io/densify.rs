//! Dense, watertight meshing of a polygonal model.
//!
//! 1. Every model edge is sampled once, at spacing at most the target edge
//!    length, from its lower vertex id to its higher one; both faces of the
//!    edge use the same mesh vertices, so the mesh is watertight by
//!    construction.
//! 2. Each face gets a triangular lattice of interior points of the target
//!    spacing, in its plane frame, kept half a spacing away from its boundary.
//! 3. A constrained Delaunay triangulation (spade) of boundary and interior
//!    points keeps the triangles inside the face (parity of the constraint
//!    edges crossed from outside, so holes are left out).
//! 4. Interior points are mapped back to 3D through the plane frame, so they
//!    lie on the true plane to rounding; boundary points are the model's
//!    edges themselves.

use std::collections::HashMap;

use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::geometry::vector::{add, cross, dot, lerp, norm, scale, sub};
use crate::io::model::{ModelError, PolygonalModel};
use crate::mesh::{HygieneCounts, MeshReport, Point3, TriangleMesh, VertexId};

/// A dense mesh of a model, with each triangle's and vertex's origin.
#[derive(Clone, Debug, Default)]
pub(crate) struct Dense {
    pub mesh: TriangleMesh,
    /// Model face of each triangle.
    pub triangle_face: Vec<u32>,
    /// Model face of each interior (lattice) vertex; `None` on model edges.
    pub vertex_face: Vec<Option<u32>>,
}

/// Samples of model edges: `(lo, hi)` → mesh vertices from `lo` to `hi`.
type EdgeSamples = HashMap<(VertexId, VertexId), Vec<u32>>;

/// Meshes `model` with target edge length `h`.
///
/// # Errors
/// [`ModelError::FaceNotSimple`] when a face's rings cross or touch in its
/// plane; [`ModelError::MeshCheck`] when the result is not the closed,
/// oriented surface the model promises.
pub(crate) fn densify(model: &PolygonalModel, h: f64) -> Result<Dense, ModelError> {
    let mut dense = Dense {
        mesh: TriangleMesh {
            positions: model.vertices.clone(),
            triangles: Vec::new(),
        },
        vertex_face: vec![None; model.vertices.len()],
        ..Dense::default()
    };
    let samples = sample_edges(model, h, &mut dense);
    for f in 0..model.faces.len() {
        mesh_face(model, f, h, &samples, &mut dense)?;
    }
    check(&dense.mesh)?;
    Ok(dense)
}

impl PolygonalModel {
    /// The model as a coarse triangle mesh: its faces triangulated on
    /// their own corners, holes respected (what `structura synth --model`
    /// writes, and how a CityJSON building is read to be simplified).
    ///
    /// # Errors
    /// As the dense meshing: a face whose rings cross in its plane, or a mesh
    /// that is not the closed surface the model promises.
    pub fn triangulate(&self) -> Result<TriangleMesh, ModelError> {
        // A spacing beyond the model's size samples no edge and fills no lattice.
        let coarse = 2.0 * self.size() + 1.0;
        Ok(densify(self, coarse)?.mesh)
    }
}

/// About how many triangles [`densify`] makes of `model` at edge length
/// `h`, without meshing: a triangular lattice of spacing `h` has
/// 4 / (√3 h²) ≈ 2.31 / h² triangles per unit area, and the samples along
/// the model's edges add about one triangle each. Cheap, so it can bound
/// the work before it starts.
pub(crate) fn triangle_estimate(model: &PolygonalModel, h: f64) -> f64 {
    let perimeter: f64 = model
        .faces
        .iter()
        .flat_map(|face| face.rings())
        .map(|ring| {
            (0..ring.len())
                .map(|i| {
                    let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                    norm(sub(model.vertices[b.index()], model.vertices[a.index()]))
                })
                .sum::<f64>()
        })
        .sum();
    4.0 / 3f64.sqrt() * model.area() / (h * h) + perimeter / h
}

fn sample_edges(model: &PolygonalModel, h: f64, dense: &mut Dense) -> EdgeSamples {
    let mut samples = EdgeSamples::new();
    for face in &model.faces {
        for ring in face.rings() {
            for i in 0..ring.len() {
                let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                let key = (a.min(b), a.max(b));
                samples.entry(key).or_insert_with(|| {
                    let (p, q) = (model.vertices[key.0.index()], model.vertices[key.1.index()]);
                    let n = (norm(sub(q, p)) / h).ceil().max(1.0) as usize;
                    let mut ids = vec![key.0.0];
                    for k in 1..n {
                        dense.mesh.positions.push(lerp(p, q, k as f64 / n as f64));
                        dense.vertex_face.push(None);
                        ids.push(dense.mesh.positions.len() as u32 - 1);
                    }
                    ids.push(key.1.0);
                    ids
                });
            }
        }
    }
    samples
}

/// The boundary loops of face `f` as mesh vertex ids.
fn boundary_loops(model: &PolygonalModel, f: usize, samples: &EdgeSamples) -> Vec<Vec<u32>> {
    model.faces[f]
        .rings()
        .map(|ring| {
            let mut ids = Vec::new();
            for i in 0..ring.len() {
                let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                let s = &samples[&(a.min(b), a.max(b))];
                if a < b {
                    ids.extend(&s[..s.len() - 1]);
                } else {
                    ids.extend(s[1..].iter().rev());
                }
            }
            ids
        })
        .collect()
}

/// An orthonormal frame of a face's plane: origin on the plane, `e1` along
/// the longest outer edge, `e2 = n × e1`.
struct Frame {
    origin: Point3,
    e1: Point3,
    e2: Point3,
}

impl Frame {
    fn new(model: &PolygonalModel, f: usize) -> Self {
        let face = &model.faces[f];
        let plane = &model.planes[face.plane.index()];
        let n = plane.normal;
        let at = |i: usize| model.vertices[face.outer[i % face.outer.len()].index()];
        let longest = (0..face.outer.len())
            .map(|i| sub(at(i + 1), at(i)))
            .max_by(|a, b| norm(*a).total_cmp(&norm(*b)))
            .unwrap_or([1.0, 0.0, 0.0]);
        let d = sub(longest, scale(n, dot(longest, n)));
        let e1 = scale(d, 1.0 / norm(d));
        let p0 = at(0);
        Frame {
            origin: sub(p0, scale(n, plane.distance(p0))),
            e1,
            e2: cross(n, e1),
        }
    }

    fn to_2d(&self, p: Point3) -> [f64; 2] {
        let d = sub(p, self.origin);
        [dot(d, self.e1), dot(d, self.e2)]
    }

    fn to_3d(&self, q: [f64; 2]) -> Point3 {
        add(self.origin, add(scale(self.e1, q[0]), scale(self.e2, q[1])))
    }
}

fn mesh_face(
    model: &PolygonalModel,
    f: usize,
    h: f64,
    samples: &EdgeSamples,
    dense: &mut Dense,
) -> Result<(), ModelError> {
    let frame = Frame::new(model, f);
    let loops = boundary_loops(model, f, samples);
    let loops_2d: Vec<Vec<[f64; 2]>> = loops
        .iter()
        .map(|l| {
            l.iter()
                .map(|&v| frame.to_2d(dense.mesh.positions[v as usize]))
                .collect()
        })
        .collect();
    let lattice = lattice_points(&loops_2d, h);
    let not_simple = || ModelError::FaceNotSimple { face: f };
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
    let mut ids: Vec<u32> = Vec::new();
    let mut coords: Vec<[f64; 2]> = Vec::new();
    let mut insert = |cdt: &mut ConstrainedDelaunayTriangulation<Point2<f64>>, q: [f64; 2], id| {
        // spade refuses non-zero coordinates below 2^-142; a model vertex
        // at the origin can project to such a remnant of rounding.
        let q = q.map(|c| {
            if c.abs() < spade::MIN_ALLOWED_VALUE {
                0.0
            } else {
                c
            }
        });
        let handle = cdt
            .insert(Point2::new(q[0], q[1]))
            .map_err(|_| not_simple())?;
        if handle.index() != ids.len() {
            return Err(not_simple()); // two points of the face coincide in its plane
        }
        ids.push(id);
        coords.push(q);
        Ok(handle)
    };
    for (l, l2) in loops.iter().zip(&loops_2d) {
        let handles = l
            .iter()
            .zip(l2)
            .map(|(&v, &q)| insert(&mut cdt, q, v))
            .collect::<Result<Vec<_>, _>>()?;
        for i in 0..handles.len() {
            let (a, b) = (handles[i], handles[(i + 1) % handles.len()]);
            if cdt.try_add_constraint(a, b).is_empty() {
                return Err(not_simple());
            }
        }
    }
    for q in lattice {
        dense.mesh.positions.push(frame.to_3d(q));
        dense.vertex_face.push(Some(f as u32));
        insert(&mut cdt, q, dense.mesh.positions.len() as u32 - 1)?;
    }
    for tri in inside_triangles(&cdt) {
        let [a, b, c] = tri.map(|i| coords[i]);
        let t = tri.map(|i| VertexId(ids[i]));
        let ccw = robust::orient2d(pt(a), pt(b), pt(c)) > 0.0;
        dense
            .mesh
            .triangles
            .push(if ccw { t } else { [t[0], t[2], t[1]] });
        dense.triangle_face.push(f as u32);
    }
    Ok(())
}

fn pt(q: [f64; 2]) -> robust::Coord<f64> {
    robust::Coord { x: q[0], y: q[1] }
}

/// Triangles inside the constrained rings: odd number of constraint edges
/// crossed on the way from the outer face.
fn inside_triangles(cdt: &ConstrainedDelaunayTriangulation<Point2<f64>>) -> Vec<[usize; 3]> {
    let mut parity: Vec<Option<bool>> = vec![None; cdt.num_all_faces()];
    let mut stack = Vec::new();
    for face in cdt.inner_faces() {
        for e in face.adjacent_edges() {
            if e.rev().face().is_outer() {
                let p = cdt.is_constraint_edge(e.as_undirected().fix());
                parity[face.fix().index()] = Some(p);
                stack.push(face);
            }
        }
    }
    while let Some(face) = stack.pop() {
        let p = parity[face.fix().index()] == Some(true);
        for e in face.adjacent_edges() {
            if let Some(next) = e.rev().face().as_inner() {
                let slot = &mut parity[next.fix().index()];
                if slot.is_none() {
                    *slot = Some(p ^ cdt.is_constraint_edge(e.as_undirected().fix()));
                    stack.push(next);
                }
            }
        }
    }
    cdt.inner_faces()
        .filter(|face| parity[face.fix().index()] == Some(true))
        .map(|face| face.vertices().map(|v| v.fix().index()))
        .collect()
}

/// Points of a triangular lattice of spacing `h` inside the loops (even-odd),
/// at least `h / 2` from every boundary segment.
fn lattice_points(loops: &[Vec<[f64; 2]>], h: f64) -> Vec<[f64; 2]> {
    let outer = &loops[0];
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for q in outer {
        for k in 0..2 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    let row = h * 3f64.sqrt() / 2.0;
    let margin = h / 2.0;
    let mut points = Vec::new();
    let (j0, j1) = ((lo[1] / row).ceil() as i64, (hi[1] / row).floor() as i64);
    for j in j0..=j1 {
        let shift = if j.rem_euclid(2) == 1 { h / 2.0 } else { 0.0 };
        let (i0, i1) = (
            ((lo[0] - shift) / h).ceil() as i64,
            ((hi[0] - shift) / h).floor() as i64,
        );
        for i in i0..=i1 {
            let q = [i as f64 * h + shift, j as f64 * row];
            if inside(loops, q) && boundary_distance(loops, q) >= margin {
                points.push(q);
            }
        }
    }
    points
}

fn inside(loops: &[Vec<[f64; 2]>], q: [f64; 2]) -> bool {
    let mut odd = false;
    for l in loops {
        for i in 0..l.len() {
            let (a, b) = (l[i], l[(i + 1) % l.len()]);
            if (a[1] > q[1]) != (b[1] > q[1]) {
                let x = a[0] + (q[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                if x > q[0] {
                    odd = !odd;
                }
            }
        }
    }
    odd
}

fn boundary_distance(loops: &[Vec<[f64; 2]>], q: [f64; 2]) -> f64 {
    let mut best = f64::INFINITY;
    for l in loops {
        for i in 0..l.len() {
            best = best.min(segment_distance(l[i], l[(i + 1) % l.len()], q));
        }
    }
    best
}

fn segment_distance(a: [f64; 2], b: [f64; 2], q: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((q[0] - a[0] - t * dx).powi(2) + (q[1] - a[1] - t * dy).powi(2)).sqrt()
}

/// The dense mesh of a closed model must be a closed, 2-manifold, outward surface.
fn check(mesh: &TriangleMesh) -> Result<(), ModelError> {
    let r = MeshReport::new(mesh, &HygieneCounts::default());
    let ok =
        r.watertight && r.manifold && r.consistently_oriented && r.volume.is_some_and(|v| v > 0.0);
    if ok {
        Ok(())
    } else {
        Err(ModelError::MeshCheck(format!(
            "watertight {}, 2-manifold {}, oriented {}, volume {:?}",
            r.watertight, r.manifold, r.consistently_oriented, r.volume
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::{Dimensions, Kind, build};

    #[test]
    fn a_gable_house_becomes_a_closed_mesh_with_vertices_on_their_planes() {
        let model = build(Kind::Gable, &Dimensions::default()).unwrap();
        let dense = densify(&model, 0.5).unwrap();
        for (t, &f) in dense.mesh.triangles.iter().zip(&dense.triangle_face) {
            let plane = &model.planes[model.faces[f as usize].plane.index()];
            for v in t {
                let d = plane.distance(dense.mesh.positions[v.index()]);
                assert!(d.abs() < 1e-12 * model.size(), "{d}");
            }
        }
        let longest = dense
            .mesh
            .triangles
            .iter()
            .flat_map(|t| (0..3).map(move |i| (t[i], t[(i + 1) % 3])))
            .map(|(a, b)| {
                norm(sub(
                    dense.mesh.positions[a.index()],
                    dense.mesh.positions[b.index()],
                ))
            })
            .fold(0.0, f64::max);
        assert!(longest < 2.0 * 0.5, "{longest}");
    }

    #[test]
    fn lattice_keeps_away_from_the_boundary_and_out_of_holes() {
        let square = |s: f64| vec![[-s, -s], [s, -s], [s, s], [-s, s]];
        let loops = vec![square(2.0), square(1.0)];
        let pts = lattice_points(&loops, 0.25);
        assert!(!pts.is_empty());
        for q in &pts {
            assert!(q[0].abs().max(q[1].abs()) > 1.0 + 0.124, "{q:?}");
            assert!(q[0].abs().max(q[1].abs()) < 2.0 - 0.124, "{q:?}");
        }
    }
}
