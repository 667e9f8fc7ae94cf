//! Parallel, orthogonal and symmetric normals (`structura::planes::regularity`,
//! off by default): on noisy generator buildings, whose true walls are
//! parallel or at right angles and whose roofs have one slope, the exact
//! planes the scaffold receives have those relations exactly, and the
//! model is closer to the true one than without them.

use structura::candidates::scaffold::PlaneKind;
use structura::exact::{ExactPlane, Number, Rational};
use structura::pipeline::params::Params;
use structura::pipeline::simplify::simplify;
use structura::planes::regularity::RegularityParams;
use structura::synth::{Kind, SynthParams, generate};
use structura::tools::metrics::distances;

const ON: RegularityParams = RegularityParams {
    parallel_degrees: 3.0,
    orthogonal_degrees: 3.0,
    symmetric_degrees: 3.0,
};

/// Kinds whose walls are parallel or perpendicular and whose roof planes
/// all share one slope.
const KINDS: [Kind; 4] = [Kind::Gable, Kind::Hip, Kind::LGable, Kind::TGable];

fn region_normals(result: &structura::pipeline::simplify::Simplified) -> Vec<[Rational; 3]> {
    let scaffold = &result.scaffold;
    scaffold
        .planes
        .iter()
        .zip(&scaffold.kinds)
        .filter(|(_, k)| matches!(k, PlaneKind::Region(_)))
        .map(|(p, _)| ExactPlane::normal(p))
        .collect()
}

fn square(x: &Rational) -> Rational {
    x.mul(x)
}

/// Whether the scaffold's region planes have the generator's relations
/// exactly: walls exactly vertical, every direction in plan exactly
/// parallel or perpendicular to the first wall's, every sloped plane the
/// first one's slope.
fn relations(result: &structura::pipeline::simplify::Simplified) -> Result<(), String> {
    let normals = region_normals(result);
    let (walls, sloped): (Vec<_>, Vec<_>) = normals
        .iter()
        .filter(|n| !(n[0].is_zero() && n[1].is_zero()))
        .partition(|n| n[2].is_zero());
    if walls.len() < 4 {
        return Err(format!("{} exactly vertical walls", walls.len()));
    }
    let w = walls[0];
    for n in walls.iter().chain(&sloped) {
        let cross = n[0].mul(&w[1]).sub(&n[1].mul(&w[0]));
        let dot = n[0].mul(&w[0]).add(&n[1].mul(&w[1]));
        if !(cross.is_zero() || dot.is_zero()) {
            return Err(format!("{n:?} neither parallel nor perpendicular to {w:?}"));
        }
    }
    // (a² + b²) / c² is the squared tangent of the slope.
    let ratio = |n: &[Rational; 3]| square(&n[0]).add(&square(&n[1])).div(&square(&n[2]));
    match sloped.iter().find(|n| ratio(n) != ratio(sloped[0])) {
        Some(n) => Err(format!("slope of {n:?} differs from {:?}'s", sloped[0])),
        None => Ok(()),
    }
}

fn noisy(kind: Kind) -> structura::synth::Synthetic {
    generate(&SynthParams {
        kind,
        seed: 1,
        noise: 0.05,
        ..SynthParams::default()
    })
    .unwrap()
}

#[test]
fn noisy_walls_come_out_exactly_parallel_or_perpendicular_and_roofs_with_one_slope() {
    let params = Params {
        regularity: ON,
        ..Params::default()
    };
    for kind in KINDS {
        let result = simplify(&noisy(kind).mesh, &params).unwrap();
        let figures = result.regularity;
        assert!(
            figures.walls >= 4 && figures.normals_changed > 0,
            "{kind}: {figures:?}"
        );
        if let Err(e) = relations(&result) {
            panic!("{kind}: {e}");
        }
    }
}

#[test]
fn regular_normals_bring_the_model_closer_to_the_true_one() {
    // Summed over the kinds, the Hausdorff distance to the true model
    // falls (measured with `structura compare`: 0.111 -> 0.052 m).
    let on = Params {
        regularity: ON,
        ..Params::default()
    };
    let (mut before, mut after) = (0.0, 0.0);
    for kind in KINDS {
        let house = noisy(kind);
        let truth = structura::synth::triangulate(&house.model).unwrap();
        for (params, total) in [(Params::default(), &mut before), (on.clone(), &mut after)] {
            let result = simplify(&house.mesh, &params).unwrap();
            *total += distances(&result.mesh, &truth, None, 1).hausdorff;
        }
    }
    assert!(after < 0.9 * before, "{before} -> {after}");
}

#[test]
fn off_by_default_and_then_the_relations_do_not_hold() {
    assert_eq!(Params::default().regularity, RegularityParams::OFF);
    for kind in KINDS {
        let result = simplify(&noisy(kind).mesh, &Params::default()).unwrap();
        assert_eq!(result.regularity.normals_changed, 0);
        assert!(relations(&result).is_err(), "{kind}");
    }
}
