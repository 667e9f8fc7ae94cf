//! Property tests of `simplify` over random generator buildings (needs
//! `--features testing`): every kind, noise, holes, open bottom, rotation,
//! translation up to 1e6 and scale 1e-2 to 1e3 (`synth::testing::wide_params`).
//!
//! - It never panics: a certified model or a typed error, and most cases
//!   give a model.
//! - Permuting the input's vertices, faces and each triangle's corners
//!   gives the same model up to vertex and polygon order, vertices within
//!   [`rounding_tolerance`]: the fitted planes sum the same points in
//!   another order, so they differ in their last bits; nothing else may.
//! - Translating the input by up to 1e6 and the result back gives the same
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
use structura::params::Params;
use structura::simplify::{Simplified, simplify};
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

/// The outcome of one run: the model, or the error's text.
fn outcome(mesh: &TriangleMesh, shift: Point3) -> Result<Model, String> {
    match simplify(mesh, &Params::default()) {
        Ok(r) if r.certificate.is_valid() => Ok(Model {
            rings: rings(&r, shift),
            mesh: translated(&r.mesh, shift.map(|c| -c)),
            volume: r.certificate.report.volume.unwrap_or(f64::NAN),
        }),
        Ok(r) => Err(format!("not certified: {:?}", r.certificate)),
        Err(e) => Err(e.to_string()),
    }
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

/// Fails unless two outcomes are the same: both models equal by
/// [`same_model`] within `tolerance`, or both the same error.
fn check_same(
    a: &Result<Model, String>,
    b: &Result<Model, String>,
    tolerance: f64,
) -> Result<(), TestCaseError> {
    match (a, b) {
        (Ok(a), Ok(b)) => same_model(&a.rings, &b.rings, tolerance)
            .map(drop)
            .map_err(TestCaseError::fail),
        (Err(a), Err(b)) if a == b => Ok(()),
        _ => Err(different_outcomes(a, b)),
    }
}

fn different_outcomes(a: &Result<Model, String>, b: &Result<Model, String>) -> TestCaseError {
    let polygons = |m: &Model| m.rings.len();
    TestCaseError::fail(format!(
        "different outcomes: {:?} vs {:?}",
        a.as_ref().map(polygons),
        b.as_ref().map(polygons)
    ))
}

/// Fails unless two certified models are close as surfaces: mean symmetric
/// distance within 1 % of the diagonal, volumes within 5 %. The modelling
/// bound for results whose combinatorics differ (see the translation test).
fn check_close(a: &Model, b: &Model) -> Result<(), TestCaseError> {
    let d = structura::metrics::distances(&a.mesh, &b.mesh, Some(4000), 1);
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

#[test]
fn simplify_gives_a_certified_model_or_a_typed_error_and_mostly_a_model() {
    let (cases, certified) = (Cell::new(0), Cell::new(0));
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
                certified.set(certified.get() + 1);
            }
            // A typed error by construction; its message must say something.
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
        Ok(())
    });
    run.unwrap();
    eprintln!("{} of {} certified", certified.get(), cases.get());
    // Generator buildings are what the method is for: errors are the exception.
    assert!(
        2 * certified.get() >= cases.get(),
        "{} of {} certified",
        certified.get(),
        cases.get()
    );
}

#[test]
fn permuting_vertices_faces_and_corners_gives_the_same_model() {
    let tally = Tally::default();
    let mut runner = TestRunner::new(config(CASES, "permutation"));
    let run = runner.run(&(testing::wide_params(), any::<u64>()), |(params, seed)| {
        let mesh = generated(&params)?;
        let a = outcome(&mesh, [0.0; 3]);
        let b = outcome(&permuted(&mesh, seed), [0.0; 3]);
        tally.same_or_close(&a, &b, rounding_tolerance(&mesh))
    });
    run.unwrap();
    tally.check();
}

/// Cases of an invariance property whose models may differ beyond the
/// rounding tolerance: this share of them, or one. Measured: 1 of 151
/// (permutation) and 0 of 150 (translation) in long runs.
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
        a: &Result<Model, String>,
        b: &Result<Model, String>,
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

    /// Fails when more than [`DIFFERENT_SHARE`] of the cases (or more than
    /// one, in a short run) were not the same.
    fn check(&self) {
        let (same, cases) = (self.same.get(), self.cases.get());
        eprintln!("{same} of {cases} cases the same within the rounding tolerance");
        let allowed = (DIFFERENT_SHARE * f64::from(cases)).max(1.0);
        assert!(
            f64::from(cases - same) <= allowed,
            "only {same} of {cases} cases the same within the rounding tolerance"
        );
    }
}

#[test]
fn translating_by_up_to_1e6_gives_the_same_model() {
    let tally = Tally::default();
    let mut runner = TestRunner::new(config(CASES, "translation"));
    let strategy = (testing::wide_params(), prop::array::uniform3(-1e6..1e6f64));
    let run = runner.run(&strategy, |(params, t)| {
        let params = SynthParams {
            translate: [0.0; 3],
            ..params
        };
        let mesh = generated(&params)?;
        let moved = translated(&mesh, t);
        let a = outcome(&mesh, [0.0; 3]);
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
