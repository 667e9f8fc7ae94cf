//! Construction of the scaffold, in numbered steps (see the module docs).

use std::cmp::Ordering;
use std::collections::BTreeSet;

use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

use super::*;
use rayon::iter::{IndexedParallelIterator, IntoParallelIterator};

use crate::exact::filter::{Bounded, bounded3, decide, par_counted};
use crate::exact::{ApproxPlane, BoxSide, ExactBox, Sign, triple_point};
use crate::geometry::boxes::enlarged_box;

/// Builds the scaffold of lines of `input`, for [`Extent::Box`] and
/// [`Extent::Vertices`]. The local extent's scaffold comes with its
/// candidates from the partition: build either with
/// [`build_candidates`](crate::candidates::build_candidates).
///
/// # Errors
/// [`ScaffoldError`] for a degenerate box, a bad margin, an adjacency
/// pair naming a missing plane or [`Extent::Local`].
pub fn build_scaffold<N: Number>(
    input: &ScaffoldInput<N>,
    params: &ScaffoldParams,
) -> Result<Scaffold<N>, ScaffoldError> {
    build_scaffold_within(input, params, None)
}

/// As [`build_scaffold`], giving up with [`ScaffoldError::TimeLimit`] once
/// `deadline` has passed (checked before each line and each plane's
/// cross-splits).
///
/// # Errors
/// As [`build_scaffold`], and [`ScaffoldError::TimeLimit`].
pub fn build_scaffold_within<N: Number>(
    input: &ScaffoldInput<N>,
    params: &ScaffoldParams,
    deadline: Option<std::time::Instant>,
) -> Result<Scaffold<N>, ScaffoldError> {
    let check = || match deadline {
        Some(d) if std::time::Instant::now() >= d => Err(ScaffoldError::TimeLimit),
        _ => Ok(()),
    };
    if params.extent == Extent::Local {
        return Err(ScaffoldError::NoLines);
    }
    validate(input, params)?;
    // 1. The enlarged box and all planes.
    let bounding_box = enlarged_box(input.bounding_box, params.box_margin);
    let exact_box = ExactBox::from_f64(bounding_box[0], bounding_box[1])
        .ok_or(ScaffoldError::BadBox(bounding_box))?;
    let mut builder = Builder::new(input, bounding_box, exact_box);
    // 2. Lines of the chosen plane pairs (constructed in parallel),
    // coincident lines merged in the pairs' order.
    let pairs = plane_pairs(input, params);
    let lines: Vec<Option<Line<N>>> = par_counted(&pairs, |&[a, b]| {
        check()?;
        Ok(Line::of(
            &builder.planes[a.index()],
            &builder.planes[b.index()],
        ))
    })
    .into_iter()
    .collect::<Result<_, ScaffoldError>>()?;
    for (&[a, b], line) in pairs.iter().zip(lines) {
        if let Some(line) = line {
            builder.add_line(a, b, line);
        }
    }
    builder.complete_line_planes();
    // 3. The 3-clique vertices inside the box, and every line's extent.
    let cliques = builder.clique_vertices(&input.adjacency);
    match params.extent {
        Extent::Box => builder.box_extents(),
        Extent::Vertices => builder.vertex_extents(&cliques),
        Extent::Local => unreachable!("refused above: the partition builds its own scaffold"),
    }
    // 4. Cross-splits, one pass over each region plane: the crossings
    // found in parallel, their vertices made in the planes' order.
    let crossings: Vec<Vec<Crossing>> = par_counted(0..input.planes.len(), |a| {
        check()?;
        Ok(builder.cross_splits(PlaneId(a as u32)))
    })
    .into_iter()
    .collect::<Result<_, ScaffoldError>>()?;
    let crossings: Vec<Crossing> = crossings.into_iter().flatten().collect();
    builder.vertices_of(&crossings);
    // 5. Edges between consecutive vertices of each line.
    Ok(builder.finish())
}

pub(crate) fn validate<N: Number>(
    input: &ScaffoldInput<N>,
    params: &ScaffoldParams,
) -> Result<(), ScaffoldError> {
    if !(params.box_margin.is_finite() && params.box_margin > 0.0) {
        return Err(ScaffoldError::BadMargin(params.box_margin));
    }
    let [min, max] = input.bounding_box;
    if !(0..3).all(|i| min[i].is_finite() && max[i].is_finite() && min[i] <= max[i]) || min == max {
        return Err(ScaffoldError::BadBox(input.bounding_box));
    }
    let n = input.planes.len();
    match input.adjacency.iter().flatten().find(|p| p.index() >= n) {
        Some(p) => Err(ScaffoldError::UnknownPlane(p.0, n)),
        None => Ok(()),
    }
}

fn plane_pairs<N: Number>(input: &ScaffoldInput<N>, params: &ScaffoldParams) -> Vec<[PlaneId; 2]> {
    let n = input.planes.len() as u32;
    let mut pairs: BTreeSet<[PlaneId; 2]> = match params.lines {
        LineSet::Graph => input
            .adjacency
            .iter()
            .filter(|[a, b]| a != b)
            .map(|&[a, b]| [a.min(b), a.max(b)])
            .collect(),
        LineSet::All => (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| [PlaneId(a), PlaneId(b)]))
            .collect(),
    };
    if params.extent == Extent::Box {
        // The box's trace on every region plane bounds its faces.
        pairs.extend((0..n).flat_map(|a| (n..n + 6).map(move |f| [PlaneId(a), PlaneId(f)])));
    }
    pairs.into_iter().collect()
}

/// A crossing found by the cross-splits: three planes meeting in one
/// point, and the planes known to hold it.
type Crossing = ([PlaneId; 3], Vec<PlaneId>);

struct Builder<N> {
    planes: Vec<ExactPlane<N>>,
    /// Each plane rounded, for the filters.
    approx_planes: Vec<ApproxPlane>,
    kinds: Vec<PlaneKind>,
    regions: usize,
    bounding_box: [[f64; 3]; 2],
    exact_box: ExactBox<N>,
    vertices: Vec<ScaffoldVertex<N>>,
    vertex_ids: HashMap<ExactPoint<N>, PointId>,
    /// Every triple of planes through a vertex (ascending), so that a
    /// crossing found again from other lines is not constructed again.
    vertex_of_triple: HashMap<[PlaneId; 3], PointId>,
    /// `parallel[a][b]`: whether planes a and b have parallel normals.
    parallel: Vec<Vec<bool>>,
    lines: Vec<ScaffoldLine<N>>,
    /// Each line's direction rounded, with bounds.
    directions: Vec<[Bounded; 3]>,
    /// The lines through each line's point ([`Line`]'s: where it crosses
    /// a coordinate plane, which depends on the line only), so that
    /// coincident lines from different pairs are found as one.
    line_ids: HashMap<ExactPoint<N>, Vec<LineId>>,
    /// The line of each pair of planes that are not parallel and have
    /// one (ascending pairs).
    line_of_pair: HashMap<[PlaneId; 2], LineId>,
    lines_of_plane: Vec<Vec<LineId>>,
}

impl<N: Number> Builder<N> {
    fn new(input: &ScaffoldInput<N>, bounding_box: [[f64; 3]; 2], exact_box: ExactBox<N>) -> Self {
        let mut planes = input.planes.clone();
        planes.extend(exact_box.planes());
        let mut kinds: Vec<PlaneKind> = (0..input.planes.len() as u32)
            .map(PlaneKind::Region)
            .collect();
        kinds.extend((0..6u8).map(|f| PlaneKind::Box {
            axis: f / 2,
            upper: f % 2 == 1,
        }));
        let lines_of_plane = vec![Vec::new(); planes.len()];
        let approx_planes: Vec<ApproxPlane> = planes.iter().map(ApproxPlane::of).collect();
        let parallel = planes
            .iter()
            .zip(&approx_planes)
            .map(|(p, ap)| {
                planes
                    .iter()
                    .zip(&approx_planes)
                    .map(|(q, aq)| p.parallel_filtered(ap, q, aq))
                    .collect()
            })
            .collect();
        Builder {
            approx_planes,
            planes,
            kinds,
            regions: input.planes.len(),
            bounding_box,
            exact_box,
            vertices: Vec::new(),
            vertex_ids: HashMap::default(),
            vertex_of_triple: HashMap::default(),
            parallel,
            lines: Vec::new(),
            directions: Vec::new(),
            line_ids: HashMap::default(),
            line_of_pair: HashMap::default(),
            lines_of_plane,
        }
    }

    /// Adds `line`, the line of planes `a` and `b`, or records `a` and `b`
    /// on the line it coincides with (the same point, parallel directions).
    fn add_line(&mut self, a: PlaneId, b: PlaneId, line: Line<N>) {
        let through = self.line_ids.entry(line.point().clone()).or_default();
        let found = through.iter().copied().find(|l| {
            crate::exact::cross(self.lines[l.index()].line.direction(), line.direction())
                .iter()
                .all(Number::is_zero)
        });
        let id = found.unwrap_or_else(|| {
            self.directions.push(bounded3(line.direction()));
            self.lines.push(ScaffoldLine {
                line,
                planes: Vec::new(),
                extent: None,
            });
            let id = LineId(self.lines.len() as u32 - 1);
            through.push(id);
            id
        });
        let planes = &mut self.lines[id.index()].planes;
        for p in [a, b] {
            if !planes.contains(&p) {
                planes.push(p);
            }
        }
    }

    /// Records on every line each plane that contains it, beyond the pairs
    /// that made it (the lines in parallel), and the line of every pair of
    /// its planes.
    fn complete_line_planes(&mut self) {
        let (planes, approx_planes) = (&self.planes, &self.approx_planes);
        par_counted(&mut self.lines, |line| {
            let beyond = line
                .line
                .point()
                .coords
                .iter()
                .zip(line.line.direction())
                .map(|(p, d)| p.add(d))
                .collect::<Vec<_>>();
            let second = ExactPoint {
                coords: [beyond[0].clone(), beyond[1].clone(), beyond[2].clone()],
            };
            let [first, second] = [line.line.point(), &second].map(|p| (p, p.to_f64()));
            // The pairs that made the line contain it; the rest are tested.
            let known = std::mem::take(&mut line.planes);
            line.planes = (0..planes.len() as u32)
                .map(PlaneId)
                .filter(|p| {
                    let (plane, approx) = (&planes[p.index()], &approx_planes[p.index()]);
                    known.contains(p)
                        || (plane.contains_filtered(approx, first.0, first.1)
                            && plane.contains_filtered(approx, second.0, second.1))
                })
                .collect();
        });
        for (l, line) in self.lines.iter().enumerate() {
            for (i, &p) in line.planes.iter().enumerate() {
                self.lines_of_plane[p.index()].push(LineId(l as u32));
                // Coincident planes (either sense) share many lines, and
                // make none of their own.
                for &q in &line.planes[i + 1..] {
                    if !self.parallel[p.index()][q.index()] {
                        self.line_of_pair.insert([p, q], LineId(l as u32));
                    }
                }
            }
        }
    }

    /// The vertex at `point`, added with every plane through it if new;
    /// `known` are planes it was constructed on (not tested again).
    fn vertex(&mut self, point: ExactPoint<N>, known: &[PlaneId]) -> PointId {
        if let Some(&id) = self.vertex_ids.get(&point) {
            return id;
        }
        let approx = point.to_f64();
        let planes = self.planes_through(&point, approx, known);
        self.insert_vertex(point, approx, planes)
    }

    /// Every plane through `point` (rounded: `approx`); `known` hold it.
    fn planes_through(
        &self,
        point: &ExactPoint<N>,
        approx: [f64; 3],
        known: &[PlaneId],
    ) -> Vec<PlaneId> {
        (0..self.planes.len() as u32)
            .map(PlaneId)
            .filter(|p| {
                known.contains(p)
                    || self.planes[p.index()].contains_filtered(
                        &self.approx_planes[p.index()],
                        point,
                        approx,
                    )
            })
            .collect()
    }

    /// The vertex at `point`, added with `planes` (every plane through
    /// it) if it is new.
    fn insert_vertex(
        &mut self,
        point: ExactPoint<N>,
        approx: [f64; 3],
        planes: Vec<PlaneId>,
    ) -> PointId {
        if let Some(&id) = self.vertex_ids.get(&point) {
            return id;
        }
        let id = PointId(self.vertices.len() as u32);
        self.vertex_ids.insert(point.clone(), id);
        for (i, &p) in planes.iter().enumerate() {
            for (j, &q) in planes.iter().enumerate().skip(i + 1) {
                for &r in &planes[j + 1..] {
                    self.vertex_of_triple.insert([p, q, r], id);
                }
            }
        }
        self.vertices.push(ScaffoldVertex {
            point,
            rounded: approx,
            planes,
        });
        id
    }

    /// The vertex of each request, in order: where its three planes meet
    /// (they must meet in one point), with the planes known to hold it.
    /// A point is constructed only when no vertex lies on all three planes
    /// (a vertex records every plane through it, so it is the point of
    /// each triple of them), and the points not yet known are constructed
    /// (and their planes found) in parallel before the vertices are added
    /// in the requests' order: the vertices and their numbering do not
    /// depend on the threads. A point of four or more planes that is new
    /// may be constructed once per triple of them.
    fn vertices_of(&mut self, requests: &[Crossing]) -> Vec<PointId> {
        let mut wanted = HashSet::default();
        let new: Vec<&Crossing> = requests
            .iter()
            .filter(|(triple, _)| {
                let key = sorted(*triple);
                !self.vertex_of_triple.contains_key(&key) && wanted.insert(key)
            })
            .collect();
        let made = par_counted(new, |(triple, known)| {
            let [a, b, c] = triple.map(|p| &self.planes[p.index()]);
            let point = triple_point(a, b, c).expect("three planes meeting in a point");
            let approx = point.to_f64();
            let planes = self.planes_through(&point, approx, known);
            (sorted(*triple), (point, approx, planes))
        });
        let mut made: HashMap<[PlaneId; 3], _> = made.into_iter().collect();
        requests
            .iter()
            .map(|(triple, _)| {
                let key = sorted(*triple);
                if let Some(&id) = self.vertex_of_triple.get(&key) {
                    return id;
                }
                let (point, approx, planes) = made.remove(&key).expect("constructed above");
                self.insert_vertex(point, approx, planes)
            })
            .collect()
    }

    /// Two planes of line `l` that are not parallel (those that made it).
    fn pair_of(&self, l: usize) -> [PlaneId; 2] {
        let planes = &self.lines[l].planes;
        planes
            .iter()
            .enumerate()
            .find_map(|(i, &a)| {
                planes[i + 1..]
                    .iter()
                    .find(|b| !self.parallel[a.index()][b.index()])
                    .map(|&b| [a, b])
            })
            .expect("a line lies on two planes that are not parallel")
    }

    /// The lines through vertex `v`: those of the pairs of its planes.
    fn lines_through(&self, v: PointId) -> Vec<LineId> {
        let planes = &self.vertices[v.index()].planes;
        let mut lines: Vec<LineId> = planes
            .iter()
            .enumerate()
            .flat_map(|(i, &p)| {
                planes[i + 1..]
                    .iter()
                    .filter_map(move |&q| self.line_of_pair.get(&[p, q]).copied())
            })
            .collect();
        lines.sort_unstable();
        lines.dedup();
        lines
    }

    fn inside_box(&self, p: &ExactPoint<N>) -> bool {
        self.exact_box.classify(p) != BoxSide::Outside
    }

    /// The points of the graph's 3-cliques that lie inside or on the box.
    fn clique_vertices(&mut self, adjacency: &[[PlaneId; 2]]) -> Vec<PointId> {
        let mut neighbours = vec![BTreeSet::new(); self.regions];
        for &[a, b] in adjacency {
            if a != b {
                neighbours[a.index()].insert(b);
                neighbours[b.index()].insert(a);
            }
        }
        let mut found = Vec::new();
        for a in 0..self.regions {
            for &b in neighbours[a].range(PlaneId(a as u32 + 1)..) {
                for &c in neighbours[b.index()].range(PlaneId(b.0 + 1)..) {
                    if !neighbours[a].contains(&c) {
                        continue;
                    }
                    let [p, q, r] = [a, b.index(), c.index()].map(|i| &self.planes[i]);
                    if let Some(point) = triple_point(p, q, r).filter(|x| self.inside_box(x)) {
                        found.push(self.vertex(point, &[PlaneId(a as u32), b, c]));
                    }
                }
            }
        }
        found
    }

    /// Box extent: every line between its first and last box crossing.
    ///
    /// Only those two crossings are constructed: along `x(t) = x₀ + t·d`,
    /// the line enters the box at the largest parameter of the faces it
    /// enters by and leaves at the smallest of those it leaves by (the box
    /// planes are axis-aligned, so each parameter is `(bound − x₀[axis]) /
    /// d[axis]`); a line parallel to an axis and outside its slab misses
    /// the box, and one that only touches it gets no extent.
    fn box_extents(&mut self) {
        // The faces by which each line enters and leaves (in parallel).
        let faces = par_counted(0..self.lines.len(), |l| self.box_faces(l));
        let mut lines = Vec::new();
        let mut requests = Vec::new();
        for (l, faces) in faces.into_iter().enumerate() {
            let Some(faces) = faces else { continue };
            // Two planes that make the line, and each face.
            let [a, b] = self.pair_of(l);
            for face in faces {
                let mut known = self.lines[l].planes.clone();
                known.push(face);
                requests.push(([a, b, face], known));
            }
            lines.push(l);
        }
        let ends = self.vertices_of(&requests);
        for (l, ends) in lines.into_iter().zip(ends.chunks(2)) {
            self.lines[l].extent = Some([ends[0], ends[1]]);
        }
    }

    /// The box planes by which line `l` enters and leaves the box; None
    /// when it misses the box or only touches it.
    fn box_faces(&self, l: usize) -> Option<[PlaneId; 2]> {
        let line = &self.lines[l].line;
        let (d, origin) = (line.direction(), &line.point().coords);
        let (rounded_d, rounded_origin) = (&self.directions[l], origin.each_ref().map(N::to_f64));
        // Along x(t) = x₀ + t·d, the line meets the face `bound` of `axis`
        // at t = (bound − x₀[axis]) / d[axis]; `Less` when the first
        // crossing comes first (filtered: the difference of two such
        // parameters has the sign of (B_a − x₀_a)·d_b − (B_b − x₀_b)·d_a
        // times those of d_a and d_b).
        let cmp_t = |(a, bound_a): (usize, usize), (b, bound_b): (usize, usize)| {
            let exact_bound = |axis: usize, side: usize| {
                if side == 0 {
                    &self.exact_box.min[axis]
                } else {
                    &self.exact_box.max[axis]
                }
            };
            let rounded_bound =
                |axis: usize, side: usize| Bounded::exact(self.bounding_box[side][axis]);
            let difference = decide(
                || {
                    let offset = |axis: usize, side: usize| {
                        rounded_bound(axis, side) - Bounded::rounded(rounded_origin[axis])
                    };
                    (offset(a, bound_a) * rounded_d[b] - offset(b, bound_b) * rounded_d[a]).sign()
                },
                || {
                    let offset =
                        |axis: usize, side: usize| exact_bound(axis, side).sub(&origin[axis]);
                    Sign::of(
                        offset(a, bound_a)
                            .mul(&d[b])
                            .cmp(&offset(b, bound_b).mul(&d[a])),
                    )
                },
            );
            let flip = (d[a].sign() == Sign::Negative) != (d[b].sign() == Sign::Negative);
            let ordering = match difference {
                Sign::Negative => Ordering::Less,
                Sign::Zero => Ordering::Equal,
                Sign::Positive => Ordering::Greater,
            };
            if flip { ordering.reverse() } else { ordering }
        };
        // (axis, 0 for the lower face or 1 for the upper one) of the entry and exit.
        let mut entry: Option<(usize, usize)> = None;
        let mut exit: Option<(usize, usize)> = None;
        for axis in 0..3 {
            let (low, high) = (&self.exact_box.min[axis], &self.exact_box.max[axis]);
            if d[axis].is_zero() {
                if &origin[axis] < low || &origin[axis] > high {
                    return None;
                }
                continue;
            }
            let (enter, leave) = if d[axis].sign() == Sign::Positive {
                ((axis, 0), (axis, 1))
            } else {
                ((axis, 1), (axis, 0))
            };
            if entry.is_none_or(|t| cmp_t(enter, t) == Ordering::Greater) {
                entry = Some(enter);
            }
            if exit.is_none_or(|t| cmp_t(leave, t) == Ordering::Less) {
                exit = Some(leave);
            }
        }
        let (entry, exit) = (entry?, exit?);
        // Box planes are x = min, x = max, then y, then z.
        let face = |(axis, side): (usize, usize)| PlaneId((self.regions + 2 * axis + side) as u32);
        (cmp_t(entry, exit) == Ordering::Less).then_some([face(entry), face(exit)])
    }

    /// Vertices extent: every line between its first and last clique vertex.
    fn vertex_extents(&mut self, cliques: &[PointId]) {
        let mut on_line: Vec<Vec<PointId>> = vec![Vec::new(); self.lines.len()];
        for &v in cliques {
            for l in self.lines_through(v) {
                on_line[l.index()].push(v);
            }
        }
        for (l, points) in on_line.into_iter().enumerate() {
            let line = &self.lines[l].line;
            let at = |v: &PointId| &self.vertices[v.index()].point;
            let first = points
                .iter()
                .min_by(|p, q| line.cmp_along(at(p), at(q)))
                .copied();
            let last = points
                .iter()
                .max_by(|p, q| line.cmp_along(at(p), at(q)))
                .copied();
            if let (Some(first), Some(last)) = (first, last)
                && first != last
            {
                self.lines[l].extent = Some([first, last]);
            }
        }
    }

    /// Whether vertex `v` (on the line) lies within the line's extent, ends included.
    fn within(&self, l: LineId, v: PointId) -> bool {
        let line = &self.lines[l.index()];
        let Some([s, e]) = line.extent else {
            return false;
        };
        if v == s || v == e {
            return true;
        }
        let at = |v: PointId| {
            let vertex = &self.vertices[v.index()];
            (&vertex.point, vertex.rounded)
        };
        let direction = &self.directions[l.index()];
        line.line
            .cmp_along_filtered(direction, at(s), at(v))
            .is_le()
            && line
                .line
                .cmp_along_filtered(direction, at(v), at(e))
                .is_le()
    }

    /// Whether the crossing of line `l` with plane `c` lies within the
    /// line's extent, ends included; None when the line has no extent or
    /// the plane is parallel to it. The crossing is not constructed
    /// ([`crate::exact::Line::cmp_crossing`]).
    fn crossing_within(&self, l: LineId, c: PlaneId) -> Option<bool> {
        let line = &self.lines[l.index()];
        let plane = (&self.planes[c.index()], &self.approx_planes[c.index()]);
        let direction = &self.directions[l.index()];
        let at = |v: PointId| {
            let vertex = &self.vertices[v.index()];
            (&vertex.point, vertex.rounded)
        };
        let [s, e] = line.extent?;
        // An end on the plane is the crossing (its planes are all recorded).
        let order = |v: PointId| {
            if self.vertices[v.index()].planes.contains(&c) {
                line.line
                    .crosses(direction, plane)
                    .then_some(Ordering::Equal)
            } else {
                line.line.cmp_crossing(direction, plane, at(v))
            }
        };
        let (start, end) = (order(s)?, order(e)?);
        Some(start.is_le() && end.is_ge())
    }

    /// Every crossing of two lines of plane `a` within both extents: the
    /// planes it is constructed from and those known to hold it.
    fn cross_splits(&self, a: PlaneId) -> Vec<Crossing> {
        let mut crossings = Vec::new();
        let lines: Vec<LineId> = self.lines_of_plane[a.index()]
            .iter()
            .copied()
            .filter(|l| self.lines[l.index()].extent.is_some())
            .collect();
        let other = |line: &ScaffoldLine<N>| {
            *line
                .planes
                .iter()
                .find(|&&p| p != a)
                .expect("a line has two planes")
        };
        for (i, &l1) in lines.iter().enumerate() {
            for &l2 in &lines[i + 1..] {
                let (b, c) = (
                    other(&self.lines[l1.index()]),
                    other(&self.lines[l2.index()]),
                );
                // The crossing is that of l1 with c, and of l2 with b; a
                // plane b coincident with a (opposite sides of one wall)
                // makes no point with them.
                if !self.parallel[a.index()][b.index()]
                    && self.crossing_within(l1, c) == Some(true)
                    && self.crossing_within(l2, b) == Some(true)
                {
                    let known: Vec<PlaneId> = [l1, l2]
                        .iter()
                        .flat_map(|l| self.lines[l.index()].planes.iter().copied())
                        .collect();
                    crossings.push(([a, b, c], known));
                }
            }
        }
        crossings
    }

    /// The edges of every line between its consecutive vertices (the
    /// vertices' lines and each line's order found in parallel).
    fn finish(self) -> Scaffold<N> {
        let lines_of_vertex = par_counted(0..self.vertices.len(), |v| {
            let v = PointId(v as u32);
            let mut lines = self.lines_through(v);
            lines.retain(|&l| self.within(l, v));
            lines
        });
        let mut on_line: Vec<Vec<PointId>> = vec![Vec::new(); self.lines.len()];
        for (v, lines) in lines_of_vertex.into_iter().enumerate() {
            for l in lines {
                on_line[l.index()].push(PointId(v as u32));
            }
        }
        let ordered = par_counted(on_line.into_par_iter().enumerate(), |(l, mut points)| {
            let line = &self.lines[l].line;
            let at = |v: &PointId| {
                let vertex = &self.vertices[v.index()];
                (&vertex.point, vertex.rounded)
            };
            let direction = &self.directions[l];
            points.sort_by(|u, v| line.cmp_along_filtered(direction, at(u), at(v)));
            points
        });
        let edges = ordered
            .iter()
            .enumerate()
            .flat_map(|(l, points)| {
                points.windows(2).map(move |w| ScaffoldEdge {
                    ends: [w[0], w[1]],
                    line: LineId(l as u32),
                })
            })
            .collect();
        Scaffold {
            planes: self.planes,
            kinds: self.kinds,
            bounding_box: self.bounding_box,
            vertices: self.vertices,
            lines: self.lines,
            edges,
            lines_of_plane: self.lines_of_plane,
        }
    }
}

/// A plane triple in increasing order.
fn sorted(mut triple: [PlaneId; 3]) -> [PlaneId; 3] {
    triple.sort_unstable();
    triple
}
