//! The `structura` command-line tool.
//!
//! Exit codes: 0 success, 2 usage error, 3 bad input (the file cannot be
//! read as a mesh, or has more faces than `--max-faces`), 4 no model and
//! 5 solver time-out (`simplify`), 6 some buildings failed (`batch`), 7
//! the model is certified but its file would not be (`simplify`), 1 any
//! other failure.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// `eprintln!` that cannot panic. The standard one panics when stderr
/// cannot be written (closed, or `2>/dev/full`), which turned every failing
/// command into exit 101 (issue 34). A line stderr does not take is
/// dropped, and the exit code stays the documented one. Defined before the
/// modules, it is the `eprintln!` of the whole binary.
macro_rules! eprintln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

mod cli;
use cli::say;
use structura::io::{InputFormat, Pick, load_input, load_input_picking};
use structura::mesh::{self, MeshReport};

#[derive(Parser)]
#[command(
    name = "structura",
    version,
    about = "Structure-aware simplification of building meshes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Report a mesh's topology, validity and size (and what input hygiene changed).
    Info {
        /// Mesh file (.off, .obj, .ply, .stl) or CityJSON file (.json, .city.json, .jsonl).
        file: PathBuf,
        /// The CityJSON building to report on (needed when the file has several).
        #[arg(long, value_name = "ID")]
        id: Option<String>,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Generate a synthetic building (procedural or from CityJSON) with its ground truth.
    Synth(Box<cli::synth::SynthArgs>),
    /// Planar segmentation and the structure graph: prints counts and per-stage times.
    Segment(Box<cli::segment::SegmentArgs>),
    /// Simplify a mesh into a certified piecewise-planar model (the whole pipeline).
    Simplify(Box<cli::simplify::SimplifyArgs>),
    /// Simplify many buildings (a directory, a CityJSON tile, or a mesh split by components or footprints) into one CityJSON.
    Batch(Box<cli::batch::BatchArgs>),
    /// Measure the whole pipeline (times, peak memory, sizes, accuracy beside QEM) and write docs/results.md.
    Bench(Box<cli::bench::BenchArgs>),
    /// One measured run in this process (what `bench` starts per run).
    #[command(hide = true)]
    BenchRun(Box<cli::bench::BenchRunArgs>),
    /// Baseline simplifiers to compare with.
    #[command(subcommand)]
    Baseline(Baseline),
    /// Every modelling parameter: its name in a parameter file (--params), default, range and what it does.
    Params {
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Sampled distances between two meshes (Hausdorff, mean, RMS; MeshLab's convention).
    Compare {
        /// The first mesh or CityJSON file.
        a: PathBuf,
        /// The second mesh or CityJSON file.
        b: PathBuf,
        /// The building to take from a CityJSON file of several buildings
        /// (a file of one building is that building).
        #[arg(long, value_name = "ID")]
        id: Option<String>,
        /// Samples per direction, at most 20,000,000 (default: the larger
        /// vertex count, or one per (diagonal / 100)² of the larger surface
        /// area, whichever is more).
        #[arg(long, value_parser = clap::value_parser!(u64).range(0..=structura::tools::metrics::MAX_SAMPLES as u64))]
        samples: Option<u64>,
        /// Seed of the face samples.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
enum Baseline {
    /// QEM edge collapse (meshoptimizer) towards N triangles.
    Qem {
        /// Input mesh.
        input: PathBuf,
        /// Target number of triangles (the result may stay a little above it).
        #[arg(long)]
        faces: usize,
        /// Output mesh: .off, .obj or .ply.
        #[arg(short, long)]
        output: PathBuf,
    },
}

/// What `structura info --json` prints.
#[derive(serde::Serialize)]
struct Info<'a> {
    file: String,
    format: InputFormat,
    /// The CityJSON building reported on.
    #[serde(skip_serializing_if = "Option::is_none")]
    building: Option<&'a str>,
    /// What the CityJSON reader repaired in the building's surfaces.
    #[serde(skip_serializing_if = "structura::synth::Repairs::is_empty")]
    repairs: structura::synth::Repairs,
    #[serde(flatten)]
    report: &'a MeshReport,
}

const EXIT_BAD_INPUT: u8 = 3;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return parse_failure(&e),
    };
    if matches!(
        cli.command,
        Command::Synth(_) | Command::Simplify(_) | Command::Batch(_) | Command::Baseline(_)
    ) {
        cli::summary_only();
    }
    // Every predicate decided exactly, for checking that results do not
    // depend on the filters (docs/formats.md, the report's `kernel`).
    if std::env::var_os("STRUCTURA_FILTERS").is_some_and(|v| v == "off") {
        structura::exact::filter::set_filters(false);
    }
    match cli.command {
        Command::Info { file, id, json } => info(file, id.as_deref(), json),
        Command::Params { json } => params(json),
        Command::Synth(args) => cli::synth::run(*args),
        Command::Segment(args) => cli::segment::run(*args),
        Command::Simplify(args) => cli::simplify::run(*args),
        Command::Batch(args) => cli::batch::run(*args),
        Command::Bench(args) => cli::bench::run_all(*args),
        Command::BenchRun(args) => cli::bench::run_one(*args),
        Command::Baseline(Baseline::Qem {
            input,
            faces,
            output,
        }) => qem(&input, faces, &output),
        Command::Compare {
            a,
            b,
            id,
            samples,
            seed,
            json,
        } => compare(
            &a,
            &b,
            id.as_deref(),
            samples.and_then(|n| usize::try_from(n).ok()),
            seed,
            json,
        ),
    }
}

/// What clap's error or request (`--help`, `--version`) ends in: its
/// text printed, and exit 2 for a usage error; 0 for help or a version,
/// unless standard output cannot take them (`--help > /dev/full` used to
/// exit 0 with nothing shown), which is exit 1.
fn parse_failure(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    let printed = e.print();
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => match printed {
            Ok(()) => ExitCode::SUCCESS,
            Err(why) if why.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
            Err(why) => {
                eprintln!("error: cannot write to standard output: {why}");
                ExitCode::FAILURE
            }
        },
        // `structura` alone prints the help on stderr: a usage error.
        _ => ExitCode::from(cli::EXIT_USAGE),
    }
}

fn qem(input: &std::path::Path, faces: usize, output: &std::path::Path) -> ExitCode {
    let writable = output
        .extension()
        .and_then(|e| mesh::Format::from_extension(&e.to_string_lossy()))
        .is_some_and(|f| f != mesh::Format::Stl);
    if !writable {
        eprintln!(
            "error: {}: the output's format comes from its extension: .off, .obj or .ply",
            output.display()
        );
        return ExitCode::from(cli::EXIT_USAGE);
    }
    if let Err(e) = mesh::check_destinations(&[input], &[("output (-o)", output)]) {
        eprintln!("error: {e}");
        return ExitCode::from(cli::EXIT_USAGE);
    }
    let loaded = match mesh::load(input) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    let simplified = structura::tools::baseline::qem(&loaded.cleaned.mesh, faces);
    if let Err(e) = mesh::write_mesh(output, &mesh::PolygonMesh::from_triangles(&simplified)) {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    say!(
        "{} -> {}: {} triangles, {} vertices",
        input.display(),
        output.display(),
        simplified.triangles.len(),
        simplified.positions.len()
    );
    ExitCode::SUCCESS
}

fn compare(
    a: &std::path::Path,
    b: &std::path::Path,
    id: Option<&str>,
    samples: Option<usize>,
    seed: u64,
    json: bool,
) -> ExitCode {
    // --id picks the building of a CityJSON file that has several; a file
    // of one building (such as simplify's output) is that building.
    let pick = id.map_or(Pick::Only, Pick::IdIfSeveral);
    let load =
        |p: &std::path::Path| load_input_picking(p, pick, usize::MAX).map(|l| l.cleaned.mesh);
    let (ma, mb) = match (load(a), load(b)) {
        (Ok(ma), Ok(mb)) => (ma, mb),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    let d = structura::tools::metrics::distances(&ma, &mb, samples, seed);
    if json {
        say!(
            "{}",
            serde_json::to_string_pretty(&d).expect("distances serialise")
        );
    } else {
        let pct = |x: f64| 100.0 * x / d.diagonal;
        say!(
            "{} <-> {} ({} + {} samples, bounding-box diagonal {})",
            a.display(),
            b.display(),
            d.a_to_b.samples,
            d.b_to_a.samples,
            d.diagonal
        );
        for (name, s) in [("a -> b", d.a_to_b), ("b -> a", d.b_to_a)] {
            say!(
                "  {name}   max {:.6} ({:.3} %)  mean {:.6} ({:.3} %)  rms {:.6}",
                s.max,
                pct(s.max),
                s.mean,
                pct(s.mean),
                s.rms
            );
        }
        say!(
            "  symmetric  Hausdorff {:.6} ({:.3} %)  mean {:.6} ({:.3} %)  rms {:.6}",
            d.hausdorff,
            pct(d.hausdorff),
            d.mean,
            pct(d.mean),
            d.rms
        );
    }
    ExitCode::SUCCESS
}

/// `structura params`: the parameters as [`structura::params::describe`] lists them.
fn params(json: bool) -> ExitCode {
    let described = structura::params::describe();
    if json {
        say!(
            "{}",
            serde_json::to_string_pretty(&described).expect("serialises")
        );
        return ExitCode::SUCCESS;
    }
    for p in &described {
        say!("{} = {}  ({})\n    {}", p.name, p.default, p.range, p.doc);
    }
    ExitCode::SUCCESS
}

fn info(file: PathBuf, id: Option<&str>, json: bool) -> ExitCode {
    // A tile without --id: its summary.
    let format = InputFormat::of(&file);
    if id.is_none() && matches!(format, Ok(InputFormat::CityJson | InputFormat::CityJsonSeq)) {
        let planarity = structura::io::CITYJSON_PLANARITY;
        match structura::io::cityjson::read_cityjson_within(&file, planarity, None, None) {
            Ok(read) if read.count > 1 => {
                let summary = cli::tile::TileSummary::of(&file, format.expect("matched"), &read);
                match json {
                    true => say!(
                        "{}",
                        serde_json::to_string_pretty(&summary).expect("serialises")
                    ),
                    false => say!("{summary}"),
                }
                return ExitCode::SUCCESS;
            }
            Ok(_) => {}
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(EXIT_BAD_INPUT);
            }
        }
    }
    let loaded = match load_input(&file, id, usize::MAX) {
        Ok(loaded) => loaded,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    let report = MeshReport::new(&loaded.cleaned.mesh, &loaded.cleaned.counts);
    if json {
        let info = Info {
            file: file.display().to_string(),
            format: loaded.format,
            building: loaded.building.as_deref(),
            repairs: loaded.repairs,
            report: &report,
        };
        match serde_json::to_string_pretty(&info) {
            Ok(text) => say!("{text}"),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        }
    } else {
        match &loaded.building {
            Some(b) => say!("{} ({}, building {b})", file.display(), loaded.format),
            None => say!("{} ({})", file.display(), loaded.format),
        }
        if !loaded.repairs.is_empty() {
            say!("  repaired when read: {}", loaded.repairs);
        }
        say!("{report}");
    }
    ExitCode::SUCCESS
}
