//! Scaffold, arrangement and coverage times on generator buildings, from
//! their true planes as f64 fits (what segmentation hands on) and their
//! dense meshes.
//!
//! Run: `cargo bench --bench scaffold --all-features`; figures are recorded
//! in docs/benchmarks.md.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{Planes, scaffold_input, triangles_by_plane};
use divan::Bencher;
use structura::arrangement::arrange;
use structura::coverage::coverage;
use structura::exact::Rational;
use structura::mesh::Point3;
use structura::scaffold::{ScaffoldInput, ScaffoldParams, build_scaffold};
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
    Case {
        input: scaffold_input(&house.model, Planes::Fitted),
        triangles: triangles_by_plane(&house),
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
