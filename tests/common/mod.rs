//! Helpers shared by the integration tests: generator buildings turned into
//! scaffold inputs (exact planes through the model's corners, or the true
//! planes' f64 fits), adjacency by shared corner, and triangles per plane;
//! and cjval's verdict on a CityJSON file.

#![allow(dead_code)]

pub mod mutate;

use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

use structura::candidates::scaffold::{PlaneId, ScaffoldInput};
use structura::exact::{ExactPlane, ExactPoint, Number};
use structura::synth::{PolygonalModel, Synthetic};

/// An OFF of unit cubes (outward quads), one moved by each shift.
pub fn unit_cubes_off(shifts: &[[f64; 3]]) -> String {
    let mut text = format!("OFF\n{} {} 0\n", 8 * shifts.len(), 6 * shifts.len());
    for shift in shifts {
        for i in 0..8 {
            let c = [i & 1, i >> 1 & 1, i >> 2 & 1].map(f64::from);
            let [x, y, z] = [0, 1, 2].map(|k| c[k] + shift[k]);
            text.push_str(&format!("{x} {y} {z}\n"));
        }
    }
    for base in (0..shifts.len()).map(|k| 8 * k) {
        for q in structura::mesh::CUBE_QUADS {
            let q = q.map(|v| v + base);
            text.push_str(&format!("4 {} {} {} {}\n", q[0], q[1], q[2], q[3]));
        }
    }
    text
}

/// The path of `fixtures/NAME`, as a string for command lines.
pub fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
        .display()
        .to_string()
}

/// `../shared/data/REL` (a file or folder), or `None` with a notice when
/// it is absent, for a test to skip. Under `CI=true` an absent path fails
/// the test instead, so that a checkout without the data cannot pass as
/// green (issue 34); ../shared/data/README.md says where the data comes
/// from.
pub fn shared_data(rel: &str) -> Option<PathBuf> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(rel);
    if path.exists() {
        return Some(path);
    }
    assert!(
        std::env::var("CI").map_or(true, |v| v != "true"),
        "{} is absent, and CI=true needs it: put the shared data beside the checkout (../shared/data/README.md)",
        path.display()
    );
    eprintln!(
        "notice: {} is absent; skipping (under CI=true this fails)",
        path.display()
    );
    None
}

/// How the true planes become exact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Planes {
    /// Exactly through the model's corners (exact Newell normal of a face):
    /// corners where four planes meet are exactly concurrent.
    ThroughCorners,
    /// The true planes' f64 fits (unit normal and offset), as segmentation
    /// would hand them on: four-plane corners are only nearly concurrent.
    Fitted,
}

/// The scaffold input of a generated building's true model.
pub fn scaffold_input<N: Number>(model: &PolygonalModel, planes: Planes) -> ScaffoldInput<N> {
    let planes = match planes {
        Planes::ThroughCorners => (0..model.planes.len())
            .map(|i| plane_through_corners(model, i))
            .collect(),
        // synth's planes are `normal · x = offset`; the kernel's `normal · x + offset = 0`.
        Planes::Fitted => model
            .planes
            .iter()
            .map(|p| ExactPlane::from_f64(p.normal, -p.offset).unwrap())
            .collect(),
    };
    let (min, max) = model.bounds();
    ScaffoldInput {
        planes,
        adjacency: adjacency_by_corner(model),
        bounding_box: [min, max],
        zones: Vec::new(),
    }
}

/// Plane pairs that share a model corner (the structure graph's rule).
pub fn adjacency_by_corner(model: &PolygonalModel) -> Vec<[PlaneId; 2]> {
    let mut vertex_planes: HashMap<u32, BTreeSet<u32>> = HashMap::new();
    for f in &model.faces {
        for v in f.rings().flatten() {
            vertex_planes.entry(v.0).or_default().insert(f.plane.0);
        }
    }
    let mut adjacency = BTreeSet::new();
    for ps in vertex_planes.values() {
        let ps: Vec<u32> = ps.iter().copied().collect();
        for i in 0..ps.len() {
            for j in i + 1..ps.len() {
                adjacency.insert([PlaneId(ps[i]), PlaneId(ps[j])]);
            }
        }
    }
    adjacency.into_iter().collect()
}

/// The exact plane of model plane `i`'s first face, oriented like its ring.
fn plane_through_corners<N: Number>(model: &PolygonalModel, i: usize) -> ExactPlane<N> {
    let face = model.faces.iter().find(|f| f.plane.index() == i).unwrap();
    let ring: Vec<ExactPoint<N>> = face
        .outer
        .iter()
        .map(|v| ExactPoint::from_f64(model.vertices[v.index()]).unwrap())
        .collect();
    let mut n = [N::zero(), N::zero(), N::zero()];
    for k in 0..ring.len() {
        let (p, q) = (&ring[k].coords, &ring[(k + 1) % ring.len()].coords);
        n[0] = n[0].add(&p[1].sub(&q[1]).mul(&p[2].add(&q[2])));
        n[1] = n[1].add(&p[2].sub(&q[2]).mul(&p[0].add(&q[0])));
        n[2] = n[2].add(&p[0].sub(&q[0]).mul(&p[1].add(&q[1])));
    }
    let a = &ring[0].coords;
    let d = n[0]
        .mul(&a[0])
        .add(&n[1].mul(&a[1]))
        .add(&n[2].mul(&a[2]))
        .neg();
    ExactPlane::from_coefficients([n[0].clone(), n[1].clone(), n[2].clone(), d]).unwrap()
}

/// The dense mesh's triangles grouped by their true plane.
pub fn triangles_by_plane(house: &Synthetic) -> Vec<Vec<[[f64; 3]; 3]>> {
    let mut triangles = vec![Vec::new(); house.model.planes.len()];
    for (t, plane) in house.mesh.triangles.iter().zip(&house.triangle_planes) {
        triangles[plane.index()].push(t.map(|v| house.mesh.positions[v.index()]));
    }
    triangles
}

/// A small deterministic generator (xorshift64*), so every run draws alike.
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in `0..n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Planes (normal, offset with `normal · x + offset = 0`) and the index pairs of adjacent ones.
pub type PlanesAndAdjacency = (Vec<([f64; 3], f64)>, Vec<[u32; 2]>);

/// A flat roof `z = 3` over [0, 10] × [0, 6] with walls, and a chimney over
/// [4, 5] × [2, 3] rising to `z = 4`: planes (normal, offset with
/// `normal · x + offset = 0`) and adjacency. In vertices mode the chimney's
/// trace is an island of the roof plane.
pub fn roof_with_chimney() -> PlanesAndAdjacency {
    let planes = vec![
        ([0.0, 0.0, 1.0], -3.0),
        ([-1.0, 0.0, 0.0], 0.0),
        ([1.0, 0.0, 0.0], -10.0),
        ([0.0, -1.0, 0.0], 0.0),
        ([0.0, 1.0, 0.0], -6.0),
        ([-1.0, 0.0, 0.0], 4.0),
        ([1.0, 0.0, 0.0], -5.0),
        ([0.0, -1.0, 0.0], 2.0),
        ([0.0, 1.0, 0.0], -3.0),
        ([0.0, 0.0, 1.0], -4.0),
    ];
    let mut adjacency = vec![
        [1, 3],
        [1, 4],
        [2, 3],
        [2, 4],
        [5, 7],
        [5, 8],
        [6, 7],
        [6, 8],
    ];
    adjacency.extend((1..=8).map(|w| [0, w]));
    adjacency.extend((5..=8).map(|w| [9, w]));
    (planes, adjacency)
}

/// The gable house of fixtures/gable-house.obj as planes and adjacency:
/// floor, walls y = 0 / y = 6, gables x = 0 / x = 10, roof slopes meeting at
/// the ridge z = 5 over y = 3 (planes 0 to 6 in that order).
pub fn gable_house_planes() -> PlanesAndAdjacency {
    let planes = vec![
        ([0.0, 0.0, -1.0], 0.0),
        ([0.0, -1.0, 0.0], 0.0),
        ([0.0, 1.0, 0.0], -6.0),
        ([-1.0, 0.0, 0.0], 0.0),
        ([1.0, 0.0, 0.0], -10.0),
        ([0.0, -2.0, 3.0], -9.0),
        ([0.0, 2.0, 3.0], -21.0),
    ];
    let adjacency = vec![
        [0, 1],
        [0, 2],
        [0, 3],
        [0, 4],
        [1, 3],
        [1, 4],
        [2, 3],
        [2, 4],
        [1, 5],
        [2, 6],
        [3, 5],
        [3, 6],
        [4, 5],
        [4, 6],
        [5, 6],
    ];
    (planes, adjacency)
}

/// A scaffold input from f64 planes, adjacency pairs and a bounding box.
pub fn exact_input<N: Number>(
    planes: &[([f64; 3], f64)],
    adjacency: &[[u32; 2]],
    bounding_box: [[f64; 3]; 2],
) -> ScaffoldInput<N> {
    ScaffoldInput {
        planes: planes
            .iter()
            .map(|(n, d)| ExactPlane::from_f64(*n, *d).unwrap())
            .collect(),
        adjacency: adjacency.iter().map(|p| p.map(PlaneId)).collect(),
        bounding_box,
        zones: Vec::new(),
    }
}

/// The scaffold (vertices extent, other parameters default, sanity-checked) and candidates of an input.
pub fn vertices_mode<N: Number>(
    input: &ScaffoldInput<N>,
) -> (
    structura::candidates::scaffold::Scaffold<N>,
    structura::candidates::arrangement::Candidates,
) {
    let params = structura::candidates::scaffold::ScaffoldParams {
        extent: structura::candidates::scaffold::Extent::Vertices,
        ..Default::default()
    };
    let scaffold = structura::candidates::scaffold::build_scaffold(input, &params).unwrap();
    scaffold.sanity_check();
    let candidates = structura::candidates::arrangement::arrange(&scaffold);
    (scaffold, candidates)
}

/// cjval's verdict on a CityJSON file: every check without errors, or
/// the failed checks.
pub fn cjval_verdict(path: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(path).unwrap();
    let validator = cjval::CJValidator::from_str(&text);
    let failed: Vec<String> = validator
        .validate()
        .iter()
        .filter(|(_, summary)| summary.has_errors())
        .map(|(check, summary)| format!("{check}: {summary}"))
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(failed.join("\n"))
    }
}

/// cjval's verdict on a CityJSONSeq file: its header line, then each
/// feature line with it (as `cjval --seq` reads a stream), every check
/// without errors, or the failed checks with their line.
pub fn cjval_seq_verdict(path: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().ok_or("an empty stream")?;
    let mut validator = cjval::CJValidator::from_str(header);
    let mut failed = Vec::new();
    let mut check = |validator: &cjval::CJValidator, line: usize| {
        for (check, summary) in validator.validate() {
            if summary.has_errors() {
                failed.push(format!("line {line}: {check}: {summary}"));
            }
        }
    };
    check(&validator, 1);
    for (n, line) in lines.enumerate() {
        validator
            .from_str_cjfeature(line)
            .map_err(|e| format!("line {}: {e}", n + 2))?;
        check(&validator, n + 2);
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(failed.join("\n"))
    }
}

/// The angle (radians) between `normal` and the least-squares plane (PCA)
/// of `points`: the best any plane fitted to them can do (issue 19's
/// oracle).
pub fn oracle_angle(points: impl IntoIterator<Item = [f64; 3]>, normal: [f64; 3]) -> f64 {
    let points: Vec<nalgebra::Vector3<f64>> =
        points.into_iter().map(nalgebra::Vector3::from).collect();
    let centroid = points.iter().sum::<nalgebra::Vector3<f64>>() / points.len() as f64;
    let scatter: nalgebra::Matrix3<f64> = points
        .iter()
        .map(|q| (q - centroid) * (q - centroid).transpose())
        .sum();
    let eigen = nalgebra::SymmetricEigen::new(scatter);
    let fitted = eigen.eigenvectors.column(eigen.eigenvalues.imin());
    fitted
        .dot(&nalgebra::Vector3::from(normal))
        .abs()
        .min(1.0)
        .acos()
}

/// A CityJSON cube (1 m) whose bottom ring is `ring` (indices into the
/// cube's corners) instead of its square.
pub fn cube_with_bottom_ring(ring: &[usize]) -> String {
    let vertices: Vec<[u32; 3]> = (0..8)
        .map(|i| [i & 1, i >> 1 & 1, i >> 2 & 1].map(|c| c * 1000))
        .collect();
    let mut shell: Vec<Vec<Vec<usize>>> = structura::mesh::CUBE_QUADS
        .iter()
        .map(|q| vec![q.to_vec()])
        .collect();
    shell[0] = vec![ring.to_vec()];
    serde_json::json!({
        "type": "CityJSON",
        "version": "2.0",
        "transform": {"scale": [0.001, 0.001, 0.001], "translate": [0.0, 0.0, 0.0]},
        "CityObjects": {"b": {"type": "Building", "geometry": [
            {"type": "Solid", "lod": "2.2", "boundaries": [shell]}]}},
        "vertices": vertices,
    })
    .to_string()
}
