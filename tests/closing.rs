//! The default candidate set closes: every generator kind, and a district
//! of three houses, with noise and open bottoms, gives a certified model
//! with one closed component per true building and about the true volume
//! (a property test over seeds, noise and kinds).

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
use structura::pipeline::params::Params;
use structura::pipeline::simplify::simplify;
use structura::synth::{Kind, SynthParams, generate};

/// The kinds, with a district of three houses last.
fn kinds() -> Vec<(Kind, usize)> {
    let mut all: Vec<(Kind, usize)> = Kind::ALL.iter().map(|&k| (k, 1)).collect();
    all.push((Kind::District, 3));
    all
}

/// True buildings of a kind: its closed components.
fn buildings(kind: Kind, count: usize) -> usize {
    match kind {
        Kind::Pair => 2,
        Kind::District => count,
        _ => 1,
    }
}

fn config() -> Config {
    let mut config = Config {
        max_shrink_iters: 8,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/closing.txt",
        ))),
        ..Config::default()
    };
    if std::env::var("PROPTEST_CASES").is_err() {
        config.cases = 26;
        config.rng_seed = RngSeed::Fixed(4);
    }
    config
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn every_kind_and_a_district_close(
        which in 0..13usize,
        seed in 0..1000u64,
        noise in 0.0..0.05f64,
        open_bottom in any::<bool>(),
    ) {
        let (kind, count) = kinds()[which];
        let house = generate(&SynthParams { kind, count, seed, noise, open_bottom, ..SynthParams::default() }).unwrap();
        let result = simplify(&house.mesh, &Params::default());
        let result = match result {
            Ok(r) => r,
            Err(e) => return Err(TestCaseError::fail(format!("{kind} seed {seed}: {e}"))),
        };
        prop_assert!(result.certificate.is_valid(), "{kind} seed {seed}: not certified");
        let report = &result.certificate.report;
        prop_assert_eq!(report.components, buildings(kind, count), "{} seed {}", kind, seed);
        let (volume, truth) = (report.volume.unwrap(), house.model.volume());
        prop_assert!((volume - truth).abs() <= 0.25 * truth, "{kind} seed {seed}: volume {volume} of {truth}");
    }
}
