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
//! test oracle.

mod brute;
mod cbc;

use serde::{Deserialize, Serialize};

use crate::arrangement::{CandidateId, Candidates};
use crate::coverage::Coverage;

pub use brute::BruteForce;
pub use cbc::CbcSolver;

/// Weights of the three energies and the solver's limits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SelectionParams {
    /// λ_f, weight of data fitting (default 0.43, thesis §3.4).
    pub lambda_fitting: f64,
    /// λ_c, weight of coverage (default 0.27).
    pub lambda_coverage: f64,
    /// λ_m, weight of model complexity (default 0.30).
    pub lambda_complexity: f64,
    /// Time limit of the solver in seconds (default 60).
    pub time_limit_seconds: f64,
}

impl Default for SelectionParams {
    fn default() -> Self {
        Self {
            lambda_fitting: 0.43,
            lambda_coverage: 0.27,
            lambda_complexity: 0.30,
            time_limit_seconds: 60.0,
        }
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
}

impl BinaryProgram {
    /// The program of the design for these candidates and coverage.
    pub fn new(
        candidates: &Candidates,
        coverage: &[Coverage],
        scale: Normalisation,
        params: &SelectionParams,
    ) -> Self {
        let mut program = BinaryProgram {
            variables: Vec::new(),
            objective: Vec::new(),
            fixed_to_zero: Vec::new(),
            constraints: Vec::new(),
            constant: params.lambda_fitting,
        };
        let fitting = params.lambda_fitting / scale.input_faces.max(1) as f64;
        let covering = params.lambda_coverage / scale.model_area.max(f64::MIN_POSITIVE);
        for (f, (face, c)) in candidates.faces.iter().zip(coverage).enumerate() {
            let cost =
                -fitting * c.support as f64 + covering * (face.area - c.covered_area).max(0.0);
            program.push(Variable::Face(CandidateId(f as u32)), cost);
        }
        let sharp_cost = params.lambda_complexity / candidates.fans.len().max(1) as f64;
        for (e, fan) in candidates.fans.iter().enumerate() {
            program.add_edge(e as u32, fan, candidates, sharp_cost);
        }
        program.fixed_to_zero.sort_unstable();
        program.fixed_to_zero.dedup();
        program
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
}

/// A solver's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Solved {
    /// A value for every variable of the program.
    pub assignment: Vec<bool>,
    /// Whether the assignment is proven optimal (false when the time limit
    /// stopped the solver at the best feasible point it had found).
    pub optimal: bool,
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
    /// Whether the solver proved the selection optimal (false after a
    /// time-out that left a feasible but unproven selection).
    pub optimal: bool,
}

/// Solves the program and reads out the chosen faces.
///
/// # Errors
/// The solver's [`SelectionError`], [`SelectionError::Empty`] when nothing
/// is chosen, and [`SelectionError::Solver`] for an infeasible answer.
pub fn select(program: &BinaryProgram, solver: &dyn Solver) -> Result<Selection, SelectionError> {
    let Solved {
        assignment,
        optimal,
    } = solver.solve(program)?;
    if !program.feasible(&assignment) {
        return Err(SelectionError::Solver(
            "the assignment breaks a constraint".into(),
        ));
    }
    let faces: Vec<CandidateId> = program
        .variables
        .iter()
        .zip(&assignment)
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
        .zip(&assignment)
        .filter(|(v, x)| matches!(v, Variable::Sharp(_)) && **x)
        .count();
    Ok(Selection {
        faces,
        energy: program.value(&assignment),
        sharp_edges,
        optimal,
    })
}
