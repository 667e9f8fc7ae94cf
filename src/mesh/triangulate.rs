//! Triangulation of the polygonal faces of input meshes.
//!
//! A polygon is projected onto the coordinate plane that drops the largest
//! component of its Newell normal and cut into triangles by earcut, which
//! handles non-convex polygons. The triangulation is then turned as a whole
//! to agree with the Newell normal, so the polygon's orientation is kept
//! (slivers included, whose own rounded area may have either sign). Polygons with a
//! zero Newell normal (fully degenerate) fall back to a fan; hygiene then
//! drops the degenerate triangles it yields.

use super::{Point3, VertexId};
use crate::geometry::vector::sub;

/// Reusable buffers for triangulating many polygons.
#[derive(Default)]
pub struct Triangulator {
    earcut: earcut::Earcut<f64>,
    projected: Vec<[f64; 2]>,
    out: Vec<u32>,
}

impl Triangulator {
    /// Appends the triangles of polygon `face` to `triangles`.
    pub fn triangulate(
        &mut self,
        positions: &[Point3],
        face: &[VertexId],
        triangles: &mut Vec<[VertexId; 3]>,
    ) {
        if let [a, b, c] = *face {
            triangles.push([a, b, c]);
            return;
        }
        self.triangulate_with_holes(positions, face, &[], triangles);
    }

    /// Appends the triangles of the polygon with outer ring `outer` and
    /// holes `holes`, as earcut cuts it in the projection that drops the
    /// outer ring's largest normal component, turned as a whole to the
    /// outer ring's orientation. A degenerate outer ring gives a fan of it.
    ///
    /// A ring that passes a position twice (a pinch, or the same loop over
    /// and over: hostile files had rings of 8,000 corners cycling over a
    /// square's four, which took earcut 40 s) is first cut there into the
    /// loops it is made of, in linear time ([`loops`]); a loop that repeats
    /// an earlier one is left out. The outer ring's loops are triangulated
    /// one by one, the holes' loops going with the largest.
    pub fn triangulate_with_holes(
        &mut self,
        positions: &[Point3],
        outer: &[VertexId],
        holes: &[&[VertexId]],
        triangles: &mut Vec<[VertexId; 3]>,
    ) {
        let pinched = |ring: &[VertexId]| has_pinch(positions, ring);
        if !pinched(outer) && !holes.iter().any(|h| pinched(h)) {
            return self.triangulate_simple(positions, outer, holes, triangles);
        }
        let mut seen = std::collections::HashSet::new();
        let outers = loops(positions, outer, &mut seen);
        let hole_loops: Vec<Vec<VertexId>> = holes
            .iter()
            .flat_map(|h| loops(positions, h, &mut seen))
            .collect();
        let hole_refs: Vec<&[VertexId]> = hole_loops.iter().map(Vec::as_slice).collect();
        let size = |ring: &[VertexId]| {
            let n = newell_normal(positions, ring);
            n[0] * n[0] + n[1] * n[1] + n[2] * n[2]
        };
        let largest =
            (0..outers.len()).max_by(|&i, &j| size(&outers[i]).total_cmp(&size(&outers[j])));
        for (i, ring) in outers.iter().enumerate() {
            let holes: &[&[VertexId]] = if Some(i) == largest { &hole_refs } else { &[] };
            self.triangulate_simple(positions, ring, holes, triangles);
        }
    }

    /// [`Triangulator::triangulate_with_holes`] of rings without pinches.
    fn triangulate_simple(
        &mut self,
        positions: &[Point3],
        outer: &[VertexId],
        holes: &[&[VertexId]],
        triangles: &mut Vec<[VertexId; 3]>,
    ) {
        let normal = newell_normal(positions, outer);
        let Some(axis) = dominant_axis(normal) else {
            fan(outer, triangles);
            return;
        };
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        // The rings one after the other, as earcut takes them (no copy
        // without holes, the common case of mesh files).
        let ring: std::borrow::Cow<[VertexId]> = if holes.is_empty() {
            std::borrow::Cow::Borrowed(outer)
        } else {
            outer
                .iter()
                .chain(holes.iter().flat_map(|h| h.iter()))
                .copied()
                .collect()
        };
        let mut starts = Vec::with_capacity(holes.len());
        let mut at = outer.len() as u32;
        for h in holes {
            starts.push(at);
            at += h.len() as u32;
        }
        self.projected.clear();
        self.projected.extend(
            ring.iter()
                .map(|p| positions[p.index()])
                .map(|p| [p[u], p[v]]),
        );
        self.earcut
            .earcut(self.projected.iter().copied(), &starts, &mut self.out);
        if self.out.is_empty() {
            fan(outer, triangles);
            return;
        }
        // Earcut's triangles all turn the same way, so the triangulation is
        // turned as a whole, by the sign of its total area along the
        // normal: turning each triangle on its own flips slivers whose
        // rounded area has the wrong sign, and breaks the orientation.
        let corners = |t: &[u32]| [t[0], t[1], t[2]].map(|i| ring[i as usize]);
        let turn: f64 = self
            .out
            .chunks_exact(3)
            .map(|t| cross_dot(positions, corners(t), normal))
            .sum();
        for t in self.out.chunks_exact(3) {
            let [a, b, c] = corners(t);
            triangles.push(if turn < 0.0 { [a, c, b] } else { [a, b, c] });
        }
    }
}

/// A position as a hashable key (`-0` as `0`).
fn key(positions: &[Point3], v: VertexId) -> [u64; 3] {
    positions[v.index()].map(|c| (c + 0.0).to_bits())
}

/// Whether `ring` passes a position twice other than as neighbours (runs
/// of one position are one corner, and the last corner and the first are
/// neighbours).
fn has_pinch(positions: &[Point3], ring: &[VertexId]) -> bool {
    if ring.len() <= 3 {
        return false;
    }
    let mut runs: Vec<[u64; 3]> = Vec::with_capacity(ring.len());
    for &v in ring {
        let k = key(positions, v);
        if runs.last() != Some(&k) {
            runs.push(k);
        }
    }
    if runs.len() > 1 && runs.first() == runs.last() {
        runs.pop();
    }
    if runs.len() <= 16 {
        // The common case (quads, small polygons): no hashing.
        return (0..runs.len()).any(|i| runs[i + 1..].contains(&runs[i]));
    }
    let mut seen = std::collections::HashSet::with_capacity(runs.len());
    !runs.iter().all(|k| seen.insert(*k))
}

/// The loops `ring` is made of when cut wherever it returns to a position
/// it passed (a stack of the open path: a corner met again closes the loop
/// from its first visit): each corner is pushed and popped once, so this
/// is linear. Loops of fewer than three corners (repeated corners, spikes)
/// are dropped, and so is a loop whose cyclic sequence of positions is in
/// `seen` already (which collects them).
fn loops(
    positions: &[Point3],
    ring: &[VertexId],
    seen: &mut std::collections::HashSet<Vec<[u64; 3]>>,
) -> Vec<Vec<VertexId>> {
    let mut out = Vec::new();
    let mut keep = |lp: Vec<VertexId>, out: &mut Vec<Vec<VertexId>>| {
        if lp.len() < 3 {
            return;
        }
        let keys: Vec<[u64; 3]> = lp.iter().map(|&v| key(positions, v)).collect();
        let start = (0..keys.len()).min_by_key(|&i| keys[i]).unwrap_or(0);
        let canonical: Vec<[u64; 3]> = keys[start..]
            .iter()
            .chain(&keys[..start])
            .copied()
            .collect();
        if seen.insert(canonical) {
            out.push(lp);
        }
    };
    let mut path: Vec<VertexId> = Vec::with_capacity(ring.len());
    let mut at: std::collections::HashMap<[u64; 3], usize> = std::collections::HashMap::new();
    for &v in ring {
        match at.get(&key(positions, v)) {
            Some(&i) => {
                let closed: Vec<VertexId> = path.drain(i + 1..).collect();
                for &u in &closed {
                    at.remove(&key(positions, u));
                }
                let mut lp = Vec::with_capacity(closed.len() + 1);
                lp.push(path[i]);
                lp.extend(closed);
                keep(lp, &mut out);
            }
            None => {
                at.insert(key(positions, v), path.len());
                path.push(v);
            }
        }
    }
    keep(path, &mut out);
    out
}

fn fan(face: &[VertexId], triangles: &mut Vec<[VertexId; 3]>) {
    for i in 1..face.len() - 1 {
        triangles.push([face[0], face[i], face[i + 1]]);
    }
}

/// Newell's normal of a polygon: twice its vector area.
fn newell_normal(positions: &[Point3], face: &[VertexId]) -> [f64; 3] {
    let mut n = [0.0; 3];
    let origin = positions[face[0].index()];
    for (i, a) in face.iter().enumerate() {
        let b = face[(i + 1) % face.len()];
        let (p, q) = (
            sub(positions[a.index()], origin),
            sub(positions[b.index()], origin),
        );
        n[0] += (p[1] - q[1]) * (p[2] + q[2]);
        n[1] += (p[2] - q[2]) * (p[0] + q[0]);
        n[2] += (p[0] - q[0]) * (p[1] + q[1]);
    }
    n
}

fn dominant_axis(n: [f64; 3]) -> Option<usize> {
    let abs = n.map(f64::abs);
    let axis = (0..3).max_by(|&i, &j| abs[i].total_cmp(&abs[j]))?;
    (abs[axis] > 0.0 && abs[axis].is_finite()).then_some(axis)
}

/// `(b − a) × (c − a) · n`: positive when the triangle turns like `n`.
fn cross_dot(positions: &[Point3], [a, b, c]: [VertexId; 3], n: [f64; 3]) -> f64 {
    let p = positions[a.index()];
    let (u, v) = (sub(positions[b.index()], p), sub(positions[c.index()], p));
    let x = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    x[0] * n[0] + x[1] * n[1] + x[2] * n[2]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(v: &[u32]) -> Vec<VertexId> {
        v.iter().copied().map(VertexId).collect()
    }

    #[test]
    fn non_convex_polygon_keeps_area_and_orientation() {
        // An L-shaped hexagon in the plane x = 2, counter-clockwise seen from +x.
        let positions = [
            [2.0, 0.0, 0.0],
            [2.0, 2.0, 0.0],
            [2.0, 2.0, 1.0],
            [2.0, 1.0, 1.0],
            [2.0, 1.0, 2.0],
            [2.0, 0.0, 2.0],
        ];
        let mut triangles = Vec::new();
        Triangulator::default().triangulate(&positions, &ids(&[0, 1, 2, 3, 4, 5]), &mut triangles);
        assert_eq!(triangles.len(), 4);
        let area: f64 = triangles
            .iter()
            .map(|&t| 0.5 * cross_dot(&positions, t, [1.0, 0.0, 0.0]))
            .sum();
        assert_eq!(area, 3.0);
        assert!(
            triangles
                .iter()
                .all(|&t| cross_dot(&positions, t, [1.0, 0.0, 0.0]) > 0.0)
        );
    }

    #[test]
    fn clockwise_polygons_stay_clockwise() {
        let positions = [
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
        ];
        let mut triangles = Vec::new();
        Triangulator::default().triangulate(&positions, &ids(&[0, 1, 2, 3]), &mut triangles);
        assert_eq!(triangles.len(), 2);
        assert!(
            triangles
                .iter()
                .all(|&t| cross_dot(&positions, t, [0.0, 0.0, 1.0]) < 0.0)
        );
    }

    #[test]
    fn degenerate_polygon_falls_back_to_a_fan() {
        let positions = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [3.0, 0.0, 0.0],
        ];
        let mut triangles = Vec::new();
        Triangulator::default().triangulate(&positions, &ids(&[0, 1, 2, 3]), &mut triangles);
        assert_eq!(triangles.len(), 2);
    }

    #[test]
    fn a_square_with_a_hole_keeps_its_area_and_orientation() {
        // A 4 × 4 square in z = 1, counter-clockwise from +z, with a 2 × 2 hole.
        let mut positions = Vec::new();
        for (x, y) in [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)] {
            positions.push([x, y, 1.0]);
        }
        for (x, y) in [(1.0, 1.0), (1.0, 3.0), (3.0, 3.0), (3.0, 1.0)] {
            positions.push([x, y, 1.0]);
        }
        let (outer, hole) = (ids(&[0, 1, 2, 3]), ids(&[4, 5, 6, 7]));
        let mut triangles = Vec::new();
        Triangulator::default().triangulate_with_holes(
            &positions,
            &outer,
            &[hole.as_slice()],
            &mut triangles,
        );
        assert_eq!(triangles.len(), 8);
        let area: f64 = triangles
            .iter()
            .map(|&t| cross_dot(&positions, t, [0.0, 0.0, 1.0]) / 2.0)
            .sum();
        assert_eq!(area, 12.0);
        assert!(
            triangles
                .iter()
                .all(|&t| cross_dot(&positions, t, [0.0, 0.0, 1.0]) > 0.0)
        );
    }

    /// A square's ring gone round 2,000 times (8,000 corners over four:
    /// earcut took seconds on it, quadratic in the corners) is cut into its
    /// loops, and the copies are left out: the square's two triangles.
    /// A figure eight (two squares pinched at a corner) is its two squares.
    #[test]
    fn rings_that_pass_a_corner_twice_are_cut_into_their_loops() {
        let positions = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 1.0, 0.0],
            [2.0, 2.0, 0.0],
            [1.0, 2.0, 0.0],
        ];
        let cycle: Vec<u32> = (0..8000).map(|i| i % 4).collect();
        let mut triangles = Vec::new();
        Triangulator::default().triangulate(&positions, &ids(&cycle), &mut triangles);
        assert_eq!(triangles.len(), 2);
        let area = |ts: &[[VertexId; 3]]| -> f64 {
            ts.iter()
                .map(|&t| 0.5 * cross_dot(&positions, t, [0.0, 0.0, 1.0]))
                .sum()
        };
        assert_eq!(area(&triangles), 1.0);
        let mut eight = Vec::new();
        Triangulator::default().triangulate(
            &positions,
            &ids(&[0, 1, 2, 4, 5, 6, 2, 3]),
            &mut eight,
        );
        assert_eq!(eight.len(), 4);
        assert_eq!(area(&eight), 2.0);
        assert!(
            eight
                .iter()
                .all(|&t| cross_dot(&positions, t, [0.0, 0.0, 1.0]) > 0.0)
        );
        assert!(!has_pinch(&positions, &ids(&[0, 1, 2, 3, 0])));
        assert!(!has_pinch(&positions, &ids(&[0, 0, 1, 1, 2, 3])));
        assert!(has_pinch(&positions, &ids(&[0, 1, 2, 4, 5, 6, 2, 3])));
    }
}
