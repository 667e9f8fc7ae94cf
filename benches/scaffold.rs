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

/// Generator kinds, and the MVS mesh of ../shared/data segmented with the default parameters.
const KINDS: [&str; 5] = [
    "gable",
    "l-hip",
    "chimney-dormer",
    "twin",
    "easy3d-building",
];

struct Case {
    input: ScaffoldInput<Rational>,
    triangles: Vec<Vec<[Point3; 3]>>,
}

fn case(kind: &str) -> Case {
    if kind == "easy3d-building" {
        return easy3d();
    }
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

/// easy3d-building.off as `structura simplify` hands it on (with the ground
/// plane); an empty case, with a notice, when ../shared/data is absent.
fn easy3d() -> Case {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/real/easy3d-building.off");
    let Ok(loaded) = structura::mesh::load(&path) else {
        eprintln!("notice: {} is absent; its case is empty", path.display());
        let input = ScaffoldInput {
            planes: Vec::new(),
            adjacency: Vec::new(),
            bounding_box: [[0.0; 3], [1.0; 3]],
            zones: Vec::new(),
        };
        return Case {
            input,
            triangles: Vec::new(),
        };
    };
    let mesh = &loaded.cleaned.mesh;
    let params = structura::params::Params::default();
    let analysis = structura::structure::analyse(mesh, &params).unwrap();
    let (input, source) = structura::simplify::scaffold_input(mesh, &analysis, &params).unwrap();
    let triangles = (0..input.planes.len())
        .map(|p| {
            let mut triangles = Vec::new();
            source.triangles(mesh, p, &mut |t| triangles.push(t));
            triangles
        })
        .collect();
    Case { input, triangles }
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
