//! Reference results (`fixtures/reference/`, format in `docs/reference.md`):
//! each document is recomputed and must equal the stored one line for
//! line. `make reference` (STRUCTURA_BLESS=1) rewrites them after an
//! intended change. With both exact backends enabled
//! (`--all-features`), the scaffold and candidates are computed with each
//! and both must give the stored text; selection and output then come from
//! the default backend (rug). `make test` also runs this file in the
//! pure-Rust build (`--no-default-features --features num-rational`), where
//! the whole pipeline, selection and output included, runs on num-rational
//! and must give the same text. Every document is also recomputed with
//! the exact kernel's filters off (`exact::filter::set_filters`), where
//! every predicate is decided exactly: the text must not change.

use std::path::{Path, PathBuf};

use structura::exact::Number;
use structura::exact::filter::set_filters;
use structura::mesh::{TriangleMesh, load};
use structura::pipeline::params::Params;
use structura::synth::{Kind, SynthParams, generate};
use structura::tools::reference::{document, first_difference};

/// Generator buildings of the reference set: (name, kind, noise, open bottom).
/// Seed 3, edge length 0.5.
const BUILDINGS: [(&str, Kind, f64, bool); 5] = [
    ("synth-gable", Kind::Gable, 0.0, false),
    ("synth-hip", Kind::Hip, 0.0, false),
    ("synth-l-hip", Kind::LHip, 0.0, false),
    ("synth-chimney-dormer", Kind::ChimneyDormer, 0.0, false),
    ("synth-gable-noisy-open", Kind::Gable, 0.15, true),
];

fn stored(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("fixtures/reference/{name}.txt"))
}

fn building(name: &str) -> (String, TriangleMesh) {
    let &(_, kind, noise, open_bottom) = BUILDINGS.iter().find(|b| b.0 == name).unwrap();
    let params = SynthParams {
        kind,
        seed: 3,
        edge_length: 0.5,
        noise,
        open_bottom,
        ..SynthParams::default()
    };
    let source =
        format!("synth kind {kind} seed 3 edge_length 0.5 noise {noise} open_bottom {open_bottom}");
    (source, generate(&params).unwrap().mesh)
}

fn real(file: &str) -> Option<(String, TriangleMesh)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/real")
        .join(file);
    if !path.is_file() {
        // Under CI=true the data must be there (issue 34): a checkout
        // without it must not pass as green.
        assert!(
            std::env::var("CI").map_or(true, |v| v != "true"),
            "{} is absent, and CI=true needs it (../shared/data/README.md)",
            path.display()
        );
        eprintln!(
            "notice: {} is absent; skipping its reference",
            path.display()
        );
        return None;
    }
    let mesh = load(&path).unwrap().cleaned.mesh;
    Some((format!("file ../shared/data/real/{file}"), mesh))
}

/// Compares the document computed with backend `N` with the stored one.
fn compare<N: Number>(name: &str, source: &str, mesh: &TriangleMesh) {
    let actual = document::<N>(source, mesh, &Params::default()).unwrap();
    let path = stored(name);
    let expected = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (run `make reference`)", path.display()));
    if let Some(d) = first_difference(&expected, &actual) {
        panic!(
            "{} differs from what the {} backend computes, first at {d}\n(after an intended change, run `make reference`)",
            path.display(),
            N::NAME
        );
    }
}

/// Runs with the filters on hold it for reading, a run with them off for
/// writing: so every comparison runs in the mode it names, while the
/// tests run in parallel.
static FILTERS: std::sync::RwLock<()> = std::sync::RwLock::new(());

fn check(name: &str, input: Option<(String, TriangleMesh)>) {
    let Some((source, mesh)) = input else { return };
    {
        let _on = FILTERS.read().unwrap();
        check_backends(name, &source, &mesh);
    }
    // The same documents with every predicate decided exactly.
    let _off = FILTERS.write().unwrap();
    set_filters(false);
    let result =
        std::panic::catch_unwind(|| compare::<structura::exact::Rational>(name, &source, &mesh));
    set_filters(true);
    if let Err(panic) = result {
        eprintln!("{name}: with the filters off");
        std::panic::resume_unwind(panic);
    }
}

fn check_backends(name: &str, source: &str, mesh: &TriangleMesh) {
    if std::env::var_os("STRUCTURA_BLESS").is_some() {
        let text =
            document::<structura::exact::Rational>(source, mesh, &Params::default()).unwrap();
        structura::mesh::write_file_atomically(&stored(name), text.as_bytes()).unwrap();
    }
    #[cfg(feature = "rug")]
    compare::<structura::exact::RugRational>(name, source, mesh);
    #[cfg(feature = "num-rational")]
    compare::<structura::exact::BigRational>(name, source, mesh);
}

/// One test per reference document, so that they run in parallel.
macro_rules! reference_tests {
    ($($test:ident: $name:literal <- $input:expr;)*) => {$(
        #[test]
        fn $test() {
            check($name, $input);
        }
    )*};
}

reference_tests! {
    synth_gable: "synth-gable" <- Some(building("synth-gable"));
    synth_hip: "synth-hip" <- Some(building("synth-hip"));
    synth_l_hip: "synth-l-hip" <- Some(building("synth-l-hip"));
    synth_chimney_dormer: "synth-chimney-dormer" <- Some(building("synth-chimney-dormer"));
    synth_gable_noisy_open: "synth-gable-noisy-open" <- Some(building("synth-gable-noisy-open"));
    easy3d_building: "easy3d-building" <- real("easy3d-building.off");
    easy3d_domik: "easy3d-domik" <- real("easy3d-domik.obj");
    easy3d_house: "easy3d-house" <- real("easy3d-house.obj");
}

#[test]
fn a_changed_vertex_is_reported_with_its_line() {
    let (source, mesh) = building("synth-gable");
    let text = document::<structura::exact::Rational>(&source, &mesh, &Params::default()).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("vertex 5 "))
        .unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[line] = lines[line].replacen("vertex 5 ", "vertex 5 1/3 ", 1);
    let changed = lines.join("\n");
    let d = first_difference(&changed, &text).unwrap();
    assert_eq!(d.line, line + 1);
    assert!(d.to_string().contains("vertex 5 1/3"), "{d}");
}
