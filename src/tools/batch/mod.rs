//! Many buildings per run: `structura batch`.
//!
//! A batch is a list of [`Job`]s, one per building, read from
//! - a directory: every mesh file in it (by name order) is a building
//!   named by its file stem, and every CityJSON file gives its buildings;
//! - a CityJSON or CityJSONSeq file: each `Building` is one;
//! - one mesh file of many buildings, split by connected components
//!   ([`Split::Components`], the default for a mesh) or by 2D footprints
//!   ([`Split::Footprints`]: each footprint takes the triangles whose
//!   centroids fall inside it, see [`footprints`]).
//!
//! Each job is loaded and simplified on its own ([`run_one`]: the same
//! hygiene and pipeline as `structura simplify`), so one building's
//! failure never stops the others: it becomes a [`Failure`], a typed
//! reason with the message `simplify` would print. [`run_batch`] runs
//! the jobs on a pool of threads and appends one JSON line per building
//! to the report as each finishes ([`ReportLine`]); the line of a
//! building that succeeded holds its model, so the report is the batch's
//! manifest: with `resume`, the buildings it lists are taken from it and
//! not run again, and a batch killed mid-way loses nothing that finished.
//! The outcomes come back in job order whatever the number of threads,
//! and the output ([`write_output`]) is written from them, so it does not
//! depend on the number of threads or on resuming.
//!
//! ```no_run
//! use std::path::Path;
//! use structura::tools::batch::{
//!     BatchOptions, Output, ReportLine, Split, carried_over, jobs, run_batch, write_output,
//! };
//!
//! let jobs = jobs(Path::new("tile.city.json"), &Split::Auto)?;
//! let options = BatchOptions::new("tile.report.jsonl".into());
//! let outcomes = run_batch(&jobs, &options, &|_: &ReportLine| {})?;
//! // The tile's reference system and attributes, carried over.
//! let carried = carried_over(&jobs).expect("a readable reference system");
//! let written = write_output(&Output::File("model.city.json".into()), &jobs, &outcomes, &carried, None)?;
//! assert_eq!(written.len(), jobs.len());
//! # Ok::<(), structura::tools::batch::BatchError>(())
//! ```

pub mod footprints;

use std::collections::HashMap;
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::assembly::cityjson::{BuildingModel, Carried, ReferenceSystem};
use crate::certify::Certificate;
use crate::io::cityjson::{CityJsonError, Header, read_cityjson_bytes_within};
use crate::io::{CITYJSON_PLANARITY, InputError, InputFormat, building_mesh};
use crate::mesh::{self, PolygonMesh, ReadError, TriangleMesh, VertexId, WriteError};
use crate::pipeline::params::Params;
use crate::pipeline::simplify::{Times, simplify};
use crate::selection::SelectionError;
use crate::synth::{self, CityBuilding};

/// How a mesh file is cut into buildings.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Split {
    /// By connected components for a single mesh file; a mesh file of a
    /// directory is one building.
    #[default]
    Auto,
    /// Every mesh file is one building.
    None,
    /// Every mesh file is cut into its connected components (triangles
    /// joined through shared vertices), named `STEM-1`, `STEM-2`, … in
    /// order of their first triangle.
    Components,
    /// Every mesh file is cut by the footprints of this GeoJSON or
    /// CityJSON file ([`footprints::read_footprints`]), a building per
    /// footprint named by it, each taking the triangles within the margin
    /// (model units) of it ([`footprints::Footprints::cut`]); the other
    /// triangles are left out.
    Footprints(PathBuf, f64),
}

/// Why a batch cannot run at all (a single building's trouble is a
/// [`Failure`] instead). Every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BatchError {
    /// The input cannot be read.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The directory cannot be listed.
    #[error("{}: cannot list the directory: {source}", path.display())]
    Directory {
        /// The directory.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The directory holds no mesh or CityJSON file.
    #[error("{}: no mesh (.off, .obj, .ply, .stl) or CityJSON (.json, .jsonl) file in the directory", path.display())]
    EmptyDirectory {
        /// The directory.
        path: PathBuf,
    },
    /// The footprints cannot be read.
    #[error("{}: {message}", path.display())]
    Footprints {
        /// The footprints file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Two buildings have the same id.
    #[error("two buildings are named {id:?} ({first} and {second}): ids must be unique")]
    DuplicateId {
        /// The id.
        id: String,
        /// Where the first comes from.
        first: String,
        /// Where the second comes from.
        second: String,
    },
    /// [`stream_batch`] was given an output that is not CityJSONSeq.
    #[error("{output}: not a CityJSONSeq output (.jsonl or standard output)")]
    InvalidOutput {
        /// The output.
        output: String,
    },
    /// A report exists where a batch without `resume` would write one.
    #[error(
        "{}: the report exists: resume from it with --resume, or replace it with --force",
        path.display()
    )]
    ReportExists {
        /// The report.
        path: PathBuf,
    },
    /// On resuming, the report holds models made with other parameters.
    #[error(
        "{}: {lines} of its models were made with other parameters: resume with the parameters it was made with, or keep its models anyway with --any-params",
        path.display()
    )]
    ChangedParams {
        /// The report.
        path: PathBuf,
        /// Lines with a model and other parameters.
        lines: usize,
    },
    /// Two ids would name one file in the output folder, whose file system
    /// ignores case ([`mesh::folds_case`]).
    #[error(
        "{}: the buildings {first:?} and {second:?} would write one file in this folder, whose file system ignores case: write one CityJSON file (-o tile.city.json) or into a case-sensitive folder",
        dir.display()
    )]
    FileNameCollision {
        /// The output folder.
        dir: PathBuf,
        /// The first id.
        first: String,
        /// The second id.
        second: String,
    },
    /// The report cannot be read, written or resumed from.
    #[error("{}: {message}", path.display())]
    Report {
        /// The report.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The output cannot be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// A model given to [`write_models`] cannot be written.
    #[error("the model of {id:?}: {message}")]
    InvalidModel {
        /// The building.
        id: String,
        /// What does not fit.
        message: String,
    },
    /// The output's bytes cannot be read back to be certified (a broken
    /// invariant: report it).
    #[error("{}: the output cannot be read back: {message}", path.display())]
    ReadBack {
        /// The output file.
        path: PathBuf,
        /// Why.
        message: String,
    },
}

/// One building to model.
#[derive(Clone, Debug)]
pub struct Job {
    /// The building's id in the output.
    pub id: String,
    /// Where it comes from: the file, and the building or piece of it.
    pub origin: String,
    source: Source,
    /// The reference system and transform of its CityJSON file (none for
    /// a mesh).
    header: Header,
    /// The file it comes from (`None` when it cannot be read).
    input: Option<InputIdentity>,
}

#[derive(Clone, Debug)]
enum Source {
    /// A whole mesh file, read when the job runs.
    File(PathBuf),
    /// A building of a CityJSON file.
    Building(PathBuf, Box<CityBuilding>),
    /// Triangles cut out of a mesh file.
    Piece(PathBuf, TriangleMesh),
    /// A file of a directory that cannot be read (or a dangling link):
    /// a failure of its own, so that the directory's other buildings run.
    Unreadable(Failure),
}

impl Job {
    /// The building's attributes in its CityJSON file (empty for a mesh).
    pub fn attributes(&self) -> Option<&serde_json::Map<String, serde_json::Value>> {
        match &self.source {
            Source::Building(_, b) => Some(&b.attributes).filter(|a| !a.is_empty()),
            _ => None,
        }
    }

    /// The file it comes from, as its report line records it (`None`
    /// when it cannot be read).
    pub fn input(&self) -> Option<&InputIdentity> {
        self.input.as_ref()
    }

    /// What the CityJSON reader repaired in its surfaces (`None` when
    /// nothing, or for a mesh).
    pub fn repairs(&self) -> Option<synth::Repairs> {
        match &self.source {
            Source::Building(_, b) if !b.repairs.is_empty() => Some(b.repairs),
            _ => None,
        }
    }

    /// Its CityJSON file's `referenceSystem`, as written there.
    pub fn reference_system(&self) -> Option<&str> {
        self.header.reference_system.as_deref()
    }

    /// The building's triangles after input hygiene, refusing more than
    /// `max_faces`.
    ///
    /// # Errors
    /// A [`FailureKind::BadInput`] failure whose message is the
    /// [`InputError`], naming the file.
    pub fn load(&self, max_faces: usize) -> Result<TriangleMesh, Failure> {
        let bad = |e: InputError| Failure::new(FailureKind::BadInput, &e);
        match &self.source {
            Source::File(path) => mesh::load_limited(path, max_faces)
                .map(|l| l.cleaned.mesh)
                .map_err(|e| bad(e.into())),
            Source::Building(path, building) => building_mesh(path, building, max_faces)
                .map(|c| c.mesh)
                .map_err(bad),
            Source::Piece(path, piece) => {
                if piece.triangles.len() > max_faces {
                    let kind = mesh::ReadErrorKind::TooManyFaces {
                        faces: piece.triangles.len(),
                        limit: max_faces,
                    };
                    return Err(bad(ReadError::new(path, None, kind).into()));
                }
                Ok(piece.clone())
            }
            Source::Unreadable(failure) => Err(failure.clone()),
        }
    }
}

/// The buildings of `path` (a directory, a CityJSON or CityJSONSeq file,
/// or a mesh file), cut as `split` says, in a fixed order: directory
/// entries by name, CityJSON buildings as [`synth::read_cityjson`] lists
/// them, pieces in order of their first triangle or of the footprints.
///
/// # Errors
/// [`BatchError`] when the input or the footprints cannot be read, or two
/// buildings would have the same id.
pub fn jobs(path: &Path, split: &Split) -> Result<Vec<Job>, BatchError> {
    jobs_and_warnings(path, split).map(|(jobs, _)| jobs)
}

/// As [`jobs`], with what was passed over in a directory: CityJSON files
/// that are no city model (a `synth` truth file), and footprints that
/// hold no triangle, each as a warning naming it. A file of a directory
/// that cannot be read, or a dangling symbolic link, is a job that fails
/// ([`FailureKind::BadInput`], named by its file stem), so that the
/// others run; a mesh that no footprint takes a triangle of is one too.
///
/// # Errors
/// As [`jobs`].
pub fn jobs_and_warnings(
    path: &Path,
    split: &Split,
) -> Result<(Vec<Job>, Vec<String>), BatchError> {
    let mut warnings = Vec::new();
    let footprints = match split {
        Split::Footprints(f, margin) => Some((footprints::read_footprints(f)?, *margin)),
        _ => None,
    };
    if path == Path::new(STDIN) {
        let mut bytes = Vec::new();
        std::io::stdin()
            .read_to_end(&mut bytes)
            .map_err(|e| InputError::from(ReadError::io(Path::new(STDIN_NAME), e)))?;
        let mut jobs = Vec::new();
        city_jobs(Path::new(STDIN_NAME), &bytes, &mut jobs)?;
        return Ok((unique(jobs)?, warnings));
    }
    // A missing input is "no such file", not an unknown format ('').
    if let Err(source) = std::fs::metadata(path) {
        return Err(InputError::from(ReadError::io(path, source)).into());
    }
    let mut jobs = Vec::new();
    if path.is_dir() {
        let listing = std::fs::read_dir(path).map_err(|source| BatchError::Directory {
            path: path.to_path_buf(),
            source,
        })?;
        // Links are followed; a dangling one is kept, to fail on its own.
        let dangling = |p: &Path| p.symlink_metadata().is_ok_and(|m| m.is_symlink()) && !p.exists();
        let mut files: Vec<PathBuf> = listing
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| (p.is_file() || dangling(p)) && InputFormat::of(p).is_ok())
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(BatchError::EmptyDirectory {
                path: path.to_path_buf(),
            });
        }
        let whole = matches!(split, Split::Auto | Split::None);
        for file in files {
            let before = jobs.len();
            let read = match dangling(&file) {
                true => Err(InputError::from(ReadError::io(
                    &file,
                    std::io::Error::new(std::io::ErrorKind::NotFound, "a dangling symbolic link"),
                ))
                .into()),
                false => file_jobs(&file, whole, footprints.as_ref(), &mut jobs),
            };
            match read {
                Ok(()) => {}
                Err(e) if is_no_city_model(&e) => {
                    let why = "skipped, not a city model (no \"type\": \"CityJSON\")";
                    warnings.push(format!("{}: {why}", file.display()));
                }
                Err(e) => {
                    jobs.truncate(before);
                    jobs.push(Job {
                        id: file_stem(&file),
                        origin: file.display().to_string(),
                        source: Source::Unreadable(Failure::new(FailureKind::BadInput, &e)),
                        header: Header::default(),
                        input: None,
                    });
                }
            }
        }
    } else {
        let whole = matches!(split, Split::None);
        file_jobs(path, whole, footprints.as_ref(), &mut jobs)?;
    }
    if let Some((footprints, _)) = &footprints {
        let taken: std::collections::HashSet<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
        let idle = footprints
            .ids
            .iter()
            .filter(|id| !taken.contains(id.as_str()))
            .count();
        if idle > 0 {
            warnings.push(format!(
                "{idle} of {} footprints hold no triangle of the input",
                footprints.ids.len()
            ));
        }
    }
    Ok((unique(jobs)?, warnings))
}

/// A file's name without its extension (and without `.city`).
fn file_stem(path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    stem.strip_suffix(".city")
        .map(str::to_string)
        .unwrap_or(stem)
}

/// Whether a file's error says it is JSON but no CityJSON document (a
/// `synth` truth file beside its mesh).
fn is_no_city_model(e: &BatchError) -> bool {
    matches!(
        e,
        BatchError::Input(InputError::CityJson(CityJsonError::Invalid { message, .. }))
            if message.starts_with("not a CityJSON file")
    )
}

/// `jobs`, refusing two with one id.
fn unique(jobs: Vec<Job>) -> Result<Vec<Job>, BatchError> {
    let mut seen: HashMap<&str, &str> = HashMap::new();
    for job in &jobs {
        if let Some(first) = seen.insert(&job.id, &job.origin) {
            return Err(BatchError::DuplicateId {
                id: job.id.clone(),
                first: first.to_string(),
                second: job.origin.clone(),
            });
        }
    }
    Ok(jobs)
}

fn file_jobs(
    path: &Path,
    whole: bool,
    footprints: Option<&(footprints::Footprints, f64)>,
    jobs: &mut Vec<Job>,
) -> Result<(), BatchError> {
    let format = InputFormat::of(path).map_err(InputError::from)?;
    let shown = path.display().to_string();
    if !matches!(format, InputFormat::Mesh(_)) {
        let bytes = std::fs::read(path).map_err(|e| InputError::from(ReadError::io(path, e)))?;
        return city_jobs(path, &bytes, jobs);
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if whole && footprints.is_none() {
        jobs.push(Job {
            id: stem,
            origin: shown,
            source: Source::File(path.to_path_buf()),
            header: Header::default(),
            input: InputIdentity::of_file(path),
        });
        return Ok(());
    }
    let mesh = mesh::load(path).map_err(InputError::from)?.cleaned.mesh;
    let input = InputIdentity::of_file(path);
    match footprints {
        Some((footprints, margin)) => {
            let pieces = footprints.cut(&mesh, *margin);
            if pieces.is_empty() {
                let message = format!(
                    "{shown}: no footprint holds a triangle of this mesh ({} footprints): are they in the mesh's coordinates?",
                    footprints.ids.len()
                );
                jobs.push(Job {
                    id: stem,
                    origin: shown,
                    source: Source::Unreadable(Failure::new(FailureKind::BadInput, &message)),
                    header: Header::default(),
                    input,
                });
                return Ok(());
            }
            for (id, piece) in pieces {
                jobs.push(Job {
                    origin: format!("{shown}, footprint {id}"),
                    id,
                    source: Source::Piece(path.to_path_buf(), piece),
                    header: Header::default(),
                    input: input.clone(),
                });
            }
        }
        None => {
            for (k, piece) in components(&mesh).into_iter().enumerate() {
                jobs.push(Job {
                    id: format!("{stem}-{}", k + 1),
                    origin: format!("{shown}, component {}", k + 1),
                    source: Source::Piece(path.to_path_buf(), piece),
                    header: Header::default(),
                    input: input.clone(),
                });
            }
        }
    }
    Ok(())
}

/// The jobs of every building of a CityJSON or CityJSONSeq file's bytes.
fn city_jobs(path: &Path, bytes: &[u8], jobs: &mut Vec<Job>) -> Result<(), BatchError> {
    let read = read_cityjson_bytes_within(path, bytes, CITYJSON_PLANARITY, None, None)
        .map_err(InputError::from)?;
    let shown = path.display().to_string();
    let input = InputIdentity::of_bytes(path, bytes);
    jobs.extend(read.buildings.into_iter().map(|b| Job {
        id: b.id.clone(),
        origin: format!("{shown}, building {}", b.id),
        source: Source::Building(path.to_path_buf(), Box::new(b)),
        header: read.header.clone(),
        input: Some(input.clone()),
    }));
    Ok(())
}

/// The input `-`: standard input, CityJSON or CityJSONSeq.
pub const STDIN: &str = "-";

/// How standard input is named in messages and origins.
const STDIN_NAME: &str = "<stdin>";

/// What the output carries over from the jobs' input: the reference
/// system when every CityJSON job that names one names the same, the
/// transform when every CityJSON job has the same one, and each
/// building's attributes.
///
/// # Errors
/// A message when a reference system cannot be read
/// ([`ReferenceSystem`]'s `FromStr`; a CityJSON 1.0 URN
/// `urn:ogc:def:crs:EPSG::CODE` is read as `EPSG:CODE`).
pub fn carried_over(jobs: &[Job]) -> Result<Carried, String> {
    let headers: Vec<&Header> = jobs
        .iter()
        .filter(|j| matches!(j.source, Source::Building(..)))
        .map(|j| &j.header)
        .collect();
    let named: std::collections::BTreeSet<&str> = headers
        .iter()
        .filter_map(|h| h.reference_system.as_deref())
        .collect();
    let reference_system = (named.len() == 1)
        .then(|| named.first().copied())
        .flatten()
        .map(ReferenceSystem::of_file)
        .transpose()
        .map_err(|e| format!("the input's referenceSystem: {e}"))?;
    let transform = headers
        .first()
        .and_then(|h| h.transform)
        .filter(|t| headers.iter().all(|h| h.transform == Some(*t)));
    let attributes = jobs
        .iter()
        .filter_map(|j| Some((j.id.clone(), j.attributes()?.clone())))
        .collect();
    Ok(Carried {
        reference_system,
        transform,
        attributes,
        lineage: None,
    })
}

/// The mesh's connected components (triangles joined through shared
/// vertices), in order of their first triangle, each with its own
/// vertices in order of first use.
pub fn components(mesh: &TriangleMesh) -> Vec<TriangleMesh> {
    let mut pieces = petgraph::unionfind::UnionFind::<usize>::new(mesh.positions.len());
    for t in &mesh.triangles {
        pieces.union(t[0].index(), t[1].index());
        pieces.union(t[0].index(), t[2].index());
    }
    let mut number: HashMap<usize, usize> = HashMap::new();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (f, t) in mesh.triangles.iter().enumerate() {
        let root = pieces.find_mut(t[0].index());
        let next = number.len();
        let c = *number.entry(root).or_insert(next);
        if c == groups.len() {
            groups.push(Vec::new());
        }
        groups[c].push(f);
    }
    groups
        .iter()
        .map(|faces| sub_mesh(mesh, faces.iter().copied()))
        .collect()
}

/// The triangles `faces` of `mesh` with their vertices, renumbered in
/// order of first use.
pub(crate) fn sub_mesh(mesh: &TriangleMesh, faces: impl Iterator<Item = usize>) -> TriangleMesh {
    let mut out = TriangleMesh::default();
    let mut index: HashMap<u32, VertexId> = HashMap::new();
    for f in faces {
        let t = mesh.triangles[f].map(|v| {
            *index.entry(v.0).or_insert_with(|| {
                out.positions.push(mesh.positions[v.index()]);
                VertexId(out.positions.len() as u32 - 1)
            })
        });
        out.triangles.push(t);
    }
    out
}

/// Why one building gave no model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// Its input cannot be read or used (`simplify` exit code 3).
    BadInput,
    /// No model was found, or the result failed its certificate (exit 4).
    NoModel,
    /// The time limit passed (exit 5).
    TimeOut,
    /// Anything else (exit 1).
    Failed,
    /// Certified, but rounding to the output file's coordinates breaks
    /// the certificate (exit 7).
    NotCertifiedAsWritten,
}

impl FailureKind {
    /// The exit code `structura simplify` gives for it.
    pub fn exit_code(self) -> u8 {
        match self {
            FailureKind::BadInput => 3,
            FailureKind::NoModel => 4,
            FailureKind::TimeOut => 5,
            FailureKind::Failed => 1,
            FailureKind::NotCertifiedAsWritten => 7,
        }
    }
}

/// One building's failure: its kind and the message `simplify` prints.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, thiserror::Error)]
#[error("{message}")]
pub struct Failure {
    /// What kind.
    pub kind: FailureKind,
    /// The message.
    pub message: String,
}

impl Failure {
    fn new(kind: FailureKind, e: &dyn std::fmt::Display) -> Failure {
        Failure {
            kind,
            message: e.to_string(),
        }
    }

    /// A pipeline error as `structura simplify` classifies it.
    pub fn of(e: &crate::Error) -> Failure {
        let kind = match e {
            crate::Error::NoModel(m) if matches!(m.cause, SelectionError::TimeOut { .. }) => {
                FailureKind::TimeOut
            }
            crate::Error::TimeLimit(_) => FailureKind::TimeOut,
            crate::Error::NoModel(_) => FailureKind::NoModel,
            crate::Error::Params(_) | crate::Error::Structure(_) | crate::Error::Read(_) => {
                FailureKind::BadInput
            }
            _ => FailureKind::Failed,
        };
        Failure::new(kind, e)
    }
}

/// A building's outcome: its model, or why there is none.
pub type Outcome = Result<BuildingModel, Failure>;

/// A certified building model and its figures.
#[derive(Clone, Debug)]
pub struct Done {
    /// The model, ready for CityJSON.
    pub model: BuildingModel,
    /// Its certificate (valid).
    pub certificate: Certificate,
    /// Its figures.
    pub counts: Counts,
    /// Per-stage times.
    pub times: Times,
}

/// A building's figures in its report line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Counts {
    /// Triangles after hygiene.
    pub input_faces: usize,
    /// Supporting planes.
    pub supporting_planes: usize,
    /// Candidate faces.
    pub candidates: usize,
    /// Output polygons.
    pub output_polygons: usize,
    /// Output triangles.
    pub output_triangles: usize,
    /// Connected components of the model.
    pub components: usize,
    /// The model's enclosed volume.
    pub volume: f64,
    /// Whether the selection was proven optimal.
    pub selection_proven_optimal: bool,
    /// Whose selection the model is: the cell labelling's, the binary
    /// program's, or both (by part); absent from lines written before it
    /// was recorded.
    #[serde(default)]
    pub selection_answer: Option<crate::selection::Answer>,
}

/// Models one building's triangles: the input hygiene of files, the
/// whole pipeline, and the certificate, as `structura simplify` does.
///
/// # Errors
/// A [`Failure`] with the kind and message `simplify` would give.
pub fn run_one(triangles: &TriangleMesh, params: &Params) -> Result<Done, Failure> {
    let cleaned = mesh::clean(&PolygonMesh::from_triangles(triangles))
        .map_err(|kind| Failure::new(FailureKind::BadInput, &kind))?;
    let input = &cleaned.mesh;
    let s = simplify(input, params).map_err(|e| Failure::of(&e))?;
    if !s.certificate.is_valid() {
        let message = format!("the result is not certified ({})", s.certificate.verdict());
        return Err(Failure::new(FailureKind::NoModel, &message));
    }
    let model = BuildingModel::of(&s.scaffold, &s.assembled);
    let counts = Counts {
        input_faces: input.triangles.len(),
        supporting_planes: s.analysis.structure.planes.len(),
        candidates: s.candidates.faces.len(),
        output_polygons: s.assembled.polygons.len(),
        output_triangles: s.mesh.triangles.len(),
        components: model.component_count(),
        volume: s.certificate.report.volume.unwrap_or(f64::NAN),
        selection_proven_optimal: s.selection.optimal,
        selection_answer: Some(s.selection.answer),
    };
    Ok(Done {
        model,
        certificate: s.certificate,
        counts,
        times: s.times,
    })
}

/// How a batch runs.
#[derive(Clone, Debug)]
pub struct BatchOptions {
    /// The pipeline's parameters, for every building.
    pub params: Params,
    /// Threads (1 runs the buildings one after the other; the pipeline's
    /// own parallel stages then run on one thread too).
    pub jobs: usize,
    /// Largest input per building, in triangles.
    pub max_faces: usize,
    /// The JSON-lines report, one line per building: the manifest.
    pub report: PathBuf,
    /// Take the models the report holds instead of running their
    /// buildings again (see [`run_batch`]).
    pub resume: bool,
    /// On resuming, take the report's models even where they were made
    /// with other parameters (refused otherwise).
    pub any_params: bool,
    /// Without `resume`, replace a report that exists (refused otherwise).
    pub overwrite: bool,
}

impl BatchOptions {
    /// Default parameters on one thread per core, no face limit, a new
    /// report (an existing one is refused).
    pub fn new(report: PathBuf) -> BatchOptions {
        BatchOptions {
            params: Params::default(),
            jobs: std::thread::available_parallelism().map_or(1, usize::from),
            max_faces: usize::MAX,
            report,
            resume: false,
            any_params: false,
            overwrite: false,
        }
    }
}

/// The hex SHA-256 of `bytes`.
fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The SHA-256 of the parameters as JSON: what a report line records of
/// the parameters its model was made with.
pub fn params_sha256(params: &Params) -> String {
    sha256_hex(&serde_json::to_vec(params).expect("parameters serialise"))
}

/// Which input a building came from: the file and the SHA-256 of its
/// bytes (standard input's, for `-`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputIdentity {
    /// The file as named (`<stdin>` for standard input).
    pub file: String,
    /// The SHA-256 of its bytes, hex.
    pub sha256: String,
}

impl InputIdentity {
    fn of_bytes(path: &Path, bytes: &[u8]) -> InputIdentity {
        InputIdentity {
            file: path.display().to_string(),
            sha256: sha256_hex(bytes),
        }
    }

    /// The identity of the file `path` (`None` when it cannot be read).
    fn of_file(path: &Path) -> Option<InputIdentity> {
        std::fs::read(path)
            .ok()
            .map(|bytes| InputIdentity::of_bytes(path, &bytes))
    }
}

/// A building's line in the report.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ReportLine {
    /// The building's place among the jobs.
    pub index: usize,
    /// Its id.
    pub id: String,
    /// Where it came from.
    pub origin: String,
    /// `ok` or `error`.
    pub status: Status,
    /// Why it failed.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub error: Option<Failure>,
    /// Its whole time, loading included.
    pub seconds: f64,
    /// Per-stage times in seconds (success only).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub times_seconds: Option<[f64; 6]>,
    /// Its figures (success only).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub counts: Option<Counts>,
    /// The certificate (success only; not read back on resuming).
    #[serde(skip_serializing_if = "Option::is_none", skip_deserializing)]
    pub certificate: Option<serde_json::Value>,
    /// The model (success only), as the output is written from it.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub model: Option<BuildingModel>,
    /// What the CityJSON reader repaired in the building's surfaces
    /// ([`synth::repair`]); absent when it repaired nothing.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub repairs: Option<synth::Repairs>,
    /// The parameters the building was run with ([`params_sha256`]).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub params_sha256: Option<String>,
    /// The input it was read from.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub input: Option<InputIdentity>,
}

/// A building's status.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Modelled and certified.
    Ok,
    /// Failed (see the line's error).
    Error,
}

impl ReportLine {
    /// The building's outcome: its model, or why there is none.
    pub fn outcome(&self) -> Outcome {
        match (&self.model, &self.error) {
            (Some(model), _) => Ok(model.clone()),
            (None, Some(failure)) => Err(failure.clone()),
            (None, None) => Err(Failure::new(
                FailureKind::Failed,
                &"the report line has neither a model nor an error",
            )),
        }
    }
}

fn line_of(
    index: usize,
    job: &Job,
    result: &Result<Done, Failure>,
    seconds: f64,
    params_sha256: Option<&str>,
) -> ReportLine {
    let mut line = ReportLine {
        params_sha256: params_sha256.map(str::to_string),
        input: job.input.clone(),
        index,
        id: job.id.clone(),
        origin: job.origin.clone(),
        status: Status::Error,
        error: None,
        seconds,
        times_seconds: None,
        counts: None,
        certificate: None,
        model: None,
        repairs: job.repairs(),
    };
    match result {
        Ok(done) => {
            let t = &done.times;
            line.status = Status::Ok;
            line.times_seconds = Some(
                [
                    t.analysis,
                    t.scaffold,
                    t.arrangement,
                    t.coverage,
                    t.selection,
                    t.assembly,
                ]
                .map(|d| d.as_secs_f64()),
            );
            line.counts = Some(done.counts.clone());
            line.certificate = serde_json::to_value(&done.certificate).ok();
            line.model = Some(done.model.clone());
        }
        Err(failure) => line.error = Some(failure.clone()),
    }
    line
}

/// Runs every job not yet in the report (with `resume`) on
/// `options.jobs` threads, appending each building's line to the report
/// as it finishes and telling `progress` (first how many the report
/// gave, then each line), and returns every
/// job's outcome in job order.
///
/// # Errors
/// [`BatchError::Report`] when the report cannot be written, or, on
/// resuming, read or matched with the jobs.
pub fn run_batch(
    jobs: &[Job],
    options: &BatchOptions,
    progress: &dyn Progress,
) -> Result<Vec<Outcome>, BatchError> {
    let (report, mut outcomes) = open_report(jobs, options)?;
    let pending: Vec<usize> = (0..jobs.len()).filter(|&i| outcomes[i].is_none()).collect();
    progress.resumed(jobs.len() - pending.len());
    let pool = thread_pool(options)?;
    for (i, outcome) in run_jobs(&pool, jobs, &pending, options, &report, progress)? {
        outcomes[i] = Some(outcome);
    }
    Ok(outcomes
        .into_iter()
        .map(|o| o.expect("every job ran or was resumed"))
        .collect())
}

/// What a batch tells as it goes (a progress display): a closure of the
/// finished buildings' lines is one.
pub trait Progress: Sync {
    /// How many buildings the report gave (resuming), before any runs.
    fn resumed(&self, _count: usize) {}
    /// A building finished: its report line.
    fn finished(&self, line: &ReportLine);
}

impl<F: Fn(&ReportLine) + Sync> Progress for F {
    fn finished(&self, line: &ReportLine) {
        self(line);
    }
}

/// The report: a line per building, appended as it finishes.
struct Report {
    out: Mutex<std::io::BufWriter<std::fs::File>>,
    /// The run's [`params_sha256`], on every line it writes.
    params_sha256: String,
}

/// The report opened for appending, and the models it holds (with
/// `resume`; none otherwise, and the report is made empty).
fn open_report(
    jobs: &[Job],
    options: &BatchOptions,
) -> Result<(Report, Vec<Option<Outcome>>), BatchError> {
    let path = &options.report;
    let report_error = |message: String| BatchError::Report {
        path: path.clone(),
        message,
    };
    let params = params_sha256(&options.params);
    let mut outcomes: Vec<Option<Outcome>> = vec![None; jobs.len()];
    let exists = path.exists();
    let file = if options.resume && exists {
        let (mut file, lines, whole) = reopen_report(path)?;
        let index: HashMap<&str, usize> = jobs
            .iter()
            .enumerate()
            .map(|(i, j)| (j.id.as_str(), i))
            .collect();
        // A building's last line counts (a doubled line changes nothing).
        let mut last: Vec<Option<ReportLine>> = vec![None; jobs.len()];
        for line in lines {
            let i = *index.get(line.id.as_str()).ok_or_else(|| {
                report_error(format!(
                    "lists building {:?}, which is not in this input: resume with the input it was made for",
                    line.id
                ))
            })?;
            last[i] = Some(line);
        }
        let changed = last
            .iter()
            .flatten()
            .filter(|l| l.model.is_some() && l.params_sha256.as_deref() != Some(params.as_str()))
            .count();
        if changed > 0 && !options.any_params {
            return Err(BatchError::ChangedParams {
                path: path.clone(),
                lines: changed,
            });
        }
        cut_report(path, &mut file, whole)?;
        // Models of an input that changed since, and lines without a
        // model, are run again.
        for (i, line) in last.into_iter().enumerate() {
            if let Some(line) = line
                && line.model.is_some()
                && line.input == jobs[i].input
            {
                outcomes[i] = Some(line.outcome());
            }
        }
        file
    } else {
        if exists && !options.overwrite {
            return Err(BatchError::ReportExists { path: path.clone() });
        }
        std::fs::File::create(path).map_err(|e| report_error(format!("cannot write: {e}")))?
    };
    let report = Report {
        out: Mutex::new(std::io::BufWriter::new(file)),
        params_sha256: params,
    };
    Ok((report, outcomes))
}

fn thread_pool(options: &BatchOptions) -> Result<rayon::ThreadPool, BatchError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.max(1))
        .build()
        .map_err(|e| BatchError::Report {
            path: options.report.clone(),
            message: format!("cannot start the threads: {e}"),
        })
}

fn write_line(report: &Report, line: &ReportLine) -> std::io::Result<()> {
    let text = serde_json::to_string(line).expect("report lines serialise");
    let mut out = report.out.lock().unwrap_or_else(|e| e.into_inner());
    writeln!(out, "{text}").and_then(|()| out.flush())
}

/// Runs the jobs `indices` on `pool`, writing each one's report line as
/// it finishes and telling `progress`; their outcomes, in the
/// order of `indices`.
fn run_jobs(
    pool: &rayon::ThreadPool,
    jobs: &[Job],
    indices: &[usize],
    options: &BatchOptions,
    report: &Report,
    progress: &dyn Progress,
) -> Result<Vec<(usize, Outcome)>, BatchError> {
    let results: Vec<(usize, std::io::Result<Outcome>)> = pool.install(|| {
        indices
            .par_iter()
            .map(|&i| {
                let job = &jobs[i];
                let start = Instant::now();
                let result = job
                    .load(options.max_faces)
                    .and_then(|mesh| run_one(&mesh, &options.params));
                let seconds = start.elapsed().as_secs_f64();
                let line = line_of(i, job, &result, seconds, Some(&report.params_sha256));
                let written = write_line(report, &line);
                progress.finished(&line);
                (i, written.map(|()| result.map(|done| done.model)))
            })
            .collect()
    });
    results
        .into_iter()
        .map(|(i, r)| {
            r.map(|o| (i, o)).map_err(|e| BatchError::Report {
                path: options.report.clone(),
                message: format!("cannot write: {e}"),
            })
        })
        .collect()
}

/// Buildings in flight per thread when streaming: the jobs run in
/// windows of this many per thread, in input order, so that what waits
/// to be written is bounded whatever the number of buildings.
const STREAM_WINDOW: usize = 16;

/// [`run_batch`] and [`write_output`] in one pass for a CityJSONSeq
/// output ([`Output::Seq`] or [`Output::Stdout`]): the jobs run in
/// windows of 16 per thread (`STREAM_WINDOW`) in input order, and each
/// window's models are certified as written (each feature read back with
/// the header, on the pool) and written in input order as it ends, so the stream does
/// not depend on the number of threads and only one window's models are
/// held. The header goes first, on [`Carried::stream_transform`] of the
/// first model. A model whose certificate rounding breaks is a
/// [`FailureKind::NotCertifiedAsWritten`] failure (its line appended to
/// the report) and is left out. A file output is staged and put in place
/// at the end; standard output is written as the stream goes. Returns
/// each job's status.
///
/// # Errors
/// As [`run_batch`] and [`write_models`]; [`BatchError::InvalidOutput`]
/// for an output that is not CityJSONSeq.
pub fn stream_batch(
    jobs: &[Job],
    options: &BatchOptions,
    output: &Output,
    carried: &Carried,
    progress: &dyn Progress,
) -> Result<Vec<Result<(), Failure>>, BatchError> {
    let mut staged = match output {
        Output::Seq(path) => Some(mesh::stage_empty(path)?),
        Output::Stdout => None,
        other => {
            return Err(BatchError::InvalidOutput {
                output: other.shown(),
            });
        }
    };
    let (report, mut resumed) = open_report(jobs, options)?;
    progress.resumed(resumed.iter().filter(|o| o.is_some()).count());
    let pool = thread_pool(options)?;
    let stdout = std::io::stdout();
    let shown = PathBuf::from(output.shown());
    let sink_error = |e: std::io::Error| {
        BatchError::Write(WriteError {
            path: shown.clone(),
            kind: mesh::WriteErrorKind::Io(e),
        })
    };
    let mut statuses = Vec::with_capacity(jobs.len());
    {
        let mut sink: Box<dyn Write> = match &mut staged {
            Some(file) => Box::new(std::io::BufWriter::new(file.file_mut())),
            None => Box::new(stdout.lock()),
        };
        let mut stream = Stream {
            carried,
            shown: shown.clone(),
            header: None,
        };
        let window = STREAM_WINDOW * options.jobs.max(1);
        for start in (0..jobs.len()).step_by(window) {
            let span = start..(start + window).min(jobs.len());
            let pending: Vec<usize> = span.clone().filter(|&i| resumed[i].is_none()).collect();
            for (i, outcome) in run_jobs(&pool, jobs, &pending, options, &report, progress)? {
                resumed[i] = Some(outcome);
            }
            let outcomes: Vec<Outcome> = span
                .clone()
                .map(|i| resumed[i].take().expect("every job ran or was resumed"))
                .collect();
            if let Some(first) = outcomes.iter().find_map(|o| o.as_ref().ok()) {
                stream.start(&mut sink, first)?;
            }
            // The window's features, each certified with the header, on
            // the pool; then written in input order.
            let features: Vec<Result<Result<String, Failure>, BatchError>> = pool.install(|| {
                span.clone()
                    .into_par_iter()
                    .zip(&outcomes)
                    .map(|(i, outcome)| match outcome {
                        Ok(model) => stream.feature(&jobs[i].id, model),
                        Err(failure) => Ok(Err(failure.clone())),
                    })
                    .collect()
            });
            for (i, feature) in span.zip(features) {
                let status = match feature? {
                    Ok(line) => writeln!(sink, "{line}").map_err(sink_error).map(Ok)?,
                    Err(failure) => Err(failure),
                };
                if let Err(failure) = &status
                    && failure.kind == FailureKind::NotCertifiedAsWritten
                {
                    let line = line_of(i, &jobs[i], &Err(failure.clone()), 0.0, None);
                    write_line(&report, &line).map_err(|e| BatchError::Report {
                        path: options.report.clone(),
                        message: format!("cannot append: {e}"),
                    })?;
                }
                statuses.push(status);
            }
            sink.flush().map_err(sink_error)?;
        }
        stream.finish(&mut sink)?;
        sink.flush().map_err(sink_error)?;
    }
    if let Some(file) = staged {
        file.commit()?;
    }
    Ok(statuses)
}

/// A CityJSONSeq stream being written: its header once the first model
/// is known.
struct Stream<'a> {
    carried: &'a Carried,
    /// Where it goes, for errors.
    shown: PathBuf,
    /// The header line and its transform, once written.
    header: Option<(String, crate::assembly::cityjson::Transform)>,
}

impl Stream<'_> {
    /// Writes the header, on the transform for `first` (the stream's
    /// first model), unless it is written.
    fn start(&mut self, sink: &mut dyn Write, first: &BuildingModel) -> Result<(), BatchError> {
        if self.header.is_none() {
            let transform = self.carried.stream_transform(Some(first));
            let line = crate::assembly::cityjson::seq_header(&transform, self.carried).to_string();
            writeln!(sink, "{line}").map_err(|e| self.error(e))?;
            self.header = Some((line, transform));
        }
        Ok(())
    }

    /// The model's feature line, certified as written with the header
    /// ([`Self::start`] first); or the failure that leaves it out.
    fn feature(
        &self,
        id: &str,
        model: &BuildingModel,
    ) -> Result<Result<String, Failure>, BatchError> {
        if let Err(message) = model.validate() {
            return Err(BatchError::InvalidModel {
                id: id.to_string(),
                message,
            });
        }
        let (header, transform) = self.header.as_ref().expect("the header is written first");
        let line =
            crate::assembly::cityjson::feature(id, model, transform, self.carried).to_string();
        let bytes = format!("{header}\n{line}\n");
        let step = transform.step();
        let building = [(id.to_string(), model.clone())];
        let path = Path::new("feature.city.jsonl");
        match written_defects(path, bytes.as_bytes(), &building, step)?.first() {
            Some((_, why)) => Ok(Err(not_as_written(id, why))),
            None => Ok(Ok(line)),
        }
    }

    fn error(&self, e: std::io::Error) -> BatchError {
        BatchError::Write(WriteError {
            path: self.shown.clone(),
            kind: mesh::WriteErrorKind::Io(e),
        })
    }

    /// The header of a stream without a model.
    fn finish(&mut self, sink: &mut dyn Write) -> Result<(), BatchError> {
        if self.header.is_none() {
            let transform = self.carried.stream_transform(None);
            let line = crate::assembly::cityjson::seq_header(&transform, self.carried);
            writeln!(sink, "{line}").map_err(|e| self.error(e))?;
        }
        Ok(())
    }
}

/// Opens the report and reads its whole lines (a last line cut by a kill
/// is left out), and where they end ([`cut_report`] drops the rest once
/// resuming is accepted).
fn reopen_report(path: &Path) -> Result<(std::fs::File, Vec<ReportLine>, u64), BatchError> {
    let report_error = |message: String| BatchError::Report {
        path: path.to_path_buf(),
        message,
    };
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .map_err(|e| report_error(format!("cannot open to resume: {e}")))?;
    let mut text = String::new();
    file.read_to_string(&mut text)
        .map_err(|e| report_error(format!("cannot read to resume: {e}")))?;
    let whole = text.rfind('\n').map_or(0, |i| i + 1);
    let mut lines = Vec::new();
    for (n, line) in text[..whole].lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let parsed: ReportLine = serde_json::from_str(line).map_err(|e| {
            report_error(format!(
                "line {}: not a report line ({e}): is this the report of a batch?",
                n + 1
            ))
        })?;
        lines.push(parsed);
    }
    Ok((file, lines, whole as u64))
}

/// Cuts the report after its last whole line (a line cut by a kill) and
/// places the file at its end, to append.
fn cut_report(path: &Path, file: &mut std::fs::File, whole: u64) -> Result<(), BatchError> {
    file.set_len(whole)
        .and_then(|()| file.seek(std::io::SeekFrom::End(0)).map(drop))
        .map_err(|e| BatchError::Report {
            path: path.to_path_buf(),
            message: format!("cannot append: {e}"),
        })
}

/// Where the models go.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Output {
    /// One CityJSON file with a `Building` per modelled building.
    File(PathBuf),
    /// A directory receiving `ID.city.json` per modelled building.
    Directory(PathBuf),
    /// A CityJSONSeq file (`.jsonl`): a header line, then a
    /// `CityJSONFeature` line per modelled building
    /// ([`crate::assembly::cityjson::seq_bytes`]).
    Seq(PathBuf),
    /// CityJSONSeq on standard output (`-o -`).
    Stdout,
}

impl Output {
    /// Where it goes, for messages.
    pub fn shown(&self) -> String {
        match self {
            Output::File(p) | Output::Directory(p) | Output::Seq(p) => p.display().to_string(),
            Output::Stdout => "standard output".into(),
        }
    }
}

/// Writes the modelled buildings (failures are left out) in job order,
/// each certified as written ([`write_models`]). A building whose
/// certificate rounding breaks becomes a
/// [`FailureKind::NotCertifiedAsWritten`] failure, with its line appended
/// to `report` (a building's last line is the one that counts). Returns
/// the outcomes as written.
///
/// # Errors
/// As [`write_models`], and [`BatchError::Report`] when the report cannot
/// be appended to.
pub fn write_output(
    output: &Output,
    jobs: &[Job],
    outcomes: &[Outcome],
    carried: &Carried,
    report: Option<&Path>,
) -> Result<Vec<Outcome>, BatchError> {
    let mut outcomes = outcomes.to_vec();
    let models: Vec<(String, BuildingModel)> = jobs
        .iter()
        .zip(&outcomes)
        .filter_map(|(job, o)| o.as_ref().ok().map(|m| (job.id.clone(), m.clone())))
        .collect();
    for (id, failure) in write_models(output, &models, carried)? {
        let Some(i) = jobs.iter().position(|j| j.id == id) else {
            continue;
        };
        if let Some(report) = report {
            append_line(
                report,
                &line_of(i, &jobs[i], &Err(failure.clone()), 0.0, None),
            )?;
        }
        outcomes[i] = Err(failure);
    }
    Ok(outcomes)
}

/// Writes `models` (id and model, in order) as `output`, each certified
/// as written: the bytes are read back and every building certified on
/// what the reader gets ([`crate::certify::written`]). A building whose
/// certificate rounding breaks is left out and the rest written again
/// without it (the file's common translate may change). All files are
/// staged first and put in place together (standard output is written
/// once every building is certified). Returns the buildings left out,
/// each with its [`FailureKind::NotCertifiedAsWritten`] failure.
///
/// # Errors
/// A [`BatchError::Write`] when a file cannot be written (nothing is
/// left), [`BatchError::ReadBack`] when the bytes cannot be read back,
/// [`BatchError::InvalidModel`] for a model whose parts do not fit
/// ([`BuildingModel::validate`]).
pub fn write_models(
    output: &Output,
    models: &[(String, BuildingModel)],
    carried: &Carried,
) -> Result<Vec<(String, Failure)>, BatchError> {
    for (id, model) in models {
        model
            .validate()
            .map_err(|message| BatchError::InvalidModel {
                id: id.clone(),
                message,
            })?;
    }
    let ids: Vec<&str> = models.iter().map(|(id, _)| id.as_str()).collect();
    check_file_names(output, &ids)?;
    let mut kept: Vec<(String, BuildingModel)> = models.to_vec();
    let mut left_out = Vec::new();
    let written = loop {
        let files: Vec<(PathBuf, Vec<(String, BuildingModel)>)> = match output {
            Output::File(path) | Output::Seq(path) => vec![(path.clone(), kept.clone())],
            Output::Stdout => vec![(PathBuf::from("-.city.jsonl"), kept.clone())],
            Output::Directory(dir) => kept
                .iter()
                .map(|(id, model)| {
                    let path = dir.join(format!("{}.city.json", file_name(id)));
                    (path, vec![(id.clone(), model.clone())])
                })
                .collect(),
        };
        let mut broken: Vec<(String, String)> = Vec::new();
        let mut written = Vec::new();
        for (path, buildings) in files {
            let seq = matches!(output, Output::Seq(_) | Output::Stdout);
            let (bytes, step) = match seq {
                true => {
                    let first = buildings.first().map(|(_, m)| m);
                    let step = carried.stream_transform(first).step();
                    (
                        crate::assembly::cityjson::seq_bytes(&buildings, carried),
                        step,
                    )
                }
                false => {
                    let models = buildings.iter().map(|(_, m)| m);
                    let step = carried.transform_for(models).step();
                    (
                        crate::assembly::cityjson::buildings_bytes(&buildings, carried),
                        step,
                    )
                }
            };
            broken.extend(written_defects(&path, &bytes, &buildings, step)?);
            written.push((path, bytes));
        }
        if broken.is_empty() {
            break written;
        }
        for (id, why) in broken {
            kept.retain(|(k, _)| *k != id);
            left_out.push((id.clone(), not_as_written(&id, &why)));
        }
    };
    if *output == Output::Stdout {
        let mut out = std::io::stdout().lock();
        for (_, bytes) in &written {
            out.write_all(bytes)
                .and_then(|()| out.flush())
                .map_err(stdout_error)?;
        }
        return Ok(left_out);
    }
    let staged = written
        .iter()
        .map(|(path, bytes)| mesh::stage_bytes(path, bytes))
        .collect::<Result<Vec<_>, _>>()?;
    mesh::commit_all(staged)?;
    Ok(left_out)
}

fn stdout_error(e: std::io::Error) -> BatchError {
    BatchError::Write(WriteError {
        path: PathBuf::from(Output::Stdout.shown()),
        kind: mesh::WriteErrorKind::Io(e),
    })
}

/// The failure of a building whose model rounding to the file breaks.
fn not_as_written(id: &str, why: &str) -> Failure {
    let message = format!(
        "{id}: the model is certified, but not as written: rounding to the file's grid and reading back gives {why}"
    );
    Failure::new(FailureKind::NotCertifiedAsWritten, &message)
}

/// The buildings of `bytes` (the file `path` would hold) whose
/// certificate as read back fails, or whose file does not lie where the
/// model does on the grid `step` (a certificate is topological), each
/// with why.
fn written_defects(
    path: &Path,
    bytes: &[u8],
    buildings: &[(String, BuildingModel)],
    step: f64,
) -> Result<Vec<(String, String)>, BatchError> {
    let certificates = crate::certify::written::certify_buildings(path, bytes).map_err(|e| {
        BatchError::ReadBack {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    })?;
    let mut broken = Vec::new();
    for (id, certificate) in certificates {
        let positions = || {
            buildings
                .iter()
                .filter(|(k, _)| *k == id)
                .flat_map(|(_, m)| m.positions.iter().copied())
        };
        match certificate {
            Ok(c) if c.is_valid() => {
                if let Some(why) =
                    crate::certify::written::misplaced(&c.report.bounding_box, positions(), step)
                {
                    broken.push((id, why));
                }
            }
            Ok(c) => broken.push((id, c.verdict())),
            Err(e) => broken.push((id, e.to_string())),
        }
    }
    Ok(broken)
}

fn append_line(path: &Path, line: &ReportLine) -> Result<(), BatchError> {
    let text = serde_json::to_string(line).expect("report lines serialise");
    std::fs::OpenOptions::new()
        .append(true)
        .open(path)
        .and_then(|mut f| writeln!(f, "{text}"))
        .map_err(|e| BatchError::Report {
            path: path.to_path_buf(),
            message: format!("cannot append: {e}"),
        })
}

/// An id as a file name ([`mesh::file_name_of_id`]: reversible, so
/// distinct ids, which [`jobs`] ensures, never share a file, but on a
/// folder whose file system ignores case: see [`check_file_names`]).
pub use crate::mesh::file_name_of_id as file_name;

/// Refuses ids that would write one file in a folder output: ids that
/// differ only in case, where the folder's file system ignores it
/// ([`mesh::folds_case`]). Nothing to check for a file output. `batch`
/// checks before any work, and [`write_models`] again before it writes.
///
/// # Errors
/// [`BatchError::FileNameCollision`] naming the folder and both ids;
/// [`BatchError::Write`] when the folder cannot be probed.
pub fn check_file_names<S: AsRef<str>>(output: &Output, ids: &[S]) -> Result<(), BatchError> {
    check_names(output, ids, mesh::folds_case)
}

fn check_names<S: AsRef<str>>(
    output: &Output,
    ids: &[S],
    folds_case: impl FnOnce(&Path) -> std::io::Result<bool>,
) -> Result<(), BatchError> {
    let Output::Directory(dir) = output else {
        return Ok(());
    };
    let names: Vec<String> = ids.iter().map(|id| file_name(id.as_ref())).collect();
    let Some((i, j)) = mesh::case_collision(&names) else {
        return Ok(());
    };
    let folds = folds_case(dir).map_err(|e| WriteError {
        path: dir.clone(),
        kind: mesh::WriteErrorKind::Io(e),
    })?;
    match folds {
        true => Err(BatchError::FileNameCollision {
            dir: dir.clone(),
            first: ids[i].as_ref().to_string(),
            second: ids[j].as_ref().to_string(),
        }),
        false => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ids that differ only in case are refused for a folder whose file
    /// system ignores case (both named), allowed where it does not, and
    /// never looked at for a file output.
    #[test]
    fn ids_one_file_apart_only_in_case_are_refused_where_case_is_ignored() {
        let dir = tempfile::tempdir().unwrap();
        let folder = Output::Directory(dir.path().to_path_buf());
        let ids = ["NL.1", "b/c", "B/C"];
        let err = check_names(&folder, &ids, |_| Ok(true)).unwrap_err();
        assert!(
            matches!(&err, BatchError::FileNameCollision { first, second, .. }
                if first == "b/c" && second == "B/C"),
            "{err}"
        );
        assert!(err.to_string().contains(&dir.path().display().to_string()));
        assert!(check_names(&folder, &ids, |_| Ok(false)).is_ok());
        assert!(check_names(&folder, &["a", "b"], |_| panic!("no probe needed")).is_ok());
        let file = Output::File(dir.path().join("x.city.json"));
        assert!(check_names(&file, &ids, |_| panic!("no folder")).is_ok());
        // This machine's temporary folder is case-sensitive (Linux): the
        // probe says so and leaves nothing behind.
        assert!(!mesh::folds_case(dir.path()).unwrap());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        assert!(check_file_names(&folder, &ids).is_ok());
    }

    fn square(at: f64) -> Vec<[f64; 3]> {
        vec![
            [at, 0.0, 0.0],
            [at + 1.0, 0.0, 0.0],
            [at + 1.0, 1.0, 0.0],
            [at, 1.0, 0.0],
        ]
    }

    #[test]
    fn components_are_cut_in_order_of_their_first_triangle() {
        let mut mesh = TriangleMesh::default();
        for at in [5.0, 0.0] {
            let base = mesh.positions.len() as u32;
            mesh.positions.extend(square(at));
            let v = |k: u32| VertexId(base + k);
            mesh.triangles.push([v(0), v(1), v(2)]);
        }
        // A second triangle of the first square, after the other square's.
        mesh.triangles.push([VertexId(0), VertexId(2), VertexId(3)]);
        let pieces = components(&mesh);
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0].triangles.len(), 2);
        assert_eq!(pieces[0].positions[0], [5.0, 0.0, 0.0]);
        assert_eq!(pieces[0].positions.len(), 4);
        assert_eq!(pieces[1].triangles.len(), 1);
        assert_eq!(pieces[1].positions[0], [0.0, 0.0, 0.0]);
    }

    #[test]
    fn ids_become_safe_file_names() {
        assert_eq!(file_name("NL.IMBAG.Pand.0503"), "NL.IMBAG.Pand.0503");
        assert_eq!(file_name("a/b c"), "a%2Fb%20c");
        assert_ne!(file_name("a/b"), file_name("a_b"));
        assert_eq!(file_name(".."), "%2E.");
        assert_eq!(file_name(""), "%");
    }

    #[test]
    fn failures_keep_the_exit_code_of_simplify() {
        let codes: Vec<u8> = [
            FailureKind::BadInput,
            FailureKind::NoModel,
            FailureKind::TimeOut,
            FailureKind::Failed,
        ]
        .map(FailureKind::exit_code)
        .to_vec();
        assert_eq!(codes, vec![3, 4, 5, 1]);
        assert_eq!(FailureKind::NotCertifiedAsWritten.exit_code(), 7);
    }
}
