//! The final robust refit (not in the thesis): each region's plane is
//! fitted again to all of its distinct vertices by iteratively reweighted
//! least squares with Tukey's biweight, starting from the plane of its core
//! faces.
//!
//! During growing a plane is fitted to its core faces only (see
//! [`super`]): that keeps a region from tilting into its neighbour while it
//! grows, but once the regions are settled it throws away good data. On a
//! small plane whose faces mostly arrived by settling or merging, the core
//! faces can be a sliver, and a fit to them is several degrees off. The
//! hip end of a generated hip house at noise σ = a quarter of the edge
//! length (7.42 m² of its region's 7.45 m²) came out 4.7° off, where a fit
//! to exactly its true faces is 0.3° off; with this refit it is 0.5° off.
//!
//! A plain fit to all of a region's vertices would take in the band of a
//! neighbour's faces along its border. The biweight gives a vertex the
//! weight `(1 − (r / c s)²)²` for a residual `r` below `c s` and none
//! beyond, with `c = 4.685` (95 % efficiency for Gaussian noise) and the
//! scale `s` = 1.4826 × the median absolute residual (the
//! normal-consistent MAD), at least 1 % of the distance threshold so that
//! a noise-free plane rejects what is off it. At high noise the band lies
//! within `c s` and still counts.
//!
//! Measured on the acceptance test of `tests/segment.rs` (8 kinds × 3
//! noise levels): with seeds 0–3, 33 → 29 of 96 cases fail; with seeds
//! 0–11, 99 → 82 of 288. Issue 7's one-to-one test with seeds 0–5:
//! 115 → 105 of 288 cases fail.
//!
//! The refit runs twice: after settling, so that the last refinement
//! compares settled planes, and after that refinement. The first run
//! (measured 2026-12-15): seeds 0–11 of the segmentation test 82 → 80 of
//! 288; issue 7's test with seed 3, 13 → 11 of 48 (a noise-free parapet's
//! top no longer merges with its roof), with seeds 0–5 105 → 102 of 288.

use crate::analysis::pca::Moments;

use super::state::{Frame, Partition};

/// Tukey's biweight constant for 95 % efficiency under Gaussian noise.
const TUKEY: f64 = 4.685;
/// Rounds of reweighting.
const ROUNDS: usize = 5;
/// The MAD of Gaussian residuals times this is their standard deviation.
const MAD_TO_SIGMA: f64 = 1.4826;
/// Least scale, as a share of the distance threshold.
const MIN_SCALE: f64 = 0.01;

/// Refits every region's plane to all its distinct vertices (see the module docs).
pub(super) fn refit(frame: &Frame, partition: &mut Partition) {
    let mut stamp = vec![u32::MAX; frame.mesh.vertex_count()];
    for (r, region) in partition.regions.iter_mut().enumerate() {
        let Some(region) = region else { continue };
        let mut points = Vec::new();
        for &f in &region.faces {
            for v in frame.mesh.triangles[f.index()] {
                if std::mem::replace(&mut stamp[v.index()], r as u32) != r as u32 {
                    points.push(frame.local(v));
                }
            }
        }
        let mut residuals = vec![0.0; points.len()];
        for _ in 0..ROUNDS {
            for (d, &p) in residuals.iter_mut().zip(&points) {
                *d = region.plane.distance(p).abs();
            }
            let scale = (MAD_TO_SIGMA * median(&residuals)).max(MIN_SCALE * frame.threshold);
            let mut moments = Moments::default();
            for (&p, &d) in points.iter().zip(&residuals) {
                let u = d / (TUKEY * scale);
                if u < 1.0 {
                    moments.add_weighted(p, (1.0 - u * u).powi(2));
                }
            }
            match frame.fit(&moments, region.area_vector) {
                Some(plane) => region.plane = plane,
                None => break,
            }
        }
        region.support = points.len();
    }
}

/// The median of `values` (the upper one of an even count); 0 for none.
fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_unstable_by(f64::total_cmp);
    sorted.get(sorted.len() / 2).copied().unwrap_or(0.0)
}
