//! The `structura` binary: output, JSON, errors and exit codes.

use std::path::Path;
use std::process::{Command, Output};

fn structura(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_structura"))
        .args(args)
        .output()
        .unwrap()
}

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
        .display()
        .to_string()
}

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
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/real/easy3d-building.off");
    if !path.exists() {
        eprintln!("notice: {} is absent; skipping", path.display());
        return;
    }
    let out = structura(&["info", "--json", path.to_str().unwrap()]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["hygiene"]["stored_vertices"], 9_708);
    assert_eq!(json["vertices"], 9_699);
    assert_eq!(json["faces"], 19_021);
    assert_eq!(json["edges"], 28_766);
    assert_eq!(json["boundary_edges"], 469);
    assert_eq!(json["non_manifold_edges"], 0);
}
