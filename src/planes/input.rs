//! The exact input of the candidates: the supporting planes made exact,
//! the ground plane added to open meshes (at the terrain's height when the
//! mesh includes terrain, which is then left out), each plane's zone, the
//! graph's edges between planes, and where each plane's triangles come
//! from; then, as [`concurrent_input`], normals made regular and
//! near-concurrent corners exactly concurrent.

use serde::{Deserialize, Serialize};

use crate::analysis::structure::Analysis;
use crate::exact::{ExactPlane, Rational};
use crate::geometry::vector::{cross, norm, sub};
use crate::mesh::{FaceId, Point3, TriangleMesh};
use crate::planes::PlaneId;
use crate::planes::corners::{CornerFigures, CornerParams, make_concurrent};
use crate::planes::regularity::{RegularityFigures, RegularityParams};
use crate::planes::zone::{Basis, Zone, ZonePolygon};

/// A supporting plane (or the ground plane) that cannot be made exact: its
/// fitted coefficients or the ground's height are not finite, or its normal
/// is zero. Reported as [`ScaffoldError::BadPlane`](crate::candidates::scaffold::ScaffoldError::BadPlane).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("plane {0} is not finite or has a zero normal")]
pub struct BadPlane(pub u32);

/// What the candidates' input is made with: each field is the field of
/// [`Params`](crate::pipeline::params::Params) of the same name
/// ([`Params::input`](crate::pipeline::params::Params::input) makes it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputParams {
    /// Whether and where the ground plane goes (`ground`).
    pub ground: Ground,
    /// A region within this angle of horizontal is a floor or terrain, in
    /// degrees (`merge_angle_degrees`).
    pub merge_angle_degrees: f64,
    /// Faces below the ground plane adding up to this share of the surface
    /// area keep the cells below it open (`importance`).
    pub importance: f64,
    /// Each zone's dilation, a multiple of the distance threshold
    /// (`scaffold.zone_margin`).
    pub zone_margin: f64,
}

/// Whether a horizontal ground plane is added below the mesh (MVS meshes
/// usually have no floor; without one they cannot be closed), and where.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ground {
    /// The default: when the mesh has boundary edges, at the terrain's
    /// height if the mesh includes terrain, else at the lowest z (as
    /// [`Ground::Lowest`]). MVS meshes of a city usually include the
    /// terrain around a building: the lowest supporting plane within
    /// `merge_angle_degrees` of horizontal, facing up, that reaches the
    /// mesh's open boundary is taken as the terrain. It is left out of the
    /// scaffold and the ground plane is put at its height (at its faces'
    /// centroid), covered by the vertical projection of every face but the
    /// terrain's, so the model stands on the terrain instead of enclosing
    /// a slab of it down to the lowest vertex. A building's own roofs and
    /// floors do not reach the open boundary of a mesh open at the bottom,
    /// so they are not taken for terrain. (`terrain`, the name of this
    /// behaviour when it was not the default, is accepted too.)
    #[default]
    #[serde(alias = "terrain")]
    Auto,
    /// At the lowest z, when the mesh has boundary edges: issue 7's rule,
    /// without terrain detection.
    Lowest,
    /// Never.
    None,
    /// Always, at this height.
    At(f64),
}

/// What the scaffold is built from: exact supporting planes, their
/// adjacency (the structure graph's edges) and the mesh's bounding box.
#[derive(Clone, Debug)]
pub struct ScaffoldInput<N> {
    /// The region planes; `PlaneId(i)` is `planes[i]`.
    pub planes: Vec<ExactPlane<N>>,
    /// Pairs of adjacent region planes.
    pub adjacency: Vec<[PlaneId; 2]>,
    /// The mesh's bounding box, `[min, max]`.
    pub bounding_box: [[f64; 3]; 2],
    /// Where each region plane cuts the partition of the local extent
    /// ([`Extent::Local`](crate::candidates::scaffold::Extent::Local)): one zone per region plane, or none at all (then
    /// every plane cuts every cell it crosses). The other extents ignore it.
    pub zones: Vec<Zone>,
}

/// The input triangles behind each region plane's coverage, kept as face
/// ids (not copies of the triangles) until coverage reads them one plane at
/// a time.
#[derive(Clone, Debug, PartialEq)]
pub struct CoverageSource {
    /// The faces of each supporting plane (those of its regions), in the
    /// order of [`crate::analysis::structure::Structure::planes`].
    pub faces: Vec<Vec<FaceId>>,
    /// The height of the added ground plane (the last region plane), which
    /// is covered by every face of the mesh (but the terrain's) projected
    /// vertically onto it.
    pub ground: Option<f64>,
    /// The supporting plane taken as terrain ([`Ground::Auto`]), left out
    /// of the scaffold.
    pub terrain: Option<Terrain>,
}

/// The terrain a mesh includes, as [`Ground::Auto`] found it.
#[derive(Clone, Debug, PartialEq)]
pub struct Terrain {
    /// Its index in [`crate::analysis::structure::Structure::planes`].
    pub plane: usize,
    /// Its height at its faces' centroid: where the ground plane goes.
    pub height: f64,
    /// Its faces, in increasing id order: not in the ground's coverage.
    pub faces: Vec<FaceId>,
}

impl CoverageSource {
    /// Hands region plane `plane`'s triangles to `visit`, one by one.
    pub fn triangles(&self, mesh: &TriangleMesh, plane: usize, visit: &mut dyn FnMut([Point3; 3])) {
        match self.faces.get(plane) {
            Some(faces) => faces.iter().for_each(|&f| visit(mesh.corners(f))),
            None => {
                let z = self.ground.expect("the ground plane follows the regions");
                let terrain: &[FaceId] = self.terrain.as_ref().map_or(&[], |t| &t.faces);
                for (i, t) in mesh.triangles.iter().enumerate() {
                    if terrain.binary_search(&FaceId(i as u32)).is_ok() {
                        continue;
                    }
                    visit(t.map(|v| {
                        let [x, y, _] = mesh.positions[v.index()];
                        [x, y, z]
                    }));
                }
            }
        }
    }
}

/// The supporting planes made exact (one per class of coplanar important
/// regions), the graph's edges between them, where each plane's triangles
/// come from (its regions'), and the ground plane when asked for (or, in
/// `auto` and `lowest`, when the mesh is open): `z = lowest`, adjacent to
/// the regions that come within the distance threshold of it, covered by
/// the mesh's vertical projection. In `auto` and `lowest`, no ground plane
/// is added when a region already lies there (within `merge_angle_degrees`
/// of horizontal and the distance threshold). In `auto`, when the mesh
/// includes terrain (see [`Ground::Auto`]), the terrain plane is left out
/// and the ground plane goes to its height instead; the terrain's faces stay
/// out of the ground's coverage.
/// Returns the scaffold's input and where each of its region planes'
/// triangles come from.
///
/// # Errors
/// [`BadPlane`] when a fitted plane or the ground height is not finite.
pub fn scaffold_input(
    mesh: &TriangleMesh,
    analysis: &Analysis,
    params: &InputParams,
) -> Result<(ScaffoldInput<Rational>, CoverageSource), BadPlane> {
    let (ground, merge_angle_degrees) = (params.ground, params.merge_angle_degrees);
    let structure = &analysis.structure;
    let graph = &structure.graph;
    let mut planes: Vec<ExactPlane<Rational>> = Vec::new();
    for (i, plane) in structure.planes.iter().enumerate() {
        planes.push(ExactPlane::from_f64(plane.normal, plane.offset).ok_or(BadPlane(i as u32))?);
    }
    // Each supporting plane's triangles: those of its regions.
    let mut faces: Vec<Vec<FaceId>> = vec![Vec::new(); planes.len()];
    for region in graph.node_weights() {
        faces[region.support].extend_from_slice(&region.faces);
    }
    faces.iter_mut().for_each(|f| f.sort_unstable());
    let margin = params.zone_margin * analysis.segmentation.distance;
    let mut zones = zones(mesh, structure, margin);
    let support = |n: petgraph::graph::NodeIndex| PlaneId(graph[n].support as u32);
    let mut adjacency: Vec<[PlaneId; 2]> = graph
        .edge_indices()
        .filter_map(|e| graph.edge_endpoints(e))
        .map(|(a, b)| {
            let (a, b) = (support(a), support(b));
            [a.min(b), a.max(b)]
        })
        .filter(|[a, b]| a != b)
        .collect();
    adjacency.sort_unstable();
    adjacency.dedup();
    let b = crate::mesh::bounding_box(&mesh.positions);
    let bounding_box = [b.min, b.max];
    let topology = &analysis.topology;
    let open = (0..topology.edge_count() as u32)
        .any(|e| topology.edge_faces(crate::mesh::EdgeId(e)).len() == 1);
    let terrain = match ground {
        Ground::Auto if open => find_terrain(mesh, analysis, &faces, merge_angle_degrees),
        _ => None,
    };
    if let Some(t) = &terrain {
        planes.remove(t.plane);
        faces.remove(t.plane);
        zones.remove(t.plane);
        let gone = t.plane as u32;
        let shift = |p: PlaneId| if p.0 > gone { PlaneId(p.0 - 1) } else { p };
        adjacency.retain(|pair| !pair.contains(&PlaneId(gone)));
        adjacency
            .iter_mut()
            .for_each(|pair| *pair = pair.map(shift));
    }
    let lowest = bounding_box[0][2];
    let height = match (ground, &terrain) {
        (_, Some(t)) => Some(t.height),
        (Ground::Auto | Ground::Lowest, None)
            if open && !has_floor(mesh, analysis, merge_angle_degrees, lowest) =>
        {
            Some(lowest)
        }
        (Ground::At(z), _) => Some(z),
        _ => None,
    };
    if let Some(z) = height {
        let id = PlaneId(planes.len() as u32);
        planes.push(ExactPlane::from_f64([0.0, 0.0, -1.0], z).ok_or(BadPlane(id.0))?);
        let reach = analysis.segmentation.distance;
        zones.push(ground_zone(
            mesh,
            analysis,
            terrain.as_ref(),
            z,
            params.importance,
        ));
        for (i, plane_faces) in faces.iter().enumerate() {
            let touches = plane_faces
                .iter()
                .any(|f| mesh.corners(*f).iter().any(|p| p[2] - z <= reach));
            if touches {
                adjacency.push([PlaneId(i as u32), id]);
            }
        }
    }
    Ok((
        ScaffoldInput {
            planes,
            adjacency,
            bounding_box,
            zones,
        },
        CoverageSource {
            faces,
            ground: height,
            terrain,
        },
    ))
}

/// The area-weighted centroid of triangles `faces` and their area (None for none).
fn centroid(mesh: &TriangleMesh, faces: &[FaceId]) -> Option<([f64; 3], f64)> {
    let (mut sum, mut area) = ([0.0; 3], 0.0);
    for &f in faces {
        let [p, q, r] = mesh.corners(f);
        let a = norm(cross(sub(q, p), sub(r, p)));
        (0..3).for_each(|k| sum[k] += a * (p[k] + q[k] + r[k]) / 3.0);
        area += a;
    }
    (area > 0.0).then(|| (sum.map(|c| c / area), area / 2.0))
}

/// Each supporting plane's zone: for each of its regions, the convex hull
/// of the region's vertices on the plane, dilated by `margin`.
fn zones(
    mesh: &TriangleMesh,
    structure: &crate::analysis::structure::Structure,
    margin: f64,
) -> Vec<Zone> {
    let mut polygons: Vec<Vec<ZonePolygon>> = vec![Vec::new(); structure.planes.len()];
    for region in structure.graph.node_weights() {
        let plane = &structure.planes[region.support];
        let corners: Vec<Point3> = region.faces.iter().flat_map(|f| mesh.corners(*f)).collect();
        let Some(&near) = corners.first() else {
            continue;
        };
        let basis = Basis::of(plane.normal, plane.offset, near);
        polygons[region.support].extend(ZonePolygon::dilated_hull(basis, &corners, margin));
    }
    polygons.into_iter().map(Zone::Polygons).collect()
}

/// The ground plane's zone at height `z`: a bound (nothing of the model
/// below it) unless the faces lying wholly below it, the terrain's aside,
/// add up to as much as an important region (`importance` of the surface
/// area): a ground at the terrain's height may have data below it (a
/// slope, a basement, or a roof taken for terrain), and then cells below it
/// stay open to the other planes.
fn ground_zone(
    mesh: &TriangleMesh,
    analysis: &Analysis,
    terrain: Option<&Terrain>,
    z: f64,
    importance: f64,
) -> Zone {
    let reach = analysis.segmentation.distance;
    let terrain: &[FaceId] = terrain.map_or(&[], |t| &t.faces);
    let below: f64 = (0..mesh.triangles.len() as u32)
        .map(FaceId)
        .filter(|f| terrain.binary_search(f).is_err())
        .filter(|&f| mesh.corners(f).iter().all(|p| p[2] < z - reach))
        .map(|f| mesh.face_area(f))
        .sum();
    if below < importance * analysis.structure.surface_area {
        Zone::Bound
    } else {
        Zone::Everywhere
    }
}

/// The terrain of [`Ground::Auto`]: the lowest supporting plane (height
/// at its faces' centroid) within `merge_angle_degrees` of horizontal,
/// facing up, with a face on the mesh's open boundary.
fn find_terrain(
    mesh: &TriangleMesh,
    analysis: &Analysis,
    faces: &[Vec<FaceId>],
    merge_angle_degrees: f64,
) -> Option<Terrain> {
    let vertical = merge_angle_degrees.to_radians().cos();
    let topology = &analysis.topology;
    let on_boundary = |f: &FaceId| {
        topology
            .face_edges(*f)
            .iter()
            .any(|&e| topology.edge_faces(e).len() == 1)
    };
    let mut best: Option<Terrain> = None;
    for (i, plane) in analysis.structure.planes.iter().enumerate() {
        let n = plane.normal;
        if n[2] < vertical || !faces[i].iter().any(on_boundary) {
            continue;
        }
        let corners = 3.0 * faces[i].len() as f64;
        let [x, y] = faces[i]
            .iter()
            .flat_map(|f| mesh.corners(*f))
            .fold([0.0; 2], |s, p| {
                [s[0] + p[0] / corners, s[1] + p[1] / corners]
            });
        let height = -(n[0] * x + n[1] * y + plane.offset) / n[2];
        if best.as_ref().is_none_or(|b| height < b.height) {
            best = Some(Terrain {
                plane: i,
                height,
                faces: faces[i].clone(),
            });
        }
    }
    best
}

/// Whether an important region already lies on the horizontal plane at
/// `z`: its normal within the merge angle of vertical and its plane within
/// the distance threshold of `z` at the region's centroid. A ground plane
/// there would duplicate it.
fn has_floor(mesh: &TriangleMesh, analysis: &Analysis, merge_angle_degrees: f64, z: f64) -> bool {
    let vertical = merge_angle_degrees.to_radians().cos();
    let reach = analysis.segmentation.distance;
    analysis.structure.graph.node_weights().any(|r| {
        let n = r.plane.normal;
        if n[2].abs() < vertical || r.faces.is_empty() {
            return false;
        }
        let corners = r.faces.iter().flat_map(|f| mesh.corners(*f));
        let (count, sum) = corners.fold((0.0, [0.0; 2]), |(k, s), p| {
            (k + 1.0, [s[0] + p[0], s[1] + p[1]])
        });
        let centre = sum.map(|c| c / count);
        let height = -(n[0] * centre[0] + n[1] * centre[1] + r.plane.offset) / n[2];
        (height - z).abs() <= reach
    })
}

/// What [`concurrent_input`] gives: the scaffold's input, where its
/// planes' triangles come from, and what corner merging and regularity did.
pub type ConcurrentInput = (
    ScaffoldInput<Rational>,
    CoverageSource,
    (CornerFigures, RegularityFigures),
);

/// [`scaffold_input`] with normals made regular and near-concurrent
/// corners exactly concurrent ([`make_concurrent`], as `regularity` and
/// `corners` ask): the exact planes the scaffold or the partition of
/// [`simplify`](crate::pipeline::simplify::simplify) receives.
///
/// # Errors
/// As [`scaffold_input`].
pub fn concurrent_input(
    mesh: &TriangleMesh,
    analysis: &Analysis,
    params: &InputParams,
    corners: &CornerParams,
    regularity: &RegularityParams,
) -> Result<ConcurrentInput, BadPlane> {
    let (mut input, source) = scaffold_input(mesh, analysis, params)?;
    let tolerance = corners
        .tolerance
        .resolve(analysis.segmentation.mean_edge_length);
    let regions: Vec<Option<([f64; 3], f64)>> =
        source.faces.iter().map(|f| centroid(mesh, f)).collect();
    let corners = make_concurrent(
        &mut input.planes,
        &input.adjacency,
        &regions,
        tolerance,
        corners.angle_degrees,
        regularity,
    );
    Ok((input, source, corners))
}
