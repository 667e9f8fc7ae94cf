//! Stage: per-plane arrangements and candidate faces (`../shared/DESIGN.md`).
//!
//! The arrangement on a region plane `a` is the planar subdivision of `a`
//! by the scaffold edges lying in it, built only from exact predicates in
//! the plane's 2D [`Frame`](crate::exact::Frame): the angular order of the
//! edges around each vertex ([`cmp_angle`](crate::exact::cmp_angle)) gives
//! the next edge of every face boundary, and exact signed areas tell
//! bounded faces (counter-clockwise) from the boundaries of connected
//! pieces. Dangling edges and bridges (an edge with the same face on both
//! sides) are not part of any candidate's boundary; a piece lying inside a
//! bounded face becomes a hole of the innermost face containing it (exact
//! point-in-polygon). Each bounded face is a [`CandidateFace`]; the fan of a
//! scaffold edge is every candidate, on any plane, that has the edge on its
//! boundary.

mod trace;

use serde::Serialize;

use crate::candidates::scaffold::{EdgeId, PlaneId, PlaneKind, PointId, Scaffold, ScaffoldError};
use crate::exact::Number;
use crate::exact::filter::par_counted;

/// Index of a candidate face.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct CandidateId(pub u32);

id_index!(CandidateId);

/// A bounded face of one plane's arrangement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CandidateFace {
    /// Its plane.
    pub plane: PlaneId,
    /// Its outer boundary, counter-clockwise seen from the plane's normal side.
    pub outer: Vec<PointId>,
    /// Its holes, each clockwise seen from the normal side.
    pub holes: Vec<Vec<PointId>>,
    /// Its true 3D area (f64: a score computed from exact vertices).
    pub area: f64,
}

/// The figures of one plane's arrangement, dangling edges included.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct PlaneArrangement {
    /// The plane.
    pub plane: PlaneId,
    /// Vertices with at least one edge.
    pub vertices: usize,
    /// Edges.
    pub edges: usize,
    /// Faces, the unbounded one included.
    pub faces: usize,
    /// Connected pieces of the edges.
    pub components: usize,
}

impl PlaneArrangement {
    /// Whether Euler's relation `V − E + F = 1 + C` holds.
    pub fn euler_holds(&self) -> bool {
        self.vertices as i64 - self.edges as i64 + self.faces as i64 == 1 + self.components as i64
    }
}

/// Candidate faces of every region plane, and the fan of every scaffold edge.
#[derive(Clone, Debug, Serialize)]
pub struct Candidates {
    /// The candidates, plane by plane.
    pub faces: Vec<CandidateFace>,
    /// For each scaffold edge, the candidates with it on their boundary (in increasing id).
    pub fans: Vec<Vec<CandidateId>>,
    /// The figures of each region plane's arrangement.
    pub arrangements: Vec<PlaneArrangement>,
    /// For candidates from a partition ([`crate::candidates::partition`]): the two
    /// cells each candidate separates (empty for arrangements).
    pub cells: Vec<[u32; 2]>,
    /// The partition's cells that touch its boxes' sides (they lie outside
    /// every closed model, since the box's sides are no candidates).
    pub boundary_cells: Vec<u32>,
    /// The partition's number of cells (0 for arrangements).
    pub cell_count: u32,
}

/// Builds the arrangement of every region plane of `scaffold` and returns
/// the candidate faces and edge fans.
pub fn arrange<N: Number>(scaffold: &Scaffold<N>) -> Candidates {
    arrange_within(scaffold, None).expect("no deadline, no time-out")
}

/// As [`arrange`], giving up with [`ScaffoldError::TimeLimit`] once
/// `deadline` has passed (checked before each plane's arrangement). The
/// planes' arrangements are built in parallel; the result does not depend
/// on the number of threads.
///
/// # Errors
/// [`ScaffoldError::TimeLimit`].
pub fn arrange_within<N: Number>(
    scaffold: &Scaffold<N>,
    deadline: Option<std::time::Instant>,
) -> Result<Candidates, ScaffoldError> {
    let edges_by_line = edges_by_line(scaffold);
    // Each region plane's arrangement on its own (in parallel), then the
    // candidates numbered plane by plane, as a sequential run would.
    let regions: Vec<PlaneId> = (0..scaffold.kinds.len())
        .filter(|&p| matches!(scaffold.kinds[p], PlaneKind::Region(_)))
        .map(|p| PlaneId(p as u32))
        .collect();
    let traced: Vec<trace::Traced> = par_counted(regions, |plane| {
        if deadline.is_some_and(|d| std::time::Instant::now() >= d) {
            return Err(ScaffoldError::TimeLimit);
        }
        let edges: Vec<EdgeId> = scaffold.lines_of_plane[plane.index()]
            .iter()
            .flat_map(|l| edges_by_line[l.index()].iter().copied())
            .collect();
        Ok(trace::PlaneGraph::new(scaffold, plane, &edges).faces())
    })
    .into_iter()
    .collect::<Result<_, _>>()?;
    let mut candidates = Candidates {
        faces: Vec::new(),
        fans: vec![Vec::new(); scaffold.edges.len()],
        arrangements: Vec::new(),
        cells: Vec::new(),
        boundary_cells: Vec::new(),
        cell_count: 0,
    };
    for traced in traced {
        candidates.arrangements.push(traced.figures);
        for face in traced.faces {
            let id = CandidateId(candidates.faces.len() as u32);
            for e in face.edges {
                candidates.fans[e.index()].push(id);
            }
            candidates.faces.push(face.candidate);
        }
    }
    for fan in &mut candidates.fans {
        fan.sort_unstable();
        fan.dedup();
    }
    Ok(candidates)
}

fn edges_by_line<N: Number>(scaffold: &Scaffold<N>) -> Vec<Vec<EdgeId>> {
    let mut by_line = vec![Vec::new(); scaffold.lines.len()];
    for (i, e) in scaffold.edges.iter().enumerate() {
        by_line[e.line.index()].push(EdgeId(i as u32));
    }
    by_line
}
