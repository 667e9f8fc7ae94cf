//! Exact kernel throughput: triple points, side tests and ordering along a
//! line, per backend, against plain f64 (which is fast but not exact).
//!
//! Run: `cargo bench --bench kernel --all-features`; figures are recorded in
//! docs/benchmarks.md.

use divan::Bencher;
use divan::counter::ItemsCount;
use structura::exact::filter::{bounded3, counted};
use structura::exact::{ApproxPlane, ExactPlane, ExactPoint, Line, Number, triple_point};

fn main() {
    divan::main();
}

const N: usize = 256;

/// Fitted-plane-like inputs: unit normals and offsets of building size, as f64.
fn planes() -> Vec<([f64; 3], f64)> {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..N)
        .map(|_| {
            let n = [next(), next(), next()];
            let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            (n.map(|c| c / l), next() * 50.0)
        })
        .collect()
}

fn triples() -> Vec<[usize; 3]> {
    (0..N)
        .map(|i| [i, (i * 7 + 1) % N, (i * 13 + 5) % N])
        .collect()
}

fn exact_planes<T: Number>() -> Vec<ExactPlane<T>> {
    planes()
        .iter()
        .map(|(n, d)| ExactPlane::from_f64(*n, *d).unwrap())
        .collect()
}

#[divan::bench(types = [structura::exact::RugRational, structura::exact::BigRational])]
fn triple_points<T: Number>(bencher: Bencher) {
    let p = exact_planes::<T>();
    let t = triples();
    bencher.counter(ItemsCount::new(t.len())).bench(|| {
        t.iter()
            .filter_map(|&[i, j, k]| triple_point(&p[i], &p[j], &p[k]))
            .count()
    });
}

#[divan::bench]
fn triple_points_f64(bencher: Bencher) {
    let p = planes();
    let t = triples();
    bencher.counter(ItemsCount::new(t.len())).bench(|| {
        t.iter()
            .map(|&[i, j, k]| f64_triple(&p[i], &p[j], &p[k]))
            .sum::<f64>()
    });
}

fn f64_triple(a: &([f64; 3], f64), b: &([f64; 3], f64), c: &([f64; 3], f64)) -> f64 {
    let m = [a.0, b.0, c.0];
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    let rhs = [-a.1, -b.1, -c.1];
    (0..3)
        .map(|col| {
            let mut r = m;
            (0..3).for_each(|row| r[row][col] = rhs[row]);
            det(r) / d
        })
        .sum()
}

/// Triple points of the benchmark planes, as side-test probes.
fn probes<T: Number>(p: &[ExactPlane<T>]) -> Vec<ExactPoint<T>> {
    triples()
        .iter()
        .filter_map(|&[i, j, k]| triple_point(&p[i], &p[j], &p[k]))
        .collect()
}

#[divan::bench(types = [structura::exact::RugRational, structura::exact::BigRational])]
fn side_tests<T: Number>(bencher: Bencher) {
    let p = exact_planes::<T>();
    let q = probes(&p);
    bencher.counter(ItemsCount::new(q.len())).bench(|| {
        q.iter()
            .zip(p.iter().rev())
            .map(|(x, plane)| plane.side(x) as u8 as usize)
            .sum::<usize>()
    });
}

#[divan::bench]
fn side_tests_f64(bencher: Bencher) {
    let p = planes();
    let q: Vec<[f64; 3]> = probes(&exact_planes::<structura::exact::Rational>())
        .iter()
        .map(ExactPoint::to_f64)
        .collect();
    bencher.counter(ItemsCount::new(q.len())).bench(|| {
        q.iter()
            .zip(p.iter().rev())
            .filter(|(x, (n, d))| n[0] * x[0] + n[1] * x[1] + n[2] * x[2] + d > 0.0)
            .count()
    });
}

/// Points on line(p0, p1): its crossings with every other plane.
fn on_line<T: Number>(p: &[ExactPlane<T>]) -> (Line<T>, Vec<ExactPoint<T>>) {
    let line = Line::of(&p[0], &p[1]).unwrap();
    let points = p[2..]
        .iter()
        .filter_map(|c| triple_point(&p[0], &p[1], c))
        .collect();
    (line, points)
}

#[divan::bench(types = [structura::exact::RugRational, structura::exact::BigRational])]
fn line_ordering<T: Number>(bencher: Bencher) {
    let p = exact_planes::<T>();
    let (line, points) = on_line(&p);
    let pairs = points.len() - 1;
    bencher.counter(ItemsCount::new(pairs)).bench(|| {
        points
            .windows(2)
            .filter(|w| line.cmp_along(&w[0], &w[1]).is_lt())
            .count()
    });
}

#[divan::bench]
fn line_ordering_f64(bencher: Bencher) {
    let exact = exact_planes::<structura::exact::Rational>();
    let (line, points) = on_line(&exact);
    let dir = line.direction().clone().map(|c| c.to_f64());
    let points: Vec<[f64; 3]> = points.iter().map(ExactPoint::to_f64).collect();
    bencher
        .counter(ItemsCount::new(points.len() - 1))
        .bench(|| {
            let along = |x: &[f64; 3]| dir[0] * x[0] + dir[1] * x[1] + dir[2] * x[2];
            points
                .windows(2)
                .filter(|w| along(&w[0]) < along(&w[1]))
                .count()
        });
}

/// Side tests through the filter (`ExactPlane::side_filtered`): the planes
/// and points rounded once, as the scaffold and the partition keep them.
#[divan::bench]
fn side_tests_filtered(bencher: Bencher) {
    let p = exact_planes::<structura::exact::Rational>();
    let approx: Vec<ApproxPlane> = p.iter().map(ApproxPlane::of).collect();
    let q = probes(&p);
    let rounded: Vec<[f64; 3]> = q.iter().map(ExactPoint::to_f64).collect();
    let (_, counts) = counted(|| side_pass(&p, &approx, &q, &rounded));
    eprintln!("side_tests_filtered: {counts:?}");
    bencher
        .counter(ItemsCount::new(q.len()))
        .bench(|| side_pass(&p, &approx, &q, &rounded));
}

fn side_pass(
    p: &[ExactPlane<structura::exact::Rational>],
    approx: &[ApproxPlane],
    q: &[ExactPoint<structura::exact::Rational>],
    rounded: &[[f64; 3]],
) -> usize {
    (0..q.len())
        .map(|i| {
            let j = p.len() - 1 - i % p.len();
            p[j].side_filtered(&approx[j], &q[i], rounded[i]) as u8 as usize
        })
        .sum()
}

/// Ordering along a line through the filter (`Line::cmp_along_filtered`).
#[divan::bench]
fn line_ordering_filtered(bencher: Bencher) {
    let exact = exact_planes::<structura::exact::Rational>();
    let (line, points) = on_line(&exact);
    let direction = bounded3(line.direction());
    let rounded: Vec<[f64; 3]> = points.iter().map(ExactPoint::to_f64).collect();
    let pass = || {
        (1..points.len())
            .filter(|&k| {
                let (a, b) = ((&points[k - 1], rounded[k - 1]), (&points[k], rounded[k]));
                line.cmp_along_filtered(&direction, a, b).is_lt()
            })
            .count()
    };
    let (_, counts) = counted(pass);
    eprintln!("line_ordering_filtered: {counts:?}");
    bencher
        .counter(ItemsCount::new(points.len() - 1))
        .bench(pass);
}
