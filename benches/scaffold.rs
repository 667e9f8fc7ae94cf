//! Scaffold, arrangement and coverage times on generator buildings, from
//! their true planes as f64 fits (what segmentation hands on) and their
//! dense meshes.
//!
//! Run: `cargo bench --bench scaffold --all-features`; figures are recorded
//! in docs/benchmarks.md.

use std::collections::{BTreeSet, HashMap};

use divan::Bencher;
use structura::arrangement::arrange;
use structura::coverage::coverage;
use structura::exact::{ExactPlane, Rational};
use structura::mesh::Point3;
use structura::scaffold::{PlaneId, ScaffoldInput, ScaffoldParams, build_scaffold};
use structura::synth::{Kind, SynthParams, Synthetic, generate};

fn main() {
    divan::main();
}

const KINDS: [&str; 4] = ["gable", "l-hip", "chimney-dormer", "twin"];

struct Case {
    input: ScaffoldInput<Rational>,
    triangles: Vec<Vec<[Point3; 3]>>,
}

fn case(kind: &str) -> Case {
    let kind: Kind = kind.parse().unwrap();
    let house: Synthetic = generate(&SynthParams {
        kind,
        seed: 1,
        edge_length: 0.25,
        ..SynthParams::default()
    })
    .unwrap();
    let model = &house.model;
    // synth's planes are `normal · x = offset`; the kernel's `normal · x + offset = 0`.
    let planes = model
        .planes
        .iter()
        .map(|p| ExactPlane::from_f64(p.normal, -p.offset).unwrap())
        .collect();
    let mut vertex_planes: HashMap<u32, BTreeSet<u32>> = HashMap::new();
    for f in &model.faces {
        for v in f.rings().flatten() {
            vertex_planes.entry(v.0).or_default().insert(f.plane.0);
        }
    }
    let mut adjacency = BTreeSet::new();
    for ps in vertex_planes.values() {
        let ps: Vec<u32> = ps.iter().copied().collect();
        for i in 0..ps.len() {
            for j in i + 1..ps.len() {
                adjacency.insert([PlaneId(ps[i]), PlaneId(ps[j])]);
            }
        }
    }
    let mut triangles = vec![Vec::new(); model.planes.len()];
    for (t, plane) in house.mesh.triangles.iter().zip(&house.triangle_planes) {
        triangles[plane.index()].push(t.map(|v| house.mesh.positions[v.index()]));
    }
    let (min, max) = model.bounds();
    Case {
        input: ScaffoldInput {
            planes,
            adjacency: adjacency.into_iter().collect(),
            bounding_box: [min, max],
        },
        triangles,
    }
}

#[divan::bench(args = KINDS)]
fn scaffold(bencher: Bencher, kind: &str) {
    let case = case(kind);
    bencher.bench(|| {
        build_scaffold(&case.input, &ScaffoldParams::default())
            .unwrap()
            .edges
            .len()
    });
}

#[divan::bench(args = KINDS)]
fn arrangement(bencher: Bencher, kind: &str) {
    let case = case(kind);
    let scaffold = build_scaffold(&case.input, &ScaffoldParams::default()).unwrap();
    bencher.bench(|| arrange(&scaffold).faces.len());
}

#[divan::bench(args = KINDS)]
fn coverage_of_candidates(bencher: Bencher, kind: &str) {
    let case = case(kind);
    let scaffold = build_scaffold(&case.input, &ScaffoldParams::default()).unwrap();
    let candidates = arrange(&scaffold);
    bencher.bench(|| {
        coverage(&scaffold, &candidates, &case.triangles)
            .unwrap()
            .len()
    });
}
