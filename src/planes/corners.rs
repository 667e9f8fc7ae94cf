//! Near-concurrent corners made exactly concurrent: a modelling step
//! between the fitted planes and the scaffold.
//!
//! Planes fitted from a mesh are never exactly concurrent, so where four
//! or more of them meet (the eave corners of a hip roof: two walls and two
//! roof planes) the exact scaffold has several corner points a fraction of
//! a micrometre, or a few centimetres for noisy data, apart: the model
//! gets tiny edges and extra vertices, and rounding its file can break it.
//! Here such corners become one exact point:
//!
//! 1. **Corners and clusters.** Every triple of pairwise adjacent planes
//!    whose unit normals are not nearly dependent has an f64 corner point;
//!    corners within the tolerance of each other (chained) form a cluster,
//!    and a cluster of four or more planes is a near-concurrent corner.
//! 2. **Normals.** Each plane of a cluster is regularised within
//!    [`CornerParams::angle_degrees`]: a wall (normal within the angle of
//!    horizontal) becomes exactly vertical, a flat roof or floor exactly
//!    horizontal, and a sloped roof whose horizontal direction is within
//!    the angle of an adjacent wall's normal gets that direction exactly
//!    (the roof then meets the wall in an exactly horizontal eave). Normals
//!    are rounded to multiples of 2^-24 (of a unit normal) so that exact
//!    numbers stay small, and each plane turns about the centroid of its
//!    regions, where its fit is best.
//! 3. **Offsets.** The clusters are visited in breadth-first order through
//!    shared planes. Each gets one exact point: the least-squares point of
//!    its planes, held on the planes already settled by earlier clusters
//!    (their common point, line or plane); every other plane of the
//!    cluster is moved (normal kept) to pass through it. A cluster whose
//!    point would move a plane by more than the tolerance, or a settled
//!    plane at all, is left as it is; otherwise it is merged and its
//!    planes are settled.
//! 4. **Shared lines.** Three pairwise adjacent planes whose normals are
//!    nearly dependent (no two nearly parallel) have nearly parallel
//!    lines and no well-defined corner; where the third passes within the
//!    tolerance of the other two's line (at the point of it nearest their
//!    regions' centroids, or at a cluster that holds the other two), the
//!    three are nearly one line: a roof's ridge on the top of a wall that
//!    rises from it. Left so, the two roofs and the wall meet in a sliver
//!    a fraction of a millimetre wide, which rounding for a file folds.
//!    One of them (the one that turns least, within the angle, but never
//!    an exactly vertical or horizontal plane) turns about its pivot so
//!    that the three normals are exactly dependent; a cluster holding two
//!    of them takes the third too, so its one point puts all three
//!    through one line; a line no cluster made is then made by moving,
//!    normal kept, a plane no cluster settled (the smallest first, within
//!    the tolerance) through the line of the other two.
//!
//! A plane that is exactly another's reverse (the two sides of a wall two
//! building parts share, which regularisation makes one plane: see
//! [`crate::analysis::supporting`]) takes no part of its own: the first of the two
//! stands in for both, with both one's adjacencies, and the other is set
//! to its reverse at the end, so the two stay one plane.
//!
//! Round a hip roof the four eave corners form a cycle: with the normals
//! as fitted, the fourth corner's condition follows from the other three
//! only approximately, and no small change of offsets makes all four hold
//! (measured on a noise-free hip: changes of 1–4 m). With walls exactly
//! vertical and each roof aligned with its wall, each eave is exactly
//! horizontal, the first corner fixes the eave height, the next two carry
//! it round along the settled eaves, and the fourth holds exactly.
//!
//! The tolerance and the angle are modelling parameters
//! ([`crate::pipeline::params::Params::corners`]), used only to choose what to
//! change; the merged corners are then equal by exact arithmetic, and the
//! scaffold, the partition and the output give each one vertex.

use serde::{Deserialize, Serialize};

use crate::exact::{self, ExactPlane, ExactPoint, Line, Number, triple_point};
use crate::geometry::vector::{cross, dot, norm};
use crate::geometry::{Check, Distance, OutOfRange, Range, first_out_of_range};
use crate::planes::PlaneId;
use crate::planes::grid::{coincides, grid, through};
use crate::planes::regularity::{RegularityFigures, RegularityParams, regularise};

/// Corner merging's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CornerParams {
    /// Corner points within this distance of each other are one corner;
    /// no plane moves by more (default a quarter of the mean edge length;
    /// 0 turns corner merging off).
    pub tolerance: Distance,
    /// Normals within this angle of vertical, horizontal or an adjacent
    /// wall's direction are regularised (degrees).
    pub angle_degrees: f64,
}

impl Default for CornerParams {
    fn default() -> Self {
        CornerParams {
            tolerance: Distance::MeanEdgeLength(0.25),
            angle_degrees: 2.0,
        }
    }
}

impl CornerParams {
    /// Checks the tolerance (>= 0 and finite) and the angle (in [0, 45)).
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        first_out_of_range(self.checks())
    }

    /// Each checked field with its value and range.
    pub(crate) fn checks(&self) -> Vec<Check> {
        let (name, tolerance) = self.tolerance.named([
            "corners.tolerance.mean_edge_length",
            "corners.tolerance.absolute",
        ]);
        vec![
            (name, tolerance, Range::NonNegative),
            (
                "corners.angle_degrees",
                self.angle_degrees,
                Range::SmallAngle,
            ),
        ]
    }
}

/// What corner merging did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct CornerFigures {
    /// Near-concurrent corners found (clusters of four or more planes).
    pub clusters: usize,
    /// Of them, made exactly concurrent.
    pub merged: usize,
    /// Planes whose normal was regularised.
    pub normals_regularised: usize,
    /// Planes left with their fitted normal because the regularised one
    /// would coincide with another plane (exactly, or exactly opposite).
    pub normals_kept: usize,
    /// Planes whose offset was moved to pass through a corner.
    pub planes_moved: usize,
    /// The largest distance a plane moved at its corners, in model units.
    pub largest_change: f64,
    /// Triples of pairwise adjacent planes with nearly dependent normals
    /// that nearly share a line (a roof's ridge on the top of a wall).
    pub lines: usize,
    /// Of them, made to share one line exactly.
    pub lines_shared: usize,
}

/// Triples whose unit normals' determinant is below this make no corner.
const MIN_DETERMINANT: f64 = 1e-3;

/// A plane as f64: unit normal and offset.
type Approx = ([f64; 3], f64);

/// Makes the near-concurrent corners of `planes` (see the module
/// documentation) exactly concurrent. `regions` gives each plane's
/// regions' centroid and area, when it has regions: a plane whose normal
/// is regularised turns about that centroid, where its fit is best (else
/// about the mean of its corners), and a corner's point weighs each plane
/// by its area, so that large planes move least (planes without regions,
/// such as an added ground plane, weigh as much as all the others
/// together). First, when `regularity` asks for it, the normals of the
/// planes with regions are made parallel, orthogonal or symmetric
/// ([`crate::planes::regularity`]); those normals are then kept. A tolerance of 0
/// merges no corner.
pub fn make_concurrent<N: Number>(
    planes: &mut [ExactPlane<N>],
    adjacency: &[[PlaneId; 2]],
    regions: &[Option<([f64; 3], f64)>],
    tolerance: f64,
    angle_degrees: f64,
    regularity: &RegularityParams,
) -> (CornerFigures, RegularityFigures) {
    let corners = !tolerance.is_nan() && tolerance > 0.0 && planes.len() >= 4;
    if !corners && !regularity.any() {
        return (CornerFigures::default(), RegularityFigures::default());
    }
    // A plane that is exactly another's reverse (the two sides of a wall
    // two building parts share, made one plane by regularisation) stands
    // in for both: its twin takes no part, and follows it at the end.
    let twin_of: Vec<Option<usize>> = (0..planes.len())
        .map(|i| {
            let reverse = planes[i].flipped();
            (0..i).find(|&j| planes[j] == reverse)
        })
        .collect();
    let stand_in = |i: usize| twin_of[i].unwrap_or(i);
    let adjacency: Vec<[PlaneId; 2]> = adjacency
        .iter()
        .map(|&[a, b]| [a, b].map(|p| PlaneId(stand_in(p.index()) as u32)))
        .filter(|[a, b]| a != b)
        .collect();
    let (fixed, regular) = regularise(planes, regions, &twin_of, angle_degrees, regularity);
    let figures = if corners {
        let sites = Sites {
            regions,
            fixed: &fixed,
        };
        concurrent(planes, &adjacency, &sites, tolerance, angle_degrees)
    } else {
        CornerFigures::default()
    };
    for (i, twin) in twin_of.iter().enumerate() {
        if let Some(j) = twin {
            planes[i] = planes[*j].flipped();
        }
    }
    (figures, regular)
}

/// What [`concurrent`] knows of each plane beyond its equation.
struct Sites<'a> {
    /// Its regions' centroid and area, when it has regions.
    regions: &'a [Option<([f64; 3], f64)>],
    /// Its normal on the grid when regularity set it (kept as it is).
    fixed: &'a [Option<[f64; 3]>],
}

/// [`make_concurrent`] once twins stand in for each other (a twin has no
/// adjacency, so no corner).
fn concurrent<N: Number>(
    planes: &mut [ExactPlane<N>],
    adjacency: &[[PlaneId; 2]],
    sites: &Sites,
    tolerance: f64,
    angle_degrees: f64,
) -> CornerFigures {
    let mut figures = CornerFigures::default();
    let approx: Vec<Approx> = planes.iter().map(ExactPlane::to_f64).collect();
    let adjacent = adjacency_lists(planes.len(), adjacency);
    let corners = corners(&approx, &adjacent);
    let clusters: Vec<(Vec<usize>, [f64; 3])> = clusters(&corners, tolerance)
        .into_iter()
        .filter_map(|members| {
            let mut planes: Vec<usize> = members.iter().flat_map(|&k| corners[k].0).collect();
            planes.sort_unstable();
            planes.dedup();
            let n = members.len() as f64;
            let centre =
                [0, 1, 2].map(|i| members.iter().map(|&k| corners[k].1[i]).sum::<f64>() / n);
            (planes.len() >= 4).then_some((planes, centre))
        })
        .collect();
    figures.clusters = clusters.len();
    // In an order of their places, not of the planes' numbers (which
    // follow the input's order): the greedy pass below depends on it.
    let place = |centre: &[f64; 3]| centre.map(|c| (c / tolerance).floor() as i64);
    let mut clusters = clusters;
    clusters.sort_by(|a, b| {
        place(&a.1)
            .cmp(&place(&b.1))
            .then(a.0.len().cmp(&b.0.len()))
    });
    let lines = near_lines(&approx, &adjacent, sites.regions, &mut clusters, tolerance);
    figures.lines = lines.len();

    // Normals, each plane turning about its centre (or the mean of its
    // cluster corners).
    let mut pivots: Vec<Option<([f64; 3], f64)>> = vec![None; planes.len()];
    for (members, centre) in &clusters {
        for &i in members {
            let (sum, count) = pivots[i].get_or_insert(([0.0; 3], 0.0));
            (0..3).for_each(|k| sum[k] += centre[k]);
            *count += 1.0;
        }
    }
    let sin = angle_degrees.to_radians().sin();
    let cos = angle_degrees.to_radians().cos();
    let regions = sites.regions;
    let walls: Vec<Option<[f64; 3]>> = approx
        .iter()
        .zip(sites.fixed)
        .map(|((n, _), fixed)| match fixed {
            Some(g) => (g[2] == 0.0).then_some(*g),
            None => (n[2].abs() <= sin).then(|| wall_normal(*n)).flatten(),
        })
        .collect();
    let pivot = |i: usize| match regions.get(i).copied().flatten() {
        Some((centre, _)) => Some(centre),
        None => pivots[i].map(|(sum, count)| sum.map(|c| c / count)),
    };
    for i in 0..planes.len() {
        let Some(pivot) = pivots[i].and(pivot(i)) else {
            continue;
        };
        if sites.fixed[i].is_some() {
            continue;
        }
        let (n, _) = approx[i];
        let normal = if let Some(w) = walls[i] {
            w
        } else if n[2].abs() >= cos {
            [0.0, 0.0, n[2].signum()]
        } else {
            roof_normal(n, adjacent[i].iter().filter_map(|&j| walls[j]), cos)
        };
        if let Some(plane) = through::<N>(normal, pivot) {
            // A plane made to coincide with another (the two sides of a
            // thin wall, once both are exactly vertical) keeps its fit:
            // coincident planes share one set of facets in the partition.
            if coincides(planes, i, &plane) {
                figures.normals_kept += 1;
            } else if plane != planes[i] {
                figures.normals_regularised += 1;
                planes[i] = plane;
            }
        }
    }

    // Three planes that nearly share a line get exactly dependent normals,
    // so that a cluster's one point puts all three through one line.
    for line in &lines {
        make_dependent(planes, *line, sites.fixed, &pivot, angle_degrees);
    }

    // Offsets, cluster by cluster in breadth-first order through shared planes.
    let total: f64 = regions.iter().flatten().map(|(_, a)| a).sum();
    let weights: Vec<f64> = (0..planes.len())
        .map(|i| match regions.get(i).copied().flatten() {
            Some((_, area)) if area > 0.0 => area,
            _ => total.max(1.0),
        })
        .collect();
    let mut settled = vec![false; planes.len()];
    for c in breadth_first(&clusters, planes.len()) {
        let members = &clusters[c].0;
        let Some(point) = cluster_point(planes, members, &settled, &weights) else {
            continue;
        };
        let mut moves = Vec::new();
        let mut merged = true;
        for &i in members {
            if planes[i].contains(&point) {
                continue;
            }
            let [a, b, c, d] = planes[i].coefficients().clone();
            let value = planes[i].eval(&point);
            let norm = [&a, &b, &c]
                .map(|x| x.to_f64().powi(2))
                .iter()
                .sum::<f64>()
                .sqrt();
            let change = value.to_f64().abs() / norm;
            match ExactPlane::from_coefficients([a, b, c, d.sub(&value)]) {
                Some(moved) if !settled[i] && change <= tolerance => moves.push((i, moved, change)),
                _ => merged = false,
            }
        }
        // A cluster that cannot merge whole leaves its planes as they are.
        if !merged {
            continue;
        }
        for (i, plane, change) in moves {
            planes[i] = plane;
            figures.planes_moved += 1;
            figures.largest_change = figures.largest_change.max(change);
        }
        members.iter().for_each(|&i| settled[i] = true);
        figures.merged += 1;
    }
    // A line not shared yet: a plane no cluster settled moves (normal
    // kept) through the line of the other two, the smallest first.
    for &line in &lines {
        if share_line(planes, line) {
            continue;
        }
        let mut order = [0, 1, 2];
        order.sort_by(|&x, &y| {
            weights[line[x]]
                .total_cmp(&weights[line[y]])
                .then(x.cmp(&y))
        });
        for j in order.into_iter().filter(|&j| !settled[line[j]]) {
            let (k, a, b) = (line[j], line[(j + 1) % 3], line[(j + 2) % 3]);
            let Some(moved) = through_line(planes, a, b, k) else {
                continue;
            };
            let change = distance_between(&planes[k], &moved);
            if change <= tolerance {
                planes[k] = moved;
                figures.planes_moved += 1;
                figures.largest_change = figures.largest_change.max(change);
                line.iter().for_each(|&i| settled[i] = true);
                break;
            }
        }
    }
    figures.lines_shared = lines.iter().filter(|l| share_line(planes, **l)).count();
    figures
}

/// Triples of pairwise adjacent planes whose normals are nearly dependent,
/// no two nearly parallel, so that their lines are nearly parallel: those
/// whose lines are nearly one (a roof's ridge on the top of a wall), as the
/// third plane passes within `tolerance` of the line of the other two at
/// the point of that line nearest their regions' centroids, or of a
/// cluster that holds the other two. Where a cluster holds two of them and
/// its centre lies within `tolerance` of the third, the third joins it.
fn near_lines(
    planes: &[Approx],
    adjacent: &[Vec<usize>],
    regions: &[Option<([f64; 3], f64)>],
    clusters: &mut [(Vec<usize>, [f64; 3])],
    tolerance: f64,
) -> Vec<[usize; 3]> {
    let near = |k: usize, p: [f64; 3]| (dot(planes[k].0, p) + planes[k].1).abs() <= tolerance;
    let mut lines = Vec::new();
    for a in 0..planes.len() {
        for &b in adjacent[a].iter().filter(|&&b| b > a) {
            for &c in adjacent[b].iter().filter(|&&c| c > b) {
                let n = [a, b, c].map(|i| planes[i].0);
                if adjacent[a].binary_search(&c).is_err()
                    || determinant(n[0], n[1], n[2]).abs() >= MIN_DETERMINANT
                    || (0..3).any(|k| norm(cross(n[k], n[(k + 1) % 3])) < MIN_DETERMINANT)
                {
                    continue;
                }
                let centroids: Vec<[f64; 3]> = [a, b, c]
                    .iter()
                    .filter_map(|&i| regions.get(i).copied().flatten().map(|(p, _)| p))
                    .collect();
                let mut joined = !centroids.is_empty() && {
                    let m = centroids.len() as f64;
                    let mean = [0, 1, 2].map(|k| centroids.iter().map(|p| p[k]).sum::<f64>() / m);
                    let u = cross(n[0], n[1]);
                    let across = (u, -dot(u, mean));
                    point(&planes[a], &planes[b], &across).is_some_and(|p| near(c, p))
                };
                for (members, centre) in clusters.iter_mut() {
                    let missing: Vec<usize> = [a, b, c]
                        .into_iter()
                        .filter(|i| members.binary_search(i).is_err())
                        .collect();
                    match missing[..] {
                        [] => joined = true,
                        [k] if near(k, *centre) => {
                            let at = members.partition_point(|&i| i < k);
                            members.insert(at, k);
                            joined = true;
                        }
                        _ => {}
                    }
                }
                if joined {
                    lines.push([a, b, c]);
                }
            }
        }
    }
    lines
}

/// Turns one plane of `line` about its pivot so that the three normals are
/// exactly dependent: the one that turns least, within `angle_degrees`,
/// among those regularity did not fix and that are neither exactly
/// vertical nor exactly horizontal (those stay so). Nothing when none can.
fn make_dependent<N: Number>(
    planes: &mut [ExactPlane<N>],
    line: [usize; 3],
    fixed: &[Option<[f64; 3]>],
    pivot: &impl Fn(usize) -> Option<[f64; 3]>,
    angle_degrees: f64,
) {
    let normals = line.map(|i| planes[i].normal());
    let levelled = |n: &[N; 3]| n[2].is_zero() || (n[0].is_zero() && n[1].is_zero());
    let length = |n: &[N; 3]| norm(n.each_ref().map(Number::to_f64));
    let mut best: Option<(f64, usize, [N; 3])> = None;
    for k in 0..3 {
        let n = &normals[k];
        if fixed[line[k]].is_some() || levelled(n) {
            continue;
        }
        let m = exact::cross(&normals[(k + 1) % 3], &normals[(k + 2) % 3]);
        let off = exact::dot(n, &m);
        if off.is_zero() {
            return;
        }
        let sine = off.to_f64().abs() / (length(n) * length(&m));
        if sine <= angle_degrees.to_radians().sin() && best.as_ref().is_none_or(|b| sine < b.0) {
            let along = off.div(&exact::dot(&m, &m));
            best = Some((sine, k, [0, 1, 2].map(|c| n[c].sub(&along.mul(&m[c])))));
        }
    }
    let Some((_, k, normal)) = best else {
        return;
    };
    let i = line[k];
    let Some(point) = pivot(i).and_then(ExactPoint::<N>::from_f64) else {
        return;
    };
    let offset = exact::dot(&normal, &point.coords).neg();
    let [a, b, c] = normal;
    if let Some(plane) = ExactPlane::from_coefficients([a, b, c, offset])
        && !coincides(planes, i, &plane)
    {
        planes[i] = plane;
    }
}

/// Plane `k` moved (normal kept) to hold the line of planes `a` and `b`;
/// None when its normal is not exactly dependent on theirs.
fn through_line<N: Number>(
    planes: &[ExactPlane<N>],
    a: usize,
    b: usize,
    k: usize,
) -> Option<ExactPlane<N>> {
    let line = Line::of(&planes[a], &planes[b])?;
    if !exact::dot(&planes[k].normal(), line.direction()).is_zero() {
        return None;
    }
    let [x, y, z, d] = planes[k].coefficients().clone();
    let value = planes[k].eval(line.point());
    ExactPlane::from_coefficients([x, y, z, d.sub(&value)])
}

/// The distance between two parallel planes (the first's normal).
fn distance_between<N: Number>(p: &ExactPlane<N>, q: &ExactPlane<N>) -> f64 {
    let (n, d) = p.to_f64();
    let (m, e) = q.to_f64();
    (d - e * dot(n, m).signum()).abs()
}

/// Whether the three planes of `line` share one line exactly.
fn share_line<N: Number>(planes: &[ExactPlane<N>], [a, b, c]: [usize; 3]) -> bool {
    Line::of(&planes[a], &planes[b]).is_some_and(|line| {
        exact::dot(&planes[c].normal(), line.direction()).is_zero()
            && planes[c].contains(line.point())
    })
}

/// The exact point a cluster's planes are to pass through: on every
/// settled plane (their common point when three of them have independent
/// normals, else the point of their line or plane nearest the rest),
/// otherwise where the weighted least squares of the planes' distances
/// puts it.
fn cluster_point<N: Number>(
    planes: &[ExactPlane<N>],
    members: &[usize],
    settled: &[bool],
    weights: &[f64],
) -> Option<ExactPoint<N>> {
    let fixed: Vec<usize> = members.iter().copied().filter(|&i| settled[i]).collect();
    if let Some(t) = independent_triple(planes, &fixed) {
        return triple_point(&planes[t[0]], &planes[t[1]], &planes[t[2]]);
    }
    let approx: Vec<(Approx, f64)> = members
        .iter()
        .map(|&i| (planes[i].to_f64(), weights[i]))
        .collect();
    let unit = |i: usize| planes[i].to_f64();
    let free = least_squares(&approx)?;
    // The settled planes' flat: a line of two independent ones, or one plane.
    let pair = fixed.iter().enumerate().find_map(|(k, &i)| {
        fixed[k + 1..]
            .iter()
            .find(|&&j| norm(cross(unit(i).0, unit(j).0)) >= MIN_DETERMINANT)
            .map(|&j| (i, j))
    });
    match (pair, fixed.first()) {
        (Some((i, j)), _) => {
            // The least-squares point along the line, then exactly on it:
            // the line meets the plane through that point across it.
            let (ni, nj) = (unit(i).0, unit(j).0);
            let u = cross(ni, nj);
            let on = point(&unit(i), &unit(j), &(u, -dot(u, free)))?;
            let (mut num, mut den) = (0.0, 0.0);
            for ((n, d), w) in &approx {
                let (a, b) = (dot(*n, on) + d, dot(*n, u));
                num += w * a * b;
                den += w * b * b;
            }
            let t = if den > 0.0 { -num / den } else { 0.0 };
            let x = [0, 1, 2].map(|k| on[k] + t * u[k]);
            let across = through::<N>(u, x)?;
            triple_point(&planes[i], &planes[j], &across)
        }
        (None, Some(&i)) => {
            // The least-squares point projected exactly onto the plane.
            let x = ExactPoint::<N>::from_f64(free)?;
            let n = planes[i].normal();
            let scale = planes[i].eval(&x).div(&exact::dot(&n, &n));
            Some(ExactPoint {
                coords: [0, 1, 2].map(|k| x.coords[k].sub(&scale.mul(&n[k]))),
            })
        }
        (None, None) => ExactPoint::from_f64(free),
    }
}

/// Three of `members` with independent normals (the most independent).
fn independent_triple<N: Number>(
    planes: &[ExactPlane<N>],
    members: &[usize],
) -> Option<[usize; 3]> {
    let unit: Vec<[f64; 3]> = members.iter().map(|&i| planes[i].to_f64().0).collect();
    let mut best: Option<(f64, [usize; 3])> = None;
    for x in 0..members.len() {
        for y in x + 1..members.len() {
            for z in y + 1..members.len() {
                let det = determinant(unit[x], unit[y], unit[z]).abs();
                if det >= MIN_DETERMINANT && best.is_none_or(|(b, _)| det > b) {
                    best = Some((det, [members[x], members[y], members[z]]));
                }
            }
        }
    }
    best.map(|(_, t)| t)
}

/// The point nearest the planes in weighted least squares (unit
/// normals), None when they do not fix one.
fn least_squares(planes: &[(Approx, f64)]) -> Option<[f64; 3]> {
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for ((n, d), w) in planes {
        let v = nalgebra::Vector3::from(*n);
        m += v * v.transpose() * *w;
        r -= v * (*d * *w);
    }
    let x = m.lu().solve(&r)?;
    let x = [x[0], x[1], x[2]];
    x.iter().all(|c| c.is_finite()).then_some(x)
}

/// A wall's normal: horizontal, unit, on the grid; None for a horizontal plane.
fn wall_normal(n: [f64; 3]) -> Option<[f64; 3]> {
    let length = n[0].hypot(n[1]);
    (length > 0.0).then(|| on_grid([n[0] / length, n[1] / length, 0.0]))
}

/// A sloped roof's normal: its horizontal part turned onto the best
/// aligned wall's normal within the angle (`cos` its cosine), on the grid.
fn roof_normal(n: [f64; 3], walls: impl Iterator<Item = [f64; 3]>, cos: f64) -> [f64; 3] {
    let length = n[0].hypot(n[1]);
    let horizontal = [n[0] / length, n[1] / length];
    let best = walls
        .map(|w| (w[0] * horizontal[0] + w[1] * horizontal[1], w))
        .filter(|(alignment, _)| *alignment >= cos)
        .max_by(|a, b| a.0.total_cmp(&b.0));
    match best {
        // Grid values times grid values are exact in f64, so the roof's
        // horizontal part is exactly parallel to the wall's normal.
        Some((_, w)) => {
            let k = grid(length);
            [w[0] * k, w[1] * k, grid(n[2])]
        }
        None => on_grid(n),
    }
}

fn on_grid(n: [f64; 3]) -> [f64; 3] {
    n.map(grid)
}

fn adjacency_lists(n: usize, adjacency: &[[PlaneId; 2]]) -> Vec<Vec<usize>> {
    let mut adjacent = vec![Vec::new(); n];
    for [a, b] in adjacency {
        let (a, b) = (a.index(), b.index());
        if a != b && a < n && b < n {
            adjacent[a].push(b);
            adjacent[b].push(a);
        }
    }
    for list in &mut adjacent {
        list.sort_unstable();
        list.dedup();
    }
    adjacent
}

/// Every triple of pairwise adjacent planes with a well-defined point.
fn corners(planes: &[Approx], adjacent: &[Vec<usize>]) -> Vec<([usize; 3], [f64; 3])> {
    let mut out = Vec::new();
    for a in 0..planes.len() {
        for &b in adjacent[a].iter().filter(|&&b| b > a) {
            for &c in adjacent[b].iter().filter(|&&c| c > b) {
                if adjacent[a].binary_search(&c).is_ok()
                    && let Some(p) = point(&planes[a], &planes[b], &planes[c])
                {
                    out.push(([a, b, c], p));
                }
            }
        }
    }
    out
}

fn determinant(p: [f64; 3], q: [f64; 3], r: [f64; 3]) -> f64 {
    dot(p, cross(q, r))
}

/// The point of three planes (Cramer's rule), None when their normals are
/// nearly dependent.
fn point(p: &Approx, q: &Approx, r: &Approx) -> Option<[f64; 3]> {
    let (qr, rp, pq) = (cross(q.0, r.0), cross(r.0, p.0), cross(p.0, q.0));
    let det = dot(p.0, qr);
    if det.abs() < MIN_DETERMINANT {
        return None;
    }
    Some([0, 1, 2].map(|i| -(p.1 * qr[i] + q.1 * rp[i] + r.1 * pq[i]) / det))
}

/// Corners within `tolerance` of each other, chained (a grid of cells of
/// the tolerance's size finds the neighbours); clusters of one left out.
fn clusters(corners: &[([usize; 3], [f64; 3])], tolerance: f64) -> Vec<Vec<usize>> {
    let mut sets = petgraph::unionfind::UnionFind::<usize>::new(corners.len());
    let cell = |p: [f64; 3]| p.map(|c| (c / tolerance).floor() as i64);
    let mut grid: std::collections::HashMap<[i64; 3], Vec<usize>> = Default::default();
    for (k, (_, p)) in corners.iter().enumerate() {
        grid.entry(cell(*p)).or_default().push(k);
    }
    for (k, (_, p)) in corners.iter().enumerate() {
        let [x, y, z] = cell(*p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    for &j in grid.get(&[x + dx, y + dy, z + dz]).into_iter().flatten() {
                        let q = corners[j].1;
                        let d = (0..3).map(|i| (p[i] - q[i]).powi(2)).sum::<f64>().sqrt();
                        if j > k && d <= tolerance {
                            sets.union(k, j);
                        }
                    }
                }
            }
        }
    }
    let mut by_root: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for k in 0..corners.len() {
        by_root.entry(sets.find_mut(k)).or_default().push(k);
    }
    by_root.into_values().filter(|m| m.len() > 1).collect()
}

/// The clusters in breadth-first order through shared planes, each
/// component from its first cluster.
fn breadth_first(clusters: &[(Vec<usize>, [f64; 3])], planes: usize) -> Vec<usize> {
    let mut of_plane: Vec<Vec<usize>> = vec![Vec::new(); planes];
    for (c, (members, _)) in clusters.iter().enumerate() {
        members.iter().for_each(|&i| of_plane[i].push(c));
    }
    let mut seen = vec![false; clusters.len()];
    let mut order = Vec::with_capacity(clusters.len());
    for start in 0..clusters.len() {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let mut queue = std::collections::VecDeque::from([start]);
        while let Some(c) = queue.pop_front() {
            order.push(c);
            for &i in &clusters[c].0 {
                for &next in &of_plane[i] {
                    if !std::mem::replace(&mut seen[next], true) {
                        queue.push_back(next);
                    }
                }
            }
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Rational;

    /// [`make_concurrent`] without regions, at the default angle, without regularity.
    fn merge(
        planes: &mut [ExactPlane<Rational>],
        adjacency: &[[PlaneId; 2]],
        tolerance: f64,
    ) -> CornerFigures {
        make_concurrent(
            planes,
            adjacency,
            &[],
            tolerance,
            2.0,
            &RegularityParams::OFF,
        )
        .0
    }

    /// The planes of a hip roof on a 10 × 6 footprint with eaves at 3 and
    /// slopes of 1 in 1, each slightly off as a fit leaves it: four walls
    /// (x = 0, x = 10, y = 0, y = 6), four roofs, and the adjacency of a
    /// hip house (each wall with its neighbours and every roof, roofs in a
    /// ring).
    fn hip(wobble: f64) -> (Vec<ExactPlane<Rational>>, Vec<[PlaneId; 2]>) {
        let unit = |n: [f64; 3], d: f64| {
            let l = dot(n, n).sqrt();
            (n.map(|c| c / l), d / l)
        };
        let w = wobble;
        let fitted = [
            unit([-1.0, w, 0.0], 0.0),
            unit([0.0, -1.0, w], 0.0),
            unit([1.0, 0.0, -w], -10.0),
            unit([w, 1.0, 0.0], -6.0),
            unit([-1.0, 0.0, 1.0 + w], -3.0),
            unit([0.0, -1.0, 1.0], -3.0 + w),
            unit([1.0 + w, 0.0, 1.0], -13.0),
            unit([0.0, 1.0, 1.0 - w], -9.0),
        ];
        let planes = fitted
            .iter()
            .map(|(n, d)| ExactPlane::from_f64(*n, *d).unwrap())
            .collect();
        let mut adjacency = Vec::new();
        for i in 0..4u32 {
            adjacency.push([PlaneId(i), PlaneId((i + 1) % 4)]);
            adjacency.push([PlaneId(4 + i), PlaneId(4 + (i + 1) % 4)]);
            for j in 0..4u32 {
                adjacency.push([PlaneId(i), PlaneId(4 + j)]);
            }
        }
        (planes, adjacency)
    }

    #[test]
    fn the_four_eave_corners_of_a_hip_roof_become_exact_points() {
        let (mut planes, adjacency) = hip(1e-4);
        // Before: wall 0, wall 1, roof 4 and roof 5 do not meet in a point.
        let p = triple_point(&planes[0], &planes[1], &planes[4]).unwrap();
        assert!(!planes[5].contains(&p));
        let figures = merge(&mut planes, &adjacency, 0.05);
        assert_eq!(figures.clusters, 4, "{figures:?}");
        assert_eq!(figures.merged, 4, "{figures:?}");
        assert!(figures.largest_change < 0.05, "{figures:?}");
        for (wall, next) in [(0, 1), (1, 2), (2, 3), (3, 0)] {
            let (roof, next_roof) = (4 + wall, 4 + next);
            let p = triple_point(&planes[wall], &planes[next], &planes[roof]).unwrap();
            assert!(planes[next_roof].contains(&p), "corner {wall}");
            let [x, y, z] = p.to_f64();
            assert!(
                (z - 3.0).abs() < 0.01 && x.abs().min((x - 10.0).abs()) < 0.01,
                "{x} {y} {z}"
            );
        }
        // Walls exactly vertical.
        for wall in &planes[..4] {
            assert!(wall.coefficients()[2].is_zero());
        }
    }

    #[test]
    fn a_plane_and_its_exact_reverse_stay_one_plane() {
        // Wall 0 given both ways (the wall two parts share), its reverse
        // adjacent to roof 5 only: the wall moves, and its twin with it.
        let (mut planes, mut adjacency) = hip(1e-4);
        planes.push(planes[0].flipped());
        adjacency.push([PlaneId(8), PlaneId(5)]);
        let before = planes[0].clone();
        let figures = merge(&mut planes, &adjacency, 0.05);
        assert_eq!(figures.merged, 4, "{figures:?}");
        assert_ne!(planes[0], before);
        assert_eq!(planes[8], planes[0].flipped());
    }

    /// A plane's regions' centroid and area.
    type Region = Option<([f64; 3], f64)>;

    /// Two roofs meeting in a ridge at x = 5, z = 8 along y, and the wall
    /// x = 5 of a taller part rising from that ridge, fitted a little off:
    /// the wall tilted about z by `wobble` and `gap` away from the ridge.
    /// Each plane has a region about its middle. A fourth plane, the end
    /// wall y = 0, is adjacent to the three when `end` (their corners there
    /// are then a near-concurrent corner), else to none.
    fn ridge_on_wall(
        wobble: f64,
        gap: f64,
        end: bool,
    ) -> (Vec<ExactPlane<Rational>>, Vec<[PlaneId; 2]>, Vec<Region>) {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let l = 1.0f64.hypot(wobble);
        let planes = [
            ([-s, 0.0, s], -3.0 * s),
            ([s, 0.0, s], -13.0 * s),
            ([-1.0 / l, wobble / l, 0.0], (5.0 + gap) / l),
            ([0.0, -1.0, 0.0], 0.0),
        ]
        .map(|(n, d)| ExactPlane::from_f64(n, d).unwrap())
        .to_vec();
        let mut adjacency = vec![
            [PlaneId(0), PlaneId(1)],
            [PlaneId(0), PlaneId(2)],
            [PlaneId(1), PlaneId(2)],
        ];
        if end {
            adjacency.extend((0..3).map(|i| [PlaneId(i), PlaneId(3)]));
        }
        let regions = vec![
            Some(([2.5, 5.0, 5.5], 50.0)),
            Some(([7.5, 5.0, 5.5], 50.0)),
            Some(([5.0, 5.0, 9.0], 10.0)),
            Some(([5.0, 0.0, 5.0], 60.0)),
        ];
        (planes, adjacency, regions)
    }

    #[test]
    fn a_ridge_on_the_top_of_a_wall_becomes_one_line() {
        for end in [false, true] {
            let (mut planes, adjacency, regions) = ridge_on_wall(1e-4, 3e-4, end);
            assert!(!share_line(&planes, [0, 1, 2]));
            let (figures, _) = make_concurrent(
                &mut planes,
                &adjacency,
                &regions,
                0.05,
                2.0,
                &RegularityParams::OFF,
            );
            assert_eq!((figures.lines, figures.lines_shared), (1, 1), "{figures:?}");
            assert_eq!(figures.merged, usize::from(end), "{figures:?}");
            assert!(figures.largest_change < 0.05, "{figures:?}");
            assert!(share_line(&planes, [0, 1, 2]), "end wall {end}");
            // The wall stays exactly vertical: a roof turned instead.
            assert!(planes[2].coefficients()[2].is_zero());
            // The line is the ridge, to the fit's accuracy.
            let line = Line::of(&planes[0], &planes[1]).unwrap();
            let [x, _, z] = line.point().to_f64();
            assert!((x - 5.0).abs() < 1e-2 && (z - 8.0).abs() < 1e-2, "{x} {z}");
        }
    }

    #[test]
    fn a_wall_beyond_the_tolerance_of_the_ridge_stays_apart() {
        let (planes, adjacency, regions) = ridge_on_wall(1e-4, 0.2, false);
        let mut same = planes.clone();
        let (figures, _) = make_concurrent(
            &mut same,
            &adjacency,
            &regions,
            0.05,
            2.0,
            &RegularityParams::OFF,
        );
        assert_eq!(figures.lines, 0, "{figures:?}");
        assert_eq!(same, planes);
    }

    #[test]
    fn nothing_changes_without_a_tolerance_or_beyond_it() {
        let (planes, adjacency) = hip(1e-4);
        let mut same = planes.clone();
        assert_eq!(merge(&mut same, &adjacency, 0.0), CornerFigures::default());
        assert_eq!(same, planes);
        // Corners 1e-4 m apart are not one corner at 1e-7.
        let figures = merge(&mut same, &adjacency, 1e-7);
        assert_eq!(figures.merged, 0, "{figures:?}");
        assert_eq!(same, planes);
    }
}
