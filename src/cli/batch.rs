//! `structura batch`: many buildings per run (see [`structura::tools::batch`]).
//!
//! Exit codes: 0 every building modelled, 6 some buildings failed (each
//! has its error in the report; the others are written), 2 usage, 3 the
//! input cannot be read, 1 any other failure (the report or the output
//! cannot be written).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use structura::assembly::cityjson::ReferenceSystem;
use structura::tools::batch::{
    BatchError, BatchOptions, Failure, Output, Progress, ReportLine, STDIN, Split, Status,
    carried_over, check_file_names, jobs_and_warnings, run_batch, stream_batch, write_output,
};

use super::simplify::PipelineArgs;
use super::{EXIT_BAD_INPUT, EXIT_USAGE, fail, say};

const EXIT_SOME_FAILED: u8 = 6;

/// Arguments of `structura batch`.
#[derive(Args)]
pub struct BatchArgs {
    /// A directory of meshes (a building per file; CityJSON files give
    /// their buildings), a CityJSON or CityJSONSeq file of many buildings,
    /// one mesh of many buildings (split by --split), or `-`: CityJSON or
    /// CityJSONSeq on standard input.
    input: PathBuf,
    /// Output: a CityJSON file (.json, .city.json) with a Building per
    /// modelled building, a CityJSONSeq file (.jsonl, .city.jsonl: a
    /// header line, then a feature per building, written as they finish,
    /// in input order), `-` for CityJSONSeq on standard output, or an
    /// existing directory receiving ID.city.json per building.
    #[arg(short, long, value_name = "FILE|DIR|-")]
    output: PathBuf,
    /// The JSON-lines report, a line per building as it finishes (its
    /// figures, certificate and model, or its error): the batch's
    /// manifest for --resume. Default: the output's path with
    /// `.report.jsonl` appended (required with `-o -`).
    #[arg(long, value_name = "FILE")]
    report: Option<PathBuf>,
    /// Write on the input CityJSON's transform (its scale and translate)
    /// rather than the models' own millimetre grid.
    #[arg(long)]
    keep_transform: bool,
    /// How a mesh file is cut into buildings: auto (a single mesh file by
    /// connected components, the files of a directory whole), components,
    /// or none.
    #[arg(long, value_enum, default_value_t = SplitArg::Auto)]
    split: SplitArg,
    /// Cut mesh files by these 2D footprints instead (GeoJSON polygons, or
    /// a CityJSON file's buildings): each takes the triangles whose
    /// centroids fall inside it.
    #[arg(long, value_name = "FILE", conflicts_with = "split")]
    footprints: Option<PathBuf>,
    /// Triangles outside every footprint but within this distance of one
    /// go to the nearest (model units; default 0.5): a wall's triangles
    /// straddle its footprint's outline.
    #[arg(long, value_name = "D", default_value_t = 0.5, requires = "footprints")]
    footprint_margin: f64,
    /// Buildings modelled at once (default: one per core). The output does
    /// not depend on it.
    #[arg(long, value_name = "N")]
    jobs: Option<usize>,
    /// Take the models the report already holds (a batch that was
    /// stopped) instead of running their buildings again; buildings
    /// whose line has no model, or whose input changed, run again. Models
    /// made with other parameters are refused (exit 2).
    #[arg(long)]
    resume: bool,
    /// With --resume, keep the report's models even where they were made
    /// with other parameters.
    #[arg(long, requires = "resume")]
    any_params: bool,
    /// Replace an existing report (without it, a report that exists is
    /// refused unless --resume).
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// The coordinate reference system written into the CityJSON output
    /// (EPSG:CODE or an OGC URL; default: the input CityJSON's).
    #[arg(long, value_name = "CRS")]
    crs: Option<ReferenceSystem>,
    /// Refuse buildings of more triangles (each gets exit-code-3 error in
    /// the report; default: no limit).
    #[arg(long, value_name = "N")]
    max_faces: Option<usize>,
    /// Print nothing but errors.
    #[arg(short, long)]
    quiet: bool,
    #[command(flatten)]
    pipeline: PipelineArgs,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SplitArg {
    Auto,
    Components,
    None,
}

/// The output, the report and usage errors found before any work.
fn outputs(args: &BatchArgs) -> Result<(Output, PathBuf), String> {
    let extension = args
        .output
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let output = if args.output == std::path::Path::new("-") {
        Output::Stdout
    } else if args.output.is_dir() {
        Output::Directory(args.output.clone())
    } else {
        match extension.as_deref() {
            Some("json") => Output::File(args.output.clone()),
            Some("jsonl") => Output::Seq(args.output.clone()),
            _ => {
                return Err(format!(
                    "{}: batch writes CityJSON (.json, .city.json), CityJSONSeq (.jsonl, or - for standard output) or into an existing directory",
                    args.output.display()
                ));
            }
        }
    };
    let report = match (&args.report, &output) {
        (Some(report), _) => report.clone(),
        (None, Output::Stdout) => {
            return Err(
                "-o - writes the models to standard output: name the report with --report".into(),
            );
        }
        (None, _) => {
            let mut name = args.output.as_os_str().to_owned();
            name.push(".report.jsonl");
            PathBuf::from(name)
        }
    };
    let mut destinations = vec![("report (--report)", report.as_path())];
    if let Output::File(file) | Output::Seq(file) = &output {
        destinations.insert(0, ("output (-o)", file.as_path()));
    } else if let (Ok(a), Ok(b)) = (args.output.canonicalize(), args.input.canonicalize())
        && a == b
    {
        return Err(format!(
            "{}: the output folder is the input folder; its models would replace the inputs",
            args.output.display()
        ));
    }
    let inputs: Vec<&std::path::Path> = std::iter::once(args.input.as_path())
        .filter(|p| *p != std::path::Path::new(STDIN))
        .chain(args.footprints.as_deref())
        .collect();
    structura::mesh::check_destinations(&inputs, &destinations).map_err(|e| e.to_string())?;
    if report.exists() && !args.resume && !args.force {
        return Err(BatchError::ReportExists { path: report }.to_string());
    }
    if !(args.footprint_margin >= 0.0 && args.footprint_margin.is_finite()) {
        return Err(format!(
            "--footprint-margin must be finite and at least 0, not {}",
            args.footprint_margin
        ));
    }
    if args.jobs == Some(0) {
        return Err("--jobs must be at least 1".into());
    }
    Ok((output, report))
}

/// The exit code of a batch error: a report that must not be replaced or
/// resumed from is a usage error, found before any building runs.
fn code_of(e: &BatchError) -> u8 {
    match e {
        BatchError::ReportExists { .. } | BatchError::ChangedParams { .. } => EXIT_USAGE,
        _ => 1,
    }
}

/// Runs `structura batch`.
pub fn run(args: BatchArgs) -> ExitCode {
    let params = match args.pipeline.params() {
        Ok(p) => p,
        Err(e) => return fail(EXIT_USAGE, &e),
    };
    let (output, report) = match outputs(&args) {
        Ok(o) => o,
        Err(e) => return fail(EXIT_USAGE, &e),
    };
    let split = match (&args.footprints, args.split) {
        (Some(f), _) => Split::Footprints(f.clone(), args.footprint_margin),
        (None, SplitArg::Auto) => Split::Auto,
        (None, SplitArg::Components) => Split::Components,
        (None, SplitArg::None) => Split::None,
    };
    let jobs = match jobs_and_warnings(&args.input, &split) {
        Ok((jobs, warnings)) => {
            if !args.quiet {
                for warning in warnings {
                    eprintln!("warning: {warning}");
                }
            }
            jobs
        }
        Err(e) => return fail(EXIT_BAD_INPUT, &e),
    };
    let ids: Vec<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
    if let Err(e) = check_file_names(&output, &ids) {
        return fail(EXIT_USAGE, &e);
    }
    let mut carried = match carried_over(&jobs) {
        Ok(c) => c,
        Err(e) => return fail(EXIT_BAD_INPUT, &format!("{}: {e}", args.input.display())),
    };
    if args.keep_transform && carried.transform.is_none() {
        let message = format!(
            "{}: --keep-transform, but the input has no transform (or its files have different ones)",
            args.input.display()
        );
        return fail(EXIT_USAGE, &message);
    }
    if !args.keep_transform {
        carried.transform = None;
    }
    if args.crs.is_some() {
        carried.reference_system = args.crs.clone();
    }
    carried.lineage = Some(params.lineage());
    if output == Output::Stdout {
        super::summary_on_stderr();
    }
    let mut options = BatchOptions::new(report.clone());
    options.params = params;
    options.jobs = args.jobs.unwrap_or(options.jobs);
    options.max_faces = args.max_faces.unwrap_or(usize::MAX);
    options.resume = args.resume;
    options.any_params = args.any_params;
    options.overwrite = args.force;
    let progress = Shown::new(jobs.len(), args.quiet);
    let on_line = &progress;
    let streamed = matches!(output, Output::Seq(_) | Output::Stdout);
    let statuses: Vec<Result<(), Failure>> = if streamed {
        match stream_batch(&jobs, &options, &output, &carried, on_line) {
            Ok(s) => s,
            Err(e) => return fail(code_of(&e), &e),
        }
    } else {
        let outcomes = match run_batch(&jobs, &options, on_line) {
            Ok(o) => o,
            Err(e) => return fail(code_of(&e), &e),
        };
        match write_output(&output, &jobs, &outcomes, &carried, Some(&report)) {
            Ok(o) => o.into_iter().map(|o| o.map(drop)).collect(),
            Err(e) => return fail(1, &e),
        }
    };
    progress.finish();
    let outcomes = statuses;
    let failed: Vec<&str> = jobs
        .iter()
        .zip(&outcomes)
        .filter(|(_, o)| o.is_err())
        .map(|(j, _)| j.id.as_str())
        .collect();
    if !args.quiet {
        let shown = output.shown();
        say!(
            "{} -> {}: {} of {} buildings modelled (report {})",
            args.input.display(),
            shown,
            jobs.len() - failed.len(),
            jobs.len(),
            report.display()
        );
        for (job, outcome) in jobs.iter().zip(&outcomes) {
            if let Err(e) = outcome {
                say!("  {} failed: {}", job.id, e.message);
            }
        }
    }
    if failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_SOME_FAILED)
    }
}

/// The batch's progress on stderr: a bar on a terminal (done / total,
/// rate, ETA, failures printed above it as they happen), plain lines
/// otherwise (each failure as it happens, the count at most every two
/// seconds and at the end); nothing with `-q`.
struct Shown {
    total: usize,
    bar: Option<indicatif::ProgressBar>,
    plain: Option<std::sync::Mutex<Plain>>,
}

/// What the plain lines count.
struct Plain {
    started: std::time::Instant,
    said: std::time::Instant,
    /// Buildings finished in this run, and taken from the report.
    done: usize,
    resumed: usize,
    failed: usize,
}

/// Seconds between two plain progress lines.
const PLAIN_EVERY: f64 = 2.0;

impl Shown {
    fn new(total: usize, quiet: bool) -> Shown {
        use std::io::IsTerminal;
        let (mut bar, mut plain) = (None, None);
        if quiet {
        } else if std::io::stderr().is_terminal() {
            let b = indicatif::ProgressBar::new(total as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:30} {pos}/{len} buildings ({per_sec}, ETA {eta}) {msg}",
                )
                .expect("a valid template"),
            );
            bar = Some(b);
        } else {
            let now = std::time::Instant::now();
            plain = Some(std::sync::Mutex::new(Plain {
                started: now,
                said: now,
                done: 0,
                resumed: 0,
                failed: 0,
            }));
        }
        Shown { total, bar, plain }
    }

    fn line(&self, p: &Plain) -> String {
        let seconds = p.started.elapsed().as_secs_f64();
        let rate = p.done as f64 / seconds.max(1e-9);
        let left = self.total - p.done - p.resumed;
        let eta = match rate > 0.0 && left > 0 {
            true => format!(", ETA {:.0} s", left as f64 / rate),
            false => String::new(),
        };
        format!(
            "batch: {}/{} buildings, {} failed, {rate:.1} buildings/s{eta}",
            p.done + p.resumed,
            self.total,
            p.failed
        )
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        if let Some(plain) = &self.plain {
            let p = plain.lock().unwrap_or_else(|e| e.into_inner());
            eprintln!("{}", self.line(&p));
        }
    }
}

impl Progress for Shown {
    fn resumed(&self, count: usize) {
        if count == 0 {
            return;
        }
        if let Some(bar) = &self.bar {
            bar.inc(count as u64);
            bar.println(format!("{count} buildings taken from the report"));
        }
        if let Some(plain) = &self.plain {
            plain.lock().unwrap_or_else(|e| e.into_inner()).resumed = count;
            eprintln!(
                "batch: {count} of {} buildings taken from the report",
                self.total
            );
        }
    }

    fn finished(&self, line: &ReportLine) {
        let failure = (line.status == Status::Error).then(|| {
            let why = line.error.as_ref().map_or("", |e| e.message.as_str());
            format!("{} failed: {why}", line.id)
        });
        if let Some(bar) = &self.bar {
            bar.inc(1);
            if let Some(failure) = &failure {
                bar.println(failure);
            }
        }
        if let Some(plain) = &self.plain {
            let mut p = plain.lock().unwrap_or_else(|e| e.into_inner());
            p.done += 1;
            if let Some(failure) = &failure {
                p.failed += 1;
                eprintln!("batch: {failure}");
            }
            if p.said.elapsed().as_secs_f64() >= PLAIN_EVERY {
                p.said = std::time::Instant::now();
                eprintln!("{}", self.line(&p));
            }
        }
    }
}
