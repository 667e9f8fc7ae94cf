//! The true shape: a closed polygonal model with one plane per face.
//!
//! A [`PolygonalModel`] is built from loose polygons ([`Polygon3`]) by
//! [`PolygonalModel::from_polygons`], which merges bit-identical corners,
//! checks that every edge is shared by exactly two faces (so there are no
//! T-junctions), orients every face outward and fits each face's plane.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use crate::geometry::vector::{add, cross, dot, norm, scale, sub};
use crate::mesh::{Point3, VertexId};

/// Index of a plane of a [`PolygonalModel`].
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
#[serde(transparent)]
pub struct PlaneId(pub u32);

impl PlaneId {
    /// The id as an index into [`PolygonalModel::planes`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// What a face is part of, as CityJSON's semantic surfaces name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Semantic {
    /// A roof surface (also the tops of parapets, chimneys and dormers).
    Roof,
    /// A vertical (or nearly vertical) wall.
    Wall,
    /// The ground (bottom) surface.
    Ground,
}

impl Semantic {
    /// The class of a face by its outward unit normal: a wall when the normal
    /// is within [`Semantic::WALL_NZ`] of horizontal, otherwise a roof when it
    /// points up and the ground when it points down.
    pub fn from_normal(normal: Point3) -> Self {
        if normal[2].abs() <= Self::WALL_NZ {
            Semantic::Wall
        } else if normal[2] > 0.0 {
            Semantic::Roof
        } else {
            Semantic::Ground
        }
    }

    /// Largest |n_z| of a wall: sin 10°, so faces within 10° of vertical are walls.
    pub const WALL_NZ: f64 = 0.173_648_177_666_930_4;
}

/// A true plane `normal · x = offset`, with `normal` a unit vector pointing out of the model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plane {
    /// Outward unit normal.
    pub normal: Point3,
    /// Signed distance of the plane from the origin along `normal`.
    pub offset: f64,
    /// Total area of the model's faces on this plane.
    pub area: f64,
    /// Roof, wall or ground.
    pub semantic: Semantic,
    /// Largest distance of a model vertex of this plane's faces from it
    /// (zero to rounding for procedural buildings; the fitting residual for
    /// city models).
    pub max_deviation: f64,
}

impl Plane {
    /// Signed distance of `p` from the plane (positive outside).
    pub fn distance(&self, p: Point3) -> f64 {
        dot(self.normal, p) - self.offset
    }
}

/// One planar face: an outer ring and holes, counter-clockwise seen from
/// outside (holes clockwise).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelFace {
    /// The outer boundary.
    pub outer: Vec<VertexId>,
    /// Boundaries of the holes.
    pub holes: Vec<Vec<VertexId>>,
    /// The plane the face lies on.
    pub plane: PlaneId,
}

impl ModelFace {
    /// The outer ring followed by the holes.
    pub fn rings(&self) -> impl Iterator<Item = &[VertexId]> + '_ {
        std::iter::once(self.outer.as_slice()).chain(self.holes.iter().map(Vec::as_slice))
    }
}

/// A closed, outward-oriented polygonal model: the ground truth of a synthetic building.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PolygonalModel {
    /// Corner positions.
    pub vertices: Vec<Point3>,
    /// Faces; every edge is shared by exactly two of them, in opposite directions.
    pub faces: Vec<ModelFace>,
    /// Planes; faces on one plane share it.
    pub planes: Vec<Plane>,
}

/// A loose planar polygon given by positions, as procedural builders and
/// readers produce it. Orientation does not matter: the model orients it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Polygon3 {
    /// The outer ring.
    pub outer: Vec<Point3>,
    /// Holes.
    pub holes: Vec<Vec<Point3>>,
    /// The semantic class when known (otherwise decided by the normal).
    pub semantic: Option<Semantic>,
}

impl Polygon3 {
    /// A polygon without holes or semantics.
    pub fn new(outer: Vec<Point3>) -> Self {
        Self {
            outer,
            ..Self::default()
        }
    }
}

/// Twice the vector area of a closed ring (Newell's method), computed about
/// the ring's first point so that large coordinates keep their precision.
pub(crate) fn ring_area_vector(points: &[Point3]) -> Point3 {
    let o = points[0];
    let mut s = [0.0; 3];
    for i in 1..points.len().saturating_sub(1) {
        s = add(s, cross(sub(points[i], o), sub(points[i + 1], o)));
    }
    s
}

type Edge = (VertexId, VertexId);

/// Faces as rings of vertex ids (outer first).
type Rings = Vec<Vec<VertexId>>;

impl PolygonalModel {
    /// Builds a closed model from loose polygons.
    ///
    /// `planarity_tolerance` is the largest distance (model units) of a
    /// corner from its face's fitted plane. Faces whose planes agree within
    /// `1e-9` of the model size (and 1e-9 in the normal) share a [`PlaneId`].
    ///
    /// # Errors
    /// [`ModelError`] when a ring has fewer than three distinct corners, a
    /// face has no area, an edge is not shared by exactly two faces, the
    /// faces cannot be oriented consistently, or a face is not planar
    /// within the tolerance.
    pub fn from_polygons(
        polygons: &[Polygon3],
        planarity_tolerance: f64,
    ) -> Result<Self, ModelError> {
        let (vertices, mut faces) = index_polygons(polygons)?;
        check_edges(&faces)?;
        orient(&vertices, &mut faces)?;
        let semantics: Vec<Option<Semantic>> = polygons.iter().map(|p| p.semantic).collect();
        let mut model = PolygonalModel {
            vertices,
            faces: faces
                .into_iter()
                .map(|rings| {
                    let mut rings = rings.into_iter();
                    ModelFace {
                        outer: rings.next().unwrap_or_default(),
                        holes: rings.collect(),
                        plane: PlaneId(0),
                    }
                })
                .collect(),
            planes: Vec::new(),
        };
        model.fit_planes(&semantics, planarity_tolerance)?;
        Ok(model)
    }

    /// Smallest and largest coordinates of the vertices (infinite when there are none).
    pub fn bounds(&self) -> (Point3, Point3) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &self.vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    }

    /// Diagonal of the bounding box of the vertices.
    pub fn size(&self) -> f64 {
        let (lo, hi) = self.bounds();
        if self.vertices.is_empty() {
            0.0
        } else {
            norm(sub(hi, lo))
        }
    }

    /// Total surface area of the faces.
    pub fn area(&self) -> f64 {
        self.planes.iter().map(|p| p.area).sum()
    }

    /// Signed volume (positive for outward faces).
    pub fn volume(&self) -> f64 {
        let o = self.vertices.first().copied().unwrap_or_default();
        let mut v = 0.0;
        for face in &self.faces {
            for ring in face.rings() {
                let pts: Vec<Point3> = ring
                    .iter()
                    .map(|i| sub(self.vertices[i.index()], o))
                    .collect();
                v += dot(ring_area_vector(&pts), pts[0]);
            }
        }
        v / 6.0
    }

    /// Vector area of face `f` (twice the area, along the outward normal).
    fn face_area_vector(&self, f: usize) -> Point3 {
        self.faces[f].rings().fold([0.0; 3], |acc, ring| {
            let pts: Vec<Point3> = ring.iter().map(|i| self.vertices[i.index()]).collect();
            add(acc, ring_area_vector(&pts))
        })
    }

    /// Applies `map` to every vertex and fits the planes again (same
    /// semantics, same tolerance check skipped: a similarity keeps planarity).
    ///
    /// # Errors
    /// [`ModelError::Degenerate`] if the map collapses a face.
    pub fn transformed(&self, map: impl Fn(Point3) -> Point3) -> Result<Self, ModelError> {
        let mut out = self.clone();
        for p in &mut out.vertices {
            *p = map(*p);
        }
        let semantics: Vec<Option<Semantic>> = self
            .faces
            .iter()
            .map(|f| Some(self.planes[f.plane.index()].semantic))
            .collect();
        out.fit_planes(&semantics, f64::INFINITY)?;
        Ok(out)
    }

    /// Fits one plane per face (Newell normal; offset the mean of the
    /// corners' offsets) and merges planes that agree to `1e-9` relative.
    fn fit_planes(
        &mut self,
        semantics: &[Option<Semantic>],
        tolerance: f64,
    ) -> Result<(), ModelError> {
        let same = 1e-9 * self.size();
        self.planes.clear();
        for (f, &semantic) in semantics.iter().enumerate().take(self.faces.len()) {
            let plane = self.fit_face(f, semantic)?;
            if plane.max_deviation > tolerance {
                return Err(ModelError::NonPlanar {
                    face: f,
                    deviation: plane.max_deviation,
                    tolerance,
                });
            }
            let found = self.planes.iter().position(|q| {
                norm(sub(q.normal, plane.normal)) <= 1e-9
                    && (q.offset - plane.offset).abs() <= same
                    && q.semantic == plane.semantic
            });
            let id = match found {
                Some(i) => {
                    let q = &mut self.planes[i];
                    q.area += plane.area;
                    q.max_deviation = q.max_deviation.max(plane.max_deviation);
                    i
                }
                None => {
                    self.planes.push(plane);
                    self.planes.len() - 1
                }
            };
            self.faces[f].plane = PlaneId(id as u32);
        }
        Ok(())
    }

    fn fit_face(&self, f: usize, semantic: Option<Semantic>) -> Result<Plane, ModelError> {
        let s = self.face_area_vector(f);
        let twice_area = norm(s);
        let corners: Vec<Point3> = self.faces[f]
            .rings()
            .flatten()
            .map(|v| self.vertices[v.index()])
            .collect();
        let extent = corners
            .iter()
            .map(|p| norm(sub(*p, corners[0])))
            .fold(0.0, f64::max);
        // Also refuses a NaN area.
        if twice_area.is_nan() || twice_area <= 1e-12 * extent * extent {
            return Err(ModelError::Degenerate { face: f });
        }
        let normal = scale(s, 1.0 / twice_area);
        // Offsets are taken relative to the first corner to keep precision far from the origin.
        let base = dot(normal, corners[0]);
        let mean = corners
            .iter()
            .map(|p| dot(normal, sub(*p, corners[0])))
            .sum::<f64>()
            / corners.len() as f64;
        let offset = base + mean;
        let max_deviation = corners
            .iter()
            .map(|p| (dot(normal, sub(*p, corners[0])) - mean).abs())
            .fold(0.0, f64::max);
        Ok(Plane {
            normal,
            offset,
            area: twice_area / 2.0,
            semantic: semantic.unwrap_or_else(|| Semantic::from_normal(normal)),
            max_deviation,
        })
    }

    /// Checks the model's invariants: every edge shared by exactly two
    /// faces in opposite directions, positive volume, plane ids in range.
    ///
    /// # Errors
    /// The first [`ModelError`] found.
    pub fn validate(&self) -> Result<(), ModelError> {
        let faces: Vec<Vec<Vec<VertexId>>> = self
            .faces
            .iter()
            .map(|f| f.rings().map(<[VertexId]>::to_vec).collect())
            .collect();
        check_edges(&faces)?;
        let directed = directed_edges(&faces);
        if directed.values().any(|v| v.len() != 1) {
            return Err(ModelError::NotOrientable);
        }
        if self
            .faces
            .iter()
            .any(|f| f.plane.index() >= self.planes.len())
            || self.volume() <= 0.0
        {
            return Err(ModelError::NotOrientable);
        }
        Ok(())
    }
}

/// Merges bit-identical corners and drops repeated consecutive corners.
fn index_polygons(polygons: &[Polygon3]) -> Result<(Vec<Point3>, Vec<Rings>), ModelError> {
    let mut ids: HashMap<[u64; 3], VertexId> = HashMap::new();
    let mut vertices = Vec::new();
    let mut faces = Vec::with_capacity(polygons.len());
    for (f, polygon) in polygons.iter().enumerate() {
        let mut rings = Vec::new();
        for ring in std::iter::once(&polygon.outer).chain(&polygon.holes) {
            let mut out: Vec<VertexId> = Vec::with_capacity(ring.len());
            for p in ring {
                let key = p.map(f64::to_bits);
                let id = *ids.entry(key).or_insert_with(|| {
                    vertices.push(*p);
                    VertexId(vertices.len() as u32 - 1)
                });
                if out.last() != Some(&id) {
                    out.push(id);
                }
            }
            while out.len() > 1 && out.first() == out.last() {
                out.pop();
            }
            if out.len() < 3 {
                return Err(ModelError::TooFewCorners { face: f });
            }
            rings.push(out);
        }
        faces.push(rings);
    }
    Ok((vertices, faces))
}

fn ring_edges(ring: &[VertexId]) -> impl Iterator<Item = Edge> + '_ {
    (0..ring.len()).map(move |i| (ring[i], ring[(i + 1) % ring.len()]))
}

fn directed_edges(faces: &[Vec<Vec<VertexId>>]) -> HashMap<Edge, Vec<usize>> {
    let mut map: HashMap<Edge, Vec<usize>> = HashMap::new();
    for (f, rings) in faces.iter().enumerate() {
        for ring in rings {
            for e in ring_edges(ring) {
                map.entry(e).or_default().push(f);
            }
        }
    }
    map
}

/// Every undirected edge must be used by exactly two rings.
fn check_edges(faces: &[Vec<Vec<VertexId>>]) -> Result<(), ModelError> {
    let mut count: HashMap<Edge, usize> = HashMap::new();
    for rings in faces {
        for ring in rings {
            for (a, b) in ring_edges(ring) {
                *count.entry((a.min(b), a.max(b))).or_default() += 1;
            }
        }
    }
    let open = count.values().filter(|&&c| c == 1).count();
    let non_manifold = count.values().filter(|&&c| c > 2).count();
    if open > 0 || non_manifold > 0 {
        return Err(ModelError::NotClosed { open, non_manifold });
    }
    Ok(())
}

/// Orients holes against their outer ring, then all faces consistently
/// (breadth-first through shared edges), then outward (positive volume).
fn orient(vertices: &[Point3], faces: &mut [Vec<Vec<VertexId>>]) -> Result<(), ModelError> {
    let area = |ring: &[VertexId]| {
        ring_area_vector(&ring.iter().map(|v| vertices[v.index()]).collect::<Vec<_>>())
    };
    for rings in faces.iter_mut() {
        let n = area(&rings[0]);
        for hole in rings.iter_mut().skip(1) {
            if dot(area(hole), n) > 0.0 {
                hole.reverse();
            }
        }
    }
    let directed = directed_edges(faces);
    let mut flip: Vec<Option<bool>> = vec![None; faces.len()];
    let mut components: Vec<Vec<usize>> = Vec::new();
    for start in 0..faces.len() {
        if flip[start].is_some() {
            continue;
        }
        flip[start] = Some(false);
        let mut stack = vec![start];
        let mut component = Vec::new();
        while let Some(f) = stack.pop() {
            component.push(f);
            let flipped = flip[f] == Some(true);
            for ring in &faces[f] {
                for (a, b) in ring_edges(ring) {
                    // A neighbour traversing (a, b) the same way must be flipped relative to f.
                    for &g in directed
                        .get(&(a, b))
                        .into_iter()
                        .flatten()
                        .filter(|&&g| g != f)
                    {
                        set_flip(&mut flip, &mut stack, g, !flipped)?;
                    }
                    for &g in directed
                        .get(&(b, a))
                        .into_iter()
                        .flatten()
                        .filter(|&&g| g != f)
                    {
                        set_flip(&mut flip, &mut stack, g, flipped)?;
                    }
                }
            }
        }
        components.push(component);
    }
    for (rings, flip) in faces.iter_mut().zip(flip) {
        if flip == Some(true) {
            rings.iter_mut().for_each(|r| r.reverse());
        }
    }
    // Each connected shell is turned outward on its own.
    for component in components {
        let shell: Vec<Vec<Vec<VertexId>>> = component.iter().map(|&f| faces[f].clone()).collect();
        if signed_volume(vertices, &shell) < 0.0 {
            for f in component {
                faces[f].iter_mut().for_each(|r| r.reverse());
            }
        }
    }
    Ok(())
}

fn set_flip(
    flip: &mut [Option<bool>],
    stack: &mut Vec<usize>,
    g: usize,
    value: bool,
) -> Result<(), ModelError> {
    match flip[g] {
        None => {
            flip[g] = Some(value);
            stack.push(g);
            Ok(())
        }
        Some(v) if v == value => Ok(()),
        Some(_) => Err(ModelError::NotOrientable),
    }
}

fn signed_volume(vertices: &[Point3], faces: &[Vec<Vec<VertexId>>]) -> f64 {
    let o = vertices.first().copied().unwrap_or_default();
    faces
        .iter()
        .flatten()
        .map(|ring| {
            let pts: Vec<Point3> = ring.iter().map(|v| sub(vertices[v.index()], o)).collect();
            dot(ring_area_vector(&pts), pts[0])
        })
        .sum::<f64>()
        / 6.0
}

/// Why a set of polygons is not a usable closed model (for a city model's
/// building: why it cannot be converted).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A ring has fewer than three distinct corners: the face is degenerate in the source.
    #[error("face {face} has a ring with fewer than three distinct corners")]
    TooFewCorners {
        /// Index of the face among the input polygons.
        face: usize,
    },
    /// A face has (almost) no area: remove it from the source.
    #[error("face {face} has no area")]
    Degenerate {
        /// Index of the face.
        face: usize,
    },
    /// Some edges are not shared by exactly two faces: the surface has gaps,
    /// T-junctions (a corner of one face lying on an edge of another) or
    /// more than two faces at an edge. Close or repair the source surface.
    #[error(
        "not closed: {open} edges with one face (gaps or T-junctions), {non_manifold} with more than two"
    )]
    NotClosed {
        /// Edges used by one ring only.
        open: usize,
        /// Edges used by more than two rings.
        non_manifold: usize,
    },
    /// The faces cannot be oriented consistently (a Möbius-like surface, or
    /// two faces using an edge in the same direction after orientation).
    #[error("faces cannot be oriented consistently")]
    NotOrientable,
    /// A face's corners are farther from its fitted plane than the modelling
    /// tolerance: raise `planarity_tolerance` or split the face in the source.
    #[error(
        "face {face} is not planar: a corner lies {deviation:.3e} from its plane (tolerance {tolerance:.3e})"
    )]
    NonPlanar {
        /// Index of the face.
        face: usize,
        /// Largest corner distance from the fitted plane.
        deviation: f64,
        /// The tolerance in force.
        tolerance: f64,
    },
    /// A face's rings cross or touch each other (or two corners coincide)
    /// when seen in the face's plane: fix the face in the source.
    #[error("face {face} is not a simple polygon in its plane")]
    FaceNotSimple {
        /// Index of the face.
        face: usize,
    },
    /// The dense mesh failed its closedness check; for a valid model this is
    /// a bug (please report it with the input).
    #[error("the dense mesh is not a closed outward surface: {0}")]
    MeshCheck(String),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(flip_one: bool) -> Vec<Polygon3> {
        let p = |i: usize| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2 & 1) as f64];
        crate::mesh::CUBE_QUADS
            .iter()
            .enumerate()
            .map(|(k, q)| {
                let mut ring: Vec<Point3> = q.iter().map(|&i| p(i)).collect();
                if flip_one && k == 3 {
                    ring.reverse();
                }
                Polygon3::new(ring)
            })
            .collect()
    }

    #[test]
    fn a_cube_with_a_flipped_face_is_oriented_outward() {
        let m = PolygonalModel::from_polygons(&cube(true), 1e-12).unwrap();
        m.validate().unwrap();
        assert_eq!(m.planes.len(), 6);
        assert!((m.volume() - 1.0).abs() < 1e-15);
        assert!((m.area() - 6.0).abs() < 1e-15);
        let top = m
            .planes
            .iter()
            .find(|p| p.normal == [0.0, 0.0, 1.0])
            .unwrap();
        assert_eq!((top.offset, top.semantic), (1.0, Semantic::Roof));
    }

    #[test]
    fn a_missing_face_is_reported_as_open_edges() {
        let mut faces = cube(false);
        faces.pop();
        let err = PolygonalModel::from_polygons(&faces, 1e-12).unwrap_err();
        assert!(
            matches!(
                err,
                ModelError::NotClosed {
                    open: 4,
                    non_manifold: 0
                }
            ),
            "{err:?}"
        );
    }

    #[test]
    fn a_bent_face_is_not_planar() {
        let mut faces = cube(false);
        faces[1].outer[0][2] = 1.2; // lifts a corner: also opens edges, so test planarity alone
        let err = PolygonalModel::from_polygons(&faces[1..2], 0.01);
        assert!(matches!(err, Err(ModelError::NotClosed { .. })));
        let single = Polygon3::new(vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.3],
            [0.0, 1.0, 0.0],
        ]);
        let (vertices, rings) = index_polygons(&[single]).unwrap();
        let model = PolygonalModel {
            vertices,
            faces: vec![ModelFace {
                outer: rings[0][0].clone(),
                holes: vec![],
                plane: PlaneId(0),
            }],
            planes: vec![],
        };
        let plane = model.fit_face(0, None).unwrap();
        assert!(
            plane.max_deviation > 0.05 && plane.max_deviation < 0.1,
            "{plane:?}"
        );
    }
}
