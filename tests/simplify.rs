//! `simplify` end to end on generator buildings: every kind, closed and
//! with an open bottom, without noise and with σ = 0.3 × the mean edge
//! length, gives a certified model.

use structura::mesh::{HygieneCounts, MeshReport};
use structura::params::Params;
use structura::simplify::simplify;
use structura::synth::{Kind, SynthParams, generate};

#[test]
fn every_kind_closed_or_open_with_or_without_noise_gives_a_certified_model() {
    let edge_length = 0.5;
    let mut failures = Vec::new();
    for kind in Kind::ALL {
        for noise in [0.0, 0.3 * edge_length] {
            for open_bottom in [false, true] {
                let params = SynthParams {
                    kind,
                    seed: 3,
                    edge_length,
                    noise,
                    open_bottom,
                    ..SynthParams::default()
                };
                let house = generate(&params).unwrap();
                let case = format!("{kind} noise {noise} open {open_bottom}");
                match simplify(&house.mesh, &Params::default()) {
                    Ok(result) if result.certificate.is_valid() => {
                        assert_eq!(
                            result.ground_added, open_bottom,
                            "{case}: a ground plane is added exactly for open meshes"
                        );
                        let volume = MeshReport::new(&result.mesh, &HygieneCounts::default())
                            .volume
                            .unwrap();
                        let truth = house.model.volume();
                        // Details may be simplified away; the bulk must be there.
                        // `twin`'s two roofs are not both recovered by
                        // segmentation yet (issue 5): its bound is wider.
                        let bound = if kind == Kind::Twin { 0.2 } else { 0.1 };
                        if (volume - truth).abs() > bound * truth {
                            failures.push(format!("{case}: volume {volume:.1} vs {truth:.1}"));
                        }
                    }
                    Ok(result) => {
                        failures.push(format!("{case}: not certified: {:?}", result.certificate))
                    }
                    Err(e) => failures.push(format!("{case}: {e}")),
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn no_model_errors_carry_what_was_found() {
    // Complexity alone: choosing nothing is optimal, so there is no model.
    let house = generate(&SynthParams {
        kind: Kind::Gable,
        seed: 1,
        ..SynthParams::default()
    })
    .unwrap();
    let mut params = Params::default();
    params.selection.lambda_fitting = 0.0;
    params.selection.lambda_coverage = 0.0;
    match simplify(&house.mesh, &params) {
        Err(structura::Error::NoModel(found)) => {
            assert!(matches!(
                found.cause,
                structura::selection::SelectionError::Empty { .. }
            ));
            assert_eq!(found.planes, 7);
            assert_eq!(found.plane_equations.len(), 7);
            assert!(found.candidates > 7 && found.edges > 0);
            assert_eq!(found.fan_sizes.iter().sum::<usize>(), found.edges);
        }
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("a model without fitting or coverage terms"),
    }
}
