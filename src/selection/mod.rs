//! Stage: face selection as a binary program (`../shared/DESIGN.md`,
//! "Selection model"; thesis §3.4, after PolyFit).
//!
//! Variables: `x_f` per candidate face, `y_e` per scaffold edge with a fan
//! of two or more faces (the edge is used), and `s_e` per such edge with two
//! fan faces on different planes (the edge is sharp). Constraints:
//! `Σ_{f ∈ N(e)} x_f = 2·y_e` (every edge of the result has zero or two
//! faces; a face alone on an edge is fixed to 0), `s_e ≥ x_i + x_j − 1` for
//! every pair of fan faces on different planes, and `s_e ≤ y_e`, so that the
//! complexity term really counts sharp edges (the original implementation
//! left `s_e` unconstrained, so λ_m had no effect). The objective is
//! `λ_f·E_f + λ_c·E_c + λ_m·E_m`:
//! - `E_f = 1 − Σ x_f · support_f / F` (data fitting; `F` = input faces),
//! - `E_c = Σ x_f · (area_f − covered_f) / area(M)` (coverage; `area(M)` =
//!   the surface area of the input's bounding box),
//! - `E_m = Σ s_e / |E|` (complexity; `|E|` = scaffold edges).
//!
//! The program is a plain [`BinaryProgram`] value solved by a [`Solver`]:
//! [`CbcSolver`] in production and [`BruteForce`] for tiny programs, as a
//! test oracle. [`select_within`] solves its independent parts
//! ([`BinaryProgram::parts`]) one by one under a shared deadline, cuts
//! off selections that pinch at a vertex, and reports each part
//! ([`PartOutcome`]).
//!
//! Candidates from the partition can also be selected without a solver:
//! [`label_cells`] labels the partition's cells inside or outside by one
//! minimum cut, repaired and improved into a 2-manifold boundary (the
//! [`labelling`] module), which is a closed selection the program accepts.
//! [`SelectionMethod`] says which answers: the labelling alone, the
//! program (started from the labelling), or both (the default: the
//! program where it finds a lower energy than the labelling within its
//! share of the time).

mod brute;
mod cbc;
pub mod cut;
pub mod labelling;

use serde::{Deserialize, Serialize};

use crate::candidates::arrangement::{CandidateId, Candidates};
use crate::candidates::coverage::Coverage;
use crate::geometry::{Check, OutOfRange, Range, first_out_of_range};

pub use brute::BruteForce;
pub use cbc::CbcSolver;
pub use labelling::{Labelling, LabellingFigures, cell_energy, label_cells};

/// Weights of the three energies, the method and the solver's limits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SelectionParams {
    /// λ_f, weight of data fitting (default 0.43, thesis §3.4).
    pub lambda_fitting: f64,
    /// λ_c, weight of coverage (default 0.27).
    pub lambda_coverage: f64,
    /// λ_m, weight of model complexity (default 0.30).
    pub lambda_complexity: f64,
    /// Wall-clock budget of the whole run (`simplify`), in seconds (default
    /// 60): stages check it as they go, and selection shares what is left
    /// among the program's independent parts. [`CbcSolver`] used on its
    /// own takes it as its limit per program.
    pub time_limit_seconds: f64,
    /// Which method selects the faces (default [`SelectionMethod::Auto`]).
    pub method: SelectionMethod,
    /// With [`SelectionMethod::Auto`], the largest independent part (in
    /// variables) the program is run on (default 500); larger parts keep
    /// the cell labelling's selection. CBC's time grows steeply with a
    /// part's size (up to a few tens of milliseconds below 800 variables,
    /// seconds above 3,000 on the shared meshes, docs/benchmarks.md), so
    /// the rule keeps selection no longer than the rest of a run; being a
    /// count, not a clock, it gives the same model on any machine and any
    /// number of threads.
    pub program_variables: usize,
}

impl Default for SelectionParams {
    fn default() -> Self {
        Self {
            lambda_fitting: 0.43,
            lambda_coverage: 0.27,
            lambda_complexity: 0.30,
            time_limit_seconds: 60.0,
            method: SelectionMethod::Auto,
            program_variables: 500,
        }
    }
}

impl SelectionParams {
    /// Checks the three weights (in [0, 1]) and the time limit (> 0 and
    /// finite).
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        first_out_of_range(self.checks())
    }

    /// Each checked field with its value and range.
    pub(crate) fn checks(&self) -> Vec<Check> {
        vec![
            (
                "selection.lambda_fitting",
                self.lambda_fitting,
                Range::Weight,
            ),
            (
                "selection.lambda_coverage",
                self.lambda_coverage,
                Range::Weight,
            ),
            (
                "selection.lambda_complexity",
                self.lambda_complexity,
                Range::Weight,
            ),
            (
                "selection.time_limit_seconds",
                self.time_limit_seconds,
                Range::Positive,
            ),
        ]
    }
}

/// How the faces are selected.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SelectionMethod {
    /// The cell labelling alone ([`label_cells`]): no solver, a closed,
    /// 2-manifold model in near-linear time. Needs the partition's
    /// candidates (`--extent local`).
    Cut,
    /// The binary program on each independent part, started from the
    /// labelling where there is one, within the whole run's budget.
    Program,
    /// The labelling, then the program on each part of at most
    /// [`SelectionParams::program_variables`] variables, kept where its
    /// energy is lower. Without the partition's cells, the program alone.
    #[default]
    Auto,
}

impl std::fmt::Display for SelectionMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SelectionMethod::Cut => "cut",
            SelectionMethod::Program => "program",
            SelectionMethod::Auto => "auto",
        })
    }
}

/// The normalisations of the energies, from the input mesh.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Normalisation {
    /// Number of input faces (`F` in `E_f`).
    pub input_faces: usize,
    /// Surface area of the input's bounding box (`area(M)` in `E_c`).
    pub model_area: f64,
}

/// Each candidate's share of the objective, as the program
/// ([`BinaryProgram::of_costs`]) and the cell labelling ([`label_cells`])
/// both read it.
#[derive(Clone, Debug, PartialEq)]
pub struct Costs {
    /// `−λ_f · support_f / F` per candidate (at most 0): data fitting.
    pub fitting: Vec<f64>,
    /// `λ_c · (area_f − covered_f) / area(M)` per candidate (at least 0): coverage.
    pub coverage: Vec<f64>,
    /// `λ_m / |E|`: the cost of one sharp edge.
    pub sharp: f64,
    /// `λ_f`: the constant of `E_f`.
    pub constant: f64,
}

impl Costs {
    /// The costs of the design (module documentation) for these candidates and coverage.
    pub fn new(
        candidates: &Candidates,
        coverage: &[Coverage],
        scale: Normalisation,
        params: &SelectionParams,
    ) -> Self {
        let fitting = params.lambda_fitting / scale.input_faces.max(1) as f64;
        let covering = params.lambda_coverage / scale.model_area.max(f64::MIN_POSITIVE);
        let (fit, cover) = candidates
            .faces
            .iter()
            .zip(coverage)
            .map(|(face, c)| {
                (
                    -fitting * c.support as f64,
                    covering * (face.area - c.covered_area).max(0.0),
                )
            })
            .unzip();
        Costs {
            fitting: fit,
            coverage: cover,
            sharp: params.lambda_complexity / candidates.fans.len().max(1) as f64,
            constant: params.lambda_fitting,
        }
    }
}

/// What a variable stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Variable {
    /// `x_f`: candidate `f` is chosen.
    Face(CandidateId),
    /// `y_e`: scaffold edge `e` is used by two chosen faces.
    EdgeUsed(u32),
    /// `s_e`: scaffold edge `e` is a sharp edge of the result.
    Sharp(u32),
}

/// A linear constraint `lower ≤ Σ coefficient · variable ≤ upper`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Constraint {
    /// `(variable index, coefficient)` pairs.
    pub terms: Vec<(usize, f64)>,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

/// A minimisation over binary variables.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BinaryProgram {
    /// What each variable stands for.
    pub variables: Vec<Variable>,
    /// Objective coefficient of each variable.
    pub objective: Vec<f64>,
    /// Variables fixed to 0 (faces alone on an edge).
    pub fixed_to_zero: Vec<usize>,
    /// The constraints.
    pub constraints: Vec<Constraint>,
    /// A constant added to the objective (the 1 of `E_f`, times λ_f).
    pub constant: f64,
    /// A feasible assignment the solver starts from (the cell labelling's,
    /// [`label_cells`] and [`BinaryProgram::assignment_of`]): the answer
    /// wherever the solver finds nothing better.
    pub start: Option<Vec<bool>>,
}

impl BinaryProgram {
    /// The program of the design for these candidates and coverage.
    pub fn new(
        candidates: &Candidates,
        coverage: &[Coverage],
        scale: Normalisation,
        params: &SelectionParams,
    ) -> Self {
        Self::of_costs(candidates, &Costs::new(candidates, coverage, scale, params))
    }

    /// The program of the design for these candidates and costs.
    pub fn of_costs(candidates: &Candidates, costs: &Costs) -> Self {
        let mut program = BinaryProgram {
            variables: Vec::new(),
            objective: Vec::new(),
            fixed_to_zero: Vec::new(),
            constraints: Vec::new(),
            constant: costs.constant,
            start: None,
        };
        for f in 0..candidates.faces.len() {
            let cost = costs.fitting[f] + costs.coverage[f];
            program.push(Variable::Face(CandidateId(f as u32)), cost);
        }
        for (e, fan) in candidates.fans.iter().enumerate() {
            program.add_edge(e as u32, fan, candidates, costs.sharp);
        }
        program.fixed_to_zero.sort_unstable();
        program.fixed_to_zero.dedup();
        program
    }

    /// The assignment that chooses exactly the candidates `chosen` (one
    /// flag per candidate), edge and sharp variables set to match.
    pub fn assignment_of(&self, chosen: &[bool]) -> Vec<bool> {
        let mut assignment: Vec<bool> = self
            .variables
            .iter()
            .map(|v| match v {
                Variable::Face(f) => chosen[f.index()],
                _ => false,
            })
            .collect();
        brute::complete(self, &mut assignment);
        assignment
    }

    fn push(&mut self, variable: Variable, cost: f64) -> usize {
        self.variables.push(variable);
        self.objective.push(cost);
        self.variables.len() - 1
    }

    fn add_edge(&mut self, e: u32, fan: &[CandidateId], candidates: &Candidates, sharp_cost: f64) {
        match fan {
            [] => {}
            [alone] => self.fixed_to_zero.push(alone.index()),
            _ => {
                let used = self.push(Variable::EdgeUsed(e), 0.0);
                let mut terms: Vec<(usize, f64)> = fan.iter().map(|f| (f.index(), 1.0)).collect();
                terms.push((used, -2.0));
                self.constraints.push(Constraint {
                    terms,
                    lower: 0.0,
                    upper: 0.0,
                });
                let plane = |f: &CandidateId| candidates.faces[f.index()].plane;
                let pairs: Vec<(usize, usize)> = fan
                    .iter()
                    .enumerate()
                    .flat_map(|(i, a)| {
                        fan[i + 1..]
                            .iter()
                            .filter(move |b| plane(a) != plane(b))
                            .map(move |b| (a.index(), b.index()))
                    })
                    .collect();
                if pairs.is_empty() {
                    return;
                }
                let sharp = self.push(Variable::Sharp(e), sharp_cost);
                for (i, j) in pairs {
                    // s ≥ x_i + x_j − 1, i.e. x_i + x_j − s ≤ 1.
                    self.constraints.push(Constraint {
                        terms: vec![(i, 1.0), (j, 1.0), (sharp, -1.0)],
                        lower: f64::NEG_INFINITY,
                        upper: 1.0,
                    });
                }
                self.constraints.push(Constraint {
                    terms: vec![(sharp, 1.0), (used, -1.0)],
                    lower: f64::NEG_INFINITY,
                    upper: 0.0,
                });
            }
        }
    }

    /// The program's independent parts: the connected components of the
    /// variables linked by constraints, in order of their first variable.
    /// Each part is a program of its own (its variables renumbered, the
    /// constant only in the first part), with the original index of each
    /// of its variables; variables fixed to zero and in no constraint belong
    /// to no part. The parts' optimal objectives add up to the whole's.
    pub fn parts(&self) -> Vec<ProgramPart> {
        let n = self.variables.len();
        let mut sets = petgraph::unionfind::UnionFind::<usize>::new(n);
        let mut constrained = vec![false; n];
        for c in &self.constraints {
            for w in c.terms.windows(2) {
                sets.union(w[0].0, w[1].0);
            }
            c.terms.iter().for_each(|(v, _)| constrained[*v] = true);
        }
        let mut fixed = vec![false; n];
        self.fixed_to_zero.iter().for_each(|&v| fixed[v] = true);
        let mut part_of = vec![usize::MAX; n];
        let mut parts: Vec<ProgramPart> = Vec::new();
        for v in 0..n {
            if fixed[v] && !constrained[v] {
                continue;
            }
            let root = sets.find(v);
            if part_of[root] == usize::MAX {
                part_of[root] = parts.len();
                parts.push(ProgramPart {
                    program: BinaryProgram {
                        variables: Vec::new(),
                        objective: Vec::new(),
                        fixed_to_zero: Vec::new(),
                        constraints: Vec::new(),
                        constant: if parts.is_empty() { self.constant } else { 0.0 },
                        start: self.start.as_ref().map(|_| Vec::new()),
                    },
                    variables: Vec::new(),
                });
            }
            let part = &mut parts[part_of[root]];
            if fixed[v] {
                part.program.fixed_to_zero.push(part.variables.len());
            }
            part.variables.push(v);
            if let (Some(start), Some(whole)) = (&mut part.program.start, &self.start) {
                start.push(whole[v]);
            }
            part.program.variables.push(self.variables[v]);
            part.program.objective.push(self.objective[v]);
        }
        let mut local = vec![0; n];
        for part in &parts {
            for (i, &v) in part.variables.iter().enumerate() {
                local[v] = i;
            }
        }
        for c in &self.constraints {
            let Some(&(first, _)) = c.terms.first() else {
                continue;
            };
            let part = &mut parts[part_of[sets.find(first)]];
            part.program.constraints.push(Constraint {
                terms: c.terms.iter().map(|&(v, k)| (local[v], k)).collect(),
                lower: c.lower,
                upper: c.upper,
            });
        }
        parts
    }

    /// The objective's value for an assignment (the constant included).
    pub fn value(&self, assignment: &[bool]) -> f64 {
        self.constant
            + self
                .objective
                .iter()
                .zip(assignment)
                .filter(|(_, x)| **x)
                .map(|(c, _)| c)
                .sum::<f64>()
    }

    /// Whether an assignment satisfies every constraint and fixing.
    pub fn feasible(&self, assignment: &[bool]) -> bool {
        self.fixed_to_zero.iter().all(|&v| !assignment[v])
            && self.constraints.iter().all(|c| {
                let sum: f64 = c
                    .terms
                    .iter()
                    .filter(|(v, _)| assignment[*v])
                    .map(|(_, k)| k)
                    .sum();
                sum >= c.lower - 1e-9 && sum <= c.upper + 1e-9
            })
    }
}

/// One independent part of a program ([`BinaryProgram::parts`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ProgramPart {
    /// The part as a program of its own.
    pub program: BinaryProgram,
    /// The index in the whole program of each of its variables.
    pub variables: Vec<usize>,
}

/// Why no model could be selected; each variant says what to do.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum SelectionError {
    /// The solver chose no face: the candidates do not close a surface
    /// the data supports. Try the `box` extent, or lower the importance threshold.
    #[error("no face was selected among {candidates} candidates")]
    Empty {
        /// Candidates offered.
        candidates: usize,
    },
    /// The time limit passed before any solution was found: raise it.
    #[error(
        "the solver found no solution within {seconds} s ({variables} variables, {constraints} constraints)"
    )]
    TimeOut {
        /// The limit.
        seconds: f64,
        /// Variables of the program.
        variables: usize,
        /// Constraints of the program.
        constraints: usize,
    },
    /// The solver failed or returned an infeasible assignment (a bug: report it).
    #[error("the solver failed: {0}")]
    Solver(String),
    /// The cell labelling was asked for, but the candidates come from no
    /// partition: use `--extent local`, or `--selection program`.
    #[error("the cut selection needs the partition's cells (extent local)")]
    NoStart,
    /// The brute-force oracle was given too many face variables.
    #[error("{0} face variables are too many for brute force (at most 22)")]
    TooLarge(usize),
}

/// Solves binary programs.
pub trait Solver {
    /// An optimal (or, after a time-out, the best found) feasible assignment.
    ///
    /// # Errors
    /// [`SelectionError`] when no feasible assignment was found.
    fn solve(&self, program: &BinaryProgram) -> Result<Solved, SelectionError>;

    /// As [`Solver::solve`], stopping after at most `seconds` of wall-clock
    /// time (the default ignores the limit: for solvers that always finish fast).
    ///
    /// # Errors
    /// As [`Solver::solve`].
    fn solve_within(
        &self,
        program: &BinaryProgram,
        seconds: f64,
    ) -> Result<Solved, SelectionError> {
        let _ = seconds;
        self.solve(program)
    }
}

/// A solver's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Solved {
    /// A value for every variable of the program.
    pub assignment: Vec<bool>,
    /// Whether the assignment is proven optimal (false when the time limit
    /// stopped the solver at the best feasible point it had found).
    pub optimal: bool,
    /// A lower bound on the optimal objective (the constant included) when
    /// the solver knows one; equal to the assignment's value when optimal.
    pub bound: Option<f64>,
}

/// Which method's answer a part (or a selection) keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Answer {
    /// The cell labelling's.
    Cut,
    /// The binary program's.
    Program,
    /// Some parts the labelling's, others the program's.
    Both,
    /// None: the part chose nothing (no start, and the solver found
    /// nothing in time).
    None,
}

impl std::fmt::Display for Answer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Answer::Cut => "the cut",
            Answer::Program => "the program",
            Answer::Both => "the cut and the program",
            Answer::None => "nothing",
        })
    }
}

/// How one independent part of the program was solved.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PartOutcome {
    /// Its variables.
    pub variables: usize,
    /// Its constraints (the cuts against pinched vertices included).
    pub constraints: usize,
    /// The faces it chose.
    pub faces: usize,
    /// Whose answer it kept.
    pub answer: Answer,
    /// The energy of the labelling's selection of the part (the
    /// program's objective; None without a labelling).
    pub cut_energy: Option<f64>,
    /// The energy of the program's answer (None when the program did not
    /// run or found nothing in time).
    pub program_energy: Option<f64>,
    /// Whether its selection is proven optimal.
    pub optimal: bool,
    /// Its objective minus the solver's lower bound (0 when optimal; None
    /// when the solver gave no bound, did not run, or found nothing in time).
    pub gap: Option<f64>,
    /// Whether it has a selection (false: it chose nothing).
    pub solved: bool,
    /// Whether the time limit stopped the program on it before it proved
    /// its answer optimal (the part then keeps the better of the start and
    /// the program's best).
    pub stopped: bool,
    /// Cuts added against vertices where the chosen faces pinched.
    pub pinch_cuts: usize,
    /// Wall-clock seconds the program spent on it (0 when it did not run).
    pub seconds: f64,
}

/// The chosen faces.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Selection {
    /// The chosen candidates, in increasing id.
    pub faces: Vec<CandidateId>,
    /// The objective's value.
    pub energy: f64,
    /// Sharp edges of the result.
    pub sharp_edges: usize,
    /// Whether every part's selection is proven optimal.
    pub optimal: bool,
    /// Whose answers it keeps.
    pub answer: Answer,
    /// The independent parts the program fell into, in order of their
    /// first variable, and how each was solved.
    pub parts: Vec<PartOutcome>,
}

/// Solves the program part by part ([`BinaryProgram::parts`]) without a
/// time budget and reads out the chosen faces.
///
/// # Errors
/// As [`select_within`].
pub fn select(program: &BinaryProgram, solver: &dyn Solver) -> Result<Selection, SelectionError> {
    select_within(program, None, solver, None)
}

/// Where and for how long the solver runs on a program's parts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolverLimits {
    /// When every part must be done (none: no limit).
    pub deadline: Option<std::time::Instant>,
    /// Parts of more variables that have a start keep it, unsolved (none: every part is solved).
    pub largest_part: Option<usize>,
}

/// The selection of the program's start alone (the cell labelling's),
/// part by part, without a solver.
///
/// # Errors
/// [`SelectionError::NoStart`] without a start, [`SelectionError::Empty`]
/// when it chooses nothing, [`SelectionError::Solver`] when it breaks a
/// constraint.
pub fn select_start(program: &BinaryProgram) -> Result<Selection, SelectionError> {
    let Some(start) = &program.start else {
        return Err(SelectionError::NoStart);
    };
    let outcomes = program
        .parts()
        .into_iter()
        .map(|part| start_of(part.program).1)
        .collect();
    read_out(program, start, outcomes)
}

/// The most rounds of cuts against pinched vertices per part.
const PINCH_ROUNDS: usize = 32;

/// Solves the program's independent parts one by one and reads out the
/// chosen faces. With `candidates`, a part whose chosen faces pinch at a
/// vertex (two fans of faces meeting only there, which the edge
/// constraints allow) gets a cut forbidding exactly that configuration
/// of faces round the vertex and is solved again (lazily, up to
/// 32 times), so the result is 2-manifold at vertices too.
/// With a `deadline`, each part gets the time left shared by the parts'
/// sizes (a part done early leaves its time to the rest). A part keeps
/// the program's start (the labelling's selection) unless the solver
/// finds a lower energy; a part without a start that finds nothing in
/// time chooses nothing and is flagged.
///
/// # Errors
/// The solver's [`SelectionError`] for a part (other than a time-out),
/// [`SelectionError::TimeOut`] when no part has a selection,
/// [`SelectionError::Empty`] when nothing is chosen, and
/// [`SelectionError::Solver`] for an infeasible answer.
pub fn select_within(
    program: &BinaryProgram,
    candidates: Option<&Candidates>,
    solver: &dyn Solver,
    deadline: Option<std::time::Instant>,
) -> Result<Selection, SelectionError> {
    let limits = SolverLimits {
        deadline,
        largest_part: None,
    };
    select_parts(program, candidates, solver, limits)
}

/// As [`select_within`], the solver running only on the parts that
/// `limits` allow: a part of more variables than
/// [`SolverLimits::largest_part`] keeps its start.
///
/// # Errors
/// As [`select_within`].
pub fn select_parts(
    program: &BinaryProgram,
    candidates: Option<&Candidates>,
    solver: &dyn Solver,
    limits: SolverLimits,
) -> Result<Selection, SelectionError> {
    let parts = program.parts();
    let solved = |p: &ProgramPart| {
        p.program.start.is_none()
            || limits
                .largest_part
                .is_none_or(|n| p.program.variables.len() <= n)
    };
    let mut assignment = vec![false; program.variables.len()];
    let mut outcomes = Vec::with_capacity(parts.len());
    let mut left: usize = parts
        .iter()
        .filter(|p| solved(p))
        .map(|p| p.program.variables.len())
        .sum();
    for part in parts {
        let (kept, outcome) = match solved(&part) {
            true => {
                let share = part.program.variables.len() as f64 / left.max(1) as f64;
                left -= part.program.variables.len();
                solve_part(part.program, candidates, solver, limits.deadline, share)?
            }
            false => start_of(part.program),
        };
        if let Some(kept) = kept {
            for (local, &global) in part.variables.iter().enumerate() {
                assignment[global] = kept[local];
            }
        }
        outcomes.push(outcome);
    }
    if !outcomes.is_empty() && outcomes.iter().all(|o| !o.solved) {
        return Err(SelectionError::TimeOut {
            seconds: outcomes.iter().map(|o| o.seconds).sum(),
            variables: program.variables.len(),
            constraints: program.constraints.len(),
        });
    }
    read_out(program, &assignment, outcomes)
}

/// A part that keeps its start, unsolved.
fn start_of(program: BinaryProgram) -> (Option<Vec<bool>>, PartOutcome) {
    let start = program.start.clone().filter(|s| program.feasible(s));
    let energy = start.as_ref().map(|s| program.value(s));
    let outcome = PartOutcome {
        variables: program.variables.len(),
        constraints: program.constraints.len(),
        faces: start.as_ref().map_or(0, |s| chosen_faces(&program, s)),
        answer: if start.is_some() {
            Answer::Cut
        } else {
            Answer::None
        },
        cut_energy: energy,
        program_energy: None,
        optimal: false,
        gap: None,
        solved: start.is_some(),
        stopped: false,
        pinch_cuts: 0,
        seconds: 0.0,
    };
    (start, outcome)
}

/// How many face variables an assignment sets.
fn chosen_faces(program: &BinaryProgram, assignment: &[bool]) -> usize {
    program
        .variables
        .iter()
        .zip(assignment)
        .filter(|(v, x)| matches!(v, Variable::Face(_)) && **x)
        .count()
}

/// One part: solved, its pinched vertices cut off and solved again; the
/// solver's answer or the start, whichever has the lower energy.
fn solve_part(
    mut program: BinaryProgram,
    candidates: Option<&Candidates>,
    solver: &dyn Solver,
    deadline: Option<std::time::Instant>,
    share: f64,
) -> Result<(Option<Vec<bool>>, PartOutcome), SelectionError> {
    let started = std::time::Instant::now();
    let seconds = deadline.map_or(f64::INFINITY, |d| {
        d.saturating_duration_since(started).as_secs_f64() * share
    });
    let start = program.start.clone().filter(|s| program.feasible(s));
    let mut cuts = 0;
    let mut solved: Option<Solved> = None;
    let mut stopped = false;
    for _ in 0..=PINCH_ROUNDS {
        let spent = started.elapsed().as_secs_f64();
        let attempt = match solver.solve_within(&program, (seconds - spent).max(0.0)) {
            Ok(s) => s,
            Err(SelectionError::TimeOut { .. }) => {
                stopped = true;
                break;
            }
            Err(e) => return Err(e),
        };
        stopped = !attempt.optimal;
        if !program.feasible(&attempt.assignment) {
            return Err(SelectionError::Solver(
                "the assignment breaks a constraint".into(),
            ));
        }
        let pinches =
            candidates.map_or_else(Vec::new, |c| pinch_cuts(&program, c, &attempt.assignment));
        if pinches.is_empty() {
            solved = Some(attempt);
            break;
        }
        cuts += pinches.len();
        program.constraints.extend(pinches);
    }
    let cut_energy = start.as_ref().map(|s| program.value(s));
    let program_energy = solved.as_ref().map(|s| program.value(&s.assignment));
    // The solver's answer when it is lower than the start's; on a tie the
    // start stays, proven optimal when the solver proved its answer.
    let program_wins = match (program_energy, cut_energy) {
        (Some(p), Some(c)) => p < c,
        (Some(_), None) => true,
        (None, _) => false,
    };
    let bound = solved.as_ref().and_then(|s| s.bound);
    let optimal = solved.as_ref().is_some_and(|s| s.optimal);
    let (kept, answer) = match (program_wins, solved, start) {
        (true, Some(s), _) => (Some(s.assignment), Answer::Program),
        (_, _, Some(start)) => (Some(start), Answer::Cut),
        _ => (None, Answer::None),
    };
    let value = kept.as_ref().map(|k| program.value(k));
    let outcome = PartOutcome {
        variables: program.variables.len(),
        constraints: program.constraints.len(),
        faces: kept.as_ref().map_or(0, |k| chosen_faces(&program, k)),
        answer,
        cut_energy,
        program_energy,
        optimal: optimal
            && value
                .zip(program_energy)
                .is_some_and(|(v, p)| v <= p + 1e-12 * p.abs().max(1.0)),
        gap: match (optimal, value, bound) {
            (true, Some(_), _) => Some(0.0),
            (false, Some(v), Some(b)) => Some((v - b).max(0.0)),
            _ => None,
        },
        solved: kept.is_some(),
        stopped,
        pinch_cuts: cuts,
        seconds: started.elapsed().as_secs_f64(),
    };
    Ok((kept, outcome))
}

/// For every vertex where the chosen faces of `assignment` form more than
/// one fan (edge-connected round the vertex), the cut `Σ_{chosen} x −
/// Σ_{others round it} x ≤ |chosen| − 1`, which forbids exactly that
/// configuration round the vertex and no other.
fn pinch_cuts(
    program: &BinaryProgram,
    candidates: &Candidates,
    assignment: &[bool],
) -> Vec<Constraint> {
    use std::collections::BTreeMap;
    let mut round: BTreeMap<crate::candidates::scaffold::PointId, Vec<(usize, CandidateId)>> =
        BTreeMap::new();
    for (v, variable) in program.variables.iter().enumerate() {
        if let Variable::Face(f) = variable {
            let face = &candidates.faces[f.index()];
            for ring in std::iter::once(&face.outer).chain(&face.holes) {
                for &p in ring {
                    round.entry(p).or_default().push((v, *f));
                }
            }
        }
    }
    let mut cuts = Vec::new();
    for (p, faces) in round {
        let chosen: Vec<(usize, CandidateId)> = faces
            .iter()
            .copied()
            .filter(|(v, _)| assignment[*v])
            .collect();
        if chosen.len() < 2 || fans_round(candidates, p, &chosen) < 2 {
            continue;
        }
        let mut terms: Vec<(usize, f64)> = faces
            .iter()
            .map(|(v, _)| (*v, if assignment[*v] { 1.0 } else { -1.0 }))
            .collect();
        terms.sort_by_key(|t| t.0);
        terms.dedup_by_key(|t| t.0);
        cuts.push(Constraint {
            terms,
            lower: f64::NEG_INFINITY,
            upper: chosen.len() as f64 - 1.0,
        });
    }
    cuts
}

/// How many edge-connected fans the faces `chosen` form round vertex `p`.
fn fans_round(
    candidates: &Candidates,
    p: crate::candidates::scaffold::PointId,
    chosen: &[(usize, CandidateId)],
) -> usize {
    let mut sets = petgraph::unionfind::UnionFind::<usize>::new(chosen.len());
    let mut by_neighbour: std::collections::BTreeMap<crate::candidates::scaffold::PointId, usize> =
        Default::default();
    for (i, (_, f)) in chosen.iter().enumerate() {
        let face = &candidates.faces[f.index()];
        for ring in std::iter::once(&face.outer).chain(&face.holes) {
            let n = ring.len();
            for k in 0..n {
                if ring[k] == p {
                    for w in [ring[(k + n - 1) % n], ring[(k + 1) % n]] {
                        match by_neighbour.get(&w) {
                            Some(&j) => {
                                sets.union(i, j);
                            }
                            None => {
                                by_neighbour.insert(w, i);
                            }
                        }
                    }
                }
            }
        }
    }
    (0..chosen.len()).filter(|&i| sets.find(i) == i).count()
}

/// The selection of a complete, feasible assignment.
fn read_out(
    program: &BinaryProgram,
    assignment: &[bool],
    parts: Vec<PartOutcome>,
) -> Result<Selection, SelectionError> {
    if !program.feasible(assignment) {
        return Err(SelectionError::Solver(
            "the assignment breaks a constraint".into(),
        ));
    }
    let faces: Vec<CandidateId> = program
        .variables
        .iter()
        .zip(assignment)
        .filter_map(|(v, &x)| match v {
            Variable::Face(f) if x => Some(*f),
            _ => None,
        })
        .collect();
    if faces.is_empty() {
        let candidates = program
            .variables
            .iter()
            .filter(|v| matches!(v, Variable::Face(_)))
            .count();
        return Err(SelectionError::Empty { candidates });
    }
    let sharp_edges = program
        .variables
        .iter()
        .zip(assignment)
        .filter(|(v, x)| matches!(v, Variable::Sharp(_)) && **x)
        .count();
    let cut = parts.iter().any(|p| p.answer == Answer::Cut);
    let solver = parts.iter().any(|p| p.answer == Answer::Program);
    Ok(Selection {
        faces,
        energy: program.value(assignment),
        sharp_edges,
        optimal: parts.iter().all(|p| p.optimal),
        answer: match (cut, solver) {
            (true, true) => Answer::Both,
            (true, false) => Answer::Cut,
            (false, true) => Answer::Program,
            (false, false) => Answer::None,
        },
        parts,
    })
}
