//! The exact part of the output certificate: no two triangles of the
//! result meet except along the edges and vertices they share.
//!
//! Candidate pairs come from an R-tree of the triangles' bounding boxes,
//! rounded outwards so that touching triangles are never missed; each pair
//! is then decided exactly on the scaffold's rational vertices:
//! - disjoint when one triangle lies strictly on one side of the other's plane;
//! - coplanar pairs: sharing an edge, the third corners must lie on
//!   opposite sides of it; sharing a corner, their corner cones may meet
//!   only at the apex; sharing nothing, no edges may meet and no corner lie
//!   in the other triangle;
//! - other pairs: sharing an edge is always fine (their planes meet in that
//!   edge's line); sharing a corner, their traces on the planes' common
//!   line may not leave the corner in the same direction; sharing nothing,
//!   their traces on that line may not overlap.

use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{AABB, RTree};

use crate::assembly::Assembled;
use crate::candidates::scaffold::{PlaneId, Scaffold};
use crate::exact::{ExactPlane, Number, Sign, orient2d};
use crate::exact::{cross, dot};
use crate::mesh::TriangleMesh;

type P<N> = [N; 3];

fn sub<N: Number>(a: &P<N>, b: &P<N>) -> P<N> {
    [a[0].sub(&b[0]), a[1].sub(&b[1]), a[2].sub(&b[2])]
}

/// The pairs of triangles (indices into the flattened triangle list) that
/// meet other than along shared edges and vertices; empty for a valid model.
pub fn self_intersections<N: Number>(
    scaffold: &Scaffold<N>,
    assembled: &Assembled,
) -> Vec<(usize, usize)> {
    let triangles: Vec<([u32; 3], PlaneId)> = assembled
        .triangles
        .iter()
        .zip(&assembled.polygons)
        .flat_map(|(ts, polygon)| ts.iter().map(|t| (t.map(|v| v.0), polygon.plane)))
        .collect();
    let point = |v: u32| &scaffold.vertices[v as usize].point;
    let supports: Vec<Support<N>> = triangles
        .iter()
        .map(|(t, plane)| {
            Support::new(t.map(|v| &point(v).coords), &scaffold.planes[plane.index()])
        })
        .collect();
    let corners: Vec<[u32; 3]> = triangles.iter().map(|(t, _)| *t).collect();
    improper_pairs(
        &corners,
        &supports,
        |v| &point(v).coords,
        |v| scaffold.vertices[v as usize].rounded,
    )
}

/// As [`self_intersections`], for any triangle mesh, its f64 corners taken
/// as exact rationals: what a reader of a written file gets. Triangles
/// that share a corner must use the same vertex (as after input hygiene,
/// which merges equal positions).
pub fn mesh_self_intersections<N: Number>(mesh: &TriangleMesh) -> Vec<(usize, usize)> {
    let points: Vec<P<N>> = mesh
        .positions
        .iter()
        .map(|p| p.map(|c| N::from_f64(c).expect("mesh coordinates are finite")))
        .collect();
    let corners: Vec<[u32; 3]> = mesh.triangles.iter().map(|t| t.map(|v| v.0)).collect();
    let supports: Vec<Support<N>> = corners
        .iter()
        .map(|t| Support::of_corners(t.map(|v| &points[v as usize])))
        .collect();
    improper_pairs(
        &corners,
        &supports,
        |v| &points[v as usize],
        |v| mesh.positions[v as usize],
    )
}

/// The pairs of `triangles` (vertex indices; equal index, equal point)
/// lying in `supports` that meet other than along what they share: the
/// candidates from an R-tree of their boxes, rounded outwards, each pair
/// then decided exactly.
fn improper_pairs<'a, N: Number + 'a>(
    triangles: &[[u32; 3]],
    supports: &[Support<N>],
    at: impl Fn(u32) -> &'a P<N>,
    approx: impl Fn(u32) -> [f64; 3],
) -> Vec<(usize, usize)> {
    let boxes = triangles
        .iter()
        .enumerate()
        .map(|(i, t)| GeomWithData::new(Rectangle::from_aabb(envelope(t.map(&approx))), i));
    let tree = RTree::bulk_load(boxes.collect());
    let mut found = Vec::new();
    for (i, t) in triangles.iter().enumerate() {
        let query = envelope(t.map(&approx));
        for hit in tree.locate_in_envelope_intersecting(&query) {
            let j = hit.data;
            let (u, s) = (&triangles[j], shared(t, &triangles[j]));
            if j > i && !meet_properly([t.map(&at), u.map(&at)], [&supports[i], &supports[j]], s) {
                found.push((i, j));
            }
        }
    }
    found
}

/// The plane through a triangle, as `normal · p + offset` (zero on the
/// plane; any non-zero scale, since only signs and ratios of its values are
/// used). Taken from the triangle's polygon plane, whose coefficients are
/// small integers, when the triangle lies exactly in it and is not
/// degenerate (the assembly invariant); otherwise computed from the
/// corners, which gives the same answers at a higher cost.
struct Support<N> {
    normal: P<N>,
    offset: N,
}

impl<N: Number> Support<N> {
    fn new(t: [&P<N>; 3], plane: &ExactPlane<N>) -> Self {
        let [a, b, c, d] = plane.coefficients();
        let on_plane = t.iter().all(|p| {
            let [x, y, z] = p;
            a.mul(x).add(&b.mul(y)).add(&c.mul(z)).add(d).is_zero()
        });
        if on_plane && !degenerate(t, &[a.clone(), b.clone(), c.clone()]) {
            return Support {
                normal: [a.clone(), b.clone(), c.clone()],
                offset: d.clone(),
            };
        }
        Self::of_corners(t)
    }

    /// The plane through the corners (a zero normal for a degenerate triangle).
    fn of_corners(t: [&P<N>; 3]) -> Self {
        let normal = cross(&sub(t[1], t[0]), &sub(t[2], t[0]));
        let offset = dot(&normal, t[0]).neg();
        Support { normal, offset }
    }

    /// A value whose sign says the side of `p` (the same factor for every point).
    fn side(&self, p: &P<N>) -> N {
        dot(&self.normal, p).add(&self.offset)
    }
}

/// Whether a triangle lying in a plane of normal `n` has zero area: its
/// projection along the normal's dominant axis (one-to-one on the plane) is collinear.
fn degenerate<N: Number>(t: [&P<N>; 3], n: &P<N>) -> bool {
    let drop = coplanar::dominant_axis(n);
    let (u, v) = ((drop + 1) % 3, (drop + 2) % 3);
    let flat = |p: &P<N>| [p[u].clone(), p[v].clone()];
    orient2d(&flat(t[0]), &flat(t[1]), &flat(t[2])) == Sign::Zero
}

/// The bounding box, rounded one ulp outwards.
fn envelope(points: [[f64; 3]; 3]) -> AABB<[f64; 3]> {
    let lo = [0, 1, 2].map(|k| {
        points
            .iter()
            .map(|p| p[k])
            .fold(f64::INFINITY, f64::min)
            .next_down()
    });
    let hi = [0, 1, 2].map(|k| {
        points
            .iter()
            .map(|p| p[k])
            .fold(f64::NEG_INFINITY, f64::max)
            .next_up()
    });
    AABB::from_corners(lo, hi)
}

/// For each corner of `a`, the index of the same corner in `b`.
fn shared(a: &[u32; 3], b: &[u32; 3]) -> [Option<usize>; 3] {
    a.map(|v| b.iter().position(|&w| w == v))
}

/// Whether two triangles meet only along what they share, given the planes they lie in.
fn meet_properly<N: Number>(
    [a, b]: [[&P<N>; 3]; 2],
    [sa, sb]: [&Support<N>; 2],
    shared: [Option<usize>; 3],
) -> bool {
    let count = shared.iter().flatten().count();
    if count == 3 {
        return false;
    }
    let (na, nb) = (&sa.normal, &sb.normal);
    let side_b: Vec<N> = b.iter().map(|p| sa.side(p)).collect();
    let side_a: Vec<N> = a.iter().map(|p| sb.side(p)).collect();
    let strictly_apart = |s: &[N]| {
        s.iter().all(|x| x.sign() == Sign::Positive) || s.iter().all(|x| x.sign() == Sign::Negative)
    };
    if strictly_apart(&side_b) || strictly_apart(&side_a) {
        return true;
    }
    if side_b.iter().all(Number::is_zero) {
        return coplanar::meet_properly(a, b, na, shared);
    }
    let direction = cross(na, nb);
    match count {
        2 => true,
        1 => {
            let (ia, ib) = shared
                .iter()
                .enumerate()
                .find_map(|(i, s)| s.map(|j| (i, j)))
                .expect("one shared corner");
            let ta = trace_from_corner(&a, &side_a, ia);
            let tb = trace_from_corner(&b, &side_b, ib);
            match (ta, tb) {
                (Some(p), Some(q)) => {
                    dot(&sub(&p, a[ia]), &direction).sign()
                        != dot(&sub(&q, a[ia]), &direction).sign()
                }
                _ => true,
            }
        }
        _ => {
            let (lo_a, hi_a) = trace_interval(&a, &side_a, &direction);
            let (lo_b, hi_b) = trace_interval(&b, &side_b, &direction);
            hi_a < lo_b || hi_b < lo_a
        }
    }
}

/// The far end of triangle `t`'s trace on the other plane, starting at
/// corner `apex` (which lies on it); None when the trace is the corner alone.
fn trace_from_corner<N: Number>(t: &[&P<N>; 3], side: &[N], apex: usize) -> Option<P<N>> {
    let (j, k) = ((apex + 1) % 3, (apex + 2) % 3);
    match (side[j].sign(), side[k].sign()) {
        (Sign::Zero, _) => Some(t[j].clone()),
        (_, Sign::Zero) => Some(t[k].clone()),
        (sj, sk) if sj != sk => Some(crossing(t[j], t[k], &side[j], &side[k])),
        _ => None,
    }
}

/// The point where segment `p q` crosses the plane, given their signed values.
fn crossing<N: Number>(p: &P<N>, q: &P<N>, vp: &N, vq: &N) -> P<N> {
    let t = vp.div(&vp.sub(vq));
    [0, 1, 2].map(|i| p[i].add(&t.mul(&q[i].sub(&p[i]))))
}

/// The interval of triangle `t`'s trace on the other plane, along `direction`.
fn trace_interval<N: Number>(t: &[&P<N>; 3], side: &[N], direction: &P<N>) -> (N, N) {
    let mut along: Vec<N> = Vec::new();
    for i in 0..3 {
        let j = (i + 1) % 3;
        if side[i].is_zero() {
            along.push(dot(t[i], direction));
        }
        if side[i].sign() != Sign::Zero
            && side[j].sign() != Sign::Zero
            && side[i].sign() != side[j].sign()
        {
            along.push(dot(&crossing(t[i], t[j], &side[i], &side[j]), direction));
        }
    }
    let lo = along.iter().min().cloned().unwrap_or_else(N::zero);
    let hi = along.iter().max().cloned().unwrap_or_else(N::zero);
    (lo, hi)
}

mod coplanar {
    //! Coplanar pairs, decided in 2D by dropping the normal's dominant axis.

    use super::P;
    use crate::exact::{Number, Sign, orient2d, segments_meet};

    pub(super) fn meet_properly<N: Number>(
        a: [&P<N>; 3],
        b: [&P<N>; 3],
        normal: &P<N>,
        shared: [Option<usize>; 3],
    ) -> bool {
        let drop = dominant_axis(normal);
        let (u, v) = ((drop + 1) % 3, (drop + 2) % 3);
        let flat = |p: &P<N>| [p[u].clone(), p[v].clone()];
        let (a2, b2) = (a.map(flat), b.map(flat));
        let pairs: Vec<(usize, usize)> = shared
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.map(|j| (i, j)))
            .collect();
        match pairs.len() {
            2 => {
                let (ia, ja) = (3 - pairs[0].0 - pairs[1].0, 3 - pairs[0].1 - pairs[1].1);
                let (p, q) = (&a2[pairs[0].0], &a2[pairs[1].0]);
                let (sa, sb) = (orient2d(p, q, &a2[ia]), orient2d(p, q, &b2[ja]));
                sa != Sign::Zero && sb != Sign::Zero && sa != sb
            }
            1 => {
                let (ia, ib) = pairs[0];
                !cones_overlap(&a2, ia, &b2, ib)
            }
            _ => !triangles_meet(&a2, &b2),
        }
    }

    /// The axis of the largest absolute component of `n` (the first of equals).
    pub(super) fn dominant_axis<N: Number>(n: &P<N>) -> usize {
        let abs = |c: &N| {
            if c.sign() == Sign::Negative {
                c.neg()
            } else {
                c.clone()
            }
        };
        (0..3).fold(
            0,
            |best, i| {
                if abs(&n[i]) > abs(&n[best]) { i } else { best }
            },
        )
    }

    /// Whether the corner cones of `a` at `i` and `b` at `j` (same apex) share more than the apex.
    fn cones_overlap<N: Number>(a: &[[N; 2]; 3], i: usize, b: &[[N; 2]; 3], j: usize) -> bool {
        let ray_in = |t: &[[N; 2]; 3], k: usize, r: &[N; 2]| {
            let (o, p, q) = (&t[k], &t[(k + 1) % 3], &t[(k + 2) % 3]);
            // The cone from o towards p and q, counter-clockwise from its first ray.
            let (first, second) = if orient2d(o, p, q) == Sign::Positive {
                (p, q)
            } else {
                (q, p)
            };
            orient2d(o, first, r) != Sign::Negative && orient2d(o, r, second) != Sign::Negative
        };
        let rays = |t: &[[N; 2]; 3], k: usize| [t[(k + 1) % 3].clone(), t[(k + 2) % 3].clone()];
        rays(b, j).iter().any(|r| ray_in(a, i, r)) || rays(a, i).iter().any(|r| ray_in(b, j, r))
    }

    fn triangles_meet<N: Number>(a: &[[N; 2]; 3], b: &[[N; 2]; 3]) -> bool {
        let edges = |t: &[[N; 2]; 3]| [0, 1, 2].map(|k| (t[k].clone(), t[(k + 1) % 3].clone()));
        let crossing = edges(a)
            .iter()
            .any(|(p, q)| edges(b).iter().any(|(r, s)| segments_meet(p, q, r, s)));
        crossing || a.iter().any(|p| contains(b, p)) || b.iter().any(|p| contains(a, p))
    }

    fn contains<N: Number>(t: &[[N; 2]; 3], p: &[N; 2]) -> bool {
        let s = [0, 1, 2].map(|k| orient2d(&t[k], &t[(k + 1) % 3], p));
        s.iter().all(|x| *x != Sign::Negative) || s.iter().all(|x| *x != Sign::Positive)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Rational;

    fn p(x: i64, y: i64, z: i64) -> P<Rational> {
        [x, y, z].map(Rational::from_i64)
    }

    fn check(a: [P<Rational>; 3], b: [P<Rational>; 3], shared: [Option<usize>; 3]) -> bool {
        let (a, b) = ([&a[0], &a[1], &a[2]], [&b[0], &b[1], &b[2]]);
        let supports = [Support::of_corners(a), Support::of_corners(b)];
        meet_properly([a, b], [&supports[0], &supports[1]], shared)
    }

    #[test]
    fn piercing_triangles_are_caught() {
        let a = [p(0, 0, 0), p(4, 0, 0), p(0, 4, 0)];
        let b = [p(1, 1, -1), p(1, 1, 1), p(2, 2, 1)];
        assert!(!check(a.clone(), b, [None; 3]));
        let far = [p(1, 1, 1), p(2, 1, 1), p(1, 2, 1)];
        assert!(check(a, far, [None; 3]));
    }

    #[test]
    fn shared_edges_and_corners() {
        let a = [p(0, 0, 0), p(4, 0, 0), p(0, 4, 0)];
        // A fold along the shared edge (0,0,0)-(4,0,0): fine.
        let fold = [p(4, 0, 0), p(0, 0, 0), p(0, 0, 4)];
        assert!(check(a.clone(), fold, [Some(1), Some(0), None]));
        // Coplanar, third corners on the same side of the shared edge: overlap.
        let overlap = [p(4, 0, 0), p(0, 0, 0), p(1, 1, 0)];
        assert!(!check(a.clone(), overlap, [Some(1), Some(0), None]));
        // Coplanar, opposite sides: fine.
        let beside = [p(4, 0, 0), p(0, 0, 0), p(1, -1, 0)];
        assert!(check(a.clone(), beside, [Some(1), Some(0), None]));
        // Sharing a corner, coplanar, cones apart: fine; cones overlapping: not.
        let apart = [p(0, 0, 0), p(-1, -3, 0), p(-3, -1, 0)];
        assert!(check(a.clone(), apart, [Some(0), None, None]));
        let into = [p(0, 0, 0), p(1, 2, 0), p(2, 1, 0)];
        assert!(!check(a.clone(), into, [Some(0), None, None]));
        // Sharing a corner, not coplanar, the other dipping through the first: not fine.
        let dipping = [p(0, 0, 0), p(2, 2, -1), p(2, 2, 1)];
        assert!(!check(a.clone(), dipping, [Some(0), None, None]));
        // Sharing a corner, standing outside the first: fine.
        let standing = [p(0, 0, 0), p(-2, -2, -1), p(-2, -2, 1)];
        assert!(check(a.clone(), standing, [Some(0), None, None]));
        assert!(!check(a.clone(), a.clone(), [Some(0), Some(1), Some(2)]));
    }
}
