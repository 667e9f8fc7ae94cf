//! Every file of ../shared/data/real and ../shared/data/bad through
//! `structura simplify`: a certified model (exit 0) or a clear error (exit 3
//! for unreadable input, 4 for no model), never a crash, and nothing written
//! on failure (neither the model nor the report). The limits: `--max-faces`
//! (exit 3) and the solver's `--time-limit` (exit 5).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn structura(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(args)
        .output()
        .unwrap()
}

fn shared(file: &str) -> Option<PathBuf> {
    crate::common::shared_data(file)
}

/// Runs `simplify` on `input` with `flags`; asserts exit `code`, an error
/// naming the input, and an empty output directory.
fn fails_writing_nothing(input: &Path, flags: &[&str], code: i32) -> String {
    let dir = tempfile::tempdir().unwrap();
    let (out, report) = (dir.path().join("m.obj"), dir.path().join("r.json"));
    let mut args = vec!["simplify", "-q", "-o", out.to_str().unwrap()];
    args.extend([
        "--report",
        report.to_str().unwrap(),
        input.to_str().unwrap(),
    ]);
    args.extend(flags);
    let run = structura(&args);
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(code), "{stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "written despite the error"
    );
    stderr
}

#[test]
fn max_faces_refuses_a_larger_input_with_exit_3_and_writes_nothing() {
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/noisy-gable.off");
    let stderr = fails_writing_nothing(&input, &["--max-faces", "2185"], 3);
    assert!(
        stderr.contains("noisy-gable.off: 2186 faces, more than the limit of 2185"),
        "{stderr}"
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.obj");
    let args = [
        "simplify",
        "-q",
        "--max-faces",
        "2186",
        "-o",
        out.to_str().unwrap(),
    ];
    let run = structura(&[&args[..], &[input.to_str().unwrap()]].concat());
    assert!(run.status.success() && out.is_file());
    assert_eq!(
        structura(&["simplify", "--max-faces", "many", "-o", "x.obj", "y.off"])
            .status
            .code(),
        Some(2)
    );
}

#[test]
fn a_time_out_exits_with_5_and_writes_nothing() {
    let Some(input) = shared("real/easy3d-building.off") else {
        return;
    };
    // The limit is the whole run's wall-clock budget, reading the input
    // included: it passes before the first stage.
    let stderr = fails_writing_nothing(&input, &["--time-limit", "0.000001"], 5);
    assert!(
        stderr.contains("time limit of 0.000001 s passed in reading the input"),
        "{stderr}"
    );
}

/// The files that give a certified model, with what was measured on
/// 2026-12-25 (default parameters): the model's triangles and the mean
/// distance between input and model (`structura compare`, symmetric, as a
/// share of the bounding-box diagonal). A model may have 25 % more or fewer
/// triangles and a mean distance up to 25 % larger (plus 0.01 % of the
/// diagonal) before this fails: any closed box used to pass ("at least 4
/// faces", issue 34). Every other file must fail cleanly.
const CERTIFIED: [(&str, usize, f64); 10] = [
    ("easy3d-building.off", 22, 1.3507 / 97.1549),
    ("easy3d-domik.obj", 82, 620.4393 / 13444.6915),
    ("easy3d-house.obj", 48, 0.4175 / 23.7765),
    ("easy3d-non_manifold-2_umbrellas.off", 16, 0.2350 / 2.0820),
    ("easy3d-non_manifold-two_tetrahedra.off", 6, 0.0212 / 3.0),
    ("easy3d-self_intersection-pig.off", 90, 0.0306 / 1.2487),
    ("val3dity-obj-duplicatevertices.obj", 4, 0.0298 / 2.4495),
    ("val3dity-obj-twocubes.obj", 12, 0.0),
    ("val3dity-poly-cube5.off", 28, 0.0),
    ("val3dity-poly-cube5.ply", 28, 0.0),
];

/// The model's triangles and the symmetric mean distance to `input` as a
/// share of the diagonal.
fn triangles_and_mean_distance(input: &Path, model: &Path) -> (usize, f64) {
    let info = structura(&["info", "--json", model.to_str().unwrap()]);
    let info: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    let compare = structura(&[
        "compare",
        "--json",
        input.to_str().unwrap(),
        model.to_str().unwrap(),
    ]);
    let d: serde_json::Value = serde_json::from_slice(&compare.stdout).unwrap();
    let share = d["mean"].as_f64().unwrap() / d["diagonal"].as_f64().unwrap();
    (info["faces"].as_u64().unwrap() as usize, share)
}

#[test]
fn every_shared_mesh_gives_a_certified_model_or_a_clear_error() {
    let Some(data) = crate::common::shared_data("") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut files: Vec<_> = ["real", "bad"]
        .iter()
        .flat_map(|s| std::fs::read_dir(data.join(s)).unwrap())
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    let mut certified = 0;
    for file in &files {
        let stem = file.file_stem().unwrap().to_string_lossy();
        let out = dir.path().join(format!("{stem}.obj"));
        let report = dir.path().join(format!("{stem}.json"));
        let run = Command::new(env!("CARGO_BIN_EXE_structura"))
            .args(["simplify", "-q", "-o"])
            .arg(&out)
            .arg("--report")
            .arg(&report)
            .arg(file)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        match run.status.code() {
            Some(0) => {
                certified += 1;
                let name = file.file_name().unwrap().to_string_lossy();
                let Some(&(_, triangles, mean)) = CERTIFIED.iter().find(|(n, _, _)| *n == name)
                else {
                    panic!("{name} is certified now: add its figures to CERTIFIED");
                };
                let (got, distance) = triangles_and_mean_distance(file, &out);
                let (low, high) = (triangles * 3 / 4, triangles * 5 / 4);
                assert!(
                    (low..=high).contains(&got),
                    "{name}: {got} triangles, measured {triangles}"
                );
                assert!(
                    distance <= 1.25 * mean + 1e-4,
                    "{name}: mean distance {distance:.5} of the diagonal, measured {mean:.5}"
                );
            }
            Some(3 | 4) => {
                assert!(
                    stderr.starts_with("error: "),
                    "{}: {stderr}",
                    file.display()
                );
                assert!(
                    !out.exists() && !report.exists(),
                    "{}: written despite the error",
                    file.display()
                );
            }
            code => panic!("{}: exit {code:?}: {stderr}", file.display()),
        }
    }
    // Every file measured certified still is.
    assert_eq!(certified, CERTIFIED.len(), "{certified} certified");
}
