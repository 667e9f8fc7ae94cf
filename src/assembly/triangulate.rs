//! Exact triangulation of a polygon with holes in its plane's frame: holes
//! are bridged to the outer ring by segments that cross nothing, then ears
//! are clipped. Every test is an exact orientation, so every triangle has
//! positive area and the polygon's orientation.

use super::OutputPolygon;
use super::merge::{inside, twice_area};
use crate::candidates::scaffold::{PointId, Scaffold};
use crate::exact::{Frame, Number, Sign, orient2d, segments_meet};

type Ring = Vec<PointId>;

/// The polygon's triangles, oriented like its outer ring; None when no ear
/// can be found (a broken invariant, reported by the caller).
pub(super) fn triangulate<N: Number>(
    scaffold: &Scaffold<N>,
    polygon: &OutputPolygon,
) -> Option<Vec<[PointId; 3]>> {
    let frame = Frame::of(&scaffold.planes[polygon.plane.index()]);
    let at = |v: PointId| frame.project_point(&scaffold.vertices[v.index()].point);
    // Work with a counter-clockwise outer ring and clockwise holes.
    let reversed = twice_area(&polygon.outer, &at).sign() == Sign::Negative;
    let orient_ring = |ring: &Ring, ccw: bool| {
        let mut r = ring.clone();
        if (twice_area(&r, &at).sign() == Sign::Positive) != ccw {
            r.reverse();
        }
        r
    };
    let mut outer = orient_ring(&polygon.outer, true);
    let mut holes: Vec<Ring> = polygon
        .holes
        .iter()
        .map(|h| orient_ring(h, false))
        .collect();
    // Rightmost holes first, so that bridges do not block one another.
    holes.sort_by(|a, b| rightmost(b, &at).1.cmp(&rightmost(a, &at).1));
    for k in 0..holes.len() {
        let (hole, rest) = (&holes[k], &holes[k + 1..]);
        outer = bridge(outer, hole, rest, &at)?;
    }
    let mut triangles = clip_ears(outer, &at)?;
    if reversed {
        triangles.iter_mut().for_each(|t| t.swap(1, 2));
    }
    Some(triangles)
}

/// The index and coordinates of a ring's rightmost vertex (largest x, then largest y).
fn rightmost<N: Number>(ring: &Ring, at: &impl Fn(PointId) -> [N; 2]) -> (usize, [N; 2]) {
    let mut best = 0;
    for k in 1..ring.len() {
        if at(ring[k]) > at(ring[best]) {
            best = k;
        }
    }
    (best, at(ring[best]))
}

/// Splices `hole` into `outer` at a vertex they share, or else through a
/// segment from the hole's rightmost vertex to the nearest outer vertex
/// that sees it.
fn bridge<N: Number>(
    outer: Ring,
    hole: &Ring,
    later: &[Ring],
    at: &impl Fn(PointId) -> [N; 2],
) -> Option<Ring> {
    // A hole that touches the ring at a corner (where exactly concurrent
    // planes make two holes, or a hole and the outer ring, share a
    // vertex) is spliced in there, without a bridge.
    let touching = outer
        .iter()
        .enumerate()
        .find_map(|(v, p)| hole.iter().position(|h| h == p).map(|m| (v, m)));
    if let Some((v, m)) = touching {
        let mut spliced = outer[..=v].to_vec();
        spliced.extend(hole[m + 1..].iter().chain(&hole[..=m]));
        spliced.extend(&outer[v + 1..]);
        return Some(spliced);
    }
    let (m, mp) = rightmost(hole, at);
    let distance = |v: PointId| {
        let p = at(v);
        let (dx, dy) = (p[0].sub(&mp[0]), p[1].sub(&mp[1]));
        dx.mul(&dx).add(&dy.mul(&dy))
    };
    let mut order: Vec<usize> = (0..outer.len()).collect();
    order.sort_by_cached_key(|&k| distance(outer[k]));
    let rings: Vec<&Ring> = std::iter::once(&outer)
        .chain(std::iter::once(hole))
        .chain(later)
        .collect();
    let v = order
        .into_iter()
        .find(|&k| visible(&mp, &at(outer[k]), &rings, hole, later, at))?;
    let mut spliced = outer[..=v].to_vec();
    spliced.extend(hole[m..].iter().chain(&hole[..=m]));
    spliced.extend(&outer[v..]);
    Some(spliced)
}

/// Whether the segment `p q` meets no ring edge except at its own ends, and
/// runs inside the region (its midpoint inside the outer ring, in no hole).
fn visible<N: Number>(
    p: &[N; 2],
    q: &[N; 2],
    rings: &[&Ring],
    hole: &Ring,
    later: &[Ring],
    at: &impl Fn(PointId) -> [N; 2],
) -> bool {
    if p == q {
        return false;
    }
    for ring in rings {
        for k in 0..ring.len() {
            let (a, b) = (at(ring[k]), at(ring[(k + 1) % ring.len()]));
            let shares_end = [&a, &b].iter().any(|x| *x == p || *x == q);
            if !shares_end && segments_meet(p, q, &a, &b) {
                return false;
            }
        }
    }
    let two = N::from_i64(2);
    let mid = [p[0].add(&q[0]).div(&two), p[1].add(&q[1]).div(&two)];
    inside(rings[0], &mid, at)
        && !std::iter::once(hole)
            .chain(later)
            .any(|h| inside(h, &mid, at))
}

/// Ear clipping of a counter-clockwise (weakly simple) ring: an ear is a
/// strictly convex corner whose triangle holds no other vertex, closed.
fn clip_ears<N: Number>(
    mut ring: Ring,
    at: &impl Fn(PointId) -> [N; 2],
) -> Option<Vec<[PointId; 3]>> {
    let mut triangles = Vec::with_capacity(ring.len().saturating_sub(2));
    while ring.len() > 3 {
        let n = ring.len();
        let ear = (0..n).find(|&i| is_ear(&ring, (i + n - 1) % n, i, (i + 1) % n, at))?;
        triangles.push([ring[(ear + n - 1) % n], ring[ear], ring[(ear + 1) % n]]);
        ring.remove(ear);
    }
    let [a, b, c] = [ring[0], ring[1], ring[2]];
    if orient2d(&at(a), &at(b), &at(c)) != Sign::Positive {
        return None;
    }
    triangles.push([a, b, c]);
    Some(triangles)
}

fn is_ear<N: Number>(
    ring: &Ring,
    i: usize,
    j: usize,
    k: usize,
    at: &impl Fn(PointId) -> [N; 2],
) -> bool {
    let (a, b, c) = (at(ring[i]), at(ring[j]), at(ring[k]));
    if orient2d(&a, &b, &c) != Sign::Positive {
        return false;
    }
    ring.iter().all(|&v| {
        let p = at(v);
        if p == a || p == b || p == c {
            return true;
        }
        let inside_or_on = [
            orient2d(&a, &b, &p),
            orient2d(&b, &c, &p),
            orient2d(&c, &a, &p),
        ]
        .iter()
        .all(|s| *s != Sign::Negative);
        !inside_or_on
    })
}
