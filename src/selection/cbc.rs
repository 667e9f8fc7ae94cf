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
        let start = program.start.as_ref().filter(|s| program.feasible(s));
        if limit <= 0.0 {
            // No time at all: the start, if there is one, is the best found.
            return start
                .map(|s| Solved {
                    assignment: s.clone(),
                    optimal: false,
                    bound: None,
                })
                .ok_or_else(|| self.time_out(program, limit));
        }
        let scale = objective_scale(&program.objective)?;
        let mut model = Model::default();
        let columns: Vec<_> = program
            .variables
            .iter()
            .map(|_| model.add_binary())
            .collect();
        for (c, &cost) in columns.iter().zip(&program.objective) {
            model.set_obj_coeff(*c, cost / scale);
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
        // On the partition's programs (extent local), strong branching and
        // scaling cost more than they save: measured 2026-12-16 on the 36
        // generator buildings and easy3d-building and easy3d-house at
        // importance 0.01, 0.005 and 0.002, CBC's time 8.25 s → 4.96 s in
        // all, with the cut start as a cutoff (docs/benchmarks.md). CBC's
        // times on these programs vary by up to 2× with any change of
        // settings, so only the sum over all is compared.
        model.set_parameter("strong", "0");
        model.set_parameter("scaling", "off");
        // A feasible start is handed over as a cutoff (CBC looks only for
        // better solutions), not as a MIP start: Debian's Cbc 2.10.8 given
        // the start as its initial solution returned an assignment that
        // breaks a constraint, claimed better than the optimum (measured
        // 2026-12-16 on synth t-gable seed 3, where the start was optimal).
        if let Some(s) = start {
            let cutoff = (program.value(s) - program.constant) / scale + CUTOFF_MARGIN;
            model.set_parameter("cutoff", &format!("{cutoff:e}"));
        }
        let started = std::time::Instant::now();
        let solution = model.solve();
        let ran_out = started.elapsed().as_secs_f64() >= limit;
        let raw = solution.raw();
        let assignment: Vec<bool> = columns.iter().map(|c| solution.col(*c) > 0.5).collect();
        let bound = raw.best_possible_value() * scale + program.constant;
        let found = program.feasible(&assignment)
            && start.is_none_or(|s| program.value(&assignment) <= program.value(s));
        if raw.is_proven_optimal() && found {
            let value = program.value(&assignment);
            return Ok(Solved {
                assignment,
                optimal: true,
                bound: Some(value),
            });
        }
        // Nothing better than the start: the start is optimal.
        if let Some(s) = start
            && (raw.is_proven_infeasible() || raw.is_proven_optimal())
            && !ran_out
        {
            return Ok(Solved {
                assignment: s.clone(),
                optimal: true,
                bound: Some(program.value(s)),
            });
        }
        // At the limit CBC may hand back a point that is no solution (its
        // status then shows no primal infeasibility): check it. Stopped
        // early in its presolve it may even call the relaxation infeasible
        // (seen with a limit of 1 µs on easy3d-building), which it never
        // is: all zeros is a solution. So a run that used its whole time is
        // a time-out, whatever the status says.
        if raw.is_seconds_limit_reached() || ran_out {
            let best = if found {
                Some(assignment)
            } else {
                start.cloned()
            };
            return match best {
                Some(assignment) => Ok(Solved {
                    assignment,
                    optimal: false,
                    bound: bound.is_finite().then_some(bound),
                }),
                None => Err(self.time_out(program, limit)),
            };
        }
        Err(SelectionError::Solver(format!(
            "status {:?}, secondary {:?}",
            raw.status(),
            raw.secondary_status()
        )))
    }
}

/// The power of two that the objective is divided by before CBC sees it,
/// so that no coefficient exceeds 1 in magnitude: Clp aborts the process
/// on a coefficient of 1e25 or more (seen with an outlier vertex at
/// x = −1e30, whose enlarged box gives faces of 1e58 m²), and dividing by a
/// power of two changes no optimum. A coefficient that is not finite is a
/// bug upstream, refused here rather than handed to the solver.
fn objective_scale(objective: &[f64]) -> Result<f64, SelectionError> {
    if let Some(v) = objective.iter().position(|c| !c.is_finite()) {
        return Err(SelectionError::Solver(format!(
            "the objective coefficient of variable {v} is {}",
            objective[v]
        )));
    }
    let largest = objective.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    Ok(if largest > 1.0 {
        2f64.powi(largest.log2().ceil() as i32)
    } else {
        1.0
    })
}

/// How far above the start's objective the cutoff lies, so that a solution
/// as good as the start (up to CBC's tolerances) is still found.
const CUTOFF_MARGIN: f64 = 1e-7;

impl CbcSolver {
    fn time_out(&self, program: &BinaryProgram, seconds: f64) -> SelectionError {
        SelectionError::TimeOut {
            seconds,
            variables: program.variables.len(),
            constraints: program.constraints.len(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::objective_scale;

    #[test]
    fn the_objective_is_scaled_by_a_power_of_two_to_at_most_one() {
        assert_eq!(objective_scale(&[0.5, -0.25]).unwrap(), 1.0);
        let scale = objective_scale(&[6.8e26, -1.0, 1e-30]).unwrap();
        assert_eq!(scale.log2().fract(), 0.0);
        assert!(6.8e26 / scale <= 1.0 && 6.8e26 / scale > 0.5);
        assert!(objective_scale(&[1.0, f64::NAN]).is_err());
        assert!(objective_scale(&[f64::INFINITY]).is_err());
    }
}
