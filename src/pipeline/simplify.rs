//! The whole pipeline: a dense mesh in, a certified piecewise-planar model out.
//!
//! [`simplify`] reads as the list of stages: analysis (planarity,
//! segmentation, structure graph), exact planes (and the ground plane for
//! open meshes), scaffold, arrangements, coverage, selection, assembly and
//! certificate. Each stage's output is kept in [`Simplified`], so a caller can
//! inspect it or re-solve with other weights.

use std::time::{Duration, Instant};

use serde::Serialize;

use crate::analysis::structure::{Analysis, analyse};
use crate::assembly::{Assembled, assemble};
use crate::candidates::arrangement::Candidates;
use crate::candidates::coverage::{Coverage, coverage_with};
use crate::candidates::partition::PartitionFigures;
use crate::candidates::scaffold::{Scaffold, ScaffoldError, ScaffoldInput};
use crate::candidates::{Built, Step, build_candidates_within};
pub use crate::certify::Certificate;
use crate::certify::certify;
use crate::exact::Rational;
use crate::exact::filter::{KernelCounts, counted};
use crate::mesh::TriangleMesh;
use crate::pipeline::budget::Budget;
pub use crate::pipeline::budget::TimeLimit;
use crate::pipeline::params::Params;
use crate::planes::PlaneId;
use crate::planes::corners::CornerFigures;
pub use crate::planes::input::{ConcurrentInput, CoverageSource, Terrain};
use crate::planes::regularity::RegularityFigures;
use crate::selection::{
    BinaryProgram, CbcSolver, Costs, LabellingFigures, Normalisation, Selection, SelectionError,
    SelectionMethod, Solver, SolverLimits, label_cells, select_parts, select_start, select_within,
};
use crate::timed;

/// Per-stage wall-clock times.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Times {
    /// Topology, planarity, segmentation and structure.
    pub analysis: Duration,
    /// Exact planes and the scaffold.
    pub scaffold: Duration,
    /// Arrangements and candidates.
    pub arrangement: Duration,
    /// Coverage.
    pub coverage: Duration,
    /// Building and solving the binary program.
    pub selection: Duration,
    /// Merging, orientation, triangulation and the certificate.
    pub assembly: Duration,
}

/// A run's figures, as `structura simplify --report` writes them under
/// `counts`: sizes at every stage.
#[derive(Clone, Debug, Serialize)]
pub struct Counts {
    /// Vertices of the input after hygiene.
    pub input_vertices: usize,
    /// Triangles of the input after hygiene.
    pub input_faces: usize,
    /// Regions grown by segmentation.
    pub regions_grown: usize,
    /// Regions after refinement (merging).
    pub regions_refined: usize,
    /// Regions above the importance threshold: structure graph nodes.
    pub regions_important: usize,
    /// Regions under the importance threshold taken as closing planes
    /// (clean regions bordering important ones): the graph's other nodes.
    pub regions_closing: usize,
    /// Planes the scaffold is built on: one per class of coplanar important regions.
    pub supporting_planes: usize,
    /// Supporting planes snapped to exactly vertical or horizontal (`--snap-angle`).
    pub planes_snapped: usize,
    /// Pairs of supporting planes facing opposite ways made one exact
    /// plane, oriented each its own way (`--opposite-coplanar`).
    pub opposite_pairs: usize,
    /// What corner merging did (`--corners`).
    pub corners: CornerFigures,
    /// What normal regularity did (`--parallel`, `--orthogonal`, `--symmetric`).
    pub regularity: RegularityFigures,
    /// Adjacencies of the structure graph.
    pub graph_edges: usize,
    /// Whether a ground plane was added (open meshes).
    pub ground_plane_added: bool,
    /// Whether a supporting plane was taken as terrain and left out (`--ground auto`, the default).
    pub terrain_removed: bool,
    /// Exact vertices of the scaffold.
    pub scaffold_vertices: usize,
    /// Edges of the scaffold.
    pub scaffold_edges: usize,
    /// Candidate faces.
    pub candidates: usize,
    /// Variables of the binary program.
    pub variables: usize,
    /// Constraints of the binary program.
    pub constraints: usize,
    /// Candidate faces selected.
    pub selected_faces: usize,
    /// False when the time limit left a part of the program feasible but unproven, or unsolved.
    pub selection_proven_optimal: bool,
    /// Independent parts of the program.
    pub selection_parts: usize,
    /// Parts the time limit left without a solution (they chose nothing).
    pub selection_parts_unsolved: usize,
    /// Polygons of the model.
    pub output_polygons: usize,
    /// Triangles of the model.
    pub output_triangles: usize,
}

impl Counts {
    /// The figures of `s`, run on `input` (the mesh after hygiene).
    pub fn of(s: &Simplified, input: &TriangleMesh) -> Counts {
        let graph = &s.analysis.structure.graph;
        Counts {
            input_vertices: input.positions.len(),
            input_faces: input.triangles.len(),
            regions_grown: s.analysis.segmentation.grown_count,
            regions_refined: s.analysis.segmentation.regions.len(),
            regions_important: graph.node_weights().filter(|n| !n.closing).count(),
            regions_closing: graph.node_weights().filter(|n| n.closing).count(),
            supporting_planes: s.analysis.structure.planes.len(),
            planes_snapped: s.analysis.structure.snapped_planes,
            opposite_pairs: s.analysis.structure.opposite_pairs,
            corners: s.corners,
            regularity: s.regularity,
            graph_edges: graph.edge_count(),
            ground_plane_added: s.ground_added,
            terrain_removed: s.terrain.is_some(),
            scaffold_vertices: s.scaffold.vertices.len(),
            scaffold_edges: s.scaffold.edges.len(),
            candidates: s.candidates.faces.len(),
            variables: s.program_size.0,
            constraints: s.program_size.1,
            selected_faces: s.selection.faces.len(),
            selection_proven_optimal: s.selection.optimal,
            selection_parts: s.selection.parts.len(),
            selection_parts_unsolved: s.selection.parts.iter().filter(|p| !p.solved).count(),
            output_polygons: s.assembled.polygons.len(),
            output_triangles: s.mesh.triangles.len(),
        }
    }
}

/// Every stage's output.
pub struct Simplified {
    /// Planarity, segmentation and the structure graph.
    pub analysis: Analysis,
    /// Whether a ground plane was added (it is the last region plane).
    pub ground_added: bool,
    /// The supporting plane taken as terrain and left out ([`Ground::Auto`](crate::planes::input::Ground::Auto)).
    pub terrain: Option<Terrain>,
    /// The exact scaffold.
    pub scaffold: Scaffold<Rational>,
    /// The partition's figures ([`Extent::Local`](crate::candidates::scaffold::Extent::Local) only).
    pub partition: Option<PartitionFigures>,
    /// What corner merging did ([`Params::corners`]).
    pub corners: CornerFigures,
    /// What normal regularity did ([`Params::regularity`]).
    pub regularity: RegularityFigures,
    /// Candidate faces and edge fans.
    pub candidates: Candidates,
    /// Coverage of each candidate.
    pub coverage: Vec<Coverage>,
    /// The binary program's size: variables and constraints.
    pub program_size: (usize, usize),
    /// What the cell labelling did (partition candidates only).
    pub labelling: Option<LabellingFigures>,
    /// The chosen faces.
    pub selection: Selection,
    /// The assembled model.
    pub assembled: Assembled,
    /// The model as triangles.
    pub mesh: TriangleMesh,
    /// The certificate.
    pub certificate: Certificate,
    /// Per-stage times.
    pub times: Times,
    /// What the exact kernel did from the exact planes to the candidates:
    /// predicates the filters decided, those decided exactly, exact points
    /// constructed. Like the times, it describes the run, not the result
    /// (it changes with [`crate::exact::filter::set_filters`]).
    pub kernel: KernelCounts,
}

/// Simplifies a mesh (see the module documentation).
///
/// # Errors
/// Any stage's error, through [`crate::Error`]: bad parameters, a mesh with
/// no important region, a degenerate box, [`crate::Error::NoModel`] (nothing
/// selected or a solver time-out, with what was found), or a polygon that
/// cannot be triangulated.
pub fn simplify(mesh: &TriangleMesh, params: &Params) -> Result<Simplified, crate::Error> {
    simplify_with_progress(mesh, params, &mut |_| {})
}

/// As [`simplify`], calling `progress` with each stage's name as it starts
/// (for a progress display).
///
/// # Errors
/// As [`simplify`].
pub fn simplify_with_progress(
    mesh: &TriangleMesh,
    params: &Params,
    progress: &mut dyn FnMut(&'static str),
) -> Result<Simplified, crate::Error> {
    let solver = CbcSolver {
        time_limit_seconds: params.selection.time_limit_seconds,
    };
    simplify_with(mesh, params, &solver, progress)
}

/// As [`simplify_with_progress`], the time limit counted from `started`
/// rather than from the call (for a caller that spent part of the budget
/// reading the input, as [`crate::io::load_input_within`] does).
///
/// # Errors
/// As [`simplify`].
pub fn simplify_since(
    mesh: &TriangleMesh,
    params: &Params,
    started: Instant,
    progress: &mut dyn FnMut(&'static str),
) -> Result<Simplified, crate::Error> {
    let solver = CbcSolver {
        time_limit_seconds: params.selection.time_limit_seconds,
    };
    run(mesh, params, &solver, started, progress)
}

/// As [`simplify_with_progress`], the binary program solved by `solver`
/// (CBC in [`simplify`]).
///
/// # Errors
/// As [`simplify`].
pub fn simplify_with(
    mesh: &TriangleMesh,
    params: &Params,
    solver: &dyn Solver,
    progress: &mut dyn FnMut(&'static str),
) -> Result<Simplified, crate::Error> {
    run(mesh, params, solver, Instant::now(), progress)
}

fn run(
    mesh: &TriangleMesh,
    params: &Params,
    solver: &dyn Solver,
    started: Instant,
    progress: &mut dyn FnMut(&'static str),
) -> Result<Simplified, crate::Error> {
    // Every stage's parameters, before any stage runs.
    params.validate()?;
    let mut times = Times::default();
    let budget = Budget::since(started, params.selection.time_limit_seconds);
    budget.check("reading the input")?;
    progress("segmentation");
    let analysis = timed(&mut times.analysis, || analyse(mesh, &params.analysis()))?;
    budget.check("segmentation")?;
    progress("exact scaffold");
    // What the exact kernel does, from the exact planes to the candidates.
    let mut kernel = KernelCounts::default();
    let (input, source, (corners, regularity)) = timed(&mut times.scaffold, || {
        tally(&mut kernel, || concurrent_input(mesh, &analysis, params))
    })?;
    let ground_added = source.ground.is_some();
    let terrain = source.terrain.clone();
    let started = Instant::now();
    let built = tally(&mut kernel, || {
        build_candidates_within(
            &input,
            &params.scaffold,
            Some(budget.deadline),
            &mut |step| {
                if step == Step::Arrangements {
                    progress("arrangements");
                }
            },
        )
    });
    let spent = started.elapsed();
    let Built {
        scaffold,
        candidates,
        partition,
        arrangements,
    } = built.map_err(|(step, e)| budget.stopped(step.name(), e))?;
    times.scaffold += spent.saturating_sub(arrangements);
    times.arrangement += arrangements;
    budget.check("the scaffold")?;
    progress("coverage");
    let coverage = timed(&mut times.coverage, || {
        coverage_with(&scaffold, &candidates, |p, visit| {
            source.triangles(mesh, p, visit)
        })
    });
    budget.check("coverage")?;
    progress("face selection");
    let (program, labelling) = timed(&mut times.selection, || {
        let costs = Costs::new(
            &candidates,
            &coverage,
            normalisation(mesh),
            &params.selection,
        );
        let mut program = BinaryProgram::of_costs(&candidates, &costs);
        // The ground plane's coverage is the whole mesh projected onto it:
        // it says nothing of the side the building is on.
        let two_sided: Vec<PlaneId> = match source.ground {
            Some(_) => vec![PlaneId(input.planes.len() as u32 - 1)],
            None => Vec::new(),
        };
        let labelling = label_cells(&candidates, &costs, &two_sided);
        program.start = labelling
            .as_ref()
            .map(|l| program.assignment_of(&l.chosen))
            .filter(|a| program.feasible(a));
        (program, labelling)
    });
    let selection = timed(&mut times.selection, || match params.selection.method {
        SelectionMethod::Cut => select_start(&program),
        SelectionMethod::Program => select_within(
            &program,
            Some(&candidates),
            solver,
            Some(budget.for_selection()),
        ),
        SelectionMethod::Auto => select_parts(
            &program,
            Some(&candidates),
            solver,
            SolverLimits {
                deadline: Some(budget.for_selection()),
                largest_part: Some(params.selection.program_variables),
            },
        ),
    })
    .map_err(|cause| Box::new(NoModel::new(&input, &candidates, cause)))?;
    progress("assembly and certificate");
    let assembled = timed(&mut times.assembly, || {
        assemble(&scaffold, &candidates, &selection)
    })?;
    let (out, certificate) = timed(&mut times.assembly, || certify(&scaffold, &assembled));
    Ok(Simplified {
        analysis,
        ground_added,
        terrain,
        scaffold,
        partition,
        corners,
        regularity,
        candidates,
        coverage,
        program_size: (program.variables.len(), program.constraints.len()),
        labelling: labelling.map(|l| l.figures),
        selection,
        assembled,
        mesh: out,
        certificate,
        times,
        kernel,
    })
}

/// The supporting planes made exact, the ground plane, the zones and
/// where each plane's triangles come from ([`crate::planes::input::scaffold_input`]
/// with `params`' fields).
///
/// # Errors
/// [`ScaffoldError::BadPlane`] when a fitted plane or the ground height is
/// not finite.
pub fn scaffold_input(
    mesh: &TriangleMesh,
    analysis: &Analysis,
    params: &Params,
) -> Result<(ScaffoldInput<Rational>, CoverageSource), ScaffoldError> {
    Ok(crate::planes::input::scaffold_input(
        mesh,
        analysis,
        &params.input(),
    )?)
}

/// [`scaffold_input`] with normals made regular and near-concurrent
/// corners exactly concurrent ([`crate::planes::input::concurrent_input`],
/// as [`Params::regularity`] and [`Params::corners`] ask): the exact planes
/// the scaffold or the partition of [`simplify`] receives.
///
/// # Errors
/// As [`scaffold_input`].
pub fn concurrent_input(
    mesh: &TriangleMesh,
    analysis: &Analysis,
    params: &Params,
) -> Result<ConcurrentInput, ScaffoldError> {
    Ok(crate::planes::input::concurrent_input(
        mesh,
        analysis,
        &params.input(),
        &params.corners,
        &params.regularity,
    )?)
}

/// Runs `work`, adding what the exact kernel counted to `total`.
fn tally<R>(total: &mut KernelCounts, work: impl FnOnce() -> R) -> R {
    let (result, counts) = counted(work);
    *total += counts;
    result
}

/// No model could be selected: what the pipeline had found, for diagnosis.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error(
    "no model: {cause} ({planes} planes, {candidates} candidates, {edges} scaffold edges; edges by fan size {fan_sizes:?})"
)]
pub struct NoModel {
    /// Why (nothing selected, a time-out, a solver failure).
    #[source]
    pub cause: SelectionError,
    /// The supporting planes (regions and the ground plane), f64 rounding of the exact ones.
    pub plane_equations: Vec<([f64; 3], f64)>,
    /// How many planes.
    pub planes: usize,
    /// How many candidate faces.
    pub candidates: usize,
    /// How many scaffold edges.
    pub edges: usize,
    /// Scaffold edges by fan size: entry `k` counts edges with `k` candidates (the last: `k` or more).
    pub fan_sizes: Vec<usize>,
}

impl NoModel {
    fn new(
        input: &ScaffoldInput<Rational>,
        candidates: &Candidates,
        cause: SelectionError,
    ) -> Self {
        let mut fan_sizes = vec![0; 6];
        for fan in &candidates.fans {
            fan_sizes[fan.len().min(5)] += 1;
        }
        NoModel {
            cause,
            plane_equations: input.planes.iter().map(|p| p.to_f64()).collect(),
            planes: input.planes.len(),
            candidates: candidates.faces.len(),
            edges: candidates.fans.len(),
            fan_sizes,
        }
    }
}

/// The energies' normalisations: input faces, and the bounding box's surface area.
fn normalisation(mesh: &TriangleMesh) -> Normalisation {
    let b = crate::mesh::bounding_box(&mesh.positions);
    let (min, max) = (b.min, b.max);
    let e = [0, 1, 2].map(|i| max[i] - min[i]);
    Normalisation {
        input_faces: mesh.triangles.len(),
        model_area: 2.0 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]),
    }
}
