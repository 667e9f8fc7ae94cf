//! `structura simplify`: a dense mesh in, a certified piecewise-planar model out.
//!
//! Exit codes: 0 success, 2 usage, 3 bad input, 4 no model (nothing
//! selected, or a result that fails its certificate), 5 solver time-out,
//! 7 the model is certified but the file would not be (rounding to its
//! coordinates and reading it back breaks the certificate), 1 any other
//! failure. On failure nothing is written.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use super::{EXIT_BAD_INPUT, EXIT_USAGE, fail, say};
use clap::{Args, ValueEnum};
use serde::Serialize;
use structura::assembly::cityjson::{Carried, ReferenceSystem, write_cityjson_to};
use structura::candidates::scaffold::{Extent, LineSet};
use structura::certify::Certificate;
use structura::certify::written;
use structura::io::cityjson::CityJsonError;
use structura::io::{InputError, Pick, load_input_within};
use structura::mesh;
use structura::pipeline::params::{Ground, Params};
use structura::pipeline::simplify::{Counts, Simplified, Times, simplify_since};
use structura::selection::{SelectionError, SelectionMethod};
use structura::tools::debug::scaffold::write_debug_files;

use super::segment::ModelArgs;

const EXIT_NO_MODEL: u8 = 4;
const EXIT_TIME_OUT: u8 = 5;
const EXIT_NOT_CERTIFIED_AS_WRITTEN: u8 = 7;

/// Arguments of `structura simplify`.
#[derive(Args)]
pub struct SimplifyArgs {
    /// Input mesh (.off, .obj, .ply, .stl) or CityJSON file (.json,
    /// .city.json, .jsonl: its building's surfaces, triangulated).
    input: PathBuf,
    /// The CityJSON building to simplify (needed when the file has several).
    #[arg(long, value_name = "ID")]
    id: Option<String>,
    /// Output model: .off, .obj or .ply (polygons; holes are written as
    /// triangles), or .json / .city.json (CityJSON 2.0, one LoD 2.2 building).
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// Write a JSON report (parameters, times, counts, certificate).
    #[arg(long, value_name = "FILE")]
    report: Option<PathBuf>,
    /// Write every stage's inspection files (segmentation PLYs and graph,
    /// scaffold OBJ, candidates PLY coloured by coverage, JSON summaries) into this directory.
    #[arg(long, value_name = "DIR")]
    debug_dir: Option<PathBuf>,
    /// Write triangles instead of polygons.
    #[arg(long)]
    triangulate: bool,
    /// The input's up axis (default z). A y- or x-up mesh is turned z-up for
    /// the pipeline (ground plane, roof and wall semantics) and the model
    /// turned back for OFF, OBJ and PLY; CityJSON output stays z-up, as the
    /// format requires. Reports and debug files describe the z-up frame.
    #[arg(long, value_enum, default_value_t = UpArg::Z)]
    up: UpArg,
    /// The coordinate reference system written into CityJSON output:
    /// EPSG:CODE (such as EPSG:7415) or an OGC URL
    /// (https://www.opengis.net/def/crs/…). Default: a CityJSON input's;
    /// without either, the file names none.
    #[arg(long, value_name = "CRS")]
    crs: Option<ReferenceSystem>,
    /// Write CityJSON output on the input CityJSON's transform (its scale
    /// and translate) rather than the model's own grid.
    #[arg(long)]
    keep_transform: bool,
    /// Refuse inputs of more faces (as stored, or triangles after hygiene)
    /// with exit code 3, before any heavy work (default: no limit).
    #[arg(long, value_name = "N")]
    max_faces: Option<usize>,
    /// Print nothing but errors.
    #[arg(short, long)]
    quiet: bool,
    #[command(flatten)]
    pipeline: PipelineArgs,
}

/// The pipeline's parameters on the command line (shared by `simplify`
/// and `batch`).
#[derive(Args)]
pub struct PipelineArgs {
    /// Ground plane for open meshes: auto (default: at the terrain the mesh
    /// includes, which is left out, else at the lowest z), lowest (at the
    /// lowest z), none, or z=VALUE (always, at that height).
    #[arg(long, value_name = "auto|lowest|none|z=VALUE")]
    ground: Option<String>,
    /// Candidate faces: local (default: an adaptive partition, each plane
    /// cutting only near its regions), box (every plane cut by every other
    /// across the box, PolyFit's) or vertices (lines between the structure
    /// graph's corners, the thesis').
    #[arg(long, value_enum)]
    extent: Option<ExtentArg>,
    /// Plane pairs making lines with --extent box or vertices: all
    /// (default, PolyFit's) or graph (the thesis').
    #[arg(long, value_enum)]
    lines: Option<LinesArg>,
    /// Wall-clock budget of the whole run in seconds (default 60). When it
    /// runs out during selection, the best certified model found so far is
    /// written and flagged; before, the run stops with exit code 5.
    #[arg(long, value_name = "SECONDS")]
    time_limit: Option<f64>,
    /// Face selection: auto (default: the cell labelling by one minimum
    /// cut, then the binary program on each independent part of at most
    /// --program-variables variables, kept where its energy is lower), cut
    /// (the labelling alone) or program (the binary program on every
    /// part, started from the labelling, within the whole budget).
    #[arg(long, value_enum, value_name = "METHOD")]
    selection: Option<SelectionArg>,
    /// With --selection auto, the largest independent part, in variables,
    /// the binary program runs on (default 500).
    #[arg(long, value_name = "N")]
    program_variables: Option<usize>,
    /// λ_f, weight of data fitting in face selection, in [0, 1] (default 0.43).
    #[arg(long, value_name = "WEIGHT", allow_negative_numbers = true)]
    lambda_fitting: Option<f64>,
    /// λ_c, weight of coverage (area not covered by the input), in [0, 1] (default 0.27).
    #[arg(long, value_name = "WEIGHT", allow_negative_numbers = true)]
    lambda_coverage: Option<f64>,
    /// λ_m, weight of model complexity (sharp edges), in [0, 1] (default 0.30).
    #[arg(long, value_name = "WEIGHT", allow_negative_numbers = true)]
    lambda_complexity: Option<f64>,
    #[command(flatten)]
    model: ModelArgs,
}

#[derive(Clone, Copy, ValueEnum)]
enum SelectionArg {
    Auto,
    Cut,
    Program,
}

#[derive(Clone, Copy, ValueEnum)]
enum ExtentArg {
    Local,
    Box,
    Vertices,
}

/// Which input axis points up.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum UpArg {
    X,
    Y,
    Z,
}

impl UpArg {
    /// An input point in the pipeline's z-up frame: a rotation that only
    /// swaps and negates coordinates, so it is exact and keeps orientation.
    fn up_to_z(self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        match self {
            UpArg::X => [y, z, x],
            UpArg::Y => [x, -z, y],
            UpArg::Z => [x, y, z],
        }
    }

    /// The inverse of [`UpArg::up_to_z`].
    fn z_to_up(self, [a, b, c]: [f64; 3]) -> [f64; 3] {
        match self {
            UpArg::X => [c, a, b],
            UpArg::Y => [a, c, -b],
            UpArg::Z => [a, b, c],
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum LinesArg {
    Graph,
    All,
}

fn parse_ground(text: &str) -> Option<Ground> {
    match text {
        "auto" | "terrain" => Some(Ground::Auto),
        "lowest" => Some(Ground::Lowest),
        "none" => Some(Ground::None),
        _ => text
            .strip_prefix("z=")
            .and_then(|z| z.parse().ok())
            .filter(|z: &f64| z.is_finite())
            .map(Ground::At),
    }
}

impl PipelineArgs {
    /// The parameters, validated.
    pub fn params(&self) -> Result<Params, String> {
        let mut p = self.model.params().map_err(|e| e.to_string())?;
        if let Some(g) = &self.ground {
            p.ground = parse_ground(g).ok_or_else(|| {
                format!("--ground takes auto, lowest, none or z=VALUE, not '{g}'")
            })?;
        }
        if let Some(e) = self.extent {
            p.scaffold.extent = match e {
                ExtentArg::Local => Extent::Local,
                ExtentArg::Box => Extent::Box,
                ExtentArg::Vertices => Extent::Vertices,
            };
        }
        if let Some(l) = self.lines {
            p.scaffold.lines = match l {
                LinesArg::Graph => LineSet::Graph,
                LinesArg::All => LineSet::All,
            };
        }
        if let Some(t) = self.time_limit {
            if !(t.is_finite() && t > 0.0) {
                return Err(format!("--time-limit must be positive, not {t}"));
            }
            p.selection.time_limit_seconds = t;
        }
        let s = &mut p.selection;
        s.lambda_fitting = self.lambda_fitting.unwrap_or(s.lambda_fitting);
        s.lambda_coverage = self.lambda_coverage.unwrap_or(s.lambda_coverage);
        s.lambda_complexity = self.lambda_complexity.unwrap_or(s.lambda_complexity);
        s.program_variables = self.program_variables.unwrap_or(s.program_variables);
        if let Some(m) = self.selection {
            s.method = match m {
                SelectionArg::Auto => SelectionMethod::Auto,
                SelectionArg::Cut => SelectionMethod::Cut,
                SelectionArg::Program => SelectionMethod::Program,
            };
        }
        p.validate().map_err(|e| e.to_string())?;
        Ok(p)
    }
}

/// What `--report` writes.
#[derive(Serialize)]
struct Report<'a> {
    input: String,
    output: String,
    params: &'a Params,
    times_seconds: TimesSeconds,
    /// What the exact kernel did (describes the run, as the times do).
    kernel: Kernel,
    counts: Counts,
    /// The partition's size (`--extent local`).
    partition: Option<&'a structura::candidates::partition::PartitionFigures>,
    /// How the faces were selected: the method asked for, whose answer
    /// was kept, the energy, and what the cell labelling did.
    selection: SelectionSummary<'a>,
    /// The binary program's independent parts and how each was solved.
    selection_parts: &'a [structura::selection::PartOutcome],
    certificate: &'a Certificate,
    /// The certificate of the file as written and read back.
    written: Written<'a>,
    /// For a CityJSON input (already a polygonal LoD model): how far the
    /// model lies from it, since simplifying it again is lossy.
    #[serde(skip_serializing_if = "Option::is_none")]
    lod_input: Option<LodInput>,
}

/// The sampled distances between a CityJSON input and its model
/// (`structura compare`'s, seed 1).
#[derive(Serialize)]
struct LodInput {
    hausdorff: f64,
    mean: f64,
    diagonal: f64,
}

/// How the faces were selected.
#[derive(Serialize)]
struct SelectionSummary<'a> {
    method: SelectionMethod,
    answer: structura::selection::Answer,
    energy: f64,
    optimal: bool,
    labelling: Option<&'a structura::selection::LabellingFigures>,
}

/// The exact kernel's counters, and whether the filters ran.
#[derive(Serialize)]
struct Kernel {
    filters: bool,
    #[serde(flatten)]
    counts: structura::exact::filter::KernelCounts,
}

/// The certificate of the written file.
#[derive(Serialize)]
struct Written<'a> {
    file: String,
    /// Corners rounding put on one point, welded before writing (OFF, OBJ, PLY).
    welded: written::Welded,
    /// Polygons written as their exact triangles (OFF, OBJ, PLY): rounding
    /// moved their corners off one plane, and the file with them whole
    /// did not pass.
    polygons_split: usize,
    certificate: &'a Certificate,
}

#[derive(Serialize)]
struct TimesSeconds {
    analysis: f64,
    scaffold: f64,
    arrangement: f64,
    coverage: f64,
    selection: f64,
    assembly: f64,
}

impl From<&Times> for TimesSeconds {
    fn from(t: &Times) -> Self {
        TimesSeconds {
            analysis: t.analysis.as_secs_f64(),
            scaffold: t.scaffold.as_secs_f64(),
            arrangement: t.arrangement.as_secs_f64(),
            coverage: t.coverage.as_secs_f64(),
            selection: t.selection.as_secs_f64(),
            assembly: t.assembly.as_secs_f64(),
        }
    }
}

/// A spinner on stderr naming the running stage; hidden with `-q` or when
/// stderr is not a terminal.
fn progress_bar(quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new_spinner();
    bar.enable_steady_tick(std::time::Duration::from_millis(100));
    bar
}

/// The model formats `-o` takes, by extension.
const OUTPUT_EXTENSIONS: [&str; 4] = ["off", "obj", "ply", "json"];

/// Checks the output paths before any work, so that a run never fails
/// after the whole pipeline for a path it could not write, and never
/// replaces what it must not: a known model extension, and destinations
/// that [`mesh::check_destinations`] accepts (existing folders, no special
/// file, not the input, no file named twice under any spelling).
fn check_outputs(args: &SimplifyArgs) -> Result<(), String> {
    let extension = args
        .output
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if !extension
        .as_deref()
        .is_some_and(|e| OUTPUT_EXTENSIONS.contains(&e))
    {
        return Err(format!(
            "{}: the model's format comes from its extension: .off, .obj, .ply or .json (CityJSON)",
            args.output.display()
        ));
    }
    let mut outputs = vec![("model (-o)", args.output.as_path())];
    outputs.extend(
        args.report
            .iter()
            .map(|r| ("report (--report)", r.as_path())),
    );
    mesh::check_destinations(&[&args.input], &outputs).map_err(|e| e.to_string())
}

/// Runs `structura simplify`.
pub fn run(args: SimplifyArgs) -> ExitCode {
    let params = match args.pipeline.params() {
        Ok(p) => p,
        Err(e) => return fail(EXIT_USAGE, &e),
    };
    let cityjson = args
        .output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if args.crs.is_some() && !cityjson {
        let message = format!(
            "--crs applies to CityJSON output (.json), not {}",
            args.output.display()
        );
        return fail(EXIT_USAGE, &message);
    }
    if args.keep_transform && !cityjson {
        let message = format!(
            "--keep-transform applies to CityJSON output (.json), not {}",
            args.output.display()
        );
        return fail(EXIT_USAGE, &message);
    }
    if let Err(message) = check_outputs(&args) {
        return fail(EXIT_USAGE, &message);
    }
    let max_faces = args.max_faces.unwrap_or(usize::MAX);
    // The budget covers reading the input.
    let started = Instant::now();
    let limit = params.selection.time_limit_seconds;
    let deadline = Duration::try_from_secs_f64(limit)
        .ok()
        .and_then(|d| started.checked_add(d));
    let pick = args.id.as_deref().map_or(Pick::Only, Pick::Id);
    let loaded = match load_input_within(&args.input, pick, max_faces, deadline) {
        Ok(l) => l,
        Err(e @ InputError::CityJson(CityJsonError::TimeLimit { .. })) => {
            let message = format!("{e} (--time-limit {limit} s): raise --time-limit");
            return fail(EXIT_TIME_OUT, &message);
        }
        Err(e) => return fail(EXIT_BAD_INPUT, &e),
    };
    // What the output carries, checked before any work: a CityJSON
    // building keeps its id and attributes, the file its
    // reference system (and with --keep-transform its transform); a mesh's
    // model is named by the output's stem.
    let id = loaded.building.clone().unwrap_or_else(|| {
        let stem = args
            .output
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        stem.trim_end_matches(".city").to_string()
    });
    let reference_system = match (&args.crs, &loaded.header.reference_system) {
        (Some(crs), _) => Some(crs.clone()),
        (None, Some(text)) if cityjson => match ReferenceSystem::of_file(text) {
            Ok(crs) => Some(crs),
            Err(e) => {
                let message = format!("{}: the input's referenceSystem: {e}", args.input.display());
                return fail(EXIT_BAD_INPUT, &message);
            }
        },
        (None, _) => None,
    };
    if args.keep_transform && loaded.header.transform.is_none() {
        let message = format!(
            "{}: --keep-transform, but the input has no transform",
            args.input.display()
        );
        return fail(EXIT_USAGE, &message);
    }
    let carried = Carried {
        reference_system,
        transform: loaded.header.transform.filter(|_| args.keep_transform),
        attributes: [(id.clone(), loaded.attributes.clone())].into(),
        lineage: Some(params.lineage()),
    };
    if !loaded.repairs.is_empty() && !args.quiet {
        eprintln!(
            "warning: {}: building '{}' repaired: {}",
            args.input.display(),
            loaded.building.as_deref().unwrap_or_default(),
            loaded.repairs
        );
    }
    let turned;
    let input = if args.up == UpArg::Z {
        &loaded.cleaned.mesh
    } else {
        let mut mesh = loaded.cleaned.mesh.clone();
        mesh.positions
            .iter_mut()
            .for_each(|p| *p = args.up.up_to_z(*p));
        turned = mesh;
        &turned
    };
    let bar = progress_bar(args.quiet);
    let outcome = simplify_since(input, &params, started, &mut |stage| bar.set_message(stage));
    bar.finish_and_clear();
    // The pipeline sees a mesh, not a file: its errors are named here.
    let failed =
        |code: u8, e: &dyn std::fmt::Display| fail(code, &format!("{}: {e}", args.input.display()));
    let result = match outcome {
        Ok(r) => r,
        Err(structura::Error::NoModel(e)) if matches!(e.cause, SelectionError::TimeOut { .. }) => {
            return failed(EXIT_TIME_OUT, &e);
        }
        Err(e @ structura::Error::TimeLimit(_)) => return failed(EXIT_TIME_OUT, &e),
        Err(e @ structura::Error::NoModel(_)) => return failed(EXIT_NO_MODEL, &e),
        Err(e @ (structura::Error::Params(_) | structura::Error::Structure(_))) => {
            return failed(EXIT_BAD_INPUT, &e);
        }
        Err(e) => return failed(1, &e),
    };
    if let Some(dir) = &args.debug_dir {
        let written =
            structura::tools::debug::write_debug(dir, input, &result.analysis).and_then(|_| {
                write_debug_files(
                    dir,
                    &result.scaffold,
                    &result.candidates,
                    Some(&result.coverage),
                )
                .map(drop)
            });
        if let Err(e) = written {
            return fail(1, &e);
        }
    }
    if !result.certificate.is_valid() {
        let message = format!(
            "{}: the result is not certified ({}); nothing written",
            args.input.display(),
            result.certificate.verdict()
        );
        return fail(EXIT_NO_MODEL, &message);
    }
    // The model's bytes, certified as a reader will read them back
    // (rounding to the file's coordinates must not break the certificate).
    // Corners that rounding puts on one point are welded first, and
    // polygons that rounding bent are split when the file needs it.
    let to_file = |p| args.up.z_to_up(p);
    let file = if cityjson {
        let mut bytes = Vec::new();
        write_cityjson_to(
            &mut bytes,
            &result.scaffold,
            &result.assembled,
            &id,
            &carried,
        )
        .map(|()| written::MeshFile {
            certificate: written::certify_bytes(&args.output, &bytes),
            bytes,
            faces: written::Faces::Polygons,
            welded: written::Welded::default(),
            polygons_split: 0,
        })
        .map_err(|e| e.to_string())
    } else {
        written::mesh_file(
            &args.output,
            &result.assembled,
            &result.scaffold,
            args.triangulate,
            to_file,
        )
        .map_err(|e| e.to_string())
    };
    let written::MeshFile {
        bytes,
        welded,
        polygons_split,
        certificate,
        ..
    } = match file {
        Ok(f) => f,
        Err(e) => return fail(1, &e),
    };
    let written_certificate = match certificate {
        Ok(c) => c,
        Err(e) => {
            let message =
                format!("the model as written cannot be read back ({e}); nothing written");
            return fail(EXIT_NOT_CERTIFIED_AS_WRITTEN, &message);
        }
    };
    if !written_certificate.is_valid() {
        // Triangles keep the exact triangulation; say so when they would pass.
        let hint = (!cityjson && !args.triangulate)
            .then(|| {
                written::mesh_file(
                    &args.output,
                    &result.assembled,
                    &result.scaffold,
                    true,
                    to_file,
                )
                .ok()
            })
            .flatten()
            .and_then(|f| f.certificate.ok())
            .filter(Certificate::is_valid)
            .map_or("", |_| " (with --triangulate it would be)");
        let message = format!(
            "{}: the model is certified, but not as written: rounding to the file's coordinates and reading back gives {}; nothing written{hint}",
            args.output.display(),
            written_certificate.verdict()
        );
        return fail(EXIT_NOT_CERTIFIED_AS_WRITTEN, &message);
    }
    // A certificate is topological: the file must also lie where the model
    // does (mesh files in the input's frame, CityJSON z-up).
    let step = match carried.transform {
        Some(t) => t.step(),
        None => written::grid_of(result.mesh.positions.iter().copied()),
    };
    if let Some(why) = written::misplaced(
        &written_certificate.report.bounding_box,
        result
            .mesh
            .positions
            .iter()
            .map(|&p| if cityjson { p } else { args.up.z_to_up(p) }),
        step,
    ) {
        let message = format!("{}: {why}; nothing written", args.output.display());
        return fail(EXIT_NOT_CERTIFIED_AS_WRITTEN, &message);
    }
    let mut staged = match mesh::stage_bytes(&args.output, &bytes) {
        Ok(file) => vec![file],
        Err(e) => return fail(1, &e),
    };
    let counts = Counts::of(&result, input);
    // An LoD model in: what simplifying it again cost (issue 33, item 8).
    let lod_input = (!matches!(loaded.format, structura::io::InputFormat::Mesh(_))).then(|| {
        let d = structura::tools::metrics::distances(input, &result.mesh, None, 1);
        LodInput {
            hausdorff: d.hausdorff,
            mean: d.mean,
            diagonal: d.diagonal,
        }
    });
    if let Some(d) = &lod_input
        && !args.quiet
    {
        eprintln!(
            "warning: {}: the input is already a polygonal LoD model (building '{}'), and its model simplifies it: Hausdorff distance {:.3} ({:.1} % of the diagonal), mean {:.3}",
            args.input.display(),
            loaded.building.as_deref().unwrap_or_default(),
            d.hausdorff,
            100.0 * d.hausdorff / d.diagonal.max(f64::MIN_POSITIVE),
            d.mean
        );
    }
    let report = Report {
        lod_input,
        input: args.input.display().to_string(),
        output: args.output.display().to_string(),
        params: &params,
        times_seconds: (&result.times).into(),
        kernel: Kernel {
            filters: structura::exact::filter::filters_on(),
            counts: result.kernel,
        },
        counts,
        partition: result.partition.as_ref(),
        selection: SelectionSummary {
            method: params.selection.method,
            answer: result.selection.answer,
            energy: result.selection.energy,
            optimal: result.selection.optimal,
            labelling: result.labelling.as_ref(),
        },
        selection_parts: &result.selection.parts,
        certificate: &result.certificate,
        written: Written {
            file: args.output.display().to_string(),
            welded,
            polygons_split,
            certificate: &written_certificate,
        },
    };
    if let Some(path) = &args.report {
        let text = serde_json::to_string_pretty(&report).expect("reports serialise");
        match mesh::stage_bytes(path, text.as_bytes()) {
            Ok(file) => staged.push(file),
            Err(e) => return fail(1, &e),
        }
    }
    // The model and the report appear together or not at all.
    if let Err(e) = mesh::commit_all(staged) {
        return fail(1, &e);
    }
    let stopped = result.selection.parts.iter().filter(|p| p.stopped).count();
    if stopped > 0 {
        eprintln!(
            "warning: {}: the time limit stopped the binary program on {stopped} of {} part(s) before it proved its answer optimal; the best selection found is written ({})",
            args.input.display(),
            result.selection.parts.len(),
            result.selection.answer
        );
    }
    if !args.quiet {
        print_summary(&args, &report.counts, &result, polygons_split);
    }
    ExitCode::SUCCESS
}

/// How many parts each method answered: `3 parts: 2 by the cut, 1 by the program`.
fn parts_by_answer(parts: &[structura::selection::PartOutcome]) -> String {
    use structura::selection::Answer;
    let count = |a: Answer| parts.iter().filter(|p| p.answer == a).count();
    let (cut, program) = (count(Answer::Cut), count(Answer::Program));
    match parts.len() {
        1 => "1 part".to_string(),
        n => format!("{n} parts: {cut} by the cut, {program} by the program"),
    }
}

fn print_summary(args: &SimplifyArgs, c: &Counts, s: &Simplified, polygons_split: usize) {
    let t = &s.times;
    say!("{} -> {}", args.input.display(), args.output.display());
    say!(
        "  input             {} vertices, {} faces",
        c.input_vertices,
        c.input_faces
    );
    say!(
        "  regions           {} grown, {} refined, {} important{} on {} planes ({} graph edges{})",
        c.regions_grown,
        c.regions_refined,
        c.regions_important,
        match c.regions_closing {
            0 => String::new(),
            n => format!(" and {n} closing"),
        },
        c.supporting_planes,
        c.graph_edges,
        match (c.ground_plane_added, c.terrain_removed) {
            (true, true) => ", terrain left out, ground plane added at its height",
            (true, false) => ", ground plane added",
            _ => "",
        }
    );
    say!(
        "  scaffold          {} vertices, {} edges",
        c.scaffold_vertices,
        c.scaffold_edges
    );
    say!(
        "  candidates        {} ({} variables, {} constraints, {} independent part(s))",
        c.candidates,
        c.variables,
        c.constraints,
        c.selection_parts
    );
    say!(
        "  selection         by {} ({}), energy {:.6}{}",
        s.selection.answer,
        parts_by_answer(&s.selection.parts),
        s.selection.energy,
        match (c.selection_proven_optimal, c.selection_parts_unsolved) {
            (true, _) => ", proven optimal".to_string(),
            (false, 0) => String::new(),
            (false, n) => format!("; {n} part(s) left out unsolved"),
        }
    );
    say!(
        "  output            {} faces selected, {} polygons, {} triangles",
        c.selected_faces,
        c.output_polygons,
        c.output_triangles
    );
    let r = &s.certificate.report;
    say!(
        "  certificate       watertight, 2-manifold, outward, no self-intersections; {} component(s), genus {}; of {} as written and read back{}",
        r.components,
        r.genus.map_or("-".into(), |g| g.to_string()),
        args.output.display(),
        match polygons_split {
            0 => String::new(),
            n => format!(
                " ({n} polygon(s) written as their triangles: rounding moved their corners off one plane)"
            ),
        }
    );
    say!(
        "  times             analysis {:.3} s, scaffold {:.3} s, arrangement {:.3} s, coverage {:.3} s, selection {:.3} s, assembly {:.3} s",
        t.analysis.as_secs_f64(),
        t.scaffold.as_secs_f64(),
        t.arrangement.as_secs_f64(),
        t.coverage.as_secs_f64(),
        t.selection.as_secs_f64(),
        t.assembly.as_secs_f64()
    );
}
