//! The command-line flags no other test passed (issue 34 counted 23),
//! each exercised so that the test fails if the flag were ignored: a
//! value out of range must be refused naming its parameter, and a value in
//! range must show in what the command writes (the report's parameters,
//! the faces of the model, the buildings of a batch, the files of a
//! synth). `bench`'s flags are left to `make bench`, whose runs take
//! minutes.

use std::path::Path;
use std::process::{Command, Output};

fn structura(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(args)
        .output()
        .unwrap()
}

fn succeed(args: &[&str]) -> Output {
    let run = structura(args);
    assert!(
        run.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    run
}

use crate::common::fixture;

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The modelling flags that `segment`, `simplify` and `batch` share: each
/// out-of-range value is refused by all three with exit 2, naming its
/// parameter (an ignored flag would run to exit 0), and in-range values
/// are what `simplify --report` records.
#[test]
fn the_modelling_flags_are_read_by_segment_simplify_and_batch() {
    let dir = tempfile::tempdir().unwrap();
    let cube = fixture("unit-cube.off");
    let model = dir.path().join("m.obj").display().to_string();
    let city = dir.path().join("m.json").display().to_string();
    let refused = [
        ("--k-ring=0", "k_ring"),
        ("--distance=0", "distance.absolute"),
        ("--distance-multiple=0", "distance.mean_edge_length"),
        ("--fit-angle=100", "fit_angle_degrees"),
        ("--merge-angle=100", "merge_angle_degrees"),
        (
            "--opposite-coplanar-multiple=-1",
            "opposite_coplanar.mean_edge_length",
        ),
        ("--snap-angle=50", "snap_angle_degrees"),
        (
            "--corners-multiple=-1",
            "corners.tolerance.mean_edge_length",
        ),
        ("--corner-angle=100", "corners.angle_degrees"),
    ];
    for (flag, parameter) in refused {
        for command in [
            vec!["segment", &cube, flag],
            vec!["simplify", &cube, "-o", &model, flag],
            vec!["batch", &cube, "-o", &city, flag],
        ] {
            let run = structura(&command);
            let said = String::from_utf8_lossy(&run.stderr);
            assert_eq!(run.status.code(), Some(2), "{command:?}: {said}");
            assert!(
                said.contains(&format!("parameter {parameter} =")),
                "{command:?}: {said}"
            );
        }
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    let report = dir.path().join("r.json");
    succeed(&[
        "simplify",
        "-q",
        &cube,
        "-o",
        &model,
        "--report",
        report.to_str().unwrap(),
        "--k-ring",
        "2",
        "--distance",
        "0.3",
        "--fit-angle",
        "15",
        "--merge-angle",
        "8",
        "--opposite-coplanar-multiple",
        "0.05",
        "--snap-angle",
        "0.5",
        "--corners-multiple",
        "0.3",
        "--corner-angle",
        "3",
        "--lines",
        "graph",
        "--program-variables",
        "300",
    ]);
    let p = &json(&report)["params"];
    assert_eq!(p["k_ring"], 2);
    assert_eq!(p["distance"]["absolute"], 0.3);
    assert_eq!(p["fit_angle_degrees"], 15.0);
    assert_eq!(p["merge_angle_degrees"], 8.0);
    assert_eq!(p["opposite_coplanar"]["mean_edge_length"], 0.05);
    assert_eq!(p["snap_angle_degrees"], 0.5);
    assert_eq!(p["corners"]["tolerance"]["mean_edge_length"], 0.3);
    assert_eq!(p["corners"]["angle_degrees"], 3.0);
    assert_eq!(p["scaffold"]["lines"], "graph");
    assert_eq!(p["selection"]["program_variables"], 300);
    succeed(&[
        "simplify",
        "-q",
        &cube,
        "-o",
        &model,
        "--report",
        report.to_str().unwrap(),
        "--distance-multiple",
        "2",
    ]);
    assert_eq!(json(&report)["params"]["distance"]["mean_edge_length"], 2.0);
    // segment prints the distance it grew regions with.
    let run = succeed(&["segment", &cube, "--distance", "0.3"]);
    let printed = String::from_utf8_lossy(&run.stdout);
    assert!(printed.contains("distance        0.3000"), "{printed}");
}

/// `simplify --triangulate` writes triangles; without it, the gable's
/// roof and walls are polygons.
#[test]
fn triangulate_writes_triangles() {
    let dir = tempfile::tempdir().unwrap();
    let gable = fixture("noisy-gable.off");
    let corners = |triangulate: bool| {
        let model = dir.path().join(format!("m-{triangulate}.obj"));
        let mut args = vec!["simplify", "-q", &gable, "-o", model.to_str().unwrap()];
        if triangulate {
            args.push("--triangulate");
        }
        succeed(&args);
        let (_, mesh) = structura::mesh::read_mesh(&model).unwrap();
        mesh.faces().map(|f| f.len()).max().unwrap()
    };
    assert!(corners(false) > 3);
    assert_eq!(corners(true), 3);
}

/// `batch --split`, `--footprint-margin` and `--lines` change what a batch
/// does. (`--program-variables` reaches batch's parameters by the code
/// that makes simplify's, whose report the test above checks.)
#[test]
fn the_batch_flags_change_the_batch() {
    let dir = tempfile::tempdir().unwrap();
    // Two unit cubes 3 m apart in one file.
    let two = dir.path().join("two.off");
    std::fs::write(
        &two,
        crate::common::unit_cubes_off(&[[0.0; 3], [3.0, 0.0, 0.0]]),
    )
    .unwrap();
    let two = two.to_str().unwrap();
    // The report's lines of `batch INPUT -o OUT EXTRA…`.
    let lines = |input: &str, out: &str, extra: &[&str]| -> Vec<serde_json::Value> {
        let out = dir.path().join(out);
        let mut args = vec!["batch", "-q", input, "-o", out.to_str().unwrap()];
        args.extend(extra);
        succeed(&args);
        let report = format!("{}.report.jsonl", out.display());
        std::fs::read_to_string(report)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    };
    assert_eq!(lines(two, "auto.json", &[]).len(), 2);
    assert_eq!(lines(two, "none.json", &["--split", "none"]).len(), 1);
    assert_eq!(
        lines(two, "components.json", &["--split", "components"]).len(),
        2
    );
    let gable = fixture("noisy-gable.off");
    let x = dir.path().join("x.json");
    let margin = ["--footprints", two, "--footprint-margin=-1"];
    let run = structura(&[&["batch", &gable, "-o", x.to_str().unwrap()], &margin[..]].concat());
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("--footprint-margin"));
    // An l-hip: lines between the graph's planes only give fewer
    // candidates in the box.
    let lhip = dir.path().join("l-hip.off").display().to_string();
    succeed(&["synth", "--kind", "l-hip", "-o", &lhip]);
    let all = lines(&lhip, "all.json", &["--extent", "box", "--lines", "all"]).remove(0);
    let graph = lines(
        &lhip,
        "graph.json",
        &["--extent", "box", "--lines", "graph"],
    )
    .remove(0);
    let candidates = |l: &serde_json::Value| l["counts"]["candidates"].as_u64().unwrap();
    assert!(
        candidates(&graph) < candidates(&all),
        "{} vs {}",
        candidates(&graph),
        candidates(&all)
    );
}

/// `synth --format`, `--bumps`, `--rotate` and `--planarity-tolerance`.
#[test]
fn the_synth_flags_change_what_synth_writes() {
    let dir = tempfile::tempdir().unwrap();
    let d = |name: &str| dir.path().join(name).display().to_string();
    let tile = d("tile.city.json");
    let square = structura::mesh::CUBE_QUADS[0];
    std::fs::write(&tile, crate::common::cube_with_bottom_ring(&square)).unwrap();
    succeed(&[
        "synth",
        "--cityjson",
        &tile,
        "--all",
        "--format",
        "ply",
        "-o",
        &d("all"),
    ]);
    let mut names: Vec<String> = std::fs::read_dir(d("all"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["b.ply", "b.truth.json"]);
    let run = structura(&[
        "synth",
        "--cityjson",
        &tile,
        "--all",
        "--format",
        "stl",
        "-o",
        &d("stl"),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let bytes = |name: &str, extra: &[&str]| {
        let path = d(name);
        let mut args = vec!["synth", "--kind", "box", "-o", &path];
        args.extend(extra);
        succeed(&args);
        std::fs::read(&path).unwrap()
    };
    let plain = bytes("plain.off", &[]);
    assert_ne!(bytes("bumps.off", &["--bumps", "3"]), plain);
    assert_ne!(bytes("rotated.off", &["--rotate"]), plain);
    assert_eq!(bytes("again.off", &[]), plain);
    let run = structura(&[
        "synth",
        "--cityjson",
        &tile,
        "--planarity-tolerance",
        "0",
        "-o",
        &d("t.off"),
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("planarity_tolerance"));
}
