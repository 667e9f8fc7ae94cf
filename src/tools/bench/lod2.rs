//! The LoD2 round-trip section of `docs/results.md`: every building of the
//! shared LoD2 files that converts ([`crate::synth::read_cityjson`], with
//! its repairs), meshed densely without noise and with σ = 0.05
//! ([`crate::synth::synthesize`]), through [`crate::pipeline::simplify::simplify`] at
//! default parameters, against its true model.
//!
//! A true plane of at least 1 % of the area is *recovered* when a model
//! plane (the added ground plane aside) lies on it: its normal within
//! max(3°, 1.5 × the oracle angle) of the true normal, where the oracle is
//! the least-squares plane of the true patch's vertices in the noisy mesh
//! (the best any fit can do), and the centroid of its polygons' corners
//! within max(2σ, 1 % of the edge length) of the true plane.

use std::fmt::Write;
use std::path::Path;
use std::time::Instant;

use crate::analysis::pca::Moments;
use crate::geometry::vector::dot;
use crate::mesh::{FaceId, Point3};
use crate::pipeline::params::Params;
use crate::pipeline::simplify::{Simplified, simplify};
use crate::synth::{PolygonalModel, Source, SynthParams, Synthetic, synthesize};

/// The section's title; [`super::throughput::replace_titled`] finds it by this.
pub const TITLE: &str = "## LoD2 round trip";

/// The noise levels of the section (σ, metres).
pub const NOISES: [f64; 2] = [0.0, 0.05];

/// A true plane is counted when it has at least this share of the area.
const LEAST_SHARE: f64 = 0.01;

/// One building at one noise level.
#[derive(Clone, Debug, PartialEq)]
pub struct RoundTrip {
    /// The file's name.
    pub file: String,
    /// The building's id.
    pub id: String,
    /// σ of the noise.
    pub noise: f64,
    /// What the round trip gave, or why it gave no model.
    pub outcome: Result<Measured, String>,
}

/// The figures of one round trip that gave a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// True planes of at least 1 % of the area.
    pub true_planes: usize,
    /// Those recovered (see the module documentation).
    pub recovered: usize,
    /// The largest share of the area among the true planes missed.
    pub largest_missed: f64,
    /// The model's planes (the added ground plane included).
    pub model_planes: usize,
    /// Symmetric Hausdorff distance between the model and the true model.
    pub hausdorff: f64,
    /// Symmetric mean distance.
    pub mean: f64,
    /// Diagonal of their common bounding box.
    pub diagonal: f64,
    /// The model's volume over the true model's, minus one.
    pub volume_change: f64,
    /// The model is certified (watertight, 2-manifold, outward, no self-intersection).
    pub certified: bool,
    /// Seconds of `simplify` (meshing and measuring left out).
    pub seconds: f64,
    /// Where the Hausdorff distance is attained.
    pub farthest: Farthest,
}

/// Where a round trip's Hausdorff distance is attained: what the model
/// lost or what it added.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Farthest {
    /// On the true model, on a true plane of this share of the area (a
    /// feature the model lost; a small share names a small feature).
    TruePlane(f64),
    /// On the model (something the model adds).
    Model,
}

impl Measured {
    /// Every counted true plane was recovered.
    pub fn all_recovered(&self) -> bool {
        self.recovered == self.true_planes
    }

    /// The Hausdorff distance is within the acceptance bound of issue 19:
    /// 5σ + 1 % of the diagonal.
    pub fn within_bound(&self, noise: f64) -> bool {
        self.hausdorff <= 5.0 * noise + 0.01 * self.diagonal
    }
}

/// The round trip of one building's true model at noise `noise`, simplified with `params`.
pub fn round_trip(
    file: &Path,
    id: &str,
    model: &PolygonalModel,
    noise: f64,
    params: &Params,
) -> RoundTrip {
    let name = file.file_name().map_or_else(
        || file.display().to_string(),
        |n| n.to_string_lossy().into(),
    );
    let outcome = measure(file, id, model, noise, params);
    RoundTrip {
        file: name,
        id: id.to_string(),
        noise,
        outcome,
    }
}

/// The dense mesh of the section: `model` (building `id` of `file`)
/// meshed at the default edge length with noise `noise`, seed 1.
///
/// # Errors
/// The generator's, as a message.
pub fn noisy(
    file: &Path,
    id: &str,
    model: &PolygonalModel,
    noise: f64,
) -> Result<Synthetic, String> {
    let synth = SynthParams {
        noise,
        seed: 1,
        ..SynthParams::default()
    };
    let source = Source::CityJson {
        file: file.display().to_string(),
        id: id.to_string(),
        repairs: Default::default(),
    };
    synthesize(model, source, &synth).map_err(|e| e.to_string())
}

fn measure(
    file: &Path,
    id: &str,
    model: &PolygonalModel,
    noise: f64,
    params: &Params,
) -> Result<Measured, String> {
    let synth = SynthParams::default();
    let house = noisy(file, id, model, noise)?;
    let start = Instant::now();
    let result = simplify(&house.mesh, params).map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    let truth = crate::synth::triangulate(&house.model)
        .map_err(|e| format!("the true model's own triangulation: {e}"))?;
    let d = crate::tools::metrics::distances(&truth, &result.mesh, None, 1);
    let shares = plane_shares(&house);
    let farthest = if d.a_to_b.max >= d.b_to_a.max {
        Farthest::TruePlane(share_at(&house, &shares, d.a_to_b.farthest))
    } else {
        Farthest::Model
    };
    let tolerance = (2.0 * noise).max(0.01 * synth.edge_length);
    let (true_planes, recovered, largest_missed) =
        recovered_planes(&house, &shares, &result, tolerance);
    let volume = result.certificate.report.volume.unwrap_or(f64::NAN);
    Ok(Measured {
        true_planes,
        recovered,
        largest_missed,
        model_planes: result
            .assembled
            .polygons
            .iter()
            .map(|p| p.plane.index())
            .collect::<std::collections::BTreeSet<_>>()
            .len(),
        hausdorff: d.hausdorff,
        mean: d.mean,
        diagonal: d.diagonal,
        volume_change: volume / house.model.volume() - 1.0,
        certified: result.certificate.is_valid(),
        seconds,
        farthest,
    })
}

/// Each true plane's share of the area of `house`'s dense mesh.
pub fn plane_shares(house: &Synthetic) -> Vec<f64> {
    let mut area = vec![0.0; house.model.planes.len()];
    for (t, plane) in house.triangle_planes.iter().enumerate() {
        area[plane.index()] += house.mesh.face_area(FaceId(t as u32));
    }
    let total: f64 = area.iter().sum();
    area.iter().map(|a| a / total).collect()
}

/// The area share (of `shares`, each true plane's) of the true plane of
/// the dense triangle nearest `p`.
fn share_at(house: &Synthetic, shares: &[f64], p: Point3) -> f64 {
    let nearest = (0..house.mesh.triangles.len())
        .map(|t| {
            let q = crate::tools::metrics::closest_point(&house.mesh.corners(FaceId(t as u32)), p);
            let gap = [0, 1, 2].map(|i| q[i] - p[i]);
            (dot(gap, gap), t)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    nearest.map_or(0.0, |(_, t)| shares[house.triangle_planes[t].index()])
}

/// A plane a model's polygons lie on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelPlane {
    /// Its index among the scaffold's planes.
    pub index: usize,
    /// Its unit normal.
    pub normal: Point3,
    /// The centroid of the outer corners of its polygons.
    pub centroid: Point3,
}

/// The planes the polygons of `result` lie on, in index order, the added
/// ground plane left out (it is placed at the lowest vertex, not fitted).
pub fn model_planes(result: &Simplified) -> Vec<ModelPlane> {
    let ground = result
        .ground_added
        .then(|| result.scaffold.region_count() - 1);
    let mut used: Vec<usize> = result
        .assembled
        .polygons
        .iter()
        .map(|p| p.plane.index())
        .filter(|&p| Some(p) != ground)
        .collect();
    used.sort_unstable();
    used.dedup();
    used.into_iter()
        .map(|index| {
            let (normal, _) = result.scaffold.planes[index].to_f64();
            let corners: Vec<Point3> = result
                .assembled
                .polygons
                .iter()
                .filter(|q| q.plane.index() == index)
                .flat_map(|q| q.outer.iter())
                .map(|v| result.scaffold.vertices[v.index()].rounded)
                .collect();
            let n = corners.len().max(1) as f64;
            let centroid = [0, 1, 2].map(|i| corners.iter().map(|c| c[i]).sum::<f64>() / n);
            ModelPlane {
                index,
                normal,
                centroid,
            }
        })
        .collect()
}

/// (true planes of at least 1 % of the area, those recovered, the largest
/// share missed) for the model `result` of `house`, offsets within
/// `tolerance`; `shares` is each true plane's share of the area
/// ([`plane_shares`]).
pub fn recovered_planes(
    house: &Synthetic,
    shares: &[f64],
    result: &Simplified,
    tolerance: f64,
) -> (usize, usize, f64) {
    let planes = &house.model.planes;
    let mut moments = vec![Moments::default(); planes.len()];
    for (t, plane) in house.triangle_planes.iter().enumerate() {
        for v in house.mesh.triangles[t] {
            moments[plane.index()].add(house.mesh.positions[v.index()]);
        }
    }
    let fitted = model_planes(result);
    let (mut counted, mut recovered, mut largest_missed) = (0, 0, 0.0_f64);
    for (t, plane) in planes.iter().enumerate() {
        let share = shares[t];
        if share < LEAST_SHARE {
            continue;
        }
        counted += 1;
        let oracle = moments[t]
            .axes()
            .map_or(0.0, |a| dot(a.normal, plane.normal).abs().min(1.0).acos());
        let angle = 3f64.to_radians().max(1.5 * oracle);
        let on = fitted.iter().any(|m| {
            dot(m.normal, plane.normal).abs() >= angle.cos()
                && (dot(plane.normal, m.centroid) - plane.offset).abs() <= tolerance
        });
        if on {
            recovered += 1;
        } else {
            largest_missed = largest_missed.max(share);
        }
    }
    (counted, recovered, largest_missed)
}

/// The section: a row per building and noise level, and the acceptance
/// figures of issue 19 at σ = 0.05; `source` names the directory read and
/// `params` says how `simplify` ran ("at defaults", or "with the
/// parameters of FILE").
pub fn section(rows: &[RoundTrip], measured: &str, source: &str, params: &str) -> String {
    let mut out = format!(
        "{TITLE}\n\nMeasured {measured}. Every building of `{source}` that converts \
         (`synth --cityjson`, with the reader's repairs), meshed with the generator's default edge \
         length (0.5 m), without noise and with σ = 0.05 (seed 1), through `simplify` {params}, \
         against its true model. Planes: true planes of at least 1 % of the area, recovered / counted \
         (normal within max(3°, 1.5 × the oracle's angle), where the oracle is the least-squares \
         plane of the true patch's noisy vertices; offset within max(2σ, 1 % of the edge length)); \
         missed: the largest share of the area among those missed. Distances to the true model, \
         symmetric, in metres and % of the diagonal. Bound: Hausdorff ≤ 5σ + 1 % of the diagonal. \
         Farthest: where the Hausdorff distance is attained, on a true plane (its share of the area: \
         what the model lost) or on the model (what it added). Time: `simplify` alone.\n\n\
         | file | building | σ | planes | missed | model planes | Hausdorff | farthest | mean | volume | certified | bound | time (s) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
    );
    for r in rows {
        let _ = write!(out, "| {} | {} | {} |", r.file, short_id(&r.id), r.noise);
        match &r.outcome {
            Ok(m) => {
                let pct = |x: f64| 100.0 * x / m.diagonal;
                let _ = writeln!(
                    out,
                    " {}/{} | {} | {} | {:.3} ({:.2} %) | {} | {:.3} ({:.3} %) | {:+.2} % | {} | {} | {:.2} |",
                    m.recovered,
                    m.true_planes,
                    if m.all_recovered() {
                        "–".to_string()
                    } else {
                        format!("{:.1} %", 100.0 * m.largest_missed)
                    },
                    m.model_planes,
                    m.hausdorff,
                    pct(m.hausdorff),
                    match m.farthest {
                        Farthest::TruePlane(share) =>
                            format!("true plane of {:.2} %", 100.0 * share),
                        Farthest::Model => "model".to_string(),
                    },
                    m.mean,
                    pct(m.mean),
                    100.0 * m.volume_change,
                    if m.certified { "yes" } else { "**no**" },
                    if m.within_bound(r.noise) {
                        "yes"
                    } else {
                        "**no**"
                    },
                    m.seconds
                );
            }
            Err(e) => {
                let _ = writeln!(
                    out,
                    " not measured: {} | | | | | | | | | |",
                    e.replace('|', "/")
                );
            }
        }
    }
    let noisy: Vec<&RoundTrip> = rows.iter().filter(|r| r.noise == NOISES[1]).collect();
    let all = noisy
        .iter()
        .filter(|r| r.outcome.as_ref().is_ok_and(Measured::all_recovered))
        .count();
    let bounded = noisy
        .iter()
        .filter(|r| r.outcome.as_ref().is_ok_and(|m| m.within_bound(r.noise)))
        .count();
    let n = noisy.len().max(1) as f64;
    let _ = writeln!(
        out,
        "\nAt σ = {}: every counted true plane recovered on {all} of {} buildings ({:.0} %, target 90 %); \
         Hausdorff within the bound on {bounded} of {} ({:.0} %, target all).\n",
        NOISES[1],
        noisy.len(),
        100.0 * all as f64 / n,
        noisy.len(),
        100.0 * bounded as f64 / n,
    );
    out
}

/// The id, shortened for the table to its first 8 and last 6 characters.
fn short_id(id: &str) -> String {
    let chars: Vec<char> = id.chars().collect();
    if chars.len() <= 16 {
        return id.to_string();
    }
    let head: String = chars[..8].iter().collect();
    let tail: String = chars[chars.len() - 6..].iter().collect();
    format!("{head}…{tail}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(id: &str, noise: f64, recovered: usize, hausdorff: f64) -> RoundTrip {
        RoundTrip {
            file: "f.city.json".into(),
            id: id.into(),
            noise,
            outcome: Ok(Measured {
                true_planes: 10,
                recovered,
                largest_missed: if recovered < 10 { 0.05 } else { 0.0 },
                model_planes: 8,
                hausdorff,
                mean: 0.01,
                diagonal: 20.0,
                volume_change: 0.001,
                certified: true,
                seconds: 0.1,
                farthest: if recovered < 10 {
                    Farthest::TruePlane(0.05)
                } else {
                    Farthest::Model
                },
            }),
        }
    }

    /// A box house of `eave` metres, noiseless.
    fn box_house(eave: f64) -> Synthetic {
        let params = crate::synth::SynthParams {
            kind: crate::synth::Kind::Box,
            dimensions: Some(crate::synth::Dimensions {
                length: 10.0,
                width: 6.0,
                eave,
                ridge: eave,
            }),
            ..crate::synth::SynthParams::default()
        };
        crate::synth::generate(&params).unwrap()
    }

    /// The functions behind the LoD2 table (issue 34: never tested), on a
    /// box whose areas are known: walls of 10 × 4 and 6 × 4, roof and
    /// floor of 10 × 6.
    #[test]
    fn shares_recovered_planes_and_the_bound_on_hand_made_cases() {
        let house = box_house(4.0);
        let shares = plane_shares(&house);
        let mut sorted = shares.clone();
        sorted.sort_by(f64::total_cmp);
        let total = 2.0 * (40.0 + 24.0 + 60.0);
        let expected = [24.0, 24.0, 40.0, 40.0, 60.0, 60.0].map(|a| a / total);
        assert_eq!(sorted.len(), 6);
        for (got, want) in sorted.iter().zip(expected) {
            assert!((got - want).abs() < 1e-9, "{sorted:?}");
        }
        let result = crate::pipeline::simplify::simplify(&house.mesh, &Params::default()).unwrap();
        assert_eq!(
            recovered_planes(&house, &shares, &result, 0.05),
            (6, 6, 0.0)
        );
        // The same model against a box 1 m taller: its roof is 1 m off,
        // the walls and the floor lie on the model's planes.
        let taller = box_house(5.0);
        let taller_shares = plane_shares(&taller);
        let (counted, recovered, missed) = recovered_planes(&taller, &taller_shares, &result, 0.05);
        assert_eq!((counted, recovered), (6, 5));
        assert!((missed - 60.0 / 280.0).abs() < 1e-9, "{missed}");
        // The bound: 5σ + 1 % of the diagonal, inclusive.
        let Ok(mut m) = row("b", 0.05, 10, 0.0).outcome else {
            unreachable!()
        };
        m.hausdorff = 5.0 * 0.05 + 0.01 * m.diagonal;
        assert!(m.within_bound(0.05));
        m.hausdorff += 1e-9;
        assert!(!m.within_bound(0.05));
        assert!(m.within_bound(0.06));
        assert!(m.all_recovered());
    }

    #[test]
    fn the_section_counts_the_noisy_buildings_against_the_targets() {
        let rows = [
            row("NL.IMBAG.Pand.0503100000031927", 0.0, 9, 0.1),
            row("NL.IMBAG.Pand.0503100000031927", 0.05, 10, 0.4),
            row("b", 0.05, 9, 0.3),
            RoundTrip {
                outcome: Err("no".into()),
                ..row("c", 0.05, 0, 0.0)
            },
        ];
        let text = section(&rows, "today", "../elsewhere", "at defaults");
        assert!(
            text.contains("Every building of `../elsewhere` that"),
            "{text}"
        );
        // Bound at σ 0.05 on a 20 m diagonal: 0.25 + 0.2 = 0.45.
        assert!(
            text.contains("recovered on 1 of 3 buildings (33 %, target 90 %); Hausdorff within the bound on 2 of 3"),
            "{text}"
        );
        assert!(
            text.contains("| NL.IMBAG…031927 | 0.05 | 10/10 | – |"),
            "{text}"
        );
        assert!(text.contains("| b | 0.05 | 9/10 | 5.0 % |"), "{text}");
        assert!(
            text.contains("| 0.300 (1.50 %) | true plane of 5.00 % |"),
            "{text}"
        );
        assert!(text.contains("| 0.400 (2.00 %) | model |"), "{text}");
        assert!(text.contains("not measured: no"), "{text}");
    }
}
