//! Cross-checks against CGAL. `tests/cgal/kernel_check.cpp`, built once with
//! g++ against Debian's libcgal-dev (which `make test` installs), computes
//! triple points and side tests with CGAL's
//! Exact_predicates_exact_constructions_kernel on the same planes, written
//! as exact rationals; the answers must be identical to ours.
//! `tests/cgal/arrangement_check.cpp` builds CGAL's Arrangement_2 from the
//! same segments as each plane's arrangement; the numbers of vertices, edges
//! and faces must be ours. `tests/cgal/arrangement_faces.cpp` prints the
//! bounded faces of that arrangement, each as its ring of exact vertices
//! with its holes; they must be our candidate faces, on over a hundred
//! inputs (random planes, degenerate sets, the fitted planes of generator
//! buildings and the real meshes). `tests/cgal/certificate_check.cpp`
//! decides the certificate of a written mesh file with CGAL's own readers
//! and Polygon_mesh_processing; it must agree with structura's.

use crate::common;

use common::Rng;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex, OnceLock};

use std::collections::HashMap;

use structura::candidates::arrangement::arrange;
use structura::candidates::scaffold::{
    Extent, LineSet, PlaneId, PointId, Scaffold, ScaffoldInput, ScaffoldParams, build_scaffold,
};
use structura::exact::{ExactPlane, ExactPoint, Frame, Number, Sign, triple_point};

/// Builds `tests/cgal/NAME.cpp` once per test process (atomically, as
/// several processes may race), or reuses a build newer than its source
/// and the header the arrangement programs share. Different programs build
/// at once (g++ takes most of this test's time); tests that need the same
/// one wait for it.
fn program(name: &str) -> PathBuf {
    static BUILT: Mutex<Vec<(String, Arc<OnceLock<PathBuf>>)>> = Mutex::new(Vec::new());
    let cell = {
        let mut built = BUILT.lock().unwrap();
        match built.iter().find(|(n, _)| n == name) {
            Some((_, cell)) => Arc::clone(cell),
            None => {
                let cell = Arc::new(OnceLock::new());
                built.push((name.to_string(), Arc::clone(&cell)));
                cell
            }
        }
    };
    cell.get_or_init(|| build(name)).clone()
}

fn build(name: &str) -> PathBuf {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/cgal/{name}.cpp"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cgal");
    std::fs::create_dir_all(&dir).unwrap();
    let binary = dir.join(name);
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    // The programs share tests/cgal/plane_blocks.h.
    let header = source.with_file_name("plane_blocks.h");
    let inputs = modified(&source).max(modified(&header));
    if modified(&binary).is_none() || modified(&binary) < inputs {
        let partial = dir.join(format!("{name}.{}.tmp", std::process::id()));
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
    }
    binary
}

/// Runs a CGAL program on a script and returns its answers, one per line.
fn run(name: &str, script: &str) -> Vec<String> {
    let mut child = Command::new(program(name))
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
    assert!(output.status.success(), "{name} failed");
    String::from_utf8(output.stdout)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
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
        let theirs = canonical::<N>(run("kernel_check", &script));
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

/// The segments of every region plane (each line's extent, unsplit) in the
/// plane's frame, for CGAL; and our figures with the vertices that only
/// other planes put on a line of this plane (straight-through vertices of
/// degree 2, which CGAL cannot see) taken out.
fn arrangement_script<N: Number>(
    planes: &[Plane64],
    params: ScaffoldParams,
    adjacency: &[[u32; 2]],
) -> (String, Vec<String>) {
    let input = ScaffoldInput::<N> {
        planes: planes
            .iter()
            .map(|(n, d)| ExactPlane::from_f64(*n, *d).unwrap())
            .collect(),
        adjacency: adjacency.iter().map(|p| p.map(PlaneId)).collect(),
        bounding_box: [[-10.0; 3], [10.0; 3]],
        zones: Vec::new(),
    };
    let scaffold = build_scaffold(&input, &params).unwrap();
    let candidates = arrange(&scaffold);
    let mut script = String::new();
    let mut ours = Vec::new();
    for figures in &candidates.arrangements {
        let p = figures.plane.index();
        let frame = Frame::of(&scaffold.planes[p]);
        let segments: Vec<[[N; 2]; 2]> = scaffold.lines_of_plane[p]
            .iter()
            .filter_map(|l| scaffold.lines[l.index()].extent)
            .map(|ends| ends.map(|v| frame.project_point(&scaffold.vertices[v.index()].point)))
            .collect();
        script += &segment_block(&segments);
        let mut degree: HashMap<PointId, Vec<usize>> = HashMap::new();
        for l in &scaffold.lines_of_plane[p] {
            for e in scaffold.edges.iter().filter(|e| e.line == *l) {
                for v in e.ends {
                    degree.entry(v).or_default().push(l.index());
                }
            }
        }
        let through = degree
            .values()
            .filter(|lines| lines.len() == 2 && lines[0] == lines[1])
            .count();
        ours.push(format!(
            "{} {} {}",
            figures.vertices - through,
            figures.edges - through,
            figures.faces
        ));
    }
    (script, ours)
}

/// One plane's segments as the CGAL programs read them: `plane n`, then
/// a segment `x1 y1 x2 y2` a line.
fn segment_block<N: Number>(segments: &[[[N; 2]; 2]]) -> String {
    let mut block = format!("plane {}\n", segments.len());
    for [a, b] in segments {
        block += &format!("{} {} {} {}\n", a[0], a[1], b[0], b[1]);
    }
    block
}

/// A named arrangement case: planes, scaffold parameters and adjacency.
type ArrangementCase = (&'static str, Vec<Plane64>, ScaffoldParams, Vec<[u32; 2]>);

/// The two scaffold modes of the cross-checks: the box extent with every
/// pair of planes, and the vertex extent with the graph's pairs.
fn modes() -> (ScaffoldParams, ScaffoldParams) {
    let all = ScaffoldParams {
        extent: Extent::Box,
        lines: LineSet::All,
        ..ScaffoldParams::default()
    };
    let vertices = ScaffoldParams {
        extent: Extent::Vertices,
        lines: LineSet::Graph,
        ..ScaffoldParams::default()
    };
    (all, vertices)
}

/// `n` random planes with integer normal coefficients in [−4, 4] (never all
/// zero) and even offsets in [−8, 8].
fn integer_planes(rng: &mut Rng, n: usize) -> Vec<Plane64> {
    (0..n)
        .map(|_| {
            let mut c = || (rng.next() % 9) as f64 - 4.0;
            let normal = [c(), c(), c()];
            let normal = if normal == [0.0; 3] {
                [0.0, 0.0, 1.0]
            } else {
                normal
            };
            (normal, c() * 2.0)
        })
        .collect()
}

fn arrangement_cases() -> Vec<ArrangementCase> {
    let (all, vertices) = modes();
    let mut rng = Rng(0xa77a);
    let random_a = integer_planes(&mut rng, 6);
    let random_b = integer_planes(&mut rng, 8);
    let everything: Vec<[u32; 2]> = (0..8u32)
        .flat_map(|a| (a + 1..8).map(move |b| [a, b]))
        .collect();
    let house = plane_sets()
        .into_iter()
        .find(|(n, _)| *n == "house")
        .unwrap()
        .1;
    let house_adjacency: Vec<[u32; 2]> = (0..7u32)
        .flat_map(|a| (a + 1..7).map(move |b| [a, b]))
        .collect();
    vec![
        ("random 6, box, all pairs", random_a.clone(), all, vec![]),
        ("random 8, box, all pairs", random_b.clone(), all, vec![]),
        (
            "random 8, vertices, complete graph",
            random_b,
            vertices,
            everything,
        ),
        ("house, box, all pairs", house.clone(), all, vec![]),
        (
            "house, vertices, complete graph",
            house,
            vertices,
            house_adjacency,
        ),
    ]
}

fn arrangement_cross_check<N: Number>() {
    for (name, planes, params, adjacency) in arrangement_cases() {
        let (script, ours) = arrangement_script::<N>(&planes, params, &adjacency);
        let theirs = run("arrangement_check", &script);
        assert_eq!(
            ours,
            theirs,
            "{name} ({}): ours vs CGAL, per plane 'V E F'",
            N::NAME
        );
        eprintln!("{name}: {} planes, V E F identical to CGAL", ours.len());
    }
}

#[cfg(feature = "rug")]
#[test]
fn rug_arrangements_agree_with_cgal() {
    arrangement_cross_check::<structura::exact::RugRational>();
}

#[cfg(feature = "num-rational")]
#[test]
fn num_rational_arrangements_agree_with_cgal() {
    arrangement_cross_check::<structura::exact::BigRational>();
}

/// The scaffold edges of every region plane as a script for
/// `arrangement_faces`, and our candidates of each plane in the canonical
/// form that program prints (see `tests/cgal/arrangement_faces.cpp`).
fn face_script<N: Number>(scaffold: &Scaffold<N>) -> (String, Vec<String>) {
    let candidates = arrange(scaffold);
    let mut script = String::new();
    let mut ours = Vec::new();
    for figures in &candidates.arrangements {
        let p = figures.plane.index();
        let frame = Frame::of(&scaffold.planes[p]);
        let flat = |v: &PointId| frame.project_point(&scaffold.vertices[v.index()].point);
        // The scaffold's edges on the plane, which our arrangement is made of.
        let segments: Vec<[[N; 2]; 2]> = scaffold
            .edges
            .iter()
            .filter(|e| scaffold.lines_of_plane[p].contains(&e.line))
            .map(|e| e.ends.map(|v| flat(&v)))
            .collect();
        script += &segment_block(&segments);
        let mut faces: Vec<String> = candidates
            .faces
            .iter()
            .filter(|f| f.plane.index() == p)
            .filter_map(|f| {
                let mut text = canonical_ring(f.outer.iter().map(flat).collect(), true)?;
                let mut holes: Vec<String> = f
                    .holes
                    .iter()
                    .filter_map(|h| canonical_ring(h.iter().map(flat).collect(), false))
                    .collect();
                holes.sort();
                for hole in holes {
                    text += " | ";
                    text += &hole;
                }
                Some(text)
            })
            .collect();
        faces.sort();
        ours.push(format!("faces {}", faces.len()));
        ours.extend(faces);
    }
    (script, ours)
}

/// `(b − a) × (c − a)`, exactly.
fn orientation<N: Number>(a: &[N; 2], b: &[N; 2], c: &[N; 2]) -> N {
    let u = [b[0].sub(&a[0]), b[1].sub(&a[1])];
    let v = [c[0].sub(&a[0]), c[1].sub(&a[1])];
    u[0].mul(&v[1]).sub(&u[1].mul(&v[0]))
}

/// A ring in `arrangement_faces`' canonical form: repeated and collinear
/// vertices dropped, `None` under three left; counter-clockwise when
/// `outer`, else clockwise; from the lexicographically smallest vertex.
fn canonical_ring<N: Number>(mut ring: Vec<[N; 2]>, outer: bool) -> Option<String> {
    'drop: while ring.len() >= 3 {
        let n = ring.len();
        for i in 0..n {
            let (a, b, c) = (&ring[(i + n - 1) % n], &ring[i], &ring[(i + 1) % n]);
            if a == b || orientation(a, b, c).is_zero() {
                ring.remove(i);
                continue 'drop;
            }
        }
        break;
    }
    if ring.len() < 3 {
        return None;
    }
    let n = ring.len();
    let mut area = N::zero();
    for i in 0..n {
        let (p, q) = (&ring[i], &ring[(i + 1) % n]);
        area = area.add(&p[0].mul(&q[1]).sub(&q[0].mul(&p[1])));
    }
    if (area.sign() == Sign::Positive) != outer {
        ring.reverse();
    }
    let first = (0..n)
        .min_by(|&i, &j| ring[i].cmp(&ring[j]))
        .expect("a vertex");
    ring.rotate_left(first);
    let words: Vec<String> = ring
        .iter()
        .flat_map(|p| [p[0].to_string(), p[1].to_string()])
        .collect();
    Some(words.join(" "))
}

/// The cases of the face cross-check: (name, scaffold).
fn face_cases<N: Number>() -> Vec<(String, Scaffold<N>)> {
    let (all, vertices) = modes();
    let from_planes = |planes: &[Plane64], params: &ScaffoldParams, complete: bool| {
        let n = planes.len() as u32;
        let adjacency: Vec<[PlaneId; 2]> = if complete {
            (0..n)
                .flat_map(|a| (a + 1..n).map(move |b| [PlaneId(a), PlaneId(b)]))
                .collect()
        } else {
            Vec::new()
        };
        let input = ScaffoldInput::<N> {
            planes: planes
                .iter()
                .map(|(n, d)| ExactPlane::from_f64(*n, *d).unwrap())
                .collect(),
            adjacency,
            bounding_box: [[-10.0; 3], [10.0; 3]],
            zones: Vec::new(),
        };
        build_scaffold(&input, params).unwrap()
    };
    let mut cases = Vec::new();
    // Random integer planes, 4 to 9 of them, in the box and on vertices.
    let mut rng = Rng(0xface);
    for k in 0..60 {
        let planes = integer_planes(&mut rng, 4 + k % 6);
        let (params, complete, how) = if k % 2 == 0 {
            (&all, false, "box, all pairs")
        } else {
            (&vertices, true, "vertices, complete graph")
        };
        cases.push((
            format!("random {k} ({} planes, {how})", planes.len()),
            from_planes(&planes, params, complete),
        ));
    }
    // The kernel check's sets: concurrent, duplicated, flipped, one ulp
    // apart, nearly parallel, a house.
    for (name, planes) in plane_sets() {
        for (params, complete, how) in [
            (&all, false, "box, all pairs"),
            (&vertices, true, "vertices, complete graph"),
        ] {
            cases.push((
                format!("{name} ({how})"),
                from_planes(&planes, params, complete),
            ));
        }
    }
    let params = structura::pipeline::params::Params::default();
    for (name, input) in pipeline_inputs() {
        let input: ScaffoldInput<N> = structura::tools::reference::convert_input(input);
        cases.push((
            name.clone(),
            structura::candidates::build_candidates(&input, &params.scaffold)
                .unwrap()
                .scaffold,
        ));
    }
    cases
}

/// The pipeline's own scaffold inputs: the fitted planes of generator
/// buildings (12 kinds, seeds 1 and 2 without noise, seed 3 at σ 0.05) and
/// of the real meshes; computed once for both backends' tests.
fn pipeline_inputs() -> &'static [(String, ScaffoldInput<structura::exact::Rational>)] {
    static INPUTS: std::sync::OnceLock<Vec<(String, ScaffoldInput<structura::exact::Rational>)>> =
        std::sync::OnceLock::new();
    INPUTS.get_or_init(|| {
        let params = structura::pipeline::params::Params::default();
        let input = |mesh: &structura::mesh::TriangleMesh| {
            let analysis =
                structura::analysis::structure::analyse(mesh, &params.analysis()).unwrap();
            structura::pipeline::simplify::scaffold_input(mesh, &analysis, &params)
                .unwrap()
                .0
        };
        let mut inputs = Vec::new();
        for kind in structura::synth::Kind::ALL {
            for seed in 1..=3 {
                let house = structura::synth::generate(&structura::synth::SynthParams {
                    kind,
                    seed,
                    noise: if seed == 3 { 0.05 } else { 0.0 },
                    ..structura::synth::SynthParams::default()
                })
                .unwrap();
                inputs.push((format!("{kind} seed {seed}"), input(&house.mesh)));
            }
        }
        for file in [
            "easy3d-building.off",
            "easy3d-domik.obj",
            "easy3d-house.obj",
        ] {
            if let Some(path) = crate::common::shared_data(&format!("real/{file}")) {
                let mesh = structura::mesh::load(&path).unwrap().cleaned.mesh;
                inputs.push((file.to_string(), input(&mesh)));
            }
        }
        inputs
    })
}

/// Every plane's candidate faces, each as its ring of exact vertices with
/// its holes, are the bounded faces of CGAL's arrangement of the same
/// segments (straight-through vertices and dangling edges aside).
fn face_cross_check<N: Number>() {
    let cases = face_cases::<N>();
    assert!(cases.len() >= 100, "{} cases", cases.len());
    let (mut planes, mut faces) = (0, 0);
    for (name, scaffold) in &cases {
        let (script, ours) = face_script(scaffold);
        let theirs = run("arrangement_faces", &script);
        if ours != theirs {
            let only = |a: &[String], b: &[String]| -> Vec<String> {
                a.iter().filter(|l| !b.contains(l)).cloned().collect()
            };
            panic!(
                "{name} ({}): the faces differ from CGAL's\n ours only: {:#?}\n CGAL's only: {:#?}",
                N::NAME,
                only(&ours, &theirs),
                only(&theirs, &ours),
            );
        }
        planes += ours.iter().filter(|l| l.starts_with("faces ")).count();
        faces += ours.iter().filter(|l| !l.starts_with("faces ")).count();
    }
    eprintln!(
        "{} cases, {planes} plane arrangements, {faces} faces identical to CGAL's ({})",
        cases.len(),
        N::NAME
    );
}

#[cfg(feature = "rug")]
#[test]
fn rug_arrangement_faces_are_cgals() {
    face_cross_check::<structura::exact::RugRational>();
}

#[cfg(feature = "num-rational")]
#[test]
fn num_rational_arrangement_faces_are_cgals() {
    face_cross_check::<structura::exact::BigRational>();
}

/// CGAL's verdict on mesh files: (a polygon mesh at all, closed, outward,
/// self-intersecting) per file.
fn cgal_certificates(files: &[PathBuf]) -> Vec<[bool; 4]> {
    let script: String = files.iter().map(|f| format!("{}\n", f.display())).collect();
    run("certificate_check", &script)
        .iter()
        .map(|line| {
            let bits: Vec<bool> = line.split(' ').map(|b| b == "1").collect();
            [bits[0], bits[1], bits[2], bits[3]]
        })
        .collect()
}

/// structura's certificate of a file as read back, in CGAL's terms.
fn our_certificate(path: &Path) -> [bool; 4] {
    let bytes = std::fs::read(path).unwrap();
    match structura::certify::written::certify_bytes(path, &bytes) {
        Ok(c) => {
            let r = &c.report;
            let mesh = r.manifold && r.consistently_oriented;
            [
                mesh,
                mesh && r.watertight,
                mesh && r.watertight && c.outward,
                c.self_intersections > 0,
            ]
        }
        Err(_) => [false; 4],
    }
}

/// Issue 34: the certificate of the file as written, checked by a second
/// implementation. Every model of generator buildings (each kind, noisy),
/// the fixtures and the shared real meshes, written as OFF, OBJ and PLY
/// polygons and as OFF triangles, is certified by structura (read back by
/// its own readers) and by CGAL (its own readers; is_closed,
/// is_outward_oriented, does_self_intersect with exact constructions), and
/// the two agree on every file; so do they on files made wrong on purpose:
/// a model with its faces turned inward, and two cubes through each other.
/// (CityJSON output has no CGAL reader; it is certified by the same
/// triangles as the mesh formats.)
#[test]
fn cgal_agrees_with_the_certificate_of_every_file_as_written() {
    use structura::pipeline::params::Params;
    use structura::pipeline::simplify::simplify;
    use structura::synth::{Kind, SynthParams, generate};
    let dir = tempfile::tempdir().unwrap();
    let mut inputs: Vec<(String, structura::mesh::TriangleMesh)> = Kind::ALL
        .iter()
        .map(|&kind| {
            let params = SynthParams {
                kind,
                seed: 3,
                noise: 0.02,
                ..SynthParams::default()
            };
            (kind.name().to_string(), generate(&params).unwrap().mesh)
        })
        .collect();
    for fixture in ["noisy-gable.off", "unit-cube.off"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("fixtures")
            .join(fixture);
        inputs.push((
            fixture.into(),
            structura::mesh::load(&path).unwrap().cleaned.mesh,
        ));
    }
    for file in [
        "easy3d-building.off",
        "easy3d-domik.obj",
        "easy3d-house.obj",
    ] {
        if let Some(path) = common::shared_data(&format!("real/{file}")) {
            inputs.push((
                file.into(),
                structura::mesh::load(&path).unwrap().cleaned.mesh,
            ));
        }
    }
    let mut files = Vec::new();
    for (name, mesh) in &inputs {
        let result = simplify(mesh, &Params::default()).unwrap();
        for (extension, triangulate) in [
            ("off", false),
            ("obj", false),
            ("ply", false),
            ("off", true),
        ] {
            let path = dir.path().join(format!("{name}-{triangulate}.{extension}"));
            let file = structura::certify::written::mesh_file(
                &path,
                &result.assembled,
                &result.scaffold,
                triangulate,
                |p| p,
            )
            .unwrap();
            std::fs::write(&path, &file.bytes).unwrap();
            files.push(path);
        }
    }
    // Wrong on purpose: the first model turned inside out, and two unit
    // cubes, the second moved by half its side.
    let flipped = dir.path().join("inward.off");
    let text = std::fs::read_to_string(&files[0]).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let [vertices, faces] = {
        let counts: Vec<usize> = lines[1].split(' ').map(|n| n.parse().unwrap()).collect();
        [counts[0], counts[1]]
    };
    for line in &mut lines[2 + vertices..2 + vertices + faces] {
        let mut corners: Vec<&str> = line.split(' ').collect();
        corners[1..].reverse();
        *line = corners.join(" ");
    }
    std::fs::write(&flipped, lines.join("\n") + "\n").unwrap();
    let crossing = dir.path().join("crossing.off");
    let text = common::unit_cubes_off(&[[0.0; 3], [0.5; 3]]);
    std::fs::write(&crossing, text).unwrap();
    files.push(flipped.clone());
    files.push(crossing.clone());

    let theirs = cgal_certificates(&files);
    assert_eq!(theirs.len(), files.len());
    for (file, cgal) in files.iter().zip(&theirs) {
        assert_eq!(
            our_certificate(file),
            *cgal,
            "{}: structura vs CGAL (mesh, closed, outward, self-intersecting)",
            file.display()
        );
    }
    let models = files.len() - 2;
    assert!(
        theirs[..models]
            .iter()
            .all(|c| *c == [true, true, true, false]),
        "every model is certified"
    );
    assert_eq!(
        theirs[models],
        [true, true, false, false],
        "the inward model"
    );
    assert_eq!(
        theirs[models + 1],
        [true, true, true, true],
        "the crossing cubes"
    );
    eprintln!("{} files, structura and CGAL agree on each", files.len());
}
