//! Property tests of `simplify` over random generator buildings (needs
//! `--features testing`): every kind, noise, holes, open bottom, rotation,
//! translation up to 6e6 and scale 1e-9 to 1e6 (`synth::testing::wide_params`).
//!
//! - Generator buildings get certified models: a result is certified, an
//!   error is `NoModel` (any other fails the case), and at most 5 % of
//!   the cases (rounded down: none in `make test`) get none.
//! - Permuting the input's vertices, faces and each triangle's corners
//!   gives the same model (cases whose input gets no model are rejected:
//!   they say nothing about invariance) up to vertex and polygon order, vertices within
//!   [`rounding_tolerance`]: the fitted planes sum the same points in
//!   another order, so they differ in their last bits; nothing else may.
//! - Translating the input by up to 6e6 times its scale (at most 6e6) and
//!   the result back gives the same
//!   model within the same tolerance (the scaffold box moves with the mesh:
//!   `an_arbitrary_translation_gives_the_same_model` keeps the case that
//!   showed it did not when its bounds were rounded to a fixed grid).
//! - It is identical, to the bit, across runs and thread counts.
//!
//! Each case runs the whole pipeline several times, so `make test` runs a
//! few cases ([`CASES`]); `PROPTEST_CASES=N` runs N per property (the long
//! profile, `make test-long`, in release mode).

mod common;

use std::cell::Cell;

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed, TestCaseError, TestRunner};
use structura::mesh::{Point3, PolygonMesh, TriangleMesh, VertexId};
use structura::pipeline::params::Params;
use structura::pipeline::simplify::{Simplified, simplify};
use structura::synth::{SynthParams, generate, testing};

/// Cases per property in `make test`.
const CASES: u32 = 8;

/// The seed of `make test`'s cases, so that CI reruns the same ones.
const SEED: u64 = 9;

/// The configuration of property `name`: with `PROPTEST_CASES` set, that
/// many cases from a random seed (or `PROPTEST_RNG_SEED`); else `default`
/// cases from [`SEED`]. Little shrinking (every step reruns the pipeline);
/// failures are kept in proptest-regressions/simplify_properties-NAME.txt.
fn config(default: u32, name: &str) -> Config {
    let long = std::env::var("PROPTEST_CASES").is_ok();
    let file = format!("proptest-regressions/simplify_properties-{name}.txt");
    let mut config = Config {
        max_shrink_iters: 16,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(Box::leak(
            file.into_boxed_str(),
        )))),
        ..Config::default()
    };
    if !long {
        config.cases = default;
        config.rng_seed = RngSeed::Fixed(SEED);
    }
    config
}

fn house(params: &SynthParams) -> TriangleMesh {
    generate(params).expect("valid parameters generate").mesh
}

/// A copy of `mesh` with its vertices and faces shuffled and each
/// triangle's corners rotated (orientation kept).
fn permuted(mesh: &TriangleMesh, seed: u64) -> TriangleMesh {
    let mut rng = common::Rng(seed | 1);
    let mut shuffle = |n: usize| {
        let mut order: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            order.swap(i, rng.below(i + 1));
        }
        (order, rng.below(3))
    };
    let (vertex_order, _) = shuffle(mesh.positions.len());
    let mut new_id = vec![0u32; vertex_order.len()];
    for (new, &old) in vertex_order.iter().enumerate() {
        new_id[old] = new as u32;
    }
    let (face_order, _) = shuffle(mesh.triangles.len());
    let triangles = face_order
        .iter()
        .enumerate()
        .map(|(k, &f)| {
            let t = mesh.triangles[f].map(|v| VertexId(new_id[v.index()]));
            let r = (k + f) % 3;
            [t[r], t[(r + 1) % 3], t[(r + 2) % 3]]
        })
        .collect();
    TriangleMesh {
        positions: vertex_order.iter().map(|&v| mesh.positions[v]).collect(),
        triangles,
    }
}

fn translated(mesh: &TriangleMesh, t: Point3) -> TriangleMesh {
    TriangleMesh {
        positions: mesh
            .positions
            .iter()
            .map(|p| [p[0] + t[0], p[1] + t[1], p[2] + t[2]])
            .collect(),
        triangles: mesh.triangles.clone(),
    }
}

/// The output model's polygons as rings of points (holes are written as
/// triangles, as the output files do).
fn rings(result: &Simplified, shift: Point3) -> Vec<Vec<Point3>> {
    let m: PolygonMesh = result.assembled.polygon_mesh(&result.scaffold);
    m.faces()
        .map(|f| {
            f.iter()
                .map(|v| {
                    let p = m.positions[v.index()];
                    [p[0] - shift[0], p[1] - shift[1], p[2] - shift[2]]
                })
                .collect()
        })
        .collect()
}

fn distance(a: Point3, b: Point3) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

/// Whether ring `b` is ring `a` up to its starting vertex, each vertex
/// within `tolerance`; the largest deviation when it is.
fn same_ring(a: &[Point3], b: &[Point3], tolerance: f64) -> Option<f64> {
    if a.len() != b.len() {
        return None;
    }
    (0..b.len()).find_map(|start| {
        let worst = (0..a.len())
            .map(|i| distance(a[i], b[(start + i) % b.len()]))
            .fold(0.0, f64::max);
        (worst <= tolerance).then_some(worst)
    })
}

/// Whether two models have the same polygons up to order, each ring the
/// same up to its starting vertex, vertices within `tolerance` (greedy
/// matching: the tolerance is far below any feature's size). Returns the
/// largest deviation, or what does not match.
fn same_model(a: &[Vec<Point3>], b: &[Vec<Point3>], tolerance: f64) -> Result<f64, String> {
    if a.len() != b.len() {
        return Err(format!("{} polygons vs {}", a.len(), b.len()));
    }
    let mut unmatched: Vec<&Vec<Point3>> = b.iter().collect();
    let mut worst: f64 = 0.0;
    for (i, ring) in a.iter().enumerate() {
        let found = unmatched
            .iter()
            .enumerate()
            .find_map(|(k, other)| same_ring(ring, other, tolerance).map(|d| (k, d)));
        let Some((k, d)) = found else {
            return Err(format!(
                "polygon {i} ({} vertices, first {:?}) has no match within {tolerance:e}",
                ring.len(),
                ring[0]
            ));
        };
        unmatched.swap_remove(k);
        worst = worst.max(d);
    }
    Ok(worst)
}

/// A certified result, moved by `-shift`: its polygons as rings, its
/// triangles and its volume.
struct Model {
    rings: Vec<Vec<Point3>>,
    mesh: TriangleMesh,
    volume: f64,
}

/// Why a run gave no model: the pipeline found none (`Error::NoModel`, the
/// one failure a generator building may have: an extreme one, such as a
/// coarse open mesh at noise 0.3 edge lengths), or anything else (a bug).
#[derive(Debug)]
enum Failure {
    NoModel(String),
    Other(String),
}

/// The outcome of one run: the model, or why there is none.
fn outcome(mesh: &TriangleMesh, shift: Point3) -> Result<Model, Failure> {
    match simplify(mesh, &Params::default()) {
        Ok(r) if r.certificate.is_valid() => Ok(Model {
            rings: rings(&r, shift),
            mesh: translated(&r.mesh, shift.map(|c| -c)),
            volume: r.certificate.report.volume.unwrap_or(f64::NAN),
        }),
        Ok(r) => Err(Failure::Other(format!(
            "not certified: {:?}",
            r.certificate
        ))),
        Err(e @ structura::Error::NoModel(_)) => Err(Failure::NoModel(e.to_string())),
        Err(e) => Err(Failure::Other(e.to_string())),
    }
}

/// The certificate of the model written in every format (OFF, OBJ, PLY
/// as polygons, OBJ as triangles, CityJSON) and read back by structura's
/// readers, as `structura simplify` checks before it writes.
fn written_certificates(
    r: &structura::pipeline::simplify::Simplified,
) -> Vec<(
    &'static str,
    Result<structura::certify::Certificate, String>,
)> {
    use structura::certify::written::{certify_bytes, mesh_file};
    let mut out = Vec::new();
    for (name, triangulate) in [
        ("m.off", false),
        ("m.obj", false),
        ("m.ply", false),
        ("t.obj", true),
    ] {
        let path = std::path::Path::new(name);
        let file =
            mesh_file(path, &r.assembled, &r.scaffold, triangulate, |p| p).expect("writable");
        out.push((name, file.certificate.map_err(|e| e.to_string())));
    }
    let mut city = Vec::new();
    structura::assembly::cityjson::write_cityjson_to(
        &mut city,
        &r.scaffold,
        &r.assembled,
        "m",
        &Default::default(),
    )
    .expect("writable");
    let path = std::path::Path::new("m.city.json");
    out.push((
        "m.city.json",
        certify_bytes(path, &city).map_err(|e| e.to_string()),
    ));
    out
}

fn size(mesh: &TriangleMesh) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in &mesh.positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    distance(lo, hi)
}

/// The largest coordinate magnitude of `mesh`.
fn reach(mesh: &TriangleMesh) -> f64 {
    mesh.positions
        .iter()
        .flatten()
        .fold(0.0, |m: f64, c| m.max(c.abs()))
}

/// How far an output vertex may move when the input's f64 rounding
/// changes: 1e4 units in the last place of the input's largest coordinate
/// (plus its size), i.e. 2.2e-6 at 1e6. Inputs round to half an ulp; the
/// fitted planes inherit that, and a corner of three planes at least the
/// merge angle (10°) apart amplifies it by up to ~1/sin²(10°) ≈ 33; the
/// worst seen in 100 cases was about 230 ulps.
fn rounding_tolerance(mesh: &TriangleMesh) -> f64 {
    1e4 * f64::EPSILON * (reach(mesh) + size(mesh))
}

/// Fails unless two outcomes are the same models: both certified and
/// equal by [`same_model`] within `tolerance` (an error on either side
/// fails: generator buildings must get a model).
fn check_same(
    a: &Result<Model, Failure>,
    b: &Result<Model, Failure>,
    tolerance: f64,
) -> Result<(), TestCaseError> {
    match (a, b) {
        (Ok(a), Ok(b)) => same_model(&a.rings, &b.rings, tolerance)
            .map(drop)
            .map_err(TestCaseError::fail),
        _ => Err(different_outcomes(a, b)),
    }
}

fn different_outcomes(a: &Result<Model, Failure>, b: &Result<Model, Failure>) -> TestCaseError {
    let polygons = |m: &Model| m.rings.len();
    TestCaseError::fail(format!(
        "not two models: {:?} vs {:?}",
        a.as_ref().map(polygons),
        b.as_ref().map(polygons)
    ))
}

/// Rejects a case whose untransformed input gets no model (`NoModel`):
/// it says nothing about invariance (that share is the certified
/// property's to bound); any other failure fails the case.
fn require_model(a: &Result<Model, Failure>) -> Result<(), TestCaseError> {
    match a {
        Ok(_) => Ok(()),
        Err(Failure::NoModel(e)) => Err(TestCaseError::reject(format!("no model: {e}"))),
        Err(Failure::Other(e)) => Err(TestCaseError::fail(e.clone())),
    }
}

/// Fails unless two certified models are close as surfaces: mean symmetric
/// distance within 1 % of the diagonal, volumes within 5 %. The modelling
/// bound for results whose combinatorics differ (see the translation test).
fn check_close(a: &Model, b: &Model) -> Result<(), TestCaseError> {
    let d = structura::tools::metrics::distances(&a.mesh, &b.mesh, Some(4000), 1);
    prop_assert!(
        d.mean <= 0.01 * d.diagonal,
        "mean distance {:e} of diagonal {:e}",
        d.mean,
        d.diagonal
    );
    prop_assert!(
        (a.volume - b.volume).abs() <= 0.05 * a.volume,
        "volumes {} vs {}",
        a.volume,
        b.volume
    );
    Ok(())
}

/// The generator's mesh of `params`; its failure fails the case (it meshed
/// 3,000 of 3,000 `wide_params` cases, measured 2026-12-14).
fn generated(params: &SynthParams) -> Result<TriangleMesh, TestCaseError> {
    generate(params)
        .map(|s| s.mesh)
        .map_err(|e| TestCaseError::fail(format!("generator: {e}")))
}

/// The share of generator buildings that may get no model (`NoModel`),
/// rounded down, so none in `make test`'s short run. Measured 2026-12-16:
/// 295 of 300 `wide_params` cases certified (`PROPTEST_RNG_SEED=5`); the
/// five are open, coarse meshes at the top of its noise range (up to 0.3
/// edge lengths).
const NO_MODEL_SHARE: f64 = 0.05;

/// Every model is certified, and so is every file it would be written as
/// (OFF, OBJ and PLY polygons, OBJ triangles, CityJSON), read back by
/// structura's readers, with the model's Euler characteristic and its
/// bounding box to the written grid. The polygon files are rendered as
/// `simplify` renders them ([`mesh_file`](structura::certify::written::mesh_file):
/// polygons that rounding bent are split when the file needs it).
/// Measured 2026-12-17 over scales 1e-9–1e6 and translations to 6e6: all
/// written files of 199 certified models of 201 cases
/// (`PROPTEST_CASES=200 PROPTEST_RNG_SEED=17`).
#[test]
fn generator_buildings_get_certified_models() {
    let (cases, certified) = (Cell::new(0u32), Cell::new(0u32));
    let mut runner = TestRunner::new(config(CASES, "certified"));
    let run = runner.run(&testing::wide_params(), |params| {
        let mesh = generated(&params)?;
        cases.set(cases.get() + 1);
        match simplify(&mesh, &Params::default()) {
            Ok(r) => {
                prop_assert!(
                    r.certificate.is_valid(),
                    "not certified: {:?}",
                    r.certificate
                );
                for (format, written) in written_certificates(&r) {
                    let written = written.map_err(|e| {
                        TestCaseError::fail(format!("{format}: cannot be read back: {e}"))
                    })?;
                    prop_assert!(
                        written.is_valid(),
                        "{format}: not certified as written: {}",
                        written.verdict()
                    );
                    prop_assert_eq!(
                        written.report.euler_characteristic,
                        r.certificate.report.euler_characteristic,
                        "{}: another Euler characteristic as written",
                        format
                    );
                    // Where it was: the file's bounding box is the model's,
                    // to the written grid (a topological certificate
                    // keeps a model written at the wrong scale).
                    let (model, file) = (
                        &r.certificate.report.bounding_box,
                        &written.report.bounding_box,
                    );
                    let extent = (0..3)
                        .map(|i| model.max[i] - model.min[i])
                        .fold(0.0, f64::max);
                    let step = structura::assembly::cityjson::grid_scale(extent);
                    let off = (0..3)
                        .map(|i| {
                            (model.min[i] - file.min[i])
                                .abs()
                                .max((model.max[i] - file.max[i]).abs())
                        })
                        .fold(0.0, f64::max);
                    prop_assert!(
                        off <= step,
                        "{}: the file's bounding box is {:?}, the model's {:?}",
                        format,
                        file,
                        model
                    );
                }
                certified.set(certified.get() + 1);
            }
            Err(structura::Error::NoModel(_)) => {}
            Err(e) => prop_assert!(false, "an error other than no model: {e}"),
        }
        Ok(())
    });
    run.unwrap();
    let (certified, cases) = (certified.get(), cases.get());
    eprintln!("{certified} of {cases} certified");
    let allowed = (NO_MODEL_SHARE * f64::from(cases)).floor();
    assert!(
        f64::from(cases - certified) <= allowed,
        "{certified} of {cases} certified"
    );
}

#[test]
fn permuting_vertices_faces_and_corners_gives_the_same_model() {
    let tally = Tally::default();
    let mut runner = TestRunner::new(config(CASES, "permutation"));
    let run = runner.run(&(testing::wide_params(), any::<u64>()), |(params, seed)| {
        let mesh = generated(&params)?;
        let a = outcome(&mesh, [0.0; 3]);
        require_model(&a)?;
        let b = outcome(&permuted(&mesh, seed), [0.0; 3]);
        tally.same_or_close(&a, &b, rounding_tolerance(&mesh))
    });
    run.unwrap();
    tally.check();
}

/// Cases of an invariance property whose models may differ beyond the
/// rounding tolerance (while staying close as surfaces): this share of
/// them, rounded down, so none in `make test`'s short runs. Measured: 1 of
/// 151 (permutation) and 0 of 150 (translation) in long runs; 9 of 9 and
/// 8 of 8 the same with `make test`'s seed.
const DIFFERENT_SHARE: f64 = 0.05;

/// How many cases an invariance property ran, and in how many the models
/// were the same within the rounding tolerance.
#[derive(Default)]
struct Tally {
    cases: Cell<u32>,
    same: Cell<u32>,
}

impl Tally {
    /// Passes when the outcomes are the same ([`check_same`]); otherwise
    /// they must agree in kind and the models as surfaces ([`check_close`]):
    /// where planes nearly meet in one point (four-plane corners fitted
    /// from noisy data), the exact arrangement's combinatorics follow the
    /// input's last bits, and so may the selected faces.
    fn same_or_close(
        &self,
        a: &Result<Model, Failure>,
        b: &Result<Model, Failure>,
        tolerance: f64,
    ) -> Result<(), TestCaseError> {
        self.cases.set(self.cases.get() + 1);
        if check_same(a, b, tolerance).is_ok() {
            self.same.set(self.same.get() + 1);
            return Ok(());
        }
        match (a, b) {
            (Ok(a), Ok(b)) => check_close(a, b),
            _ => Err(different_outcomes(a, b)),
        }
    }

    /// Fails when more than [`DIFFERENT_SHARE`] of the cases (rounded down)
    /// were not the same.
    fn check(&self) {
        let (same, cases) = (self.same.get(), self.cases.get());
        eprintln!("{same} of {cases} cases the same within the rounding tolerance");
        let allowed = (DIFFERENT_SHARE * f64::from(cases)).floor();
        assert!(
            f64::from(cases - same) <= allowed,
            "only {same} of {cases} cases the same within the rounding tolerance"
        );
    }
}

#[test]
fn translating_by_up_to_6e6_gives_the_same_model() {
    let tally = Tally::default();
    let mut runner = TestRunner::new(config(CASES, "translation"));
    let strategy = (testing::wide_params(), prop::array::uniform3(-1.0..1.0f64));
    let run = runner.run(&strategy, |(params, t)| {
        // As far as `wide_params` puts buildings of this scale.
        let t = t.map(|c| c * 6e6 * params.scale.min(1.0));
        let params = SynthParams {
            translate: [0.0; 3],
            ..params
        };
        let mesh = generated(&params)?;
        let moved = translated(&mesh, t);
        let a = outcome(&mesh, [0.0; 3]);
        require_model(&a)?;
        let b = outcome(&moved, t);
        tally.same_or_close(&a, &b, rounding_tolerance(&moved))
    });
    run.unwrap();
    tally.check();
}

/// The result's polygons exactly as written, and its energy's bits.
fn fingerprint(r: &Simplified) -> (PolygonMesh, u64) {
    (
        r.assembled.polygon_mesh(&r.scaffold),
        r.selection.energy.to_bits(),
    )
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn runs_and_thread_counts_give_identical_models() {
    let mut runner = TestRunner::new(config(CASES, "threads"));
    let run = runner.run(&testing::wide_params(), |params| {
        let mesh = generated(&params)?;
        let once = |threads| {
            in_pool(threads, || {
                simplify(&mesh, &Params::default())
                    .map(|r| fingerprint(&r))
                    .map_err(|e| e.to_string())
            })
        };
        let first = once(1);
        prop_assert_eq!(&first, &once(3), "1 thread vs 3");
        prop_assert_eq!(&first, &once(3), "a second run");
        Ok(())
    });
    run.unwrap();
}

/// Found by `translating_...` when the scaffold box was rounded outwards to
/// a power-of-two grid anchored at the origin: a translation that is not a
/// multiple of the grid moved the box relative to the building (here by up
/// to 24 units of 640), and the selected model changed: 6 vs 7 polygons,
/// volume 11.66e6 vs 9.42e6 (truth 11.69e6), while segmentation agreed to
/// 1e-14. The box is now enlarged by a pad that depends on its size only.
#[test]
fn an_arbitrary_translation_gives_the_same_model() {
    let params = SynthParams {
        kind: structura::synth::Kind::LGable,
        dimensions: Some(structura::synth::Dimensions {
            length: 14.861443171304515,
            width: 11.869282759901793,
            eave: 4.531726560517672,
            ridge: 7.645997787938135,
        }),
        seed: 7556870700786594730,
        edge_length: 18.79136248872928,
        noise: 0.000678038350301399,
        scale: 20.664204684692674,
        rotation_degrees: 69.87301919345619,
        ..SynthParams::default()
    };
    let t = [-30823.647782261545, -329320.6088364475, 610728.2761210623];
    let mesh = house(&params);
    let moved = translated(&mesh, t);
    let a = outcome(&mesh, [0.0; 3]);
    let b = outcome(&moved, t);
    check_same(&a, &b, rounding_tolerance(&moved)).unwrap();
}

/// Found by these properties: the generator failed (`FaceNotSimple`) on
/// some rotated and scaled buildings at the origin, as a model vertex at
/// the origin projected to a 2D coordinate of 6e-64, which the constrained
/// triangulation (spade) refuses below 2^-142; such remnants are now zero.
#[test]
fn generator_meshes_a_rotated_scaled_l_gable_at_the_origin() {
    let params = SynthParams {
        kind: structura::synth::Kind::LGable,
        dimensions: Some(structura::synth::Dimensions {
            length: 17.012479055882793,
            width: 12.360189120668752,
            eave: 3.088348404145653,
            ridge: 5.852524815786621,
        }),
        edge_length: 0.23731658567177893,
        rotation_degrees: 52.3580076465867,
        scale: 0.3285981223974979,
        ..SynthParams::default()
    };
    generate(&params).unwrap();
}

/// The two cases that `tests/simplify_properties.proptest-regressions` (a
/// file no test read) kept from the translation property: tiny buildings
/// (scale 0.02 to 0.1) with four-plane corners, far from the origin and
/// moved by about 1e6. Where fitted planes nearly meet in one point, the
/// exact scaffold's combinatorics may follow the input's last bits
/// (docs/robustness.md), so the models must be the same or, at least,
/// close as surfaces.
#[test]
fn tiny_far_buildings_moved_by_1e6_give_the_same_or_close_models() {
    use structura::synth::{Dimensions, Kind};
    let cases = [
        (
            SynthParams {
                kind: Kind::TGable,
                dimensions: Some(Dimensions {
                    length: 8.0,
                    width: 3.6,
                    eave: 2.5,
                    ridge: 3.13,
                }),
                seed: 21817477420074639,
                edge_length: 0.05370619897477966,
                noise: 0.003793682732452747,
                open_bottom: true,
                holes: 0.038779970464553344,
                rotation_degrees: 40.6394506079311,
                scale: 0.09634695940088694,
                translate: [4594.321319276625, -229779.783384516, 810323.0541055395],
                ..SynthParams::default()
            },
            [694902.2691657284, 732161.8436060786, 657041.3216676709],
        ),
        (
            SynthParams {
                kind: Kind::THip,
                dimensions: Some(Dimensions {
                    length: 8.0,
                    width: 5.69693392968734,
                    eave: 4.5577653685386315,
                    ridge: 6.58026022295569,
                }),
                seed: 3929964557987123439,
                edge_length: 0.014878599715431632,
                noise: 0.0036462716998691552,
                open_bottom: true,
                rotation_degrees: 344.26106122754635,
                scale: 0.02144587254281025,
                translate: [-887961.1983913138, -394668.61333818536, -482963.03834807186],
                ..SynthParams::default()
            },
            [-731433.6283571573, 837332.52365308, -916620.612529163],
        ),
    ];
    for (params, t) in cases {
        let mesh = house(&params);
        let moved = translated(&mesh, t);
        let (a, b) = (outcome(&mesh, [0.0; 3]), outcome(&moved, t));
        if check_same(&a, &b, rounding_tolerance(&moved)).is_err() {
            match (&a, &b) {
                (Ok(a), Ok(b)) => check_close(a, b).unwrap(),
                _ => panic!("{:?}: {}", params.kind, different_outcomes(&a, &b)),
            }
        }
    }
}
