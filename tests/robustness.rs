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
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(file);
    if path.is_file() {
        Some(path)
    } else {
        eprintln!("notice: {} is absent; skipping", path.display());
        None
    }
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
    // The limit is the whole run's wall-clock budget: it passes in the first stage.
    let stderr = fails_writing_nothing(&input, &["--time-limit", "0.000001"], 5);
    assert!(
        stderr.contains("time limit of 0.000001 s passed in segmentation"),
        "{stderr}"
    );
}

#[test]
fn every_shared_mesh_gives_a_certified_model_or_a_clear_error() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data");
    if !data.is_dir() {
        eprintln!("notice: {} is absent; skipping", data.display());
        return;
    }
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
                let (_, model) = structura::mesh::read_mesh(&out).unwrap();
                assert!(
                    model.face_count() >= 4,
                    "{}: {} faces",
                    file.display(),
                    model.face_count()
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
    // The two MVS and CAD building meshes and the self-intersecting pig at least.
    assert!(certified >= 3, "{certified} certified");
}
