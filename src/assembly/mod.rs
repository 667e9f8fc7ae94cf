//! Stage: assembly of the chosen faces into the output model.
//!
//! 1. Chosen candidates on the same plane that share an edge are merged
//!    into one polygon (outer boundary and holes), and vertices that are
//!    straight-through in every polygon using them are dropped.
//! 2. Orientation is made consistent across every shared edge, then outward
//!    for each connected component by the sign of its exact volume.
//! 3. Each polygon is triangulated with exact predicates in its plane's
//!    frame (holes bridged, then ear clipping), so no triangle is degenerate
//!    or flipped.
//!
//! Every vertex stays a scaffold vertex (an exact plane triple); f64 appears
//! only when the result is written out.

pub mod cityjson;
mod merge;
mod orient;
mod triangulate;

use serde::Serialize;

use crate::candidates::arrangement::Candidates;
use crate::candidates::scaffold::{PlaneId, PointId, Scaffold};
use crate::exact::Number;
use crate::mesh::{PolygonMesh, TriangleMesh, VertexId};
use crate::selection::Selection;

/// One output polygon: a merged set of chosen faces on one plane.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputPolygon {
    /// Its plane.
    pub plane: PlaneId,
    /// Outer boundary (counter-clockwise seen from outside the model once oriented).
    pub outer: Vec<PointId>,
    /// Holes (opposite orientation).
    pub holes: Vec<Vec<PointId>>,
}

/// The assembled model.
#[derive(Clone, Debug, Serialize)]
pub struct Assembled {
    /// The polygons.
    pub polygons: Vec<OutputPolygon>,
    /// Each polygon's triangles, as scaffold vertex triples.
    pub triangles: Vec<Vec<[PointId; 3]>>,
    /// Whether every shared edge is traversed in opposite directions.
    pub consistently_oriented: bool,
}

/// Why the chosen faces could not be assembled; each variant says what to do.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum AssemblyError {
    /// A polygon could not be triangulated (a broken invariant: report it).
    #[error("polygon {polygon} on plane {plane} could not be triangulated")]
    Triangulation {
        /// The polygon.
        polygon: usize,
        /// Its plane.
        plane: u32,
    },
}

/// Assembles the chosen faces (see the module documentation).
///
/// # Errors
/// [`AssemblyError`] when a polygon cannot be triangulated.
pub fn assemble<N: Number>(
    scaffold: &Scaffold<N>,
    candidates: &Candidates,
    selection: &Selection,
) -> Result<Assembled, AssemblyError> {
    let mut polygons = merge::merge_coplanar(scaffold, candidates, &selection.faces);
    merge::drop_straight_vertices(scaffold, &mut polygons);
    let consistently_oriented = orient::orient(scaffold, &mut polygons);
    let triangles = polygons
        .iter()
        .enumerate()
        .map(|(i, p)| {
            triangulate::triangulate(scaffold, p).ok_or(AssemblyError::Triangulation {
                polygon: i,
                plane: p.plane.0,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Assembled {
        polygons,
        triangles,
        consistently_oriented,
    })
}

impl Assembled {
    /// The scaffold vertices used, in first-use order, and each one's output index.
    fn used_points(&self) -> (Vec<PointId>, std::collections::HashMap<PointId, u32>) {
        let mut order = Vec::new();
        let mut index = std::collections::HashMap::new();
        for p in &self.polygons {
            for v in p.outer.iter().chain(p.holes.iter().flatten()) {
                index.entry(*v).or_insert_with(|| {
                    order.push(*v);
                    order.len() as u32 - 1
                });
            }
        }
        (order, index)
    }

    /// The model as triangles, positions rounded to f64.
    pub fn triangle_mesh<N: Number>(&self, scaffold: &Scaffold<N>) -> TriangleMesh {
        let (order, index) = self.used_points();
        let positions = order
            .iter()
            .map(|v| scaffold.vertices[v.index()].rounded)
            .collect();
        let triangles = self
            .triangles
            .iter()
            .flatten()
            .map(|t| t.map(|v| VertexId(index[&v])))
            .collect();
        TriangleMesh {
            positions,
            triangles,
        }
    }

    /// The model as polygons; a polygon with holes is written as its
    /// triangles (OFF, OBJ and PLY faces have no holes).
    pub fn polygon_mesh<N: Number>(&self, scaffold: &Scaffold<N>) -> PolygonMesh {
        self.polygon_mesh_with(scaffold, |_| false).0
    }

    /// As [`Assembled::polygon_mesh`], with the polygons for whose rounded
    /// outer corners `as_triangles` holds written as their exact
    /// triangles too; also returns how many polygons without holes were.
    pub fn polygon_mesh_with<N: Number>(
        &self,
        scaffold: &Scaffold<N>,
        as_triangles: impl Fn(&[[f64; 3]]) -> bool,
    ) -> (PolygonMesh, usize) {
        let (order, index) = self.used_points();
        let mut mesh = PolygonMesh {
            positions: order
                .iter()
                .map(|v| scaffold.vertices[v.index()].rounded)
                .collect(),
            ..PolygonMesh::default()
        };
        let mut split = 0;
        for (p, triangles) in self.polygons.iter().zip(&self.triangles) {
            let whole = p.holes.is_empty()
                && !(p.outer.len() > 3 && {
                    let corners: Vec<[f64; 3]> = p
                        .outer
                        .iter()
                        .map(|v| scaffold.vertices[v.index()].rounded)
                        .collect();
                    as_triangles(&corners)
                });
            if whole {
                mesh.push_face(p.outer.iter().map(|v| VertexId(index[v])));
            } else {
                split += usize::from(p.holes.is_empty());
                for t in triangles {
                    mesh.push_face(t.map(|v| VertexId(index[&v])));
                }
            }
        }
        (mesh, split)
    }
}
