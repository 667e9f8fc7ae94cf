//! The plane-count section of `docs/results.md`: the real meshes at several
//! importance levels and the district series — planes, candidates, the
//! binary program, per-stage times, memory, optimality, accuracy — with
//! the growth of each stage against P log P and the targets of issue 16.

use std::fmt::Write;

use super::results::{Entry, distance, megabytes, seconds};
use super::{ModelSummary, Outcome, STAGES, Summary};
use crate::pipeline::params::Params;

/// The district series' targets: whole run and peak memory at its largest count.
const DISTRICT_TARGET: (f64, f64) = (20.0, 1e9);

fn model(e: &Entry) -> Option<&ModelSummary> {
    match &e.runs[0].outcome {
        Outcome::Model(m) => Some(m),
        Outcome::NoModel(_) => None,
    }
}

fn importance(e: &Entry) -> f64 {
    e.importance.unwrap_or(Params::default().importance)
}

/// The mesh an entry measures, without its importance.
fn mesh(e: &Entry) -> &str {
    e.name.split(" @ ").next().unwrap_or(&e.name)
}

/// Whose selection a model is, and whether it is proven optimal (or its gap).
fn selection_verdict(m: &ModelSummary) -> String {
    let by = m.answer.map_or("–".into(), |a| a.to_string());
    match (m.optimal, m.gap > 0.0) {
        (true, _) => format!("{by}, optimal"),
        (false, true) => format!("{by}, gap {:.2e}", m.gap),
        (false, false) => by,
    }
}

/// The run of the same mesh at the default importance, when measured.
fn default_run<'a>(planes: &'a [Entry], e: &Entry) -> Option<&'a Entry> {
    let default = Params::default().importance;
    planes
        .iter()
        .find(|d| mesh(d) == mesh(e) && (importance(d) - default).abs() < 1e-12)
}

/// The section's tables.
pub(super) fn tables(planes: &[Entry]) -> String {
    let mut out = String::from(
        "## Plane-count scaling\n\nThe real meshes at several importance levels (the least area of a \
         plane's regions, as a share of the building's surface) and districts of N generated houses. \
         × default: the whole run against the same mesh's at the default importance, measured beside it.\n\n\
         | mesh | importance | planes | candidates | variables | parts | analysis | scaffold | coverage | selection | assembly | total | × default | peak MB | selection | triangles |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for e in planes {
        let Some(s) = e.summary() else { continue };
        let _ = write!(out, "| {} | {} |", mesh(e), importance(e));
        match model(e) {
            Some(m) => {
                let _ = write!(
                    out,
                    " {} | {} | {} | {} |",
                    m.planes, m.candidates, m.variables, m.parts
                );
            }
            None => out += " – | – | – | – |",
        }
        for stage in ["analysis", "scaffold", "coverage", "selection", "assembly"] {
            let i = STAGES.iter().position(|s| *s == stage).expect("a stage");
            let _ = write!(out, " {} |", seconds(s.stages[i].seconds));
        }
        let ratio = default_run(planes, e)
            .and_then(Entry::summary)
            .map_or("–".into(), |d| {
                format!("{:.1}×", s.total_seconds / d.total_seconds)
            });
        let verdict = model(e).map_or_else(|| "no model".into(), selection_verdict);
        let _ = writeln!(
            out,
            " **{}** | {ratio} | {} | {verdict} | {} |",
            seconds(s.total_seconds),
            megabytes(s.peak_bytes),
            model(e).map_or("–".into(), |m| m.triangles.faces.to_string()),
        );
    }
    out += &detail(planes);
    out += &growth(planes);
    out += &default_choice(planes);
    out
}

/// Why the default importance is what it is, from the figures: each real
/// mesh at the default against the next level measured below it.
fn default_choice(planes: &[Entry]) -> String {
    const LOWER: f64 = 0.005;
    let default = Params::default().importance;
    let mut out = format!(
        "\n### The default importance\n\nThe default stays at the thesis' {default}. Measured here, \
         the default against {LOWER}:\n\n"
    );
    let at = |e: &Entry, level: f64| {
        planes
            .iter()
            .find(|d| mesh(d) == mesh(e) && (importance(d) - level).abs() < 1e-12)
    };
    for e in planes
        .iter()
        .filter(|e| (importance(e) - default).abs() < 1e-12)
    {
        let Some(d) = at(e, LOWER) else { continue };
        let (Some(a), Some(b), Some(sa), Some(sb)) =
            (&e.accuracy, &d.accuracy, e.summary(), d.summary())
        else {
            continue;
        };
        let (Some(ma), Some(mb)) = (model(e), model(d)) else {
            continue;
        };
        let _ = writeln!(
            out,
            "- {}: {} → {} triangles, mean distance to the input {:.3} → {:.3}, whole run {} → {} ({:.1}×).",
            mesh(e),
            ma.triangles.faces,
            mb.triangles.faces,
            a.model.mean,
            b.model.mean,
            seconds(sa.total_seconds),
            seconds(sb.total_seconds),
            sb.total_seconds / sa.total_seconds
        );
    }
    out + "\nA lower level adds roof parts and annexes (on the generator's l-hip and t-hip, hip ends of \
           about 0.7 % of the area). Selection no longer holds it back (the cell labelling answers in \
           milliseconds where CBC took seconds: section \"Selection\"), but finer is not always closer \
           to the input, as the figures above show, and noise becomes planes on small meshes \
           (docs/benchmarks.md, \"Default importance\"). Ask for detail with `--importance 0.005` or \
           `0.002`.\n\n"
}

/// Triangles against distance, beside QEM at the same count: the detail curves.
fn detail(planes: &[Entry]) -> String {
    let mut out = String::from(
        "\n### Detail against accuracy\n\nSymmetric distances to the input (and, for districts, to the \
         true model), in model units (% of the diagonal), beside QEM at the model's triangle count.\n\n\
         | mesh | importance | triangles | mean | Hausdorff | QEM triangles | QEM mean | QEM Hausdorff | truth: mean | truth: Hausdorff |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for e in planes {
        let (Some(m), Some(a)) = (model(e), &e.accuracy) else {
            continue;
        };
        let truth = a
            .truth
            .as_ref()
            .map_or("– | –".into(), |t| distance(&t.model));
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {truth} |",
            mesh(e),
            importance(e),
            m.triangles.faces,
            distance(&a.model),
            a.qem_triangles,
            distance(&a.qem)
        );
    }
    out
}

/// `P log P` for `p` planes.
fn p_log_p(p: usize) -> f64 {
    let p = p.max(2) as f64;
    p * p.log2()
}

fn districts(planes: &[Entry]) -> Vec<(&Entry, usize, Summary)> {
    planes
        .iter()
        .filter(|e| e.name.starts_with("district-"))
        .filter_map(|e| Some((e, model(e)?.planes, e.summary()?)))
        .collect()
}

/// Each district stage's growth against `P log P`, from the smallest.
fn growth(planes: &[Entry]) -> String {
    let series = districts(planes);
    let Some((_, p0, s0)) = series.first() else {
        return String::new();
    };
    let mut out = String::from(
        "\n### Growth against P log P (districts)\n\nEach entry is (t / t₀) / (P log P / P₀ log P₀) \
         against the smallest district, P its planes: at most about 1 means the stage grows no faster \
         than P log P. A district of one house takes milliseconds per stage, so its figures are noisy.\n\n\
         | mesh | planes | analysis | scaffold | coverage | selection | assembly | total |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for (e, p, s) in &series {
        let scale = p_log_p(*p) / p_log_p(*p0);
        let _ = write!(out, "| {} | {p} |", e.name);
        for stage in ["analysis", "scaffold", "coverage", "selection", "assembly"] {
            let i = STAGES.iter().position(|s| *s == stage).expect("a stage");
            let _ = write!(
                out,
                " {:.2} |",
                s.stages[i].seconds / s0.stages[i].seconds / scale
            );
        }
        let _ = writeln!(out, " {:.2} |", s.total_seconds / s0.total_seconds / scale);
    }
    out + "\n"
}

/// The district target of issue 16 that these figures decide. (Its
/// target for importance 0.002 against the default run was replaced by
/// the selection section's, on the owner's decision in issue 32.)
pub(super) fn targets(planes: &[Entry]) -> String {
    let mut out = String::new();
    let series = districts(planes);
    if let Some((e, p, s)) = series.last() {
        let (seconds_limit, bytes_limit) = DISTRICT_TARGET;
        let m = model(e).expect("a district with a model");
        let memory = s.peak_bytes.map_or(f64::INFINITY, |b| b as f64);
        // A model here is certified ([`Outcome::Model`]); whether CBC
        // proved it optimal is the selection's business (auto keeps the
        // labelling on large parts without proof), shown, not required.
        let met = s.total_seconds <= seconds_limit && memory <= bytes_limit;
        let _ = writeln!(
            out,
            "- {} ({p} planes): {} component(s), certified, whole run {} (target {seconds_limit} s), \
             peak {} MB (target {:.0} MB); selection {}: **{}**.",
            e.name,
            m.components,
            seconds(s.total_seconds),
            megabytes(s.peak_bytes),
            bytes_limit / 1e6,
            selection_verdict(m),
            if met { "met" } else { "not met" }
        );
    }
    out
}
