//! The layout of src/ keeps the pipeline one-way: lib.rs declares the
//! phases in pipeline order, a phase uses only the phases declared before
//! it, and the modules directly inside a phase folder import each other
//! without a cycle. Read from the `crate::` and `super::` paths of the code
//! (comments and unit tests left out), so an import of a later phase or a
//! cycle inside a phase fails here, as do more than 16 entries under src/.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Imports of a later phase that are still open (issue 31): the phase
/// that imports, the later phase it imports, and why it is still there. An
/// entry that no longer occurs fails the test too, so the list only
/// shrinks.
const LATER: &[(&str, &str, &str)] = &[];

/// Import cycles among the modules of one phase folder that are still
/// open: the phase, its modules on the cycle (sorted, comma-separated),
/// and why. As [`LATER`], the list only shrinks.
const CYCLES: &[(&str, &str, &str)] = &[];

/// The modules a file's `text` declares, in order.
fn declared(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|line| {
            let line = line.trim();
            let rest = line
                .strip_prefix("pub mod ")
                .or_else(|| line.strip_prefix("pub(crate) mod "))
                .or_else(|| line.strip_prefix("mod "))?;
            Some(rest.strip_suffix(';')?.to_string())
        })
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of a file under src/: `analysis/segment/grow.rs` is
/// `["analysis", "segment", "grow"]`, `analysis/mod.rs` is `["analysis"]`.
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

/// The code of a file without comments and without its unit tests (from a
/// `#[cfg(test)]` line on; the crate keeps them at the end of a file).
fn code(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let trimmed = line.trim_start();
        if trimmed.starts_with("#[cfg(test)]") {
            break;
        }
        if trimmed.starts_with("//") {
            continue;
        }
        out.push_str(line.split("//").next().unwrap_or(""));
        out.push('\n');
    }
    out
}

/// The absolute module paths (as segments) that `text`, the code of the
/// module `at`, refers to.
fn references(at: &[String], text: &str) -> Vec<Vec<String>> {
    let mut found = Vec::new();
    let bytes = text.as_bytes();
    let ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut i = 0;
    while i < bytes.len() {
        let starts = (i == 0 || !(ident(bytes[i - 1]) || bytes[i - 1] == b':'))
            && (bytes[i..].starts_with(b"crate::") || bytes[i..].starts_with(b"super::"));
        if !starts {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < bytes.len() && (ident(bytes[j]) || bytes[j] == b':') {
            j += 1;
        }
        let segments: Vec<&str> = text[i..j].split("::").filter(|s| !s.is_empty()).collect();
        // `super` of the module a::b (a/b.rs or a/b/mod.rs) is a.
        let mut base: Vec<String> = Vec::new();
        let mut rest = segments.as_slice();
        if rest.first() == Some(&"crate") {
            rest = &rest[1..];
        } else {
            base = at.to_vec();
            while rest.first() == Some(&"super") {
                base.pop();
                rest = &rest[1..];
            }
        }
        let mut path = base;
        path.extend(
            rest.iter()
                .take_while(|s| s.chars().next().is_some_and(|c| c.is_ascii_lowercase()))
                .map(|s| s.to_string()),
        );
        found.push(path);
        i = j;
    }
    found
}

#[test]
fn phases_import_only_earlier_phases_and_phase_folders_have_no_cycle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    let phases = declared(&lib);
    assert!(phases.len() >= 10, "lib.rs declares {phases:?}");
    let entries = std::fs::read_dir(&src).unwrap().count();
    assert!(
        entries <= 16,
        "{entries} entries directly under src/ (at most 16)"
    );
    let position = |name: &str| phases.iter().position(|p| p == name);
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut later: BTreeMap<(String, String), BTreeSet<String>> = BTreeMap::new();
    // Per phase, the imports between the modules directly inside it.
    let mut inner: BTreeMap<String, BTreeSet<(String, String)>> = BTreeMap::new();
    for file in &files {
        let at = module_of(&src, file);
        // The binary and its command-line modules come after every phase.
        if at.is_empty() || at[0] == "lib" || at[0] == "main" || at[0] == "cli" {
            continue;
        }
        if file.file_name().is_some_and(|n| n == "tests.rs") {
            continue;
        }
        let Some(from) = position(&at[0]) else {
            panic!("{} is in no phase lib.rs declares", file.display());
        };
        let text = std::fs::read_to_string(file).unwrap();
        let rel = file.strip_prefix(&src).unwrap().display().to_string();
        for path in references(&at, &code(&text)) {
            let Some(top) = path.first() else { continue };
            let Some(to) = position(top) else {
                // `crate::timed` and the like: items of lib.rs, not phases.
                assert!(
                    !top.chars().all(|c| c.is_ascii_lowercase() || c == '_')
                        || lib.contains(&format!("fn {top}")),
                    "{rel} uses crate::{top}, which is not a phase of lib.rs"
                );
                continue;
            };
            if to > from {
                later
                    .entry((at[0].clone(), top.clone()))
                    .or_default()
                    .insert(rel.clone());
            } else if to == from && at.len() >= 2 && path.len() >= 2 && at[1] != path[1] {
                inner
                    .entry(at[0].clone())
                    .or_default()
                    .insert((at[1].clone(), path[1].clone()));
            }
        }
    }
    let mut cycles: BTreeSet<(String, String)> = BTreeSet::new();
    for (phase, edges) in &inner {
        let mut graph = petgraph::Graph::<&str, ()>::new();
        let mut nodes = BTreeMap::new();
        for (a, b) in edges {
            let [a, b] =
                [a, b].map(|m| *nodes.entry(m).or_insert_with(|| graph.add_node(m.as_str())));
            graph.add_edge(a, b, ());
        }
        for scc in petgraph::algo::tarjan_scc(&graph) {
            if scc.len() > 1 {
                let mut scc: Vec<&str> = scc.into_iter().map(|n| graph[n]).collect();
                scc.sort_unstable();
                cycles.insert((phase.clone(), scc.join(", ")));
            }
        }
    }
    let open_later: BTreeSet<(String, String)> = LATER
        .iter()
        .map(|(a, b, _)| (a.to_string(), b.to_string()))
        .collect();
    let open_cycles: BTreeSet<(String, String)> = CYCLES
        .iter()
        .map(|(a, b, _)| (a.to_string(), b.to_string()))
        .collect();
    let mut problems: Vec<String> = later
        .iter()
        .filter(|(k, _)| !open_later.contains(*k))
        .map(|((a, b), files)| format!("{a} uses the later {b} (in {files:?})"))
        .collect();
    problems.extend(
        cycles
            .iter()
            .filter(|k| !open_cycles.contains(*k))
            .map(|(phase, members)| format!("{phase}: an import cycle among {members}")),
    );
    problems.extend(
        open_later
            .iter()
            .filter(|k| !later.contains_key(*k))
            .chain(open_cycles.iter().filter(|k| !cycles.contains(*k)))
            .map(|(a, b)| format!("{a} / {b} no longer occurs: take it off the open list")),
    );
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn the_reader_of_paths_resolves_crate_and_super() {
    let at = |s: &str| s.split("::").map(str::to_string).collect::<Vec<_>>();
    let refs = references(
        &at("candidates::scaffold::build"),
        "use crate::pipeline::params::Params;\nlet x = super::super::partition::Zone::new();\nsuper::Extent",
    );
    assert_eq!(
        refs,
        [
            at("pipeline::params"),
            at("candidates::partition"),
            at("candidates::scaffold")
        ]
    );
    assert_eq!(
        code("use a; // crate::x\n/// crate::y\n#[cfg(test)]\nuse crate::z;"),
        "use a; \n"
    );
}
