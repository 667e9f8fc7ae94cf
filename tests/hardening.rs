//! Hostile inputs and careless command lines (docs/robustness.md): one test
//! per way the binary used to abort, panic, run without end or leave a
//! file behind. Each says what it used to do.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use structura::mesh::{RingWalker, Topology, TriangleMesh, VertexId};

fn structura(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(args)
        .output()
        .unwrap()
}

use crate::common::fixture;

fn stderr(run: &Output) -> String {
    String::from_utf8_lossy(&run.stderr).into_owned()
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// The OFF fixture `name` with the x coordinate of its first vertex replaced.
fn with_first_x(dir: &Path, name: &str, x: &str) -> PathBuf {
    let text = std::fs::read_to_string(fixture(name)).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let first = lines
        .iter()
        .position(|l| l.split_whitespace().count() == 3 && !l.starts_with("OFF"))
        .unwrap();
    // The counts line also has three numbers: the vertex lines follow it.
    let vertex = first + 1;
    let mut coordinates: Vec<&str> = lines[vertex].split_whitespace().collect();
    coordinates[0] = x;
    lines[vertex] = coordinates.join(" ");
    let path = dir.join(format!("outlier-{x}.off"));
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    path
}

/// Item 1: a vertex at x = −1e30 made Clp abort the process (exit 134,
/// "Assertion `fabs(obj[i]) < 1.0e25' failed"); the objective is now
/// scaled before the solver sees it, and the outlier gives the same clean
/// "no model" (exit 4) as outliers of 1e12 do.
#[test]
fn an_outlier_vertex_is_a_clean_error_not_a_solver_abort() {
    let dir = tempfile::tempdir().unwrap();
    let out = tempfile::tempdir().unwrap();
    for x in ["-1e30", "1e12"] {
        let input = with_first_x(dir.path(), "noisy-gable.off", x);
        let model = out.path().join("m.obj");
        let run = structura(&[
            "simplify",
            "-q",
            input.to_str().unwrap(),
            "-o",
            model.to_str().unwrap(),
        ]);
        assert!(
            matches!(run.status.code(), Some(0 | 4)),
            "x = {x}: {:?} {}",
            run.status,
            stderr(&run)
        );
        if run.status.code() == Some(4) {
            assert!(files_in(out.path()).is_empty(), "x = {x}");
        }
    }
}

/// Items 2 and 8: output paths are checked before the input is read (the
/// input here does not exist, so a late check would give exit 3), and the
/// model and report are put in place together. `-o d/m.obj --report
/// d/nodir/r.json` used to exit 1 with `m.obj` written; `-o x.json
/// --report x.json` exited 0 with the report over the model; `-o m.stl`
/// failed after the whole run, naming a temporary file.
#[test]
fn bad_output_paths_are_usage_errors_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("folder.obj")).unwrap();
    let p = |name: &str| d.join(name).display().to_string();
    let cases: [(Vec<String>, &str); 8] = [
        (vec!["-o".into(), p("m.stl")], ".json (CityJSON)"),
        (vec!["-o".into(), p("m.txt")], ".off, .obj, .ply"),
        (vec!["-o".into(), p("m")], "extension"),
        (vec!["-o".into(), p("nodir/m.obj")], "folder does not exist"),
        (
            vec![
                "-o".into(),
                p("m.obj"),
                "--report".into(),
                p("nodir/r.json"),
            ],
            "folder does not exist",
        ),
        (
            vec!["-o".into(), p("x.json"), "--report".into(), p("x.json")],
            "both as the model",
        ),
        (vec!["-o".into(), p("folder.obj")], "is a folder"),
        (
            vec!["-o".into(), p("m.obj"), "--report".into(), p("folder.obj")],
            "is a folder",
        ),
    ];
    for (outputs, says) in cases {
        let mut args = vec!["simplify", "/no/such/input.off"];
        args.extend(outputs.iter().map(String::as_str));
        let run = structura(&args);
        let message = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {message}");
        assert!(message.contains(says), "{args:?}: {message}");
        assert!(!message.contains(".structura-"), "{message}");
        assert_eq!(files_in(d), ["folder.obj"], "{args:?}");
    }
}

/// Runs structura with standard output a pipe whose reading end is closed
/// before it prints anything.
fn with_closed_stdout(args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

/// Item 3: a closed standard output (`structura info --json F | head -1`)
/// panicked with exit 101, and `synth … --truth T | true` panicked after
/// the mesh and before the truth. Now every file is written before
/// anything is printed, and a closed output ends the run quietly.
#[test]
fn a_closed_standard_output_ends_the_run_quietly_with_every_file_written() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).display().to_string();
    let runs: [Vec<String>; 3] = [
        vec!["info".into(), "--json".into(), fixture("noisy-gable.off")],
        vec![
            "synth".into(),
            "--kind".into(),
            "hip".into(),
            "-o".into(),
            p("hip.off"),
            "--truth".into(),
            p("hip.json"),
            "--model".into(),
            p("hip-true.obj"),
        ],
        vec![
            "simplify".into(),
            fixture("noisy-gable.off"),
            "-o".into(),
            p("gable.obj"),
            "--report".into(),
            p("gable.json"),
        ],
    ];
    for args in &runs {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let run = with_closed_stdout(&args);
        assert_eq!(run.status.code(), Some(0), "{args:?}: {}", stderr(&run));
        assert!(!stderr(&run).contains("panicked"), "{}", stderr(&run));
    }
    assert_eq!(
        files_in(dir.path()),
        [
            "gable.json",
            "gable.obj",
            "hip-true.obj",
            "hip.json",
            "hip.off"
        ]
    );
}

/// Item 4: coordinates beyond about 1.4e154 were read and then failed with
/// exit 1, "plane 0 is not finite or has a zero normal", naming no file.
/// They are now refused at reading, with the file and line.
#[test]
fn coordinates_beyond_the_limit_are_refused_at_reading_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let input = with_first_x(dir.path(), "noisy-gable.off", "1e155");
    let out = dir.path().join("m.obj");
    for args in [
        vec!["info", input.to_str().unwrap()],
        vec![
            "simplify",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ],
    ] {
        let run = structura(&args);
        let message = stderr(&run);
        assert_eq!(run.status.code(), Some(3), "{message}");
        assert!(
            message.contains("outlier-1e155.off:line 3:") && message.contains("1e155"),
            "{message}"
        );
    }
    assert!(!out.exists());
    // Just inside the limit the coordinate is read (whatever the model).
    let near = with_first_x(dir.path(), "noisy-gable.off", "1e99");
    assert!(
        structura(&["info", near.to_str().unwrap()])
            .status
            .success()
    );
}

/// Item 5: `synth --edge-length 1e-9`, or a CityJSON model in millimetres
/// read as metres, meshed for minutes with growing memory. The dense
/// mesh's size is now estimated first and refused past `--max-faces`.
#[test]
fn synth_refuses_a_dense_mesh_past_its_face_limit_before_meshing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.off");
    let run = structura(&[
        "synth",
        "--edge-length",
        "1e-9",
        "-o",
        out.to_str().unwrap(),
    ]);
    let message = stderr(&run);
    assert_eq!(run.status.code(), Some(3), "{message}");
    assert!(message.contains("--max-faces"), "{message}");
    // The default gable has about 4,000 triangles: a limit of 1,000
    // refuses it, one of 10,000 does not.
    let run = structura(&["synth", "--max-faces", "1000", "-o", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(3), "{}", stderr(&run));
    assert!(!out.exists());
    let run = structura(&["synth", "--max-faces", "10000", "-o", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
}

/// Item 6: planarity's k-rings held the whole fan next to a fan's centre,
/// so its cost grew with the square of the valence (a cylinder of 20,000
/// sides took 7.9 s in planarity). Rings are now capped, so a rim vertex's
/// ring is bounded whatever the fan; the segmentation of the cylinder
/// still finds its two caps (timings: docs/benchmarks.md).
#[test]
fn rings_next_to_a_fan_centre_are_bounded_and_the_caps_still_segment() {
    let mesh = structura::synth::fan_cylinder(20_000);
    let topology = Topology::new(&mesh);
    let mut walker = RingWalker::new(&topology);
    let (mut full, mut capped) = (Vec::new(), Vec::new());
    walker.vertex_ring(&topology, &[VertexId(0)], 3, &mut full);
    let cap = structura::analysis::planarity::MAX_RING_VERTICES;
    walker.vertex_ring_at_most(&topology, &[VertexId(0)], 3, cap, &mut capped);
    assert!(full.len() > 20_000, "{}", full.len());
    assert_eq!(capped.len(), cap);
    assert_eq!(capped, full[..cap]);

    let analysis = structura::analysis::structure::analyse(
        &mesh,
        &structura::analysis::AnalysisParams::default(),
    )
    .unwrap();
    let horizontal = analysis
        .structure
        .planes
        .iter()
        .filter(|p| p.normal[2].abs() > 0.999)
        .count();
    assert_eq!(horizontal, 2, "{:?}", analysis.structure.planes);
}

/// Item 7: with the box or vertices extent, the scaffold and the
/// arrangements ran to the end whatever the time limit; they now stop at
/// the deadline (the partition of the local extent already did).
#[test]
fn the_scaffold_and_arrangements_stop_at_a_passed_deadline() {
    use structura::candidates::arrangement::{arrange, arrange_within};
    use structura::candidates::scaffold::{Extent, ScaffoldError, build_scaffold_within};
    use structura::candidates::{Step, build_candidates, build_candidates_within};
    let house = structura::synth::generate(&structura::synth::SynthParams {
        kind: structura::synth::Kind::Hip,
        ..Default::default()
    })
    .unwrap();
    let params = structura::pipeline::params::Params::default();
    let analysis =
        structura::analysis::structure::analyse(&house.mesh, &params.analysis()).unwrap();
    let input = structura::pipeline::simplify::scaffold_input(&house.mesh, &analysis, &params)
        .unwrap()
        .0;
    let passed = Some(std::time::Instant::now());
    let later = Some(std::time::Instant::now() + std::time::Duration::from_secs(3600));
    for (extent, first) in [
        (Extent::Box, Step::Scaffold),
        (Extent::Vertices, Step::Scaffold),
        (Extent::Local, Step::Partition),
    ] {
        let scaffold_params = structura::candidates::scaffold::ScaffoldParams {
            extent,
            ..params.scaffold
        };
        assert!(matches!(
            build_candidates_within(&input, &scaffold_params, passed, &mut |_| {}),
            Err((step, ScaffoldError::TimeLimit)) if step == first
        ));
        let built = build_candidates(&input, &scaffold_params).unwrap();
        assert_eq!(
            build_candidates_within(&input, &scaffold_params, later, &mut |_| {})
                .unwrap()
                .candidates
                .faces
                .len(),
            built.candidates.faces.len()
        );
        if extent != Extent::Local {
            assert!(matches!(
                build_scaffold_within(&input, &scaffold_params, passed),
                Err(ScaffoldError::TimeLimit)
            ));
            assert!(matches!(
                arrange_within(&built.scaffold, passed),
                Err(ScaffoldError::TimeLimit)
            ));
            assert_eq!(
                arrange_within(&built.scaffold, later).unwrap().faces.len(),
                arrange(&built.scaffold).faces.len()
            );
        } else {
            // The local extent's scaffold comes only with its candidates.
            assert!(matches!(
                build_scaffold_within(&input, &scaffold_params, later),
                Err(ScaffoldError::NoLines)
            ));
        }
    }
}

/// Item 9: raw bytes of a file reached the terminal in error messages,
/// an OBJ starting with a UTF-8 byte-order mark was refused, and a `.stl`
/// linked to `/dev/zero` was read until the memory ran out.
#[test]
fn messages_escape_the_files_bytes_a_bom_is_skipped_and_endless_input_is_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let escape = dir.path().join("escape.off");
    std::fs::write(
        &escape,
        b"OFF\n3 1 0\n0 0 0\n1 \x1b[31mred 0\n0 1 0\n3 0 1 2\n",
    )
    .unwrap();
    let run = structura(&["info", escape.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(3));
    assert!(!run.stderr.contains(&0x1b), "{:?}", stderr(&run));
    assert!(stderr(&run).contains("\\u{1b}[31mred"), "{}", stderr(&run));

    let bom = dir.path().join("bom.obj");
    let mut file = std::fs::File::create(&bom).unwrap();
    file.write_all(b"\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
        .unwrap();
    drop(file);
    let run = structura(&["info", "--json", bom.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));

    #[cfg(unix)]
    {
        let zero = dir.path().join("zero.stl");
        std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
        let out = dir.path().join("m.obj");
        let run = structura(&[
            "simplify",
            zero.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--max-faces",
            "1000",
        ]);
        let message = stderr(&run);
        assert_eq!(run.status.code(), Some(3), "{message}");
        assert!(message.contains("stream or device"), "{message}");
        assert!(!out.exists());
    }

    // A sparse file claiming 8 TiB: its size hint must not abort the
    // allocation (it did, with the whole size reserved up front).
    let sparse = dir.path().join("sparse.off");
    let file = std::fs::File::create(&sparse).unwrap();
    if file.set_len(1 << 43).is_ok() {
        drop(file);
        let run = structura(&["info", sparse.to_str().unwrap()]);
        assert_eq!(run.status.code(), Some(3), "{}", stderr(&run));
    }
}

/// Item 10: each earcut triangle was turned on its own to agree with the
/// polygon's normal, so a sliver whose rounded area had the wrong sign was
/// flipped and the polygon read back "oriented no". This hexagon (a
/// tilted, nearly collinear run of corners far from the origin, found by a
/// random search that hit 3,168 such cases in 200,000) gave the triangles
/// (1 3 4) and (1 3 2), which share the edge 1 → 3 in one direction.
#[test]
fn a_polygon_with_a_sliver_ear_triangulates_consistently_oriented() {
    use structura::mesh::{MeshReport, PolygonMesh, clean};
    let positions = vec![
        [483365.8426096977, 241682.92130484886, 10.0],
        [483367.7494959279, 241682.96067052378, 9.901184498601987],
        [483368.28503773414, 241682.9717262251, 9.873432537699241],
        [483368.8379532798, 241682.98314058917, 9.844780263637217],
        [483368.89364770934, 241682.61362570152, 10.772334509123027],
        [483365.8983041273, 241682.5517899612, 10.92755424548581],
    ];
    let mut polygon = PolygonMesh {
        positions,
        ..PolygonMesh::default()
    };
    polygon.push_face((0..6).map(VertexId));
    let cleaned = clean(&polygon).unwrap();
    let mut directed = std::collections::HashSet::new();
    for t in &cleaned.mesh.triangles {
        for i in 0..3 {
            assert!(
                directed.insert((t[i], t[(i + 1) % 3])),
                "{:?}",
                cleaned.mesh.triangles
            );
        }
    }
    assert!(MeshReport::new(&cleaned.mesh, &cleaned.counts).consistently_oriented);
}

/// The CityJSON document of `mesh` simplified at the defaults.
fn cityjson_of(mesh: &TriangleMesh, dir: &Path) -> serde_json::Value {
    let r = structura::pipeline::simplify::simplify(
        mesh,
        &structura::pipeline::params::Params::default(),
    )
    .unwrap();
    assert!(r.certificate.is_valid());
    let path = dir.join("m.city.json");
    structura::assembly::cityjson::write_cityjson(
        &path,
        &r.scaffold,
        &r.assembled,
        "m",
        &Default::default(),
    )
    .unwrap();
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// How many surfaces of each semantic type each solid of `doc` has.
fn surface_types(doc: &serde_json::Value) -> Vec<std::collections::BTreeMap<String, usize>> {
    let mut solids = Vec::new();
    for object in doc["CityObjects"].as_object().unwrap().values() {
        for geometry in object["geometry"].as_array().into_iter().flatten() {
            let semantics = &geometry["semantics"];
            let names: Vec<&str> = semantics["surfaces"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s["type"].as_str().unwrap())
                .collect();
            let mut counts = std::collections::BTreeMap::new();
            for v in semantics["values"][0].as_array().unwrap() {
                *counts
                    .entry(names[v.as_u64().unwrap() as usize].to_string())
                    .or_default() += 1;
            }
            solids.push(counts);
        }
    }
    solids
}

/// Item 11: the bottom of a closed noisy building was labelled
/// OuterCeilingSurface (15 of 15 round trips at σ = 0.05), because the
/// rule wanted the whole polygon within 1 mm of the lowest height; and a
/// part standing on higher ground had no GroundSurface. Ground is now
/// told by the plane that carries each part's lowest corner.
#[test]
fn noisy_bottoms_and_parts_on_higher_ground_are_ground_surfaces() {
    use structura::synth::{Kind, SynthParams, generate};
    let dir = tempfile::tempdir().unwrap();
    for (kind, seed) in [(Kind::Gable, 1), (Kind::Hip, 2), (Kind::LGable, 3)] {
        let house = generate(&SynthParams {
            kind,
            seed,
            noise: 0.05,
            ..SynthParams::default()
        })
        .unwrap();
        let solids = surface_types(&cityjson_of(&house.mesh, dir.path()));
        assert_eq!(solids.len(), 1);
        assert_eq!(
            solids[0].get("GroundSurface"),
            Some(&1),
            "{kind:?}: {solids:?}"
        );
        assert_eq!(solids[0].get("OuterCeilingSurface"), None, "{kind:?}");
    }
    // Two boxes 40 m apart, the second standing 6 m higher: two parts,
    // each with its ground.
    let boxes: Vec<TriangleMesh> = [[0.0, 0.0, 0.0], [40.0, 0.0, 6.0]]
        .into_iter()
        .map(|translate| {
            generate(&SynthParams {
                kind: Kind::Box,
                noise: 0.02,
                translate,
                ..SynthParams::default()
            })
            .unwrap()
            .mesh
        })
        .collect();
    let mut both = boxes[0].clone();
    let offset = both.positions.len() as u32;
    both.positions.extend(&boxes[1].positions);
    both.triangles.extend(
        boxes[1]
            .triangles
            .iter()
            .map(|t| t.map(|v| VertexId(v.0 + offset))),
    );
    let solids = surface_types(&cityjson_of(&both, dir.path()));
    assert_eq!(solids.len(), 2, "{solids:?}");
    for solid in &solids {
        assert_eq!(solid.get("GroundSurface"), Some(&1), "{solids:?}");
    }
}

/// Item 12, the papercuts a user sees: the selection weights are flags
/// and range-checked (`lambda_fitting = 5` was accepted), `--help` says
/// the defaults and kinds, `compare` of two coarse models samples by area
/// (it took 10 samples: the larger vertex count), and a mesh can be
/// written into any writer.
#[test]
fn weights_are_checked_help_is_right_and_coarse_models_are_sampled_densely() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.obj");
    let params = dir.path().join("p.toml");
    std::fs::write(&params, "[selection]\nlambda_fitting = 5\n").unwrap();
    for extra in [
        vec!["--lambda-fitting", "5"],
        vec!["--lambda-coverage", "-0.1"],
        vec!["--params", params.to_str().unwrap()],
    ] {
        let gable = fixture("noisy-gable.off");
        let mut args = vec!["simplify", gable.as_str(), "-o", out.to_str().unwrap()];
        args.extend(&extra);
        let run = structura(&args);
        assert_eq!(run.status.code(), Some(2), "{extra:?}: {}", stderr(&run));
        assert!(
            stderr(&run).contains("selection.lambda_"),
            "{}",
            stderr(&run)
        );
    }
    let run = structura(&[
        "simplify",
        &fixture("noisy-gable.off"),
        "-o",
        out.to_str().unwrap(),
        "--lambda-complexity",
        "0.5",
        "-q",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));

    let help = String::from_utf8(structura(&["simplify", "--help"]).stdout).unwrap();
    assert!(help.contains("all (default, PolyFit's) or graph"), "{help}");
    assert!(help.contains("--lambda-fitting"), "{help}");
    let help = String::from_utf8(structura(&["synth", "--help"]).stdout).unwrap();
    assert!(
        help.contains("chimney-dormer") && help.contains("district"),
        "{help}"
    );

    // Two boxes of 8 corners each, one larger.
    let cube = |size: f64| {
        let mut text = String::new();
        for i in 0..8 {
            let c = |k: usize| if i >> k & 1 == 1 { size } else { 0.0 };
            text.push_str(&format!("v {} {} {}\n", c(0), c(1), c(2)));
        }
        // OBJ counts vertices from 1.
        for f in structura::mesh::CUBE_QUADS.map(|q| q.map(|i| i + 1)) {
            text.push_str(&format!("f {} {} {} {}\n", f[0], f[1], f[2], f[3]));
        }
        text
    };
    let (a, b) = (dir.path().join("a.obj"), dir.path().join("b.obj"));
    std::fs::write(&a, cube(10.0)).unwrap();
    std::fs::write(&b, cube(10.5)).unwrap();
    let run = structura(&[
        "compare",
        "--json",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let d: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert!(d["a_to_b"]["samples"].as_u64().unwrap() > 1000, "{d}");
    // The sampled Hausdorff distance of the two boxes is their corner gap.
    let gap = (3.0f64 * 0.25).sqrt();
    assert!((d["hausdorff"].as_f64().unwrap() - gap).abs() < 0.05, "{d}");
}

/// Issue 34, item 6: a failing command whose stderr cannot be written
/// (`2>/dev/full`) panicked in `eprintln!` and exited 101; it now exits
/// with the code it gives when its message can be written.
#[test]
fn an_unwritable_stderr_keeps_the_documented_exit_code() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.obj").display().to_string();
    let city = dir.path().join("x.city.json").display().to_string();
    let missing = dir.path().join("missing.off").display().to_string();
    let commands: [Vec<&str>; 4] = [
        vec!["info", &missing],
        vec!["simplify", &missing, "-o", &out],
        vec!["compare", &missing, &missing],
        vec!["batch", &missing, "-o", &city],
    ];
    for args in &commands {
        let written = structura(args);
        let full = Command::new(env!("CARGO_BIN_EXE_structura"))
            .args(args)
            .stderr(std::fs::File::create("/dev/full").unwrap())
            .status()
            .unwrap();
        assert_ne!(written.status.code(), Some(0), "{args:?}");
        assert_eq!(full.code(), written.status.code(), "{args:?}");
    }
    assert!(files_in(dir.path()).is_empty());
}

/// Whether `path` is a FIFO, a character device, a symbolic link or a
/// regular file (`fifo`, `char`, `link`, `file`), without following it.
fn node_kind(path: &Path) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let kind = std::fs::symlink_metadata(path).unwrap().file_type();
    if kind.is_fifo() {
        "fifo"
    } else if kind.is_char_device() {
        "char"
    } else if kind.is_symlink() {
        "link"
    } else {
        "file"
    }
}

/// Issue 34, items 1 to 3 and the first of 9: outputs were renamed over
/// whatever their names held. `--report` naming a device or a FIFO exited
/// 0 with the node made a plain file; `--report in.off` or `-o in.off`
/// replaced the input; a second spelling (`sub/../sub/s.obj`) or a link
/// to the model made the report overwrite it; `synth -o a.off --truth
/// a.off` and `--model a.off` kept one of two files; `-o x.json/` ran the
/// whole pipeline, then exited 1; `synth -o a.stl`, a missing folder or a
/// folder exited 1. Each is now exit 2 before any work, naming the path,
/// and every node is left as it was. (The device is a copy of
/// /dev/null's node, made when the tests run as root.)
#[test]
fn outputs_never_replace_the_input_a_special_file_or_each_other() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let input = d.join("in.off");
    std::fs::copy(fixture("noisy-gable.off"), &input).unwrap();
    let original = std::fs::read(&input).unwrap();
    std::fs::create_dir(d.join("sub")).unwrap();
    std::fs::create_dir(d.join("folder")).unwrap();
    std::os::unix::fs::symlink("sub/s.obj", d.join("link.json")).unwrap();
    let made = |tool: &str, args: &[&str]| {
        Command::new(tool)
            .args(args)
            .status()
            .is_ok_and(|s| s.success())
    };
    assert!(made("mkfifo", &[d.join("fifo").to_str().unwrap()]));
    let device = made("mknod", &[d.join("null").to_str().unwrap(), "c", "1", "3"]);
    let p = |name: &str| d.join(name).display().to_string();
    let i = p("in.off");
    let mut cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "simplify".into(),
                i.clone(),
                "-o".into(),
                p("x.obj"),
                "--report".into(),
                i.clone(),
            ],
            "is the input",
        ),
        (
            vec!["simplify".into(), i.clone(), "-o".into(), i.clone()],
            "is the input",
        ),
        (
            vec![
                "simplify".into(),
                i.clone(),
                "-o".into(),
                p("folder/../in.off"),
            ],
            "is the input",
        ),
        (
            vec![
                "simplify".into(),
                i.clone(),
                "-o".into(),
                p("sub/s.obj"),
                "--report".into(),
                p("sub/../sub/s.obj"),
            ],
            "named both",
        ),
        (
            vec![
                "simplify".into(),
                i.clone(),
                "-o".into(),
                p("sub/s.obj"),
                "--report".into(),
                p("link.json"),
            ],
            "named both",
        ),
        (
            vec![
                "simplify".into(),
                i.clone(),
                "-o".into(),
                p("x.obj"),
                "--report".into(),
                p("fifo"),
            ],
            "is a FIFO",
        ),
        (
            vec![
                "simplify".into(),
                i.clone(),
                "-o".into(),
                format!("{}/", p("x.json")),
            ],
            "ends in '/'",
        ),
        (
            vec![
                "synth".into(),
                "-o".into(),
                p("same.off"),
                "--truth".into(),
                p("same.off"),
            ],
            "named both",
        ),
        (
            vec![
                "synth".into(),
                "-o".into(),
                p("a.off"),
                "--model".into(),
                p("a.off"),
            ],
            "named both",
        ),
        (vec!["synth".into(), "-o".into(), p("a.stl")], "extension"),
        (
            vec!["synth".into(), "-o".into(), p("nodir/a.off")],
            "folder does not exist",
        ),
        (vec!["synth".into(), "-o".into(), p("folder")], "extension"),
        (
            vec![
                "synth".into(),
                "-o".into(),
                p("a.off"),
                "--truth".into(),
                p("fifo"),
            ],
            "is a FIFO",
        ),
        (
            vec![
                "batch".into(),
                i.clone(),
                "-o".into(),
                p("x.json"),
                "--report".into(),
                p("fifo"),
            ],
            "is a FIFO",
        ),
        (
            vec![
                "batch".into(),
                i.clone(),
                "-o".into(),
                p("x.json"),
                "--report".into(),
                i.clone(),
            ],
            "is the input",
        ),
        (
            vec![
                "batch".into(),
                i.clone(),
                "-o".into(),
                format!("{}/", p("x.json")),
            ],
            "ends in '/'",
        ),
        (
            vec!["batch".into(), p(""), "-o".into(), p("")],
            "is the input folder",
        ),
        (
            vec![
                "baseline".into(),
                "qem".into(),
                i.clone(),
                "--faces".into(),
                "10".into(),
                "-o".into(),
                i.clone(),
            ],
            "is the input",
        ),
    ];
    if device {
        cases.push((
            vec![
                "simplify".into(),
                i.clone(),
                "-o".into(),
                p("x.obj"),
                "--report".into(),
                p("null"),
            ],
            "is a character device",
        ));
        cases.push((
            vec![
                "synth".into(),
                "-o".into(),
                p("a.off"),
                "--model".into(),
                p("null"),
            ],
            "extension",
        ));
        cases.push((
            vec![
                "batch".into(),
                i.clone(),
                "-o".into(),
                p("x.json"),
                "--report".into(),
                p("null"),
            ],
            "is a character device",
        ));
    }
    let before = files_in(d);
    for (args, says) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let run = structura(&args);
        let message = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {message}");
        assert!(message.contains(says), "{args:?}: {message}");
        assert_eq!(files_in(d), before, "{args:?}");
        assert!(files_in(&d.join("sub")).is_empty(), "{args:?}");
    }
    assert_eq!(std::fs::read(&input).unwrap(), original);
    assert_eq!(node_kind(&d.join("fifo")), "fifo");
    assert_eq!(node_kind(&d.join("link.json")), "link");
    if device {
        assert_eq!(node_kind(&d.join("null")), "char");
    }
}

/// Writing to a symbolic link writes the file it points to, as a shell's
/// `>` does, and leaves the link a link (the staged rename used to
/// replace the link with the file).
#[test]
fn an_output_through_a_symbolic_link_writes_its_target() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("real")).unwrap();
    std::os::unix::fs::symlink("real/box.off", d.join("box.off")).unwrap();
    std::os::unix::fs::symlink("real/truth.json", d.join("truth.json")).unwrap();
    let run = structura(&[
        "synth",
        "--kind",
        "box",
        "-o",
        d.join("box.off").to_str().unwrap(),
        "--truth",
        d.join("truth.json").to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(node_kind(&d.join("box.off")), "link");
    assert_eq!(node_kind(&d.join("truth.json")), "link");
    assert_eq!(files_in(&d.join("real")), ["box.off", "truth.json"]);
    assert!(
        std::fs::read_to_string(d.join("real/box.off"))
            .unwrap()
            .starts_with("OFF")
    );
}

/// Runs structura with standard output `/dev/full` (every write fails
/// with "no space left").
fn with_full_stdout(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(args)
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap()
}

/// Issue 34, items 7 and 9: `--help > /dev/full` exited 0 with nothing
/// shown (the help is the product: now exit 1); `simplify … > /dev/full`
/// exited 1 after writing a certified model (the summary only describes
/// the files: now exit 0 with a warning, as for `synth`); `compare
/// --samples 1000000000` aborted (exit 134) allocating 24 GB (now exit 2,
/// at most 20,000,000).
#[test]
fn a_full_standard_output_and_huge_sample_counts_keep_the_documented_codes() {
    for args in [
        vec!["--help"],
        vec!["simplify", "--help"],
        vec!["--version"],
    ] {
        let run = with_full_stdout(&args);
        assert_eq!(run.status.code(), Some(1), "{args:?}");
        assert!(stderr(&run).contains("standard output"), "{args:?}");
    }
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("box.off").display().to_string();
    let model = dir.path().join("m.obj").display().to_string();
    let run = with_full_stdout(&["synth", "--kind", "box", "-o", &mesh]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(stderr(&run).contains("warning: cannot write the summary"));
    let run = with_full_stdout(&["simplify", &mesh, "-o", &model]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(stderr(&run).contains("warning: cannot write the summary"));
    assert_eq!(files_in(dir.path()), ["box.off", "m.obj"]);
    // info and compare print their product: a full output is a failure.
    assert_eq!(with_full_stdout(&["info", &mesh]).status.code(), Some(1));
    assert_eq!(
        with_full_stdout(&["compare", &mesh, &model]).status.code(),
        Some(1)
    );
    let run = structura(&["compare", &mesh, &model, "--samples", "1000000000"]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    assert!(stderr(&run).contains("20000000"), "{}", stderr(&run));
    assert!(
        structura(&["compare", &mesh, &model, "--samples", "0"])
            .status
            .success()
    );
}

/// Issue 34, item 11: a scale or translation that leaves the building
/// below f64's resolution said only "face 0 has no area" (exit 3); it is
/// a parameter error (exit 2) that names the parameters and the size.
#[test]
fn synth_says_which_scale_or_translation_f64_cannot_represent() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.off").display().to_string();
    for (flag, value) in [
        ("--scale", "1e-300"),
        ("--scale", "1e200"),
        ("--translate", "1e100,0,0"),
    ] {
        let run = structura(&["synth", "-o", &out, flag, value]);
        let said = stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{flag} {value}: {said}");
        assert!(
            said.contains("f64 cannot represent") && said.contains("across"),
            "{said}"
        );
        assert!(said.contains(value.split(',').next().unwrap()), "{said}");
    }
    assert!(files_in(dir.path()).is_empty());
}

/// Issue 34, item 4: a ring of many corners made the reader quadratic (a
/// scan of the whole ring per spike removed; earcut on a ring that goes
/// round the same square again and again): 100,000 corners took 5.2 s at
/// `--time-limit 2`, 2,000,000 ran past 30 s. The reader's clean-up is now
/// one pass and a ring is cut at the corners it passes twice. Here rings
/// of 400,000 corners (the square over and over, a spike back and forth,
/// one corner repeated) must end as certified cubes; the bound, ten times
/// the budget, is far below what the quadratic passes took (minutes) and
/// far above what a loaded machine adds to a linear one.
#[test]
fn rings_of_many_corners_are_read_in_linear_time() {
    let square = structura::mesh::CUBE_QUADS[0];
    let n = 400_000;
    let rings: [(&str, Vec<usize>); 3] = [
        (
            "the square over and over",
            (0..n).map(|i| square[i % 4]).collect(),
        ),
        (
            "a spike back and forth",
            (0..n)
                .map(|i| square[i % 2])
                .chain([square[2], square[3]])
                .collect(),
        ),
        (
            "one corner repeated",
            std::iter::repeat_n(square[0], n).chain(square).collect(),
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (what, ring) in rings {
        let input = dir.path().join("ring.city.json");
        std::fs::write(&input, crate::common::cube_with_bottom_ring(&ring)).unwrap();
        let model = dir.path().join("m.obj");
        let started = std::time::Instant::now();
        let run = structura(&[
            "simplify",
            "-q",
            input.to_str().unwrap(),
            "-o",
            model.to_str().unwrap(),
            "--time-limit",
            "2",
        ]);
        let took = started.elapsed();
        assert_eq!(run.status.code(), Some(0), "{what}: {}", stderr(&run));
        assert!(took.as_secs_f64() < 20.0, "{what}: {took:?}");
        let info = structura(&["info", "--json", model.to_str().unwrap()]);
        let report: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
        assert_eq!(report["faces"], 12, "{what}");
        std::fs::remove_file(&model).unwrap();
    }
}

/// Issue 34, item 4: the budget covers reading the input. A CityJSON
/// cube whose bottom ring has 400,000 corners takes tens of milliseconds
/// to read and repair; at `--time-limit 0.001` the run must stop in the
/// reading (exit 5, naming it and the file), not read the whole file
/// first and stop in segmentation on a budget it never had.
#[test]
fn the_time_limit_covers_reading_the_input() {
    let square = structura::mesh::CUBE_QUADS[0];
    let ring: Vec<usize> = (0..400_000).map(|i| square[i % 4]).collect();
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("ring.city.json");
    std::fs::write(&input, crate::common::cube_with_bottom_ring(&ring)).unwrap();
    let model = dir.path().join("m.obj");
    let run = structura(&[
        "simplify",
        input.to_str().unwrap(),
        "-o",
        model.to_str().unwrap(),
        "--time-limit",
        "0.001",
    ]);
    let message = stderr(&run);
    assert_eq!(run.status.code(), Some(5), "{message}");
    assert!(message.contains("while the file was read"), "{message}");
    assert!(message.contains(input.to_str().unwrap()), "{message}");
    assert!(!model.exists());
}

/// Issue 34, item 8: `simplify` of a 1 cm cube to CityJSON said
/// "certified as written and read back", then `info` and `compare` on the
/// file exited 3: the certificate read it without repair, `info` with the
/// reader's repair, whose 1 cm tolerance took the cube's opposite faces
/// for a wall two parts share. The certificate now also reads as `info`
/// does, and that reading must certify too; and the tolerance is at
/// most a hundredth of the building's size: cubes of 1 cm down to 10 µm
/// are written, certified and read back by `info` and `compare` alike.
#[test]
fn a_file_certified_as_written_is_read_back_by_info_and_compare() {
    let dir = tempfile::tempdir().unwrap();
    for side in ["0.01", "0.001", "0.00001"] {
        let s: f64 = side.parse().unwrap();
        let mesh = dir.path().join(format!("cube{side}.off"));
        let model = dir.path().join(format!("cube{side}.json"));
        let (mesh, model) = (mesh.to_str().unwrap(), model.to_str().unwrap());
        let dimensions = format!("{side},{side},{side},{side}");
        let edge = (s / 10.0).to_string();
        let run = structura(&[
            "synth",
            "--kind",
            "box",
            "--dimensions",
            &dimensions,
            "--edge-length",
            &edge,
            "-o",
            mesh,
        ]);
        assert!(run.status.success(), "{side}: {}", stderr(&run));
        let run = structura(&["simplify", "-q", mesh, "-o", model]);
        assert!(run.status.success(), "{side}: {}", stderr(&run));
        let info = structura(&["info", "--json", model]);
        assert!(info.status.success(), "{side}: {}", stderr(&info));
        let report: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
        assert_eq!(report["faces"], 12, "{side}");
        let volume = report["volume"].as_f64().unwrap();
        assert!(
            (volume / s.powi(3) - 1.0).abs() < 1e-6,
            "{side}: volume {volume}"
        );
        let compare = structura(&["compare", mesh, model]);
        assert!(compare.status.success(), "{side}: {}", stderr(&compare));
    }
}
