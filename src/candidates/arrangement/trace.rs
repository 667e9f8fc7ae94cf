//! Face tracing in one plane's arrangement, with exact predicates only.

use super::{CandidateFace, PlaneArrangement};
use crate::candidates::scaffold::{EdgeId, PlaneId, PointId, Scaffold};
use crate::exact::{
    Direction2, Frame, Number, Sign, angle_half, area_sign_filtered, cmp_turn_filtered,
};

/// One plane's edges as a half-edge graph: half-edge `2k` runs along local
/// edge `k` from its first end to its second, `2k + 1` back.
pub(super) struct PlaneGraph<N> {
    plane: PlaneId,
    area_factor: f64,
    /// Local vertex → scaffold vertex, and its 2D coordinates.
    points: Vec<PointId>,
    coords: Vec<[N; 2]>,
    /// The 2D coordinates rounded to f64, for the filters.
    approx: Vec<[f64; 2]>,
    /// Local edge → scaffold edge, and its local ends (in the order along
    /// its line).
    edges: Vec<EdgeId>,
    ends: Vec<[usize; 2]>,
    /// Local edge → its line's entry in `directions`.
    line_of: Vec<usize>,
    /// The 2D direction of each line of the plane, and its opposite, exact
    /// and rounded: half-edge `2k` runs along its line's direction (the
    /// scaffold orders an edge's ends along it), `2k + 1` against it.
    directions: Vec<[[N; 2]; 2]>,
    rounded_directions: Vec<[[f64; 2]; 2]>,
    /// Outgoing half-edges of each local vertex, counter-clockwise.
    around: Vec<Vec<usize>>,
    /// Position of each half-edge in its origin's `around` list.
    slot: Vec<usize>,
}

/// A candidate with the scaffold edges on its boundary.
pub(super) struct TracedFace {
    pub candidate: CandidateFace,
    pub edges: Vec<EdgeId>,
}

/// Everything traced on one plane.
pub(super) struct Traced {
    pub figures: PlaneArrangement,
    pub faces: Vec<TracedFace>,
}

impl<N: Number> PlaneGraph<N> {
    /// The graph of `edges` on `plane`.
    pub fn new(scaffold: &Scaffold<N>, plane: PlaneId, edges: &[EdgeId]) -> Self {
        let frame = Frame::of(&scaffold.planes[plane.index()]);
        let mut local = rustc_hash::FxHashMap::default();
        let mut points = Vec::new();
        let mut ends = Vec::with_capacity(edges.len());
        let mut line_entry = rustc_hash::FxHashMap::default();
        let mut directions = Vec::new();
        let mut line_of = Vec::with_capacity(edges.len());
        for e in edges {
            let line = scaffold.edges[e.index()].line;
            line_of.push(*line_entry.entry(line).or_insert_with(|| {
                let d = frame.project(scaffold.lines[line.index()].line.direction());
                let opposite = [d[0].neg(), d[1].neg()];
                directions.push([d, opposite]);
                directions.len() - 1
            }));
            let pair = scaffold.edges[e.index()].ends.map(|v| {
                *local.entry(v).or_insert_with(|| {
                    points.push(v);
                    points.len() - 1
                })
            });
            ends.push(pair);
        }
        let coords: Vec<[N; 2]> = points
            .iter()
            .map(|v| frame.project_point(&scaffold.vertices[v.index()].point))
            .collect();
        let approx = points
            .iter()
            .map(|v| frame.project_f64(&scaffold.vertices[v.index()].rounded))
            .collect();
        let rounded_directions = directions
            .iter()
            .map(|d| d.each_ref().map(|d| d.each_ref().map(Number::to_f64)))
            .collect();
        let mut graph = PlaneGraph {
            plane,
            area_factor: frame.area_factor(),
            points,
            coords,
            approx,
            edges: edges.to_vec(),
            ends,
            line_of,
            directions,
            rounded_directions,
            around: Vec::new(),
            slot: Vec::new(),
        };
        graph.sort_around();
        graph
    }

    fn origin(&self, h: usize) -> usize {
        self.ends[h / 2][h % 2]
    }

    fn dest(&self, h: usize) -> usize {
        self.ends[h / 2][1 - h % 2]
    }

    /// Local vertex `v` with its rounded coordinates.
    fn at(&self, v: usize) -> crate::exact::Point2<'_, N> {
        (&self.coords[v], self.approx[v])
    }

    /// Half-edge `h` as its two ends.
    fn ends_of(&self, h: usize) -> [crate::exact::Point2<'_, N>; 2] {
        [self.at(self.origin(h)), self.at(self.dest(h))]
    }

    /// The 2D direction of half-edge `h` (a positive multiple of its
    /// destination minus its origin), for angular order.
    fn direction(&self, h: usize) -> Direction2<'_, N> {
        let line = self.line_of[h / 2];
        (
            &self.directions[line][h % 2],
            self.rounded_directions[line][h % 2],
        )
    }

    fn sort_around(&mut self) {
        let mut around = vec![Vec::new(); self.points.len()];
        for h in 0..2 * self.edges.len() {
            around[self.origin(h)].push(h);
        }
        // The half of the turn of each half-edge once, then the turns.
        let half: Vec<u8> = (0..2 * self.edges.len())
            .map(|h| angle_half(self.direction(h).0))
            .collect();
        for list in &mut around {
            list.sort_by(|&a, &b| {
                half[a]
                    .cmp(&half[b])
                    .then_with(|| cmp_turn_filtered(self.direction(a), self.direction(b)))
                    .then(a.cmp(&b))
            });
        }
        let mut slot = vec![0; 2 * self.edges.len()];
        for list in &around {
            for (i, &h) in list.iter().enumerate() {
                slot[h] = i;
            }
        }
        self.around = around;
        self.slot = slot;
    }

    /// The next half-edge of the face on the left of `h`: at `h`'s end, the
    /// edge just clockwise of the way back.
    fn next(&self, h: usize) -> usize {
        let twin = h ^ 1;
        let list = &self.around[self.origin(twin)];
        list[(self.slot[twin] + list.len() - 1) % list.len()]
    }

    fn cycles(&self) -> Vec<Vec<usize>> {
        let mut seen = vec![false; 2 * self.edges.len()];
        let mut cycles = Vec::new();
        for start in 0..seen.len() {
            if seen[start] {
                continue;
            }
            let mut cycle = Vec::new();
            let mut h = start;
            while !seen[h] {
                seen[h] = true;
                cycle.push(h);
                h = self.next(h);
            }
            cycles.push(cycle);
        }
        cycles
    }

    /// The sign of the area enclosed by a closed walk of half-edges (filtered).
    ///
    /// An edge the walk runs along both ways adds nothing (`p × q + q × p
    /// = 0`), so only the others are summed, and a walk of such edges
    /// alone (a tree of edges) has area zero without any arithmetic.
    fn area_sign(&self, walk: &[usize]) -> Sign {
        let mut both_ways: Vec<usize> = walk.iter().map(|&h| h / 2).collect();
        both_ways.sort_unstable();
        let twice: Vec<usize> = both_ways
            .windows(2)
            .filter(|w| w[0] == w[1])
            .map(|w| w[0])
            .collect();
        let once: Vec<usize> = walk
            .iter()
            .copied()
            .filter(|h| twice.binary_search(&(h / 2)).is_err())
            .collect();
        if once.is_empty() {
            return Sign::Zero;
        }
        area_sign_filtered(once.iter().map(|&h| {
            let [p, q] = self.ends_of(h);
            (p, q)
        }))
    }

    /// Twice the signed area enclosed by a closed walk of half-edges.
    fn twice_area(&self, walk: &[usize]) -> N {
        walk.iter().fold(N::zero(), |acc, &h| {
            let (p, q) = (&self.coords[self.origin(h)], &self.coords[self.dest(h)]);
            acc.add(&p[0].mul(&q[1]).sub(&p[1].mul(&q[0])))
        })
    }

    /// The connected piece of every local vertex (a representative vertex).
    fn component_of(&self) -> Vec<usize> {
        let mut pieces = petgraph::unionfind::UnionFind::<usize>::new(self.points.len());
        for [a, b] in &self.ends {
            pieces.union(*a, *b);
        }
        (0..self.points.len()).map(|v| pieces.find_mut(v)).collect()
    }

    /// Traces every face and turns the bounded ones into candidates.
    pub fn faces(&self) -> Traced {
        let cycles = self.cycles();
        let signs: Vec<Sign> = cycles.iter().map(|c| self.area_sign(c)).collect();
        let bounded = signs.iter().filter(|&&s| s == Sign::Positive).count();
        let component = self.component_of();
        let figures = PlaneArrangement {
            plane: self.plane,
            vertices: self.points.len(),
            edges: self.edges.len(),
            faces: bounded + 1,
            components: (0..self.points.len())
                .filter(|&v| component[v] == v)
                .count(),
        };
        let mut outers: Vec<Vec<usize>> = Vec::new();
        let mut holes: Vec<Vec<Vec<usize>>> = Vec::new();
        let mut islands = Vec::new();
        for (cycle, &sign) in cycles.iter().zip(&signs) {
            let mut pieces = split_at_twins(cycle.clone());
            // A cycle without twins is its own single piece, of the cycle's sign.
            let sign_of = |p: &Vec<usize>| {
                if p.len() == cycle.len() {
                    sign
                } else {
                    self.area_sign(p)
                }
            };
            if sign == Sign::Positive {
                let outer = pieces
                    .iter()
                    .position(|p| sign_of(p) == Sign::Positive)
                    .expect("a bounded face has an outer boundary");
                let outer = pieces.remove(outer);
                debug_assert!(
                    pieces.iter().all(|p| sign_of(p) != Sign::Positive),
                    "a bounded face has one outer boundary"
                );
                outers.push(outer);
                holes.push(
                    pieces
                        .into_iter()
                        .filter(|p| sign_of(p) != Sign::Positive)
                        .collect(),
                );
            } else {
                islands.extend(pieces.into_iter().filter(|p| sign_of(p) == Sign::Negative));
            }
        }
        // A piece of the edges lying inside a face of another piece is a hole
        // of the innermost such face.
        for island in islands {
            let v = self.origin(island[0]);
            let others = |walk: &[usize]| component[self.origin(walk[0])] != component[v];
            if let Some(face) = self.innermost_face_containing(v, &outers, others) {
                holes[face].push(island);
            }
        }
        let faces = outers
            .into_iter()
            .zip(holes)
            .map(|(outer, holes)| self.candidate(outer, holes))
            .collect();
        Traced { figures, faces }
    }

    /// The smallest of the faces `outers` (by exact area) that are
    /// `eligible` and contain local vertex `v`.
    fn innermost_face_containing(
        &self,
        v: usize,
        outers: &[Vec<usize>],
        eligible: impl Fn(&[usize]) -> bool,
    ) -> Option<usize> {
        let containing: Vec<usize> = (0..outers.len())
            .filter(|&i| eligible(&outers[i]) && self.contains(&outers[i], &self.coords[v]))
            .collect();
        match containing.as_slice() {
            [] => None,
            [only] => Some(*only),
            _ => containing
                .into_iter()
                .map(|i| (i, self.twice_area(&outers[i])))
                .min_by(|a, b| a.1.cmp(&b.1))
                .map(|(i, _)| i),
        }
    }

    /// Whether `q` (not on the walk) lies inside the closed walk (exact).
    fn contains(&self, walk: &[usize], q: &[N; 2]) -> bool {
        crate::exact::inside_polygon(walk.iter().map(|&h| self.coords[self.origin(h)].clone()), q)
    }

    /// Twice the signed area of a closed walk, in f64 from the rounded
    /// coordinates: a score (as [`Frame::area_factor`] says), not a sign.
    fn twice_area_f64(&self, walk: &[usize]) -> f64 {
        crate::exact::twice_area_f64(walk.iter().map(|&h| self.approx[self.origin(h)]))
    }

    fn candidate(&self, outer: Vec<usize>, holes: Vec<Vec<usize>>) -> TracedFace {
        let hole_area: f64 = holes.iter().map(|h| self.twice_area_f64(h)).sum();
        let area = 0.5 * (self.twice_area_f64(&outer) + hole_area) * self.area_factor;
        let ring = |walk: &[usize]| {
            walk.iter()
                .map(|&h| self.points[self.origin(h)])
                .collect::<Vec<PointId>>()
        };
        let edges = outer
            .iter()
            .chain(holes.iter().flatten())
            .map(|&h| self.edges[h / 2])
            .collect();
        let candidate = CandidateFace {
            plane: self.plane,
            outer: ring(&outer),
            holes: holes.iter().map(|h| ring(h)).collect(),
            area,
        };
        TracedFace { candidate, edges }
    }
}

/// Splits a closed walk wherever it runs along an edge both ways (an
/// antenna or a bridge), dropping those edges: what is left are the walk's
/// simple boundary pieces.
fn split_at_twins(walk: Vec<usize>) -> Vec<Vec<usize>> {
    let mut edges: Vec<usize> = walk.iter().map(|h| h / 2).collect();
    edges.sort_unstable();
    if edges.windows(2).all(|w| w[0] != w[1]) {
        // The common case: a simple boundary.
        return vec![walk];
    }
    let mut pieces = Vec::new();
    let mut work = vec![walk];
    while let Some(walk) = work.pop() {
        let mut position = rustc_hash::FxHashMap::default();
        let split = walk.iter().enumerate().find_map(|(j, &h)| {
            position.insert(h, j);
            position.get(&(h ^ 1)).map(|&i| (i, j))
        });
        match split {
            Some((i, j)) => {
                let inner = walk[i + 1..j].to_vec();
                let outer: Vec<usize> = walk[..i].iter().chain(&walk[j + 1..]).copied().collect();
                work.extend([inner, outer].into_iter().filter(|w| !w.is_empty()));
            }
            None => pieces.push(walk),
        }
    }
    pieces
}
