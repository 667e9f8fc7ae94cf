//! Stage: the exact scaffold — plane-triple vertices, and edges on lines of
//! plane pairs split at every vertex on them (`../shared/DESIGN.md`).
//!
//! The planes are the supporting planes of the important regions plus the
//! six planes of the enlarged bounding box. Lines come from plane pairs
//! ([`LineSet`]); coincident lines from different pairs are one line that
//! records every plane containing it. Each line gets an extent
//! ([`Extent`]); its scaffold vertices are the graph's 3-clique points
//! (`vertices` extent), its box crossings (`box` extent), and every crossing
//! with another line on a common plane that lies within both extents (the
//! cross-splits, found in one pass over each plane). Every vertex is a plane
//! triple, and identical exact points from different triples are one vertex
//! that records all its planes: corners of four or more planes merge by
//! exact equality. No tolerance is used anywhere.

mod build;

use serde::{Deserialize, Serialize};

use crate::exact::{ExactPlane, ExactPoint, Line, Number};
use crate::geometry::{Check, OutOfRange, Range, first_out_of_range};

pub(crate) use build::validate;
pub use build::{build_scaffold, build_scaffold_within};

/// Index of a plane of the scaffold: region planes first, then the six box
/// planes (owned by [`crate::planes`]).
pub use crate::planes::PlaneId;
pub use crate::planes::input::ScaffoldInput;

/// Index of a scaffold vertex.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct PointId(pub u32);

/// Index of a scaffold line (a distinct geometric line).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct LineId(pub u32);

/// Index of a scaffold edge (a segment of a line between consecutive vertices).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct EdgeId(pub u32);

id_index!(PointId, LineId, EdgeId);

/// How far each line reaches.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Extent {
    /// Between the first and last 3-clique vertex on the line, as the
    /// original implementation did (thesis §3.3). A region that lacks a
    /// neighbour on some side gets no closed face there.
    Vertices,
    /// The whole line clipped to the box, with the box's traces on every
    /// region plane: every region plane is cut into closed faces, by every
    /// other plane (with [`LineSet::All`]), so the candidates grow with the
    /// cube of the plane count (PolyFit's complete candidate set).
    Box,
    /// An adaptive convex partition ([`crate::candidates::partition`]): each plane cuts
    /// only the cells that meet its zone (its regions' hull, dilated by
    /// [`ScaffoldParams::zone_margin`]), and the facets are the candidates.
    /// Lines reach as far as the cells they cut; [`LineSet`] does not apply.
    /// The default: the candidates grow with the structure.
    #[default]
    Local,
}

/// Which plane pairs make lines.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LineSet {
    /// The structure graph's edges (thesis §3.3). Faces of two planes that
    /// are not adjacent in the graph are not cut by each other's line, so
    /// chosen faces can cross: the certificate then refuses the result.
    Graph,
    /// Every pair of region planes whose line crosses the box, as PolyFit
    /// does (the default): every candidate is cut by every plane, so chosen
    /// faces meet only along scaffold edges.
    #[default]
    All,
}

/// Parameters of the scaffold.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScaffoldParams {
    /// How far the mesh's bounding box is enlarged on every side, relative to
    /// its diagonal (default 0.05), rounded down to a power of two; the box
    /// moves with the mesh when it is translated.
    pub box_margin: f64,
    /// How far lines reach (default [`Extent::Local`]).
    pub extent: Extent,
    /// Which plane pairs make lines (default [`LineSet::All`]; not used by
    /// [`Extent::Local`]).
    pub lines: LineSet,
    /// How far each plane's zone reaches beyond its regions' convex hull,
    /// as a multiple of the segmentation's distance threshold (default 2;
    /// [`Extent::Local`] only): a modelling margin for what the data
    /// misses near the edges of a plane.
    pub zone_margin: f64,
}

impl Default for ScaffoldParams {
    fn default() -> Self {
        Self {
            box_margin: 0.05,
            extent: Extent::Local,
            lines: LineSet::All,
            zone_margin: 2.0,
        }
    }
}

impl ScaffoldParams {
    /// Checks the box margin (> 0 and finite) and the zone margin (>= 0 and
    /// finite).
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        first_out_of_range(self.checks())
    }

    /// Each checked field with its value and range.
    pub(crate) fn checks(&self) -> Vec<Check> {
        vec![
            ("scaffold.box_margin", self.box_margin, Range::Positive),
            ("scaffold.zone_margin", self.zone_margin, Range::NonNegative),
        ]
    }
}

/// What a scaffold plane is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum PlaneKind {
    /// The supporting plane of region (input plane) `i`.
    Region(u32),
    /// A face of the box: `axis` and whether it is the upper bound.
    Box {
        /// 0, 1 or 2.
        axis: u8,
        /// The face at the box's maximum on that axis.
        upper: bool,
    },
}

/// A scaffold vertex: an exact point and every scaffold plane through it.
#[derive(Clone, Debug)]
pub struct ScaffoldVertex<N> {
    /// The point.
    pub point: ExactPoint<N>,
    /// The point's coordinates correctly rounded to f64
    /// ([`ExactPoint::to_f64`]): what the filters and the f64 scores use.
    pub rounded: [f64; 3],
    /// Every scaffold plane containing the point, in increasing order (at least three).
    pub planes: Vec<PlaneId>,
}

/// A distinct geometric line of the scaffold.
#[derive(Clone, Debug)]
pub struct ScaffoldLine<N> {
    /// The line (defined by its two smallest planes).
    pub line: Line<N>,
    /// Every scaffold plane containing the line, in increasing order (at least two).
    pub planes: Vec<PlaneId>,
    /// The first and last vertex of its extent, if it has one.
    pub extent: Option<[PointId; 2]>,
}

/// A scaffold edge: a segment between consecutive vertices of one line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ScaffoldEdge {
    /// Its endpoints, in the order along the line.
    pub ends: [PointId; 2],
    /// Its line.
    pub line: LineId,
}

/// The scaffold: what the arrangements are built from.
#[derive(Clone, Debug)]
pub struct Scaffold<N> {
    /// All planes: the input's region planes, then the six box planes.
    pub planes: Vec<ExactPlane<N>>,
    /// What each plane is.
    pub kinds: Vec<PlaneKind>,
    /// The enlarged, rounded box, `[min, max]`.
    pub bounding_box: [[f64; 3]; 2],
    /// The vertices.
    pub vertices: Vec<ScaffoldVertex<N>>,
    /// The lines.
    pub lines: Vec<ScaffoldLine<N>>,
    /// The edges, grouped by line and in order along each line.
    pub edges: Vec<ScaffoldEdge>,
    /// For each plane, the lines lying in it.
    pub lines_of_plane: Vec<Vec<LineId>>,
}

/// A scaffold input that cannot be used; each variant says what to do.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum ScaffoldError {
    /// The bounding box is empty or not finite: the mesh has no extent.
    #[error("the bounding box {0:?} is degenerate or not finite")]
    BadBox([[f64; 3]; 2]),
    /// The box margin must be positive and finite.
    #[error("box margin {0} must be positive and finite")]
    BadMargin(f64),
    /// A plane is not finite or has a zero normal: check the fit that made it.
    #[error("plane {0} is not finite or has a zero normal")]
    BadPlane(u32),
    /// An adjacency pair names a plane that does not exist.
    #[error("adjacency names plane {0}, but there are {1} planes")]
    UnknownPlane(u32, usize),
    /// The time limit passed while the scaffold, its arrangements or the
    /// partition were built.
    #[error("the time limit passed while the scaffold was built")]
    TimeLimit,
    /// The zones do not match the planes: give one per region plane, or none.
    #[error("{0} zones given for {1} planes: give one per plane, or none")]
    Zones(usize, usize),
    /// The local extent has no scaffold of lines: its scaffold comes with
    /// the partition ([`build_candidates`](crate::candidates::build_candidates)).
    #[error("the local extent has no scaffold of lines: build it with its candidates")]
    NoLines,
}

impl From<crate::planes::input::BadPlane> for ScaffoldError {
    fn from(e: crate::planes::input::BadPlane) -> Self {
        ScaffoldError::BadPlane(e.0)
    }
}

impl<N: Number> Scaffold<N> {
    /// Number of region planes (the first planes).
    pub fn region_count(&self) -> usize {
        self.kinds
            .iter()
            .filter(|k| matches!(k, PlaneKind::Region(_)))
            .count()
    }

    /// The edges of one line, in order along it.
    pub fn edges_of_line(&self, line: LineId) -> impl Iterator<Item = (EdgeId, &ScaffoldEdge)> {
        self.edges
            .iter()
            .enumerate()
            .filter(move |(_, e)| e.line == line)
            .map(|(i, e)| (EdgeId(i as u32), e))
    }

    /// Checks the scaffold's invariants; panics with a message when one is broken.
    ///
    /// Every vertex lies exactly on each plane it records (at least three,
    /// independent), and on no other; every line on each plane it records;
    /// every edge joins two distinct vertices of its line, and no two
    /// vertices are equal.
    pub fn sanity_check(&self) {
        let mut seen = std::collections::HashSet::new();
        for (i, v) in self.vertices.iter().enumerate() {
            assert!(seen.insert(&v.point), "vertex {i} repeats an earlier point");
            for (p, plane) in self.planes.iter().enumerate() {
                let recorded = v.planes.contains(&PlaneId(p as u32));
                assert_eq!(
                    plane.contains(&v.point),
                    recorded,
                    "vertex {i} and plane {p}"
                );
            }
            assert!(
                v.planes.len() >= 3,
                "vertex {i} has fewer than three planes"
            );
        }
        for (l, line) in self.lines.iter().enumerate() {
            for p in &line.planes {
                assert!(
                    self.planes[p.index()].contains(line.line.point()),
                    "line {l} off plane {}",
                    p.0
                );
            }
        }
        for (k, e) in self.edges.iter().enumerate() {
            let line = &self.lines[e.line.index()].line;
            let [a, b] = e.ends.map(|v| &self.vertices[v.index()].point);
            assert!(
                line.contains(a) && line.contains(b),
                "edge {k} off its line"
            );
            assert_eq!(
                line.cmp_along(a, b),
                std::cmp::Ordering::Less,
                "edge {k} not in line order"
            );
        }
    }
}
