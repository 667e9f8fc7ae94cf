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
use crate::candidates::scaffold::{PlaneId, Scaffold, ScaffoldError, ScaffoldInput};
use crate::candidates::zone::{Basis, Zone, ZonePolygon};
use crate::candidates::{Built, Step, build_candidates_within};
pub use crate::certify::Certificate;
use crate::certify::certify;
use crate::exact::filter::{KernelCounts, counted};
use crate::exact::{ExactPlane, Rational};
use crate::mesh::{FaceId, Point3, TriangleMesh};
use crate::pipeline::params::{Ground, Params};
use crate::planes::corners::{CornerFigures, make_concurrent};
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
    /// The supporting plane taken as terrain and left out ([`Ground::Auto`]).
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
    // Every stage's parameters, before any stage runs.
    params.validate()?;
    let mut times = Times::default();
    let budget = Budget::start(params.selection.time_limit_seconds);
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

/// What [`concurrent_input`] gives: the scaffold's input, where its
/// planes' triangles come from, and what corner merging and regularity did.
pub type ConcurrentInput = (
    ScaffoldInput<Rational>,
    CoverageSource,
    (CornerFigures, RegularityFigures),
);

/// [`scaffold_input`] with normals made regular and near-concurrent
/// corners exactly concurrent ([`make_concurrent`], as
/// [`Params::regularity`] and [`Params::corners`] ask): the exact planes
/// the scaffold or the partition of [`simplify`] receives.
///
/// # Errors
/// As [`scaffold_input`].
pub fn concurrent_input(
    mesh: &TriangleMesh,
    analysis: &Analysis,
    params: &Params,
) -> Result<ConcurrentInput, ScaffoldError> {
    let (mut input, source) = scaffold_input(mesh, analysis, params)?;
    let tolerance = params
        .corners
        .tolerance
        .resolve(analysis.segmentation.mean_edge_length);
    let regions: Vec<Option<([f64; 3], f64)>> =
        source.faces.iter().map(|f| centroid(mesh, f)).collect();
    let corners = make_concurrent(
        &mut input.planes,
        &input.adjacency,
        &regions,
        tolerance,
        params.corners.angle_degrees,
        &params.regularity,
    );
    Ok((input, source, corners))
}

/// Runs `work`, adding what the exact kernel counted to `total`.
fn tally<R>(total: &mut KernelCounts, work: impl FnOnce() -> R) -> R {
    let (result, counts) = counted(work);
    *total += counts;
    result
}

/// The run's wall-clock budget ([`crate::selection::SelectionParams::time_limit_seconds`]).
struct Budget {
    seconds: f64,
    started: Instant,
    deadline: Instant,
}

/// The share of the budget kept for assembly and the certificate after
/// selection, and for the certificate of the written file that follows
/// (they take a small, bounded part of a run: under a fifth of the
/// selection's time on every input of docs/results.md). Selection itself
/// ends at its deadline: [`CbcSolver`] stops waiting for CBC there.
const ASSEMBLY_SHARE: f64 = 0.1;

impl Budget {
    fn start(seconds: f64) -> Budget {
        let started = Instant::now();
        let span = Duration::try_from_secs_f64(seconds).unwrap_or(Duration::MAX / 4);
        Budget {
            seconds,
            started,
            deadline: started + span,
        }
    }

    /// An error when the budget is spent after `stage`.
    fn check(&self, stage: &'static str) -> Result<(), TimeLimit> {
        match Instant::now() >= self.deadline {
            true => Err(self.spent(stage)),
            false => Ok(()),
        }
    }

    fn spent(&self, stage: &'static str) -> TimeLimit {
        TimeLimit {
            stage,
            seconds: self.seconds,
            elapsed: self.started.elapsed().as_secs_f64(),
        }
    }

    /// A stage's error, or the budget's when the stage stopped for it.
    fn stopped(&self, stage: &'static str, e: ScaffoldError) -> crate::Error {
        match e {
            ScaffoldError::TimeLimit => self.spent(stage).into(),
            other => other.into(),
        }
    }

    /// When selection must be done: the deadline, less the share kept for assembly.
    fn for_selection(&self) -> Instant {
        let keep = Duration::try_from_secs_f64(self.seconds * ASSEMBLY_SHARE).unwrap_or_default();
        self.deadline.checked_sub(keep).unwrap_or(self.deadline)
    }
}

/// The run's time limit passed before a model was found (`--time-limit`).
#[derive(Debug, thiserror::Error, PartialEq)]
#[error(
    "the time limit of {seconds} s passed in {stage} ({elapsed:.1} s elapsed): raise --time-limit, or raise the importance to model fewer planes"
)]
pub struct TimeLimit {
    /// The stage running when it passed.
    pub stage: &'static str,
    /// The limit.
    pub seconds: f64,
    /// Seconds elapsed when it was noticed.
    pub elapsed: f64,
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

/// The input triangles behind each region plane's coverage, kept as face
/// ids (not copies of the triangles) until coverage reads them one plane at
/// a time.
#[derive(Clone, Debug, PartialEq)]
pub struct CoverageSource {
    /// The faces of each supporting plane (those of its regions), in the
    /// order of [`crate::analysis::structure::Structure::planes`].
    pub faces: Vec<Vec<FaceId>>,
    /// The height of the added ground plane (the last region plane), which
    /// is covered by every face of the mesh (but the terrain's) projected
    /// vertically onto it.
    pub ground: Option<f64>,
    /// The supporting plane taken as terrain ([`Ground::Auto`]), left out
    /// of the scaffold.
    pub terrain: Option<Terrain>,
}

/// The terrain a mesh includes, as [`Ground::Auto`] found it.
#[derive(Clone, Debug, PartialEq)]
pub struct Terrain {
    /// Its index in [`crate::analysis::structure::Structure::planes`].
    pub plane: usize,
    /// Its height at its faces' centroid: where the ground plane goes.
    pub height: f64,
    /// Its faces, in increasing id order: not in the ground's coverage.
    pub faces: Vec<FaceId>,
}

impl CoverageSource {
    /// Hands region plane `plane`'s triangles to `visit`, one by one.
    pub fn triangles(&self, mesh: &TriangleMesh, plane: usize, visit: &mut dyn FnMut([Point3; 3])) {
        match self.faces.get(plane) {
            Some(faces) => faces.iter().for_each(|&f| visit(mesh.corners(f))),
            None => {
                let z = self.ground.expect("the ground plane follows the regions");
                let terrain: &[FaceId] = self.terrain.as_ref().map_or(&[], |t| &t.faces);
                for (i, t) in mesh.triangles.iter().enumerate() {
                    if terrain.binary_search(&FaceId(i as u32)).is_ok() {
                        continue;
                    }
                    visit(t.map(|v| {
                        let [x, y, _] = mesh.positions[v.index()];
                        [x, y, z]
                    }));
                }
            }
        }
    }
}

/// The supporting planes made exact (one per class of coplanar important
/// regions), the graph's edges between them, where each plane's triangles
/// come from (its regions'), and the ground plane when asked for (or, in
/// `auto` and `lowest`, when the mesh is open): `z = lowest`, adjacent to
/// the regions that come within the distance threshold of it, covered by
/// the mesh's vertical projection. In `auto` and `lowest`, no ground plane
/// is added when a region already lies there (within `merge_angle_degrees`
/// of horizontal and the distance threshold). In `auto`, when the mesh
/// includes terrain (see [`Ground::Auto`]), the terrain plane is left out
/// and the ground plane goes to its height instead; the terrain's faces stay
/// out of the ground's coverage.
/// Returns the scaffold's input and where each of its region planes'
/// triangles come from.
///
/// # Errors
/// [`ScaffoldError::BadPlane`] when a fitted plane or the ground height is
/// not finite.
pub fn scaffold_input(
    mesh: &TriangleMesh,
    analysis: &Analysis,
    params: &Params,
) -> Result<(ScaffoldInput<Rational>, CoverageSource), ScaffoldError> {
    let (ground, merge_angle_degrees) = (params.ground, params.merge_angle_degrees);
    let structure = &analysis.structure;
    let graph = &structure.graph;
    let mut planes: Vec<ExactPlane<Rational>> = Vec::new();
    for (i, plane) in structure.planes.iter().enumerate() {
        planes.push(
            ExactPlane::from_f64(plane.normal, plane.offset)
                .ok_or(ScaffoldError::BadPlane(i as u32))?,
        );
    }
    // Each supporting plane's triangles: those of its regions.
    let mut faces: Vec<Vec<FaceId>> = vec![Vec::new(); planes.len()];
    for region in graph.node_weights() {
        faces[region.support].extend_from_slice(&region.faces);
    }
    faces.iter_mut().for_each(|f| f.sort_unstable());
    let margin = params.scaffold.zone_margin * analysis.segmentation.distance;
    let mut zones = zones(mesh, structure, margin);
    let support = |n: petgraph::graph::NodeIndex| PlaneId(graph[n].support as u32);
    let mut adjacency: Vec<[PlaneId; 2]> = graph
        .edge_indices()
        .filter_map(|e| graph.edge_endpoints(e))
        .map(|(a, b)| {
            let (a, b) = (support(a), support(b));
            [a.min(b), a.max(b)]
        })
        .filter(|[a, b]| a != b)
        .collect();
    adjacency.sort_unstable();
    adjacency.dedup();
    let b = crate::mesh::bounding_box(&mesh.positions);
    let bounding_box = [b.min, b.max];
    let topology = &analysis.topology;
    let open = (0..topology.edge_count() as u32)
        .any(|e| topology.edge_faces(crate::mesh::EdgeId(e)).len() == 1);
    let terrain = match ground {
        Ground::Auto if open => find_terrain(mesh, analysis, &faces, merge_angle_degrees),
        _ => None,
    };
    if let Some(t) = &terrain {
        planes.remove(t.plane);
        faces.remove(t.plane);
        zones.remove(t.plane);
        let gone = t.plane as u32;
        let shift = |p: PlaneId| if p.0 > gone { PlaneId(p.0 - 1) } else { p };
        adjacency.retain(|pair| !pair.contains(&PlaneId(gone)));
        adjacency
            .iter_mut()
            .for_each(|pair| *pair = pair.map(shift));
    }
    let lowest = bounding_box[0][2];
    let height = match (ground, &terrain) {
        (_, Some(t)) => Some(t.height),
        (Ground::Auto | Ground::Lowest, None)
            if open && !has_floor(mesh, analysis, merge_angle_degrees, lowest) =>
        {
            Some(lowest)
        }
        (Ground::At(z), _) => Some(z),
        _ => None,
    };
    if let Some(z) = height {
        let id = PlaneId(planes.len() as u32);
        planes
            .push(ExactPlane::from_f64([0.0, 0.0, -1.0], z).ok_or(ScaffoldError::BadPlane(id.0))?);
        let reach = analysis.segmentation.distance;
        zones.push(ground_zone(
            mesh,
            analysis,
            terrain.as_ref(),
            z,
            params.importance,
        ));
        for (i, plane_faces) in faces.iter().enumerate() {
            let touches = plane_faces
                .iter()
                .any(|f| mesh.corners(*f).iter().any(|p| p[2] - z <= reach));
            if touches {
                adjacency.push([PlaneId(i as u32), id]);
            }
        }
    }
    Ok((
        ScaffoldInput {
            planes,
            adjacency,
            bounding_box,
            zones,
        },
        CoverageSource {
            faces,
            ground: height,
            terrain,
        },
    ))
}

/// The area-weighted centroid of triangles `faces` and their area (None for none).
fn centroid(mesh: &TriangleMesh, faces: &[FaceId]) -> Option<([f64; 3], f64)> {
    let (mut sum, mut area) = ([0.0; 3], 0.0);
    for &f in faces {
        let [p, q, r] = mesh.corners(f);
        let u = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
        let v = [r[0] - p[0], r[1] - p[1], r[2] - p[2]];
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let a = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        (0..3).for_each(|k| sum[k] += a * (p[k] + q[k] + r[k]) / 3.0);
        area += a;
    }
    (area > 0.0).then(|| (sum.map(|c| c / area), area / 2.0))
}

/// Each supporting plane's zone: for each of its regions, the convex hull
/// of the region's vertices on the plane, dilated by `margin`.
fn zones(
    mesh: &TriangleMesh,
    structure: &crate::analysis::structure::Structure,
    margin: f64,
) -> Vec<Zone> {
    let mut polygons: Vec<Vec<ZonePolygon>> = vec![Vec::new(); structure.planes.len()];
    for region in structure.graph.node_weights() {
        let plane = &structure.planes[region.support];
        let corners: Vec<Point3> = region.faces.iter().flat_map(|f| mesh.corners(*f)).collect();
        let Some(&near) = corners.first() else {
            continue;
        };
        let basis = Basis::of(plane.normal, plane.offset, near);
        polygons[region.support].extend(ZonePolygon::dilated_hull(basis, &corners, margin));
    }
    polygons.into_iter().map(Zone::Polygons).collect()
}

/// The ground plane's zone at height `z`: a bound (nothing of the model
/// below it) unless the faces lying wholly below it, the terrain's aside,
/// add up to as much as an important region (`importance` of the surface
/// area): a ground at the terrain's height may have data below it (a
/// slope, a basement, or a roof taken for terrain), and then cells below it
/// stay open to the other planes.
fn ground_zone(
    mesh: &TriangleMesh,
    analysis: &Analysis,
    terrain: Option<&Terrain>,
    z: f64,
    importance: f64,
) -> Zone {
    let reach = analysis.segmentation.distance;
    let terrain: &[FaceId] = terrain.map_or(&[], |t| &t.faces);
    let below: f64 = (0..mesh.triangles.len() as u32)
        .map(FaceId)
        .filter(|f| terrain.binary_search(f).is_err())
        .filter(|&f| mesh.corners(f).iter().all(|p| p[2] < z - reach))
        .map(|f| mesh.face_area(f))
        .sum();
    if below < importance * analysis.structure.surface_area {
        Zone::Bound
    } else {
        Zone::Everywhere
    }
}

/// The terrain of [`Ground::Auto`]: the lowest supporting plane (height
/// at its faces' centroid) within `merge_angle_degrees` of horizontal,
/// facing up, with a face on the mesh's open boundary.
fn find_terrain(
    mesh: &TriangleMesh,
    analysis: &Analysis,
    faces: &[Vec<FaceId>],
    merge_angle_degrees: f64,
) -> Option<Terrain> {
    let vertical = merge_angle_degrees.to_radians().cos();
    let topology = &analysis.topology;
    let on_boundary = |f: &FaceId| {
        topology
            .face_edges(*f)
            .iter()
            .any(|&e| topology.edge_faces(e).len() == 1)
    };
    let mut best: Option<Terrain> = None;
    for (i, plane) in analysis.structure.planes.iter().enumerate() {
        let n = plane.normal;
        if n[2] < vertical || !faces[i].iter().any(on_boundary) {
            continue;
        }
        let corners = 3.0 * faces[i].len() as f64;
        let [x, y] = faces[i]
            .iter()
            .flat_map(|f| mesh.corners(*f))
            .fold([0.0; 2], |s, p| {
                [s[0] + p[0] / corners, s[1] + p[1] / corners]
            });
        let height = -(n[0] * x + n[1] * y + plane.offset) / n[2];
        if best.as_ref().is_none_or(|b| height < b.height) {
            best = Some(Terrain {
                plane: i,
                height,
                faces: faces[i].clone(),
            });
        }
    }
    best
}

/// Whether an important region already lies on the horizontal plane at
/// `z`: its normal within the merge angle of vertical and its plane within
/// the distance threshold of `z` at the region's centroid. A ground plane
/// there would duplicate it.
fn has_floor(mesh: &TriangleMesh, analysis: &Analysis, merge_angle_degrees: f64, z: f64) -> bool {
    let vertical = merge_angle_degrees.to_radians().cos();
    let reach = analysis.segmentation.distance;
    analysis.structure.graph.node_weights().any(|r| {
        let n = r.plane.normal;
        if n[2].abs() < vertical || r.faces.is_empty() {
            return false;
        }
        let corners = r.faces.iter().flat_map(|f| mesh.corners(*f));
        let (count, sum) = corners.fold((0.0, [0.0; 2]), |(k, s), p| {
            (k + 1.0, [s[0] + p[0], s[1] + p[1]])
        });
        let centre = sum.map(|c| c / count);
        let height = -(n[0] * centre[0] + n[1] * centre[1] + r.plane.offset) / n[2];
        (height - z).abs() <= reach
    })
}
