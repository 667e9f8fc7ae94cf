//! CBC through coin_cbc: quiet, time-limited, deterministic.

use coin_cbc::{Model, Sense};

use super::{BinaryProgram, SelectionError, Solved, Solver};

/// The COIN-OR branch-and-cut solver (Debian's libcbc, single-threaded:
/// coin_cbc's default `singlethread-cbc` feature serialises calls, since
/// that build is not thread safe).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CbcSolver {
    /// Time limit in seconds.
    pub time_limit_seconds: f64,
}

impl Solver for CbcSolver {
    fn solve(&self, program: &BinaryProgram) -> Result<Solved, SelectionError> {
        self.solve_within(program, self.time_limit_seconds)
    }

    /// Solves within the smaller of `seconds` and the solver's own limit.
    fn solve_within(
        &self,
        program: &BinaryProgram,
        seconds: f64,
    ) -> Result<Solved, SelectionError> {
        let limit = seconds.min(self.time_limit_seconds);
        if limit <= 0.0 {
            return Err(self.time_out(program, limit));
        }
        let mut model = Model::default();
        let columns: Vec<_> = program
            .variables
            .iter()
            .map(|_| model.add_binary())
            .collect();
        for (c, &cost) in columns.iter().zip(&program.objective) {
            model.set_obj_coeff(*c, cost);
        }
        for &v in &program.fixed_to_zero {
            model.set_col_upper(columns[v], 0.0);
        }
        for constraint in &program.constraints {
            let row = model.add_row();
            for &(v, k) in &constraint.terms {
                model.set_weight(row, columns[v], k);
            }
            if constraint.lower.is_finite() {
                model.set_row_lower(row, constraint.lower);
            }
            if constraint.upper.is_finite() {
                model.set_row_upper(row, constraint.upper);
            }
        }
        model.set_obj_sense(Sense::Minimize);
        model.set_log_level(0);
        model.set_parameter("log", "0");
        model.set_parameter("slog", "0");
        model.set_parameter("threads", "1");
        model.set_parameter("randomSeed", "1");
        model.set_parameter("randomCbcSeed", "1");
        model.set_parameter("sec", &format!("{limit}"));
        // Primal heuristics and the Gomory, knapsack, flow cover, mixed
        // integer rounding and two-step MIR cuts cost more than they save on
        // these programs (clique and probing cuts stay). Measured
        // 2026-12-14 on 36 generator buildings and the 3 shared real
        // meshes: CBC's time 5.10 s → 1.56 s in all (easy3d-building
        // 116 → 46 ms, easy3d-house 3.3 → 0.79 s); small programs within a
        // few ms. Solutions stay proven optimal, up to CBC's tolerances
        // (equal energies, or 1e-7 apart where the default stopped early).
        for cut in [
            "heuristics",
            "gomory",
            "knapsack",
            "flow",
            "mixed",
            "twomir",
        ] {
            model.set_parameter(cut, "off");
        }
        let started = std::time::Instant::now();
        let solution = model.solve();
        let ran_out = started.elapsed().as_secs_f64() >= limit;
        let raw = solution.raw();
        let assignment: Vec<bool> = columns.iter().map(|c| solution.col(*c) > 0.5).collect();
        let bound = raw.best_possible_value() + program.constant;
        if raw.is_proven_optimal() {
            let value = program.value(&assignment);
            return Ok(Solved {
                assignment,
                optimal: true,
                bound: Some(value),
            });
        }
        // At the limit CBC may hand back a point that is no solution (its
        // status then shows no primal infeasibility): check it. Stopped
        // early in its presolve it may even call the relaxation infeasible
        // (seen with a limit of 1 µs on easy3d-building), which it never
        // is: all zeros is a solution. So a run that used its whole time is
        // a time-out, whatever the status says.
        if raw.is_seconds_limit_reached() || ran_out {
            if program.feasible(&assignment) {
                return Ok(Solved {
                    assignment,
                    optimal: false,
                    bound: bound.is_finite().then_some(bound),
                });
            }
            return Err(self.time_out(program, limit));
        }
        Err(SelectionError::Solver(format!(
            "status {:?}, secondary {:?}",
            raw.status(),
            raw.secondary_status()
        )))
    }
}

impl CbcSolver {
    fn time_out(&self, program: &BinaryProgram, seconds: f64) -> SelectionError {
        SelectionError::TimeOut {
            seconds,
            variables: program.variables.len(),
            constraints: program.constraints.len(),
        }
    }
}
