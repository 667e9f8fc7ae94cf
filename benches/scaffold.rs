//! Scaffold, arrangement and coverage times on generator buildings, from
//! their true planes as f64 fits (what segmentation hands on) and their
//! dense meshes.
//!
//! The `_unfiltered` benches run the same code with the exact kernel's
//! filters off (every predicate decided exactly), and `scaffold_box`
//! prints the kernel's counters of each case.
//!
//! Run: `cargo bench --bench scaffold --all-features`; figures are recorded
//! in docs/benchmarks.md.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{Planes, scaffold_input, triangles_by_plane};
use divan::Bencher;
use structura::candidates::arrangement::arrange;
use structura::candidates::coverage::coverage;
use structura::candidates::partition::partition;
use structura::candidates::scaffold::{Extent, ScaffoldInput, ScaffoldParams, build_scaffold};
use structura::exact::Rational;
use structura::exact::filter::{counted, set_filters};
use structura::mesh::Point3;
use structura::synth::{Kind, SynthParams, Synthetic, generate};

fn main() {
    divan::main();
}

/// Generator kinds, the MVS mesh of ../shared/data segmented with the
/// default parameters, and easy3d-house at importance 0.002 (30 planes).
const KINDS: [&str; 6] = [
    "gable",
    "l-hip",
    "chimney-dormer",
    "twin",
    "easy3d-building",
    "easy3d-house@0.002",
];

struct Case {
    input: ScaffoldInput<Rational>,
    triangles: Vec<Vec<[Point3; 3]>>,
}

fn case(kind: &str) -> Case {
    match kind {
        "easy3d-building" => return easy3d("easy3d-building.off", 0.01),
        "easy3d-house@0.002" => return easy3d("easy3d-house.obj", 0.002),
        _ => {}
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

/// A real mesh of ../shared/data as `structura simplify` hands it on at
/// this importance (with the ground plane); an empty case, with a notice,
/// when the file is absent.
fn easy3d(file: &str, importance: f64) -> Case {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/real")
        .join(file);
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
    let params = structura::pipeline::params::Params {
        importance,
        ..structura::pipeline::params::Params::default()
    };
    let analysis = structura::analysis::structure::analyse(mesh, &params.analysis()).unwrap();
    let (input, source, _) =
        structura::pipeline::simplify::concurrent_input(mesh, &analysis, &params).unwrap();
    let triangles = (0..input.planes.len())
        .map(|p| {
            let mut triangles = Vec::new();
            source.triangles(mesh, p, &mut |t| triangles.push(t));
            triangles
        })
        .collect();
    Case { input, triangles }
}

/// The largest and the mean size in bits of exact numbers (numerator and
/// denominator together, from their decimal digits).
fn bits<'a>(numbers: impl Iterator<Item = &'a Rational>) -> (u32, u32) {
    let sizes: Vec<f64> = numbers
        .map(|x| {
            let text = x.to_string();
            let digits = text.chars().filter(char::is_ascii_digit).count();
            digits as f64 * std::f64::consts::LOG2_10
        })
        .collect();
    let max = sizes.iter().copied().fold(0.0, f64::max);
    let mean = sizes.iter().sum::<f64>() / sizes.len().max(1) as f64;
    (max.round() as u32, mean.round() as u32)
}

/// The box extent (PolyFit's: every plane cut by every other across the box).
fn boxed() -> ScaffoldParams {
    ScaffoldParams {
        extent: Extent::Box,
        ..ScaffoldParams::default()
    }
}

#[divan::bench(args = KINDS)]
fn scaffold_box(bencher: Bencher, kind: &str) {
    let case = case(kind);
    let (scaffold, counts) = counted(|| build_scaffold(&case.input, &boxed()).unwrap());
    let (_, arranged) = counted(|| arrange(&scaffold));
    eprintln!("kernel counts, {kind}, box: scaffold {counts:?}, arrangement {arranged:?}");
    let planes = scaffold.planes.iter().flat_map(|p| p.coefficients().iter());
    let lines = scaffold
        .lines
        .iter()
        .flat_map(|l| l.line.point().coords.iter());
    let vertices = scaffold.vertices.iter().flat_map(|v| v.point.coords.iter());
    eprintln!(
        "bits (max, mean), {kind}, box: plane coefficients {:?}, line points {:?}, vertex coordinates {:?}",
        bits(planes),
        bits(lines),
        bits(vertices)
    );
    bencher.bench(|| build_scaffold(&case.input, &boxed()).unwrap().edges.len());
}

#[divan::bench(args = KINDS)]
fn arrangement_box(bencher: Bencher, kind: &str) {
    let case = case(kind);
    let scaffold = build_scaffold(&case.input, &boxed()).unwrap();
    bencher.bench(|| arrange(&scaffold).faces.len());
}

/// The box scaffold with every predicate decided exactly (the filters off).
#[divan::bench(args = KINDS)]
fn scaffold_box_unfiltered(bencher: Bencher, kind: &str) {
    let case = case(kind);
    set_filters(false);
    bencher.bench(|| build_scaffold(&case.input, &boxed()).unwrap().edges.len());
    set_filters(true);
}

/// The box arrangements with the filters off.
#[divan::bench(args = KINDS)]
fn arrangement_box_unfiltered(bencher: Bencher, kind: &str) {
    let case = case(kind);
    let scaffold = build_scaffold(&case.input, &boxed()).unwrap();
    set_filters(false);
    bencher.bench(|| arrange(&scaffold).faces.len());
    set_filters(true);
}

/// The partition with the filters off.
#[divan::bench(args = KINDS)]
fn partition_local_unfiltered(bencher: Bencher, kind: &str) {
    let case = case(kind);
    set_filters(false);
    bencher.bench(|| {
        partition(&case.input, &ScaffoldParams::default())
            .unwrap()
            .1
            .faces
            .len()
    });
    set_filters(true);
}

/// The default extent: the partition gives the scaffold and the candidates at once.
#[divan::bench(args = KINDS)]
fn partition_local(bencher: Bencher, kind: &str) {
    let case = case(kind);
    bencher.bench(|| {
        partition(&case.input, &ScaffoldParams::default())
            .unwrap()
            .1
            .faces
            .len()
    });
}

#[divan::bench(args = KINDS)]
fn coverage_of_candidates(bencher: Bencher, kind: &str) {
    let case = case(kind);
    let scaffold = build_scaffold(&case.input, &boxed()).unwrap();
    let candidates = arrange(&scaffold);
    bencher.bench(|| {
        coverage(&scaffold, &candidates, &case.triangles)
            .unwrap()
            .len()
    });
}
