//! Stage 4: important regions and the structure graph (thesis §3.2.3).
//!
//! A region is important when its area is at least [`Params::importance`](crate::pipeline::params::Params::importance)
//! times the surface area of its building: its mesh component (faces
//! joined through edges), so that each house of a district or a city tile
//! gets its own planes ([`importance_areas`]). A component under
//! `importance` of the largest component's area is clutter, not a
//! building, and is measured against the largest component instead (for a
//! single building with a few stray faces this is the thesis' rule). The structure graph has one node per
//! important region and per closing plane, in increasing [`RegionId`]
//! order (so node indices are deterministic), and an edge between two important regions that share at
//! least one mesh vertex, weighted by the length of their shared border
//! (the summed length of mesh edges with faces in both; 0 when they meet
//! only at vertices).
//!
//! **Closing planes** (not in the thesis; issue 19's decision 3): a clean
//! region under the threshold, at least a tenth of it (and of the default
//! importance's threshold, at finer importance; both shares in
//! [`Params::closing`](crate::pipeline::params::Params::closing)), that shares a mesh
//! edge with important regions and lies more than the merge angle off
//! each of them, is a node too ([`ImportantRegion::closing`]), so that
//! selection can close what an important plane starts: the walls of a
//! dormer whose top is important, a parapet's inner walls. So is a clean
//! region of at least a hundredth of the threshold whose every neighbour
//! is a clean node (a cap: a chimney's top among its closing walls). Only
//! clean meshes (CAD, noise-free) have them (see `closing_regions`).
//!
//! Coplanar important regions then share one supporting plane
//! ([`crate::analysis::supporting`]); most regions keep their own fitted plane.
//!
//! For adjacency only, the faces of unimportant regions count as part of
//! the nearest important region (breadth-first over edge-adjacent faces):
//! thin strips of small regions along an edge, which noisy meshes have,
//! would otherwise hide that two planes meet. A node's `faces` are still
//! only its region's own.
//!
//! ```
//! use structura::mesh::Topology;
//! use structura::analysis::AnalysisParams;
//! use structura::geometry::Distance;
//! use structura::synth::{generate, Dimensions, Kind, SynthParams};
//!
//! let cube = Dimensions { length: 4.0, width: 4.0, eave: 4.0, ridge: 4.0 };
//! let s = generate(&SynthParams { kind: Kind::Box, dimensions: Some(cube), ..SynthParams::default() }).unwrap();
//! // A threshold far below the mesh spacing, so sides take no faces of their neighbours.
//! let params = AnalysisParams { distance: Distance::Absolute(0.01), ..AnalysisParams::default() };
//! let stages = structura::analysis::structure::analyse(&s.mesh, &params).unwrap();
//! let graph = &stages.structure.graph;
//! assert_eq!((graph.node_count(), graph.edge_count()), (6, 12));
//! assert!(graph.edge_weights().all(|&length| (length - 4.0).abs() < 1e-9));
//! ```

use std::collections::BTreeMap;
use std::time::Duration;

use petgraph::graph::{NodeIndex, UnGraph};
use serde::Serialize;

pub use crate::analysis::importance::importance_areas;
use crate::analysis::params::AnalysisParams;
pub use crate::analysis::params::ClosingParams;
use crate::analysis::planarity::{self, Planarity};
use crate::analysis::segment::{self, FittedPlane, RegionId, Segmentation};
use crate::analysis::supporting::{Member, Tolerances, supporting_planes};
use crate::geometry::OutOfRange;
use crate::geometry::vector::{dot, norm, sub};
use crate::mesh::{EdgeId, FaceId, Topology, TriangleMesh};
use crate::timed;

/// An important region: a node of the structure graph.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ImportantRegion {
    /// The region of the [`Segmentation`] it is.
    pub region: RegionId,
    /// Its fitted plane (unit normal, outward on a closed outward mesh).
    pub plane: FittedPlane,
    /// Its area.
    pub area: f64,
    /// Its faces (of the input [`TriangleMesh`]), in increasing id order.
    pub faces: Vec<FaceId>,
    /// Index of its supporting plane in [`Structure::planes`] (shared by
    /// coplanar regions; see [`crate::analysis::supporting`]).
    pub support: usize,
    /// Whether it is a closing plane: a clean region under the importance
    /// threshold that borders important ones (see the module documentation).
    pub closing: bool,
}

/// The output of the first half of the pipeline: **what the exact scaffold reads.**
///
/// `graph` has one node per important region (weight [`ImportantRegion`]:
/// plane `normal · x + offset = 0`, area, faces), node indices in increasing
/// region id, and one edge per pair of important regions sharing a mesh
/// vertex, weighted by the shared border length (model units).
#[derive(Clone, Debug)]
pub struct Structure {
    /// The structure graph.
    pub graph: UnGraph<ImportantRegion, f64>,
    /// The supporting planes: one per class of coplanar important regions
    /// (most classes have one region and its fitted plane), in order of
    /// their first node. The scaffold is built on these.
    pub planes: Vec<FittedPlane>,
    /// How many supporting planes were snapped to exactly vertical or
    /// horizontal ([`Params::snap_angle_degrees`](crate::pipeline::params::Params::snap_angle_degrees)).
    pub snapped_planes: usize,
    /// How many pairs of supporting planes facing opposite ways share one
    /// exact plane ([`Params::opposite_coplanar`](crate::pipeline::params::Params::opposite_coplanar)).
    pub opposite_pairs: usize,
    /// The mesh's surface area.
    pub surface_area: f64,
    /// The least area of an important region in the smallest building
    /// (importance × that component's area; see [`importance_areas`]).
    pub min_area: f64,
    /// The least area a closing plane may have anywhere (see [`ClosingParams`]).
    pub min_closing_area: f64,
}

/// Why the structure could not be built.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StructureError {
    /// The parameters are out of range. Remedy: see [`Params`](crate::pipeline::params::Params).
    #[error(transparent)]
    Params(#[from] OutOfRange),
    /// No region reaches the importance threshold. Remedy: lower
    /// `importance`, or raise `distance` so that noisy planes form larger regions.
    #[error(
        "no important region: the largest of {regions} regions has {largest_share:.4} of the surface area, below the importance {importance}"
    )]
    NoImportantRegion {
        /// Number of regions.
        regions: usize,
        /// The largest region's share of the surface area.
        largest_share: f64,
        /// The importance threshold used.
        importance: f64,
    },
    /// The segmentation belongs to another mesh. Remedy: segment this mesh.
    #[error("the segmentation has {segmentation} faces but the mesh has {mesh}")]
    SegmentationMismatch {
        /// Faces in the segmentation.
        segmentation: usize,
        /// Faces in the mesh.
        mesh: usize,
    },
}

/// Selects the important regions of `segmentation` and builds their graph.
///
/// # Errors
/// [`StructureError::Params`], [`StructureError::SegmentationMismatch`],
/// and [`StructureError::NoImportantRegion`] when no region is large enough.
pub fn build(
    mesh: &TriangleMesh,
    topology: &Topology,
    segmentation: &Segmentation,
    params: &AnalysisParams,
) -> Result<Structure, StructureError> {
    params.validate()?;
    if segmentation.face_region.len() != mesh.face_count() {
        return Err(StructureError::SegmentationMismatch {
            segmentation: segmentation.face_region.len(),
            mesh: mesh.face_count(),
        });
    }
    let surface_area: f64 = segmentation.regions.iter().map(|r| r.area).sum();
    let threshold = importance_areas(mesh, topology, params.importance);
    let region_threshold = |r: &crate::analysis::segment::Region| threshold[r.faces[0].index()];
    let min_area = segmentation
        .regions
        .iter()
        .map(region_threshold)
        .fold(f64::INFINITY, f64::min);
    let mut graph = UnGraph::default();
    let mut node = vec![None; segmentation.regions.len()];
    let important: Vec<bool> = segmentation
        .regions
        .iter()
        .map(|region| region.area >= region_threshold(region))
        .collect();
    // Closing planes are at least a tenth of the default importance's
    // threshold, whatever `importance` asks: at 0.001 a tenth of its own
    // took 81 small planes of easy3d-house (CAD) besides its 71 important
    // ones, and CBC found no optimum in the 60 s budget (0.97 s without).
    let default_scale = (AnalysisParams::default().importance / params.importance).max(1.0);
    let closing_floor: Vec<f64> = threshold.iter().map(|t| t * default_scale).collect();
    let closing = closing_regions(
        mesh,
        topology,
        segmentation,
        &important,
        &closing_floor,
        params.merge_angle_degrees,
        &params.closing,
    );
    let min_closing_area =
        min_area * default_scale * params.closing.share.min(params.closing.cap_share);
    for (r, region) in segmentation.regions.iter().enumerate() {
        if important[r] || closing[r] {
            node[r] = Some(graph.add_node(ImportantRegion {
                region: RegionId(r as u32),
                plane: region.plane,
                area: region.area,
                faces: region.faces.clone(),
                support: 0,
                closing: closing[r],
            }));
        }
    }
    if graph.node_count() == 0 {
        let largest = segmentation
            .regions
            .iter()
            .map(|r| r.area)
            .fold(0.0, f64::max);
        return Err(StructureError::NoImportantRegion {
            regions: segmentation.regions.len(),
            largest_share: largest / surface_area,
            importance: params.importance,
        });
    }
    for ((a, b), length) in borders(mesh, topology, &segmentation.face_region, &node) {
        graph.add_edge(a, b, length);
    }
    let members: Vec<Member> = graph
        .node_weights()
        .map(|n| Member {
            plane: n.plane,
            area: n.area,
            faces: &n.faces,
        })
        .collect();
    let coplanar = params.coplanar.resolve(segmentation.mean_edge_length);
    let supporting = supporting_planes(
        mesh,
        &members,
        &Tolerances {
            coplanar,
            opposite: params
                .opposite_coplanar
                .resolve(segmentation.mean_edge_length),
            merge_angle_degrees: params.merge_angle_degrees,
            snap_degrees: params.snap_angle_degrees,
        },
    );
    for (n, &s) in graph.node_weights_mut().zip(&supporting.class_of) {
        n.support = s;
    }
    let structure = Structure {
        graph,
        planes: supporting.planes,
        snapped_planes: supporting.snapped,
        opposite_pairs: supporting.opposite_pairs,
        surface_area,
        min_area,
        min_closing_area,
    };
    debug_assert_eq!(structure.sanity_check(), Ok(()));
    Ok(structure)
}

/// The closing planes (issue 19's decision 3): regions under the
/// importance threshold (`important` false) but at least
/// [`ClosingParams::share`] (a tenth) of `floor` (per face: the threshold
/// at the default importance or above),
/// that share a mesh edge with an important region, lie more than the
/// merge angle off every important region they share an edge with, and
/// are clean, as those important regions are ([`segment::is_clean`]:
/// faces with an edge-neighbour whose normal is within 1° of their own
/// hold at least half the area). They let selection close what an
/// important plane starts, such as the walls of a dormer whose top is
/// important. Then caps, down to [`ClosingParams::cap_share`] (a
/// hundredth) of `floor`:
/// clean regions whose every neighbour is a clean node, added in rounds
/// until none is. Only clean regions qualify: at noise, fragments of the large
/// planes along their edges pass the other tests, and a prototype that
/// took them (docs/segmentation-notebook.md) selected planes of noise.
fn closing_regions(
    mesh: &TriangleMesh,
    topology: &Topology,
    segmentation: &Segmentation,
    important: &[bool],
    floor: &[f64],
    merge_angle_degrees: f64,
    shares: &ClosingParams,
) -> Vec<bool> {
    let min_alignment = merge_angle_degrees.to_radians().cos();
    let regions = &segmentation.regions;
    let mut neighbours = vec![Vec::new(); regions.len()];
    for e in 0..topology.edge_count() as u32 {
        let around = topology.edge_faces(EdgeId(e));
        for (i, a) in around.iter().enumerate() {
            for b in &around[i + 1..] {
                let (p, q) = (
                    segmentation.face_region[a.index()].index(),
                    segmentation.face_region[b.index()].index(),
                );
                if p != q {
                    neighbours[p].push(q);
                    neighbours[q].push(p);
                }
            }
        }
    }
    for n in &mut neighbours {
        n.sort_unstable();
        n.dedup();
    }
    let clean: Vec<bool> = regions
        .iter()
        .map(|region| segment::is_clean(mesh, topology, &region.faces))
        .collect();
    let clean_important: Vec<bool> = clean
        .iter()
        .zip(important)
        .map(|(&clean, &important)| important && clean)
        .collect();
    let off = |r: usize, q: usize| {
        dot(regions[q].plane.normal, regions[r].plane.normal).abs() < min_alignment
    };
    let mut closing: Vec<bool> = regions
        .iter()
        .enumerate()
        .map(|(r, region)| {
            if important[r] || region.area < shares.share * floor[region.faces[0].index()] {
                return false;
            }
            let mut beside = neighbours[r].iter().filter(|&&q| important[q]).peekable();
            beside.peek().is_some() && beside.all(|&q| clean_important[q] && off(r, q)) && clean[r]
        })
        .collect();
    // Caps: a clean region whose every neighbour is a clean node closes
    // what they start (a chimney's top among its walls, the side walls of
    // a dormer between its roof, top and front), however small, down to
    // a hundredth of the floor. Each round may add caps that the next
    // round's regions border, so repeat until none is added.
    let mut candidate: Vec<bool> = regions
        .iter()
        .enumerate()
        .map(|(r, region)| {
            !important[r]
                && !closing[r]
                && !neighbours[r].is_empty()
                && region.area >= shares.cap_share * floor[region.faces[0].index()]
                && clean[r]
        })
        .collect();
    loop {
        let caps: Vec<usize> = (0..regions.len())
            .filter(|&r| {
                candidate[r]
                    && neighbours[r]
                        .iter()
                        .all(|&q| (clean_important[q] || closing[q]) && off(r, q))
            })
            .collect();
        if caps.is_empty() {
            return closing;
        }
        for r in caps {
            closing[r] = true;
            candidate[r] = false;
        }
    }
}

/// The node of each face: its region's, or for a face of an unimportant
/// region the nearest node's (breadth-first over edge-adjacent faces from
/// all important faces at once, ties to the earlier face); `None` in
/// components without an important region.
fn owners(
    topology: &Topology,
    face_region: &[RegionId],
    node: &[Option<NodeIndex>],
) -> Vec<Option<NodeIndex>> {
    let mut owner: Vec<Option<NodeIndex>> = face_region.iter().map(|r| node[r.index()]).collect();
    let mut queue: std::collections::VecDeque<FaceId> = (0..owner.len() as u32)
        .map(FaceId)
        .filter(|f| owner[f.index()].is_some())
        .collect();
    while let Some(f) = queue.pop_front() {
        for g in topology.face_neighbours(f) {
            if owner[g.index()].is_none() {
                owner[g.index()] = owner[f.index()];
                queue.push_back(g);
            }
        }
    }
    owner
}

/// Node pairs sharing a vertex, with their shared border length, in sorted order.
fn borders(
    mesh: &TriangleMesh,
    topology: &Topology,
    face_region: &[RegionId],
    node: &[Option<NodeIndex>],
) -> BTreeMap<(NodeIndex, NodeIndex), f64> {
    let owner = owners(topology, face_region, node);
    let node_of = |f: &FaceId| owner[f.index()];
    let mut pairs = BTreeMap::new();
    let mut around = Vec::new();
    for v in 0..topology.vertex_count() {
        around.clear();
        around.extend(
            topology
                .vertex_faces(crate::mesh::VertexId(v as u32))
                .iter()
                .filter_map(node_of),
        );
        around.sort_unstable();
        around.dedup();
        for (i, &a) in around.iter().enumerate() {
            for &b in &around[i + 1..] {
                pairs.entry((a, b)).or_insert(0.0);
            }
        }
    }
    for e in 0..topology.edge_count() {
        let e = EdgeId(e as u32);
        let mut on: Vec<NodeIndex> = topology.edge_faces(e).iter().filter_map(node_of).collect();
        on.sort_unstable();
        on.dedup();
        let [p, q] = topology.edge(e).map(|v| mesh.positions[v.index()]);
        for (i, &a) in on.iter().enumerate() {
            for &b in &on[i + 1..] {
                *pairs.entry((a, b)).or_insert(0.0) += norm(sub(p, q));
            }
        }
    }
    pairs
}

impl Structure {
    /// The important regions, in node order.
    pub fn regions(&self) -> impl Iterator<Item = &ImportantRegion> + '_ {
        self.graph.node_weights()
    }

    /// Checks the invariants: at least one node; nodes in increasing region
    /// id, each at least `min_area`, with sorted faces, a unit normal and a
    /// supporting plane; every supporting plane used and of unit normal;
    /// edges between distinct nodes, no pair twice, finite non-negative lengths.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn sanity_check(&self) -> Result<(), String> {
        let nodes: Vec<&ImportantRegion> = self.regions().collect();
        if nodes.is_empty() {
            return Err("no node".into());
        }
        if nodes.windows(2).any(|w| w[0].region >= w[1].region) {
            return Err("nodes are not in increasing region order".into());
        }
        let mut supported = vec![false; self.planes.len()];
        for n in &nodes {
            let unit = (norm(n.plane.normal) - 1.0).abs() <= 1e-9;
            let sorted = n.faces.windows(2).all(|w| w[0] < w[1]) && !n.faces.is_empty();
            let least = if n.closing {
                self.min_closing_area
            } else {
                self.min_area
            };
            if n.area < least || !unit || !sorted || n.support >= self.planes.len() {
                return Err(format!("node of region {} is malformed", n.region.0));
            }
            supported[n.support] = true;
        }
        let unit = |p: &FittedPlane| (norm(p.normal) - 1.0).abs() <= 1e-9;
        if !supported.iter().all(|&s| s) || !self.planes.iter().all(unit) {
            return Err("a supporting plane is unused or malformed".into());
        }
        let mut seen = std::collections::BTreeSet::new();
        for e in self.graph.edge_indices() {
            let (a, b) = self.graph.edge_endpoints(e).expect("an edge");
            let length = self.graph[e];
            if a == b
                || !seen.insert((a.min(b), a.max(b)))
                || !(length.is_finite() && length >= 0.0)
            {
                return Err(format!("edge {a:?}–{b:?} is malformed"));
            }
        }
        Ok(())
    }
}

/// Wall-clock time of each stage of [`analyse`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// Adjacency of the mesh ([`Topology::new`]).
    pub topology: Duration,
    /// [`planarity::compute`].
    pub planarity: Duration,
    /// [`segment::segment`] (growing and refinement).
    pub segmentation: Duration,
    /// [`build`].
    pub structure: Duration,
}

/// Every output of the first half of the pipeline, for one mesh.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The mesh's adjacency.
    pub topology: Topology,
    /// Planarity of vertices and faces.
    pub planarity: Planarity,
    /// All regions.
    pub segmentation: Segmentation,
    /// Important regions and their graph.
    pub structure: Structure,
    /// Time per stage.
    pub times: StageTimes,
}

/// Runs planarity, segmentation and structure on `mesh`, timing each.
///
/// # Errors
/// [`crate::Error::Params`] for invalid parameters of the analysis, [`crate::Error::Segment`]
/// or [`crate::Error::Structure`] from the stages.
pub fn analyse(mesh: &TriangleMesh, params: &AnalysisParams) -> Result<Analysis, crate::Error> {
    params.validate()?;
    let mut times = StageTimes::default();
    let topology = timed(&mut times.topology, || Topology::new(mesh));
    let planarity = timed(&mut times.planarity, || {
        planarity::compute(mesh, &topology, params)
    });
    let segmentation = timed(&mut times.segmentation, || {
        segment::segment(mesh, &topology, &planarity, params)
    })?;
    let structure = timed(&mut times.structure, || {
        build(mesh, &topology, &segmentation, params)
    })?;
    Ok(Analysis {
        topology,
        planarity,
        segmentation,
        structure,
        times,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::{Dimensions, Kind, SynthParams, generate};

    fn cube(side: f64) -> TriangleMesh {
        let d = Dimensions {
            length: side,
            width: side,
            eave: side,
            ridge: side,
        };
        generate(&SynthParams {
            kind: Kind::Box,
            dimensions: Some(d),
            ..SynthParams::default()
        })
        .unwrap()
        .mesh
    }

    /// A threshold far below the mesh spacing (the cube has no noise),
    /// so that no face of a neighbouring side joins a region (with the
    /// default, a first row of the sides grown later joins the earlier ones).
    fn tight() -> AnalysisParams {
        AnalysisParams {
            distance: crate::geometry::Distance::Absolute(0.01),
            ..AnalysisParams::default()
        }
    }

    #[test]
    fn a_cube_has_six_nodes_twelve_edges_and_borders_of_its_edge_length() {
        let a = analyse(&cube(4.0), &tight()).unwrap();
        a.structure.sanity_check().unwrap();
        let g = &a.structure.graph;
        assert_eq!((g.node_count(), g.edge_count()), (6, 12));
        for e in g.edge_references() {
            use petgraph::visit::EdgeRef;
            assert!((e.weight() - 4.0).abs() < 1e-9, "border {}", e.weight());
            let (p, q) = (g[e.source()].plane.normal, g[e.target()].plane.normal);
            assert!(
                crate::geometry::vector::dot(p, q).abs() < 1e-9,
                "an edge joins opposite sides"
            );
        }
        assert!(g.node_weights().all(|n| (n.area - 16.0).abs() < 1e-9));
    }

    #[test]
    fn importance_keeps_exactly_the_regions_above_the_threshold() {
        let mesh = cube(4.0);
        // Each side is 1/6 ≈ 0.167 of the area.
        let keep = AnalysisParams {
            importance: 0.16,
            ..tight()
        };
        assert_eq!(
            analyse(&mesh, &keep).unwrap().structure.graph.node_count(),
            6
        );
        let drop = AnalysisParams {
            importance: 0.17,
            ..tight()
        };
        assert!(matches!(
            analyse(&mesh, &drop),
            Err(crate::Error::Structure(StructureError::NoImportantRegion {
                regions: 6,
                ..
            }))
        ));
        let s = generate(&SynthParams {
            kind: Kind::ChimneyDormer,
            ..SynthParams::default()
        })
        .unwrap();
        let a = analyse(&s.mesh, &AnalysisParams::default()).unwrap();
        let min = a.structure.min_area;
        let expected = a
            .segmentation
            .regions
            .iter()
            .filter(|r| r.area >= min)
            .count();
        let nodes = || a.structure.graph.node_weights();
        assert_eq!(nodes().filter(|n| !n.closing).count(), expected);
        assert!(
            expected < a.segmentation.regions.len(),
            "nothing was unimportant"
        );
        // The dormer's walls, under the threshold, close its important top;
        // the chimney's top, a cap that borders only the chimney's closing
        // walls, closes them.
        let closing: Vec<_> = nodes().filter(|n| n.closing).collect();
        assert!(closing.iter().any(|n| n.area >= 0.1 * min));
        assert!(closing.iter().any(|n| n.plane.normal[2] > 0.99));
        assert!(closing.iter().all(|n| n.area < min && n.area >= 0.01 * min));
        // With caps off the chimney's top is no node; with both off, none closes.
        let tops = |closing: ClosingParams| {
            let params = AnalysisParams {
                closing,
                ..AnalysisParams::default()
            };
            let a = analyse(&s.mesh, &params).unwrap();
            let nodes: Vec<_> = a
                .structure
                .graph
                .node_weights()
                .filter(|n| n.closing)
                .cloned()
                .collect();
            (
                nodes.len(),
                nodes.iter().filter(|n| n.plane.normal[2] > 0.99).count(),
            )
        };
        let (all, all_tops) = tops(ClosingParams::default());
        let (without_caps, without_caps_tops) = tops(ClosingParams {
            cap_share: 1.0,
            ..ClosingParams::default()
        });
        assert_eq!(all, closing.len());
        assert!(
            without_caps < all && without_caps_tops < all_tops,
            "{all} {without_caps}"
        );
        assert_eq!(
            tops(ClosingParams {
                share: 1.0,
                cap_share: 1.0
            }),
            (0, 0)
        );
        // At noise no region is clean, so nothing closes.
        let noisy = generate(&SynthParams {
            kind: Kind::ChimneyDormer,
            noise: 0.05,
            ..SynthParams::default()
        })
        .unwrap();
        let a = analyse(&noisy.mesh, &AnalysisParams::default()).unwrap();
        assert!(a.structure.graph.node_weights().all(|n| !n.closing));
    }
}
