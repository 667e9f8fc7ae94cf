use super::*;
use crate::candidates::scaffold::ScaffoldParams;
use crate::exact::Rational;

type Q = Rational;

fn plane(n: [f64; 3], d: f64) -> ExactPlane<Q> {
    ExactPlane::from_f64(n, d).unwrap()
}

/// The six faces of the cube [0, 1]³ (outward normals) as planes, each
/// with the zone of its face dilated by `margin`.
fn cube(margin: f64) -> ScaffoldInput<Q> {
    let mut planes = Vec::new();
    let mut zones = Vec::new();
    for axis in 0..3 {
        for upper in [false, true] {
            let mut n = [0.0; 3];
            n[axis] = if upper { 1.0 } else { -1.0 };
            let d = if upper { -1.0 } else { 0.0 };
            planes.push(plane(n, d));
            let corners: Vec<[f64; 3]> = (0..4)
                .map(|k| {
                    let mut p = [0.0; 3];
                    p[axis] = if upper { 1.0 } else { 0.0 };
                    p[(axis + 1) % 3] = (k & 1) as f64;
                    p[(axis + 2) % 3] = (k >> 1) as f64;
                    p
                })
                .collect();
            let basis = Basis::of(n, d, corners[0]);
            zones.push(Zone::Polygons(vec![
                ZonePolygon::dilated_hull(basis, &corners, margin).unwrap(),
            ]));
        }
    }
    ScaffoldInput {
        planes,
        adjacency: Vec::new(),
        bounding_box: [[-0.5; 3], [1.5; 3]],
        zones,
    }
}

fn local() -> ScaffoldParams {
    ScaffoldParams {
        extent: crate::candidates::scaffold::Extent::Local,
        ..Default::default()
    }
}

/// The candidates lying on the cube's faces (their area inside [0, 1]²), by plane.
fn cube_face_area(scaffold: &Scaffold<Q>, candidates: &Candidates) -> Vec<f64> {
    let mut area = vec![0.0; 6];
    for face in &candidates.faces {
        let inside = face.outer.iter().all(|v| {
            let p = scaffold.vertices[v.index()].point.to_f64();
            p.iter().all(|c| (0.0..=1.0).contains(c))
        });
        if inside {
            area[face.plane.index()] += face.area;
        }
    }
    area
}

#[test]
fn a_cube_of_local_planes_is_a_union_of_cells() {
    let input = cube(0.25);
    let (scaffold, candidates, figures) = partition(&input, &local()).unwrap();
    scaffold.sanity_check();
    for area in cube_face_area(&scaffold, &candidates) {
        assert!(
            (area - 1.0).abs() < 1e-12,
            "a cube face is tiled by facets: {area}"
        );
    }
    assert_eq!(figures.parts, 1);
    // The cube's faces close: every edge of a candidate inside the cube's
    // faces has another candidate beside it.
    let on_cube = |v: &PointId| {
        let p = scaffold.vertices[v.index()].point.to_f64();
        p.iter().all(|c| (0.0..=1.0).contains(c))
    };
    for (e, fan) in candidates.fans.iter().enumerate() {
        let ends = scaffold.edges[e].ends;
        if ends.iter().all(on_cube) {
            assert!(
                fan.len() >= 2,
                "edge {e} of the cube has a fan of {}",
                fan.len()
            );
        }
    }
}

#[test]
fn the_complex_tiles_its_box_and_stays_convex() {
    let input = cube(0.25);
    let part = parts::parts(6, &|p| &input.zones[p], input.bounding_box, 0.05);
    let zone = |p: usize| &input.zones[p];
    let (complex, splits) = build_part(&input, &part[0], &zone, None).unwrap();
    let volume = (0..3).fold(Q::from_i64(6), |v, i| {
        v.mul(&exact_side::<Q>(part[0].bounds, i))
    });
    complex.sanity_check(&volume);
    assert!(splits >= 6);
}
