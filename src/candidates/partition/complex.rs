//! A convex cell complex of a box, split cell by cell by planes, exactly.
//!
//! Cells are convex polyhedra; facets are convex polygons, each shared by
//! the two cells it separates (or by one cell and the outside of the box).
//! Splitting a cell by a plane splits the edges it crosses (everywhere:
//! every facet with that edge gets the new vertex), the facets it crosses
//! (both cells beside a facet keep both halves), and adds the cut as a new
//! facet. So the complex stays face-to-face: two facets meet only along
//! whole edges or at vertices. A neighbour that is not split keeps its
//! shape, with a facet subdivided into coplanar pieces.
//!
//! Every vertex is the point of three planes: a new vertex on an edge is
//! the point of the splitting plane and the two planes of the edge's line.
//! Signs are exact; nothing has a tolerance.

use std::collections::HashMap;

use crate::exact::{
    ApproxPlane, ExactPlane, ExactPoint, Frame, Number, Sign, area_sign_filtered, det3,
    triple_point,
};

/// The outside of the box, as the cell beyond a box facet.
pub(crate) const OUTSIDE: u32 = u32::MAX;

/// A facet: a convex polygon on one plane between two cells.
#[derive(Clone, Debug)]
pub(super) struct Facet {
    /// Index into the complex's planes.
    pub plane: u32,
    /// Its corners, counter-clockwise seen from the plane's normal side;
    /// collinear corners (where a neighbour was split) included.
    pub ring: Vec<u32>,
    /// The cells on either side ([`OUTSIDE`] beyond the box).
    pub cells: [u32; 2],
    /// False once split.
    pub alive: bool,
}

/// A convex cell.
#[derive(Clone, Debug)]
pub(super) struct Cell {
    /// Its facets.
    pub facets: Vec<u32>,
    /// False once split.
    pub alive: bool,
    /// Its vertices' bounding box (f64), for culling.
    pub bounds: [[f64; 3]; 2],
}

/// An edge: the two planes whose line carries it, and the facets having it.
#[derive(Clone, Debug)]
struct Edge {
    line: [u32; 2],
    facets: Vec<u32>,
}

/// The complex.
pub(super) struct Complex<N> {
    /// Its planes (the caller's indices).
    pub planes: Vec<ExactPlane<N>>,
    /// Each plane rounded, for the filters.
    approx_planes: Vec<ApproxPlane>,
    /// Its vertices.
    pub points: Vec<ExactPoint<N>>,
    /// Each vertex rounded to f64.
    pub approx: Vec<[f64; 3]>,
    /// Planes each vertex is known to lie on (those it was made from, and
    /// those an exact test found), so that their side tests need no
    /// arithmetic.
    pub on: Vec<Vec<u32>>,
    point_ids: HashMap<ExactPoint<N>, u32>,
    /// Facets, alive or split.
    pub facets: Vec<Facet>,
    /// Cells, alive or split.
    pub cells: Vec<Cell>,
    edges: HashMap<(u32, u32), Edge>,
}

fn key(u: u32, v: u32) -> (u32, u32) {
    (u.min(v), u.max(v))
}

impl<N: Number> Complex<N> {
    /// The complex of one cell, the box bounded by the six planes at
    /// `boxes` (`x = min`, `x = max`, then y, then z, as
    /// [`crate::exact::ExactBox::planes`] orders them) among `planes`.
    pub fn new(planes: Vec<ExactPlane<N>>, boxes: [u32; 6], corners: [[N; 3]; 2]) -> Self {
        let mut complex = Complex {
            approx_planes: planes.iter().map(ApproxPlane::of).collect(),
            planes,
            points: Vec::new(),
            approx: Vec::new(),
            on: Vec::new(),
            point_ids: HashMap::new(),
            facets: Vec::new(),
            cells: Vec::new(),
            edges: HashMap::new(),
        };
        let corner = |bits: usize| ExactPoint {
            coords: [0, 1, 2].map(|i| corners[(bits >> i) & 1][i].clone()),
        };
        // Corner `bits` lies on box face `2·axis + bit` of each axis.
        let ids: Vec<u32> = (0..8)
            .map(|b| {
                let faces = [0, 1, 2].map(|axis| boxes[2 * axis + ((b >> axis) & 1)]);
                complex.point(corner(b), &faces)
            })
            .collect();
        // Face `2·axis + upper` holds the corners whose bit `axis` is `upper`.
        let mut facets = Vec::new();
        for (f, &plane) in boxes.iter().enumerate() {
            let (axis, upper) = (f / 2, f % 2);
            let on: Vec<u32> = (0..8)
                .filter(|b| (b >> axis) & 1 == upper)
                .map(|b| ids[b])
                .collect();
            let ring = complex.counter_clockwise(plane, on);
            facets.push(complex.add_facet(plane, ring, [0, OUTSIDE]));
        }
        for f in 0..6 {
            let ring = complex.facets[facets[f]].ring.clone();
            for k in 0..ring.len() {
                let (u, v) = (ring[k], ring[(k + 1) % ring.len()]);
                let other = (0..6)
                    .find(|&g| {
                        g != f
                            && complex.facets[facets[g]].ring.contains(&u)
                            && complex.facets[facets[g]].ring.contains(&v)
                    })
                    .expect("a box edge lies on two box faces");
                complex.edges.get_mut(&key(u, v)).expect("registered").line =
                    [boxes[f], boxes[other]];
            }
        }
        complex.add_cell(facets.iter().map(|&f| f as u32).collect());
        complex
    }

    /// The vertex at `p`, added if new; it lies on the planes `on`.
    fn point(&mut self, p: ExactPoint<N>, on: &[u32]) -> u32 {
        let id = match self.point_ids.get(&p) {
            Some(&id) => id,
            None => {
                let id = self.points.len() as u32;
                self.approx.push(p.to_f64());
                self.on.push(Vec::new());
                self.point_ids.insert(p.clone(), id);
                self.points.push(p);
                id
            }
        };
        for &plane in on {
            if !self.on[id as usize].contains(&plane) {
                self.on[id as usize].push(plane);
            }
        }
        id
    }

    /// `points` (convex position on `plane`) in counter-clockwise order
    /// seen from the plane's normal side, by exact angles round their centroid.
    fn counter_clockwise(&self, plane: u32, mut points: Vec<u32>) -> Vec<u32> {
        let frame = Frame::of(&self.planes[plane as usize]);
        let at = |v: &u32| frame.project_point(&self.points[*v as usize]);
        let n = N::from_i64(points.len() as i64);
        let sum = points.iter().map(at).fold([N::zero(), N::zero()], |s, q| {
            [s[0].add(&q[0]), s[1].add(&q[1])]
        });
        let centre = sum.map(|c| c.div(&n));
        let direction = |v: &u32| {
            let q = at(v);
            [q[0].sub(&centre[0]), q[1].sub(&centre[1])]
        };
        points.sort_by(|a, b| crate::exact::cmp_angle(&direction(a), &direction(b)));
        points
    }

    /// Adds a facet and registers its edges (their lines are set by the caller when new).
    fn add_facet(&mut self, plane: u32, ring: Vec<u32>, cells: [u32; 2]) -> usize {
        let id = self.facets.len() as u32;
        for k in 0..ring.len() {
            let (u, v) = (ring[k], ring[(k + 1) % ring.len()]);
            self.edges
                .entry(key(u, v))
                .or_insert_with(|| Edge {
                    line: [plane, plane],
                    facets: Vec::new(),
                })
                .facets
                .push(id);
        }
        self.facets.push(Facet {
            plane,
            ring,
            cells,
            alive: true,
        });
        id as usize
    }

    fn add_cell(&mut self, facets: Vec<u32>) -> u32 {
        let mut bounds = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
        for &f in &facets {
            for &v in &self.facets[f as usize].ring {
                let p = self.approx[v as usize];
                for i in 0..3 {
                    bounds[0][i] = bounds[0][i].min(p[i]);
                    bounds[1][i] = bounds[1][i].max(p[i]);
                }
            }
        }
        self.cells.push(Cell {
            facets,
            alive: true,
            bounds,
        });
        self.cells.len() as u32 - 1
    }

    /// The distinct vertices of a cell, in first-seen order.
    pub fn cell_vertices(&self, c: u32) -> Vec<u32> {
        let mut seen = Vec::new();
        for &f in &self.cells[c as usize].facets {
            for &v in &self.facets[f as usize].ring {
                if !seen.contains(&v) {
                    seen.push(v);
                }
            }
        }
        seen
    }

    /// The distinct edges of a cell, in first-seen order.
    fn cell_edges(&self, c: u32) -> Vec<(u32, u32)> {
        let mut seen = Vec::new();
        for &f in &self.cells[c as usize].facets {
            let ring = &self.facets[f as usize].ring;
            for k in 0..ring.len() {
                let e = key(ring[k], ring[(k + 1) % ring.len()]);
                if !seen.contains(&e) {
                    seen.push(e);
                }
            }
        }
        seen
    }

    /// The cell's cross-section with the plane `normal · x + offset = 0`
    /// (unit normal), approximately: its f64 vertices on the plane and the
    /// f64 crossings of its edges. For zone tests only (a modelling choice).
    pub fn section_f64(&self, c: u32, normal: [f64; 3], offset: f64) -> Vec<[f64; 3]> {
        let height = |v: u32| {
            let p = self.approx[v as usize];
            normal[0] * p[0] + normal[1] * p[1] + normal[2] * p[2] + offset
        };
        let mut section: Vec<[f64; 3]> = self
            .cell_vertices(c)
            .into_iter()
            .filter(|&v| height(v) == 0.0)
            .map(|v| self.approx[v as usize])
            .collect();
        for (u, v) in self.cell_edges(c) {
            let (hu, hv) = (height(u), height(v));
            if (hu < 0.0 && hv > 0.0) || (hu > 0.0 && hv < 0.0) {
                let t = hu / (hu - hv);
                let (p, q) = (self.approx[u as usize], self.approx[v as usize]);
                section.push([0, 1, 2].map(|i| p[i] + t * (q[i] - p[i])));
            }
        }
        section
    }

    /// The side of plane `p` vertex `v` lies on (exact: known, or filtered).
    fn side(&self, p: u32, v: u32) -> Sign {
        if self.on[v as usize].contains(&p) {
            return Sign::Zero;
        }
        let (p, v) = (p as usize, v as usize);
        self.planes[p].side_filtered(&self.approx_planes[p], &self.points[v], self.approx[v])
    }

    /// Whether cell `c` lies on the positive side of plane `p` (all its
    /// vertices on it or beyond, exactly).
    pub fn positive_side(&self, c: u32, p: u32) -> bool {
        let sides: Vec<Sign> = self
            .cell_vertices(c)
            .iter()
            .map(|&v| self.side(p, v))
            .collect();
        sides.contains(&Sign::Positive) && !sides.contains(&Sign::Negative)
    }

    /// Splits cell `c` by plane `p` when the plane crosses its interior;
    /// returns whether it did.
    pub fn split(&mut self, c: u32, p: u32) -> bool {
        let mut side: HashMap<u32, Sign> = self
            .cell_vertices(c)
            .into_iter()
            .map(|v| (v, self.side(p, v)))
            .collect();
        // Remember the vertices found on the plane.
        for (&v, &s) in &side {
            if s == Sign::Zero && !self.on[v as usize].contains(&p) {
                self.on[v as usize].push(p);
            }
        }
        let has = |s: Sign| side.values().any(|&x| x == s);
        if !(has(Sign::Negative) && has(Sign::Positive)) {
            return false;
        }
        // 1. Every edge crossing the plane gets a vertex on it.
        for (u, v) in self.cell_edges(c) {
            if side[&u] != Sign::Zero && side[&u] == side[&v].flip() {
                let w = self.split_edge(u, v, p);
                side.insert(w, Sign::Zero);
            }
        }
        // 2. Facets crossing the plane are cut in two; the rest go to their side.
        let (mut below, mut above) = (Vec::new(), Vec::new());
        for f in self.cells[c as usize].facets.clone() {
            let signs: Vec<Sign> = self.facets[f as usize]
                .ring
                .iter()
                .map(|v| side[v])
                .collect();
            match (
                signs.contains(&Sign::Negative),
                signs.contains(&Sign::Positive),
            ) {
                (true, true) => {
                    let [lower, upper] = self.split_facet(f, p, &signs);
                    below.push(lower);
                    above.push(upper);
                }
                (true, false) => below.push(f),
                _ => above.push(f),
            }
        }
        // 3. The cut: the vertices on the plane, chained along the edges on it.
        let ring = self.cut_ring(c, p, &side);
        let (lower_cell, upper_cell) = (self.cells.len() as u32, self.cells.len() as u32 + 1);
        let cut = self.add_facet(p, ring, [lower_cell, upper_cell]) as u32;
        below.push(cut);
        above.push(cut);
        // 4. Two cells replace `c`.
        for (facets, cell) in [(&below, lower_cell), (&above, upper_cell)] {
            for &f in facets.iter().filter(|&&f| f != cut) {
                for x in &mut self.facets[f as usize].cells {
                    if *x == c {
                        *x = cell;
                    }
                }
            }
        }
        self.add_cell(below);
        self.add_cell(above);
        self.cells[c as usize].alive = false;
        true
    }

    /// Puts the point of `p` and edge `u v`'s line on the edge, in every
    /// facet having it; returns the new vertex.
    fn split_edge(&mut self, u: u32, v: u32, p: u32) -> u32 {
        let edge = self.edges.remove(&key(u, v)).expect("a registered edge");
        let [a, b] = edge.line.map(|q| &self.planes[q as usize]);
        let point = triple_point(&self.planes[p as usize], a, b)
            .expect("a plane crossing an edge is not parallel to it");
        let w = self.point(point, &[p, edge.line[0], edge.line[1]]);
        for &f in &edge.facets {
            let ring = &mut self.facets[f as usize].ring;
            let n = ring.len();
            let k = (0..n)
                .find(|&k| key(ring[k], ring[(k + 1) % n]) == key(u, v))
                .expect("the facet has the edge");
            ring.insert(k + 1, w);
        }
        for half in [key(u, w), key(w, v)] {
            self.edges.insert(half, edge.clone());
        }
        w
    }

    /// Cuts facet `f` (its vertices' sides `signs`, exactly two on the
    /// plane) along plane `p`; returns the pieces below and above.
    fn split_facet(&mut self, f: u32, p: u32, signs: &[Sign]) -> [u32; 2] {
        let facet = self.facets[f as usize].clone();
        let n = facet.ring.len();
        let zeros: Vec<usize> = (0..n).filter(|&k| signs[k] == Sign::Zero).collect();
        debug_assert_eq!(zeros.len(), 2, "a line crossing a convex polygon");
        let arc = |from: usize, to: usize| -> Vec<u32> {
            let mut out = vec![facet.ring[from]];
            let mut k = from;
            while k != to {
                k = (k + 1) % n;
                out.push(facet.ring[k]);
            }
            out
        };
        let (first, second) = (arc(zeros[0], zeros[1]), arc(zeros[1], zeros[0]));
        let first_below = signs[(zeros[0] + 1) % n] == Sign::Negative;
        let (lower, upper) = if first_below {
            (first, second)
        } else {
            (second, first)
        };
        self.facets[f as usize].alive = false;
        for k in 0..n {
            let e = key(facet.ring[k], facet.ring[(k + 1) % n]);
            self.edges
                .get_mut(&e)
                .expect("registered")
                .facets
                .retain(|&g| g != f);
        }
        let pieces =
            [lower, upper].map(|ring| self.add_facet(facet.plane, ring, facet.cells) as u32);
        let chord = key(facet.ring[zeros[0]], facet.ring[zeros[1]]);
        self.edges.get_mut(&chord).expect("registered").line = [p, facet.plane];
        // The cell beyond keeps both pieces.
        for &cell in &facet.cells {
            if cell != OUTSIDE {
                let list = &mut self.cells[cell as usize].facets;
                list.retain(|&g| g != f);
                list.extend(pieces);
            }
        }
        pieces
    }

    /// The corners of cell `c` on plane `p`, chained along its edges lying
    /// on the plane, counter-clockwise seen from the plane's normal side.
    fn cut_ring(&self, c: u32, p: u32, side: &HashMap<u32, Sign>) -> Vec<u32> {
        let on = |v: &u32| side.get(v) == Some(&Sign::Zero);
        let mut next: HashMap<u32, Vec<u32>> = HashMap::new();
        for (u, v) in self.cell_edges(c) {
            if on(&u) && on(&v) {
                next.entry(u).or_default().push(v);
                next.entry(v).or_default().push(u);
            }
        }
        let start = *self
            .cell_vertices(c)
            .iter()
            .find(|v| on(v))
            .expect("a cut has vertices");
        let mut ring = vec![start];
        let mut previous = start;
        let mut current = next[&start][0];
        while current != start {
            ring.push(current);
            let ways = &next[&current];
            debug_assert_eq!(ways.len(), 2, "a cut's corner has two sides");
            let onward = if ways[0] == previous {
                ways[1]
            } else {
                ways[0]
            };
            (previous, current) = (current, onward);
        }
        let frame = Frame::of(&self.planes[p as usize]);
        let projected: Vec<([N; 2], [f64; 2])> = ring
            .iter()
            .map(|&v| {
                let exact = frame.project_point(&self.points[v as usize]);
                (exact, frame.project_f64(&self.approx[v as usize]))
            })
            .collect();
        let corners: Vec<crate::exact::Point2<'_, N>> =
            projected.iter().map(|(e, a)| (e, *a)).collect();
        let area = area_sign_filtered(crate::exact::sides(&corners));
        if area == Sign::Negative {
            ring.reverse();
        }
        ring
    }

    /// Checks the complex's invariants; panics with a message when one is broken.
    ///
    /// Every live facet's corners lie on its plane, its ring is strictly
    /// convex but for collinear corners and counter-clockwise, each of its
    /// cells lists it; every live cell's edges are each shared by exactly
    /// two of its facets; the cells' exact volumes add up to the box's
    /// (`six_box_volume`: six times the box's volume).
    pub fn sanity_check(&self, six_box_volume: &N) {
        let mut total = N::zero();
        for (c, cell) in self.cells.iter().enumerate().filter(|(_, c)| c.alive) {
            let mut count: HashMap<(u32, u32), usize> = HashMap::new();
            for &f in &cell.facets {
                let facet = &self.facets[f as usize];
                assert!(facet.alive, "cell {c} lists split facet {f}");
                assert!(
                    facet.cells.contains(&(c as u32)),
                    "facet {f} misses cell {c}"
                );
                let ring = &facet.ring;
                for k in 0..ring.len() {
                    *count
                        .entry(key(ring[k], ring[(k + 1) % ring.len()]))
                        .or_default() += 1;
                }
            }
            assert!(count.values().all(|&k| k == 2), "cell {c} is not closed");
            total = total.add(&self.volume(c as u32));
        }
        assert_eq!(&total, six_box_volume, "the cells do not tile the box");
        for (f, facet) in self.facets.iter().enumerate().filter(|(_, f)| f.alive) {
            let plane = &self.planes[facet.plane as usize];
            let frame = Frame::of(plane);
            let at = |v: u32| frame.project_point(&self.points[v as usize]);
            let n = facet.ring.len();
            for k in 0..n {
                let v = facet.ring[k];
                assert!(
                    plane.contains(&self.points[v as usize]),
                    "facet {f} off its plane"
                );
                let turn = crate::exact::orient2d(
                    &at(facet.ring[(k + n - 1) % n]),
                    &at(v),
                    &at(facet.ring[(k + 1) % n]),
                );
                assert_ne!(
                    turn,
                    Sign::Negative,
                    "facet {f} is not convex and counter-clockwise"
                );
            }
        }
    }

    /// Six times a cell's exact volume (positive), by the divergence theorem
    /// over its facets (each oriented away from the cell).
    fn volume(&self, c: u32) -> N {
        let cell = &self.cells[c as usize];
        let inner = self.cell_vertices(c)[0];
        let origin = &self.points[inner as usize].coords;
        let mut six = N::zero();
        for &f in &cell.facets {
            let ring = &self.facets[f as usize].ring;
            let at = |k: usize| {
                let p = &self.points[ring[k] as usize].coords;
                [0, 1, 2].map(|i| p[i].sub(&origin[i]))
            };
            let a = at(0);
            let mut part = N::zero();
            for k in 1..ring.len() - 1 {
                let (b, d) = (at(k), at(k + 1));
                let rows = [&a, &b, &d].map(|r| [&r[0], &r[1], &r[2]]);
                part = part.add(&det3(rows));
            }
            six = six.add(&if part.sign() == Sign::Negative {
                part.neg()
            } else {
                part
            });
        }
        six
    }
}
