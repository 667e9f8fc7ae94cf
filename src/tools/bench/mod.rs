//! Measuring the whole pipeline: per-stage time and peak memory, output
//! size, and accuracy against the input (and the ground truth, for
//! generator buildings) beside QEM at an equal triangle count.
//!
//! `structura bench` runs [`run::run`] in a fresh process per run (so that
//! peak memory is one mesh's), takes medians with [`Summary::of`], measures
//! [`Accuracy`] once (distances are deterministic for a seed) and writes
//! `docs/results.md` with [`results::markdown`].

pub mod lod2;
pub mod memory;
mod planes;
pub mod results;
pub mod run;
pub mod selection;
pub mod throughput;

use serde::Serialize;

use crate::mesh::TriangleMesh;
use crate::tools::metrics::{Distances, distances};
pub use run::{ModelSummary, Outcome, Run, STAGES, StageRun, Vef};

/// The median of `values` (the mean of the middle two for an even count); None when empty.
pub fn median(values: &[f64]) -> Option<f64> {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(sorted[n / 2]),
        _ => Some((sorted[n / 2 - 1] + sorted[n / 2]) / 2.0),
    }
}

fn median_bytes(values: impl Iterator<Item = Option<u64>>) -> Option<u64> {
    let values: Option<Vec<f64>> = values.map(|v| v.map(|b| b as f64)).collect();
    median(&values?).map(|m| m.round() as u64)
}

/// Medians over the runs of one mesh.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// How many runs.
    pub runs: usize,
    /// Each of [`STAGES`]: median seconds and median peak bytes.
    pub stages: Vec<StageRun>,
    /// Median of reading plus the pipeline, in seconds.
    pub total_seconds: f64,
    /// Smallest and largest total, in seconds.
    pub total_range: [f64; 2],
    /// Median of the runs' peak resident memory, in bytes.
    pub peak_bytes: Option<u64>,
    /// Median of the runs' resident memory before reading, in bytes.
    pub start_bytes: Option<u64>,
}

impl Summary {
    /// The medians of `runs`; None when there are none.
    pub fn of(runs: &[Run]) -> Option<Summary> {
        let totals: Vec<f64> = runs.iter().map(|r| r.total_seconds).collect();
        let stages = (0..STAGES.len())
            .map(|i| {
                let seconds: Vec<f64> = runs.iter().map(|r| r.stages[i].seconds).collect();
                Some(StageRun {
                    seconds: median(&seconds)?,
                    peak_bytes: median_bytes(runs.iter().map(|r| r.stages[i].peak_bytes)),
                })
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Summary {
            runs: runs.len(),
            stages,
            total_seconds: median(&totals)?,
            total_range: [
                totals.iter().copied().fold(f64::INFINITY, f64::min),
                totals.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ],
            peak_bytes: median_bytes(runs.iter().map(|r| r.peak_bytes)),
            start_bytes: median_bytes(runs.iter().map(|r| r.start_bytes)),
        })
    }
}

/// Distances of a model and of QEM at the model's triangle count.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Accuracy {
    /// The model against the input.
    pub model: Distances,
    /// QEM's triangles (meshoptimizer may stop above the target).
    pub qem_triangles: usize,
    /// QEM's result against the input.
    pub qem: Distances,
    /// Against the ground truth, for generator buildings.
    pub truth: Option<TruthDistances>,
}

/// Distances to the true model of a generator building.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TruthDistances {
    /// The dense (perturbed) input.
    pub input: Distances,
    /// The model.
    pub model: Distances,
    /// QEM's result.
    pub qem: Distances,
}

/// Measures a model's accuracy: symmetric sampled distances (MeshLab's
/// convention, [`distances`] with `seed`) to the input and, when given, to
/// the true model, beside QEM ([`crate::tools::baseline::qem`]) reduced to the
/// model's triangle count.
pub fn accuracy(
    input: &TriangleMesh,
    model: &TriangleMesh,
    truth: Option<&TriangleMesh>,
    seed: u64,
) -> Accuracy {
    let qem = crate::tools::baseline::qem(input, model.triangles.len());
    let against = |reference: &TriangleMesh, m: &TriangleMesh| distances(reference, m, None, seed);
    Accuracy {
        model: against(input, model),
        qem_triangles: qem.triangles.len(),
        qem: against(input, &qem),
        truth: truth.map(|t| TruthDistances {
            input: against(t, input),
            model: against(t, model),
            qem: against(t, &qem),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(&[]), None);
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median_bytes([Some(5), None].into_iter()), None);
        assert_eq!(
            median_bytes([Some(5), Some(1), Some(9)].into_iter()),
            Some(5)
        );
    }

    fn run_with(total: f64, peak: u64) -> Run {
        let stage = StageRun {
            seconds: total / 7.0,
            peak_bytes: Some(peak),
        };
        Run {
            input: "x.off".into(),
            input_bytes: 1,
            input_counts: Vef::default(),
            stages: vec![stage; STAGES.len()],
            total_seconds: total,
            start_bytes: Some(1),
            peak_bytes: Some(peak),
            outcome: Outcome::NoModel("none".into()),
        }
    }

    #[test]
    fn a_summary_takes_medians_per_stage() {
        let runs = [run_with(7.0, 10), run_with(70.0, 30), run_with(14.0, 20)];
        let s = Summary::of(&runs).unwrap();
        assert_eq!(s.runs, 3);
        assert_eq!(s.total_seconds, 14.0);
        assert_eq!(s.total_range, [7.0, 70.0]);
        assert_eq!(s.peak_bytes, Some(20));
        assert!(
            s.stages
                .iter()
                .all(|st| st.seconds == 2.0 && st.peak_bytes == Some(20))
        );
        assert_eq!(Summary::of(&[]), None);
    }
}
