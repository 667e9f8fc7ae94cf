//! What every fuzz target runs, shared with the stable replay test
//! (tests/fuzz_corpus.rs includes this file): bytes through a reader, and
//! on success through hygiene and the report (CityJSON: every building's
//! model). It panics only when an error does not name the file, so that
//! any other panic is the reader's own. The `simplify` target runs the
//! whole pipeline on small OFF inputs under a short time limit: any panic
//! or abort there (a solver handed an objective it cannot take) is a bug.

use std::path::Path;

use structura::mesh::{Format, MeshReport, ReadErrorKind, clean, read_mesh_bytes};
use structura::params::Params;
use structura::synth::read_cityjson_bytes;

/// The name errors must carry.
pub const NAME: &str = "fuzz-input";

/// The targets: their names (as in fuzz/Cargo.toml and fuzz/corpus/) and
/// the file extensions of their seeds.
pub const TARGETS: [(&str, &[&str]); 5] = [
    ("off", &["off"]),
    ("obj", &["obj"]),
    ("ply", &["ply"]),
    ("stl", &["stl"]),
    ("cityjson", &["json", "jsonl"]),
];

/// The pipeline target: its name and the extension of its seeds.
pub const PIPELINE: (&str, &[&str]) = ("simplify", &["off"]);

/// The most triangles the pipeline target simplifies (larger inputs are
/// only read), so that each run stays short.
pub const PIPELINE_MAX_FACES: usize = 2_000;

/// Runs target `name` on `data`.
///
/// # Panics
/// For an unknown target, or when an error does not name the file.
pub fn run(name: &str, data: &[u8]) {
    match name {
        "off" => mesh(Format::Off, data),
        "obj" => mesh(Format::Obj, data),
        "ply" => mesh(Format::Ply, data),
        "stl" => mesh(Format::Stl, data),
        "cityjson" => cityjson(data),
        "simplify" => simplify(data),
        _ => panic!("no fuzz target {name}"),
    }
}

/// Reads `data` as `format`, then cleans and reports on it.
pub fn mesh(format: Format, data: &[u8]) {
    let path = Path::new(NAME);
    match read_mesh_bytes(path, format, data) {
        Ok(polygons) => match clean(&polygons) {
            Ok(cleaned) => drop(MeshReport::new(&cleaned.mesh, &cleaned.counts)),
            Err(kind) => assert!(matches!(kind, ReadErrorKind::NoValidFaces { .. }), "{kind}"),
        },
        Err(e) => assert!(e.to_string().starts_with(NAME), "{e}"),
    }
}

/// Reads `data` as a CityJSON file and as a CityJSONSeq file.
pub fn cityjson(data: &[u8]) {
    for name in ["fuzz-input.city.json", "fuzz-input.city.jsonl"] {
        if let Err(e) = read_cityjson_bytes(Path::new(name), data, 0.01) {
            assert!(e.to_string().contains(name), "{e}");
        }
    }
}

/// Reads `data` as OFF and, when it is small, simplifies it with a time
/// limit of 2 s: a model or a typed error, never a panic.
pub fn simplify(data: &[u8]) {
    let Ok(polygons) = read_mesh_bytes(Path::new(NAME), Format::Off, data) else {
        return;
    };
    let Ok(cleaned) = clean(&polygons) else {
        return;
    };
    if cleaned.mesh.face_count() > PIPELINE_MAX_FACES {
        return;
    }
    let mut params = Params::default();
    params.selection.time_limit_seconds = 2.0;
    if let Ok(result) = structura::simplify::simplify(&cleaned.mesh, &params) {
        drop(result.assembled.polygon_mesh(&result.scaffold));
    }
}
