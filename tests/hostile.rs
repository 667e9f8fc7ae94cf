//! Hostile inputs through `structura info` and `structura simplify`: 500
//! in `make test` (about 30 s on 2 cores), 1,500 in `make test-long`
//! (`STRUCTURA_HOSTILE_INPUTS`). The fuzz corpus's meshes and the fixtures
//! mutated (byte flips, truncations, header counts, extreme coordinates,
//! number replacements, splices, line edits); fan cylinders as CAD exports
//! make them; triangle soups of up to 20,000 random triangles; CityJSON
//! cubes whose bottom ring has up to 200,000 corners (round the square
//! again and again, a spike back and forth, one corner repeated). Every
//! run must end with an exit code of the documented set (0 and 3 for
//! `info`; 0, 3, 4, 5 and 7 for `simplify`), never a panic (101) or a
//! signal (abort 134, segfault 139), with nothing written unless it
//! succeeded. Some runs also name hostile outputs (the input itself as
//! `-o`, a FIFO, a copy of `/dev/null`'s node (as root) or a link to the
//! input as `--report`: exit 2, the input and the nodes untouched) or write stderr to `/dev/full` (the same exit
//! code as with a writable stderr). A run's wall clock is recorded, and
//! the slowest run printed; the test fails only past
//! three times the limit, so that a loaded machine does not fail it (the
//! figures in docs/robustness.md were measured on a quiet one). The inputs
//! are regenerated from a fixed seed on every run; a failure prints the
//! mutation, and `STRUCTURA_HOSTILE_KEEP=DIR` keeps the inputs there.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use common::Rng;
use common::mutate;

/// Inputs per run, unless `STRUCTURA_HOSTILE_INPUTS` says otherwise.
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

/// `n` triangles with random corners in a 10 m cube, in OFF.
fn triangle_soup(n: usize, rng: &mut Rng) -> Vec<u8> {
    let mut text = format!("OFF\n{} {n} 0\n", 3 * n);
    for _ in 0..3 * n {
        let [x, y, z] = [0; 3].map(|_| rng.uniform(0.0, 10.0));
        text.push_str(&format!("{x} {y} {z}\n"));
    }
    for t in 0..n {
        text.push_str(&format!("3 {} {} {}\n", 3 * t, 3 * t + 1, 3 * t + 2));
    }
    text.into_bytes()
}

/// A CityJSON cube (1 m) whose bottom ring has `n` corners made as `kind`
/// says: 0 round the square again and again, 1 back and forth along one
/// edge before the square closes, 2 one corner repeated.
fn long_ring(n: usize, kind: usize) -> Vec<u8> {
    let square = structura::mesh::CUBE_QUADS[0];
    let ring: Vec<usize> = match kind {
        0 => (0..n).map(|i| square[i % 4]).collect(),
        1 => (0..n)
            .map(|i| square[i % 2])
            .chain([square[2], square[3]])
            .collect(),
        _ => std::iter::repeat_n(square[0], n).chain(square).collect(),
    };
    crate::common::cube_with_bottom_ring(&ring).into_bytes()
}

/// The `k`-th hostile input: its description, extension and bytes.
fn hostile(k: usize, seeds: &[(String, Vec<u8>)], rng: &mut Rng) -> (String, String, Vec<u8>) {
    if k % 25 == 8 {
        let n = 10 + rng.below(20_000);
        return (
            format!("soup of {n} random triangles"),
            "off".into(),
            triangle_soup(n, rng),
        );
    }
    if k % 25 == 16 {
        let (n, kind) = (1_000 + rng.below(200_000), rng.below(3));
        return (
            format!("CityJSON ring of {n} corners (kind {kind})"),
            "json".into(),
            long_ring(n, kind),
        );
    }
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

/// The exit code of structura on `args` with stderr `/dev/full`.
fn run_with_full_stderr(args: &[&str]) -> Option<i32> {
    Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(args)
        .stderr(std::fs::File::create("/dev/full").unwrap())
        .stdout(std::process::Stdio::null())
        .status()
        .unwrap()
        .code()
}

/// Whether `path` is still a FIFO.
fn is_fifo(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_fifo())
}

/// Hostile outputs for input `input` (its bytes `bytes`): `-o` the input,
/// `--report` a FIFO, `--report` a link to the input. Each must be exit 2
/// with the input and the FIFO as they were; the failures found.
fn hostile_outputs(input: &str, bytes: &[u8], label: &str) -> Vec<String> {
    let mut failures = Vec::new();
    let out = tempfile::tempdir().unwrap();
    let fifo = out.path().join("fifo.json");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let link = out.path().join("link.json");
    std::os::unix::fs::symlink(input, &link).unwrap();
    // A copy of /dev/null's node, where the tests run as root (as CI does).
    let device = out.path().join("null.json");
    let made_device = Command::new("mknod")
        .arg(&device)
        .args(["c", "1", "3"])
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    let model = out.path().join("m.obj");
    let model = model.to_str().unwrap();
    let mut cases: Vec<Vec<&str>> = vec![
        vec!["simplify", "-q", input, "-o", input],
        vec![
            "simplify",
            "-q",
            input,
            "-o",
            model,
            "--report",
            fifo.to_str().unwrap(),
        ],
        vec![
            "simplify",
            "-q",
            input,
            "-o",
            model,
            "--report",
            link.to_str().unwrap(),
        ],
    ];
    if made_device {
        cases.push(vec![
            "simplify",
            "-q",
            input,
            "-o",
            model,
            "--report",
            device.to_str().unwrap(),
        ]);
    }
    for args in &cases {
        let (code, stderr, _) = run(args);
        if code != Some(2) {
            failures.push(format!("{args:?} on {label}: exit {code:?}: {stderr}"));
        }
    }
    if std::fs::read(input).unwrap() != bytes {
        failures.push(format!("hostile outputs changed {label}"));
    }
    let is_device = |p: &Path| {
        use std::os::unix::fs::FileTypeExt;
        std::fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_char_device())
    };
    if made_device && !is_device(&device) {
        failures.push(format!(
            "hostile outputs of {label} replaced the device node"
        ));
    }
    let nodes = 2 + usize::from(made_device);
    if !is_fifo(&fifo) || std::fs::read_dir(out.path()).unwrap().count() != nodes {
        failures.push(format!(
            "hostile outputs of {label} replaced the FIFO or left files"
        ));
    }
    failures
}

#[test]
fn hostile_inputs_end_with_documented_exit_codes_and_nothing_half_written() {
    let inputs_count = std::env::var("STRUCTURA_HOSTILE_INPUTS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(INPUTS);
    let seeds = seeds();
    assert!(seeds.len() >= 10, "{} seeds", seeds.len());
    let keep = std::env::var_os("STRUCTURA_HOSTILE_KEEP").map(PathBuf::from);
    let inputs = tempfile::tempdir().unwrap();
    let mut rng = Rng(0x5eed_0f21);
    let mut failures = Vec::new();
    let mut codes = std::collections::BTreeMap::<(&str, Option<i32>), usize>::new();
    let mut slowest = (0.0_f64, String::new());
    for k in 0..inputs_count {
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
        if took.as_secs_f64() > slowest.0 {
            slowest = (took.as_secs_f64(), label.clone());
        }
        if took.as_secs_f64() > 3.0 * TIME_LIMIT {
            failures.push(format!("simplify on {label} took {took:?}"));
        }
        let written = std::fs::read_dir(out.path()).unwrap().count();
        let expected = if code == Some(0) { 2 } else { 0 };
        if written != expected {
            failures.push(format!(
                "simplify on {label}: exit {code:?} left {written} files"
            ));
        }
        if k % 10 == 3 {
            failures.extend(hostile_outputs(input, &bytes, &label));
        }
        if k % 10 == 7 {
            let out = tempfile::tempdir().unwrap();
            let model = out.path().join("m.obj");
            let args = [
                "simplify",
                input,
                "-o",
                model.to_str().unwrap(),
                "--time-limit",
                &limit,
            ];
            let full = run_with_full_stderr(&args);
            *codes.entry(("simplify 2>/dev/full", full)).or_default() += 1;
            // Near the time limit a run may end either way (0 or 5).
            let timing = matches!(full, Some(5)) || matches!(code, Some(5));
            if full != code && !timing {
                failures.push(format!(
                    "simplify on {label} with stderr /dev/full: exit {full:?}, {code:?} otherwise"
                ));
            }
        }
    }
    eprintln!("{inputs_count} inputs; exit codes: {codes:?}");
    eprintln!(
        "slowest simplify: {:.2} s at --time-limit {TIME_LIMIT} ({})",
        slowest.0, slowest.1
    );
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
