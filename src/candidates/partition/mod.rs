//! Stage (local extent, the default): an adaptive convex partition of
//! space by the supporting planes, whose facets are the candidate faces.
//!
//! Each supporting plane cuts only the cells that meet its [`Zone`] (the
//! convex hull of its regions' vertices on the plane, dilated by a
//! modelling margin), in the spirit of the adaptive plane arrangements of
//! Sulzer & Lafarge ("Concise plane arrangements for low-poly surface and
//! volume modelling", ECCV 2024) and of KSR's kinetic partitions: a cut
//! runs across its whole cell, so it reaches the planes that bound the
//! cell, but a plane never cuts across the rest of the box. Planes go in
//! by decreasing zone area (the ground plane, whose zone is everywhere,
//! first). Zones that lie apart make separate *parts*, each in its own box,
//! so houses far from each other never cut each other's cells.
//!
//! Why this closes: a cell that a true face crosses (inside the face's
//! zone) is cut by that face's plane when the plane goes in, and cells only
//! shrink after that; so no final cell straddles the true surface, the true
//! solid is a union of cells, and its boundary is made of facets on region
//! planes — a watertight candidate set — whenever every true face lies in
//! its plane's zone. The dilation covers what the data misses near edges.
//!
//! The complex is face-to-face: facets of different planes
//! meet only along shared edges or at shared vertices, so any selection
//! whose edges have zero or two faces is free of self-intersections.
//! Every vertex is a plane triple; every predicate is exact; only the
//! choice of which cells a plane cuts is made in f64, and any such choice
//! leaves a valid partition.

mod complex;
pub(crate) mod parts;

use rustc_hash::FxHashMap as HashMap;

use rayon::prelude::*;
use serde::Serialize;

use crate::candidates::arrangement::{CandidateFace, CandidateId, Candidates, PlaneArrangement};
use crate::candidates::scaffold::{
    LineId, PlaneId, PlaneKind, PointId, Scaffold, ScaffoldEdge, ScaffoldError, ScaffoldInput,
    ScaffoldLine, ScaffoldParams, ScaffoldVertex,
};
use crate::exact::filter::{bounded3, par_counted};
use crate::exact::{ApproxPlane, ExactBox, ExactPlane, ExactPoint, Frame, Line, Number};

use complex::Complex;

pub use crate::planes::zone::{Basis, Zone, ZonePolygon};
use parts::Part;

/// What the partition made: its size, for the report.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct PartitionFigures {
    /// Separate parts (boxes).
    pub parts: usize,
    /// Cells of all parts.
    pub cells: usize,
    /// Facets of all parts, box facets included.
    pub facets: usize,
    /// Cells split, over all planes.
    pub splits: usize,
}

/// The partition's scaffold (its vertices, lines and edges on region
/// planes), candidates (its facets on region planes, with the fan of every
/// edge) and figures.
///
/// # Errors
/// [`ScaffoldError`] for a degenerate box, a bad margin or zones that do
/// not match the planes.
pub fn partition<N: Number>(
    input: &ScaffoldInput<N>,
    params: &ScaffoldParams,
) -> Result<(Scaffold<N>, Candidates, PartitionFigures), ScaffoldError> {
    partition_within(input, params, None)
}

/// As [`partition`], stopping with [`ScaffoldError::TimeLimit`] once
/// `deadline` has passed (checked before each plane goes in).
///
/// # Errors
/// As [`partition`], and [`ScaffoldError::TimeLimit`].
pub fn partition_within<N: Number>(
    input: &ScaffoldInput<N>,
    params: &ScaffoldParams,
    deadline: Option<std::time::Instant>,
) -> Result<(Scaffold<N>, Candidates, PartitionFigures), ScaffoldError> {
    crate::candidates::scaffold::validate(input, params)?;
    let regions = input.planes.len();
    if !input.zones.is_empty() && input.zones.len() != regions {
        return Err(ScaffoldError::Zones(input.zones.len(), regions));
    }
    let everywhere = Zone::Everywhere;
    let zone = |p: usize| input.zones.get(p).unwrap_or(&everywhere);
    let bounding_box = crate::geometry::boxes::enlarged_box(input.bounding_box, params.box_margin);
    ExactBox::<N>::from_f64(bounding_box[0], bounding_box[1])
        .ok_or(ScaffoldError::BadBox(bounding_box))?;
    let parts = parts::parts(regions, &zone, bounding_box, params.box_margin);
    // Each part counts its kernel work where it runs (`filter::par_counted`).
    let built: Vec<(Complex<N>, usize)> =
        par_counted(&parts, |part| build_part(input, part, &zone, deadline))
            .into_iter()
            .collect::<Result<_, _>>()?;
    let figures = PartitionFigures {
        parts: parts.len(),
        cells: built
            .iter()
            .map(|(c, _)| c.cells.iter().filter(|c| c.alive).count())
            .sum(),
        facets: built
            .iter()
            .map(|(c, _)| c.facets.iter().filter(|f| f.alive).count())
            .sum(),
        splits: built.iter().map(|(_, s)| s).sum(),
    };
    let complexes: Vec<&Complex<N>> = built.iter().map(|(c, _)| c).collect();
    let (scaffold, candidates) = extract(input, &parts, &complexes, bounding_box);
    Ok((scaffold, candidates, figures))
}

/// One part's complex: its box, then its planes one by one, each cutting
/// the cells that meet its zone. Returns the complex and the number of splits.
fn build_part<'z, N: Number>(
    input: &ScaffoldInput<N>,
    part: &Part,
    zone: &impl Fn(usize) -> &'z Zone,
    deadline: Option<std::time::Instant>,
) -> Result<(Complex<N>, usize), ScaffoldError> {
    let exact_box = ExactBox::<N>::from_f64(part.bounds[0], part.bounds[1])
        .ok_or(ScaffoldError::BadBox(part.bounds))?;
    let mut planes: Vec<ExactPlane<N>> = part
        .planes
        .iter()
        .map(|&p| input.planes[p].clone())
        .collect();
    let first_box = planes.len() as u32;
    planes.extend(exact_box.planes());
    let boxes = [0, 1, 2, 3, 4, 5].map(|f| first_box + f);
    let mut complex = Complex::new(planes, boxes, [exact_box.min, exact_box.max]);
    let mut splits = 0;
    // Cells beyond a bounding plane: cut by no later plane.
    let mut beyond = vec![false; complex.cells.len()];
    for (local, &p) in part.planes.iter().enumerate() {
        if deadline.is_some_and(|d| std::time::Instant::now() >= d) {
            return Err(ScaffoldError::TimeLimit);
        }
        let polygons: Vec<&ZonePolygon> = match zone(p) {
            Zone::Everywhere | Zone::Bound => Vec::new(),
            Zone::Polygons(all) => part.polygons_of(p).map(|k| &all[k]).collect(),
        };
        splits += insert(&mut complex, local as u32, zone(p), &polygons, &mut beyond);
    }
    if cfg!(debug_assertions) {
        let side = |i: usize| exact_side(part.bounds, i);
        complex.sanity_check(&N::from_i64(6).mul(&side(0)).mul(&side(1)).mul(&side(2)));
    }
    Ok((complex, splits))
}

/// Cuts every cell of `complex` that plane `local` crosses and its zone
/// asks for (all of them for [`Zone::Everywhere`] and [`Zone::Bound`]),
/// but those `beyond` a bounding plane; after a [`Zone::Bound`] plane, the
/// cells on its positive side are beyond too. Returns the cells split.
fn insert<N: Number>(
    complex: &mut Complex<N>,
    local: u32,
    zone: &Zone,
    polygons: &[&ZonePolygon],
    beyond: &mut Vec<bool>,
) -> usize {
    let approx = complex.planes[local as usize].to_f64();
    let alive: Vec<u32> = (0..complex.cells.len() as u32)
        .filter(|&c| complex.cells[c as usize].alive && !beyond[c as usize])
        .collect();
    let before = complex.cells.len() as u32;
    let mut splits = 0;
    for c in alive {
        let wanted = matches!(zone, Zone::Everywhere | Zone::Bound)
            || meets_zone(complex, c, approx, polygons);
        if wanted && complex.split(c, local) {
            splits += 1;
        }
    }
    beyond.resize(complex.cells.len(), false);
    if matches!(zone, Zone::Bound) {
        for c in before..complex.cells.len() as u32 {
            beyond[c as usize] |= complex.positive_side(c, local);
        }
    }
    splits
}

/// The exact length of a box's side along `axis`.
fn exact_side<N: Number>(bounds: [[f64; 3]; 2], axis: usize) -> N {
    let [lo, hi] = [bounds[0][axis], bounds[1][axis]].map(|x| N::from_f64(x).expect("finite"));
    hi.sub(&lo)
}

/// Whether cell `c`'s cross-section with the plane `approx` (f64, unit
/// normal) meets one of the zone's polygons, in f64 (a modelling choice).
fn meets_zone<N: Number>(
    complex: &Complex<N>,
    c: u32,
    (normal, offset): ([f64; 3], f64),
    polygons: &[&ZonePolygon],
) -> bool {
    let bounds = complex.cells[c as usize].bounds;
    let overlaps = |z: &&&ZonePolygon| {
        (0..3).all(|i| z.bounds[0][i] <= bounds[1][i] && bounds[0][i] <= z.bounds[1][i])
    };
    let near: Vec<&&ZonePolygon> = polygons.iter().filter(overlaps).collect();
    if near.is_empty() {
        return false;
    }
    let section = complex.section_f64(c, normal, offset);
    near.iter().any(|z| z.meets(&section))
}

/// The scaffold and candidates of all parts' facets on region planes.
fn extract<N: Number>(
    input: &ScaffoldInput<N>,
    parts: &[Part],
    complexes: &[&Complex<N>],
    bounding_box: [[f64; 3]; 2],
) -> (Scaffold<N>, Candidates) {
    let regions = input.planes.len();
    let mut planes = input.planes.clone();
    let mut kinds: Vec<PlaneKind> = (0..regions as u32).map(PlaneKind::Region).collect();
    for part in parts {
        let exact_box = ExactBox::<N>::from_f64(part.bounds[0], part.bounds[1]).expect("checked");
        planes.extend(exact_box.planes());
        kinds.extend((0..6u8).map(|f| PlaneKind::Box {
            axis: f / 2,
            upper: f % 2 == 1,
        }));
    }
    // Facets on region planes, plane by plane, as candidates with global vertex ids.
    let mut facets: Vec<(u32, usize, usize)> = Vec::new();
    for (k, (part, complex)) in parts.iter().zip(complexes).enumerate() {
        for (f, facet) in complex.facets.iter().enumerate() {
            if facet.alive && (facet.plane as usize) < part.planes.len() {
                let p = part.planes[facet.plane as usize];
                facets.push((p as u32, k, f));
            }
        }
    }
    facets.sort_unstable();
    let mut points = Points {
        list: Vec::new(),
        approx: Vec::new(),
        ids: HashMap::default(),
        on: Vec::new(),
    };
    let mut faces = Vec::with_capacity(facets.len());
    let mut first_cell = vec![0u32];
    for c in complexes {
        first_cell.push(first_cell.last().unwrap() + c.cells.len() as u32);
    }
    let mut boundary_cells = Vec::new();
    for (k, c) in complexes.iter().enumerate() {
        for facet in c
            .facets
            .iter()
            .filter(|f| f.alive && f.cells.contains(&complex::OUTSIDE))
        {
            boundary_cells.extend(
                facet
                    .cells
                    .iter()
                    .filter(|&&x| x != complex::OUTSIDE)
                    .map(|x| x + first_cell[k]),
            );
        }
    }
    boundary_cells.sort_unstable();
    boundary_cells.dedup();
    let mut cells = Vec::with_capacity(facets.len());
    for &(plane, k, f) in &facets {
        let complex = complexes[k];
        cells.push(complex.facets[f].cells.map(|x| x + first_cell[k]));
        let part = &parts[k];
        // A complex's plane as a global one: its region planes, then its box's six.
        let global = |local: u32| match part.planes.get(local as usize) {
            Some(&p) => PlaneId(p as u32),
            None => PlaneId((regions + 6 * k + local as usize - part.planes.len()) as u32),
        };
        let outer: Vec<PointId> = complex.facets[f]
            .ring
            .iter()
            .map(|&v| {
                let on = complex.on[v as usize].iter().map(|&l| global(l));
                points.id(&complex.points[v as usize], complex.approx[v as usize], on)
            })
            .collect();
        let area = area(&planes[plane as usize], &outer, &points.approx);
        faces.push(CandidateFace {
            plane: PlaneId(plane),
            outer,
            holes: Vec::new(),
            area,
        });
    }
    let vertices = points.with_planes(&planes);
    let (lines, edges, fans) = edges_and_fans(&planes, &vertices, &faces);
    let mut lines_of_plane = vec![Vec::new(); planes.len()];
    for (l, line) in lines.iter().enumerate() {
        for p in &line.planes {
            lines_of_plane[p.index()].push(LineId(l as u32));
        }
    }
    let arrangements = (0..regions)
        .map(|p| figures_of_plane(PlaneId(p as u32), &faces))
        .collect();
    let scaffold = Scaffold {
        planes,
        kinds,
        bounding_box,
        vertices,
        lines,
        edges,
        lines_of_plane,
    };
    let candidates = Candidates {
        faces,
        fans,
        arrangements,
        cells,
        boundary_cells,
        cell_count: *first_cell.last().unwrap(),
    };
    (scaffold, candidates)
}

/// Distinct exact points with global ids, and planes known to hold each.
struct Points<N> {
    list: Vec<ExactPoint<N>>,
    /// Each point rounded to f64.
    approx: Vec<[f64; 3]>,
    ids: HashMap<ExactPoint<N>, PointId>,
    on: Vec<Vec<PlaneId>>,
}

impl<N: Number> Points<N> {
    /// The id of `p` (rounded: `approx`), which lies on the planes `on`.
    fn id(
        &mut self,
        p: &ExactPoint<N>,
        approx: [f64; 3],
        on: impl Iterator<Item = PlaneId>,
    ) -> PointId {
        let id = match self.ids.get(p) {
            Some(&id) => id,
            None => {
                let id = PointId(self.list.len() as u32);
                self.ids.insert(p.clone(), id);
                self.list.push(p.clone());
                self.approx.push(approx);
                self.on.push(Vec::new());
                id
            }
        };
        let known = &mut self.on[id.index()];
        for plane in on {
            if !known.contains(&plane) {
                known.push(plane);
            }
        }
        id
    }

    /// The vertices, each with every plane through it (the planes known
    /// to hold it from the complexes; an f64 filter, then the exact test,
    /// for the others).
    fn with_planes(self, planes: &[ExactPlane<N>]) -> Vec<ScaffoldVertex<N>> {
        let approx: Vec<ApproxPlane> = planes.iter().map(ApproxPlane::of).collect();
        let points = self.list.into_par_iter().zip(self.approx).zip(self.on);
        par_counted(points, |((point, f), on)| {
            let through = (0..planes.len())
                .filter(|&q| {
                    on.contains(&PlaneId(q as u32))
                        || planes[q].contains_filtered(&approx[q], &point, f)
                })
                .map(|q| PlaneId(q as u32))
                .collect();
            ScaffoldVertex {
                point,
                rounded: f,
                planes: through,
            }
        })
    }
}

/// True 3D area of a ring on `plane` (f64, a score).
fn area<N: Number>(plane: &ExactPlane<N>, ring: &[PointId], rounded: &[[f64; 3]]) -> f64 {
    let frame = Frame::of(plane);
    let twice =
        crate::exact::twice_area_f64(ring.iter().map(|v| frame.project_f64(&rounded[v.index()])));
    twice.abs() / 2.0 * frame.area_factor()
}

type EdgesAndFans<N> = (
    Vec<ScaffoldLine<N>>,
    Vec<ScaffoldEdge>,
    Vec<Vec<CandidateId>>,
);

/// The distinct lines of the candidates' edges (a line is the set of
/// planes through both ends), the edges grouped by line in order along
/// it, and each edge's fan.
fn edges_and_fans<N: Number>(
    planes: &[ExactPlane<N>],
    vertices: &[ScaffoldVertex<N>],
    faces: &[CandidateFace],
) -> EdgesAndFans<N> {
    let mut fan_of: HashMap<(PointId, PointId), Vec<CandidateId>> = HashMap::default();
    let mut order: Vec<(PointId, PointId)> = Vec::new();
    for (i, face) in faces.iter().enumerate() {
        let ring = &face.outer;
        for k in 0..ring.len() {
            let (u, v) = (ring[k], ring[(k + 1) % ring.len()]);
            let e = (u.min(v), u.max(v));
            let fan = fan_of.entry(e).or_insert_with(|| {
                order.push(e);
                Vec::new()
            });
            fan.push(CandidateId(i as u32));
        }
    }
    let mut line_ids: HashMap<Vec<PlaneId>, LineId> = HashMap::default();
    let mut lines: Vec<ScaffoldLine<N>> = Vec::new();
    let mut on_line: Vec<Vec<(PointId, PointId)>> = Vec::new();
    for &(u, v) in &order {
        let [pu, pv] = [u, v].map(|x| &vertices[x.index()].planes);
        let common: Vec<PlaneId> = pu.iter().filter(|p| pv.contains(p)).copied().collect();
        let id = *line_ids.entry(common.clone()).or_insert_with(|| {
            lines.push(ScaffoldLine {
                line: line_of(planes, &common),
                planes: common,
                extent: None,
            });
            on_line.push(Vec::new());
            LineId(lines.len() as u32 - 1)
        });
        on_line[id.index()].push((u, v));
    }
    let mut edges = Vec::with_capacity(order.len());
    let mut fans = Vec::with_capacity(order.len());
    for (l, segments) in on_line.iter_mut().enumerate() {
        let line = &lines[l].line;
        let direction = bounded3(line.direction());
        let at = |x: PointId| (&vertices[x.index()].point, vertices[x.index()].rounded);
        let cmp = |u: PointId, v: PointId| line.cmp_along_filtered(&direction, at(u), at(v));
        let mut ordered: Vec<[PointId; 2]> = segments
            .iter()
            .map(|&(u, v)| if cmp(u, v).is_lt() { [u, v] } else { [v, u] })
            .collect();
        ordered.sort_by(|a, b| cmp(a[0], b[0]));
        lines[l].extent = Some([ordered[0][0], ordered[ordered.len() - 1][1]]);
        for ends in ordered {
            let mut fan = fan_of[&(ends[0].min(ends[1]), ends[0].max(ends[1]))].clone();
            fan.sort_unstable();
            fan.dedup();
            fans.push(fan);
            edges.push(ScaffoldEdge {
                ends,
                line: LineId(l as u32),
            });
        }
    }
    (lines, edges, fans)
}

/// The line through the planes (two of them not parallel).
fn line_of<N: Number>(planes: &[ExactPlane<N>], through: &[PlaneId]) -> Line<N> {
    through
        .iter()
        .enumerate()
        .find_map(|(i, a)| {
            through[i + 1..]
                .iter()
                .find_map(|b| Line::of(&planes[a.index()], &planes[b.index()]))
        })
        .expect("an edge lies on two planes that are not parallel")
}

/// V, E, F (the unbounded face included) and connected pieces of one
/// plane's facets.
fn figures_of_plane(plane: PlaneId, faces: &[CandidateFace]) -> PlaneArrangement {
    let mine: Vec<&CandidateFace> = faces.iter().filter(|f| f.plane == plane).collect();
    let mut vertices: Vec<PointId> = mine.iter().flat_map(|f| f.outer.iter().copied()).collect();
    vertices.sort_unstable();
    vertices.dedup();
    let mut edges: Vec<(PointId, PointId)> = mine
        .iter()
        .flat_map(|f| {
            (0..f.outer.len()).map(|k| {
                let (u, v) = (f.outer[k], f.outer[(k + 1) % f.outer.len()]);
                (u.min(v), u.max(v))
            })
        })
        .collect();
    edges.sort_unstable();
    edges.dedup();
    let index = |v: &PointId| vertices.binary_search(v).expect("a vertex of the plane");
    let mut pieces = petgraph::unionfind::UnionFind::new(vertices.len());
    for (u, v) in &edges {
        pieces.union(index(u), index(v));
    }
    let components = (0..vertices.len()).filter(|&i| pieces.find(i) == i).count();
    PlaneArrangement {
        plane,
        vertices: vertices.len(),
        edges: edges.len(),
        faces: mine.len() + 1,
        components,
    }
}

#[cfg(test)]
mod tests;
