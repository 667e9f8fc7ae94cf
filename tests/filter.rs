//! The exact kernel's filters (`structura::exact::filter`) never change an
//! answer: each filtered predicate agrees with its exact version on
//! random and degenerate inputs, and `structura simplify` writes the same
//! files and the same report (but for the run's times and kernel
//! counters) with the filters on and off (`STRUCTURA_FILTERS=off`).

use std::path::Path;
use std::process::Command;

use proptest::prelude::*;
use structura::exact::filter::{bounded3, counted};
use structura::exact::{
    ApproxPlane, ExactPlane, ExactPoint, Line, Number, Rational, area_sign_filtered, cmp_angle,
    cmp_angle_filtered, sides, triple_point,
};

/// Planes as a fit gives them (f64 normals and offsets), sometimes a
/// copy of another nudged by one ulp, sometimes with coefficients beyond
/// f64's range, so that exact zeros, near-zeros and overflow all occur.
fn planes(seed: u64, n: usize) -> Vec<ExactPlane<Rational>> {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut planes: Vec<ExactPlane<Rational>> = Vec::new();
    while planes.len() < n {
        let kind = (next().abs() * 4.0) as usize;
        let plane = match (kind, planes.last()) {
            (0, Some(last)) => {
                let ([a, b, c], d) = last.to_f64();
                ExactPlane::from_f64([a, f64::from_bits(b.to_bits() + 1), c], d)
            }
            (1, _) => ExactPlane::from_f64(
                [next().round(), next().round(), next().round()],
                (next() * 4.0).round(),
            ),
            (2, _) => {
                let big = Rational::parse(&format!("1{}", "0".repeat(330))).unwrap();
                let c = [next(), next(), next(), next()].map(|x| Rational::from_f64(x).unwrap());
                ExactPlane::from_coefficients([
                    c[0].mul(&big),
                    c[1].clone(),
                    c[2].clone(),
                    c[3].mul(&big),
                ])
            }
            _ => ExactPlane::from_f64([next(), next(), next()], next() * 50.0),
        };
        planes.extend(plane);
    }
    planes
}

/// Every triple point of the planes.
fn points(planes: &[ExactPlane<Rational>]) -> Vec<ExactPoint<Rational>> {
    let n = planes.len();
    let mut points = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                points.extend(triple_point(&planes[i], &planes[j], &planes[k]));
            }
        }
    }
    points
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn filtered_predicates_agree_with_the_exact_ones(seed in any::<u64>()) {
        let planes = planes(seed, 7);
        let points = points(&planes);
        let approx: Vec<ApproxPlane> = planes.iter().map(ApproxPlane::of).collect();
        let rounded: Vec<[f64; 3]> = points.iter().map(ExactPoint::to_f64).collect();
        let (checked, counts) = counted(|| -> Result<(), TestCaseError> {
            for (q, plane) in planes.iter().enumerate() {
                for (p, point) in points.iter().enumerate() {
                    prop_assert_eq!(plane.side_filtered(&approx[q], point, rounded[p]), plane.side(point));
                }
            }
            for (i, a) in planes.iter().enumerate() {
                for b in &planes[i + 1..] {
                    let Some(line) = Line::of(a, b) else { continue };
                    let direction = bounded3(line.direction());
                    let on: Vec<usize> = (0..points.len()).filter(|&p| line.contains(&points[p])).collect();
                    for &p in &on {
                        for &q in &on {
                            let filtered = line.cmp_along_filtered(&direction, (&points[p], rounded[p]), (&points[q], rounded[q]));
                            prop_assert_eq!(filtered, line.cmp_along(&points[p], &points[q]));
                        }
                        for (c, plane) in planes.iter().enumerate() {
                            let lazy = line.cmp_crossing(&direction, (plane, &approx[c]), (&points[p], rounded[p]));
                            let crossing = triple_point(a, b, plane);
                            let exact = crossing.map(|x| line.cmp_along(&points[p], &x));
                            prop_assert_eq!(lazy, exact);
                        }
                    }
                }
            }
            Ok(())
        });
        checked?;
        // Every side test above was counted once, decided in f64 or not
        // (not every seed lets the filter decide: coefficients beyond f64 never do).
        let sides = (planes.len() * points.len()) as u64;
        prop_assert!(counts.filtered + counts.exact >= sides, "{:?}, {} side tests", counts, sides);
    }

    #[test]
    fn filtered_angles_and_areas_agree_with_the_exact_ones(seed in any::<u64>()) {
        let planes = planes(seed, 6);
        let points = points(&planes);
        // 2D points: the first two coordinates (exact), with their roundings.
        let flat: Vec<[Rational; 2]> = points.iter().map(|p| [p.coords[0].clone(), p.coords[1].clone()]).collect();
        let rounded: Vec<[f64; 2]> = flat.iter().map(|p| p.clone().map(|c| c.to_f64())).collect();
        let at = |i: usize| (&flat[i], rounded[i]);
        let n = flat.len();
        for i in 0..n {
            for j in 0..n {
                for k in 0..n.min(12) {
                    if i == j || i == k {
                        continue;
                    }
                    // Directions between the points (nearly parallel ones
                    // among them), exact and correctly rounded.
                    let exact = |a: usize, b: usize| [0, 1].map(|c| flat[b][c].sub(&flat[a][c]));
                    let (u, v) = (exact(i, j), exact(i, k));
                    let round = |d: &[Rational; 2]| d.clone().map(|c| c.to_f64());
                    let expected = cmp_angle(&u, &v);
                    prop_assert_eq!(cmp_angle_filtered((&u, round(&u)), (&v, round(&v))), expected);
                }
            }
        }
        for window in (0..n).collect::<Vec<_>>().windows(4) {
            let exact: Rational = (0..4).fold(Rational::zero(), |acc, k| {
                let (p, q) = (&flat[window[k]], &flat[window[(k + 1) % 4]]);
                acc.add(&p[0].mul(&q[1]).sub(&p[1].mul(&q[0])))
            });
            let corners: Vec<_> = window.iter().map(|&v| at(v)).collect();
            let filtered = area_sign_filtered(sides(&corners));
            prop_assert_eq!(filtered, exact.sign());
        }
    }
}

#[test]
fn the_filter_decides_most_side_tests_and_never_a_zero() {
    // Four planes through one corner, and a fifth elsewhere: the corner lies
    // exactly on four planes (zeros: only the exact test can say so).
    let plane =
        |c: [i64; 4]| ExactPlane::<Rational>::from_coefficients(c.map(Rational::from_i64)).unwrap();
    let planes = [
        plane([1, 0, 0, -1]),
        plane([0, 1, 0, -1]),
        plane([0, 0, 1, -1]),
        plane([1, 1, 1, -3]),
        plane([3, -1, 2, 7]),
    ];
    let corner = triple_point(&planes[0], &planes[1], &planes[2]).unwrap();
    let rounded = corner.to_f64();
    let (sides, counts) = counted(|| {
        planes
            .iter()
            .map(|p| p.side_filtered(&ApproxPlane::of(p), &corner, rounded))
            .collect::<Vec<_>>()
    });
    let exact: Vec<_> = planes.iter().map(|p| p.side(&corner)).collect();
    assert_eq!(sides, exact);
    assert_eq!((counts.filtered, counts.exact), (1, 4), "{counts:?}");
}

fn structura(dir: &Path, filters: bool, args: &[&str]) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_structura"));
    command.current_dir(dir).args(args);
    if !filters {
        command.env("STRUCTURA_FILTERS", "off");
    }
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The report without what describes the run rather than the result.
fn result_part(report: &Path) -> (serde_json::Value, serde_json::Value) {
    let mut value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report).unwrap()).unwrap();
    let map = value.as_object_mut().unwrap();
    map.remove("times_seconds");
    for part in map["selection_parts"].as_array_mut().unwrap() {
        part.as_object_mut().unwrap().remove("seconds");
    }
    let kernel = map.remove("kernel").unwrap();
    (value, kernel)
}

#[test]
fn simplify_writes_the_same_files_with_the_filters_off() {
    let work = tempfile::tempdir().unwrap();
    let mut inputs: Vec<(String, std::path::PathBuf)> = Vec::new();
    for (kind, noise) in [
        ("hip", "0"),
        ("l-hip", "0.05"),
        ("chimney-dormer", "0"),
        ("t-hip", "0.05"),
    ] {
        let name = format!("{kind}-{noise}.off");
        structura(
            work.path(),
            true,
            &[
                "synth", "--kind", kind, "--seed", "2", "--noise", noise, "-o", &name,
            ],
        );
        inputs.push((name.clone(), work.path().join(name)));
    }
    if let Some(real) = crate::common::shared_data("real/easy3d-building.off") {
        inputs.push(("easy3d-building".into(), real));
    }
    for (name, input) in &inputs {
        for extent in ["local", "box"] {
            let mut results = Vec::new();
            for filters in [true, false] {
                let dir = work.path().join(format!("{name}-{extent}-{filters}"));
                std::fs::create_dir(&dir).unwrap();
                let input = input.to_str().unwrap();
                for output in ["out.obj", "out.city.json"] {
                    structura(
                        &dir,
                        filters,
                        &[
                            "simplify",
                            input,
                            "--extent",
                            extent,
                            "-o",
                            output,
                            "--report",
                            "report.json",
                            "-q",
                        ],
                    );
                }
                let files =
                    ["out.obj", "out.city.json"].map(|f| std::fs::read(dir.join(f)).unwrap());
                let (report, kernel) = result_part(&dir.join("report.json"));
                assert_eq!(kernel["filters"], filters);
                if !filters {
                    assert_eq!(kernel["filtered"], 0, "{name} {extent}: {kernel}");
                }
                results.push((files, report, kernel));
            }
            let (on, off) = (&results[0], &results[1]);
            assert!(
                on.0 == off.0,
                "{name} --extent {extent}: the files differ with the filters off"
            );
            assert_eq!(on.1, off.1, "{name} --extent {extent}: the reports differ");
            let decided = on.2["filtered"].as_u64().unwrap();
            assert!(
                decided > 0,
                "{name} {extent}: the filters decided nothing: {}",
                on.2
            );
        }
    }
}
