//! `structura synth`: synthetic buildings with ground truth.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::say;
use clap::Args;
use structura::mesh::{self, PolygonMesh, TriangleMesh, write_mesh};
use structura::synth::{
    self, CityBuilding, CityJsonError, Dimensions, Kind, Source, SynthError, SynthParams, Synthetic,
};

const EXIT_USAGE: u8 = 2;
const EXIT_BAD_INPUT: u8 = 3;

/// Arguments of `structura synth`.
#[derive(Args)]
pub struct SynthArgs {
    /// Procedural building kind: box, gable, hip, shed, l-gable, l-hip,
    /// t-gable, t-hip, parapet, chimney-dormer, twin, pair, or district
    /// (--count houses of those kinds placed apart on flat ground).
    #[arg(long, default_value = "gable", value_parser = parse_kind, conflicts_with = "cityjson")]
    kind: Kind,
    /// Number of houses of a district (--kind district).
    #[arg(long, default_value_t = 1)]
    count: usize,
    /// Take the true shape from a CityJSON file (.json, or CityJSONSeq .jsonl).
    #[arg(long, value_name = "FILE")]
    cityjson: Option<PathBuf>,
    /// The CityJSON building to use (default: the first usable one).
    #[arg(long, requires = "cityjson", conflicts_with = "all")]
    id: Option<String>,
    /// Convert every building: -o is then a directory receiving ID.EXT and ID.truth.json.
    #[arg(long, requires = "cityjson", conflicts_with_all = ["truth", "model"])]
    all: bool,
    /// Mesh format for --all (off, obj, ply).
    #[arg(long, default_value = "off", requires = "all")]
    format: String,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Footprint length, width, eave and ridge heights (default: drawn from the seed).
    #[arg(long, value_name = "L,W,EAVE,RIDGE", value_parser = parse_numbers::<4>)]
    dimensions: Option<[f64; 4]>,
    /// Gaussian noise, standard deviation per axis (model units).
    #[arg(long, default_value_t = 0.0)]
    noise: f64,
    /// Target edge length of the dense mesh (model units).
    #[arg(long, default_value_t = 0.5)]
    edge_length: f64,
    /// Leave out the ground faces.
    #[arg(long)]
    open_bottom: bool,
    /// Share of the area removed as holes, in [0, 1).
    #[arg(long, default_value_t = 0.0, value_name = "SHARE")]
    holes: f64,
    /// Number of small bumps.
    #[arg(long, default_value_t = 0)]
    bumps: usize,
    /// Rotate about z by a random angle drawn from the seed.
    #[arg(long, conflicts_with = "rotate_deg")]
    rotate: bool,
    /// Rotate about z by this angle (degrees).
    #[arg(long, value_name = "DEGREES")]
    rotate_deg: Option<f64>,
    /// Translation (model units), e.g. 85000,446000,0.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_numbers::<3>, allow_hyphen_values = true)]
    translate: Option<[f64; 3]>,
    /// Uniform scale.
    #[arg(long, default_value_t = 1.0)]
    scale: f64,
    /// Modelling tolerance for CityJSON faces: largest corner distance from the fitted plane.
    #[arg(long, default_value_t = 0.01)]
    planarity_tolerance: f64,
    /// Refuse (exit 3) a dense mesh of more triangles, estimated before any meshing.
    #[arg(long, value_name = "N", default_value_t = synth::DEFAULT_MAX_FACES)]
    max_faces: usize,
    /// Output mesh (.off, .obj, .ply), or a directory with --all.
    #[arg(short, long)]
    output: PathBuf,
    /// Write the ground truth (planes, model, per-triangle planes) as JSON.
    #[arg(long, value_name = "TRUTH.json")]
    truth: Option<PathBuf>,
    /// Write the clean true model as a triangle mesh.
    #[arg(long, value_name = "MODEL.obj")]
    model: Option<PathBuf>,
}

fn parse_kind(s: &str) -> Result<Kind, String> {
    s.parse::<Kind>().map_err(|e| {
        let names: Vec<&str> = Kind::ALL
            .iter()
            .chain(&[Kind::District])
            .map(|k| k.name())
            .collect();
        format!("{e} (one of: {})", names.join(", "))
    })
}

fn parse_numbers<const N: usize>(s: &str) -> Result<[f64; N], String> {
    let values: Vec<f64> = s
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .map_err(|_| format!("'{v}' is not a number"))
        })
        .collect::<Result<_, _>>()?;
    values
        .try_into()
        .map_err(|_| format!("expected {N} comma-separated numbers"))
}

impl SynthArgs {
    fn params(&self) -> SynthParams {
        SynthParams {
            kind: self.kind,
            count: self.count,
            dimensions: self
                .dimensions
                .map(|[length, width, eave, ridge]| Dimensions {
                    length,
                    width,
                    eave,
                    ridge,
                }),
            seed: self.seed,
            edge_length: self.edge_length,
            noise: self.noise,
            open_bottom: self.open_bottom,
            holes: self.holes,
            bumps: self.bumps,
            rotation_degrees: self.rotate_deg.unwrap_or(0.0),
            random_rotation: self.rotate,
            scale: self.scale,
            translate: self.translate.unwrap_or([0.0; 3]),
            planarity_tolerance: self.planarity_tolerance,
            max_faces: self.max_faces,
            ..SynthParams::default()
        }
    }
}

/// The mesh formats synth writes, by extension.
const MESH_EXTENSIONS: [&str; 3] = ["off", "obj", "ply"];

/// Checks the outputs before any work (exit 2 when they are wrong): mesh
/// extensions for the mesh and the true model, a format for `--all`, and
/// destinations [`mesh::check_destinations`] accepts. With `--all`, `-o`
/// is a folder, made when missing, whose parent must exist.
fn check_outputs(args: &SynthArgs) -> Result<(), String> {
    let inputs: Vec<&Path> = args.cityjson.iter().map(PathBuf::as_path).collect();
    if args.all {
        if !MESH_EXTENSIONS.contains(&args.format.to_ascii_lowercase().as_str()) {
            return Err(format!(
                "--format takes off, obj or ply, not '{}'",
                args.format
            ));
        }
        if args.output.exists() && !args.output.is_dir() {
            return Err(format!(
                "{}: with --all, -o is a folder, and this is a file",
                args.output.display()
            ));
        }
        let parent = args.output.parent().filter(|p| !p.as_os_str().is_empty());
        if parent.is_some_and(|p| !p.is_dir()) {
            return Err(format!(
                "{}: its folder does not exist",
                args.output.display()
            ));
        }
        return Ok(());
    }
    let meshes = std::iter::once(("mesh (-o)", &args.output))
        .chain(args.model.iter().map(|p| ("true model (--model)", p)));
    for (role, path) in meshes {
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        if !extension
            .as_deref()
            .is_some_and(|e| MESH_EXTENSIONS.contains(&e))
        {
            return Err(format!(
                "{}: the format of the {role} comes from its extension: .off, .obj or .ply",
                path.display()
            ));
        }
    }
    let mut outputs = vec![("mesh (-o)", args.output.as_path())];
    outputs.extend(args.truth.iter().map(|p| ("truth (--truth)", p.as_path())));
    outputs.extend(
        args.model
            .iter()
            .map(|p| ("true model (--model)", p.as_path())),
    );
    mesh::check_destinations(&inputs, &outputs).map_err(|e| e.to_string())
}

/// Runs `structura synth`.
pub fn run(args: SynthArgs) -> ExitCode {
    let params = args.params();
    if let Err(e) = params.validate() {
        return fail(EXIT_USAGE, &e);
    }
    if let Err(message) = check_outputs(&args) {
        eprintln!("error: {message}");
        return ExitCode::from(EXIT_USAGE);
    }
    let result = match &args.cityjson {
        None => synth::generate(&params).map_err(|e| (exit_code(&e), e)),
        Some(file) if args.all => return all_buildings(file, &params, &args.output, &args.format),
        Some(file) => one_building(file, args.id.as_deref(), &params),
    };
    match result.and_then(|s| write_outputs(&s, &args).map_err(|e| (ExitCode::FAILURE, e))) {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, e)) => {
            eprintln!("error: {e}");
            code
        }
    }
}

fn exit_code(e: &SynthError) -> ExitCode {
    match e {
        SynthError::InvalidParams(_) => ExitCode::from(EXIT_USAGE),
        SynthError::Write(_) => ExitCode::FAILURE,
        _ => ExitCode::from(EXIT_BAD_INPUT),
    }
}

fn fail(code: u8, e: &SynthError) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(code)
}

fn read(file: &Path, params: &SynthParams) -> Result<Vec<CityBuilding>, (ExitCode, SynthError)> {
    synth::read_cityjson(file, params.planarity_tolerance).map_err(|e| {
        let e = SynthError::from(e);
        (exit_code(&e), e)
    })
}

fn from_city(
    file: &Path,
    building: CityBuilding,
    params: &SynthParams,
) -> Result<Synthetic, SynthError> {
    let unusable = |reason: synth::Unusable| {
        SynthError::from(CityJsonError::Unusable {
            path: file.to_path_buf(),
            id: building.id.clone(),
            reason,
        })
    };
    let model = building.model.clone().map_err(unusable)?;
    if !building.repairs.is_empty() {
        eprintln!(
            "warning: {}: building '{}' repaired: {}",
            file.display(),
            building.id,
            building.repairs
        );
    }
    let source = Source::CityJson {
        file: file.display().to_string(),
        id: building.id.clone(),
        repairs: building.repairs,
    };
    synth::synthesize(&model, source, params).map_err(|e| match e {
        SynthError::Model(m) => unusable(m.into()),
        other => other,
    })
}

fn one_building(
    file: &Path,
    id: Option<&str>,
    params: &SynthParams,
) -> Result<Synthetic, (ExitCode, SynthError)> {
    let buildings = read(file, params)?;
    let count = buildings.len();
    let bad = |e: SynthError| (exit_code(&e), e);
    match id {
        Some(id) => {
            let b = buildings.into_iter().find(|b| b.id == id).ok_or_else(|| {
                bad(SynthError::from(CityJsonError::UnknownBuilding {
                    path: file.to_path_buf(),
                    id: id.to_string(),
                    count,
                }))
            })?;
            from_city(file, b, params).map_err(bad)
        }
        None => {
            let mut last = None;
            for b in buildings {
                match from_city(file, b, params) {
                    Ok(s) => return Ok(s),
                    Err(e) => last = Some(e),
                }
            }
            Err(bad(last.unwrap_or_else(|| {
                SynthError::from(CityJsonError::Invalid {
                    path: file.to_path_buf(),
                    message: "the file has no building".into(),
                })
            })))
        }
    }
}

fn all_buildings(file: &Path, params: &SynthParams, dir: &Path, ext: &str) -> ExitCode {
    let buildings = match read(file, params) {
        Ok(b) => b,
        Err((code, e)) => {
            eprintln!("error: {e}");
            return code;
        }
    };
    if let Err(e) = std::fs::create_dir_all(dir) {
        eprintln!("error: {}: cannot create the directory: {e}", dir.display());
        return ExitCode::FAILURE;
    }
    let (mut converted, total) = (0, buildings.len());
    for b in buildings {
        let stem = mesh::file_name_of_id(&b.id);
        let written = from_city(file, b, params).and_then(|s| {
            write_mesh_file(&dir.join(format!("{stem}.{ext}")), &s.mesh)?;
            synth::write_truth(&dir.join(format!("{stem}.truth.json")), &s)?;
            Ok(())
        });
        match written {
            Ok(()) => converted += 1,
            Err(e @ SynthError::Write(_)) => return fail(1, &e),
            Err(e) => eprintln!("skipped: {e}"),
        }
    }
    say!(
        "{converted} of {total} buildings written to {}",
        dir.display()
    );
    ExitCode::SUCCESS
}

fn write_mesh_file(path: &Path, mesh: &TriangleMesh) -> Result<(), SynthError> {
    Ok(write_mesh(path, &PolygonMesh::from_triangles(mesh))?)
}

/// Writes the mesh, and the truth and true model when asked, all at once
/// (staged, then put in place together), then says what was written.
fn write_outputs(s: &Synthetic, args: &SynthArgs) -> Result<(), SynthError> {
    let stage_mesh = |path: &Path, mesh: &TriangleMesh| {
        mesh::stage_mesh_with(
            path,
            &PolygonMesh::from_triangles(mesh),
            mesh::WriteOptions::default(),
        )
    };
    let mut staged = vec![stage_mesh(&args.output, &s.mesh)?];
    let mut lines = vec![format!(
        "{}: {} vertices, {} triangles",
        args.output.display(),
        s.mesh.vertex_count(),
        s.mesh.face_count()
    )];
    if let Some(path) = &args.truth {
        staged.push(synth::stage_truth(path, s)?);
        lines.push(format!(
            "{}: {} true planes",
            path.display(),
            s.model.planes.len()
        ));
    }
    if let Some(path) = &args.model {
        staged.push(stage_mesh(path, &synth::triangulate(&s.model)?)?);
        lines.push(format!(
            "{}: the true model ({} faces)",
            path.display(),
            s.model.faces.len()
        ));
    }
    mesh::commit_all(staged)?;
    for line in lines {
        say!("{line}");
    }
    Ok(())
}
