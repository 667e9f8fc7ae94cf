//! Cross-check against CGAL: `tests/cgal/kernel_check.cpp`, built once with
//! g++ against Debian's libcgal-dev (which `make test` installs), computes
//! triple points and side tests with CGAL's
//! Exact_predicates_exact_constructions_kernel on the same planes, written
//! as exact rationals; the answers must be identical to ours.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;

use structura::exact::{ExactPlane, ExactPoint, Number, Sign, triple_point};

/// Builds the checker once per test process (atomically, as several
/// processes may race), or reuses a build newer than its source.
fn checker() -> &'static Path {
    static BUILT: OnceLock<PathBuf> = OnceLock::new();
    BUILT.get_or_init(|| {
        let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cgal/kernel_check.cpp");
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cgal");
        std::fs::create_dir_all(&dir).unwrap();
        let binary = dir.join("kernel_check");
        let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
        if modified(&binary).is_some() && modified(&binary) >= modified(&source) {
            return binary;
        }
        let partial = dir.join(format!("kernel_check.{}.tmp", std::process::id()));
        let status = Command::new("g++")
            .args(["-std=c++17", "-O1"])
            .arg(&source)
            .arg("-o")
            .arg(&partial)
            .args(["-lgmp", "-lmpfr"])
            .status()
            .expect("g++ is needed for the CGAL cross-check (make test installs it)");
        assert!(
            status.success(),
            "building {} failed: is libcgal-dev installed? (make test installs it)",
            source.display()
        );
        std::fs::rename(&partial, &binary).unwrap();
        binary
    })
}

/// Runs the checker on a script and returns its answers, one per line.
fn run_cgal(script: &str) -> Vec<String> {
    let mut child = Command::new(checker())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let script = script.to_string();
    // Feed the script from another thread, so that a full output pipe cannot deadlock us.
    let feeder = std::thread::spawn(move || stdin.write_all(script.as_bytes()));
    let output = child.wait_with_output().unwrap();
    feeder.join().unwrap().unwrap();
    assert!(output.status.success(), "kernel_check failed");
    String::from_utf8(output.stdout)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

/// A deterministic generator (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

type Plane64 = ([f64; 3], f64);

/// Plane sets: random, and the degenerate configurations the scaffold meets.
fn plane_sets() -> Vec<(&'static str, Vec<Plane64>)> {
    let mut rng = Rng(0xc6a1);
    let mut random = |n: usize, scale: f64| -> Vec<Plane64> {
        (0..n)
            .map(|_| {
                (
                    [
                        rng.uniform(-1.0, 1.0),
                        rng.uniform(-1.0, 1.0),
                        rng.uniform(-1.0, 1.0),
                    ],
                    rng.uniform(-scale, scale),
                )
            })
            .collect()
    };
    let random_small = random(12, 10.0);
    let random_far = random(10, 1e6);
    // Five planes through (0.5, -0.25, 3): a corner where many planes meet.
    let corner = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 1.0],
        [0.0, -1.0, 1.0],
        [-1.0, 0.0, 1.0],
    ]
    .map(|n: [f64; 3]| (n, -(n[0] * 0.5 - n[1] * 0.25 + n[2] * 3.0)))
    .to_vec();
    let one = 1.0f64;
    let degenerate = vec![
        ([0.0, 0.0, 1.0], -one),
        ([0.0, 0.0, 1.0], -one.next_up()), // 1 ulp above
        ([0.0, 0.0, -2.0], 2.0),           // the first, flipped and scaled
        ([1e-15, 0.0, 1.0], -1.0),         // nearly parallel
        ([1.0, 0.0, 0.0], 0.0),
        ([1.0, 1.0, 0.0], 0.0), // with the next: three planes through the z axis
        ([0.0, 1.0, 0.0], 0.0),
        ([0.3, 0.7, 0.1], -1e6 - 0.125),
    ];
    // A gable house: box planes and two roof slopes, all through exact corners.
    let house = vec![
        ([-1.0, 0.0, 0.0], 0.0),
        ([1.0, 0.0, 0.0], -10.0),
        ([0.0, -1.0, 0.0], 0.0),
        ([0.0, 1.0, 0.0], -6.0),
        ([0.0, 0.0, -1.0], 0.0),
        ([0.0, -2.0, 3.0], -9.0),
        ([0.0, 2.0, 3.0], -21.0),
    ];
    vec![
        ("random", random_small),
        ("far", random_far),
        ("corner", corner),
        ("degenerate", degenerate),
        ("house", house),
    ]
}

/// The script for CGAL and the same queries answered by our kernel.
fn script_and_ours<N: Number>(planes: &[Plane64]) -> (String, Vec<String>) {
    let exact: Vec<ExactPlane<N>> = planes
        .iter()
        .map(|(n, d)| ExactPlane::from_f64(*n, *d).unwrap())
        .collect();
    let mut script = String::new();
    let mut ours = Vec::new();
    for p in &exact {
        let [a, b, c, d] = p.coefficients();
        script += &format!("plane {a} {b} {c} {d}\n");
    }
    let mut points: Vec<ExactPoint<N>> = Vec::new();
    let n = exact.len();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                script += &format!("triple {i} {j} {k}\n");
                match triple_point(&exact[i], &exact[j], &exact[k]) {
                    Some(p) => {
                        ours.push(format!(
                            "point {} {} {}",
                            p.coords[0], p.coords[1], p.coords[2]
                        ));
                        points.push(p);
                    }
                    None => ours.push("none".into()),
                }
            }
        }
    }
    for p in points.iter().take(40) {
        for (i, plane) in exact.iter().enumerate() {
            script += &format!("side {i} {} {} {}\n", p.coords[0], p.coords[1], p.coords[2]);
            let s = match plane.side(p) {
                Sign::Negative => -1,
                Sign::Zero => 0,
                Sign::Positive => 1,
            };
            ours.push(format!("side {s}"));
        }
    }
    (script, ours)
}

/// CGAL's answers with every number brought to our canonical form.
fn canonical<N: Number>(lines: Vec<String>) -> Vec<String> {
    lines
        .into_iter()
        .map(|line| {
            let mut words = line.split(' ');
            let head = words.next().unwrap().to_string();
            if head != "point" {
                return line;
            }
            let coords: Vec<String> = words
                .map(|w| {
                    N::parse(w)
                        .unwrap_or_else(|| panic!("bad number {w}"))
                        .to_string()
                })
                .collect();
            format!("point {}", coords.join(" "))
        })
        .collect()
}

fn cross_check<N: Number>() {
    for (name, planes) in plane_sets() {
        let (script, ours) = script_and_ours::<N>(&planes);
        let theirs = canonical::<N>(run_cgal(&script));
        assert_eq!(theirs.len(), ours.len(), "{name}: answer count");
        for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
            assert_eq!(a, b, "{name}, query {k} ({}): ours vs CGAL", N::NAME);
        }
        let found = ours.iter().filter(|l| l.starts_with("point")).count();
        assert!(found > 0, "{name}: no triple point at all");
        eprintln!(
            "{name}: {} answers identical to CGAL ({found} points)",
            ours.len()
        );
    }
}

#[cfg(feature = "rug")]
#[test]
fn rug_backend_agrees_with_cgal() {
    cross_check::<structura::exact::RugRational>();
}

#[cfg(feature = "num-rational")]
#[test]
fn num_rational_backend_agrees_with_cgal() {
    cross_check::<structura::exact::BigRational>();
}
