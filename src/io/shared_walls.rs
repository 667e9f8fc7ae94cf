//! Walls that two parts of a building share over part of their extent.
//!
//! The parts of a CityJSON building are closed solids of their own, so
//! where two touch, each has a wall on the common plane, facing the other
//! way. Walls with the same corners cancel outright (`cancel_shared_faces`
//! in the reader); a lower annex against a taller block shares only part
//! of the block's wall, and that part lies inside the building. Here the
//! faces of one plane facing opposite ways cancel where they overlap: each
//! side keeps what the other does not cover (the block's wall keeps the
//! strips above and below the annex), computed as a 2D polygon difference
//! in the plane ([`i_overlay`]). Corners of the result that are corners of
//! the input keep their coordinates exactly, and corners along straight
//! edges are kept; new ones (where an edge of one side crosses an edge of
//! the other) are put on the plane. Then every edge that another face's
//! corner lies on is split there, joining the parts' faces (the corner
//! where an annex's roof meets the block's wall is a corner of the wall's
//! remains only after that; this is not counted as a repair of the file).

use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::core::solver::Solver;
use i_overlay::float::overlay::{FloatOverlay, OverlayOptions};
use i_overlay::float::single::SingleFloatOverlay;

use crate::geometry::vector::{add, cross, dot, norm, scale};
use crate::io::model::{Polygon3, Semantic};
use crate::mesh::Point3;

/// A face's plane: unit normal (Newell's, oriented by the outer ring) and
/// the mean of `normal · corner` over its corners.
fn plane(polygon: &Polygon3) -> Option<(Point3, f64)> {
    let ring = &polygon.outer;
    let mut n = [0.0; 3];
    for (i, a) in ring.iter().enumerate() {
        let b = ring[(i + 1) % ring.len()];
        n = add(n, cross(*a, b));
    }
    let length = norm(n);
    (length > 0.0).then(|| {
        let n = scale(n, 1.0 / length);
        let d = ring.iter().map(|p| dot(n, *p)).sum::<f64>() / ring.len() as f64;
        (n, d)
    })
}

/// An orthonormal frame (u, v) of the plane with unit normal `n`, with
/// u × v = n, so that a ring facing `n` turns counter-clockwise in it.
fn frame(n: Point3) -> (Point3, Point3) {
    let helper = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let u = cross(helper, n);
    let u = scale(u, 1.0 / norm(u));
    (u, cross(n, u))
}

fn signed_area(ring: &[[f64; 2]]) -> f64 {
    let mut twice = 0.0;
    for (i, a) in ring.iter().enumerate() {
        let b = ring[(i + 1) % ring.len()];
        twice +=
            (a[0] - ring[0][0]) * (b[1] - ring[0][1]) - (b[0] - ring[0][0]) * (a[1] - ring[0][1]);
    }
    twice / 2.0
}

/// Cancels the overlapping parts of coplanar faces facing opposite ways
/// (within `tolerance`: every corner of each within it of the other's
/// plane). Returns the faces, those that overlapped nothing unchanged and
/// in their order, then the remains of those that did, and how many faces
/// were cut.
pub(super) fn cancel_overlaps(polygons: Vec<Polygon3>, tolerance: f64) -> (Vec<Polygon3>, usize) {
    let planes: Vec<Option<(Point3, f64)>> = polygons.iter().map(plane).collect();
    let n = polygons.len();
    let mut sets = petgraph::unionfind::UnionFind::<usize>::new(n);
    let mut paired = vec![false; n];
    let near = |p: &Polygon3, (normal, offset): (Point3, f64)| {
        p.outer
            .iter()
            .chain(p.holes.iter().flatten())
            .all(|c| (dot(normal, *c) - offset).abs() <= tolerance)
    };
    for i in 0..n {
        let Some(a) = planes[i] else { continue };
        for j in i + 1..n {
            let Some(b) = planes[j] else { continue };
            if dot(a.0, b.0) > -0.999 || !near(&polygons[j], a) || !near(&polygons[i], b) {
                continue;
            }
            let (u, v) = frame(a.0);
            let flat = |p: &Polygon3| contours(p, u, v);
            let common = flat(&polygons[i]).overlay(
                &flat(&polygons[j]),
                OverlayRule::Intersect,
                FillRule::NonZero,
            );
            let area: f64 = common
                .iter()
                .flatten()
                .map(|ring| signed_area(ring).abs())
                .sum();
            if area > tolerance * tolerance {
                sets.union(i, j);
                paired[i] = true;
                paired[j] = true;
            }
        }
    }
    if !paired.contains(&true) {
        return (polygons, 0);
    }
    let labels = sets.into_labeling();
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for i in (0..n).filter(|&i| paired[i]) {
        groups.entry(labels[i]).or_default().push(i);
    }
    let cut = paired.iter().filter(|&&p| p).count();
    let mut out: Vec<Polygon3> = (0..n)
        .filter(|&i| !paired[i])
        .map(|i| polygons[i].clone())
        .collect();
    for members in groups.values() {
        out.extend(remains(&polygons, &planes, members));
    }
    (crate::io::repair::join_t_junctions(out, tolerance), cut)
}

/// A face's rings in the frame (u, v), outer first.
fn contours(p: &Polygon3, u: Point3, v: Point3) -> Vec<Vec<[f64; 2]>> {
    std::iter::once(&p.outer)
        .chain(&p.holes)
        .map(|ring| ring.iter().map(|c| [dot(u, *c), dot(v, *c)]).collect())
        .collect()
}

/// What is left of a group of coplanar faces facing opposite ways, each
/// side less what the other covers.
fn remains(
    polygons: &[Polygon3],
    planes: &[Option<(Point3, f64)>],
    members: &[usize],
) -> Vec<Polygon3> {
    let (normal, offset) = planes[members[0]].expect("a paired face has a plane");
    let (u, v) = frame(normal);
    let corners: Vec<Point3> = members
        .iter()
        .flat_map(|&i| {
            polygons[i]
                .outer
                .iter()
                .chain(polygons[i].holes.iter().flatten())
        })
        .copied()
        .collect();
    let flat: Vec<[f64; 2]> = corners.iter().map(|c| [dot(u, *c), dot(v, *c)]).collect();
    let extent = flat
        .iter()
        .map(|p| p[0].abs().max(p[1].abs()))
        .fold(1.0, f64::max);
    // A point of the result: an input corner when it is one (the overlay
    // rounds to its integer grid), else the point of the plane.
    let lift = |p: [f64; 2]| -> Point3 {
        let nearest = flat
            .iter()
            .zip(&corners)
            .map(|(q, c)| ((q[0] - p[0]).hypot(q[1] - p[1]), c))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match nearest {
            Some((d, c)) if d <= 1e-9 * extent => *c,
            _ => add(add(scale(u, p[0]), scale(v, p[1])), scale(normal, offset)),
        }
    };
    let side = |facing: bool| -> (Vec<Vec<[f64; 2]>>, Option<Semantic>) {
        let chosen: Vec<usize> = members
            .iter()
            .copied()
            .filter(|&i| (dot(planes[i].expect("paired").0, normal) > 0.0) == facing)
            .collect();
        let semantic = chosen
            .iter()
            .map(|&i| &polygons[i])
            .find_map(|p| p.semantic);
        (
            chosen
                .iter()
                .flat_map(|&i| contours(&polygons[i], u, v))
                .collect(),
            semantic,
        )
    };
    let (front, front_semantic) = side(true);
    let (back, back_semantic) = side(false);
    let mut out = Vec::new();
    for (subject, clip, facing, semantic) in [
        (&front, &back, true, front_semantic),
        (&back, &front, false, back_semantic),
    ] {
        // Corners along straight edges are kept: the neighbouring faces
        // have them, and dropping them would make T-junctions.
        let mut options = OverlayOptions::default();
        options.preserve_input_collinear = true;
        options.preserve_output_collinear = true;
        let difference =
            FloatOverlay::with_subj_and_clip_custom(subject, clip, options, Solver::default())
                .overlay(OverlayRule::Difference, FillRule::NonZero);
        for shape in difference {
            let mut rings: Vec<Vec<Point3>> = shape
                .iter()
                .filter(|ring| ring.len() >= 3)
                .enumerate()
                .map(|(k, ring)| {
                    // Outer rings turn the way their side faces, holes the other way.
                    let counter = signed_area(ring) > 0.0;
                    let mut ring: Vec<Point3> = ring.iter().map(|p| lift(*p)).collect();
                    if counter != ((k == 0) == facing) {
                        ring.reverse();
                    }
                    ring
                })
                .collect();
            if rings.is_empty() {
                continue;
            }
            let outer = rings.remove(0);
            out.push(Polygon3 {
                outer,
                holes: rings,
                semantic,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x: [f64; 2], z: [f64; 2], facing_y: bool) -> Polygon3 {
        // A wall in the plane y = 0, facing +y or -y.
        let mut ring = vec![
            [x[0], 0.0, z[0]],
            [x[0], 0.0, z[1]],
            [x[1], 0.0, z[1]],
            [x[1], 0.0, z[0]],
        ];
        if !facing_y {
            ring.reverse();
        }
        Polygon3 {
            semantic: Some(Semantic::Wall),
            ..Polygon3::new(ring)
        }
    }

    fn area(p: &Polygon3) -> Point3 {
        let mut n = [0.0; 3];
        for ring in std::iter::once(&p.outer).chain(&p.holes) {
            for (i, a) in ring.iter().enumerate() {
                n = add(n, cross(*a, ring[(i + 1) % ring.len()]));
            }
        }
        scale(n, 0.5)
    }

    #[test]
    fn a_taller_wall_keeps_what_a_lower_annex_does_not_cover() {
        // The block's wall, 0 ≤ z ≤ 10, and the annex's against it, 1 ≤ z ≤ 6
        // over the same width, facing the other way.
        let block = rect([0.0, 4.0], [0.0, 10.0], true);
        let annex = rect([0.0, 4.0], [1.0, 6.0], false);
        let roof = Polygon3::new(vec![[0.0, 0.0, 6.0], [0.0, -3.0, 6.0], [4.0, -3.0, 6.0]]);
        let (out, cut) = cancel_overlaps(vec![roof.clone(), block, annex], 0.01);
        assert_eq!(cut, 2);
        assert_eq!(out[0], roof);
        let strips = &out[1..];
        assert_eq!(strips.len(), 2, "{strips:?}");
        // Two strips facing +y: 4 × 1 below and 4 × 4 above, with the
        // input's corners where they are corners of the input.
        let mut areas: Vec<Point3> = strips.iter().map(area).collect();
        areas.sort_by(|a, b| a[1].total_cmp(&b[1]));
        for (a, expected) in areas.iter().zip([4.0, 16.0]) {
            assert!(
                (a[1] - expected).abs() < 1e-9 && a[0].abs() < 1e-9 && a[2].abs() < 1e-9,
                "{a:?}"
            );
        }
        assert!(
            strips
                .iter()
                .flat_map(|p| &p.outer)
                .any(|c| *c == [0.0, 0.0, 10.0])
        );
        assert!(
            strips
                .iter()
                .all(|p| p.semantic == Some(Semantic::Wall) && p.outer.iter().all(|c| c[1] == 0.0))
        );
    }

    #[test]
    fn faces_apart_or_facing_the_same_way_are_left_alone() {
        let faces = vec![
            rect([0.0, 4.0], [0.0, 10.0], true),
            rect([0.0, 4.0], [1.0, 6.0], true),
            rect([5.0, 8.0], [0.0, 10.0], false),
        ];
        assert_eq!(cancel_overlaps(faces.clone(), 0.01), (faces, 0));
    }

    #[test]
    fn a_wall_covered_whole_leaves_a_hole_in_the_other() {
        let outer = rect([0.0, 10.0], [0.0, 10.0], true);
        let inner = rect([2.0, 4.0], [2.0, 4.0], false);
        let (out, cut) = cancel_overlaps(vec![outer, inner], 0.01);
        assert_eq!(cut, 2);
        assert_eq!(out.len(), 1, "{out:?}");
        assert_eq!(out[0].holes.len(), 1);
        assert!(
            (area(&out[0])[1] - 96.0).abs() < 1e-9,
            "{:?}",
            area(&out[0])
        );
    }
}
