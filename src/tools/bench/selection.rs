//! The selection section of `docs/results.md`: each input through
//! [`crate::pipeline::simplify::simplify`] three times, once per
//! [`SelectionMethod`] — the cell labelling alone, the binary program
//! (started from the labelling, within the run's budget) and auto (the
//! default) — with the program's size, each method's selection time and
//! the rest of its run, energy, optimality, mean distance to the input
//! and triangles; and the targets of the selection issue, checked against
//! the figures.

use std::fmt::Write;
use std::time::Duration;

use crate::mesh::TriangleMesh;
use crate::pipeline::params::Params;
use crate::pipeline::simplify::simplify;
use crate::selection::{Answer, SelectionMethod};

/// The section's title; [`super::throughput::replace_titled`] finds it by this.
pub const TITLE: &str = "## Selection: the cut, the program and auto";

/// The methods, in the table's order.
pub const METHODS: [SelectionMethod; 3] = [
    SelectionMethod::Cut,
    SelectionMethod::Program,
    SelectionMethod::Auto,
];

/// Within this share of the program's mean distance, auto's model counts
/// as close as the program's (where the program proves its optimum).
const DISTANCE_MARGIN: f64 = 0.02;

/// The importance levels whose selection must not take longer than the
/// rest of the run.
const FINE: [f64; 2] = [0.002, 0.001];

/// One method's run.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Variables of the program.
    pub variables: usize,
    /// Its independent parts.
    pub parts: usize,
    /// Variables of its largest part.
    pub largest_part: usize,
    /// Seconds of selection (the labelling and the program).
    pub selection: f64,
    /// Seconds of the other stages (analysis, scaffold, arrangement,
    /// coverage, assembly and certificate).
    pub rest: f64,
    /// The energy of the model's selection.
    pub energy: f64,
    /// Whether every part's selection is proven optimal.
    pub optimal: bool,
    /// Whose answer the model is.
    pub answer: Answer,
    /// Whether the model is certified.
    pub certified: bool,
    /// The model's triangles.
    pub triangles: usize,
    /// Symmetric mean distance between the model and the input.
    pub mean: f64,
}

/// One input at one importance, by each method of [`METHODS`].
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The input's name.
    pub name: String,
    /// Which set it belongs to (real meshes, districts, LoD2).
    pub set: &'static str,
    /// The importance.
    pub importance: f64,
    /// Each method's run, or why it gave no model.
    pub runs: [Result<Measured, String>; 3],
}

impl Row {
    fn run(&self, method: SelectionMethod) -> Option<&Measured> {
        let k = METHODS.iter().position(|m| *m == method)?;
        self.runs[k].as_ref().ok()
    }
}

/// Runs `mesh` by every method of [`METHODS`] with `params` (its method replaced).
pub fn measure(name: &str, set: &'static str, mesh: &TriangleMesh, params: &Params) -> Row {
    let runs = METHODS.map(|method| {
        let mut p = params.clone();
        p.selection.method = method;
        run(mesh, &p)
    });
    Row {
        name: name.to_string(),
        set,
        importance: params.importance,
        runs,
    }
}

fn run(mesh: &TriangleMesh, params: &Params) -> Result<Measured, String> {
    let s = simplify(mesh, params).map_err(|e| e.to_string())?;
    let t = &s.times;
    let rest: Duration = t.analysis + t.scaffold + t.arrangement + t.coverage + t.assembly;
    let parts = &s.selection.parts;
    let d = crate::tools::metrics::distances(mesh, &s.mesh, None, 1);
    Ok(Measured {
        variables: s.program_size.0,
        parts: parts.len(),
        largest_part: parts.iter().map(|p| p.variables).max().unwrap_or(0),
        selection: t.selection.as_secs_f64(),
        rest: rest.as_secs_f64(),
        energy: s.selection.energy,
        optimal: s.selection.optimal,
        answer: s.selection.answer,
        certified: s.certificate.is_valid(),
        triangles: s.mesh.triangles.len(),
        mean: d.mean,
    })
}

/// Seconds, as the tables write them.
fn seconds(s: f64) -> String {
    match s < 1.0 {
        true => format!("{:.1} ms", s * 1e3),
        false => format!("{s:.2} s"),
    }
}

/// A method's cells of the table: selection time, energy, mean, triangles.
fn cells(run: Option<&Measured>, with_optimal: bool) -> String {
    match run {
        None => "no model | – | – | –".into(),
        Some(m) => format!(
            "{} | {:.6}{} | {:.4} | {}",
            seconds(m.selection),
            m.energy,
            if with_optimal && m.optimal {
                " (opt.)"
            } else {
                ""
            },
            m.mean,
            m.triangles
        ),
    }
}

/// The section: the table, the batch figures when given, and the targets.
pub fn section(rows: &[Row], batch: Option<&str>, measured: &str, how: &str) -> String {
    let mut out = format!(
        "{TITLE}\n\nMeasured {measured} by `structura bench --only-selection`, {how}. Each input \
         runs three times, with `--selection cut` (the cell labelling alone), `program` (CBC on \
         every part within the run's budget, started from the labelling) and `auto` (the \
         default: the labelling, then CBC on each part of at most {} variables, kept where its \
         energy is lower). Selection is the labelling and the program; rest is every other stage \
         of the same run. Energy is the program's objective of the model's selection; mean is \
         the symmetric mean distance to the input (model units); opt. marks a proven optimum. \
         Δ mean is auto's mean against the program's.\n\n\
         | input | importance | variables (largest part) | cut: selection | energy | mean | triangles | \
         program: selection | energy | mean | triangles | auto: selection | rest | answer | mean | \
         triangles | Δ mean |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        Params::default().selection.program_variables
    );
    for r in rows {
        let any = r.runs.iter().find_map(|m| m.as_ref().ok());
        let size = any.map_or("–".into(), |m| {
            format!("{} ({})", m.variables, m.largest_part)
        });
        let auto = r.run(SelectionMethod::Auto);
        let program = r.run(SelectionMethod::Program);
        let delta = match (auto, program) {
            (Some(a), Some(p)) => format!("{:+.1} %", 100.0 * (a.mean / p.mean - 1.0)),
            _ => "–".into(),
        };
        let auto_cells = match auto {
            None => "no model | – | – | – | –".into(),
            Some(a) => format!(
                "{} | {} | {}{} | {:.4} | {}",
                seconds(a.selection),
                seconds(a.rest),
                a.answer,
                if a.optimal { " (opt.)" } else { "" },
                a.mean,
                a.triangles
            ),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {size} | {} | {} | {auto_cells} | {delta} |",
            r.name,
            r.importance,
            cells(r.run(SelectionMethod::Cut), false),
            cells(program, true),
        );
    }
    if let Some(batch) = batch {
        out += "\n";
        out += batch;
    }
    out += "\n### Targets\n\n";
    out += &targets(rows);
    out
}

/// The selection issue's targets that these figures decide.
fn targets(rows: &[Row]) -> String {
    let mut out = String::new();
    let fine: Vec<&Row> = rows
        .iter()
        .filter(|r| r.set == "real" && FINE.iter().any(|l| (l - r.importance).abs() < 1e-12))
        .collect();
    let fast = |r: &Row| {
        r.run(SelectionMethod::Auto)
            .is_some_and(|a| a.certified && a.selection <= a.rest)
    };
    let _ = writeln!(
        out,
        "- Real meshes at importance 0.002 and 0.001, auto: certified with selection no longer \
         than the rest of the run on {} of {}: **{}**.",
        fine.iter().filter(|r| fast(r)).count(),
        fine.len(),
        met(fine.iter().all(|r| fast(r)))
    );
    let proven: Vec<&Row> = rows
        .iter()
        .filter(|r| r.run(SelectionMethod::Program).is_some_and(|p| p.optimal))
        .collect();
    let close = |r: &Row| match (
        r.run(SelectionMethod::Auto),
        r.run(SelectionMethod::Program),
    ) {
        (Some(a), Some(p)) => a.mean <= (1.0 + DISTANCE_MARGIN) * p.mean,
        _ => false,
    };
    let far: Vec<String> = proven
        .iter()
        .filter(|r| !close(r))
        .map(|r| format!("{} at {}", r.name, r.importance))
        .collect();
    let _ = writeln!(
        out,
        "- Where the program proves its optimum, auto's mean distance to the input within {} % \
         of the program's (or closer): {} of {}{}: **{}**.",
        DISTANCE_MARGIN * 100.0,
        proven.len() - far.len(),
        proven.len(),
        match far.is_empty() {
            true => String::new(),
            false => format!(" (not: {})", far.join(", ")),
        },
        met(far.is_empty())
    );
    let lod2: Vec<&Row> = rows.iter().filter(|r| r.set == "lod2").collect();
    if !lod2.is_empty() {
        let _ = writeln!(
            out,
            "- LoD2 round trip at σ 0.05, importance 0.002, auto: certified with selection no \
             longer than the rest of the run on {} of {} buildings: **{}**.",
            lod2.iter().filter(|r| fast(r)).count(),
            lod2.len(),
            met(lod2.iter().all(|r| fast(r)))
        );
    }
    out
}

fn met(yes: bool) -> &'static str {
    match yes {
        true => "met",
        false => "not met",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(selection: f64, rest: f64, mean: f64, optimal: bool) -> Measured {
        Measured {
            variables: 100,
            parts: 1,
            largest_part: 100,
            selection,
            rest,
            energy: 0.1,
            optimal,
            answer: Answer::Cut,
            certified: true,
            triangles: 12,
            mean,
        }
    }

    fn row(set: &'static str, importance: f64, auto: Measured, program: Measured) -> Row {
        Row {
            name: "m".into(),
            set,
            importance,
            runs: [Ok(auto.clone()), Ok(program), Ok(auto)],
        }
    }

    #[test]
    fn the_targets_are_met_only_by_what_meets_them() {
        let fast_close = row(
            "real",
            0.002,
            measured(0.1, 0.2, 1.01, false),
            measured(3.0, 0.2, 1.0, true),
        );
        let text = targets(std::slice::from_ref(&fast_close));
        assert_eq!(text.matches("**met**").count(), 2, "{text}");
        // Slower than the rest of the run at a fine level.
        let slow = row(
            "real",
            0.001,
            measured(0.3, 0.2, 1.0, false),
            measured(3.0, 0.2, 1.0, true),
        );
        let text = targets(&[fast_close.clone(), slow]);
        assert!(text.contains("on 1 of 2: **not met**"), "{text}");
        // Farther than 2 % from a proven optimum.
        let far = row(
            "real",
            0.01,
            measured(0.3, 0.2, 1.03, false),
            measured(3.0, 0.2, 1.0, true),
        );
        let text = targets(&[fast_close, far]);
        assert!(
            text.contains("1 of 2 (not: m at 0.01): **not met**"),
            "{text}"
        );
    }
}
