//! Properties of the exact kernel, checked on every enabled backend, and
//! agreement between the backends.

use std::cmp::Ordering;
use std::collections::HashSet;

use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use structura::exact::{ExactPlane, ExactPoint, Line, Number, Sign, triple_point};

type Plane64 = ([f64; 3], f64);

fn f64_plane() -> impl Strategy<Value = Plane64> {
    ([-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64], -100.0..100.0f64)
        .prop_filter("non-zero normal", |(n, _)| n.iter().any(|c| c.abs() > 1e-3))
}

fn int_normal() -> impl Strategy<Value = [i64; 3]> {
    [-9..=9i64, -9..=9i64, -9..=9i64].prop_filter("non-zero", |n| n.iter().any(|&c| c != 0))
}

fn rational_point() -> impl Strategy<Value = [(i64, i64); 3]> {
    [
        (-1000..1000i64, 1..100i64),
        (-1000..1000i64, 1..100i64),
        (-1000..1000i64, 1..100i64),
    ]
}

fn exact<N: Number>((n, d): &Plane64) -> ExactPlane<N> {
    ExactPlane::from_f64(*n, *d).unwrap()
}

fn ratio<N: Number>((p, q): (i64, i64)) -> N {
    N::from_i64(p).div(&N::from_i64(q))
}

fn through<N: Number>(point: &ExactPoint<N>, n: [i64; 3]) -> ExactPlane<N> {
    let n = n.map(N::from_i64);
    let d = (0..3)
        .fold(N::zero(), |acc, i| acc.add(&n[i].mul(&point.coords[i])))
        .neg();
    ExactPlane::from_coefficients([n[0].clone(), n[1].clone(), n[2].clone(), d]).unwrap()
}

fn triple_point_lies_on_its_planes_in_any_order<N: Number>(
    planes: &[Plane64; 3],
) -> Result<(), TestCaseError> {
    let p = planes.each_ref().map(exact::<N>);
    let first = triple_point(&p[0], &p[1], &p[2]);
    for [i, j, k] in [[0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]] {
        prop_assert_eq!(&triple_point(&p[i], &p[j], &p[k]), &first);
    }
    match first {
        Some(point) => prop_assert!(p.iter().all(|plane| plane.contains(&point))),
        None => {
            // Dependent normals: the triple product is exactly zero.
            let n = p.each_ref().map(|plane| plane.normal());
            let cross = [
                n[1][1].mul(&n[2][2]).sub(&n[1][2].mul(&n[2][1])),
                n[1][2].mul(&n[2][0]).sub(&n[1][0].mul(&n[2][2])),
                n[1][0].mul(&n[2][1]).sub(&n[1][1].mul(&n[2][0])),
            ];
            let triple = (0..3).fold(N::zero(), |acc, i| acc.add(&n[0][i].mul(&cross[i])));
            prop_assert!(triple.is_zero());
        }
    }
    Ok(())
}

fn no_point_for_dependent_normals<N: Number>(planes: &[Plane64; 3]) -> Result<(), TestCaseError> {
    let p = planes.each_ref().map(exact::<N>);
    prop_assert!(triple_point(&p[0], &p[1], &p[2]).is_none());
    prop_assert!(triple_point(&p[2], &p[0], &p[1]).is_none());
    Ok(())
}

fn planes_through_one_point_give_one_point<N: Number>(
    centre: [(i64, i64); 3],
    normals: &[[i64; 3]],
) -> Result<(), TestCaseError> {
    let centre = ExactPoint {
        coords: centre.map(ratio::<N>),
    };
    let planes: Vec<_> = normals.iter().map(|&n| through(&centre, n)).collect();
    let mut points = HashSet::new();
    for i in 0..planes.len() {
        for j in i + 1..planes.len() {
            for k in j + 1..planes.len() {
                points.extend(triple_point(&planes[i], &planes[j], &planes[k]));
            }
        }
    }
    prop_assert!(points.len() <= 1, "{} distinct points", points.len());
    if let Some(p) = points.iter().next() {
        prop_assert_eq!(p, &centre);
    }
    Ok(())
}

fn order_along_a_line_is_total_and_matches_f64<N: Number>(
    pair: &[Plane64; 2],
    cuts: &[Plane64],
) -> Result<(), TestCaseError> {
    let [a, b] = pair.each_ref().map(exact::<N>);
    let Some(line) = Line::of(&a, &b) else {
        return Ok(());
    };
    let mut points: Vec<ExactPoint<N>> = cuts
        .iter()
        .filter_map(|c| triple_point(&a, &b, &exact(c)))
        .collect();
    points.sort_by(|p, q| line.cmp_along(p, q));
    let dir = line.direction().clone().map(|c| c.to_f64());
    let along = |p: &ExactPoint<N>| {
        let f = p.to_f64();
        dir[0] * f[0] + dir[1] * f[1] + dir[2] * f[2]
    };
    for (i, p) in points.iter().enumerate() {
        for q in &points[i..] {
            prop_assert_ne!(line.cmp_along(p, q), Ordering::Greater);
            prop_assert_eq!(line.cmp_along(q, p), line.cmp_along(p, q).reverse());
            let (s, t) = (along(p), along(q));
            if (t - s).abs() > 1e-6 * (s.abs() + t.abs() + 1.0) {
                prop_assert!(s < t, "f64 disagrees: {} vs {}", s, t);
            }
        }
    }
    Ok(())
}

fn sides_match_f64_away_from_zero<N: Number>(
    (n, d): &Plane64,
    p: [f64; 3],
) -> Result<(), TestCaseError> {
    let plane = exact::<N>(&(*n, *d));
    let value = n[0] * p[0] + n[1] * p[1] + n[2] * p[2] + d;
    let scale = n.iter().zip(&p).map(|(a, b)| (a * b).abs()).sum::<f64>() + d.abs();
    let side = plane.side(&ExactPoint::from_f64(p).unwrap());
    if value.abs() > 1e-12 * scale {
        prop_assert_eq!(
            side,
            if value > 0.0 {
                Sign::Positive
            } else {
                Sign::Negative
            }
        );
    }
    Ok(())
}

fn near_degenerate_inputs_give_exact_answers<N: Number>(
    base: &[Plane64; 3],
    offset: f64,
) -> Result<(), TestCaseError> {
    // Large coordinates, then a plane 1 ulp away from another, then a normal 1 ulp off parallel.
    let far = base.map(|(n, d)| (n, d * 1e4 + offset));
    let mut ulp_apart = far;
    ulp_apart[1] = (far[0].0, far[0].1.next_up());
    let mut nearly_parallel = far;
    let mut tilted = far[0].0;
    tilted[0] = tilted[0].next_up();
    nearly_parallel[1] = (tilted, far[0].1);
    for planes in [far, ulp_apart, nearly_parallel] {
        let p = planes.each_ref().map(exact::<N>);
        if let Some(point) = triple_point(&p[0], &p[1], &p[2]) {
            prop_assert!(p.iter().all(|plane| plane.contains(&point)));
            prop_assert!(point.to_f64().iter().all(|c| !c.is_nan()));
        }
    }
    let p = ulp_apart.each_ref().map(exact::<N>);
    prop_assert!(
        triple_point(&p[0], &p[1], &p[2]).is_none(),
        "parallel planes 1 ulp apart meet nowhere"
    );
    prop_assert!(Line::of(&p[0], &p[1]).is_none());
    let q = nearly_parallel.each_ref().map(exact::<N>);
    prop_assert!(
        Line::of(&q[0], &q[1]).is_some(),
        "1 ulp off parallel still has a line"
    );
    Ok(())
}

/// Everything the kernel computes on these planes, as text.
#[cfg(all(feature = "rug", feature = "num-rational"))]
fn transcript<N: Number>(planes: &[Plane64], probe: [f64; 3]) -> Vec<String> {
    let p: Vec<ExactPlane<N>> = planes.iter().map(exact).collect();
    let probe = ExactPoint::<N>::from_f64(probe).unwrap();
    let mut out = Vec::new();
    for (i, a) in p.iter().enumerate() {
        out.push(format!(
            "{:?} {:?}",
            a.coefficients()
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>(),
            a.side(&probe)
        ));
        for b in &p[i + 1..] {
            out.push(format!(
                "{:?}",
                Line::of(a, b).map(|l| l
                    .direction()
                    .iter()
                    .map(|c| c.to_string())
                    .collect::<Vec<_>>())
            ));
            for c in &p {
                let point = triple_point(a, b, c);
                out.push(format!(
                    "{:?}",
                    point.as_ref().map(|q| (
                        q.coords.iter().map(|c| c.to_string()).collect::<Vec<_>>(),
                        q.to_f64()
                    ))
                ));
            }
        }
    }
    out
}

macro_rules! on_every_backend {
    ($check:ident($($arg:expr),*)) => {{
        #[cfg(feature = "rug")]
        $check::<structura::exact::RugRational>($($arg),*)?;
        #[cfg(feature = "num-rational")]
        $check::<structura::exact::BigRational>($($arg),*)?;
    }};
}

proptest! {
    #![proptest_config(ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct("proptest-regressions/exact_kernel.txt"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn triple_points_lie_on_their_planes(planes in [f64_plane(), f64_plane(), f64_plane()]) {
        on_every_backend!(triple_point_lies_on_its_planes_in_any_order(&planes));
    }

    #[test]
    fn dependent_triples_have_no_point(a in int_normal(), b in int_normal(), s in -3..=3i64, t in -3..=3i64, d in [-50.0..50.0f64, -50.0..50.0f64, -50.0..50.0f64]) {
        // c's normal is s·a + t·b: small integers, exact in f64.
        let c = [0, 1, 2].map(|i| s * a[i] + t * b[i]);
        prop_assume!(c.iter().any(|&x| x != 0));
        let planes = [(a, d[0]), (b, d[1]), (c, d[2])].map(|(n, d)| (n.map(|x| x as f64), d));
        on_every_backend!(no_point_for_dependent_normals(&planes));
    }

    #[test]
    fn many_planes_through_a_rational_point_meet_there(centre in rational_point(), normals in prop::collection::vec(int_normal(), 4..8)) {
        on_every_backend!(planes_through_one_point_give_one_point(centre, &normals));
    }

    #[test]
    fn points_along_a_line_are_totally_ordered(pair in [f64_plane(), f64_plane()], cuts in prop::collection::vec(f64_plane(), 2..10)) {
        on_every_backend!(order_along_a_line_is_total_and_matches_f64(&pair, &cuts));
    }

    #[test]
    fn sides_agree_with_f64_when_far_from_zero(plane in f64_plane(), p in [-1e3..1e3f64, -1e3..1e3f64, -1e3..1e3f64]) {
        on_every_backend!(sides_match_f64_away_from_zero(&plane, p));
    }

    #[test]
    fn near_degenerate_inputs_never_panic(base in [f64_plane(), f64_plane(), f64_plane()], offset in 9e5..1.1e6f64) {
        on_every_backend!(near_degenerate_inputs_give_exact_answers(&base, offset));
    }

    #[cfg(all(feature = "rug", feature = "num-rational"))]
    #[test]
    fn backends_agree(planes in prop::collection::vec(f64_plane(), 3..6), probe in [-1e3..1e3f64, -1e3..1e3f64, -1e3..1e3f64]) {
        use structura::exact::{BigRational, RugRational};
        prop_assert_eq!(transcript::<RugRational>(&planes, probe), transcript::<BigRational>(&planes, probe));
    }
}

#[test]
fn four_box_and_roof_planes_meet_in_one_corner() {
    // A hip roof corner: two roof planes and two walls through (0, 0, 3).
    fn check<N: Number>() {
        let p = |n: [f64; 3], d: f64| ExactPlane::<N>::from_f64(n, d).unwrap();
        let planes = [
            p([0.0, -1.0, 1.0], -3.0),
            p([-1.0, 0.0, 1.0], -3.0),
            p([-1.0, 0.0, 0.0], 0.0),
            p([0.0, -1.0, 0.0], 0.0),
        ];
        let corners: HashSet<_> = [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]
            .iter()
            .filter_map(|&[i, j, k]| triple_point(&planes[i], &planes[j], &planes[k]))
            .collect();
        assert_eq!(corners.len(), 1);
        assert_eq!(corners.iter().next().unwrap().to_f64(), [0.0, 0.0, 3.0]);
    }
    #[cfg(feature = "rug")]
    check::<structura::exact::RugRational>();
    #[cfg(feature = "num-rational")]
    check::<structura::exact::BigRational>();
}
