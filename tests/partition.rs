//! The adaptive partition (`--extent local`): the true solid of every
//! generator building is a union of its cells, so the candidates can close
//! it; districts fall into one part per house; the candidates grow with
//! the planes far slower than the box extent's.

use crate::common;

use common::{Planes, scaffold_input};
use structura::candidates::arrangement::Candidates;
use structura::candidates::partition::{Basis, Zone, ZonePolygon, partition};
use structura::candidates::scaffold::{Extent, Scaffold, ScaffoldInput, ScaffoldParams};
use structura::exact::Rational;
use structura::synth::{Kind, PolygonalModel, SynthParams, generate};

fn local() -> ScaffoldParams {
    ScaffoldParams {
        extent: Extent::Local,
        ..ScaffoldParams::default()
    }
}

/// The true model's exact planes, each with the zone of its faces: the
/// hull of each face's corners, dilated by 1 % of the model's size.
fn true_input(model: &PolygonalModel) -> ScaffoldInput<Rational> {
    let mut input = scaffold_input::<Rational>(model, Planes::ThroughCorners);
    let margin = 0.01 * model.size();
    input.zones = (0..model.planes.len())
        .map(|p| {
            let plane = &model.planes[p];
            let polygons = model
                .faces
                .iter()
                .filter(|f| f.plane.index() == p)
                .filter_map(|f| {
                    let corners: Vec<[f64; 3]> =
                        f.outer.iter().map(|v| model.vertices[v.index()]).collect();
                    let basis = Basis::of(plane.normal, -plane.offset, corners[0]);
                    ZonePolygon::dilated_hull(basis, &corners, margin)
                })
                .collect();
            Zone::Polygons(polygons)
        })
        .collect();
    input
}

/// Whether `p` lies inside the closed triangle mesh (crossing number of
/// three skew rays, by majority).
fn inside(triangles: &[[[f64; 3]; 3]], p: [f64; 3]) -> bool {
    let rays = [
        [0.577, 0.5773, 0.5775],
        [-0.31, 0.72, 0.62],
        [0.41, -0.39, 0.823],
    ];
    let votes = rays
        .iter()
        .filter(|d| triangles.iter().filter(|t| crosses(p, **d, t)).count() % 2 == 1)
        .count();
    votes >= 2
}

/// Möller–Trumbore: whether the ray from `o` along `d` crosses the triangle.
fn crosses(o: [f64; 3], d: [f64; 3], t: &[[f64; 3]; 3]) -> bool {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (e1, e2) = (sub(t[1], t[0]), sub(t[2], t[0]));
    let h = cross(d, e2);
    let a = dot(e1, h);
    if a.abs() < 1e-15 {
        return false;
    }
    let s = sub(o, t[0]);
    let u = dot(s, h) / a;
    let q = cross(s, e1);
    let v = dot(d, q) / a;
    u >= 0.0 && v >= 0.0 && u + v <= 1.0 && dot(e2, q) / a > 0.0
}

/// The candidates on the boundary of the cells inside the model, and
/// whether a cell touching the box lies inside (then no selection closes it).
fn boundary_of_truth(
    scaffold: &Scaffold<Rational>,
    candidates: &Candidates,
    model: &PolygonalModel,
) -> (Vec<usize>, bool) {
    let mesh = structura::synth::triangulate(model).unwrap();
    let triangles: Vec<[[f64; 3]; 3]> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|v| mesh.positions[v.index()]))
        .collect();
    // A point inside each cell: just off the middle of its largest facet,
    // on the cell's side (a facet's first cell is on its plane's negative side).
    let cells = candidates.cell_count as usize;
    let mut probe: Vec<Option<(f64, [f64; 3])>> = vec![None; cells];
    let step = 1e-4 * model.size();
    for (face, pair) in candidates.faces.iter().zip(&candidates.cells) {
        let (normal, _) = scaffold.planes[face.plane.index()].to_f64();
        let n = face.outer.len() as f64;
        let mut middle = [0.0; 3];
        for v in &face.outer {
            let p = scaffold.vertices[v.index()].point.to_f64();
            (0..3).for_each(|i| middle[i] += p[i] / n);
        }
        for (k, &c) in pair.iter().enumerate().filter(|(_, c)| **c != u32::MAX) {
            let sign = if k == 0 { -step } else { step };
            let point = [0, 1, 2].map(|i| middle[i] + sign * normal[i]);
            let best = &mut probe[c as usize];
            if best.is_none_or(|(a, _)| face.area > a) {
                *best = Some((face.area, point));
            }
        }
    }
    let label: Vec<bool> = probe
        .iter()
        .map(|p| p.is_some_and(|(_, q)| inside(&triangles, q)))
        .collect();
    let leaks = candidates.boundary_cells.iter().any(|&c| label[c as usize]);
    let at = |c: u32| c != u32::MAX && label[c as usize];
    let chosen = (0..candidates.faces.len())
        .filter(|&f| at(candidates.cells[f][0]) != at(candidates.cells[f][1]))
        .collect();
    (chosen, leaks)
}

/// Asserts that the cells inside `model` are bounded by candidates only,
/// of the model's area; with `manifold`, also that every edge has zero or
/// two of them (not for rotated models, whose planes through the corners
/// meet only nearly at four-plane corners and leave sliver cells there
/// that the inside test cannot label).
fn assert_closes(model: &PolygonalModel, name: &str, manifold: bool) {
    let input = true_input(model);
    let (scaffold, candidates, _) = partition(&input, &local()).unwrap();
    scaffold.sanity_check();
    let (chosen, leaks) = boundary_of_truth(&scaffold, &candidates, model);
    assert!(!leaks, "{name}: a cell inside the model touches the box");
    let area: f64 = chosen.iter().map(|&f| candidates.faces[f].area).sum();
    assert!(
        (area - model.area()).abs() <= 1e-9 * model.area(),
        "{name}: the cells inside have {area} of boundary, the model {}",
        model.area()
    );
    for (e, fan) in candidates.fans.iter().enumerate().filter(|_| manifold) {
        let n = fan.iter().filter(|f| chosen.contains(&f.index())).count();
        assert!(
            n == 0 || n == 2,
            "{name}: edge {e} has {n} faces of the truth"
        );
    }
}

#[test]
fn the_true_solid_of_every_kind_is_a_union_of_cells() {
    for kind in Kind::ALL {
        for seed in 1..=3 {
            let house = generate(&SynthParams {
                kind,
                seed,
                ..SynthParams::default()
            })
            .unwrap();
            assert_closes(&house.model, &format!("{kind} seed {seed}"), true);
        }
    }
}

#[test]
fn a_district_is_one_part_per_house_and_closes() {
    let district = generate(&SynthParams {
        kind: Kind::District,
        count: 4,
        seed: 5,
        ..SynthParams::default()
    })
    .unwrap();
    assert_closes(&district.model, "district of 4", false);
    let mut input = true_input(&district.model);
    let (_, _, figures) = partition(&input, &local()).unwrap();
    assert_eq!(figures.parts, 4, "the houses' zones lie apart");
    // As the pipeline adds it: the ground plane a bound, cutting everywhere.
    let ground = district
        .model
        .planes
        .iter()
        .position(|p| p.normal[2] < -0.99)
        .unwrap();
    input.zones[ground] = Zone::Bound;
    let (scaffold, candidates, figures) = partition(&input, &local()).unwrap();
    assert_eq!(figures.parts, 4);
    let (chosen, leaks) = boundary_of_truth(&scaffold, &candidates, &district.model);
    let area: f64 = chosen.iter().map(|&f| candidates.faces[f].area).sum();
    assert!(
        !leaks && (area - district.model.area()).abs() <= 1e-9 * area,
        "leaks {leaks}, area {area} of {}",
        district.model.area()
    );
    let below = candidates
        .faces
        .iter()
        .filter(|f| {
            f.outer
                .iter()
                .any(|v| scaffold.vertices[v.index()].point.to_f64()[2] < -1e-9)
        })
        .count();
    assert_eq!(below, 0, "no candidate lies below a bounding ground plane");
}

#[test]
fn candidates_grow_far_slower_than_with_the_box_extent() {
    let district = generate(&SynthParams {
        kind: Kind::District,
        count: 3,
        seed: 2,
        ..SynthParams::default()
    })
    .unwrap();
    let input = true_input(&district.model);
    let (_, local_candidates, _) = partition(&input, &local()).unwrap();
    let boxed = structura::candidates::build_candidates(
        &input,
        &ScaffoldParams {
            extent: Extent::Box,
            ..ScaffoldParams::default()
        },
    )
    .unwrap()
    .candidates;
    let (a, b) = (local_candidates.faces.len(), boxed.faces.len());
    assert!(
        3 * a < b,
        "{} planes: {a} local candidates, {b} in the box",
        input.planes.len()
    );
}
