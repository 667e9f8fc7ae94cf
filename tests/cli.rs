//! The `structura` binary: output, JSON, errors and exit codes.

use crate::common;

use std::path::Path;
use std::process::{Command, Output};

use common::cjval_verdict;

fn structura(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(args)
        .output()
        .unwrap()
}

/// `../shared/data/real/easy3d-building.off`, or `None` (with a notice) when absent.
fn easy3d_building() -> Option<std::path::PathBuf> {
    crate::common::shared_data("real/easy3d-building.off")
}

/// Runs structura, failing with its stderr unless it exits successfully.
fn succeed(args: &[&str]) -> Output {
    let run = structura(args);
    assert!(
        run.status.success(),
        "structura {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&run.stderr)
    );
    run
}

/// `structura info --json` of a mesh file.
fn info_json(path: &Path) -> serde_json::Value {
    let run = succeed(&["info", "--json", path.to_str().unwrap()]);
    serde_json::from_slice(&run.stdout).unwrap()
}

/// A JSON file's value.
fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

use crate::common::fixture;

#[test]
fn info_prints_the_report() {
    let out = structura(&["info", &fixture("gable-house.obj")]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("(OBJ)"), "{text}");
    assert!(text.contains("watertight        yes"), "{text}");
    assert!(text.contains("volume            240"), "{text}");
}

#[test]
fn info_json_is_machine_readable() {
    let out = structura(&["info", "--json", &fixture("unit-cube.off")]);
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["format"], "off");
    assert_eq!(json["vertices"], 8);
    assert_eq!(json["edges"], 18);
    assert_eq!(json["faces"], 12);
    assert_eq!(json["euler_characteristic"], 2);
    assert_eq!(json["genus"], 0);
    assert_eq!(json["watertight"], true);
    assert_eq!(json["hygiene"]["stored_faces"], 12);
    assert_eq!(json["per_component"][0]["volume"], 1.0);
}

#[test]
fn bad_input_exits_with_3_and_names_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.off");
    std::fs::write(&path, "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n").unwrap();
    let out = structura(&["info", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains(&format!(
            "{}:line 4: malformed number 'zero'",
            path.display()
        )),
        "{err}"
    );

    let out = structura(&["info", "/no/such/mesh.off"]);
    assert_eq!(out.status.code(), Some(3));
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("/no/such/mesh.off: cannot read the file")
    );

    let out = structura(&["info", &fixture("../Cargo.toml")]);
    assert_eq!(out.status.code(), Some(3));
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("unknown mesh format 'toml'")
    );
}

#[test]
fn usage_errors_exit_with_2() {
    assert_eq!(structura(&["info"]).status.code(), Some(2));
    assert_eq!(structura(&["frobnicate"]).status.code(), Some(2));
}

#[test]
fn easy3d_building_figures_from_the_command_line() {
    let Some(path) = easy3d_building() else {
        return;
    };
    let json = info_json(&path);
    assert_eq!(json["hygiene"]["stored_vertices"], 9_708);
    assert_eq!(json["vertices"], 9_699);
    assert_eq!(json["faces"], 19_021);
    assert_eq!(json["edges"], 28_766);
    assert_eq!(json["boundary_edges"], 469);
    assert_eq!(json["non_manifold_edges"], 0);
}

#[test]
fn synth_writes_a_noisy_hip_house_and_its_truth() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, truth) = (dir.path().join("house.off"), dir.path().join("house.json"));
    let out = structura(&[
        "synth",
        "--kind",
        "hip",
        "--noise",
        "0.05",
        "--seed",
        "7",
        "-o",
        mesh.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&truth).unwrap()).unwrap();
    assert_eq!(json["format"], "structura-synth-truth");
    assert_eq!(json["source"]["kind"], "hip");
    let planes = json["planes"].as_array().unwrap();
    assert_eq!(planes.len(), 9); // 4 roof slopes, 4 walls, ground
    assert_eq!(planes.iter().filter(|p| p["semantic"] == "roof").count(), 4);
    let report = info_json(&mesh);
    assert_eq!(report["watertight"], true);
    assert_eq!(report["manifold"], true);
    assert_eq!(
        json["triangle_planes"].as_array().unwrap().len(),
        report["faces"].as_u64().unwrap() as usize
    );
}

#[test]
fn synth_errors_exit_with_usage_or_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("x.off");
    let out = out_path.to_str().unwrap();
    assert_eq!(
        structura(&["synth", "--kind", "igloo", "-o", out])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(
        structura(&["synth", "--holes", "1.5", "-o", out])
            .status
            .code(),
        Some(2)
    );
    let bad = dir.path().join("bad.city.json");
    std::fs::write(&bad, "{\"type\": \"CityJSON\"").unwrap();
    let r = structura(&["synth", "--cityjson", bad.to_str().unwrap(), "-o", out]);
    assert_eq!(r.status.code(), Some(3));
    assert!(
        String::from_utf8(r.stderr)
            .unwrap()
            .contains("bad.city.json: invalid JSON")
    );
    assert!(!out_path.exists());
}

#[test]
fn synth_all_writes_one_mesh_and_truth_per_building_and_warns_of_repairs() {
    let Some(file) = crate::common::shared_data("lod2/val3dity-3dbag_b2.city.jsonl") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = structura(&[
        "synth",
        "--cityjson",
        file.to_str().unwrap(),
        "--all",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains(
            "building 'NL.IMBAG.Pand.0503100000031927' repaired: 1 repeated corners dropped, \
             1 gaps closed, 1 faces added to close them"
        ),
        "{stderr}"
    );
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "NL.IMBAG.Pand.0503100000028341.off",
            "NL.IMBAG.Pand.0503100000028341.truth.json",
            "NL.IMBAG.Pand.0503100000031927.off",
            "NL.IMBAG.Pand.0503100000031927.truth.json"
        ]
    );
    // The truth records the repair; the building that needed none has no record.
    let truth = |id: &str| -> serde_json::Value {
        let path = dir.path().join(format!("NL.IMBAG.Pand.{id}.truth.json"));
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
    };
    assert_eq!(
        truth("0503100000031927")["source"]["repairs"]["gaps_closed"],
        1
    );
    assert!(truth("0503100000028341")["source"].get("repairs").is_none());
}

#[test]
fn segment_prints_counts_and_times_and_writes_debug_files() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("gable.off");
    let out = structura(&[
        "synth",
        "--kind",
        "gable",
        "--seed",
        "1",
        "-o",
        mesh.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let debug = dir.path().join("debug");
    let out = structura(&[
        "segment",
        mesh.to_str().unwrap(),
        "--debug-dir",
        debug.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("important       7 "), "{text}");
    assert!(text.contains("graph edges     15"), "{text}");
    assert!(text.contains("times (ms)      topology"), "{text}");
    for name in [
        "planarity.ply",
        "grown.ply",
        "regions.ply",
        "important.ply",
        "graph.obj",
        "summary.json",
    ] {
        assert!(debug.join(name).is_file(), "{name} missing");
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(debug.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["important"].as_array().unwrap().len(), 7);
    let graph = std::fs::read_to_string(debug.join("graph.obj")).unwrap();
    assert_eq!(graph.lines().filter(|l| l.starts_with("l ")).count(), 15);

    // A parameter file, overridden by a flag.
    let params = dir.path().join("p.toml");
    std::fs::write(&params, "importance = 0.5\n").unwrap();
    let out = structura(&[
        "segment",
        mesh.to_str().unwrap(),
        "--params",
        params.to_str().unwrap(),
        "--importance",
        "0.05",
    ]);
    assert!(out.status.success());
    let out = structura(&[
        "segment",
        mesh.to_str().unwrap(),
        "--params",
        params.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no important region"));
}

#[test]
fn segment_usage_and_input_errors_have_their_exit_codes() {
    let out = structura(&[
        "segment",
        &fixture("gable-house.obj"),
        "--merge-fraction",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("merge_fraction"));
    let out = structura(&["segment", "/no/such/mesh.off"]);
    assert_eq!(out.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/mesh.off"));
    let out = structura(&[
        "segment",
        &fixture("gable-house.obj"),
        "--params",
        "/no/such/p.toml",
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/p.toml"));
}

#[test]
fn scaffold_margins_are_checked_before_any_stage() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.obj");
    for (text, name) in [
        ("[scaffold]\nbox_margin = 0.0\n", "scaffold.box_margin"),
        ("[scaffold]\nzone_margin = -1.0\n", "scaffold.zone_margin"),
    ] {
        let params = dir.path().join("p.toml");
        std::fs::write(&params, text).unwrap();
        let run = structura(&[
            "simplify",
            &fixture("noisy-gable.off"),
            "-o",
            out.to_str().unwrap(),
            "--params",
            params.to_str().unwrap(),
        ]);
        assert_eq!(run.status.code(), Some(2), "{text}");
        assert!(
            String::from_utf8_lossy(&run.stderr).contains(name),
            "{text}"
        );
        assert!(!out.exists());
    }
}

#[test]
fn simplify_turns_the_demo_mesh_into_a_certified_model() {
    let dir = tempfile::tempdir().unwrap();
    let (out, report) = (dir.path().join("house.obj"), dir.path().join("report.json"));
    let debug = dir.path().join("debug");
    let run = succeed(&[
        "simplify",
        &fixture("noisy-gable.off"),
        "-o",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--debug-dir",
        debug.to_str().unwrap(),
        "-q",
    ]);
    assert!(run.stdout.is_empty(), "-q prints nothing");
    let json: serde_json::Value = read_json(&report);
    assert_eq!(json["counts"]["output_polygons"], 7);
    assert_eq!(json["counts"]["ground_plane_added"], true);
    assert_eq!(json["certificate"]["self_intersections"], 0);
    assert_eq!(json["certificate"]["report"]["watertight"], true);
    assert_eq!(json["params"]["selection"]["lambda_fitting"], 0.43);
    let model = info_json(&out);
    assert_eq!(
        (
            model["watertight"].clone(),
            model["manifold"].clone(),
            model["genus"].clone()
        ),
        (true.into(), true.into(), 0.into())
    );
    assert_eq!(model["hygiene"]["stored_faces"], 7);
    for name in [
        "important.ply",
        "graph.obj",
        "scaffold.obj",
        "candidates.ply",
        "scaffold.json",
        "planes.json",
    ] {
        assert!(debug.join(name).is_file(), "{name} missing");
    }
}

/// A hip roof's corners are merged: the report says so, and the debug
/// directory lists the regularised planes, the walls exactly vertical.
#[test]
fn the_report_and_the_debug_directory_show_the_regularised_planes() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("hip.off");
    let (out, report) = (dir.path().join("hip.obj"), dir.path().join("r.json"));
    let debug = dir.path().join("debug");
    succeed(&[
        "synth",
        "--kind",
        "hip",
        "--seed",
        "3",
        "-o",
        input.to_str().unwrap(),
    ]);
    succeed(&[
        "simplify",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--debug-dir",
        debug.to_str().unwrap(),
        "-q",
    ]);
    let corners = &read_json(&report)["counts"]["corners"];
    assert_eq!(corners["clusters"], 4, "{corners}");
    assert_eq!(corners["merged"], 4, "{corners}");
    let planes = read_json(&debug.join("planes.json"));
    let regions: Vec<&serde_json::Value> = planes
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["kind"].get("Region").is_some())
        .collect();
    let walls: Vec<&&serde_json::Value> = regions
        .iter()
        .filter(|p| p["normal"][2].as_f64().unwrap().abs() < 0.01)
        .collect();
    assert_eq!(walls.len(), 4, "{planes}");
    for wall in walls {
        assert_eq!(wall["coefficients"][2], "0", "{wall}");
    }
}

/// Runs `structura simplify input` with `extra` flags, quietly, and returns its JSON report.
fn simplify_report(input: &str, extra: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let (out, report) = (dir.path().join("m.obj"), dir.path().join("r.json"));
    let (out, report) = (out.to_str().unwrap(), report.to_str().unwrap());
    let mut args = vec!["simplify", input, "-o", out, "--report", report, "-q"];
    args.extend_from_slice(extra);
    succeed(&args);
    read_json(Path::new(report))
}

#[test]
fn the_default_ground_leaves_out_easy3d_buildings_terrain() {
    let Some(path) = easy3d_building() else {
        return;
    };
    let components = |ground: &str| {
        let json = simplify_report(path.to_str().unwrap(), &["--ground", ground]);
        let terrain = json["counts"]["terrain_removed"].as_bool().unwrap();
        let parts = json["certificate"]["report"]["per_component"]
            .as_array()
            .unwrap()
            .len();
        (terrain, parts)
    };
    // At the lowest vertex the annex is a separate wedge above a slab of terrain.
    assert_eq!(components("lowest"), (false, 2));
    assert_eq!(components("auto"), (true, 1));
    assert_eq!(components("terrain"), (true, 1));
}

#[test]
fn coplanar_regions_share_a_plane_unless_turned_off() {
    // A pair of houses: aligned facades and equal roofs, 11 distinct true planes.
    let dir = tempfile::tempdir().unwrap();
    let (mesh, truth) = (dir.path().join("pair.off"), dir.path().join("pair.json"));
    let (mesh, truth) = (mesh.to_str().unwrap(), truth.to_str().unwrap());
    succeed(&[
        "synth", "--kind", "pair", "--seed", "3", "-o", mesh, "--truth", truth,
    ]);
    let truth: serde_json::Value = serde_json::from_slice(&std::fs::read(truth).unwrap()).unwrap();
    let true_planes = truth["planes"].as_array().unwrap().len() as u64;
    let counts = |extra: &[&str]| {
        let json = simplify_report(mesh, extra);
        let c = &json["counts"];
        (
            c["regions_important"].as_u64().unwrap() + c["regions_closing"].as_u64().unwrap(),
            c["supporting_planes"].as_u64().unwrap(),
        )
    };
    let (regions, planes) = counts(&[]);
    assert!(regions > true_planes, "each house has its own regions");
    assert_eq!(planes, true_planes);
    assert_eq!(counts(&["--coplanar", "0"]), (regions, regions));
    assert_eq!(counts(&["--coplanar-multiple", "0"]), (regions, regions));
}

#[test]
fn a_y_up_or_x_up_mesh_gives_the_z_up_model_turned_back() {
    let dir = tempfile::tempdir().unwrap();
    let (_, gable) = structura::mesh::read_mesh(Path::new(&fixture("noisy-gable.off"))).unwrap();
    let simplify = |input: &Path, up: &str| {
        let out = dir.path().join(format!("model-{up}.off"));
        succeed(&[
            "simplify",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--up",
            up,
            "-q",
        ]);
        structura::mesh::read_mesh(&out).unwrap().1
    };
    let z_up = simplify(Path::new(&fixture("noisy-gable.off")), "z");
    // The same house stored y-up (up along +y) and x-up (up along +x).
    type Turn = fn([f64; 3]) -> [f64; 3];
    let turns: [(&str, Turn); 2] = [("y", |[a, b, c]| [a, c, -b]), ("x", |[a, b, c]| [c, a, b])];
    for (up, turn) in turns {
        let mut stored = gable.clone();
        stored.positions.iter_mut().for_each(|p| *p = turn(*p));
        let input = dir.path().join(format!("gable-{up}.off"));
        structura::mesh::write_mesh(&input, &stored).unwrap();
        let model = simplify(&input, up);
        let expected: Vec<[f64; 3]> = z_up.positions.iter().map(|&p| turn(p)).collect();
        assert_eq!(model.positions, expected, "--up {up}");
        assert_eq!(
            (&model.indices, &model.offsets),
            (&z_up.indices, &z_up.offsets),
            "--up {up}"
        );
    }
}

#[test]
fn simplify_failures_write_nothing_and_say_why() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.obj");
    // A flat open sheet is one plane and its own floor: nothing to close.
    let inputs = tempfile::tempdir().unwrap();
    let sheet = inputs.path().join("sheet.off");
    std::fs::write(
        &sheet,
        "OFF\n4 2 0\n0 0 0\n10 0 0\n10 10 0\n0 10 0\n3 0 1 2\n3 0 2 3\n",
    )
    .unwrap();
    let run = structura(&[
        "simplify",
        sheet.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        run.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(!out.exists());
    // The message names the input (issue 34, item 11: exit 4 and 5 named
    // no file).
    let said = String::from_utf8_lossy(&run.stderr).into_owned();
    assert!(
        said.starts_with(&format!("error: {}: ", sheet.display())),
        "{said}"
    );
    let run = structura(&[
        "simplify",
        &fixture("noisy-gable.off"),
        "-o",
        out.to_str().unwrap(),
        "--time-limit",
        "0.000001",
    ]);
    let said = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(5), "{said}");
    assert!(
        said.contains(&format!("error: {}: ", fixture("noisy-gable.off"))),
        "{said}"
    );
    assert!(!out.exists());
    let run = structura(&[
        "simplify",
        &fixture("noisy-gable.off"),
        "-o",
        out.to_str().unwrap(),
        "--ground",
        "below",
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&run.stderr)
            .contains("--ground takes auto, lowest, none or z=VALUE")
    );
    let run = structura(&[
        "simplify",
        &fixture("noisy-gable.off"),
        "-o",
        out.to_str().unwrap(),
        "--selection",
        "cut",
        "--extent",
        "box",
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("needs scaffold.extent = local"));
    let run = structura(&["simplify", "/no/such.off", "-o", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(3));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// A program too hard for its time: easy3d-building at importance 0.002
/// takes CBC seconds to prove (2.6 s measured), given half a second more
/// than half the time the run takes before selection. The run writes the
/// labelling's model, certified, says so on stderr and in the report, and
/// exits 0.
#[test]
fn a_program_stopped_by_the_time_limit_writes_the_labellings_model_flagged() {
    let Some(input) = easy3d_building() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let (out, report) = (dir.path().join("m.obj"), dir.path().join("r.json"));
    let run = |method: &str, limit: &str| {
        structura(&[
            "simplify",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
            "--importance",
            "0.002",
            "--selection",
            method,
            "--time-limit",
            limit,
        ])
    };
    assert!(run("cut", "60").status.success());
    let cut = read_json(&report);
    let t = &cut["times_seconds"];
    let before: f64 = ["analysis", "scaffold", "arrangement", "coverage"]
        .iter()
        .map(|s| t[s].as_f64().unwrap())
        .sum();
    // Selection gets 90 % of the limit less what comes before it.
    let limit = (1.5 * before + 0.5) / 0.9;
    let stopped = run("program", &format!("{limit:.3}"));
    let stderr = String::from_utf8_lossy(&stopped.stderr);
    assert_eq!(stopped.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("the time limit stopped the binary program on 1 of 1 part(s)"),
        "{stderr}"
    );
    let r = read_json(&report);
    assert_eq!(r["selection"]["method"], "program");
    assert_eq!(r["selection"]["answer"], "cut");
    let part = &r["selection_parts"][0];
    assert_eq!(part["stopped"], true);
    assert_eq!(part["answer"], "cut");
    assert_eq!(r["selection"]["energy"], cut["selection"]["energy"]);
    assert!(info_json(&out)["watertight"].as_bool().unwrap());
    // Given the whole budget, the program proves a lower energy.
    assert!(run("program", "60").status.success());
    let proven = read_json(&report);
    assert_eq!(proven["selection"]["answer"], "program");
    assert_eq!(proven["selection"]["optimal"], true);
    assert!(
        proven["selection"]["energy"].as_f64().unwrap()
            < cut["selection"]["energy"].as_f64().unwrap()
    );
}

#[test]
fn cityjson_output_reads_back_into_the_same_solid() {
    use structura::synth::{Semantic, read_cityjson};
    let dir = tempfile::tempdir().unwrap();
    let (obj, city) = (
        dir.path().join("house.obj"),
        dir.path().join("house.city.json"),
    );
    for out in [&obj, &city] {
        succeed(&[
            "simplify",
            &fixture("noisy-gable.off"),
            "-o",
            out.to_str().unwrap(),
            "-q",
        ]);
    }
    let buildings = read_cityjson(&city, 0.01).unwrap();
    assert_eq!(buildings.len(), 1);
    assert_eq!(buildings[0].id, "house");
    assert_eq!(buildings[0].lod.as_deref(), Some("2.2"));
    let model = buildings[0].model.as_ref().unwrap();
    let (_, polygons) = structura::mesh::read_mesh(&obj).unwrap();
    assert_eq!(model.faces.len(), polygons.face_count());
    let volume = info_json(&obj)["volume"].as_f64().unwrap();
    assert!(
        (model.volume() - volume).abs() < 1e-3 * volume,
        "{} vs {volume}",
        model.volume()
    );
    let count = |s: Semantic| model.planes.iter().filter(|p| p.semantic == s).count();
    assert_eq!(
        (
            count(Semantic::Roof),
            count(Semantic::Wall),
            count(Semantic::Ground)
        ),
        (2, 4, 1)
    );
}

/// The official validator's verdict on a CityJSON file: every check
/// passed, warnings (duplicate or unused vertices, extra properties)
/// included; else the failed checks with their messages.
#[test]
fn cityjson_output_passes_the_official_validator_with_and_without_a_reference_system() {
    let dir = tempfile::tempdir().unwrap();
    for (crs, expected) in [
        (None, None),
        (
            Some("EPSG:7415"),
            Some("https://www.opengis.net/def/crs/EPSG/0/7415"),
        ),
        (
            Some("https://www.opengis.net/def/crs/EPSG/0/28992"),
            Some("https://www.opengis.net/def/crs/EPSG/0/28992"),
        ),
    ] {
        let out = dir.path().join("house.city.json");
        let mut args = vec![
            "simplify".to_string(),
            fixture("noisy-gable.off"),
            "-o".into(),
            out.display().to_string(),
            "-q".into(),
        ];
        if let Some(c) = crs {
            args.extend(["--crs".into(), c.into()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        succeed(&args);
        cjval_verdict(&out).unwrap_or_else(|e| panic!("--crs {crs:?}: {e}"));
        let document: serde_json::Value = read_json(&out);
        assert_eq!(
            document["metadata"]["referenceSystem"].as_str(),
            expected,
            "--crs {crs:?}"
        );
    }
}

#[test]
fn a_model_of_two_components_is_one_building_with_a_solid_per_part() {
    use structura::synth::read_cityjson;
    let dir = tempfile::tempdir().unwrap();
    let (mesh, obj, city) = (
        dir.path().join("pair.off"),
        dir.path().join("pair.obj"),
        dir.path().join("pair.city.json"),
    );
    succeed(&[
        "synth",
        "--kind",
        "pair",
        "--seed",
        "3",
        "--output",
        mesh.to_str().unwrap(),
    ]);
    for out in [&obj, &city] {
        succeed(&[
            "simplify",
            mesh.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-q",
        ]);
    }
    cjval_verdict(&city).unwrap();
    let document: serde_json::Value = read_json(&city);
    let objects = document["CityObjects"].as_object().unwrap();
    assert_eq!(objects.len(), 3, "{:?}", objects.keys().collect::<Vec<_>>());
    assert_eq!(objects["pair"]["type"], "Building");
    assert_eq!(
        objects["pair"]["children"],
        serde_json::json!(["pair-1", "pair-2"])
    );
    assert!(objects["pair"].get("geometry").is_none());
    for part in ["pair-1", "pair-2"] {
        assert_eq!(objects[part]["type"], "BuildingPart");
        assert_eq!(objects[part]["parents"], serde_json::json!(["pair"]));
        assert_eq!(objects[part]["geometry"][0]["type"], "Solid");
        // One shell per solid.
        assert_eq!(
            objects[part]["geometry"][0]["boundaries"]
                .as_array()
                .unwrap()
                .len(),
            1
        );
    }
    // The parts read back as the building's model, with the polygons and
    // the volume of the OBJ output.
    let buildings = read_cityjson(&city, 0.01).unwrap();
    assert_eq!(buildings.len(), 1);
    let model = buildings[0].model.as_ref().unwrap();
    let (_, polygons) = structura::mesh::read_mesh(&obj).unwrap();
    assert_eq!(model.faces.len(), polygons.face_count());
    let report = info_json(&obj);
    assert_eq!(report["components"], 2);
    let volume = report["volume"].as_f64().unwrap();
    assert!(
        (model.volume() - volume).abs() < 1e-3 * volume,
        "{} vs {volume}",
        model.volume()
    );
}

#[test]
fn a_bad_reference_system_or_one_for_another_format_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    for (output, crs, message) in [
        ("house.city.json", "EPSG:", "EPSG:"),
        ("house.city.json", "EPSG:74a5", "EPSG:74a5"),
        (
            "house.city.json",
            "https://example.com/crs/7415",
            "https://example.com/crs/7415",
        ),
        ("house.obj", "EPSG:7415", "applies to CityJSON output"),
    ] {
        let out = dir.path().join(output);
        let run = structura(&[
            "simplify",
            &fixture("noisy-gable.off"),
            "-o",
            out.to_str().unwrap(),
            "--crs",
            crs,
        ]);
        assert_eq!(run.status.code(), Some(2), "{output} --crs {crs}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains(message), "{output} --crs {crs}: {stderr}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}

#[test]
fn compare_measures_zero_between_a_mesh_and_itself_and_the_gap_otherwise() {
    let run = structura(&[
        "compare",
        &fixture("unit-cube.off"),
        &fixture("unit-cube.off"),
        "--json",
    ]);
    assert!(run.status.success());
    let d: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    // Points sampled on a face are on it up to rounding.
    assert!(d["hausdorff"].as_f64().unwrap() < 1e-12, "{d}");
    // 8 vertices, but sampled by area: one sample per (diagonal / 100)².
    assert_eq!(d["a_to_b"]["samples"], 20_000);
    // The demo's model against its open-bottomed input: the input lies close
    // to the model; the model's floor is far from the missing input floor.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.obj");
    assert!(
        structura(&[
            "simplify",
            &fixture("noisy-gable.off"),
            "-o",
            out.to_str().unwrap(),
            "-q"
        ])
        .status
        .success()
    );
    let run = structura(&[
        "compare",
        &fixture("noisy-gable.off"),
        out.to_str().unwrap(),
        "--json",
        "--samples",
        "5000",
    ]);
    let d: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let (ab, ba) = (
        d["a_to_b"]["max"].as_f64().unwrap(),
        d["b_to_a"]["max"].as_f64().unwrap(),
    );
    assert!(ab < 0.1, "input to model: {ab}");
    assert!(ba > 1.0, "model's floor to the open input: {ba}");
    assert_eq!(d["a_to_b"]["samples"], 5000);
    assert_eq!(
        structura(&["compare", "/no/such.off", &fixture("unit-cube.off")])
            .status
            .code(),
        Some(3)
    );
}

#[test]
fn qem_baseline_writes_a_smaller_mesh_of_input_vertices() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("q.off");
    succeed(&[
        "baseline",
        "qem",
        &fixture("noisy-gable.off"),
        "--faces",
        "200",
        "-o",
        out.to_str().unwrap(),
    ]);
    let (_, q) = structura::mesh::read_mesh(&out).unwrap();
    assert!(
        q.face_count() <= 260 && q.face_count() >= 150,
        "{} triangles",
        q.face_count()
    );
    let (_, input) = structura::mesh::read_mesh(Path::new(&fixture("noisy-gable.off"))).unwrap();
    assert!(q.positions.iter().all(|p| input.positions.contains(p)));
}

#[test]
fn bench_measures_every_mesh_and_writes_the_results() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    std::fs::create_dir(&data).unwrap();
    std::fs::copy(fixture("noisy-gable.off"), data.join("noisy-gable.off")).unwrap();
    let results = dir.path().join("results.md");
    let work = dir.path().join("work");
    let (data, results_arg, work) = (
        data.to_str().unwrap(),
        results.to_str().unwrap(),
        work.to_str().unwrap(),
    );
    let args = [
        "bench",
        "--data",
        data,
        "--buildings",
        "gable",
        "--scaling",
        "none",
        "--districts",
        "1,3",
        "--lod2",
        "/nonexistent",
        "--importances",
        "0.004",
        "--throughput",
        "0",
    ];
    let out = structura(
        &[
            &args[..],
            &["--runs", "2", "-o", results_arg, "--work", work],
        ]
        .concat(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&results).unwrap();
    for expected in [
        "| noisy-gable | 1134 / ",
        "| synth-gable |",
        "Each mesh runs 2 times",
        "## Targets",
        "certified",
        "## Selection: the cut, the program and auto",
        "| district-3 | 0.002 |",
        "Real meshes at importance 0.002 and 0.001, auto: certified",
    ] {
        assert!(text.contains(expected), "no '{expected}' in\n{text}");
    }
    // `--importances 0.004` replaced the default levels (a row in the
    // plane-count table, its accuracy table and the selection table), and
    // `--throughput 0` left the throughput section out.
    assert_eq!(text.matches("| noisy-gable | 0.004 |").count(), 3, "{text}");
    for absent in [
        "| noisy-gable | 0.01 |",
        "| noisy-gable | 0.002 |",
        structura::bench::throughput::TITLE,
    ] {
        assert!(!text.contains(absent), "'{absent}' in\n{text}");
    }
    // A missing data directory is bad input, and nothing is written.
    let missing = dir.path().join("missing.md");
    let out = structura(&[
        "bench",
        "--data",
        "/nonexistent",
        "-o",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert!(!missing.exists());
}

/// `bench --only-throughput` and `--only-selection` replace their own
/// section and keep the rest of the file; `--throughput N` sets the
/// buildings, and `--python` runs the Dask example with that interpreter
/// (here a stand-in that writes the timing file the example writes: the
/// section must report its seconds, not the time the stand-in took).
#[test]
fn bench_replaces_only_the_section_it_is_told_to() {
    use std::os::unix::fs::PermissionsExt;
    use structura::bench::{selection, throughput};
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let data = path("data");
    std::fs::create_dir(&data).unwrap();
    std::fs::copy(
        fixture("noisy-gable.off"),
        dir.path().join("data/noisy-gable.off"),
    )
    .unwrap();
    let python = path("python");
    let script = "#!/bin/sh\n\
        while [ $# -gt 0 ]; do\n\
          case \"$1\" in --timing) echo '{\"seconds\": 123.5}' > \"$2\"; shift;; esac; shift\n\
        done\n";
    std::fs::write(&python, script).unwrap();
    std::fs::set_permissions(&python, std::fs::Permissions::from_mode(0o755)).unwrap();
    let results = path("results.md");
    let before = format!(
        "# Results\n\nkept above\n\n{}\n\nold throughput\n\n{}\n\nold selection\n\n## Targets\n\nkept below\n",
        throughput::TITLE,
        selection::TITLE
    );
    std::fs::write(&results, &before).unwrap();
    let bench = |only: &str| {
        let out = structura(&[
            "bench",
            only,
            "--data",
            &data,
            "--throughput",
            "3",
            "--python",
            &python,
            "--importances",
            "0.02",
            "--districts",
            "none",
            "--lod2",
            "/nonexistent",
            "--runs",
            "1",
            "-o",
            &results,
            "--work",
            &path("work"),
        ]);
        assert!(
            out.status.success(),
            "{only}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read_to_string(&results).unwrap()
    };
    let text = bench("--only-throughput");
    for expected in [
        "kept above",
        "old selection",
        "kept below",
        "3 buildings",
        "| `structura batch DIR -o OUT --jobs 2` | 2 |",
        "| `python python/examples/dask_tile.py DIR -o OUT --workers 1` | 1 | 123.50 |",
    ] {
        assert!(text.contains(expected), "no '{expected}' in\n{text}");
    }
    assert!(!text.contains("old throughput"), "{text}");
    let text = bench("--only-selection");
    for expected in [
        "kept above",
        "3 buildings",
        "kept below",
        "| noisy-gable | 0.02 |",
    ] {
        assert!(text.contains(expected), "no '{expected}' in\n{text}");
    }
    assert!(!text.contains("old selection"), "{text}");
    assert!(!text.contains("| noisy-gable | 0.002 |"), "{text}");
}

/// `bench --only-lod2 --lod2-params FILE` runs the LoD2 round trip with
/// the file's parameters and says so; out-of-range ones are a usage error
/// that leaves the results file as it was.
#[test]
fn the_lod2_round_trip_runs_with_the_parameters_it_is_given() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    std::fs::create_dir(dir.path().join("lod2")).unwrap();
    succeed(&[
        "synth",
        "--kind",
        "box",
        "--seed",
        "1",
        "-o",
        &path("box.off"),
    ]);
    succeed(&[
        "simplify",
        "-q",
        &path("box.off"),
        "-o",
        &path("lod2/box.city.json"),
    ]);
    let results = path("results.md");
    std::fs::write(&results, "# Results\n\n## LoD2 round trip\n\nold\n").unwrap();
    let bench = |params: &str| {
        structura(&[
            "bench",
            "--only-lod2",
            "--lod2",
            &path("lod2"),
            "--lod2-params",
            params,
            "-o",
            &results,
            "--work",
            &path("work"),
        ])
    };
    // Each of a box's six planes is a sixth of its area: at importance 0.5
    // none is important, so both rows say why they were not measured.
    std::fs::write(path("half.toml"), "importance = 0.5\n").unwrap();
    let out = bench(&path("half.toml"));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&results).unwrap();
    assert!(text.contains("with the parameters of `"), "{text}");
    assert_eq!(
        text.matches("not measured: no important region").count(),
        2,
        "{text}"
    );
    std::fs::write(path("bad.toml"), "importance = 5\n").unwrap();
    let out = bench(&path("bad.toml"));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("importance"));
    assert_eq!(std::fs::read_to_string(&results).unwrap(), text);
}

#[test]
fn a_district_gives_one_solid_per_house_and_reports_its_parts() {
    let dir = tempfile::tempdir().unwrap();
    let [mesh, model, report] = ["d.off", "m.obj", "r.json"].map(|f| dir.path().join(f));
    let synth = [
        "synth",
        "--kind",
        "district",
        "--count",
        "3",
        "--seed",
        "2",
        "--noise",
        "0.02",
        "--open-bottom",
        "-o",
    ];
    succeed(&[&synth[..], &[mesh.to_str().unwrap()]].concat());
    let args = [
        "simplify",
        mesh.to_str().unwrap(),
        "-o",
        model.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ];
    let run = succeed(&args);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(stdout.contains("3 independent part(s)"), "{stdout}");
    let json = read_json(&report);
    assert_eq!(json["certificate"]["report"]["components"], 3);
    assert_eq!(json["partition"]["parts"], 3);
    let parts = json["selection_parts"].as_array().unwrap();
    assert_eq!(parts.len(), 3);
    // Each part solved, proven optimal, not stopped, and keeping the
    // better of the two answers; the parts' faces are the model's (the
    // gap, 0 whenever a part is optimal, proved nothing: issue 34).
    for p in parts {
        assert_eq!(
            (&p["optimal"], &p["solved"], &p["stopped"]),
            (&true.into(), &true.into(), &false.into()),
            "{p}"
        );
        if let (Some(cut), Some(program)) = (p["cut_energy"].as_f64(), p["program_energy"].as_f64())
        {
            let kept = if p["answer"] == "cut" { cut } else { program };
            assert!(kept <= cut.min(program) + 1e-9 * cut.abs().max(1.0), "{p}");
        }
    }
    let faces: u64 = parts.iter().map(|p| p["faces"].as_u64().unwrap()).sum();
    assert_eq!(faces, json["counts"]["selected_faces"].as_u64().unwrap());
    assert_eq!(json["counts"]["selection_parts_unsolved"], 0);
}

#[test]
fn importance_zero_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.obj");
    let run = structura(&[
        "simplify",
        &fixture("noisy-gable.off"),
        "-o",
        out.to_str().unwrap(),
        "--importance",
        "0",
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("importance"));
    assert!(!out.exists());
}

/// `../shared/data/lod2/NAME`, or `None` (with a notice) when absent.
fn lod2(name: &str) -> Option<std::path::PathBuf> {
    crate::common::shared_data(&format!("lod2/{name}"))
}

#[test]
fn info_simplify_and_compare_read_cityjson_buildings() {
    let Some(seq) = lod2("val3dity-3dbag_b2.city.jsonl") else {
        return;
    };
    let seq = seq.to_str().unwrap();
    // Two buildings and no --id: the tile's summary (issue 33, item 7).
    let run = succeed(&["info", seq]);
    let text = String::from_utf8_lossy(&run.stdout);
    assert!(text.contains("a tile: pick a building with --id"), "{text}");
    assert!(text.contains("buildings         2 (2 parts)"), "{text}");
    assert!(text.contains("2 × LoD 2.2"), "{text}");
    assert!(text.contains("EPSG/0/7415"), "{text}");
    let run = succeed(&["info", "--json", seq]);
    let tile: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(tile["buildings"], 2);
    assert_eq!(tile["closed"], 2);
    assert_eq!(tile["lods"]["2.2"], 2);
    assert_eq!(
        tile["transform"]["scale"],
        serde_json::json!([0.001, 0.001, 0.001])
    );
    let [lo, hi] = [0, 1].map(|k| tile["extent"][k][2].as_f64().unwrap());
    assert!(
        lo < 0.0 && hi > 13.0,
        "the heights of the two houses: {lo} .. {hi}"
    );
    assert!(
        tile["first_ids"][0]
            .as_str()
            .unwrap()
            .starts_with("NL.IMBAG.Pand.")
    );
    let id = "NL.IMBAG.Pand.0503100000028341";
    let info = structura(&["info", "--json", seq, "--id", id]);
    assert!(
        info.status.success(),
        "{}",
        String::from_utf8_lossy(&info.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    assert_eq!(report["format"], "cityjsonseq");
    assert_eq!(report["building"], id);
    assert_eq!(report["watertight"], true);
    let run = structura(&["info", seq, "--id", "no-such-building"]);
    assert_eq!(run.status.code(), Some(3));
    assert!(
        String::from_utf8_lossy(&run.stderr).contains("no building with id 'no-such-building'")
    );
    // An id for a mesh file is a mistake.
    let run = structura(&["info", &fixture("unit-cube.off"), "--id", id]);
    assert_eq!(run.status.code(), Some(3));

    // Simplify the building, then read the CityJSON it wrote and compare
    // it with the input building.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("house.city.json");
    let (back, d) = simplified_building(seq, id, &out);
    assert_eq!(back["format"], "cityjson");
    // The building keeps its source id (issue 33), not the output's stem.
    assert_eq!(back["building"], id);
    assert_eq!(back["watertight"], true);
    // An LoD2 building simplified from its own surfaces stays close to them.
    assert!(
        d["mean"].as_f64().unwrap() < 0.01 * d["diagonal"].as_f64().unwrap(),
        "{d}"
    );
}

/// Simplifies building `id` of the CityJSON file `input` into `out` and
/// returns `info --json` of the result and `compare --json` of it with
/// the input building.
fn simplified_building(
    input: &str,
    id: &str,
    out: &Path,
) -> (serde_json::Value, serde_json::Value) {
    let out = out.to_str().unwrap();
    succeed(&["simplify", "-q", input, "--id", id, "-o", out]);
    let run = succeed(&["compare", "--json", input, out, "--id", id]);
    (
        info_json(Path::new(out)),
        serde_json::from_slice(&run.stdout).unwrap(),
    )
}

#[test]
fn a_cityjson_building_of_parts_touching_along_edges_reads_as_its_surfaces() {
    let Some(den_haag) = lod2("cjio-DH_01_subs.city.json") else {
        return;
    };
    let den_haag = den_haag.to_str().unwrap();
    let id = "GUID_13974D93-CB4F-4B5A-AB1E-577DD9928CF2";
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("dh.city.json");
    let (back, d) = simplified_building(den_haag, id, &out);
    // The input's parts touch along edges, so it reads as its surfaces;
    // the model is one closed solid (with corner merging: without it, it
    // was parts touching along edges, whose 1 mm rounding the written-file
    // certificate refuses), and reads back watertight and 2-manifold.
    let written = read_json(&out);
    assert_eq!(
        written["CityObjects"].as_object().unwrap().len(),
        1,
        "{written}"
    );
    assert_eq!(back["building"], id);
    assert!(back["faces"].as_u64().unwrap() > 10, "{back}");
    assert_eq!(back["watertight"], true, "{back}");
    assert_eq!(back["manifold"], true, "{back}");
    assert!(
        d["mean"].as_f64().unwrap() < 0.02 * d["diagonal"].as_f64().unwrap(),
        "{d}"
    );
}

/// Two closed boxes touching along a wall, 0.1 mm apart, as CAD and LoD2
/// meshes give the parts of one building: the wall is in the mesh both
/// ways. As two planes the model is two solids with a 0.1 mm slit between
/// them (on a Den Haag building, whose walls are not exactly parallel,
/// that slit became a spike the 1 mm CityJSON grid folds, and the file was
/// refused); as one exact plane (`opposite_coplanar`) it is one solid, the
/// boxes' union.
#[test]
fn a_wall_two_parts_share_becomes_one_plane_and_the_model_one_solid() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    succeed(&[
        "synth",
        "--kind",
        "box",
        "--dimensions",
        "10,8,6,6",
        "-o",
        &path("a.off"),
    ]);
    succeed(&[
        "synth",
        "--kind",
        "box",
        "--dimensions",
        "6,4,4,4",
        "--rotate-deg",
        "90",
        "--translate",
        "9.0001,2,0",
        "-o",
        &path("b.off"),
    ]);
    let (_, mut both) = structura::mesh::read_mesh(Path::new(&path("a.off"))).unwrap();
    let (_, annex) = structura::mesh::read_mesh(Path::new(&path("b.off"))).unwrap();
    let (base, start) = (both.positions.len() as u32, both.indices.len());
    assert!(
        annex
            .positions
            .iter()
            .all(|p| p[0] >= 10.0001 && p[0] <= 14.0001)
    );
    both.positions.extend(&annex.positions);
    both.indices.extend(
        annex
            .indices
            .iter()
            .map(|v| structura::mesh::VertexId(v.0 + base)),
    );
    both.offsets
        .extend(annex.offsets[1..].iter().map(|o| o + start));
    structura::mesh::write_mesh(Path::new(&path("both.off")), &both).unwrap();
    let components = |extra: &[&str]| {
        let out = path("model.obj");
        let report = path("report.json");
        let args = [
            "simplify",
            "-q",
            &path("both.off"),
            "-o",
            &out,
            "--report",
            &report,
        ];
        succeed(&[&args[..], extra].concat());
        let back = info_json(Path::new(&out));
        assert_eq!(
            (back["watertight"].clone(), back["manifold"].clone()),
            (true.into(), true.into())
        );
        let counts = read_json(Path::new(&report))["counts"].clone();
        (
            counts["opposite_pairs"].as_u64().unwrap(),
            back["components"].as_u64().unwrap(),
        )
    };
    assert_eq!(components(&[]), (1, 1));
    assert_eq!(components(&["--opposite-coplanar", "0"]), (0, 2));
}

/// Den Haag buildings whose parts share only part of a wall (a lower
/// annex against a taller block): `synth --cityjson` cuts the shared part
/// out of both walls, so the true model and its dense mesh are the parts'
/// union, one closed 2-manifold surface without inner walls.
#[test]
fn parts_that_share_part_of_a_wall_make_one_closed_surface() {
    let Some(den_haag) = lod2("cjio-DH_01_subs.city.json") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    for id in [
        "GUID_13974D93-CB4F-4B5A-AB1E-577DD9928CF2",
        "GUID_8CE54418-E2F7-49A7-9A8D-C3D172BA62C4",
    ] {
        let mesh = dir.path().join("mesh.off");
        let truth = dir.path().join("truth.obj");
        succeed(&[
            "synth",
            "--cityjson",
            den_haag.to_str().unwrap(),
            "--id",
            id,
            "-o",
            mesh.to_str().unwrap(),
            "--model",
            truth.to_str().unwrap(),
        ]);
        for file in [&mesh, &truth] {
            let info = info_json(file);
            assert_eq!(
                (&info["watertight"], &info["manifold"], &info["components"]),
                (&true.into(), &true.into(), &1.into()),
                "{id}: {}: {info}",
                file.display()
            );
        }
    }
}

/// What `simplify` writes is certified as written: its bytes, read back
/// by structura's readers, are watertight, 2-manifold, outward and free of
/// self-intersections, or nothing is written and the exit code is 7.
/// Noise-free buildings at national-grid coordinates are the hard case:
/// without corner merging (`--corners 0`), four-plane corners come out as
/// two exact points 1e-10 m apart, which rounding to f64 leaves distinct
/// but moves off their polygons' planes, and 4 of these 6 OBJ files did not
/// pass as polygons; the writer's repair writes those polygons as their
/// exact triangles (`written.polygons_split`). With corner merging (the
/// default) every file is written with its polygons whole.
#[test]
fn what_simplify_writes_is_certified_as_written_or_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let (mut written, mut refused) = (0, 0);
    let mut split_without_corners = 0;
    for kind in ["gable", "hip", "l-hip", "t-hip", "pair", "parapet"] {
        let input = path(&format!("{kind}.off"));
        succeed(&[
            "synth",
            "--kind",
            kind,
            "--seed",
            "3",
            "--translate",
            "500000,5800000,10",
            "-o",
            &input,
        ]);
        let plain = path(&format!("{kind}.plain.obj"));
        let report = path(&format!("{kind}.plain.report.json"));
        let run = structura(&[
            "simplify",
            &input,
            "-o",
            &plain,
            "--report",
            &report,
            "--corners",
            "0",
            "-q",
        ]);
        if run.status.code() == Some(0) {
            let info = info_json(Path::new(&plain));
            assert_eq!(info["watertight"], true, "{kind} without corner merging");
            assert_eq!(info["manifold"], true, "{kind} without corner merging");
            let split = read_json(Path::new(&report))["written"]["polygons_split"]
                .as_u64()
                .unwrap();
            split_without_corners += usize::from(split > 0);
        } else {
            assert_eq!(run.status.code(), Some(7), "{kind} without corner merging");
            assert!(!Path::new(&plain).exists());
        }
        for extension in ["obj", "json"] {
            let output = path(&format!("{kind}.out.{extension}"));
            let report = path(&format!("{kind}.{extension}.report.json"));
            let run = structura(&["simplify", &input, "-o", &output, "--report", &report, "-q"]);
            match run.status.code() {
                Some(0) => {
                    written += 1;
                    let info = info_json(Path::new(&output));
                    assert_eq!(info["watertight"], true, "{kind}.{extension}");
                    assert_eq!(info["manifold"], true, "{kind}.{extension}");
                    let r = read_json(Path::new(&report));
                    assert_eq!(r["written"]["file"], output.as_str());
                    assert_eq!(r["written"]["certificate"]["report"]["watertight"], true);
                    assert_eq!(r["written"]["certificate"]["self_intersections"], 0);
                    assert_eq!(r["written"]["polygons_split"], 0, "{kind}.{extension}");
                }
                Some(7) => {
                    refused += 1;
                    let stderr = String::from_utf8_lossy(&run.stderr);
                    assert!(stderr.contains("not as written"), "{kind}: {stderr}");
                    assert!(!Path::new(&output).exists() && !Path::new(&report).exists());
                }
                other => panic!(
                    "{kind}.{extension}: exit {other:?}: {}",
                    String::from_utf8_lossy(&run.stderr)
                ),
            }
        }
    }
    assert_eq!(refused, 0, "{written} written, {refused} refused");
    assert!(
        split_without_corners > 0,
        "no polygon needed splitting without corner merging either"
    );
}

/// `--parallel`, `--orthogonal` and `--symmetric` reach the report, and an
/// angle out of range is refused before anything is written.
#[test]
fn regularity_flags_are_reported_and_checked() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_owned();
    succeed(&[
        "synth",
        "--kind",
        "hip",
        "--seed",
        "1",
        "--noise",
        "0.05",
        "-o",
        &path("hip.off"),
    ]);
    let flags = ["--parallel", "3", "--orthogonal", "3", "--symmetric", "3"];
    let args = [
        "simplify",
        "-q",
        &path("hip.off"),
        "-o",
        &path("m.obj"),
        "--report",
        &path("r.json"),
    ];
    succeed(&[&args[..], &flags[..]].concat());
    let report = read_json(Path::new(&path("r.json")));
    let figures = &report["counts"]["regularity"];
    assert!(figures["walls"].as_u64().unwrap() >= 4, "{figures}");
    assert!(
        figures["symmetric_classes"].as_u64().unwrap() >= 1,
        "{figures}"
    );
    assert_eq!(report["params"]["regularity"]["orthogonal_degrees"], 3.0);
    let refused = structura(&[
        "simplify",
        &path("hip.off"),
        "-o",
        &path("n.obj"),
        "--parallel",
        "45",
    ]);
    assert_eq!(refused.status.code(), Some(2));
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(message.contains("regularity.parallel_degrees"), "{message}");
    assert!(!Path::new(&path("n.obj")).exists());
}

/// `structura params` lists every parameter as the library describes it
/// (issue 33, item 7): as text, and as JSON a parameter file's names with
/// their defaults.
#[test]
fn params_lists_every_parameter_with_its_default_and_range() {
    let run = succeed(&["params", "--json"]);
    let listed: Vec<serde_json::Value> = serde_json::from_slice(&run.stdout).unwrap();
    let described = structura::params::describe();
    assert_eq!(listed.len(), described.len());
    let importance = listed.iter().find(|p| p["name"] == "importance").unwrap();
    assert_eq!(importance["default"], 0.01);
    assert_eq!(importance["range"], "in (0, 1)");
    let text = String::from_utf8(succeed(&["params"]).stdout).unwrap();
    assert!(
        text.contains("selection.time_limit_seconds = 60.0  (> 0 and finite)"),
        "{text}"
    );
}
