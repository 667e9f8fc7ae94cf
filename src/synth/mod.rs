//! Synthetic buildings with ground truth (`structura synth`).
//!
//! A true shape — a closed, outward, piecewise-planar [`PolygonalModel`] —
//! comes from a procedural [`Kind`] ([`generate`]) or from a CityJSON
//! building ([`read_cityjson`], then [`synthesize`]). It is moved by a
//! similarity (rotation about z, scale, translation), meshed densely with
//! well-shaped triangles whose vertices lie on the true planes, and then
//! optionally perturbed: open bottom, holes, bumps, Gaussian noise. The
//! result, [`Synthetic`], keeps the true model and each triangle's true
//! plane; [`Truth`] is its JSON form.
//!
//! Everything is deterministic for a seed: the random numbers come from
//! ChaCha8 streams (one per purpose) turned into floats with IEEE
//! arithmetic and `libm`, and nothing depends on threads or hash order.
//!
//! ```
//! use structura::synth::{generate, Kind, SynthParams};
//! use structura::mesh::{HygieneCounts, MeshReport};
//!
//! let params = SynthParams { kind: Kind::Hip, seed: 7, ..SynthParams::default() };
//! let house = generate(&params).unwrap();
//! let report = MeshReport::new(&house.mesh, &HygieneCounts::default());
//! assert!(report.watertight && report.manifold);
//! assert!((report.surface_area - house.model.area()).abs() < 1e-9 * house.model.area());
//! ```

mod error;
mod perturb;
mod procedural;
pub(crate) mod rng;
#[cfg(feature = "testing")]
pub mod testing;
mod truth;

use serde::{Deserialize, Serialize};

pub use error::{ModelError, SynthError};
pub use procedural::{DISTRICT_PLOT, Dimensions, DistrictHouse, Kind, build, district};
pub use truth::{Truth, stage_truth, write_truth};
// The polygonal model, its CityJSON reader and its repair are io's (the
// pipeline reads them); named here too, where the generator's users find them.
pub use crate::io::cityjson::{
    CityBuilding, CityJsonError, Unusable, read_cityjson, read_cityjson_bytes,
    read_cityjson_bytes_strict,
};
pub use crate::io::model::{ModelFace, Plane, PlaneId, Polygon3, PolygonalModel, Semantic};
pub use crate::io::repair::{Repairs, repair, repair_with};

use crate::mesh::{Point3, TriangleMesh};
use rng::{Purpose, Stream};

/// Every parameter of the generator, with its default and unit.
///
/// Lengths are in model units (metres for the procedural defaults), after
/// the scale is applied: `edge_length`, `noise`, `bump_height` and
/// `bump_radius` are measured on the output.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SynthParams {
    /// The procedural kind (default `gable`); unused for city models.
    pub kind: Kind,
    /// How many houses a [`Kind::District`] has (default 1; other kinds ignore it).
    pub count: usize,
    /// The main block's size; `None` (default) draws it from `seed`.
    pub dimensions: Option<Dimensions>,
    /// Seed of every random choice (default 0).
    pub seed: u64,
    /// Target edge length of the dense mesh (default 0.5); model edges are
    /// sampled at most this far apart and faces filled with a lattice of this spacing.
    pub edge_length: f64,
    /// Standard deviation of the Gaussian noise per axis (default 0: none).
    pub noise: f64,
    /// Leave out the ground faces, as MVS meshes do (default false).
    pub open_bottom: bool,
    /// Share of the surface area removed as holes, in [0, 1) (default 0).
    pub holes: f64,
    /// Area of one hole, in units of `edge_length²` (default 25).
    pub hole_size: f64,
    /// Number of smooth bumps (default 0).
    pub bumps: usize,
    /// Height of a bump (default 0.1), outward or inward at random.
    pub bump_height: f64,
    /// Radius of a bump (default 1.0).
    pub bump_radius: f64,
    /// Rotation about the vertical axis in degrees (default 0).
    pub rotation_degrees: f64,
    /// Draw the rotation from `seed` instead (uniform in [0°, 360°); default false).
    pub random_rotation: bool,
    /// Uniform scale (default 1).
    pub scale: f64,
    /// Translation added last (default 0); map coordinates such as 1e5–1e6 are fine.
    pub translate: Point3,
    /// Modelling tolerance for city models: the largest distance of a
    /// polygon's corner from its fitted plane (default 0.01, i.e. 1 cm).
    pub planarity_tolerance: f64,
    /// The most triangles the dense mesh may have (default 2,000,000),
    /// checked on an estimate before any meshing: a model in millimetres
    /// read as metres, or a tiny `edge_length`, is refused at once instead
    /// of filling the memory.
    pub max_faces: usize,
}

impl Default for SynthParams {
    fn default() -> Self {
        Self {
            kind: Kind::Gable,
            count: 1,
            dimensions: None,
            seed: 0,
            edge_length: 0.5,
            noise: 0.0,
            open_bottom: false,
            holes: 0.0,
            hole_size: 25.0,
            bumps: 0,
            bump_height: 0.1,
            bump_radius: 1.0,
            rotation_degrees: 0.0,
            random_rotation: false,
            scale: 1.0,
            translate: [0.0; 3],
            planarity_tolerance: 0.01,
            max_faces: DEFAULT_MAX_FACES,
        }
    }
}

/// A cylinder of `sides` sides (radius 5, height 3) whose caps are fans
/// from one centre vertex, as CAD exports make them: 4 × `sides`
/// triangles, and two vertices of valence `sides` + 2. A robustness and
/// benchmark input (work per vertex must not grow with the valence), not a
/// building: it has no ground truth.
pub fn fan_cylinder(sides: u32) -> TriangleMesh {
    let n = sides.max(3);
    let mut positions = Vec::with_capacity(2 * n as usize + 2);
    for z in [0.0, 3.0] {
        for i in 0..n {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
            positions.push([5.0 * a.cos(), 5.0 * a.sin(), z]);
        }
    }
    positions.extend([[0.0, 0.0, 0.0], [0.0, 0.0, 3.0]]);
    let (bottom, top) = (2 * n, 2 * n + 1);
    let mut triangles = Vec::with_capacity(4 * n as usize);
    for i in 0..n {
        let j = (i + 1) % n;
        for t in [
            [i, j, n + j],
            [i, n + j, n + i],
            [bottom, j, i],
            [top, n + i, n + j],
        ] {
            triangles.push(t.map(crate::mesh::VertexId));
        }
    }
    TriangleMesh {
        positions,
        triangles,
    }
}

/// The default of [`SynthParams::max_faces`].
pub const DEFAULT_MAX_FACES: usize = 2_000_000;

impl SynthParams {
    /// Checks every parameter's range.
    ///
    /// # Errors
    /// [`SynthError::InvalidParams`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), SynthError> {
        let positive = [
            ("edge_length", self.edge_length),
            ("hole_size", self.hole_size),
            ("bump_radius", self.bump_radius),
            ("scale", self.scale),
            ("planarity_tolerance", self.planarity_tolerance),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(SynthError::InvalidParams(format!(
                    "{name} must be positive, not {v}"
                )));
            }
        }
        for (name, v) in [("noise", self.noise), ("bump_height", self.bump_height)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SynthError::InvalidParams(format!(
                    "{name} must be >= 0, not {v}"
                )));
            }
        }
        if !(0.0..1.0).contains(&self.holes) {
            return Err(SynthError::InvalidParams(format!(
                "holes is a share of the area in [0, 1), not {}",
                self.holes
            )));
        }
        if !self.rotation_degrees.is_finite() || self.translate.iter().any(|v| !v.is_finite()) {
            return Err(SynthError::InvalidParams(
                "rotation and translation must be finite".into(),
            ));
        }
        Ok(())
    }
}

/// Where a true model came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "type")]
pub enum Source {
    /// A procedural building.
    Procedural {
        /// Its kind.
        kind: Kind,
        /// The main block's size as used.
        dimensions: Dimensions,
    },
    /// A district of procedural houses ([`district`]).
    District {
        /// Its houses, as placed.
        houses: Vec<DistrictHouse>,
    },
    /// A building of a CityJSON file.
    CityJson {
        /// The file.
        file: String,
        /// The building's id.
        id: String,
        /// What the reader repaired in its surfaces ([`CityBuilding::repairs`]).
        #[serde(default, skip_serializing_if = "Repairs::is_empty")]
        repairs: Repairs,
    },
}

/// A synthetic building: the dense (perturbed) mesh and its ground truth.
#[derive(Clone, Debug)]
pub struct Synthetic {
    /// The dense mesh (after perturbations).
    pub mesh: TriangleMesh,
    /// The true model, in the mesh's coordinates.
    pub model: PolygonalModel,
    /// The true plane of each triangle of `mesh`.
    pub triangle_planes: Vec<PlaneId>,
    /// Where the model came from.
    pub source: Source,
    /// The rotation applied, in degrees (drawn from the seed when asked).
    pub rotation_degrees: f64,
    /// The parameters used.
    pub params: SynthParams,
}

/// Generates the procedural building `params.kind`.
///
/// # Errors
/// [`SynthError::InvalidParams`] for out-of-range parameters or dimensions
/// that do not suit the kind.
pub fn generate(params: &SynthParams) -> Result<Synthetic, SynthError> {
    params.validate()?;
    if params.kind == Kind::District {
        let (model, houses) = district(params.count, params.seed)?;
        return synthesize(&model, Source::District { houses }, params);
    }
    let dimensions = match params.dimensions {
        Some(d) => d,
        None => Dimensions::random(&mut Stream::new(params.seed, Purpose::Shape)),
    };
    let model = build(params.kind, &dimensions)?;
    let source = Source::Procedural {
        kind: params.kind,
        dimensions,
    };
    synthesize(&model, source, params)
}

/// Moves, meshes and perturbs a true model (from [`build`] or [`read_cityjson`]).
///
/// # Errors
/// [`SynthError::InvalidParams`] for out-of-range parameters;
/// [`SynthError::Model`] when a face cannot be meshed (its rings cross in
/// its plane) or the model is not closed.
pub fn synthesize(
    model: &PolygonalModel,
    source: Source,
    params: &SynthParams,
) -> Result<Synthetic, SynthError> {
    params.validate()?;
    let rotation_degrees = if params.random_rotation {
        Stream::new(params.seed, Purpose::Transform).uniform(0.0, 360.0)
    } else {
        params.rotation_degrees
    };
    let centre = bottom_centre(model);
    let map = perturb::similarity(centre, rotation_degrees, params.scale, params.translate);
    // The model was valid before the move: a face the move collapses is
    // the parameters' doing (a scale of 1e-300, a translation of 1e100
    // that leaves the building below the coordinates' resolution).
    let model = model.transformed(map).map_err(|e| {
        SynthError::InvalidParams(format!(
            "scale {:?} and translation {:?} leave the building {:.3e} across at {:.3e} from the origin, which f64 cannot represent ({e}): pick a scale nearer 1 or a smaller translation",
            params.scale,
            params.translate,
            model.size() * params.scale,
            crate::geometry::vector::norm(params.translate),
        ))
    })?;
    let estimate = crate::io::densify::triangle_estimate(&model, params.edge_length);
    if estimate > params.max_faces as f64 {
        return Err(SynthError::TooLarge {
            estimate,
            limit: params.max_faces,
            size: model.size(),
        });
    }
    let mut dense = crate::io::densify::densify(&model, params.edge_length)?;
    if params.open_bottom {
        perturb::open_bottom(&mut dense, &model);
    }
    let patch = params.hole_size * params.edge_length * params.edge_length;
    perturb::holes(&mut dense, params.holes, patch, params.seed);
    perturb::bumps(
        &mut dense,
        &model,
        params.bumps,
        params.bump_height,
        params.bump_radius,
        params.seed,
    );
    perturb::noise(&mut dense, params.noise, params.seed);
    perturb::compact(&mut dense);
    let triangle_planes = dense
        .triangle_face
        .iter()
        .map(|&f| model.faces[f as usize].plane)
        .collect();
    Ok(Synthetic {
        mesh: dense.mesh,
        model,
        triangle_planes,
        source,
        rotation_degrees,
        params: params.clone(),
    })
}

/// The true model as a coarse triangle mesh (its faces triangulated on
/// their own corners, holes respected): what `structura synth --model` writes.
///
/// # Errors
/// As [`synthesize`]: a face whose rings cross in its plane.
pub fn triangulate(model: &PolygonalModel) -> Result<TriangleMesh, SynthError> {
    Ok(model.triangulate()?)
}

/// Centre of the bounding box's bottom face: the fixed point of rotation and scale.
fn bottom_centre(model: &PolygonalModel) -> Point3 {
    let (lo, hi) = model.bounds();
    [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, lo[2]]
}
