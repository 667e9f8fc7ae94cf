//! Repair of the surfaces LoD2 producers commonly emit, before they are
//! made a closed model ([`PolygonalModel::from_polygons`](crate::io::model::PolygonalModel::from_polygons)
//! stays strict).
//!
//! In order, each step on what the previous left:
//! 0. corners closer than the tolerance to an earlier corner are moved onto
//!    it (files on a millimetre grid often miss a shared corner by one
//!    step);
//! 1. corners repeated consecutively (and a ring's closing repeat of its
//!    first corner) are dropped;
//! 2. spikes are dropped: a corner where the ring turns back on itself
//!    within the tolerance (`a → b → c` with `c` on the way back to `a`);
//! 3. rings left with fewer than three distinct corners are dropped (a
//!    face whose outer ring goes, with its holes);
//! 4. T-junctions are resolved: an edge that only one ring uses is split
//!    at the corners of other open edges lying on it, within the tolerance;
//! 5. gaps are closed: the loops of edges still used by one ring only are
//!    filled with faces, each planar within the tolerance and simple in its
//!    plane (a loop that is not planar is cut along chords between its
//!    corners into pieces that are; the walls a row house shares with its
//!    neighbours, which Rotterdam's files leave out, are such loops). When
//!    some loop cannot be filled, or a piece would have the corners of a
//!    face already there (the loop round a lone sheet), none is.
//!
//! After the first step corners are one point when their coordinates are
//! equal; the tolerance (the reader's planarity tolerance, a modelling
//! parameter) decides which corners are welded, which corner lies on which
//! edge, which corner is a spike and which loop is planar.

use std::collections::{HashMap, HashSet};

use crate::geometry::vector::{cross, dot, norm, sub};
use crate::io::model::{Polygon3, ring_area_vector};
use crate::mesh::Point3;

/// What [`repair`] changed, as counts (all zero: nothing was changed).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
#[non_exhaustive]
pub struct Repairs {
    /// Corners moved onto an earlier corner closer than the tolerance.
    pub corners_welded: usize,
    /// Corners equal to the one before them in their ring, dropped.
    pub repeated_corners: usize,
    /// Corners where a ring turns back on itself, dropped.
    pub spikes: usize,
    /// Rings left with fewer than three distinct corners, dropped.
    pub rings_dropped: usize,
    /// Faces dropped with their outer ring.
    pub faces_dropped: usize,
    /// Corners inserted into edges at T-junctions.
    pub edges_split: usize,
    /// Open loops (gaps) closed.
    pub gaps_closed: usize,
    /// Faces added to close them.
    pub faces_added: usize,
    /// Faces cut where a face closing a gap overlaps a face of the file
    /// in its plane, facing the other way (the reader's last resort, when
    /// the closed model would overlap itself: a flap of wall); both count.
    pub faces_cut: usize,
}

impl Repairs {
    /// Nothing was changed.
    pub fn is_empty(&self) -> bool {
        *self == Repairs::default()
    }
}

impl std::fmt::Display for Repairs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut parts = Vec::new();
        let mut say = |n: usize, what: &str| {
            if n > 0 {
                parts.push(format!("{n} {what}"));
            }
        };
        say(self.corners_welded, "corners welded");
        say(self.repeated_corners, "repeated corners dropped");
        say(self.spikes, "spikes dropped");
        say(
            self.rings_dropped,
            "rings under three distinct corners dropped",
        );
        say(self.faces_dropped, "faces dropped with them");
        say(self.edges_split, "corners inserted at T-junctions");
        say(self.gaps_closed, "gaps closed");
        say(self.faces_added, "faces added to close them");
        say(self.faces_cut, "faces cut where they overlap");
        if parts.is_empty() {
            write!(f, "nothing repaired")
        } else {
            write!(f, "{}", parts.join(", "))
        }
    }
}

/// Longest loop [`repair`] fills (its search for chords is cubic in the
/// length).
const MAX_GAP: usize = 128;

/// The surfaces repaired (see the module documentation), with what was changed.
pub fn repair(polygons: Vec<Polygon3>, tolerance: f64) -> (Vec<Polygon3>, Repairs) {
    repair_with(polygons, tolerance, true)
}

/// As [`repair`], closing gaps (step 5) only when `close_gaps`.
pub fn repair_with(
    polygons: Vec<Polygon3>,
    tolerance: f64,
    close_gaps: bool,
) -> (Vec<Polygon3>, Repairs) {
    let mut repairs = Repairs::default();
    let mut welder = Welder::new(tolerance);
    let faces = numbered(&polygons, &mut welder);
    let points = welder.points;
    repairs.corners_welded = welder.welded;
    let mut kept = Vec::with_capacity(faces.len());
    for (rings, semantic) in faces {
        let mut out = Vec::with_capacity(rings.len());
        for (k, ring) in rings.into_iter().enumerate() {
            let ring = clean_ring(ring, &points, tolerance, &mut repairs);
            if distinct(&ring) >= 3 {
                out.push(ring);
            } else {
                repairs.rings_dropped += 1;
                if k == 0 {
                    repairs.faces_dropped += 1;
                    break;
                }
            }
        }
        if !out.is_empty() {
            kept.push((out, semantic));
        }
    }
    let mut faces = kept;
    split_t_junctions(&mut faces, &points, tolerance, &mut repairs);
    let added = if close_gaps {
        gap_faces(&faces, &points, tolerance)
    } else {
        None
    };
    if let Some(added) = added {
        repairs.gaps_closed = added.len();
        for pieces in added {
            repairs.faces_added += pieces.len();
            faces.extend(pieces.into_iter().map(|ring| (vec![ring], None)));
        }
    }
    (polygons_of(faces, &points), repairs)
}

/// Faces as rings of corner numbers (the welder's), with their semantics.
fn numbered(polygons: &[Polygon3], welder: &mut Welder) -> Faces {
    polygons
        .iter()
        .map(|polygon| {
            let rings = std::iter::once(&polygon.outer)
                .chain(&polygon.holes)
                .map(|ring| ring.iter().map(|&p| welder.id(p)).collect())
                .collect();
            (rings, polygon.semantic)
        })
        .collect()
}

/// Numbered faces as polygons of `points`.
fn polygons_of(faces: Faces, points: &[Point3]) -> Vec<Polygon3> {
    faces
        .into_iter()
        .map(|(rings, semantic)| {
            let mut rings = rings
                .into_iter()
                .map(|r| r.into_iter().map(|i| points[i]).collect::<Vec<_>>());
            Polygon3 {
                outer: rings.next().unwrap_or_default(),
                holes: rings.collect(),
                semantic,
            }
        })
        .collect()
}

/// `polygons` with every edge that a corner of another face lies on
/// (within `tolerance`) split there, and nothing else changed: how the
/// faces of parts whose shared walls were cut (`io/shared_walls.rs`)
/// are joined, which is not a repair of the file.
pub(super) fn join_t_junctions(polygons: Vec<Polygon3>, tolerance: f64) -> Vec<Polygon3> {
    let mut welder = Welder::new(0.0);
    let mut faces = numbered(&polygons, &mut welder);
    let points = welder.points;
    split_t_junctions(&mut faces, &points, tolerance, &mut Repairs::default());
    polygons_of(faces, &points)
}

/// Numbers corners: equal coordinates, or within the tolerance of an
/// earlier corner, get that corner's number.
struct Welder {
    tolerance: f64,
    points: Vec<Point3>,
    exact: HashMap<[u64; 3], usize>,
    /// Corners by cell of a grid of the tolerance's size.
    cells: HashMap<[i64; 3], Vec<usize>>,
    welded: usize,
}

impl Welder {
    fn new(tolerance: f64) -> Self {
        Welder {
            tolerance,
            points: Vec::new(),
            exact: HashMap::new(),
            cells: HashMap::new(),
            welded: 0,
        }
    }

    fn cell(&self, p: Point3) -> Option<[i64; 3]> {
        let c = p.map(|x| (x / self.tolerance).floor());
        c.iter()
            .all(|x| x.abs() < 1e15)
            .then(|| c.map(|x| x as i64))
    }

    fn id(&mut self, p: Point3) -> usize {
        let key = p.map(|c| (c + 0.0).to_bits());
        if let Some(&i) = self.exact.get(&key) {
            return i;
        }
        let cell = (self.tolerance > 0.0).then(|| self.cell(p)).flatten();
        if let Some(c) = cell {
            let mut near: Option<(f64, usize)> = None;
            for d in 0..27 {
                let at = [c[0] + d % 3 - 1, c[1] + (d / 3) % 3 - 1, c[2] + d / 9 - 1];
                for &i in self.cells.get(&at).into_iter().flatten() {
                    let gap = norm(sub(self.points[i], p));
                    if gap <= self.tolerance && near.is_none_or(|(g, _)| gap < g) {
                        near = Some((gap, i));
                    }
                }
            }
            if let Some((_, i)) = near {
                self.welded += 1;
                self.exact.insert(key, i);
                return i;
            }
        }
        let i = self.points.len();
        self.points.push(p);
        self.exact.insert(key, i);
        if let Some(c) = cell {
            self.cells.entry(c).or_default().push(i);
        }
        i
    }
}

fn distinct(ring: &[usize]) -> usize {
    ring.iter().collect::<HashSet<_>>().len()
}

/// `ring` without repeated corners and spikes, in linear time: corners go
/// onto a double-ended queue, a corner equal to the last is dropped, and
/// a corner the new one makes a spike of is taken off again (which may
/// make a spike of the one before, and so on); then the same around the
/// closing corner. It used to remove one spike per scan of the whole ring,
/// quadratic in the ring's length (a hostile ring of 2,000,000 corners
/// ran for minutes: issue 34).
fn clean_ring(
    mut ring: Vec<usize>,
    points: &[Point3],
    tolerance: f64,
    repairs: &mut Repairs,
) -> Vec<usize> {
    // The ring's closing repeats first (`a b a` is a repeat, not a spike).
    while ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
        repairs.repeated_corners += 1;
    }
    let spike = |a: usize, b: usize, c: usize| is_spike(points[a], points[b], points[c], tolerance);
    let mut out: std::collections::VecDeque<usize> =
        std::collections::VecDeque::with_capacity(ring.len());
    for v in ring {
        if out.back() == Some(&v) {
            repairs.repeated_corners += 1;
            continue;
        }
        out.push_back(v);
        while out.len() >= 3 {
            let n = out.len();
            if !spike(out[n - 3], out[n - 2], out[n - 1]) {
                break;
            }
            out.remove(n - 2);
            repairs.spikes += 1;
            if out[n - 3] == out[n - 2] {
                out.pop_back();
                repairs.repeated_corners += 1;
            }
        }
    }
    loop {
        let n = out.len();
        if n > 1 && out.front() == out.back() {
            out.pop_back();
            repairs.repeated_corners += 1;
        } else if n >= 3 && spike(out[n - 2], out[n - 1], out[0]) {
            out.pop_back();
            repairs.spikes += 1;
        } else if n >= 3 && spike(out[n - 1], out[0], out[1]) {
            out.pop_front();
            repairs.spikes += 1;
        } else {
            return out.into();
        }
    }
}

/// The ring `a → b → c` turns back at `b` and the three corners lie on a
/// line within `tolerance` (`a = c` included).
fn is_spike(a: Point3, b: Point3, c: Point3, tolerance: f64) -> bool {
    let (u, v) = (sub(b, a), sub(c, b));
    if dot(u, v) >= 0.0 {
        return false;
    }
    let longer = norm(u).max(norm(v));
    norm(cross(u, v)) <= tolerance * longer
}

type Faces = Vec<(Vec<Vec<usize>>, Option<crate::io::model::Semantic>)>;

/// Undirected edges and how many rings use each.
fn edge_counts(faces: &Faces) -> HashMap<(usize, usize), usize> {
    let mut count = HashMap::new();
    for (rings, _) in faces {
        for ring in rings {
            for k in 0..ring.len() {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
    }
    count
}

/// Inserts into every open edge the corners of open edges lying on it
/// (strictly between its ends, within `tolerance` of it), until no more do.
fn split_t_junctions(faces: &mut Faces, points: &[Point3], tolerance: f64, repairs: &mut Repairs) {
    for _ in 0..points.len().max(1) {
        let count = edge_counts(faces);
        let open: HashSet<(usize, usize)> = count
            .iter()
            .filter(|&(_, &n)| n == 1)
            .map(|(&e, _)| e)
            .collect();
        let mut ends: Vec<usize> = open.iter().flat_map(|&(a, b)| [a, b]).collect();
        ends.sort_unstable();
        ends.dedup();
        let mut inserted = 0;
        for (rings, _) in faces.iter_mut() {
            for ring in rings.iter_mut() {
                let mut out = Vec::with_capacity(ring.len());
                for k in 0..ring.len() {
                    let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                    out.push(a);
                    if !open.contains(&(a.min(b), a.max(b))) {
                        continue;
                    }
                    let mut on: Vec<(f64, usize)> = ends
                        .iter()
                        .filter(|v| !ring.contains(v))
                        .filter_map(|&v| {
                            on_segment(points[a], points[b], points[v], tolerance).map(|t| (t, v))
                        })
                        .collect();
                    on.sort_by(|x, y| x.0.total_cmp(&y.0));
                    inserted += on.len();
                    out.extend(on.into_iter().map(|(_, v)| v));
                }
                *ring = out;
            }
        }
        if inserted == 0 {
            return;
        }
        repairs.edges_split += inserted;
    }
}

/// Where `p` lies along `a → b` (strictly inside), when it is within
/// `tolerance` of the segment.
fn on_segment(a: Point3, b: Point3, p: Point3, tolerance: f64) -> Option<f64> {
    let d = sub(b, a);
    let length2 = dot(d, d);
    if length2 == 0.0 {
        return None;
    }
    let t = dot(sub(p, a), d) / length2;
    if t <= 0.0 || t >= 1.0 {
        return None;
    }
    let foot = [0, 1, 2].map(|k| a[k] + t * d[k]);
    (norm(sub(p, foot)) <= tolerance).then_some(t)
}

/// The faces that close every loop of open edges, one list per loop, or
/// `None` when there is no loop, an edge has more than two rings, the open
/// edges do not chain into loops, or some loop cannot be filled.
fn gap_faces(faces: &Faces, points: &[Point3], tolerance: f64) -> Option<Vec<Vec<Vec<usize>>>> {
    let count = edge_counts(faces);
    if count.values().any(|&n| n > 2) {
        return None;
    }
    // The open edges, reversed: the direction a face closing the gap uses them in.
    let mut next: HashMap<usize, Vec<usize>> = HashMap::new();
    let mut open = 0;
    for (rings, _) in faces {
        for ring in rings {
            for k in 0..ring.len() {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                if count[&(a.min(b), a.max(b))] == 1 {
                    next.entry(b).or_default().push(a);
                    open += 1;
                }
            }
        }
    }
    if open == 0 {
        return None;
    }
    let mut starts: Vec<usize> = next.keys().copied().collect();
    starts.sort_unstable();
    let mut loops = Vec::new();
    for start in starts {
        while let Some(mut at) = next.get_mut(&start).and_then(Vec::pop) {
            let mut gap = vec![start];
            while at != start {
                gap.push(at);
                if gap.len() > open {
                    return None;
                }
                at = next.get_mut(&at).and_then(Vec::pop)?;
            }
            loops.push(gap);
        }
    }
    let existing: HashSet<(usize, usize)> = count.keys().copied().collect();
    // A loop round a face's own corners (a lone sheet, or two faces
    // apart) would be filled by that face again, back to back.
    let corner_set = |ring: &[usize]| {
        let mut set = ring.to_vec();
        set.sort_unstable();
        set.dedup();
        set
    };
    let faces_corners: HashSet<Vec<usize>> = faces
        .iter()
        .map(|(rings, _)| corner_set(&rings[0]))
        .collect();
    let pieces: Option<Vec<Vec<Vec<usize>>>> = loops
        .iter()
        .map(|gap| {
            (gap.len() <= MAX_GAP)
                .then(|| fill(gap, points, tolerance, &existing, 0))
                .flatten()
        })
        .collect();
    let pieces = pieces?;
    let doubled = pieces
        .iter()
        .flatten()
        .any(|piece| faces_corners.contains(&corner_set(piece)));
    (!doubled).then_some(pieces)
}

/// Planar simple pieces that fill the loop `gap`, cut along chords that
/// are not edges already.
fn fill(
    gap: &[usize],
    points: &[Point3],
    tolerance: f64,
    existing: &HashSet<(usize, usize)>,
    depth: usize,
) -> Option<Vec<Vec<usize>>> {
    let n = gap.len();
    if n < 3 || distinct(gap) != n {
        return None;
    }
    let deviation = |ring: &[usize]| planar_deviation(ring, points);
    if deviation(gap) <= tolerance && simple(gap, points) {
        return Some(vec![gap.to_vec()]);
    }
    if depth >= 8 {
        return None;
    }
    // The chord whose two sides are the least far from planar.
    let mut best: Option<(f64, usize, usize)> = None;
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (a, b) = (gap[i], gap[j]);
            if existing.contains(&(a.min(b), a.max(b))) {
                continue;
            }
            let (one, two) = halves(gap, i, j);
            let worst = deviation(&one).max(deviation(&two));
            if best.is_none_or(|(w, _, _)| worst < w) {
                best = Some((worst, i, j));
            }
        }
    }
    let (_, i, j) = best?;
    let (one, two) = halves(gap, i, j);
    let mut pieces = fill(&one, points, tolerance, existing, depth + 1)?;
    pieces.extend(fill(&two, points, tolerance, existing, depth + 1)?);
    Some(pieces)
}

/// The two loops the chord `gap[i]`–`gap[j]` (`i < j`) cuts `gap` into.
fn halves(gap: &[usize], i: usize, j: usize) -> (Vec<usize>, Vec<usize>) {
    let one = gap[i..=j].to_vec();
    let two = gap[j..].iter().chain(&gap[..=i]).copied().collect();
    (one, two)
}

/// Largest distance of the ring's corners from its plane (Newell normal
/// through the centroid); infinite for a ring without area.
fn planar_deviation(ring: &[usize], points: &[Point3]) -> f64 {
    let pts: Vec<Point3> = ring.iter().map(|&i| points[i]).collect();
    let normal = ring_area_vector(&pts);
    let length = norm(normal);
    if length == 0.0 {
        return f64::INFINITY;
    }
    let n = normal.map(|c| c / length);
    let centre = centroid(&pts);
    pts.iter()
        .map(|&p| dot(sub(p, centre), n).abs())
        .fold(0.0, f64::max)
}

fn centroid(pts: &[Point3]) -> Point3 {
    let mut c = [0.0; 3];
    for p in pts {
        for k in 0..3 {
            c[k] += p[k];
        }
    }
    c.map(|x| x / pts.len() as f64)
}

/// The ring, seen along its normal's largest axis, has no two edges that
/// meet other than consecutive ones at their common corner.
fn simple(ring: &[usize], points: &[Point3]) -> bool {
    let pts: Vec<Point3> = ring.iter().map(|&i| points[i]).collect();
    let normal = ring_area_vector(&pts);
    let axis = (0..3)
        .max_by(|&a, &b| normal[a].abs().total_cmp(&normal[b].abs()))
        .unwrap_or(2);
    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
    let flat: Vec<robust::Coord<f64>> = pts
        .iter()
        .map(|p| robust::Coord { x: p[u], y: p[v] })
        .collect();
    let n = flat.len();
    for i in 0..n {
        for j in i + 1..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let (a, b) = (flat[i], flat[(i + 1) % n]);
            let (c, d) = (flat[j], flat[(j + 1) % n]);
            if adjacent {
                // Consecutive edges may only share their corner: not fold back along each other.
                let (p, q, r) = if j == i + 1 { (a, b, d) } else { (c, d, b) };
                if robust::orient2d(p, q, r) == 0.0 && folds_back(p, q, r) {
                    return false;
                }
            } else if segments_meet(a, b, c, d) {
                return false;
            }
        }
    }
    true
}

/// Collinear `p → q → r` turns back at `q`.
fn folds_back(p: robust::Coord<f64>, q: robust::Coord<f64>, r: robust::Coord<f64>) -> bool {
    (q.x - p.x) * (r.x - q.x) + (q.y - p.y) * (r.y - q.y) < 0.0
}

/// The closed segments `ab` and `cd` have a point in common.
fn segments_meet(
    a: robust::Coord<f64>,
    b: robust::Coord<f64>,
    c: robust::Coord<f64>,
    d: robust::Coord<f64>,
) -> bool {
    let o = robust::orient2d;
    let (d1, d2, d3, d4) = (o(a, b, c), o(a, b, d), o(c, d, a), o(c, d, b));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let within = |p: robust::Coord<f64>, q: robust::Coord<f64>, r: robust::Coord<f64>| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    (d1 == 0.0 && within(a, b, c))
        || (d2 == 0.0 && within(a, b, d))
        || (d3 == 0.0 && within(c, d, a))
        || (d4 == 0.0 && within(c, d, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The faces of the unit cube, each as its own polygon.
    fn cube() -> Vec<Polygon3> {
        let q = |c: [[f64; 3]; 4]| Polygon3::new(c.to_vec());
        vec![
            q([[0., 0., 0.], [0., 1., 0.], [1., 1., 0.], [1., 0., 0.]]),
            q([[0., 0., 1.], [1., 0., 1.], [1., 1., 1.], [0., 1., 1.]]),
            q([[0., 0., 0.], [1., 0., 0.], [1., 0., 1.], [0., 0., 1.]]),
            q([[1., 0., 0.], [1., 1., 0.], [1., 1., 1.], [1., 0., 1.]]),
            q([[1., 1., 0.], [0., 1., 0.], [0., 1., 1.], [1., 1., 1.]]),
            q([[0., 1., 0.], [0., 0., 0.], [0., 0., 1.], [0., 1., 1.]]),
        ]
    }

    fn closed(polygons: &[Polygon3]) -> bool {
        crate::io::model::PolygonalModel::from_polygons(polygons, 1e-9).is_ok()
    }

    #[test]
    fn a_closed_model_is_left_as_it_is() {
        let (out, repairs) = repair(cube(), 0.01);
        assert!(repairs.is_empty(), "{repairs}");
        assert_eq!(out, cube());
    }

    #[test]
    fn repeated_corners_spikes_and_degenerate_rings_go() {
        let mut faces = cube();
        // A repeated corner, the closing repeat, and a spike out of the top face.
        let top = &mut faces[1].outer;
        top.insert(1, top[1]);
        top.push(top[0]);
        top.insert(3, [1.0, 0.5, 1.0]);
        top.insert(4, [1.5, 0.5, 1.0]);
        top.insert(5, [1.0, 0.5, 1.0]);
        faces.push(Polygon3::new(vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
        ]));
        assert!(!closed(&faces));
        let (out, repairs) = repair(faces, 0.01);
        // Two on the top, one after the spike goes, one closing the degenerate face.
        assert_eq!(repairs.repeated_corners, 4, "{repairs}");
        assert_eq!(repairs.spikes, 1, "{repairs}");
        assert_eq!((repairs.rings_dropped, repairs.faces_dropped), (1, 1));
        // The spike's foot stays on the top face's edge: a T-junction now.
        assert_eq!(repairs.edges_split, 1, "{repairs}");
        assert!(closed(&out), "{repairs}");
    }

    /// A top face whose ring goes back and forth along one edge 100,000
    /// times before closing: every spike goes, in one pass (the scan per
    /// spike was quadratic), and the model closes.
    #[test]
    fn a_ring_of_many_spikes_is_cleaned_in_one_pass() {
        let mut faces = cube();
        let top = faces[1].outer.clone();
        let mut ring = Vec::new();
        for _ in 0..50_000 {
            ring.extend([top[0], top[1]]);
        }
        ring.extend([top[2], top[3]]);
        faces[1].outer = ring;
        let (out, repairs) = repair(faces, 0.01);
        assert_eq!(out, cube(), "{repairs}");
        assert_eq!(
            repairs.spikes + repairs.repeated_corners,
            99_998,
            "{repairs}"
        );
    }

    #[test]
    fn t_junctions_split_the_long_edge() {
        // The top is two squares side by side; the wall below their shared
        // edge's end is one face with a straight edge across both.
        let mut faces = cube();
        faces[1] = Polygon3::new(vec![
            [0., 0., 1.],
            [0.5, 0., 1.],
            [0.5, 1., 1.],
            [0., 1., 1.],
        ]);
        faces.push(Polygon3::new(vec![
            [0.5, 0., 1.],
            [1., 0., 1.],
            [1., 1., 1.],
            [0.5, 1., 1.],
        ]));
        assert!(!closed(&faces));
        let (out, repairs) = repair(faces, 0.01);
        assert_eq!(repairs.edges_split, 2, "{repairs}");
        assert_eq!(repairs.faces_added, 0);
        assert!(closed(&out), "{repairs}");
    }

    #[test]
    fn a_missing_face_is_filled_and_a_bent_gap_in_planar_pieces() {
        let mut faces = cube();
        faces.remove(3);
        let (out, repairs) = repair(faces, 0.01);
        assert_eq!((repairs.gaps_closed, repairs.faces_added), (1, 1));
        assert!(closed(&out));
        // An L-shaped prism missing both faces of its bent wall: the gap is
        // one loop of 6 corners, not planar, filled with two rectangles.
        let l = [[0., 0.], [2., 0.], [2., 1.], [1., 1.], [1., 2.], [0., 2.]];
        let mut faces = vec![
            Polygon3::new(l.iter().rev().map(|p| [p[0], p[1], 0.0]).collect()),
            Polygon3::new(l.iter().map(|p| [p[0], p[1], 1.0]).collect()),
        ];
        for k in 0..6 {
            let (p, q) = (l[k], l[(k + 1) % 6]);
            if k == 2 || k == 3 {
                continue;
            }
            faces.push(Polygon3::new(vec![
                [p[0], p[1], 0.0],
                [q[0], q[1], 0.0],
                [q[0], q[1], 1.0],
                [p[0], p[1], 1.0],
            ]));
        }
        let (out, repairs) = repair(faces, 0.01);
        assert_eq!(
            (repairs.gaps_closed, repairs.faces_added),
            (1, 2),
            "{repairs}"
        );
        let model = crate::io::model::PolygonalModel::from_polygons(&out, 1e-9).unwrap();
        assert!((model.volume() - 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_lone_sheet_is_not_closed_by_itself() {
        let top = cube().swap_remove(1);
        let (out, repairs) = repair(vec![top.clone(), cube()[0].clone()], 0.01);
        assert!(repairs.is_empty(), "{repairs}");
        assert_eq!(out.len(), 2);
    }

    #[test]
    fn a_skew_gap_takes_triangles_and_open_edges_that_do_not_chain_stay_open() {
        // The cube's top removed and one of its corners lifted: the walls
        // at that corner are skew, and so is the loop round the top.
        let mut faces = cube();
        faces.remove(1);
        let lifted = |faces: &mut Vec<Polygon3>| {
            for f in faces {
                for p in &mut f.outer {
                    if *p == [1.0, 1.0, 1.0] {
                        *p = [1.0, 1.0, 1.5];
                    }
                }
            }
        };
        let mut skew = faces.clone();
        lifted(&mut skew);
        let (out, repairs) = repair(skew, 0.01);
        assert_eq!(
            (repairs.gaps_closed, repairs.faces_added),
            (1, 2),
            "{repairs}"
        );
        assert!(out[out.len() - 2..].iter().all(|p| p.outer.len() == 3));
        // A wall turned over: the top's open edges no longer make a loop.
        faces[1].outer.reverse();
        let (_, repairs) = repair(faces, 0.01);
        assert_eq!(repairs.gaps_closed, 0, "{repairs}");
    }
}
