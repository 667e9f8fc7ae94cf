//! 500 hostile inputs through `structura info` and `structura simplify`
//! (in `make test`, about 30 s on 2 cores): the fuzz corpus's meshes and
//! the fixtures mutated (byte flips, truncations, header counts, extreme
//! coordinates, number replacements, splices, line edits) and fan
//! cylinders as CAD exports make them. Every run must end with an exit
//! code of the documented set (0 and 3 for `info`; 0, 3, 4, 5 and 7 for
//! `simplify`), never a panic (101) or a signal (abort 134, segfault 139),
//! within the time limit and a second, with nothing written unless it
//! succeeded. The inputs are regenerated from a fixed seed on every run;
//! a failure prints the mutation, and `STRUCTURA_HOSTILE_KEEP=DIR` keeps
//! the inputs there.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use common::Rng;
use common::mutate;

/// Inputs per run.
const INPUTS: usize = 500;
/// `simplify --time-limit`, in seconds.
const TIME_LIMIT: f64 = 5.0;

/// The seeds: the fuzz corpus's meshes and the fixtures, as (extension, bytes).
fn seeds() -> Vec<(String, Vec<u8>)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = Vec::new();
    for dir in [
        "fuzz/corpus/off",
        "fuzz/corpus/obj",
        "fuzz/corpus/ply",
        "fuzz/corpus/stl",
        "fixtures",
    ] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        files.extend(entries.map(|e| e.unwrap().path()).filter(|p| {
            p.extension()
                .is_some_and(|e| ["off", "obj", "ply", "stl"].contains(&e.to_str().unwrap_or("")))
        }));
    }
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let extension = p.extension().unwrap().to_string_lossy().into_owned();
            (extension, std::fs::read(&p).unwrap())
        })
        .collect()
}

/// A cylinder of `n` sides whose caps are fans from one centre vertex, in OFF.
fn fan_cylinder(n: u32) -> Vec<u8> {
    use structura::mesh::{Format, PlyEncoding, PolygonMesh, write_mesh_to};
    let mesh = PolygonMesh::from_triangles(&structura::synth::fan_cylinder(n));
    let mut bytes = Vec::new();
    write_mesh_to(&mut bytes, &mesh, Format::Off, PlyEncoding::Ascii).unwrap();
    bytes
}

/// The `k`-th hostile input: its description, extension and bytes.
fn hostile(k: usize, seeds: &[(String, Vec<u8>)], rng: &mut Rng) -> (String, String, Vec<u8>) {
    if k % 25 == 24 {
        let n = 100 + rng.below(5000) as u32;
        return (
            format!("fan cylinder of {n} sides"),
            "off".into(),
            fan_cylinder(n),
        );
    }
    let (extension, bytes) = &seeds[rng.below(seeds.len())];
    let (_, other) = &seeds[rng.below(seeds.len())];
    let (what, mutated) = match rng.below(5) {
        0 => mutate::flip_bytes(bytes, rng),
        1 => mutate::truncate(bytes, rng),
        2 => mutate::header_count(bytes, rng),
        3 => mutate::extreme_coordinate(bytes, rng),
        _ => mutate::mutate(bytes, other, rng),
    };
    (what, extension.clone(), mutated)
}

/// Runs structura on `args`: its exit code (None when a signal ended it),
/// its stderr and how long it took.
fn run(args: &[&str]) -> (Option<i32>, String, Duration) {
    let started = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    (out.status.code(), stderr, started.elapsed())
}

#[test]
fn five_hundred_hostile_inputs_end_with_documented_exit_codes_and_nothing_half_written() {
    let seeds = seeds();
    assert!(seeds.len() >= 10, "{} seeds", seeds.len());
    let keep = std::env::var_os("STRUCTURA_HOSTILE_KEEP").map(PathBuf::from);
    let inputs = tempfile::tempdir().unwrap();
    let mut rng = Rng(0x5eed_0f21);
    let mut failures = Vec::new();
    let mut codes = std::collections::BTreeMap::<(&str, Option<i32>), usize>::new();
    for k in 0..INPUTS {
        let (what, extension, bytes) = hostile(k, &seeds, &mut rng);
        let dir = keep.as_deref().unwrap_or(inputs.path());
        std::fs::create_dir_all(dir).unwrap();
        let input = dir.join(format!("hostile-{k:03}.{extension}"));
        std::fs::write(&input, &bytes).unwrap();
        let input = input.to_str().unwrap();
        let label = format!("input {k} ({what}, .{extension})");

        let (code, stderr, _) = run(&["info", input]);
        *codes.entry(("info", code)).or_default() += 1;
        if !matches!(code, Some(0 | 3)) {
            failures.push(format!("info on {label}: exit {code:?}: {stderr}"));
        }

        let out = tempfile::tempdir().unwrap();
        let (model, report) = (out.path().join("m.obj"), out.path().join("r.json"));
        let limit = TIME_LIMIT.to_string();
        let (code, stderr, took) = run(&[
            "simplify",
            "-q",
            input,
            "-o",
            model.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
            "--time-limit",
            &limit,
        ]);
        *codes.entry(("simplify", code)).or_default() += 1;
        if !matches!(code, Some(0 | 3 | 4 | 5 | 7)) {
            failures.push(format!("simplify on {label}: exit {code:?}: {stderr}"));
        }
        if stderr.contains("panicked") {
            failures.push(format!("simplify on {label} panicked: {stderr}"));
        }
        if took.as_secs_f64() > TIME_LIMIT + 1.0 {
            failures.push(format!("simplify on {label} took {took:?}"));
        }
        let written = std::fs::read_dir(out.path()).unwrap().count();
        let expected = if code == Some(0) { 2 } else { 0 };
        if written != expected {
            failures.push(format!(
                "simplify on {label}: exit {code:?} left {written} files"
            ));
        }
    }
    eprintln!("exit codes: {codes:?}");
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
