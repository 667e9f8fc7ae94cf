//! Unit tests of the kernel, run once per enabled backend.

use std::cmp::Ordering;

use super::*;

fn plane<N: Number>(c: [i64; 4]) -> ExactPlane<N> {
    ExactPlane::from_coefficients(c.map(N::from_i64)).unwrap()
}

fn point<N: Number>(p: [f64; 3]) -> ExactPoint<N> {
    ExactPoint::from_f64(p).unwrap()
}

fn canonical_form_is_coprime_integers<N: Number>() {
    let half = N::parse("1/2").unwrap();
    let p = ExactPlane::from_coefficients([half.clone(), N::from_i64(3), N::zero(), half.neg()])
        .unwrap();
    assert_eq!(
        p.coefficients().clone().map(|c| c.to_string()),
        ["1", "6", "0", "-1"]
    );
    assert_eq!(p, plane([2, 12, 0, -2]));
    assert_ne!(p, plane([-1, -6, 0, 1]), "orientation is part of the plane");
    assert!(ExactPlane::<N>::from_coefficients([0, 0, 0, 1].map(N::from_i64)).is_none());
    assert!(ExactPlane::<N>::from_f64([0.0, f64::NAN, 1.0], 0.0).is_none());
}

fn degenerate_triples_have_no_point<N: Number>() {
    let (x0, x1) = (plane::<N>([1, 0, 0, 0]), plane::<N>([1, 0, 0, -1]));
    let (y, z) = (plane::<N>([0, 1, 0, 0]), plane::<N>([0, 0, 1, 0]));
    assert!(triple_point(&x0, &x1, &y).is_none(), "parallel");
    assert!(triple_point(&x0, &x0.flipped(), &y).is_none(), "coincident");
    let diagonal = plane::<N>([1, 1, 0, 0]);
    assert!(
        triple_point(&x0, &y, &diagonal).is_none(),
        "three planes through the z axis"
    );
    assert_eq!(triple_point(&x1, &y, &z).unwrap().to_f64(), [1.0, 0.0, 0.0]);
    assert!(Line::of(&x0, &x1).is_none());
}

fn one_ulp_apart_is_parallel_and_exactly_separate<N: Number>() {
    let below = ExactPlane::<N>::axis_aligned(2, 1.0);
    let above = ExactPlane::<N>::axis_aligned(2, 1.0 + f64::EPSILON);
    assert_ne!(below, above);
    assert!(Line::of(&below, &above).is_none());
    let p = point::<N>([0.25, 0.5, 1.0]);
    assert_eq!(
        (below.side(&p), above.side(&p)),
        (Sign::Zero, Sign::Negative)
    );
}

fn four_planes_through_a_point_give_one_point<N: Number>() {
    // Four planes through (1/3, −2, 7/5): every triple gives the same canonical point.
    let centre = ExactPoint {
        coords: ["1/3", "-2", "7/5"].map(|s| N::parse(s).unwrap()),
    };
    let through = |n: [i64; 3]| {
        let n = n.map(N::from_i64);
        let d = n[0]
            .mul(&centre.coords[0])
            .add(&n[1].mul(&centre.coords[1]))
            .add(&n[2].mul(&centre.coords[2]))
            .neg();
        ExactPlane::from_coefficients([n[0].clone(), n[1].clone(), n[2].clone(), d]).unwrap()
    };
    let planes = [
        through([1, 0, 0]),
        through([0, 1, 1]),
        through([3, -1, 2]),
        through([1, 1, -5]),
    ];
    let points: std::collections::HashSet<_> =
        [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3), (3, 1, 0)]
            .iter()
            .map(|&(i, j, k)| triple_point(&planes[i], &planes[j], &planes[k]).unwrap())
            .collect();
    assert_eq!(points.len(), 1);
    assert!(points.contains(&centre));
}

fn lines_order_and_coincide<N: Number>() {
    let (y, z) = (plane::<N>([0, 1, 0, -2]), plane::<N>([0, 0, 1, -3]));
    let line = Line::of(&y, &z).unwrap();
    // Direction (0,1,0) × (0,0,1) = +x.
    assert_eq!(
        line.direction().clone().map(|c| c.to_string()),
        ["1", "0", "0"]
    );
    let at = |x: i64| triple_point(&y, &z, &plane::<N>([1, 0, 0, -x])).unwrap();
    assert_eq!(line.cmp_along(&at(-5), &at(2)), Ordering::Less);
    assert_eq!(line.cmp_along(&at(2), &at(2)), Ordering::Equal);
    let same = Line::of(&z.flipped(), &plane::<N>([0, 2, 2, -10])).unwrap();
    assert!(line.coincides(&same) && same.coincides(&line));
    let shifted = Line::of(&y, &plane::<N>([0, 0, 1, -4])).unwrap();
    assert!(!line.coincides(&shifted));
}

fn frame_keeps_orientation_seen_from_the_normal<N: Number>() {
    for (normal, dropped) in [
        ([0, 0, 1], 2),
        ([0, 0, -1], 2),
        ([-3, 1, 1], 0),
        ([1, 2, -2], 1),
    ] {
        let p = plane::<N>([normal[0], normal[1], normal[2], 0]);
        let frame = Frame::of(&p);
        assert_eq!(frame.dropped, dropped);
        // u, v in the plane with u × v along the normal: CCW seen from the normal side.
        let n = p.normal();
        let helper = if dropped == 0 {
            [N::zero(), N::from_i64(1), N::zero()]
        } else {
            [N::from_i64(1), N::zero(), N::zero()]
        };
        let u = super::number::cross(&n, &helper);
        let v = super::number::cross(&n, &u);
        let o = [N::zero(), N::zero()];
        assert_eq!(
            orient2d(&o, &frame.project(&u), &frame.project(&v)),
            Sign::Positive,
            "normal {normal:?}"
        );
    }
    let slope = Frame::of(&plane::<N>([0, 3, 4, 0]));
    assert!((slope.area_factor() - 1.25).abs() < 1e-15);
}

fn angles_are_ordered_counter_clockwise<N: Number>() {
    let d = |x: i64, y: i64| [N::from_i64(x), N::from_i64(y)];
    let ring = [
        d(1, 0),
        d(2, 1),
        d(0, 3),
        d(-1, 1),
        d(-4, 0),
        d(-1, -1),
        d(0, -1),
        d(3, -1),
    ];
    for (i, a) in ring.iter().enumerate() {
        for (j, b) in ring.iter().enumerate() {
            assert_eq!(cmp_angle(a, b), i.cmp(&j), "{i} vs {j}");
        }
    }
    assert_eq!(cmp_angle(&d(2, 4), &d(1, 2)), Ordering::Equal);
}

fn box_membership_is_exact<N: Number>() {
    let b = ExactBox::<N>::from_f64([0.0, 0.0, 0.0], [1.0, 2.0, 3.0]).unwrap();
    assert_eq!(b.classify(&point([0.5, 1.0, 1.0])), BoxSide::Inside);
    assert_eq!(b.classify(&point([1.0, 1.0, 1.0])), BoxSide::Boundary);
    assert_eq!(
        b.classify(&point([1.0 + f64::EPSILON, 1.0, 1.0])),
        BoxSide::Outside
    );
    let inside = point::<N>([0.5, 1.0, 1.0]);
    assert!(b.planes().iter().all(|p| p.side(&inside) == Sign::Negative));
    let corner = triple_point(&b.planes()[1], &b.planes()[3], &b.planes()[5]).unwrap();
    assert_eq!(corner.to_f64(), [1.0, 2.0, 3.0]);
    assert!(ExactBox::<N>::from_f64([1.0, 0.0, 0.0], [0.0, 1.0, 1.0]).is_none());
}

fn conversion_to_f64_is_correctly_rounded<N: Number>() {
    let r = |s: &str| N::parse(s).unwrap().to_f64();
    assert_eq!(r("1/3"), 1.0 / 3.0);
    assert_eq!(r("-2/3"), -2.0 / 3.0);
    assert_eq!(r("0"), 0.0);
    // 2^53 + 1 is a tie between 2^53 and 2^53 + 2: ties go to even.
    assert_eq!(r("9007199254740993"), 9007199254740992.0);
    assert_eq!(r("9007199254740995"), 9007199254740996.0);
    // Just above the tie rounds up.
    assert_eq!(r("18014398509481987/2"), 9007199254740994.0);
    // Subnormals, the smallest one, and its half (a tie to 0) and a bit more.
    let tiny = format!("1/{}", num_pow2(1074));
    assert_eq!(r(&tiny), f64::from_bits(1));
    assert_eq!(r(&format!("1/{}", num_pow2(1075))), 0.0);
    assert_eq!(r(&format!("3/{}", num_pow2(1076))), f64::from_bits(1));
    assert_eq!(r(&num_pow2(1024).to_string()), f64::INFINITY);
    assert_eq!(r(&format!("-{}", num_pow2(1023))), -f64::powi(2.0, 1023));
    for x in [
        0.1,
        -1e300,
        5e-324,
        2.2250738585072014e-308,
        123456.789,
        f64::MAX,
        f64::MIN_POSITIVE / 3.0,
    ] {
        assert_eq!(N::from_f64(x).unwrap().to_f64(), x);
    }
}

/// 2^k in decimal.
fn num_pow2(k: u32) -> String {
    let mut digits = vec![1u32];
    for _ in 0..k {
        let mut carry = 0;
        for d in digits.iter_mut() {
            let v = *d * 2 + carry;
            *d = v % 10;
            carry = v / 10;
        }
        if carry > 0 {
            digits.push(carry);
        }
    }
    digits
        .iter()
        .rev()
        .map(|d| char::from(b'0' + *d as u8))
        .collect()
}

fn quantisation_moves_planes_by_at_most_the_documented_bound<N: Number>() {
    let grid = Quantisation::default();
    let (eta, eps) = (0.87 * f64::powi(2.0, -24), f64::powi(2.0, -21));
    let (normal, offset) = ([0.3, -0.4, 0.866], -1234.56789);
    let q = ExactPlane::<N>::from_f64_quantised(normal, offset, grid).unwrap();
    let (m, e) = q.to_f64();
    let length = (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
    let unit = normal.map(|c| c / length);
    let foot = unit.map(|c| -c * offset / length);
    // Points of the original plane at growing distances from the origin.
    let tangent = [unit[1], -unit[0], 0.0];
    let t_len = (tangent[0] * tangent[0] + tangent[1] * tangent[1]).sqrt();
    for s in [0.0, 10.0, 1e3, 1e5] {
        let x = [0, 1, 2].map(|i| foot[i] + s * tangent[i] / t_len);
        let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        let distance = (m[0] * x[0] + m[1] * x[1] + m[2] * x[2] + e).abs();
        let bound = (eta * r + eps) / (1.0 - eta);
        assert!(
            distance <= bound + 1e-12 * r,
            "R = {r}: {distance} > {bound}"
        );
    }
    assert!(
        q.coefficients().iter().all(|c| c.to_string().len() < 16),
        "{q:?}"
    );
}

/// A plane whose coefficients are beyond f64's range converts without
/// overflow, keeping their ratios.
fn huge_planes_convert_to_f64<N: Number>() {
    // Coprime, so the canonical form keeps them as they are.
    let big = N::parse(&format!("3{}1", "0".repeat(399))).unwrap();
    let four = N::parse(&format!("4{}", "0".repeat(400))).unwrap();
    let offset = N::parse(&format!("-5{}", "0".repeat(400))).unwrap();
    let plane = ExactPlane::from_coefficients([big, four, N::zero(), offset]).unwrap();
    assert!(plane.coefficients()[0].to_f64().is_infinite());
    let (normal, d) = plane.to_f64();
    assert!(
        (normal[0] - 0.6).abs() < 1e-15 && (normal[1] - 0.8).abs() < 1e-15,
        "{normal:?}"
    );
    assert_eq!(normal[2], 0.0);
    assert!((d + 1.0).abs() < 1e-15, "{d}");
}

macro_rules! for_each_backend {
    ($($test:ident),* $(,)?) => {
        $(
            mod $test {
                #[cfg(feature = "rug")]
                #[test]
                fn rug() {
                    super::$test::<super::RugRational>();
                }
                #[cfg(feature = "num-rational")]
                #[test]
                fn num_rational() {
                    super::$test::<super::BigRational>();
                }
            }
        )*
    };
}

for_each_backend!(
    canonical_form_is_coprime_integers,
    degenerate_triples_have_no_point,
    one_ulp_apart_is_parallel_and_exactly_separate,
    four_planes_through_a_point_give_one_point,
    lines_order_and_coincide,
    frame_keeps_orientation_seen_from_the_normal,
    angles_are_ordered_counter_clockwise,
    box_membership_is_exact,
    conversion_to_f64_is_correctly_rounded,
    quantisation_moves_planes_by_at_most_the_documented_bound,
    huge_planes_convert_to_f64,
);
