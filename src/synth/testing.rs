//! proptest strategies over the generator (cargo feature `testing`), so
//! property tests of later stages can draw random buildings with known truth.
//!
//! ```no_run
//! use proptest::prelude::*;
//! use structura::synth::testing;
//!
//! proptest! {
//!     #[test]
//!     fn my_stage_recovers_the_planes(house in testing::building()) {
//!         // house.mesh is the input, house.model and house.triangle_planes the truth
//!     }
//! }
//! ```
//!
//! Enable it in a dependent crate's dev-dependencies with
//! `structura = { ..., features = ["testing"] }`; inside this crate the
//! property tests run with `cargo test --features testing` (`make test`).

use proptest::prelude::*;

use super::{Dimensions, Kind, SynthParams, Synthetic, generate};

/// Any procedural kind.
pub fn kind() -> impl Strategy<Value = Kind> {
    proptest::sample::select(Kind::ALL.to_vec())
}

/// Dimensions valid for every kind: length 8–20, width 0.45–0.8 of the
/// length, eaves 2.5–6.5, pitch 0.35–1.0.
pub fn dimensions() -> impl Strategy<Value = Dimensions> {
    (8.0..20.0f64, 0.45..0.8f64, 2.5..6.5f64, 0.35..1.0f64).prop_map(|(length, w, eave, pitch)| {
        let width = length * w;
        Dimensions {
            length,
            width,
            eave,
            ridge: eave + width / 2.0 * pitch,
        }
    })
}

/// Clean parameters (no perturbation) for a random kind, size, seed and
/// edge length 0.4–1.0.
pub fn clean_params() -> impl Strategy<Value = SynthParams> {
    (kind(), dimensions(), any::<u64>(), 0.4..1.0f64).prop_map(|(kind, d, seed, h)| SynthParams {
        kind,
        dimensions: Some(d),
        seed,
        edge_length: h,
        ..SynthParams::default()
    })
}

/// Parameters with random rotation, translation up to 1e6, scale 0.5–2 and
/// noise up to 0.05 (and sometimes an open bottom).
pub fn params() -> impl Strategy<Value = SynthParams> {
    (
        clean_params(),
        0.0..0.05f64,
        any::<bool>(),
        0.0..360.0f64,
        prop::array::uniform3(-1e6..1e6f64),
        0.5..2.0f64,
    )
        .prop_map(
            |(p, noise, open_bottom, rotation_degrees, translate, scale)| SynthParams {
                noise,
                open_bottom,
                rotation_degrees,
                translate,
                scale,
                ..p
            },
        )
}

/// Parameters over the whole range `simplify` must handle: any kind and
/// size, scale log-uniform in 1e-9–1e6 (edge length 0.4–1.0 and noise up to
/// 0.3 edge lengths, both scaled with it), an open bottom half of the time,
/// holes (up to 5 % of the area) a third of the time, any rotation and a
/// translation per axis up to 6e6 times the scale, at most 6e6 (national
/// grids reach 6e6 m; a building of 1e-8 m 6e6 from the origin would span
/// a few units in the last place of its coordinates).
pub fn wide_params() -> impl Strategy<Value = SynthParams> {
    (
        clean_params(),
        -9.0..6.0f64,
        0.0..0.3f64,
        any::<bool>(),
        prop_oneof![2 => Just(0.0), 1 => 0.0..0.05f64],
        0.0..360.0f64,
        prop::array::uniform3(-1.0..1.0f64),
    )
        .prop_map(
            |(p, log_scale, noise, open_bottom, holes, rotation_degrees, translate)| {
                let scale = 10f64.powf(log_scale);
                let translate = translate.map(|t| t * 6e6 * scale.min(1.0));
                let edge_length = p.edge_length * scale;
                SynthParams {
                    scale,
                    edge_length,
                    noise: noise * edge_length,
                    open_bottom,
                    holes,
                    rotation_degrees,
                    translate,
                    ..p
                }
            },
        )
}

/// A random clean building: its mesh lies on its true planes.
pub fn clean_building() -> impl Strategy<Value = Synthetic> {
    clean_params().prop_map(|p| generate(&p).expect("valid parameters generate"))
}

/// A random building over [`wide_params`].
pub fn wide_building() -> impl Strategy<Value = Synthetic> {
    wide_params().prop_map(|p| generate(&p).expect("valid parameters generate"))
}

/// A random perturbed building.
pub fn building() -> impl Strategy<Value = Synthetic> {
    params().prop_map(|p| generate(&p).expect("valid parameters generate"))
}
