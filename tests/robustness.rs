//! Every file of ../shared/data/real and ../shared/data/bad through
//! `structura simplify`: a certified model (exit 0) or a clear error (exit 3
//! for unreadable input, 4 for no model), never a crash, and nothing written
//! on failure.

use std::path::Path;
use std::process::Command;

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
        let out = dir.path().join(format!(
            "{}.obj",
            file.file_stem().unwrap().to_string_lossy()
        ));
        let run = Command::new(env!("CARGO_BIN_EXE_structura"))
            .args(["simplify", "-q", "-o"])
            .arg(&out)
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
                    !out.exists(),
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
