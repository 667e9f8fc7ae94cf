//! Parallel, orthogonal and symmetric normals: an optional modelling step
//! of the corners stage (see [`crate::planes::corners`]), off by default.
//!
//! Planes fitted to a noisy mesh are a fraction of a degree off the
//! relations the building has: facades that are parallel or at right
//! angles, the two sides of a gable with one slope. PolyFit, GoCoPP and
//! Verdie et al. regularise normals this way. Here each relation has its
//! own angle in [`RegularityParams`] (0 turns it off), and the result is
//! exact: the new normals lie on the 2^-24 grid of the corners stage, on
//! which products of two components are exact in f64, so the exact planes
//! keep every relation exactly (equal, perpendicular or mirrored normal
//! components, not nearly so).
//!
//! Every plane with regions takes part (an added ground plane does not).
//! A plane within [`CornerParams::angle_degrees`](crate::planes::corners::CornerParams::angle_degrees)
//! of vertical is a *wall*, within it of horizontal a *flat* plane (made
//! exactly `(0, 0, ±1)`), any other a *sloped* plane. Walls and sloped
//! planes have a horizontal direction; then, in decreasing area (ties by
//! index):
//!
//! 1. **Parallel.** Directions within `parallel_degrees` of one another,
//!    taken as axes (a direction and its reverse are one axis), share one
//!    axis: walls on opposite sides of a building, and a roof's direction
//!    with its eave wall's, which makes the eave exactly horizontal. Each
//!    plane joins the first class (in decreasing area) whose area-weighted
//!    mean axis is within the angle, so a class cannot drift by chaining.
//! 2. **Orthogonal.** A class whose axis is within `orthogonal_degrees` of
//!    perpendicular to a larger class's axis takes that axis turned by a
//!    right angle, `(x, y) → (−y, x)`, which is exact.
//! 3. **Symmetric.** Sloped planes whose slopes (the angle of the normal
//!    from vertical) are within `symmetric_degrees` of one another share
//!    one slope: the two sides of a gable, the four of a hip.
//!
//! A plane's new normal is its axis (oriented its way) scaled by the sine
//! of its slope, with the cosine as its vertical component; each plane
//! turns about the centroid of its regions, where its fit is best. A plane
//! whose new normal would make it coincide with another plane (exactly, or
//! exactly opposite) keeps its fit, as in the corners stage: coincident
//! planes would share one set of facets.

use serde::{Deserialize, Serialize};

use crate::exact::{ExactPlane, Number};
use crate::geometry::{Check, OutOfRange, Range, first_out_of_range};
use crate::planes::grid::{coincides, grid, through};

/// Which normal relations are made exact, each within its angle in
/// degrees (0 turns it off; each must be below 45).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RegularityParams {
    /// Horizontal directions within this angle are made parallel.
    pub parallel_degrees: f64,
    /// Directions within this angle of perpendicular to a larger one's are
    /// made perpendicular.
    pub orthogonal_degrees: f64,
    /// Sloped planes whose slopes differ by less than this share one slope.
    pub symmetric_degrees: f64,
}

impl RegularityParams {
    /// Checks each angle (in [0, 45)).
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        first_out_of_range(self.checks())
    }

    /// Each checked field with its value and range.
    pub(crate) fn checks(&self) -> Vec<Check> {
        vec![
            (
                "regularity.parallel_degrees",
                self.parallel_degrees,
                Range::SmallAngle,
            ),
            (
                "regularity.orthogonal_degrees",
                self.orthogonal_degrees,
                Range::SmallAngle,
            ),
            (
                "regularity.symmetric_degrees",
                self.symmetric_degrees,
                Range::SmallAngle,
            ),
        ]
    }
}

impl RegularityParams {
    /// Every relation off.
    pub const OFF: RegularityParams = RegularityParams {
        parallel_degrees: 0.0,
        orthogonal_degrees: 0.0,
        symmetric_degrees: 0.0,
    };

    /// Whether any relation is on.
    pub fn any(&self) -> bool {
        self.parallel_degrees > 0.0 || self.orthogonal_degrees > 0.0 || self.symmetric_degrees > 0.0
    }
}

/// What regularity did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RegularityFigures {
    /// Planes taken as walls: given an exactly vertical normal (unless kept).
    pub walls: usize,
    /// Planes taken as flat: given an exactly horizontal normal (unless kept).
    pub flats: usize,
    /// Classes of parallel directions with more than one plane.
    pub parallel_classes: usize,
    /// Classes made exactly perpendicular to a larger one.
    pub orthogonal_classes: usize,
    /// Classes of equal slopes with more than one plane.
    pub symmetric_classes: usize,
    /// Planes whose normal changed.
    pub normals_changed: usize,
    /// Planes left with their fitted normal because the regular one would
    /// make them coincide with another plane.
    pub normals_kept: usize,
    /// The largest angle a normal turned, in degrees.
    pub largest_turn_degrees: f64,
}

/// The regular normal of each plane with a weight (its area; 0 or less:
/// none), on the grid, with the figures of what was found (the counts of
/// changes are left to the caller). `normals` are unit vectors;
/// `level_degrees` is the angle within which a plane is a wall or flat.
pub(crate) fn regular_normals(
    normals: &[[f64; 3]],
    weights: &[f64],
    level_degrees: f64,
    params: &RegularityParams,
) -> (Vec<Option<[f64; 3]>>, RegularityFigures) {
    let mut figures = RegularityFigures::default();
    let mut result = vec![None; normals.len()];
    if !params.any() {
        return (result, figures);
    }
    let (sin_level, cos_level) = (
        level_degrees.to_radians().sin(),
        level_degrees.to_radians().cos(),
    );
    let mut order: Vec<usize> = (0..normals.len())
        .filter(|&i| weights.get(i).is_some_and(|&w| w > 0.0))
        .collect();
    order.sort_by(|&a, &b| weights[b].total_cmp(&weights[a]).then(a.cmp(&b)));

    // Flat planes; the others' axes (angle in [0, π)) and slopes.
    let mut upright: Vec<usize> = Vec::new();
    for &i in &order {
        let [x, y, z] = normals[i];
        if z.abs() >= cos_level || x.hypot(y) == 0.0 {
            result[i] = Some([0.0, 0.0, z.signum()]);
            figures.flats += 1;
        } else {
            upright.push(i);
        }
    }
    let axis_of = |i: usize| {
        normals[i][1]
            .atan2(normals[i][0])
            .rem_euclid(std::f64::consts::PI)
    };

    // 1. Parallel: classes of axes, each with the weighted mean of its
    // members' doubled angles (so that axes near 0 and near π agree).
    let mut classes: Vec<(Vec<usize>, [f64; 2], f64)> = Vec::new();
    let parallel = params.parallel_degrees.to_radians();
    for &i in &upright {
        let a = axis_of(i);
        let doubled = [(2.0 * a).cos(), (2.0 * a).sin()].map(|c| c * weights[i]);
        let joined = (parallel > 0.0)
            .then(|| {
                classes
                    .iter()
                    .position(|(_, sum, _)| axis_distance(half_angle(*sum), a) <= parallel)
            })
            .flatten();
        match joined {
            Some(c) => {
                let class = &mut classes[c];
                class.0.push(i);
                class.1 = [class.1[0] + doubled[0], class.1[1] + doubled[1]];
                class.2 += weights[i];
            }
            None => classes.push((vec![i], doubled, weights[i])),
        }
    }
    figures.parallel_classes = classes.iter().filter(|c| c.0.len() > 1).count();

    // 2. Orthogonal: each class's unit axis on the grid, a class near
    // perpendicular to a larger one taking its exact perpendicular.
    classes.sort_by(|a, b| b.2.total_cmp(&a.2).then(a.0[0].cmp(&b.0[0])));
    let orthogonal = params.orthogonal_degrees.to_radians();
    let mut axes: Vec<[f64; 2]> = Vec::with_capacity(classes.len());
    let mut angles: Vec<f64> = Vec::with_capacity(classes.len());
    for (_, sum, _) in &classes {
        let a = half_angle(*sum);
        let across = (orthogonal > 0.0)
            .then(|| {
                (0..axes.len()).find(|&k| {
                    axis_distance(angles[k] + std::f64::consts::FRAC_PI_2, a) <= orthogonal
                })
            })
            .flatten();
        match across {
            Some(k) => {
                let [x, y] = axes[k];
                axes.push([-y, x]);
                angles.push(angles[k] + std::f64::consts::FRAC_PI_2);
                figures.orthogonal_classes += 1;
            }
            None => {
                axes.push([grid(a.cos()), grid(a.sin())]);
                angles.push(a);
            }
        }
    }

    // 3. Symmetric: classes of slopes (angle of the normal from vertical,
    // in [0, π/2], for planes facing up or down alike).
    let slope_of = |i: usize| {
        normals[i][0]
            .hypot(normals[i][1])
            .atan2(normals[i][2].abs())
    };
    let symmetric = params.symmetric_degrees.to_radians();
    let mut slopes: Vec<(f64, f64, usize)> = Vec::new();
    let mut slope_class = vec![usize::MAX; normals.len()];
    for &i in &upright {
        if normals[i][2].abs() <= sin_level {
            continue;
        }
        let s = slope_of(i);
        let joined = (symmetric > 0.0)
            .then(|| {
                slopes
                    .iter()
                    .position(|(sum, weight, _)| (sum / weight - s).abs() <= symmetric)
            })
            .flatten();
        let c = match joined {
            Some(c) => {
                slopes[c].0 += s * weights[i];
                slopes[c].1 += weights[i];
                slopes[c].2 += 1;
                c
            }
            None => {
                slopes.push((s * weights[i], weights[i], 1));
                slopes.len() - 1
            }
        };
        slope_class[i] = c;
    }
    figures.symmetric_classes = slopes.iter().filter(|c| c.2 > 1).count();

    for (c, (members, _, _)) in classes.iter().enumerate() {
        let [ax, ay] = axes[c];
        for &i in members {
            let [x, y, z] = normals[i];
            let sign = if ax * x + ay * y >= 0.0 { 1.0 } else { -1.0 };
            let [ux, uy] = [sign * ax, sign * ay];
            result[i] = Some(if z.abs() <= sin_level {
                figures.walls += 1;
                [ux, uy, 0.0]
            } else {
                let (sum, weight, _) = slopes[slope_class[i]];
                let s = sum / weight;
                let (k, vertical) = (grid(s.sin()), grid(s.cos()) * z.signum());
                [ux * k, uy * k, vertical]
            });
        }
    }
    (result, figures)
}

/// Regularises the normals of `planes` (see the module documentation):
/// each plane with regions (`regions` gives their centroid and area) and
/// no twin (`twin_of`: a plane that is exactly an earlier one's reverse
/// follows it and takes no part) turns about its regions' centroid onto
/// its regular normal. Returns each plane's new normal on the grid (None
/// where it kept its own), so that later steps keep it, and the figures.
pub(crate) fn regularise<N: Number>(
    planes: &mut [ExactPlane<N>],
    regions: &[Option<([f64; 3], f64)>],
    twin_of: &[Option<usize>],
    level_degrees: f64,
    params: &RegularityParams,
) -> (Vec<Option<[f64; 3]>>, RegularityFigures) {
    let normals: Vec<[f64; 3]> = planes.iter().map(|p| p.to_f64().0).collect();
    let weights: Vec<f64> = (0..planes.len())
        .map(
            |i| match (regions.get(i).copied().flatten(), twin_of.get(i)) {
                (Some((_, area)), Some(None) | None) => area,
                _ => 0.0,
            },
        )
        .collect();
    let (regular, mut figures) = regular_normals(&normals, &weights, level_degrees, params);
    let mut fixed = vec![None; planes.len()];
    for (i, normal) in regular.iter().enumerate() {
        let (Some(normal), Some((pivot, _))) = (normal, regions.get(i).copied().flatten()) else {
            continue;
        };
        let Some(plane) = through::<N>(*normal, pivot) else {
            continue;
        };
        if coincides(planes, i, &plane) {
            figures.normals_kept += 1;
            continue;
        }
        if plane != planes[i] {
            let length = normal.iter().map(|c| c * c).sum::<f64>().sqrt();
            let cosine = normal
                .iter()
                .zip(&normals[i])
                .map(|(a, b)| a * b)
                .sum::<f64>()
                / length;
            let turn = cosine.clamp(-1.0, 1.0).acos().to_degrees();
            figures.largest_turn_degrees = figures.largest_turn_degrees.max(turn);
            figures.normals_changed += 1;
            planes[i] = plane;
        }
        fixed[i] = Some(*normal);
    }
    (fixed, figures)
}

/// The angle in [0, π) of the axis whose doubled angle has this direction.
fn half_angle(doubled: [f64; 2]) -> f64 {
    (doubled[1].atan2(doubled[0]) / 2.0).rem_euclid(std::f64::consts::PI)
}

/// The angle between two axes (angles taken modulo π), in [0, π/2].
fn axis_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::PI);
    d.min(std::f64::consts::PI - d)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(v: [f64; 3]) -> [f64; 3] {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|c| c / l)
    }

    fn dot(u: [f64; 3], v: [f64; 3]) -> f64 {
        u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
    }

    const ALL: RegularityParams = RegularityParams {
        parallel_degrees: 3.0,
        orthogonal_degrees: 3.0,
        symmetric_degrees: 3.0,
    };

    /// A box house a degree off square with a gable roof whose sides
    /// differ by a degree in slope: the walls come out exactly parallel
    /// and perpendicular, the roof's sides exactly mirrored, each
    /// product exact in f64.
    #[test]
    fn near_square_walls_and_a_near_symmetric_gable_become_exact() {
        let t = 1f64.to_radians();
        let normals = [
            unit([1.0, 0.01, 0.001]),  // wall
            unit([-1.0, 0.015, 0.0]),  // opposite wall
            unit([t.sin(), 1.0, 0.0]), // a degree off perpendicular
            unit([0.0, -1.0, -0.002]), // its opposite
            unit([0.0, 0.70, 0.71]),   // roof side
            unit([0.01, -0.72, 0.69]), // the other side
            unit([0.001, 0.0, 1.0]),   // a flat roof
        ];
        let weights = [10.0, 9.0, 8.0, 7.0, 20.0, 19.0, 1.0];
        let (regular, figures) = regular_normals(&normals, &weights, 2.0, &ALL);
        let n: Vec<[f64; 3]> = regular.iter().map(|n| n.unwrap()).collect();
        // Exactly vertical, exactly horizontal.
        assert!([0, 1, 2, 3].iter().all(|&i| n[i][2] == 0.0));
        assert_eq!(n[6], [0.0, 0.0, 1.0]);
        // Opposite walls exactly antiparallel, the others exactly perpendicular.
        assert_eq!(n[1], n[0].map(|c| -c));
        assert_eq!(n[3], n[2].map(|c| -c));
        assert_eq!(dot(n[0], n[2]), 0.0);
        // The roof's sides are mirrored and parallel in plan to walls 2 and 3.
        assert_eq!([n[5][0], n[5][1]], [-n[4][0], -n[4][1]]);
        assert_eq!(n[5][2], n[4][2]);
        assert_eq!(n[4][0] * n[2][1] - n[4][1] * n[2][0], 0.0);
        // Each new normal is within the angles of its fit.
        for (a, b) in n.iter().zip(&normals) {
            assert!(dot(unit(*a), *b) > 3f64.to_radians().cos());
        }
        assert_eq!(figures.walls, 4);
        assert_eq!(figures.flats, 1);
        assert_eq!(figures.orthogonal_classes, 1);
        assert_eq!(figures.symmetric_classes, 1);
    }

    /// Off, nothing changes; and relations further than their angles are
    /// not made.
    #[test]
    fn relations_beyond_their_angles_are_left_alone() {
        let normals = [
            unit([1.0, 0.0, 0.0]),
            unit([1.0, 0.1, 0.0]),
            unit([0.3, 1.0, 0.0]),
        ];
        let weights = [3.0, 2.0, 1.0];
        let (off, _) = regular_normals(&normals, &weights, 2.0, &RegularityParams::OFF);
        assert!(off.iter().all(Option::is_none));
        // 5.7° apart and 16.7° off perpendicular: three classes at 3°.
        let (regular, figures) = regular_normals(&normals, &weights, 2.0, &ALL);
        let n: Vec<[f64; 3]> = regular.iter().map(|n| n.unwrap()).collect();
        assert_ne!(n[0], n[1]);
        assert!(dot(n[0], n[2]).abs() > 0.1);
        assert_eq!(figures.parallel_classes, 0);
        assert_eq!(figures.orthogonal_classes, 0);
        // At 6° the first two share an axis.
        let wide = RegularityParams {
            parallel_degrees: 6.0,
            ..ALL
        };
        let (regular, figures) = regular_normals(&normals, &weights, 2.0, &wide);
        assert_eq!(regular[0], regular[1]);
        assert_eq!(figures.parallel_classes, 1);
    }
}
