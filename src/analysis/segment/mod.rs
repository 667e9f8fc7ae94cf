//! Stage 3: planar segmentation — region growing and refinement (thesis
//! §3.2.2), settling, splitting and a robust refit.
//!
//! 1. **Region growing** (thesis Algorithm 1, `grow.rs`): the unassigned face
//!    of highest planarity seeds a region whose plane is fitted to the seed's
//!    vertex k-ring; the region grows ring by ring over edge-adjacent
//!    unassigned faces, a face joining when all three of its vertices lie
//!    within the distance threshold of the plane, and the plane is refitted
//!    (PCA of the region's distinct vertices) after each ring.
//! 2. **Refinement** (`refine.rs`): two regions are merged when their normals
//!    differ by less than [`Params::merge_angle_degrees`](crate::pipeline::params::Params::merge_angle_degrees) and at least
//!    [`Params::merge_fraction`](crate::pipeline::params::Params::merge_fraction) of one region's faces lie within the
//!    distance threshold of the other's plane; smallest regions first, the
//!    plane refitted after each merge.
//! 3. **Settling** (`settle.rs`, not in the thesis): faces along region
//!    borders move to the neighbouring region whose plane fits them best,
//!    undoing the bands of a neighbour's faces that the distance threshold
//!    lets a region take near an edge; regions are kept edge-connected and
//!    refitted. After splitting and the first robust refit (below),
//!    refinement runs once more, as settling can make two parts of one
//!    plane touch. Measured on the acceptance test of
//!    `tests/segment.rs` (8 kinds × 4 seeds × 3 noise levels): 34 of 96
//!    cases fail instead of 54 without it.
//!    **Splitting** (`split.rs`, not in the thesis) follows: a plane a
//!    region took whole (on a clean mesh, a dormer's top within the
//!    threshold of its roof) becomes a region of its own when it is at
//!    least half as large as an important region (a tenth on a clean
//!    mesh), and settling runs again.
//!    With it and settling's trust in faces lying on a plane: 29 → 26 of
//!    the 96 (no noise-free case fails any more), and a coarse CAD-like
//!    gable house of 16 triangles, one grown region, gives its seven planes.
//! 4. **Robust refit** (`refit.rs`, not in the thesis): each region's plane
//!    is fitted once more to all its vertices by iteratively reweighted
//!    least squares (Tukey's biweight), starting from its core faces'
//!    plane, after settling (so the last refinement compares settled
//!    planes) and after the last refinement: 33 → 29 of the 96 (with
//!    coplanar regularisation).
//!
//! **Which faces a plane is fitted to (not in the thesis).** The distance
//! threshold (the mean edge length by default) admits faces of a
//! neighbouring plane near an edge. Fitted to them, the plane tilts, and on
//! noisy meshes the next ring admits more: measured on generated gable
//! roofs with noise σ = half the edge length, a region took 220 faces of the
//! opposite slope and its normal was 12° off. So a face joins by the
//! thesis' distance test alone, but counts in the fit only when its normal
//! (the mean of its vertices' k-ring normals from planarity) is within
//! [`Params::fit_angle_degrees`](crate::pipeline::params::Params::fit_angle_degrees) of the region's (20° by default; 90°
//! restores the thesis' fit). An angle test on joining instead leaves
//! strips of unassigned faces along every edge, hiding adjacency.
//!
//! **Merging requires touching.** Refinement only merges regions that share
//! a mesh edge, so every region is an edge-connected patch. The thesis'
//! purpose for refinement is to rejoin a plane split by noise, and such
//! pieces touch. Merging distant regions would fuse different surfaces the
//! distance threshold cannot tell apart: the two roofs of a `twin` building
//! are parallel and, for low eaves, less than the mean edge length apart,
//! and would become one plane; a structure-graph node would also stand for
//! several separate patches. Truly coplanar but separate patches (the aligned
//! facades and roofs of a `pair`, a row of houses) thus stay separate
//! regions with nearly equal planes; making such planes exactly equal is
//! plane regularisation's job, which sees all planes at once.
//!
//! **Normal orientation.** Each region's normal has the sign that agrees
//! with the sum of its faces' area-weighted normals, so for a closed,
//! outward-oriented mesh normals point outwards.
//!
//! The input mesh is never modified (the original implementation projected
//! vertices onto region planes).

mod grow;
mod refine;
mod refit;
mod settle;
mod split;
mod state;

use serde::Serialize;

use crate::analysis::params::AnalysisParams;
use crate::analysis::planarity::Planarity;
use crate::geometry::OutOfRange;
use crate::mesh::{FaceId, Point3, Topology, TriangleMesh};

pub(crate) use split::is_clean;
pub use state::mean_edge_length;

/// Index of a region of a [`Segmentation`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[repr(transparent)]
pub struct RegionId(pub u32);

impl RegionId {
    /// The id as an index into [`Segmentation::regions`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A fitted plane `normal · x + offset = 0`, `normal` of unit length (the
/// convention of [`crate::exact::ExactPlane::from_f64`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FittedPlane {
    /// Unit normal, oriented like the region's faces (outward on a closed outward mesh).
    pub normal: Point3,
    /// Offset: `normal · x + offset = 0` on the plane.
    pub offset: f64,
}

impl FittedPlane {
    /// Signed distance of `p` from the plane (positive on the normal's side).
    pub fn distance(&self, p: Point3) -> f64 {
        self.normal[0] * p[0] + self.normal[1] * p[1] + self.normal[2] * p[2] + self.offset
    }
}

/// One planar region: an edge-connected set of faces and its fitted plane.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Region {
    /// The plane fitted robustly (Tukey's biweight) to the region's distinct
    /// vertices, starting from the fit to its core faces.
    pub plane: FittedPlane,
    /// Its faces, in increasing id order.
    pub faces: Vec<FaceId>,
    /// Total area of its faces.
    pub area: f64,
}

/// The result of segmentation: every face in exactly one region.
#[derive(Clone, Debug, PartialEq)]
pub struct Segmentation {
    /// The refined regions, in order of their smallest face id.
    pub regions: Vec<Region>,
    /// The region of each face.
    pub face_region: Vec<RegionId>,
    /// The region of each face after growing, before refinement (for inspection).
    pub grown_face_region: Vec<RegionId>,
    /// Number of regions after growing.
    pub grown_count: usize,
    /// The distance threshold used, in model units.
    pub distance: f64,
    /// The mesh's mean edge length.
    pub mean_edge_length: f64,
}

/// Why segmentation failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SegmentError {
    /// The parameters are out of range. Remedy: see [`Params`](crate::pipeline::params::Params).
    #[error(transparent)]
    Params(#[from] OutOfRange),
    /// The mesh has no triangle. Remedy: check the input file (and what
    /// input hygiene removed).
    #[error("the mesh has no triangles")]
    EmptyMesh,
    /// The planarity was computed for another mesh. Remedy: compute it for this one.
    #[error("planarity has {planarity} faces but the mesh has {mesh}")]
    PlanarityMismatch {
        /// Faces in the planarity.
        planarity: usize,
        /// Faces in the mesh.
        mesh: usize,
    },
}

/// Segments `mesh` into planar regions: region growing, then refinement.
///
/// # Errors
/// [`SegmentError::Params`] for invalid parameters (the analysis' own,
/// [`Params::validate_analysis`](crate::pipeline::params::Params::validate_analysis)), [`SegmentError::EmptyMesh`],
/// and [`SegmentError::PlanarityMismatch`] when `planarity` belongs to another mesh.
pub fn segment(
    mesh: &TriangleMesh,
    topology: &Topology,
    planarity: &Planarity,
    params: &AnalysisParams,
) -> Result<Segmentation, SegmentError> {
    params.validate()?;
    if mesh.face_count() == 0 {
        return Err(SegmentError::EmptyMesh);
    }
    if planarity.face.len() != mesh.face_count() {
        return Err(SegmentError::PlanarityMismatch {
            planarity: planarity.face.len(),
            mesh: mesh.face_count(),
        });
    }
    let mean = mean_edge_length(mesh, topology);
    let frame = state::Frame::new(mesh, topology, params.distance.resolve(mean));
    let face_normal = grow::face_normals(&frame, planarity);
    let grown = grow::grow(&frame, planarity, &face_normal, params);
    let grown_face_region = grown.labels();
    let grown_count = grown.len();
    let mut refined = refine::refine(&frame, grown, params);
    let min_alignment = params.fit_angle_degrees.to_radians().cos();
    settle::settle(&frame, &mut refined, min_alignment);
    let important_area =
        crate::analysis::importance::importance_areas(mesh, topology, params.importance);
    if split::split(
        &frame,
        &mut refined,
        &important_area,
        params.merge_angle_degrees,
    ) {
        settle::settle(&frame, &mut refined, min_alignment);
    }
    refit::refit(&frame, &mut refined);
    let mut refined = refine::refine(&frame, refined, params);
    refit::refit(&frame, &mut refined);
    let (regions, face_region) = refined.into_regions(&frame);
    let segmentation = Segmentation {
        regions,
        face_region,
        grown_face_region,
        grown_count,
        distance: frame.threshold,
        mean_edge_length: mean,
    };
    debug_assert_eq!(segmentation.sanity_check(mesh), Ok(()));
    Ok(segmentation)
}

impl Segmentation {
    /// Checks the invariants: every face in exactly one region (and in its
    /// region's list), regions non-empty with sorted faces, unit normals,
    /// areas matching the faces, and regions in order of their first face.
    ///
    /// # Errors
    /// A message naming the first broken invariant.
    pub fn sanity_check(&self, mesh: &TriangleMesh) -> Result<(), String> {
        if self.face_region.len() != mesh.face_count() {
            return Err(format!(
                "{} labels for {} faces",
                self.face_region.len(),
                mesh.face_count()
            ));
        }
        let mut seen = vec![false; mesh.face_count()];
        for (r, region) in self.regions.iter().enumerate() {
            check_region(r, region, mesh)?;
            for &f in &region.faces {
                if std::mem::replace(&mut seen[f.index()], true) {
                    return Err(format!("face {} is in two regions", f.0));
                }
                if self.face_region[f.index()] != RegionId(r as u32) {
                    return Err(format!(
                        "face {} is listed in region {r} but labelled otherwise",
                        f.0
                    ));
                }
            }
        }
        if let Some(f) = seen.iter().position(|s| !s) {
            return Err(format!("face {f} is in no region"));
        }
        if self
            .regions
            .windows(2)
            .any(|w| w[0].faces[0] >= w[1].faces[0])
        {
            return Err("regions are not in order of their first face".into());
        }
        Ok(())
    }
}

fn check_region(r: usize, region: &Region, mesh: &TriangleMesh) -> Result<(), String> {
    if region.faces.is_empty() || region.faces.windows(2).any(|w| w[0] >= w[1]) {
        return Err(format!("region {r} is empty or its faces are not sorted"));
    }
    let n = region.plane.normal;
    if ((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt() - 1.0).abs() > 1e-9 {
        return Err(format!("region {r} has a normal of length other than 1"));
    }
    let area: f64 = region.faces.iter().map(|&f| mesh.face_area(f)).sum();
    if (area - region.area).abs() > 1e-9 * area.max(1.0) {
        return Err(format!(
            "region {r} has area {} but its faces {area}",
            region.area
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
