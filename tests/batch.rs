//! `structura batch`: a mesh of many buildings split into its buildings,
//! each as it would be alone; every LoD2 file of ../shared/data; the
//! same output whatever the threads and after a resumed kill; one
//! building's failure isolated; footprints.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{cjval_seq_verdict, cjval_verdict};

use structura::mesh::{self, PolygonMesh, TriangleMesh, VertexId};
use structura::pipeline::params::Params;
use structura::tools::batch::{ReportLine, Status, run_one};

fn structura(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn ok(args: &[&str]) -> Output {
    let out = structura(args);
    assert!(
        out.status.success(),
        "structura {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn lod2(name: &str) -> Option<PathBuf> {
    common::shared_data(&format!("lod2/{name}"))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn report_lines(path: &Path) -> Vec<ReportLine> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// Every `Building` of a CityJSON file: its id and the number of its
/// surfaces (over its parts).
fn buildings(path: &Path) -> Vec<(String, usize)> {
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let objects = doc["CityObjects"].as_object().unwrap();
    let surfaces = |o: &serde_json::Value| -> usize {
        o["geometry"]
            .as_array()
            .map(|g| {
                g.iter()
                    .map(|s| s["boundaries"][0].as_array().unwrap().len())
                    .sum()
            })
            .unwrap_or(0)
    };
    let mut out: Vec<(String, usize)> = objects
        .iter()
        .filter(|(_, o)| o["type"] == "Building")
        .map(|(id, o)| {
            let parts = o["children"].as_array().map_or(0, |c| {
                c.iter()
                    .map(|p| surfaces(&objects[p.as_str().unwrap()]))
                    .sum()
            });
            (id.clone(), surfaces(o) + parts)
        })
        .collect();
    out.sort();
    out
}

/// One mesh of all the meshes, vertices renumbered, in order.
fn merged(meshes: &[TriangleMesh]) -> TriangleMesh {
    let mut out = TriangleMesh::default();
    for m in meshes {
        let base = out.positions.len() as u32;
        out.positions.extend_from_slice(&m.positions);
        out.triangles
            .extend(m.triangles.iter().map(|t| t.map(|v| VertexId(v.0 + base))));
    }
    out
}

fn write_off(path: &Path, mesh: &TriangleMesh) {
    mesh::write_mesh(path, &PolygonMesh::from_triangles(mesh)).unwrap();
}

/// The dense, noisy meshes of the multi_lod buildings (`synth --all`), in
/// file-name order.
fn multi_lod_meshes(dir: &Path) -> Option<Vec<(PathBuf, TriangleMesh)>> {
    let city = lod2("cjio-multi_lod.city.json")?;
    let dense = dir.join("dense");
    std::fs::create_dir(&dense).unwrap();
    ok(&[
        "synth",
        "--cityjson",
        s(&city),
        "--all",
        "--noise",
        "0.05",
        "-o",
        s(&dense),
    ]);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dense)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "off"))
        .collect();
    files.sort();
    Some(
        files
            .into_iter()
            .map(|f| {
                let mesh = mesh::load(&f).unwrap().cleaned.mesh;
                (f, mesh)
            })
            .collect(),
    )
}

#[test]
fn a_merged_mesh_of_ten_buildings_splits_into_each_as_it_is_alone() {
    let dir = tempfile::tempdir().unwrap();
    let Some(solo) = multi_lod_meshes(dir.path()) else {
        return;
    };
    assert_eq!(solo.len(), 10);
    let meshes: Vec<TriangleMesh> = solo.iter().map(|(_, m)| m.clone()).collect();
    let input = dir.path().join("merged.off");
    write_off(&input, &merged(&meshes));
    let mut outputs = Vec::new();
    for jobs in ["1", "2"] {
        let out = dir.path().join(format!("jobs{jobs}.city.json"));
        let report = dir.path().join(format!("jobs{jobs}.jsonl"));
        ok(&[
            "batch",
            s(&input),
            "-o",
            s(&out),
            "--report",
            s(&report),
            "--jobs",
            jobs,
            "-q",
        ]);
        outputs.push((std::fs::read(&out).unwrap(), report_lines(&report), out));
    }
    assert!(outputs[0].0 == outputs[1].0, "--jobs 1 and 2 differ");
    let (_, lines, out) = &outputs[1];
    cjval_verdict(out).unwrap();
    let written = buildings(out);
    assert_eq!(written.len(), 10, "{written:?}");
    let mut lines = lines.clone();
    lines.sort_by_key(|l| l.index);
    assert_eq!(lines.len(), 10);
    for (k, ((file, mesh), line)) in solo.iter().zip(&lines).enumerate() {
        assert_eq!(line.id, format!("merged-{}", k + 1));
        assert_eq!(line.status, Status::Ok, "{line:?}");
        // The CLI on the building's own file.
        let report = dir.path().join("solo.json");
        let model = dir.path().join("solo.obj");
        ok(&[
            "simplify",
            s(file),
            "-o",
            s(&model),
            "--report",
            s(&report),
            "-q",
        ]);
        let alone: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        let counts = line.counts.as_ref().unwrap();
        assert_eq!(
            counts.output_polygons as u64,
            alone["counts"]["output_polygons"].as_u64().unwrap(),
            "{}",
            file.display()
        );
        let volume = alone["certificate"]["report"]["volume"].as_f64().unwrap();
        assert!(
            (counts.volume - volume).abs() <= 1e-6 * volume.abs(),
            "{}: {} against {volume}",
            file.display(),
            counts.volume
        );
        // The library on the building's own mesh: the same model (the
        // fits sum the vertices in another order, so corners may differ
        // in the last bits).
        let done = run_one(mesh, &Params::default()).unwrap();
        let model = line.model.as_ref().unwrap();
        assert_eq!(model.polygons, done.model.polygons, "{}", file.display());
        assert_eq!(model.surfaces, done.model.surfaces, "{}", file.display());
        for (p, q) in model.positions.iter().zip(&done.model.positions) {
            let gap = (0..3).map(|i| (p[i] - q[i]).abs()).fold(0.0, f64::max);
            assert!(gap < 1e-6, "{}: {p:?} against {q:?}", file.display());
        }
        let id = format!("merged-{}", k + 1);
        let surfaces = written.iter().find(|(i, _)| *i == id).unwrap().1;
        assert_eq!(surfaces, counts.output_polygons, "{id}");
    }
}

#[test]
fn every_lod2_file_gives_valid_cityjson_and_a_line_per_building() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "cjio-DH_01_subs.city.json",
        "cjio-multi_lod.city.json",
        "cjio-rotterdam_subset.city.json",
        "val3dity-3dbag_b2.city.jsonl",
    ] {
        let Some(input) = lod2(name) else { continue };
        let out = dir.path().join(format!("{name}.out.city.json"));
        let report = dir.path().join(format!("{name}.jsonl"));
        let run = structura(&[
            "batch",
            s(&input),
            "-o",
            s(&out),
            "--report",
            s(&report),
            "-q",
        ]);
        // A building's last line is the one that counts: a model that
        // fails its certificate once written gets a second line.
        let all = report_lines(&report);
        let mut lines: Vec<ReportLine> = Vec::new();
        for line in all {
            match lines.iter_mut().find(|l| l.id == line.id) {
                Some(earlier) => {
                    assert_eq!(earlier.status, Status::Ok, "{name}: {}", line.id);
                    let kind = line.error.as_ref().map(|e| e.kind);
                    assert_eq!(
                        kind,
                        Some(structura::tools::batch::FailureKind::NotCertifiedAsWritten),
                        "{name}: {}",
                        line.id
                    );
                    *earlier = line;
                }
                None => lines.push(line),
            }
        }
        let expected = structura::synth::read_cityjson(&input, 0.01).unwrap();
        let mut ids: Vec<&str> = lines.iter().map(|l| l.id.as_str()).collect();
        ids.sort();
        let mut want: Vec<&str> = expected.iter().map(|b| b.id.as_str()).collect();
        want.sort();
        assert_eq!(ids, want, "{name}: a line per building");
        let failed = lines.iter().filter(|l| l.status == Status::Error).count();
        assert_eq!(
            run.status.code(),
            Some(if failed == 0 { 0 } else { 6 }),
            "{name}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        for line in lines.iter().filter(|l| l.status == Status::Error) {
            let e = line.error.as_ref().unwrap();
            assert!(!e.message.is_empty(), "{name}: {}", line.id);
        }
        // The reader's repairs are on the lines of the buildings it repaired:
        // Rotterdam's row houses, one 3D BAG building, none of the others.
        let repaired = lines.iter().filter(|l| l.repairs.is_some()).count();
        let expected = match name {
            "cjio-rotterdam_subset.city.json" => 16,
            "val3dity-3dbag_b2.city.jsonl" => 1,
            _ => 0,
        };
        assert_eq!(repaired, expected, "{name}: lines with repairs");
        cjval_verdict(&out).unwrap_or_else(|e| panic!("{name}: {e}"));
        let written: Vec<String> = buildings(&out).into_iter().map(|(id, _)| id).collect();
        let mut modelled: Vec<String> = lines
            .iter()
            .filter(|l| l.status == Status::Ok)
            .map(|l| l.id.clone())
            .collect();
        modelled.sort();
        assert_eq!(written, modelled, "{name}");
        assert!(!modelled.is_empty(), "{name}: no building modelled");
    }
}

/// Six generator buildings in a directory.
fn generated(dir: &Path) -> PathBuf {
    let input = dir.join("in");
    std::fs::create_dir(&input).unwrap();
    for (k, kind) in ["box", "gable", "hip", "shed", "l-gable", "parapet"]
        .iter()
        .enumerate()
    {
        let seed = (k + 1).to_string();
        let file = input.join(format!("{kind}.off"));
        ok(&[
            "synth",
            "--kind",
            kind,
            "--seed",
            &seed,
            "--noise",
            "0.02",
            "-o",
            s(&file),
        ]);
    }
    input
}

#[test]
fn a_batch_killed_mid_way_and_resumed_gives_the_same_output() {
    let dir = tempfile::tempdir().unwrap();
    let input = generated(dir.path());
    let whole = dir.path().join("whole.city.json");
    let whole_report = dir.path().join("whole.jsonl");
    ok(&[
        "batch",
        s(&input),
        "-o",
        s(&whole),
        "--report",
        s(&whole_report),
        "--jobs",
        "1",
        "-q",
    ]);
    let expected = std::fs::read(&whole).unwrap();
    let text = std::fs::read_to_string(&whole_report).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 6);

    // Killed after two buildings, in the middle of writing the third line.
    let out = dir.path().join("resumed.city.json");
    let report = dir.path().join("resumed.jsonl");
    let cut = format!(
        "{}\n{}\n{}",
        lines[0],
        lines[1],
        &lines[2][..lines[2].len() / 2]
    );
    std::fs::write(&report, &cut).unwrap();
    let args = [
        "batch",
        s(&input),
        "-o",
        s(&out),
        "--report",
        s(&report),
        "--resume",
        "--jobs",
        "2",
        "-q",
    ];
    ok(&args);
    assert!(
        std::fs::read(&out).unwrap() == expected,
        "the resumed output differs"
    );
    let resumed = report_lines(&report);
    assert_eq!(
        resumed.len(),
        6,
        "the cut line is dropped, the rest appended"
    );
    let mut ids: Vec<&str> = resumed.iter().map(|l| l.id.as_str()).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), 6);
    let after = std::fs::read_to_string(&report).unwrap();
    assert!(after.starts_with(&format!("{}\n{}\n", lines[0], lines[1])));

    // The models of the buildings the report lists come from it: a model
    // moved by 1 m in the report is moved in the output.
    let mut first: serde_json::Value = serde_json::from_str(lines[0]).unwrap();
    for p in first["model"]["positions"].as_array_mut().unwrap() {
        p[0] = (p[0].as_f64().unwrap() + 1.0).into();
    }
    std::fs::write(&report, format!("{first}\n")).unwrap();
    ok(&args);
    assert!(
        std::fs::read(&out).unwrap() != expected,
        "the listed model was run again"
    );

    // A real kill, whenever it falls, and a resume.
    let _ = std::fs::remove_file(&report);
    let mut child = Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(&args[..args.len() - 3])
        .args(["--jobs", "1", "-q"])
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while start.elapsed().as_secs() < 60 {
        let done = std::fs::read_to_string(&report).map_or(0, |t| t.lines().count());
        if done >= 2 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().ok();
    child.wait().unwrap();
    let _ = std::fs::remove_file(&out);
    ok(&args);
    assert!(
        std::fs::read(&out).unwrap() == expected,
        "resumed after a kill"
    );

    // A report of another input is refused.
    let other = dir.path().join("other");
    std::fs::create_dir(&other).unwrap();
    std::fs::copy(input.join("box.off"), other.join("box.off")).unwrap();
    let run = structura(&[
        "batch",
        s(&other),
        "-o",
        s(&out),
        "--report",
        s(&report),
        "--resume",
        "-q",
    ]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("not in this input"), "{stderr}");
}

/// Issue 33, item 4: the report is a manifest `--resume` can trust.
/// Every line records the parameters' hash and the input's identity;
/// resuming with other parameters is refused (exit 2, the report left as
/// it is) unless `--any-params`; a line without a model, or of an input
/// that changed since, runs again; a doubled line changes nothing; a run
/// without `--resume` does not replace a report unless `--force`.
#[test]
fn the_report_is_a_manifest_resume_can_trust() {
    let dir = tempfile::tempdir().unwrap();
    let input = generated(dir.path());
    let out = dir.path().join("out.city.json");
    let report = dir.path().join("r.jsonl");
    let run = |extra: &[&str]| {
        let args = [
            "batch",
            s(&input),
            "-o",
            s(&out),
            "--report",
            s(&report),
            "-q",
        ];
        structura(&[&args[..], extra].concat())
    };
    assert!(run(&[]).status.success());
    let expected = std::fs::read(&out).unwrap();
    let same_models = |path: &Path, bytes: &[u8]| {
        let models = |v: serde_json::Value| (v["CityObjects"].clone(), v["vertices"].clone());
        let a: serde_json::Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
        let b: serde_json::Value = serde_json::from_slice(bytes).unwrap();
        models(a) == models(b)
    };
    let text = std::fs::read_to_string(&report).unwrap();
    let lines = report_lines(&report);
    let hash = structura::tools::batch::params_sha256(&Params::default());
    for line in &lines {
        assert_eq!(
            line.params_sha256.as_deref(),
            Some(hash.as_str()),
            "{}",
            line.id
        );
        let identity = line.input.as_ref().unwrap();
        let file = Path::new(&identity.file);
        assert_eq!(file.file_stem().unwrap(), line.id.as_str());
        assert_eq!(identity.sha256.len(), 64);
    }
    // Without --resume or --force, the report stands.
    let again = run(&[]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    assert_eq!(std::fs::read_to_string(&report).unwrap(), text);
    // Other parameters: refused, the report left as it is; kept with --any-params.
    let other = run(&["--resume", "--importance", "0.05"]);
    assert_eq!(other.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&other.stderr);
    assert!(
        stderr.contains("6 of its models were made with other parameters"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&report).unwrap(), text);
    let kept = run(&["--resume", "--importance", "0.05", "--any-params"]);
    assert!(kept.status.success());
    assert!(kept.stderr.is_empty(), "-q shows no progress");
    let resumed = structura(&[
        "batch",
        s(&input),
        "-o",
        s(&out),
        "--report",
        s(&report),
        "--resume",
    ]);
    let stderr = String::from_utf8_lossy(&resumed.stderr);
    assert!(
        stderr.contains("batch: 6 of 6 buildings taken from the report"),
        "{stderr}"
    );
    // The report's models (the file's metadata records the new parameters).
    assert!(same_models(&out, &expected));
    assert_eq!(
        std::fs::read_to_string(&report).unwrap(),
        text,
        "nothing ran again"
    );
    // A doubled line changes nothing; a line without a model runs again.
    let all: Vec<&str> = text.lines().collect();
    let mut failed: serde_json::Value = serde_json::from_str(all[1]).unwrap();
    let object = failed.as_object_mut().unwrap();
    object.remove("model");
    object.insert("status".into(), "error".into());
    let edited = format!("{}\n{}\n{failed}\n", all[0], all[0]);
    std::fs::write(&report, &edited).unwrap();
    assert!(run(&["--resume"]).status.success());
    assert!(std::fs::read(&out).unwrap() == expected);
    let resumed = report_lines(&report);
    assert_eq!(resumed.len(), 3 + 5, "the five without a model ran");
    assert_eq!(
        resumed[3..].iter().filter(|l| l.id == lines[1].id).count(),
        1
    );
    // An input changed since its line: run again (an OFF comment changes
    // the bytes, not the mesh).
    std::fs::write(&report, &text).unwrap();
    let changed = Path::new(&lines[2].input.as_ref().unwrap().file).to_path_buf();
    let mut bytes = std::fs::read(&changed).unwrap();
    bytes.extend_from_slice(b"# edited\n");
    std::fs::write(&changed, bytes).unwrap();
    assert!(run(&["--resume"]).status.success());
    let rerun = report_lines(&report);
    assert_eq!(rerun.len(), 7);
    assert_eq!(rerun[6].id, lines[2].id);
    assert_ne!(rerun[6].input, lines[2].input);
    assert!(std::fs::read(&out).unwrap() == expected);
    // --force replaces the report.
    assert!(run(&["--force"]).status.success());
    assert_eq!(report_lines(&report).len(), 6);
}

#[test]
fn one_building_failing_leaves_the_others_written() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in");
    std::fs::create_dir(&input).unwrap();
    ok(&["synth", "--kind", "gable", "-o", s(&input.join("good.off"))]);
    std::fs::write(input.join("broken.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n").unwrap();
    // A single flat triangle: read, but no model.
    std::fs::write(
        input.join("flat.off"),
        "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let report = dir.path().join("r.jsonl");
    let run = structura(&["batch", s(&input), "-o", s(&out), "--report", s(&report)]);
    assert_eq!(run.status.code(), Some(6));
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(stdout.contains("1 of 3 buildings modelled"), "{stdout}");
    let lines = report_lines(&report);
    let line = |id: &str| lines.iter().find(|l| l.id == id).unwrap();
    assert_eq!(line("good").status, Status::Ok);
    let broken = line("broken").error.clone().unwrap();
    assert_eq!(broken.kind, structura::tools::batch::FailureKind::BadInput);
    assert!(broken.message.contains("broken.off"), "{}", broken.message);
    assert_eq!(line("flat").status, Status::Error);
    let files: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(files, vec!["good.city.json".to_string()]);
    cjval_verdict(&out.join("good.city.json")).unwrap();
}

#[test]
fn footprints_cut_a_mesh_into_named_buildings_as_components_do() {
    let dir = tempfile::tempdir().unwrap();
    let mut meshes = Vec::new();
    for (kind, x) in [("gable", "0"), ("hip", "40")] {
        let file = dir.path().join(format!("{kind}.off"));
        let translate = format!("{x},0,0");
        ok(&[
            "synth",
            "--kind",
            kind,
            "--translate",
            &translate,
            "-o",
            s(&file),
        ]);
        meshes.push(mesh::load(&file).unwrap().cleaned.mesh);
    }
    let input = dir.path().join("two.off");
    write_off(&input, &merged(&meshes));
    let footprints = dir.path().join("f.geojson");
    let square = |x0: f64| {
        serde_json::json!([[
            [x0 - 20.0, -20.0],
            [x0 + 20.0, -20.0],
            [x0 + 20.0, 20.0],
            [x0 - 20.0, 20.0],
            [x0 - 20.0, -20.0]
        ]])
    };
    let geojson = serde_json::json!({
        "type": "FeatureCollection",
        "features": [
            {"type": "Feature", "id": "hip-house", "geometry": {"type": "Polygon", "coordinates": square(40.0)}},
            {"type": "Feature", "properties": {"identificatie": "gable-house"}, "geometry": {"type": "Polygon", "coordinates": square(0.0)}},
            {"type": "Feature", "id": "empty", "geometry": {"type": "Polygon", "coordinates": square(200.0)}}
        ]
    });
    std::fs::write(&footprints, geojson.to_string()).unwrap();
    let by_footprints = dir.path().join("f.city.json");
    ok(&[
        "batch",
        s(&input),
        "-o",
        s(&by_footprints),
        "--footprints",
        s(&footprints),
        "-q",
    ]);
    let by_components = dir.path().join("c.city.json");
    ok(&["batch", s(&input), "-o", s(&by_components), "-q"]);
    let f = buildings(&by_footprints);
    let c = buildings(&by_components);
    assert_eq!(
        f.iter().map(|(id, _)| id.as_str()).collect::<Vec<_>>(),
        vec!["gable-house", "hip-house"]
    );
    assert_eq!(
        c.iter().map(|(id, _)| id.as_str()).collect::<Vec<_>>(),
        vec!["two-1", "two-2"]
    );
    // The same buildings: gable (two-1) and hip (two-2).
    assert_eq!(f[0].1, c[0].1);
    assert_eq!(f[1].1, c[1].1);
    cjval_verdict(&by_footprints).unwrap();
    // The "empty" footprint holds nothing: a warning. Footprints far
    // from the mesh (another coordinate system) match nothing: a failure
    // line for the mesh and exit 6, not exit 0 with no building.
    let run = structura(&[
        "batch",
        s(&input),
        "-o",
        s(&by_footprints),
        "--footprints",
        s(&footprints),
        "--force",
    ]);
    assert!(
        String::from_utf8_lossy(&run.stderr).contains("1 of 3 footprints hold no triangle"),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let far = dir.path().join("far.geojson");
    let geojson = serde_json::json!({
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "id": "far", "geometry": {"type": "Polygon", "coordinates": square(1e6)}}]
    });
    std::fs::write(&far, geojson.to_string()).unwrap();
    let report = dir.path().join("far.jsonl");
    let run = structura(&[
        "batch",
        s(&input),
        "-o",
        s(&by_footprints),
        "--footprints",
        s(&far),
        "--report",
        s(&report),
    ]);
    assert_eq!(
        run.status.code(),
        Some(6),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let lines = report_lines(&report);
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].status, Status::Error);
    assert!(
        lines[0]
            .error
            .as_ref()
            .unwrap()
            .message
            .contains("no footprint holds a triangle")
    );
}

/// Issue 33, item 5: a folder's unreadable file is one failure line, not
/// an abort: two good meshes, a truncated CityJSON file, a dangling link
/// and a `synth` truth file give the two models, a line each for the
/// truncated file and the link, a warning for the truth file, exit 6.
#[test]
fn a_folders_unreadable_files_fail_alone() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("in");
    std::fs::create_dir(&folder).unwrap();
    let at = |name: &str| folder.join(name);
    ok(&["synth", "--kind", "box", "-o", s(&at("a.off"))]);
    ok(&[
        "synth",
        "--kind",
        "gable",
        "-o",
        s(&at("b.off")),
        "--truth",
        s(&at("b.truth.json")),
    ]);
    let tile = serde_json::to_string(&cube_tile(&["x"])).unwrap();
    std::fs::write(at("c.city.json"), &tile[..tile.len() / 2]).unwrap();
    std::os::unix::fs::symlink("nowhere.off", at("d.off")).unwrap();
    let out = dir.path().join("out.city.json");
    let report = dir.path().join("r.jsonl");
    let run = structura(&["batch", s(&folder), "-o", s(&out), "--report", s(&report)]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(6), "{stderr}");
    assert!(
        stderr.contains("b.truth.json: skipped, not a city model"),
        "{stderr}"
    );
    // Progress on stderr, which is no terminal here: plain lines, each
    // failure as it happens and the count at the end (issue 33, item 3).
    assert!(stderr.contains("batch: c failed: "), "{stderr}");
    assert!(stderr.contains("batch: d failed: "), "{stderr}");
    assert!(
        stderr.contains("batch: 4/4 buildings, 2 failed, "),
        "{stderr}"
    );
    let ids: Vec<String> = buildings(&out).into_iter().map(|(id, _)| id).collect();
    assert_eq!(ids, ["a", "b"]);
    let mut failed: Vec<(String, String)> = report_lines(&report)
        .into_iter()
        .filter(|l| l.status == Status::Error)
        .map(|l| (l.id, l.error.unwrap().message))
        .collect();
    failed.sort();
    assert_eq!(failed.len(), 2, "{failed:?}");
    assert_eq!(failed[0].0, "c");
    assert!(
        failed[0].1.contains("c.city.json: invalid JSON"),
        "{failed:?}"
    );
    assert_eq!(failed[1].0, "d");
    assert!(failed[1].1.contains("dangling symbolic link"), "{failed:?}");
}

#[test]
fn cityjson_footprints_name_the_buildings_of_a_merged_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let Some(solo) = multi_lod_meshes(dir.path()) else {
        return;
    };
    let city = lod2("cjio-multi_lod.city.json").unwrap();
    let meshes: Vec<TriangleMesh> = solo.iter().map(|(_, m)| m.clone()).collect();
    let input = dir.path().join("merged.off");
    write_off(&input, &merged(&meshes));
    let by_footprints = dir.path().join("f.city.json");
    let by_components = dir.path().join("c.city.json");
    ok(&[
        "batch",
        s(&input),
        "-o",
        s(&by_footprints),
        "--footprints",
        s(&city),
        "-q",
    ]);
    ok(&["batch", s(&input), "-o", s(&by_components), "-q"]);
    // The dense meshes keep the file's coordinates, and are named by
    // their files: each footprint takes its own building's triangles.
    let f = buildings(&by_footprints);
    let mut names: Vec<String> = solo
        .iter()
        .map(|(p, _)| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        f.iter().map(|(id, _)| id.clone()).collect::<Vec<_>>(),
        names
    );
    let mut surfaces_f: Vec<usize> = f.iter().map(|(_, n)| *n).collect();
    let mut surfaces_c: Vec<usize> = buildings(&by_components).iter().map(|(_, n)| *n).collect();
    surfaces_f.sort();
    surfaces_c.sort();
    assert_eq!(surfaces_f, surfaces_c);
    cjval_verdict(&by_footprints).unwrap();
}

#[test]
fn usage_errors_are_found_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("a.off");
    ok(&["synth", "--kind", "box", "-o", s(&input)]);
    for (args, needle) in [
        (vec!["-o", "x.obj"], "CityJSON"),
        (vec!["-o", "x.json", "--jobs", "0"], "--jobs"),
        (vec!["-o", "missing/x.json"], "folder does not exist"),
        (vec!["-o", "x.json", "--report", "x.json"], "both"),
    ] {
        let mut all = vec!["batch", s(&input)];
        all.extend(args.iter().copied());
        let run = structura(&all);
        assert_eq!(run.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
    // A missing input: exit 3 naming it, as "no such file" (issue 34,
    // item 11: it said "unknown mesh format ''" for a path without one).
    for missing in ["nothing.off", "nothing"] {
        let path = dir.path().join(missing);
        let run = structura(&["batch", s(&path), "-o", "x.json"]);
        let said = String::from_utf8_lossy(&run.stderr).into_owned();
        assert_eq!(run.status.code(), Some(3), "{said}");
        assert!(
            said.contains(s(&path)) && said.contains("No such file"),
            "{said}"
        );
    }
}

/// A CityJSON tile of one cube (10 m, LoD 2.2 solid) per id, 20 m apart.
fn cube_tile(ids: &[&str]) -> serde_json::Value {
    let mut vertices = Vec::new();
    let mut objects = serde_json::Map::new();
    for (k, id) in ids.iter().enumerate() {
        let base = vertices.len();
        for i in 0..8 {
            let corner = [i & 1, i >> 1 & 1, i >> 2 & 1].map(|c| c * 10_000);
            vertices.push(vec![corner[0] + 20_000 * k, corner[1], corner[2]]);
        }
        let shell: Vec<_> = mesh::CUBE_QUADS
            .iter()
            .map(|q| vec![q.map(|c| c + base).to_vec()])
            .collect();
        objects.insert(
            (*id).to_string(),
            serde_json::json!({
                "type": "Building",
                "geometry": [{"type": "Solid", "lod": "2.2", "boundaries": [shell]}],
            }),
        );
    }
    serde_json::json!({
        "type": "CityJSON",
        "version": "2.0",
        "transform": {"scale": [0.001, 0.001, 0.001], "translate": [0.0, 0.0, 0.0]},
        "CityObjects": objects,
        "vertices": vertices,
    })
}

/// Issue 34, item 10: `-o DIR` named each file after its building's id
/// with `/` made `_`, so `a/b` and `a_b` both wrote `DIR/a_b.city.json`:
/// one model was lost, with exit 0 and both listed. Names are now
/// reversible (`a%2Fb.city.json`), and an id that climbs out (`../x`)
/// stays inside the folder.
#[test]
fn ids_that_looked_alike_get_a_file_each_inside_the_folder() {
    let dir = tempfile::tempdir().unwrap();
    let ids = ["a/b", "a_b", "../x", ".hidden"];
    let tile = dir.path().join("tile.city.json");
    std::fs::write(&tile, cube_tile(&ids).to_string()).unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    ok(&[
        "batch",
        "-q",
        s(&tile),
        "-o",
        s(&out),
        "--report",
        s(&dir.path().join("r.jsonl")),
    ]);
    let mut files: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "%2E.%2Fx.city.json",
            "%2Ehidden.city.json",
            "a%2Fb.city.json",
            "a_b.city.json"
        ]
    );
    for file in &files {
        let stem = file.strip_suffix(".city.json").unwrap();
        let id = mesh::id_of_file_name(stem).unwrap();
        assert_eq!(buildings(&out.join(file)), [(id, 6)], "{file}");
    }
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["out", "r.jsonl", "tile.city.json"]);
}

fn json_lines(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// Issue 33, items 1 and 2: `batch -o x.city.jsonl` on a 3D BAG stream
/// writes a CityJSONSeq that carries the input's reference system, a
/// transform, each building's source id and attributes, and the tool with
/// its parameters; cjval accepts every line; `-o -` and standard input
/// give the same bytes, on one thread or two; `--keep-transform` writes
/// on the input's transform.
#[test]
fn a_cityjsonseq_stream_carries_the_crs_ids_and_attributes() {
    let Some(input) = lod2("val3dity-3dbag_b2.city.jsonl") else {
        return;
    };
    let source = json_lines(&input);
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name);
    let seq = path("x.city.jsonl");
    ok(&[
        "batch",
        s(&input),
        "-o",
        s(&seq),
        "-q",
        "--importance",
        "0.02",
    ]);
    cjval_seq_verdict(&seq).unwrap();
    let lines = json_lines(&seq);
    let header = &lines[0];
    assert_eq!(header["type"], "CityJSON");
    assert_eq!(
        header["metadata"]["referenceSystem"],
        "https://www.opengis.net/def/crs/EPSG/0/7415"
    );
    assert_eq!(
        header["transform"]["scale"],
        serde_json::json!([0.001, 0.001, 0.001])
    );
    let lineage = &header["metadata"]["+structura"];
    assert!(lineage["tool"].as_str().unwrap().starts_with("structura "));
    assert_eq!(lineage["parameters"]["importance"], 0.02);
    // A feature per input building, in input order, its Building under
    // the source id with the source's attributes.
    let features: Vec<&serde_json::Value> = lines[1..].iter().collect();
    assert_eq!(features.len(), source.len() - 1);
    for (feature, input) in features.iter().zip(&source[1..]) {
        assert_eq!(feature["type"], "CityJSONFeature");
        let id = input["id"].as_str().unwrap();
        assert_eq!(feature["id"], id);
        let building = &feature["CityObjects"][id];
        assert_eq!(building["type"], "Building");
        let attributes = &input["CityObjects"][id]["attributes"];
        assert!(attributes.as_object().is_some_and(|a| a.len() > 10));
        assert_eq!(&building["attributes"], attributes, "{id}");
    }
    let bytes = std::fs::read(&seq).unwrap();
    let report = path("r.jsonl");
    let streamed = ok(&[
        "batch",
        s(&input),
        "-o",
        "-",
        "--report",
        s(&report),
        "--jobs",
        "2",
        "--importance",
        "0.02",
    ]);
    assert_eq!(
        streamed.stdout, bytes,
        "-o - writes the stream, the summary goes to stderr"
    );
    let piped = Command::new(env!("CARGO_BIN_EXE_structura"))
        .args([
            "batch",
            "-",
            "-o",
            "-",
            "--report",
            s(&report),
            "--jobs",
            "1",
        ])
        .args(["--importance", "0.02", "--force"])
        .stdin(std::fs::File::open(&input).unwrap())
        .output()
        .unwrap();
    assert!(
        piped.status.success(),
        "{}",
        String::from_utf8_lossy(&piped.stderr)
    );
    assert_eq!(piped.stdout, bytes, "from standard input");
    // --keep-transform: the input's own transform.
    let kept = path("kept.city.jsonl");
    ok(&["batch", s(&input), "-o", s(&kept), "-q", "--keep-transform"]);
    cjval_seq_verdict(&kept).unwrap();
    assert_eq!(json_lines(&kept)[0]["transform"], source[0]["transform"]);
    // `-o -` needs a report named, before any work.
    let run = structura(&["batch", s(&input), "-o", "-"]);
    assert_eq!(run.status.code(), Some(2));
    assert!(run.stdout.is_empty());
}

/// Issue 33, item 1: `simplify --id` of a tile's building writes it under
/// its source id, with its attributes and the tile's reference system.
#[test]
fn simplify_keeps_a_buildings_id_attributes_and_reference_system() {
    let Some(input) = lod2("val3dity-3dbag_b2.city.jsonl") else {
        return;
    };
    let id = "NL.IMBAG.Pand.0503100000031927";
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("one.city.json");
    let report = dir.path().join("one.json");
    let run = ok(&[
        "simplify",
        s(&input),
        "--id",
        id,
        "-o",
        s(&out),
        "--report",
        s(&report),
    ]);
    cjval_verdict(&out).unwrap();
    // An LoD model in: a warning and the distance to it (issue 33, item 8).
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("the input is already a polygonal LoD model"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&report).unwrap();
    let lod: serde_json::Value =
        serde_json::from_str::<serde_json::Value>(&text).unwrap()["lod_input"].clone();
    let (hausdorff, mean) = (
        lod["hausdorff"].as_f64().unwrap(),
        lod["mean"].as_f64().unwrap(),
    );
    assert!(
        0.0 < mean && mean <= hausdorff && hausdorff < lod["diagonal"].as_f64().unwrap(),
        "{lod}"
    );
    let mesh_report = dir.path().join("mesh.json");
    let mesh_out = dir.path().join("mesh.obj");
    let unit_cube = crate::common::fixture("unit-cube.off");
    let run = ok(&[
        "simplify",
        &unit_cube,
        "-o",
        s(&mesh_out),
        "--report",
        s(&mesh_report),
    ]);
    assert!(!String::from_utf8_lossy(&run.stderr).contains("LoD model"));
    assert!(
        !std::fs::read_to_string(&mesh_report)
            .unwrap()
            .contains("lod_input")
    );
    // --keep-transform of a mesh, which has none: refused before any work.
    let kept = dir.path().join("kept.city.json");
    let run = structura(&["simplify", &unit_cube, "-o", s(&kept), "--keep-transform"]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("has no transform"));
    assert!(!kept.exists());
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let source = json_lines(&input);
    let feature = source.iter().find(|f| f["id"] == id).unwrap();
    assert_eq!(
        doc["CityObjects"][id]["attributes"],
        feature["CityObjects"][id]["attributes"]
    );
    assert!(doc["CityObjects"].get("one").is_none());
    assert_eq!(
        doc["metadata"]["referenceSystem"],
        "https://www.opengis.net/def/crs/EPSG/0/7415"
    );
}
