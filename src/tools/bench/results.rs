//! `docs/results.md`: the measured figures as Markdown tables.
//!
//! Everything printed is computed from the runs and distances handed in;
//! the targets section compares those figures with the targets of issue 8.

use std::fmt::Write;

use super::{Accuracy, Outcome, Run, STAGES, Summary};
use crate::tools::metrics::Distances;

/// Where and how the figures were measured.
#[derive(Clone, Debug)]
pub struct Header {
    /// The date (UTC), `YYYY-MM-DD`.
    pub date: String,
    /// The machine: processor, cores, memory, operating system.
    pub machine: String,
    /// The command that produced the file.
    pub command: String,
    /// The program's version and build.
    pub build: String,
}

/// One measured mesh.
#[derive(Clone, Debug)]
pub struct Entry {
    /// Its short name.
    pub name: String,
    /// Where it comes from (a file, or the generator's parameters).
    pub origin: String,
    /// The importance it ran at (None: the default).
    pub importance: Option<f64>,
    /// Every run (all give the same outcome).
    pub runs: Vec<Run>,
    /// Accuracy, when a model was made.
    pub accuracy: Option<Accuracy>,
}

impl Entry {
    pub(super) fn summary(&self) -> Option<Summary> {
        Summary::of(&self.runs)
    }
}

/// The mesh whose time target issue 8 sets (0.2 s for the whole pipeline).
pub const TIME_TARGET: (&str, f64) = ("easy3d-building", 0.2);
/// Peak memory target: below this multiple of the input file's size.
pub const MEMORY_TARGET: f64 = 10.0;

pub(super) fn seconds(s: f64) -> String {
    if s < 1.0 {
        format!("{:.1} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

pub(super) fn megabytes(b: Option<u64>) -> String {
    b.map_or("n/a".into(), |b| format!("{:.1}", b as f64 / 1e6))
}

fn vef(v: &super::Vef) -> String {
    format!("{} / {} / {}", v.vertices, v.edges, v.faces)
}

fn size(bytes: u64) -> String {
    if bytes >= 1_000_000 {
        format!("{:.2} MB", bytes as f64 / 1e6)
    } else {
        format!("{:.1} kB", bytes as f64 / 1e3)
    }
}

/// The whole file: the main `entries`, the face-count `scaling` series,
/// and the plane-count section's `planes` (real meshes at several
/// importance levels, then the district series).
pub fn markdown(header: &Header, entries: &[Entry], scaling: &[Entry], planes: &[Entry]) -> String {
    let mut out = String::new();
    let runs = entries
        .iter()
        .chain(scaling)
        .chain(planes)
        .map(|e| e.runs.len())
        .max();
    let _ = write!(
        out,
        "# Results\n\nMeasured by `{}` on {} ({}); {}. Each mesh runs {} times, \
         each run in a fresh process; times and peak memory are medians over the runs. \
         Regenerate with `make bench`. The machine is shared: compare ratios within this \
         file, not absolute figures across files.\n\n",
        header.command,
        header.date,
        header.machine,
        header.build,
        runs.unwrap_or(0),
    );
    out += &sizes(entries);
    out += &times(entries, "Time per stage");
    out += &memory(entries);
    out += &accuracy(entries);
    if !scaling.is_empty() {
        out += &scaling_tables(scaling);
    }
    if !planes.is_empty() {
        out += &super::planes::tables(planes);
    }
    out += &targets(entries, scaling);
    out += &super::planes::targets(planes);
    out += DEFINITIONS;
    out
}

const DEFINITIONS: &str = "\n## Definitions\n\n\
- V / E / F: vertices, distinct undirected edges, faces. The input is counted after hygiene \
(what the pipeline reads); the model as merged polygons (holes written as triangles) and as its exact triangulation.\n\
- Compression: input file size over model file size (OBJ polygons), and input triangles over model triangles.\n\
- Stages: read (parse and hygiene), analysis (topology, planarity, segmentation, structure graph), \
scaffold (exact planes, ground plane, scaffold), arrangement (candidates), coverage, \
selection (binary program and CBC), assembly (merging, orientation, exact triangulation, certificate). \
The total is reading plus the pipeline, writing excluded.\n\
- Peak memory of a stage: the largest resident set during the stage (Linux `VmHWM`, reset with \
`/proc/self/clear_refs` as the stage starts), so it includes what earlier stages still hold; the \
process peak is the largest of them.\n\
- Distances: `structura compare`'s sampled distances (MeshLab's convention: every vertex plus \
area-weighted samples, at least the larger vertex count per direction, seed 1); symmetric mean over \
both directions' samples and symmetric Hausdorff (max); % of the two meshes' common bounding-box diagonal. \
QEM is meshoptimizer's edge collapse (`structura baseline qem`) asked for the model's triangle count.\n";

fn sizes(entries: &[Entry]) -> String {
    let mut out = String::from(
        "## Inputs and outputs\n\n\
         | mesh | input V / E / F | input size | model polygons V / E / F | model triangles V / E / F | model size | compression (size, triangles) | certificate |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for e in entries {
        let run = &e.runs[0];
        let _ = write!(
            out,
            "| {} | {} | {} | ",
            e.name,
            vef(&run.input_counts),
            size(run.input_bytes)
        );
        match &run.outcome {
            Outcome::Model(m) => {
                let _ = writeln!(
                    out,
                    "{} | {} | {} | {:.0}×, {:.0}× | certified: watertight, 2-manifold, outward, no self-intersections; {} component(s), genus {} |",
                    vef(&m.polygons),
                    vef(&m.triangles),
                    size(m.bytes),
                    run.input_bytes as f64 / m.bytes as f64,
                    run.input_counts.faces as f64 / m.triangles.faces as f64,
                    m.components,
                    m.genus.map_or("undefined".into(), |g| g.to_string())
                );
            }
            Outcome::NoModel(why) => {
                let why = why.replace('|', "/");
                let why = if why.starts_with("no model") {
                    why
                } else {
                    format!("no model: {why}")
                };
                let _ = writeln!(out, "– | – | – | – | {why} |");
            }
        }
    }
    let _ = writeln!(out, "\nOrigins:\n");
    for e in entries {
        let _ = writeln!(out, "- {}: {}", e.name, e.origin);
    }
    out + "\n"
}

/// A table header: `lead` columns, one per stage, then `tail` columns.
fn stage_header(lead: &[&str], tail: &[&str]) -> String {
    let columns: Vec<&str> = lead.iter().chain(&STAGES).chain(tail).copied().collect();
    format!(
        "| {} |\n|{}\n",
        columns.join(" | "),
        "---|".repeat(columns.len())
    )
}

fn times(entries: &[Entry], title: &str) -> String {
    let mut out = format!("## {title} (median)\n\n");
    out += &stage_header(&["mesh", "F"], &["total (min–max)"]);
    for e in entries {
        let Some(s) = e.summary() else { continue };
        let _ = write!(out, "| {} | {} |", e.name, e.runs[0].input_counts.faces);
        for st in &s.stages {
            let reached = st.seconds > 0.0 || st.peak_bytes.is_some();
            let _ = write!(
                out,
                " {} |",
                if reached {
                    seconds(st.seconds)
                } else {
                    "–".into()
                }
            );
        }
        let _ = writeln!(
            out,
            " **{}** ({}–{}) |",
            seconds(s.total_seconds),
            seconds(s.total_range[0]),
            seconds(s.total_range[1])
        );
    }
    out + "\nA run that finds no model stops in the stage that fails: later stages show –.\n\n"
}

fn memory(entries: &[Entry]) -> String {
    let mut out = String::from("## Peak memory per stage (median, MB)\n\n");
    let tail = [
        "process peak",
        "peak / input file",
        "(peak − start) / input file",
    ];
    out += &stage_header(&["mesh", "at start"], &tail);
    for e in entries {
        let Some(s) = e.summary() else { continue };
        let _ = write!(out, "| {} | {} |", e.name, megabytes(s.start_bytes));
        for st in &s.stages {
            let _ = write!(out, " {} |", megabytes(st.peak_bytes));
        }
        let input = e.runs[0].input_bytes as f64;
        let ratio =
            |b: Option<u64>| b.map_or("n/a".into(), |b| format!("{:.1}×", b as f64 / input));
        let above = s
            .peak_bytes
            .zip(s.start_bytes)
            .map(|(p, s)| p.saturating_sub(s));
        let _ = writeln!(
            out,
            " **{}** | {} | {} |",
            megabytes(s.peak_bytes),
            ratio(s.peak_bytes),
            ratio(above)
        );
    }
    out + "\n\"At start\" is the process's resident memory before it reads the mesh (code and libraries).\n\n"
}

pub(super) fn distance(d: &Distances) -> String {
    let pct = |x: f64| 100.0 * x / d.diagonal;
    format!(
        "{:.3} ({:.2} %) | {:.3} ({:.2} %)",
        d.mean,
        pct(d.mean),
        d.hausdorff,
        pct(d.hausdorff)
    )
}

fn accuracy(entries: &[Entry]) -> String {
    let mut out = String::from(
        "## Accuracy against the input\n\nSymmetric distances between the input and each result, in model units \
         (% of the bounding-box diagonal).\n\n\
         | mesh | model triangles | model mean | model max | QEM triangles | QEM mean | QEM max |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let with_accuracy = entries
        .iter()
        .filter_map(|e| Some((e, e.accuracy.as_ref()?)));
    for (e, a) in with_accuracy.clone() {
        let Outcome::Model(m) = &e.runs[0].outcome else {
            continue;
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            e.name,
            m.triangles.faces,
            distance(&a.model),
            a.qem_triangles,
            distance(&a.qem)
        );
    }
    out += "\n## Accuracy against the ground truth (generator buildings)\n\n\
            Symmetric distances between the true model and the noisy input, the model, and QEM's result.\n\n\
            | mesh | input mean | input max | model mean | model max | QEM mean | QEM max |\n\
            |---|---|---|---|---|---|---|\n";
    for (e, a) in with_accuracy {
        let Some(t) = &a.truth else { continue };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} |",
            e.name,
            distance(&t.input),
            distance(&t.model),
            distance(&t.qem)
        );
    }
    out + "\n"
}

/// `F log F`, the growth the stages should not exceed.
fn f_log_f(faces: usize) -> f64 {
    let f = faces.max(2) as f64;
    f * f.log2()
}

fn scaling_tables(scaling: &[Entry]) -> String {
    let mut out = String::from("## Scaling\n\n");
    out += &times(scaling, "Time per stage, generated meshes").replacen("## ", "### ", 1);
    out += &memory(scaling).replacen("## ", "### ", 1);
    out += "### Growth against F log F\n\nEach entry is (t / t₀) / (F log F / F₀ log F₀) against the smallest mesh: \
            at most about 1 means the stage grows no faster than F log F. Stages that take \
            under a millisecond at the smallest size are dominated by noise there.\n\n";
    out += &stage_header(&["mesh", "F"], &["total", "peak memory / F (bytes)"]);
    let summaries: Vec<(usize, Summary)> = scaling
        .iter()
        .filter_map(|e| Some((e.runs[0].input_counts.faces, e.summary()?)))
        .collect();
    let Some((f0, s0)) = summaries.first().cloned() else {
        return out;
    };
    for (e, (f, s)) in scaling.iter().zip(&summaries) {
        let scale = f_log_f(*f) / f_log_f(f0);
        let _ = write!(out, "| {} | {f} |", e.name);
        for (st, st0) in s.stages.iter().zip(&s0.stages) {
            let _ = write!(out, " {:.2} |", st.seconds / st0.seconds / scale);
        }
        let per_face = s
            .peak_bytes
            .map_or("n/a".into(), |p| format!("{:.0}", p as f64 / *f as f64));
        let _ = writeln!(
            out,
            " {:.2} | {per_face} |",
            s.total_seconds / s0.total_seconds / scale
        );
    }
    out + "\n"
}

fn targets(entries: &[Entry], scaling: &[Entry]) -> String {
    let mut out = String::from("## Targets (issue 8)\n\n");
    let (name, limit) = TIME_TARGET;
    match entries
        .iter()
        .find(|e| e.name == name)
        .and_then(Entry::summary)
    {
        Some(s) => {
            let verdict = if s.total_seconds < limit {
                "met"
            } else {
                "not met"
            };
            let selection = s.stages[5].seconds;
            let _ = writeln!(
                out,
                "- Whole pipeline on {name} under {limit} s: **{verdict}** (median {}; \
                 of which selection {}, everything else {}).",
                seconds(s.total_seconds),
                seconds(selection),
                seconds(s.total_seconds - selection)
            );
        }
        None => {
            let _ = writeln!(
                out,
                "- Whole pipeline on {name}: not measured (the mesh was not found)."
            );
        }
    }
    let all = entries.iter().chain(scaling);
    let ratios: Vec<(String, f64)> = all
        .filter_map(|e| {
            let p = e.summary()?.peak_bytes?;
            Some((e.name.clone(), p as f64 / e.runs[0].input_bytes as f64))
        })
        .collect();
    if let Some((worst, ratio)) = ratios.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
        let verdict = if *ratio < MEMORY_TARGET {
            "met"
        } else {
            "not met"
        };
        let over: Vec<&str> = ratios
            .iter()
            .filter(|(_, r)| *r >= MEMORY_TARGET)
            .map(|(n, _)| n.as_str())
            .collect();
        let _ = writeln!(
            out,
            "- Peak memory under {MEMORY_TARGET}× the input file: **{verdict}**: under it for {} of {} meshes \
             (largest ratio {ratio:.1}×, {worst}){}.",
            ratios.len() - over.len(),
            ratios.len(),
            if over.is_empty() {
                String::new()
            } else {
                format!("; over: {}", over.join(", "))
            }
        );
    }
    out += &growth_verdict(scaling);
    out
}

fn growth_verdict(scaling: &[Entry]) -> String {
    let summaries: Vec<(usize, Summary)> = scaling
        .iter()
        .filter_map(|e| Some((e.runs[0].input_counts.faces, e.summary()?)))
        .collect();
    let (Some((f0, s0)), Some((f1, s1))) = (summaries.first(), summaries.last()) else {
        return String::new();
    };
    if f1 <= f0 {
        return String::new();
    }
    let ratio = s1.total_seconds / s0.total_seconds / (f_log_f(*f1) / f_log_f(*f0));
    let verdict = if ratio <= 1.0 { "met" } else { "not met" };
    format!(
        "- Cost growing no faster than F log F: **{verdict}** from {f0} to {f1} faces \
         (total time grew {:.1}×, F log F {:.1}×; ratio {ratio:.2}).\n",
        s1.total_seconds / s0.total_seconds,
        f_log_f(*f1) / f_log_f(*f0)
    )
}
