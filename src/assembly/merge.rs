//! Merging chosen faces on one plane into polygons, and dropping vertices
//! that are straight-through everywhere.

use std::collections::{HashMap, HashSet};

use super::OutputPolygon;
use crate::candidates::arrangement::{CandidateId, Candidates};
use crate::candidates::scaffold::{PlaneId, PointId, Scaffold};
use crate::exact::{Frame, Number, Sign, cmp_angle, inside_polygon, orient2d};

/// One polygon per connected set of chosen faces on each plane.
pub(super) fn merge_coplanar<N: Number>(
    scaffold: &Scaffold<N>,
    candidates: &Candidates,
    chosen: &[CandidateId],
) -> Vec<OutputPolygon> {
    let mut planes: Vec<PlaneId> = chosen
        .iter()
        .map(|f| candidates.faces[f.index()].plane)
        .collect();
    planes.dedup();
    let mut seen = HashSet::new();
    planes.retain(|p| seen.insert(*p));
    planes
        .into_iter()
        .flat_map(|plane| merge_plane(scaffold, candidates, chosen, plane))
        .collect()
}

fn merge_plane<N: Number>(
    scaffold: &Scaffold<N>,
    candidates: &Candidates,
    chosen: &[CandidateId],
    plane: PlaneId,
) -> Vec<OutputPolygon> {
    let frame = Frame::of(&scaffold.planes[plane.index()]);
    let at = |v: PointId| frame.project_point(&scaffold.vertices[v.index()].point);
    let mut directed = HashSet::new();
    for f in chosen
        .iter()
        .map(|f| &candidates.faces[f.index()])
        .filter(|f| f.plane == plane)
    {
        for ring in std::iter::once(&f.outer).chain(&f.holes) {
            for k in 0..ring.len() {
                directed.insert((ring[k], ring[(k + 1) % ring.len()]));
            }
        }
    }
    // Boundary edges: those whose reverse no chosen face on this plane has.
    let mut boundary: Vec<(PointId, PointId)> = directed
        .iter()
        .copied()
        .filter(|&(u, v)| !directed.contains(&(v, u)))
        .collect();
    boundary.sort_unstable();
    let loops = trace_loops(&boundary, &at);
    let (outers, holes): (Vec<_>, Vec<_>) = loops
        .into_iter()
        .partition(|l| twice_area(l, &at).sign() == Sign::Positive);
    let mut polygons: Vec<OutputPolygon> = outers
        .into_iter()
        .map(|outer| OutputPolygon {
            plane,
            outer,
            holes: Vec::new(),
        })
        .collect();
    for hole in holes {
        let probe = midpoint(&at(hole[0]), &at(hole[1]));
        let containing = polygons
            .iter()
            .enumerate()
            .filter(|(_, p)| inside(&p.outer, &probe, &at));
        if let Some((i, _)) =
            containing.min_by(|a, b| twice_area(&a.1.outer, &at).cmp(&twice_area(&b.1.outer, &at)))
        {
            polygons[i].holes.push(hole);
        }
    }
    polygons
}

/// Links boundary edges into closed loops; at a vertex with several ways
/// on, takes the first clockwise from the way back (keeping the region on
/// the left), so loops touching at a vertex stay separate.
fn trace_loops<N: Number>(
    boundary: &[(PointId, PointId)],
    at: &impl Fn(PointId) -> [N; 2],
) -> Vec<Vec<PointId>> {
    let mut outgoing: HashMap<PointId, Vec<PointId>> = HashMap::new();
    for &(u, v) in boundary {
        outgoing.entry(u).or_default().push(v);
    }
    let direction = |u: PointId, v: PointId| {
        let (p, q) = (at(u), at(v));
        [q[0].sub(&p[0]), q[1].sub(&p[1])]
    };
    let mut used = HashSet::new();
    let mut loops = Vec::new();
    for &(start, first) in boundary {
        if used.contains(&(start, first)) {
            continue;
        }
        let mut ring = vec![start];
        let (mut u, mut v) = (start, first);
        while used.insert((u, v)) {
            if v == start && u != start {
                break;
            }
            ring.push(v);
            let back = direction(v, u);
            let options: Vec<PointId> = outgoing
                .get(&v)
                .into_iter()
                .flatten()
                .copied()
                .filter(|w| !used.contains(&(v, *w)))
                .collect();
            let Some(next) = clockwise_from(&back, &options, |w| direction(v, w)) else {
                break;
            };
            (u, v) = (v, next);
        }
        if ring.len() >= 3 {
            loops.push(ring);
        }
    }
    loops
}

/// The option whose direction comes first clockwise from `back`.
fn clockwise_from<N: Number>(
    back: &[N; 2],
    options: &[PointId],
    direction: impl Fn(PointId) -> [N; 2],
) -> Option<PointId> {
    let below = options
        .iter()
        .copied()
        .filter(|&w| cmp_angle(&direction(w), back).is_lt());
    let best_below = below.max_by(|&a, &b| cmp_angle(&direction(a), &direction(b)));
    best_below.or_else(|| {
        options
            .iter()
            .copied()
            .max_by(|&a, &b| cmp_angle(&direction(a), &direction(b)))
    })
}

pub(super) fn twice_area<N: Number>(ring: &[PointId], at: &impl Fn(PointId) -> [N; 2]) -> N {
    (0..ring.len()).fold(N::zero(), |acc, k| {
        let (p, q) = (at(ring[k]), at(ring[(k + 1) % ring.len()]));
        acc.add(&p[0].mul(&q[1]).sub(&p[1].mul(&q[0])))
    })
}

fn midpoint<N: Number>(p: &[N; 2], q: &[N; 2]) -> [N; 2] {
    let two = N::from_i64(2);
    [p[0].add(&q[0]).div(&two), p[1].add(&q[1]).div(&two)]
}

/// Whether `q` (not on the ring) lies inside it (exact).
pub(super) fn inside<N: Number>(
    ring: &[PointId],
    q: &[N; 2],
    at: &impl Fn(PointId) -> [N; 2],
) -> bool {
    inside_polygon(ring.iter().map(|&v| at(v)), q)
}

/// Drops every vertex that is straight-through (between two collinear
/// edges going on in the same sense) in every ring that uses it: removing it
/// leaves no T-junction, since every ring through it loses it.
pub(super) fn drop_straight_vertices<N: Number>(
    scaffold: &Scaffold<N>,
    polygons: &mut [OutputPolygon],
) {
    let mut straight: HashMap<PointId, bool> = HashMap::new();
    for p in polygons.iter() {
        let frame = Frame::of(&scaffold.planes[p.plane.index()]);
        let at = |v: PointId| frame.project_point(&scaffold.vertices[v.index()].point);
        for ring in std::iter::once(&p.outer).chain(&p.holes) {
            for k in 0..ring.len() {
                let (u, v, w) = (
                    ring[(k + ring.len() - 1) % ring.len()],
                    ring[k],
                    ring[(k + 1) % ring.len()],
                );
                let (a, b, c) = (at(u), at(v), at(w));
                let onward = a[0]
                    .sub(&b[0])
                    .mul(&c[0].sub(&b[0]))
                    .add(&a[1].sub(&b[1]).mul(&c[1].sub(&b[1])))
                    .sign()
                    == Sign::Negative;
                let is_straight = orient2d(&a, &b, &c) == Sign::Zero && onward;
                *straight.entry(v).or_insert(true) &= is_straight;
            }
        }
    }
    for p in polygons.iter_mut() {
        for ring in std::iter::once(&mut p.outer).chain(p.holes.iter_mut()) {
            ring.retain(|v| !straight[v]);
        }
    }
}
