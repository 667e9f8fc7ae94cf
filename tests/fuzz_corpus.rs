//! The fuzz targets' bodies (fuzz/src/lib.rs) on stable Rust: the
//! committed corpus (fuzz/corpus/<target>/), every crash kept
//! (fuzz/regressions/<target>/), the shared data's files as seeds, and a
//! seeded mutation loop over all of them (number replacements, splices,
//! line edits, binary words; tests/shared_data.rs already does truncations
//! and random bytes). No input may panic; every error names the file.
//!
//! `STRUCTURA_BLESS=1` rewrites the generated corpus (`make fuzz-corpus`).

use crate::common;
#[path = "../fuzz/src/lib.rs"]
mod fuzz_body;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use common::Rng;
use common::mutate::mutate;
use fuzz_body::{PIPELINE, TARGETS};
use structura::mesh::{PlyEncoding, PolygonMesh, VertexId, WriteOptions, write_mesh_with};
use structura::synth::{Kind, SynthParams, generate};

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz")
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| {
            d.map(|e| e.unwrap().path())
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

/// Every seed of `target`: its corpus, its kept crashes and the shared
/// data files with its extensions.
fn seeds(target: &str, extensions: &[&str]) -> Vec<PathBuf> {
    let mut files = files_in(&fuzz_dir().join("corpus").join(target));
    files.extend(files_in(&fuzz_dir().join("regressions").join(target)));
    for sub in ["real", "bad", "lod2"] {
        let Some(data) = crate::common::shared_data(sub) else {
            continue;
        };
        files.extend(files_in(&data).into_iter().filter(|p| {
            let name = p.to_string_lossy();
            extensions.iter().any(|e| name.ends_with(&format!(".{e}")))
        }));
    }
    files
}

/// Runs `target` on `bytes`; the panic message when it panics.
fn survives(target: &str, bytes: &[u8]) -> Result<(), String> {
    catch_unwind(AssertUnwindSafe(|| fuzz_body::run(target, bytes))).map_err(|e| {
        e.downcast_ref::<String>()
            .cloned()
            .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default()
    })
}

#[test]
fn the_corpus_kept_crashes_and_shared_seeds_replay_without_panics() {
    let mut failures = Vec::new();
    for (target, extensions) in TARGETS {
        let corpus = files_in(&fuzz_dir().join("corpus").join(target));
        assert!(
            corpus.len() >= 3,
            "fuzz/corpus/{target} has {} files",
            corpus.len()
        );
        for file in seeds(target, extensions) {
            let bytes = std::fs::read(&file).unwrap();
            if let Err(e) = survives(target, &bytes) {
                failures.push(format!("{target} on {}: {e}", file.display()));
            }
        }
    }
    assert!(failures.is_empty(), "panics:\n{}", failures.join("\n"));
}

/// Mutations per seed: the large shared meshes get fewer.
fn rounds(len: usize) -> usize {
    if len > 100_000 { 6 } else { 40 }
}

#[test]
fn mutated_seeds_never_make_a_reader_panic() {
    let mut rng = Rng(0xf022);
    let mut failures = Vec::new();
    for (target, extensions) in TARGETS {
        let files = seeds(target, extensions);
        let all: Vec<Vec<u8>> = files.iter().map(|f| std::fs::read(f).unwrap()).collect();
        for (file, bytes) in files.iter().zip(&all) {
            for _ in 0..rounds(bytes.len()) {
                let other = &all[rng.below(all.len())];
                let (what, mutated) = mutate(bytes, other, &mut rng);
                if let Err(e) = survives(target, &mutated) {
                    failures.push(format!("{target} on {}, {what}: {e}", file.display()));
                }
            }
        }
    }
    assert!(failures.is_empty(), "panics:\n{}", failures.join("\n"));
}

// --- The generated corpus (STRUCTURA_BLESS=1 writes it) ---

/// A coarse generator building: a few hundred triangles.
fn coarse(kind: Kind) -> PolygonMesh {
    let house = generate(&SynthParams {
        kind,
        edge_length: 3.0,
        noise: 0.05,
        ..SynthParams::default()
    })
    .unwrap();
    PolygonMesh::from_triangles(&house.mesh)
}

/// A unit square and a triangle beside it: a polygonal face to triangulate.
fn quad_and_triangle() -> PolygonMesh {
    let mut m = PolygonMesh {
        positions: vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 0.5, 0.0],
        ],
        ..PolygonMesh::default()
    };
    m.push_face([0, 1, 2, 3].map(VertexId));
    m.push_face([1, 4, 2].map(VertexId));
    m
}

fn stl_ascii(m: &PolygonMesh) -> Vec<u8> {
    let mut s = String::from("solid corpus\n");
    for f in m.faces() {
        s.push_str(" facet normal 0 0 0\n  outer loop\n");
        for v in &f[..3] {
            let p = m.positions[v.index()];
            s.push_str(&format!("   vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        s.push_str("  endloop\n endfacet\n");
    }
    s.push_str("endsolid corpus\n");
    s.into_bytes()
}

fn stl_binary(m: &PolygonMesh) -> Vec<u8> {
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&(m.face_count() as u32).to_le_bytes());
    for f in m.faces() {
        out.extend_from_slice(&[0u8; 12]);
        for v in &f[..3] {
            for c in m.positions[v.index()] {
                out.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&[0u8; 2]);
    }
    out
}

fn write_meshes(dir: &Path) {
    let meshes = [
        ("box", coarse(Kind::Box)),
        ("gable", coarse(Kind::Gable)),
        ("quad", quad_and_triangle()),
    ];
    let encodings = [
        ("", PlyEncoding::Ascii),
        ("-le", PlyEncoding::BinaryLittleEndian),
        ("-be", PlyEncoding::BinaryBigEndian),
    ];
    for (name, m) in &meshes {
        for ext in ["off", "obj"] {
            let path = dir.join(ext).join(format!("{name}.{ext}"));
            write_mesh_with(&path, m, WriteOptions::default()).unwrap();
        }
        for (suffix, ply_encoding) in encodings {
            let path = dir.join("ply").join(format!("{name}{suffix}.ply"));
            let options = WriteOptions {
                ply_encoding,
                ..WriteOptions::default()
            };
            write_mesh_with(&path, m, options).unwrap();
        }
        let triangles = PolygonMesh::from_triangles(&structura::mesh::clean(m).unwrap().mesh);
        std::fs::write(
            dir.join("stl").join(format!("{name}.stl")),
            stl_ascii(&triangles),
        )
        .unwrap();
        std::fs::write(
            dir.join("stl").join(format!("{name}-bin.stl")),
            stl_binary(&triangles),
        )
        .unwrap();
    }
}

/// CityJSON: the model of a small generator house as written by
/// `simplify`, in a file and as a CityJSONSeq line.
fn write_cityjson_corpus(dir: &Path) {
    let house = generate(&SynthParams {
        kind: Kind::Hip,
        seed: 1,
        ..SynthParams::default()
    })
    .unwrap();
    let r = structura::pipeline::simplify::simplify(
        &house.mesh,
        &structura::pipeline::params::Params::default(),
    )
    .unwrap();
    let path = dir.join("cityjson").join("hip.city.json");
    structura::assembly::cityjson::write_cityjson(
        &path,
        &r.scaffold,
        &r.assembled,
        "hip",
        &Default::default(),
    )
    .unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    let line = serde_json::to_string(&value).unwrap() + "\n";
    std::fs::write(dir.join("cityjson").join("hip.city.jsonl"), line).unwrap();
    let minimal = r#"{"type":"CityJSON","version":"2.0","transform":{"scale":[0.001,0.001,0.001],"translate":[0,0,0]},"CityObjects":{"b":{"type":"Building","geometry":[{"type":"Solid","lod":"2","boundaries":[[[[0,1,2]],[[0,2,3]],[[0,3,1]],[[1,3,2]]]]}]}},"vertices":[[0,0,0],[1000,0,0],[0,1000,0],[0,0,1000]]}"#;
    std::fs::write(dir.join("cityjson").join("tetrahedron.city.json"), minimal).unwrap();
}

#[test]
fn bless_the_generated_corpus() {
    if std::env::var_os("STRUCTURA_BLESS").is_none() {
        return;
    }
    let dir = fuzz_dir().join("corpus");
    for (target, _) in TARGETS {
        std::fs::create_dir_all(dir.join(target)).unwrap();
    }
    write_meshes(&dir);
    write_cityjson_corpus(&dir);
    let pipeline = dir.join(PIPELINE.0);
    std::fs::create_dir_all(&pipeline).unwrap();
    for name in ["box", "gable", "quad"] {
        let off = format!("{name}.off");
        std::fs::copy(dir.join("off").join(&off), pipeline.join(&off)).unwrap();
    }
}

/// Mutations per seed of the pipeline target (each runs `simplify`).
const PIPELINE_ROUNDS: usize = 12;

/// The pipeline target (`simplify` on small OFF inputs, fuzz/src/lib.rs)
/// on its corpus, its kept crashes and mutations of them, extreme
/// coordinates among them: no input may panic or abort. It found that an
/// outlier vertex at -1e30 made Clp abort the process.
#[test]
fn the_pipeline_target_survives_its_corpus_and_mutations() {
    let (target, extensions) = PIPELINE;
    let mut files = files_in(&fuzz_dir().join("corpus").join(target));
    files.extend(files_in(&fuzz_dir().join("regressions").join(target)));
    assert!(
        files.len() >= 3,
        "fuzz/corpus/{target} has {} files",
        files.len()
    );
    assert!(
        files
            .iter()
            .all(|f| f.extension().is_some_and(|e| e == extensions[0]))
    );
    let all: Vec<Vec<u8>> = files.iter().map(|f| std::fs::read(f).unwrap()).collect();
    let mut rng = Rng(0x51a9);
    let mut failures = Vec::new();
    for (file, bytes) in files.iter().zip(&all) {
        if let Err(e) = survives(target, bytes) {
            failures.push(format!("{}: {e}", file.display()));
        }
        for round in 0..PIPELINE_ROUNDS {
            let (what, mutated) = match round % 3 {
                0 => common::mutate::extreme_coordinate(bytes, &mut rng),
                1 => common::mutate::flip_bytes(bytes, &mut rng),
                _ => mutate(bytes, &all[rng.below(all.len())], &mut rng),
            };
            if let Err(e) = survives(target, &mutated) {
                failures.push(format!("{}, {what}: {e}", file.display()));
            }
        }
    }
    assert!(failures.is_empty(), "panics:\n{}", failures.join("\n"));
}
