//! Per-stage times of planarity, segmentation (growing + refinement) and
//! structure, on easy3d-building.off (19k faces, from ../shared/data; skipped
//! when absent), on a generated building of about 200k faces, and on
//! cylinders of 20,000 and 40,000 sides whose caps are fans from one centre
//! vertex (as CAD exports make them): the cost must grow linearly with
//! the faces there too.
//!
//! Run: `cargo bench --bench segment`; figures are recorded in docs/benchmarks.md.

use std::path::Path;
use std::sync::OnceLock;

use divan::Bencher;
use structura::analysis::planarity::{self, Planarity};
use structura::analysis::segment::{self, Segmentation};
use structura::analysis::structure;
use structura::mesh::{Topology, TriangleMesh};
use structura::pipeline::params::Params;
use structura::synth::{Kind, SynthParams, generate};

fn main() {
    divan::main();
}

/// A mesh with everything the stages before each timed one produce.
struct Input {
    mesh: TriangleMesh,
    topology: Topology,
    planarity: Planarity,
    segmentation: Segmentation,
}

impl Input {
    fn new(mesh: TriangleMesh) -> Self {
        let params = Params::default();
        let topology = Topology::new(&mesh);
        let planarity = planarity::compute(&mesh, &topology, &params.analysis());
        let segmentation =
            segment::segment(&mesh, &topology, &planarity, &params.analysis()).unwrap();
        Self {
            mesh,
            topology,
            planarity,
            segmentation,
        }
    }
}

fn easy3d() -> Option<&'static Input> {
    static INPUT: OnceLock<Option<Input>> = OnceLock::new();
    INPUT
        .get_or_init(|| {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../shared/data/real/easy3d-building.off");
            if !path.exists() {
                eprintln!("skipped: {} is absent", path.display());
                return None;
            }
            Some(Input::new(
                structura::mesh::load(&path).unwrap().cleaned.mesh,
            ))
        })
        .as_ref()
}

/// An l-hip building meshed at 0.075 m, with noise of 0.019 m (a quarter edge): about 200k faces.
fn large() -> Option<&'static Input> {
    static INPUT: OnceLock<Input> = OnceLock::new();
    Some(INPUT.get_or_init(|| {
        let params = SynthParams {
            kind: Kind::LHip,
            seed: 1,
            edge_length: 0.075,
            noise: 0.019,
            ..SynthParams::default()
        };
        let mesh = generate(&params).unwrap().mesh;
        eprintln!("generated building: {} faces", mesh.face_count());
        Input::new(mesh)
    }))
}

fn fan(n: u32) -> Option<&'static Input> {
    static SMALL: OnceLock<Input> = OnceLock::new();
    static LARGE: OnceLock<Input> = OnceLock::new();
    let cell = if n == 20_000 { &SMALL } else { &LARGE };
    Some(cell.get_or_init(|| Input::new(structura::synth::fan_cylinder(n))))
}

const INPUTS: [&str; 4] = ["easy3d-building", "generated-200k", "fan-20k", "fan-40k"];

fn input(name: &str) -> Option<&'static Input> {
    match name {
        "easy3d-building" => easy3d(),
        "generated-200k" => large(),
        "fan-20k" => fan(20_000),
        _ => fan(40_000),
    }
}

#[divan::bench(args = INPUTS)]
fn planarity(bencher: Bencher, name: &str) {
    let Some(i) = input(name) else { return };
    bencher.bench(|| planarity::compute(&i.mesh, &i.topology, &Params::default().analysis()));
}

#[divan::bench(args = INPUTS)]
fn segmentation(bencher: Bencher, name: &str) {
    let Some(i) = input(name) else { return };
    bencher.bench(|| {
        segment::segment(
            &i.mesh,
            &i.topology,
            &i.planarity,
            &Params::default().analysis(),
        )
        .unwrap()
    });
}

#[divan::bench(args = INPUTS)]
fn structure(bencher: Bencher, name: &str) {
    let Some(i) = input(name) else { return };
    bencher.bench(|| {
        structure::build(
            &i.mesh,
            &i.topology,
            &i.segmentation,
            &Params::default().analysis(),
        )
        .unwrap()
    });
}

#[divan::bench(args = INPUTS)]
fn topology(bencher: Bencher, name: &str) {
    let Some(i) = input(name) else { return };
    bencher.bench(|| Topology::new(&i.mesh));
}
