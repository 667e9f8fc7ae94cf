//! `structura bench`: the whole pipeline on the shared real meshes, a set
//! of generator buildings and a scaling series, one fresh process per run
//! (`structura bench-run`), written up as `docs/results.md`.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use super::{EXIT_BAD_INPUT, EXIT_USAGE, fail, say};
use clap::Args;
use structura::exact::{Number, Rational};
use structura::mesh::{self, Format, PlyEncoding, PolygonMesh, TriangleMesh, WriteOptions};
use structura::pipeline::params::Params;
use structura::synth::{self, Kind, SynthParams, generate, triangulate};
use structura::tools::bench::results::{Entry, Header, markdown};
use structura::tools::bench::throughput::{self, Way};
use structura::tools::bench::{Outcome, Run, accuracy, run::run};
use structura::tools::bench::{lod2, selection};

/// Seed of the distance samples.
const SAMPLE_SEED: u64 = 1;
/// Generator buildings of the main table: edge length and noise (σ per axis), in metres.
const BUILDING_EDGE: f64 = 0.25;
const BUILDING_NOISE: f64 = 0.05;
/// The scaling series: kind, seed, and noise as a share of the edge length.
const SCALING_KIND: Kind = Kind::LHip;
const SCALING_NOISE_SHARE: f64 = 0.1;
/// Noise of the district series (σ per axis, metres).
const DISTRICT_NOISE: f64 = 0.05;

/// Arguments of `structura bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Directory of real meshes (every .off, .obj, .ply and .stl file in it).
    #[arg(long, value_name = "DIR", default_value = "../shared/data/real")]
    data: PathBuf,
    /// Generator kinds for the main table (comma-separated; `none` for none).
    #[arg(
        long,
        value_name = "KINDS",
        default_value = "gable,hip,l-hip,t-gable,chimney-dormer,twin"
    )]
    buildings: String,
    /// Approximate face counts of the scaling series (comma-separated; `none` for none).
    #[arg(long, value_name = "FACES", default_value = "10000,100000,1000000")]
    scaling: String,
    /// House counts of the district series (comma-separated; `none` for none).
    #[arg(long, value_name = "COUNTS", default_value = "1,3,10,30")]
    districts: String,
    /// Importance levels at which each real mesh is run again for the
    /// plane-count section (comma-separated; `none` for none).
    #[arg(long, value_name = "LEVELS", default_value = "0.01,0.005,0.002,0.001")]
    importances: String,
    /// Buildings of the throughput section (`structura batch` on one and
    /// two threads; 0 for none).
    #[arg(long, value_name = "N", default_value_t = 30)]
    throughput: usize,
    /// A Python with structura's module and Dask (`make python-test`
    /// makes target/python-venv/bin/python): the throughput section then
    /// also runs python/examples/dask_tile.py on one and two workers.
    #[arg(long, value_name = "PYTHON")]
    python: Option<PathBuf>,
    /// Measure only the throughput section and replace it in the output,
    /// keeping the rest of the file.
    #[arg(long)]
    only_throughput: bool,
    /// Directory of CityJSON files for the LoD2 round-trip section (every
    /// .json and .jsonl file in it; skipped when absent).
    #[arg(long, value_name = "DIR", default_value = "../shared/data/lod2")]
    lod2: PathBuf,
    /// Measure only the LoD2 round-trip section and replace it in the
    /// output, keeping the rest of the file.
    #[arg(long, conflicts_with = "only_throughput")]
    only_lod2: bool,
    /// Measure only the selection section (the cut, the program and auto
    /// on the real meshes by importance, the districts and the LoD2 round
    /// trip at importance 0.002) and replace it in the output, keeping the
    /// rest of the file.
    #[arg(long, conflicts_with_all = ["only_throughput", "only_lod2"])]
    only_selection: bool,
    /// Parameters of the LoD2 round trip's `simplify` runs (TOML or JSON, as
    /// `simplify --params`; default: the defaults), for measuring settings.
    #[arg(long, value_name = "FILE")]
    lod2_params: Option<PathBuf>,
    /// Runs per mesh (medians are reported).
    #[arg(long, default_value_t = 5)]
    runs: usize,
    /// Where to write the results.
    #[arg(short, long, value_name = "FILE", default_value = "docs/results.md")]
    output: PathBuf,
    /// Working directory for generated inputs, models and run records.
    #[arg(long, value_name = "DIR", default_value = "target/bench")]
    work: PathBuf,
}

/// Arguments of the hidden `structura bench-run`: one run in this process.
#[derive(Args)]
pub struct BenchRunArgs {
    /// Input mesh.
    input: PathBuf,
    /// Where to write the model (polygons).
    #[arg(long)]
    model: PathBuf,
    /// Where to write the run's record (JSON).
    #[arg(long)]
    record: PathBuf,
    /// The importance (default: the parameters' default).
    #[arg(long)]
    importance: Option<f64>,
}

/// One mesh to measure.
struct Input {
    name: String,
    origin: String,
    path: PathBuf,
    truth: Option<TriangleMesh>,
    /// The importance to run at (default: the parameters').
    importance: Option<f64>,
}

/// Runs `structura bench-run`.
pub fn run_one(args: BenchRunArgs) -> ExitCode {
    let mut params = Params::default();
    if let Some(importance) = args.importance {
        params.importance = importance;
    }
    let record = match run(&args.input, &args.model, &params) {
        Ok(r) => r,
        Err(e @ structura::Error::Read(_)) => return fail(EXIT_BAD_INPUT, &e),
        Err(e) => return fail(1, &e),
    };
    let text = serde_json::to_string_pretty(&record).expect("run records serialise");
    match mesh::write_file_atomically(&args.record, text.as_bytes()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(1, &e),
    }
}

/// Runs `structura bench`.
pub fn run_all(args: BenchArgs) -> ExitCode {
    if args.runs == 0 {
        return fail(2, &"--runs must be at least 1");
    }
    match measure(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e.code, &e.message),
    }
}

struct Failure {
    code: u8,
    message: String,
}

impl<E: std::fmt::Display> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure {
            code: 1,
            message: e.to_string(),
        }
    }
}

fn measure(args: &BenchArgs) -> Result<(), Failure> {
    if args.only_throughput || args.only_lod2 || args.only_selection {
        let old = std::fs::read_to_string(&args.output).map_err(|e| Failure {
            code: EXIT_BAD_INPUT,
            message: format!("{}: {e}", args.output.display()),
        })?;
        let text = if args.only_lod2 {
            throughput::replace_titled(&old, lod2::TITLE, &measure_lod2(args)?)
        } else if args.only_selection {
            throughput::replace_titled(&old, selection::TITLE, &measure_selection(args)?)
        } else {
            throughput::replace_section(&old, &measure_throughput(args)?)
        };
        mesh::write_file_atomically(&args.output, text.as_bytes())?;
        say!("{}", args.output.display());
        return Ok(());
    }
    let inputs_dir = args.work.join("inputs");
    std::fs::create_dir_all(&inputs_dir)?;
    let mut inputs = real_meshes(&args.data)?;
    for kind in list(&args.buildings)? {
        inputs.push(building(kind, &inputs_dir)?);
    }
    let scaling_inputs = list(&args.scaling)?
        .into_iter()
        .map(|faces| scaling_mesh(faces, &inputs_dir))
        .collect::<Result<Vec<_>, _>>()?;
    let entries = inputs
        .iter()
        .map(|i| entry(i, args, true))
        .collect::<Result<Vec<_>, _>>()?;
    let scaling = scaling_inputs
        .iter()
        .map(|i| entry(i, args, false))
        .collect::<Result<Vec<_>, _>>()?;
    let mut detail = Vec::new();
    for level in list::<f64>(&args.importances)? {
        for mesh in real_meshes(&args.data)? {
            detail.push(Input {
                name: format!("{} @ {level}", mesh.name),
                importance: Some(level),
                ..mesh
            });
        }
    }
    detail.sort_by(|a, b| a.path.cmp(&b.path));
    let districts: Vec<Input> = list(&args.districts)?
        .into_iter()
        .map(|count| district(count, &inputs_dir))
        .collect::<Result<_, _>>()?;
    let planes = detail
        .iter()
        .chain(&districts)
        .map(|i| entry(i, args, true))
        .collect::<Result<Vec<_>, _>>()?;
    let mut text = markdown(&header(), &entries, &scaling, &planes);
    if args.throughput > 0 {
        text = throughput::replace_section(&text, &measure_throughput(args)?);
    }
    if args.lod2.is_dir() {
        text = throughput::replace_titled(&text, lod2::TITLE, &measure_lod2(args)?);
    }
    text = throughput::replace_titled(&text, selection::TITLE, &measure_selection(args)?);
    mesh::write_file_atomically(&args.output, text.as_bytes())?;
    say!("{}", args.output.display());
    Ok(())
}

/// The LoD2 round-trip section: every building of every CityJSON file in
/// `args.lod2` that converts, at each of [`lod2::NOISES`], one after another.
fn measure_lod2(args: &BenchArgs) -> Result<String, Failure> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(&args.lod2)
        .map_err(|e| Failure {
            code: EXIT_BAD_INPUT,
            message: format!("{}: {e}", args.lod2.display()),
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .is_some_and(|x| x.eq_ignore_ascii_case("json") || x.eq_ignore_ascii_case("jsonl"))
        })
        .collect();
    files.sort();
    let (params, how) = match &args.lod2_params {
        Some(path) => (
            Params::from_file(path)
                .and_then(|p| p.validate().map(|()| p))
                .map_err(|e| Failure {
                    code: match e {
                        structura::pipeline::params::ParamsError::OutOfRange { .. }
                        | structura::pipeline::params::ParamsError::Conflict(_) => EXIT_USAGE,
                        _ => EXIT_BAD_INPUT,
                    },
                    message: e.to_string(),
                })?,
            format!("with the parameters of `{}`", path.display()),
        ),
        None => (Params::default(), "at defaults".to_string()),
    };
    let mut rows = Vec::new();
    for file in &files {
        let buildings = synth::read_cityjson(file, SynthParams::default().planarity_tolerance)?;
        for b in &buildings {
            let Ok(model) = &b.model else { continue };
            for noise in lod2::NOISES {
                let row = lod2::round_trip(file, &b.id, model, noise, &params);
                match &row.outcome {
                    Ok(m) => say!(
                        "{} {} σ {noise}: {}/{} planes, Hausdorff {:.3}",
                        row.file,
                        row.id,
                        m.recovered,
                        m.true_planes,
                        m.hausdorff
                    ),
                    Err(e) => say!("{} {} σ {noise}: not measured: {e}", row.file, row.id),
                }
                rows.push(row);
            }
        }
    }
    let source = args.lod2.display().to_string();
    Ok(lod2::section(&rows, &measured_on(), &source, &how))
}

/// The importance of the selection section's districts and LoD2 buildings.
const SELECTION_IMPORTANCE: f64 = 0.002;
/// The selection-heavy LoD2 buildings (file, id) whose batch runs the
/// selection section times on one and two threads, two copies each.
const SELECTION_HEAVY: [(&str, &str); 2] = [
    ("cjio-multi_lod.city.json", "408703"),
    ("cjio-multi_lod.city.json", "3194274"),
];

/// The selection section: the real meshes at each importance of
/// `args.importances`, the districts of `args.districts` and every LoD2
/// building at σ 0.05 at importance 0.002, each by the three methods;
/// then `structura batch` on one and two threads over the
/// selection-heavy buildings.
fn measure_selection(args: &BenchArgs) -> Result<String, Failure> {
    let mut rows = Vec::new();
    let levels = list::<f64>(&args.importances)?;
    for input in real_meshes(&args.data)? {
        let mesh = mesh::load(&input.path)?.cleaned.mesh;
        for &importance in &levels {
            eprintln!("bench: selection, {} at {importance}", input.name);
            let params = Params {
                importance,
                ..Params::default()
            };
            rows.push(selection::measure(&input.name, "real", &mesh, &params));
        }
    }
    let params = Params {
        importance: SELECTION_IMPORTANCE,
        ..Params::default()
    };
    for count in list::<usize>(&args.districts)? {
        eprintln!("bench: selection, district of {count}");
        let house = generate(&SynthParams {
            kind: Kind::District,
            count,
            seed: 1,
            noise: DISTRICT_NOISE,
            open_bottom: true,
            ..SynthParams::default()
        })?;
        let name = format!("district-{count}");
        rows.push(selection::measure(&name, "district", &house.mesh, &params));
    }
    for (file, id, house) in lod2_meshes(args)? {
        eprintln!("bench: selection, {file} {id}");
        let name = format!("{file} {id}");
        rows.push(selection::measure(&name, "lod2", &house.mesh, &params));
    }
    let batch = match args.lod2.is_dir() {
        true => Some(selection_batch(args)?),
        false => None,
    };
    let how = format!(
        "districts (seed 1, σ {DISTRICT_NOISE}, open bottoms) and LoD2 buildings (σ 0.05, seed 1) at importance {SELECTION_IMPORTANCE}"
    );
    Ok(selection::section(
        &rows,
        batch.as_deref(),
        &measured_on(),
        &how,
    ))
}

/// Every building of the LoD2 files that converts, meshed at σ 0.05 (seed 1).
fn lod2_meshes(args: &BenchArgs) -> Result<Vec<(String, String, synth::Synthetic)>, Failure> {
    let mut out = Vec::new();
    if !args.lod2.is_dir() {
        return Ok(out);
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(&args.lod2)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json" || x == "jsonl"))
        .collect();
    files.sort();
    for file in &files {
        let name = stem(file);
        for b in synth::read_cityjson(file, SynthParams::default().planarity_tolerance)? {
            let Ok(model) = &b.model else { continue };
            let house = lod2::noisy(file, &b.id, model, 0.05)?;
            out.push((name.clone(), b.id.clone(), house));
        }
    }
    Ok(out)
}

/// `structura batch` on one and two threads, alternately, over two copies
/// each of [`SELECTION_HEAVY`] at importance 0.002: the medians and their ratio.
fn selection_batch(args: &BenchArgs) -> Result<String, Failure> {
    let dir = args.work.join("selection-batch");
    let input = dir.join("buildings");
    if input.exists() {
        std::fs::remove_dir_all(&input)?;
    }
    std::fs::create_dir_all(&input)?;
    for (file, id) in SELECTION_HEAVY {
        let path = args.lod2.join(file);
        let buildings = synth::read_cityjson(&path, SynthParams::default().planarity_tolerance)?;
        let Some(Ok(model)) = buildings.iter().find(|b| b.id == id).map(|b| &b.model) else {
            return Err(format!("{}: no usable building {id}", path.display()).into());
        };
        let house = lod2::noisy(&path, id, model, 0.05)?;
        for copy in 1..=2 {
            let out = input.join(format!("{id}-{copy}.off"));
            mesh::write_mesh(&out, &PolygonMesh::from_triangles(&house.mesh))?;
        }
    }
    let exe = std::env::current_exe()?;
    let mut seconds = [Vec::new(), Vec::new()];
    for k in 0..args.runs {
        for (j, jobs) in [1, 2].into_iter().enumerate() {
            eprintln!(
                "bench: selection batch, --jobs {jobs} run {}/{}",
                k + 1,
                args.runs
            );
            let out = dir.join(format!("out-{jobs}.city.json"));
            let start = std::time::Instant::now();
            let status = Command::new(&exe)
                .arg("batch")
                .arg(&input)
                .arg("-o")
                .arg(&out)
                .args(["--jobs", &jobs.to_string(), "-q", "--importance"])
                .arg(SELECTION_IMPORTANCE.to_string())
                .status()?;
            // Exit 6: some buildings failed (their models not certified
            // as written, say); the time is still the batch's.
            if !matches!(status.code(), Some(0 | 6)) {
                return Err(format!("selection batch --jobs {jobs} failed ({status})").into());
            }
            seconds[j].push(start.elapsed().as_secs_f64());
        }
    }
    let [one, two] = seconds.map(|s| structura::tools::bench::median(&s).unwrap_or(f64::NAN));
    let ids: Vec<String> = SELECTION_HEAVY
        .iter()
        .map(|(_, id)| id.to_string())
        .collect();
    Ok(format!(
        "`structura batch DIR -o OUT --importance {SELECTION_IMPORTANCE}` over two copies each of \
         multi_lod {} (σ 0.05, seed 1), median of {} runs: `--jobs 1` {one:.2} s, `--jobs 2` \
         {two:.2} s, **{:.2}×** (target 1.7×: **{}**).\n",
        ids.join(" and "),
        args.runs,
        one / two,
        if one / two >= 1.7 { "met" } else { "not met" }
    ))
}

/// The throughput buildings' kinds: the first ten of [`Kind::ALL`] (the
/// single houses), seeds 1, 2, … in turn.
const THROUGHPUT_KINDS: usize = 10;

/// The throughput section: `args.throughput` generator buildings in a
/// directory through `structura batch` on one and two threads (and the
/// Dask example on one and two workers with `--python`), alternately.
fn measure_throughput(args: &BenchArgs) -> Result<String, Failure> {
    let dir = args.work.join("throughput");
    let input = dir.join("buildings");
    if input.exists() {
        std::fs::remove_dir_all(&input)?;
    }
    std::fs::create_dir_all(&input)?;
    for k in 0..args.throughput {
        let kind = Kind::ALL[k % THROUGHPUT_KINDS];
        let seed = (k / THROUGHPUT_KINDS + 1) as u64;
        let params = SynthParams {
            kind,
            seed,
            edge_length: BUILDING_EDGE,
            noise: BUILDING_NOISE,
            ..SynthParams::default()
        };
        let house = generate(&params)?;
        let path = input.join(format!("{kind}-{seed}.off"));
        mesh::write_mesh(&path, &PolygonMesh::from_triangles(&house.mesh))?;
    }
    let exe = std::env::current_exe()?;
    let mut ways = Vec::new();
    for jobs in [1, 2] {
        ways.push(Way {
            command: format!("structura batch DIR -o OUT --jobs {jobs}"),
            workers: jobs,
            seconds: Vec::new(),
        });
    }
    if args.python.is_some() {
        for workers in [1, 2] {
            ways.push(Way {
                command: format!(
                    "python python/examples/dask_tile.py DIR -o OUT --workers {workers}"
                ),
                workers,
                seconds: Vec::new(),
            });
        }
    }
    for k in 0..args.runs {
        for way in &mut ways {
            eprintln!(
                "bench: throughput, {} run {}/{}",
                way.command,
                k + 1,
                args.runs
            );
            let out = dir.join(format!(
                "out-{}-{}.city.json",
                way.workers,
                ways_index(&way.command)
            ));
            let timing = dir.join("timing.json");
            let mut command = match &args.python {
                Some(python) if way.command.starts_with("python") => {
                    let mut c = Command::new(python);
                    c.arg(
                        Path::new(env!("CARGO_MANIFEST_DIR")).join("python/examples/dask_tile.py"),
                    )
                    .arg(&input)
                    .arg("-o")
                    .arg(&out)
                    .args(["--workers", &way.workers.to_string(), "--timing"])
                    .arg(&timing);
                    c
                }
                _ => {
                    let mut c = Command::new(&exe);
                    c.arg("batch").arg(&input).arg("-o").arg(&out).args([
                        "--jobs",
                        &way.workers.to_string(),
                        "-q",
                    ]);
                    c
                }
            };
            let start = std::time::Instant::now();
            let status = command.status()?;
            let mut seconds = start.elapsed().as_secs_f64();
            if !status.success() {
                return Err(format!("throughput: {} failed ({status})", way.command).into());
            }
            if way.command.starts_with("python") {
                // The cluster's processes may still be exiting: let them
                // go before the next way runs.
                std::thread::sleep(std::time::Duration::from_secs(2));
                let text = std::fs::read_to_string(&timing)?;
                let value: serde_json::Value = serde_json::from_str(&text)?;
                seconds = value["seconds"]
                    .as_f64()
                    .ok_or_else(|| format!("{}: no seconds", timing.display()))?;
            }
            way.seconds.push(seconds);
        }
    }
    let origin = format!(
        "{} kinds × seeds 1–{} of `structura synth --edge-length {BUILDING_EDGE} --noise {BUILDING_NOISE}`, one OFF file each",
        THROUGHPUT_KINDS.min(args.throughput),
        args.throughput.div_ceil(THROUGHPUT_KINDS)
    );
    Ok(throughput::section(
        &origin,
        args.throughput,
        &ways,
        &measured_on(),
    ))
}

/// "on DATE (MACHINE; BUILD)" for a section's first line.
fn measured_on() -> String {
    let h = header();
    format!("on {} ({}; {})", h.date, h.machine, h.build)
}

/// 0 for `structura batch`, 1 for the Dask example: keeps their outputs apart.
fn ways_index(command: &str) -> usize {
    usize::from(command.starts_with("python"))
}

fn list<T: std::str::FromStr>(text: &str) -> Result<Vec<T>, Failure>
where
    T::Err: std::fmt::Display,
{
    if text == "none" || text.is_empty() {
        return Ok(Vec::new());
    }
    text.split(',')
        .map(|w| {
            w.trim().parse().map_err(|e| Failure {
                code: 2,
                message: format!("'{w}': {e}"),
            })
        })
        .collect()
}

fn real_meshes(dir: &Path) -> Result<Vec<Input>, Failure> {
    let entries = std::fs::read_dir(dir).map_err(|e| Failure {
        code: EXIT_BAD_INPUT,
        message: format!("{}: {e}", dir.display()),
    })?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| Format::from_path(p).is_ok())
        .collect();
    paths.sort();
    Ok(paths
        .into_iter()
        .map(|path| Input {
            name: stem(&path),
            origin: format!("`{}`", path.display()),
            path,
            truth: None,
            importance: None,
        })
        .collect())
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .map_or("mesh".into(), |s| s.to_string_lossy().into_owned())
}

fn building(kind: Kind, dir: &Path) -> Result<Input, Failure> {
    let params = SynthParams {
        kind,
        seed: 3,
        edge_length: BUILDING_EDGE,
        noise: BUILDING_NOISE,
        ..SynthParams::default()
    };
    let origin = format!(
        "`structura synth --kind {kind} --seed 3 --edge-length {BUILDING_EDGE} --noise {BUILDING_NOISE}`"
    );
    generated(&params, format!("synth-{kind}"), origin, dir)
}

/// A district of `count` houses (seed 1, noise 0.05, edge 0.5, open
/// bottoms, as MVS meshes of a neighbourhood are), with its truth.
fn district(count: usize, dir: &Path) -> Result<Input, Failure> {
    let params = SynthParams {
        kind: Kind::District,
        count,
        seed: 1,
        noise: DISTRICT_NOISE,
        open_bottom: true,
        ..SynthParams::default()
    };
    let origin = format!(
        "`structura synth --kind district --count {count} --seed 1 --noise {DISTRICT_NOISE} --open-bottom`"
    );
    generated(&params, format!("district-{count}"), origin, dir)
}

/// The generator's mesh of `params`, written as `dir/NAME.off`, with its truth.
fn generated(
    params: &SynthParams,
    name: String,
    origin: String,
    dir: &Path,
) -> Result<Input, Failure> {
    let house = generate(params)?;
    let path = dir.join(format!("{name}.off"));
    mesh::write_mesh(&path, &PolygonMesh::from_triangles(&house.mesh))?;
    Ok(Input {
        origin,
        name,
        path,
        truth: Some(triangulate(&house.model)?),
        importance: None,
    })
}

/// A generated mesh of about `faces` faces (binary PLY): the edge length
/// is scaled from a trial mesh's face count.
fn scaling_mesh(faces: usize, dir: &Path) -> Result<Input, Failure> {
    let trial = SynthParams {
        kind: SCALING_KIND,
        seed: 1,
        ..SynthParams::default()
    };
    let trial_faces = generate(&trial)?.mesh.triangles.len();
    let edge_length = trial.edge_length * (trial_faces as f64 / faces as f64).sqrt();
    let params = SynthParams {
        edge_length,
        noise: SCALING_NOISE_SHARE * edge_length,
        ..trial
    };
    let house = generate(&params)?;
    let name = format!("scale-{faces}");
    let path = dir.join(format!("{name}.ply"));
    let options = WriteOptions {
        format: None,
        ply_encoding: PlyEncoding::BinaryLittleEndian,
    };
    mesh::write_mesh_with(&path, &PolygonMesh::from_triangles(&house.mesh), options)?;
    Ok(Input {
        origin: format!(
            "`structura synth --kind {SCALING_KIND} --seed 1 --edge-length {edge_length:.5} --noise {:.5}` (binary PLY)",
            params.noise
        ),
        name,
        path,
        truth: None,
        importance: None,
    })
}

/// Runs the pipeline `args.runs` times on `input`, each in a fresh
/// process, and measures accuracy once when asked and a model was made.
fn entry(input: &Input, args: &BenchArgs, with_accuracy: bool) -> Result<Entry, Failure> {
    let file = input.name.replace(" @ ", "-at-");
    let model = args.work.join(format!("{file}.model.obj"));
    let mut runs = Vec::new();
    for k in 0..args.runs {
        eprintln!("bench: {} run {}/{}", input.name, k + 1, args.runs);
        runs.push(child_run(
            input,
            &model,
            &args.work.join(format!("{file}.run{k}.json")),
        )?);
    }
    if runs.iter().any(|r| r.outcome != runs[0].outcome) {
        return Err(format!("{}: the runs gave different results", input.name).into());
    }
    let accuracy = match (&runs[0].outcome, with_accuracy) {
        (Outcome::Model(m), true) => {
            let original = mesh::load(&input.path)?.cleaned.mesh;
            let simplified = mesh::load(&m.path)?.cleaned.mesh;
            Some(accuracy(
                &original,
                &simplified,
                input.truth.as_ref(),
                SAMPLE_SEED,
            ))
        }
        _ => None,
    };
    Ok(Entry {
        name: input.name.clone(),
        origin: input.origin.clone(),
        importance: input.importance,
        runs,
        accuracy,
    })
}

fn child_run(input: &Input, model: &Path, record: &Path) -> Result<Run, Failure> {
    let mut command = Command::new(std::env::current_exe()?);
    command
        .arg("bench-run")
        .arg(&input.path)
        .arg("--model")
        .arg(model)
        .arg("--record")
        .arg(record);
    if let Some(importance) = input.importance {
        command.arg("--importance").arg(importance.to_string());
    }
    let status = command.status()?;
    if !status.success() {
        return Err(Failure {
            code: status.code().map_or(1, |c| c as u8),
            message: format!(
                "structura bench-run {} failed ({status})",
                input.path.display()
            ),
        });
    }
    let text = std::fs::read_to_string(record)?;
    Ok(serde_json::from_str(&text)?)
}

fn header() -> Header {
    let cpu = read("/proc/cpuinfo")
        .and_then(|t| {
            let line = t.lines().find(|l| l.starts_with("model name"))?.to_owned();
            Some(line.split(':').nth(1)?.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown processor".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let memory = read("/proc/meminfo")
        .and_then(|t| {
            let kb: f64 = t.lines().next()?.split_whitespace().nth(1)?.parse().ok()?;
            Some(format!(", {:.0} GiB", kb / (1u64 << 20) as f64))
        })
        .unwrap_or_default();
    let os = read("/proc/sys/kernel/osrelease")
        .map(|r| format!(", Linux {}", r.trim()))
        .unwrap_or_default();
    let commit = Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| format!(", commit {}", String::from_utf8_lossy(&o.stdout).trim()))
        .unwrap_or_default();
    let profile = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    Header {
        date: today(),
        machine: format!("{cpu}, {cores} cores{memory}{os}"),
        command: std::iter::once("structura".to_owned())
            .chain(std::env::args().skip(1))
            .collect::<Vec<_>>()
            .join(" "),
        build: format!(
            "structura {} ({profile} build, exact backend {}{commit})",
            env!("CARGO_PKG_VERSION"),
            Rational::NAME
        ),
    }
}

fn read(path: &str) -> Option<String> {
    std::fs::read_to_string(path).ok()
}

/// Today's date (UTC) as `YYYY-MM-DD`, from the system clock (days to a
/// civil date: Howard Hinnant's algorithm).
fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let z = (secs / 86_400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}
