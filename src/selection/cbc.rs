//! CBC through coin_cbc: quiet, time-limited, deterministic.

use std::sync::mpsc;
use std::time::{Duration, Instant};

use coin_cbc::{Model, Sense};

use super::{BinaryProgram, Constraint, SelectionError, Solved, Solver};

/// The COIN-OR branch-and-cut solver (Debian's libcbc, single-threaded:
/// coin_cbc's default `singlethread-cbc` feature serialises calls, since
/// that build is not thread safe). Each solve runs on a thread of its
/// own and is waited for until its deadline at most, since CBC checks
/// its own time limit only between steps.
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
            return self.start_or_time_out(program, start, limit);
        }
        let deadline = Duration::try_from_secs_f64(limit)
            .ok()
            .and_then(|d| Instant::now().checked_add(d));
        let scale = objective_scale(&program.objective)?;
        let cutoff = start.map(|s| (program.value(s) - program.constant) / scale + CUTOFF_MARGIN);
        let run = Run {
            objective: program.objective.iter().map(|c| c / scale).collect(),
            fixed_to_zero: program.fixed_to_zero.clone(),
            constraints: program.constraints.clone(),
            cutoff,
        };
        let Some(answer) = run.within(deadline)? else {
            // CBC did not stop by the deadline (it checks its own limit
            // only now and then: overshoots of 0.15–0.87 s were measured
            // on a hostile input of 10,776 variables): the start is the
            // best found, and CBC finishes on its own thread.
            return self.start_or_time_out(program, start, limit);
        };
        let Answer {
            assignment,
            proven_optimal,
            proven_infeasible,
            seconds_limit_reached,
            ran_out,
            best_possible,
            status,
        } = answer;
        let bound = best_possible * scale + program.constant;
        let found = program.feasible(&assignment)
            && start.is_none_or(|s| program.value(&assignment) <= program.value(s));
        if proven_optimal && found {
            let value = program.value(&assignment);
            return Ok(Solved {
                assignment,
                optimal: true,
                bound: Some(value),
            });
        }
        // Nothing better than the start: the start is optimal.
        if let Some(s) = start
            && (proven_infeasible || proven_optimal)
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
        if seconds_limit_reached || ran_out {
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
        Err(SelectionError::Solver(status))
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

/// What CBC is handed, owned so that it can be solved on a thread of its own.
struct Run {
    /// The objective, divided by [`objective_scale`].
    objective: Vec<f64>,
    fixed_to_zero: Vec<usize>,
    constraints: Vec<Constraint>,
    /// Only solutions below it are looked for (a feasible start's value).
    cutoff: Option<f64>,
}

/// What CBC answered.
struct Answer {
    assignment: Vec<bool>,
    proven_optimal: bool,
    proven_infeasible: bool,
    seconds_limit_reached: bool,
    /// Whether the solve reached the deadline, whatever CBC's status says.
    ran_out: bool,
    /// CBC's lower bound on the scaled objective.
    best_possible: f64,
    /// CBC's status, for an error.
    status: String,
}

impl Run {
    /// Solves on a thread of its own and waits for it until `deadline`
    /// (for ever without one): None when CBC has not answered by then.
    /// CBC cannot be interrupted and checks its time limit only between
    /// steps, so waiting for it alone would let a run overshoot its
    /// budget; a thread left behind stops at CBC's own limit, which is
    /// the same deadline, and its answer is dropped. A process may end
    /// while it runs (the CLI does after a time-out): the COIN-OR
    /// libraries' static destructors are iostream initialisers and two
    /// of the CBC command reader's, which a solve in progress does not use.
    ///
    /// # Errors
    /// [`SelectionError::Solver`] when the thread cannot be started or
    /// ends without an answer.
    fn within(self, deadline: Option<Instant>) -> Result<Option<Answer>, SelectionError> {
        let (sender, receiver) = mpsc::channel();
        std::thread::Builder::new()
            .name("structura-cbc".into())
            .spawn(move || {
                // The receiver is gone when the caller stopped waiting.
                let _ = sender.send(self.solve(deadline));
            })
            .map_err(|e| SelectionError::Solver(format!("CBC's thread did not start: {e}")))?;
        let answer = match deadline {
            Some(d) => receiver.recv_timeout(d.saturating_duration_since(Instant::now())),
            None => receiver
                .recv()
                .map_err(|_| mpsc::RecvTimeoutError::Disconnected),
        };
        match answer {
            Ok(answer) => Ok(Some(answer)),
            Err(mpsc::RecvTimeoutError::Timeout) => Ok(None),
            Err(mpsc::RecvTimeoutError::Disconnected) => Err(SelectionError::Solver(
                "CBC's thread ended without an answer".into(),
            )),
        }
    }

    fn solve(self, deadline: Option<Instant>) -> Answer {
        let mut model = Model::default();
        let columns: Vec<_> = self.objective.iter().map(|_| model.add_binary()).collect();
        for (c, &cost) in columns.iter().zip(&self.objective) {
            model.set_obj_coeff(*c, cost);
        }
        for &v in &self.fixed_to_zero {
            model.set_col_upper(columns[v], 0.0);
        }
        for constraint in &self.constraints {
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
        // What is left of the time once the model is built.
        let left = deadline.map(|d| d.saturating_duration_since(Instant::now()).as_secs_f64());
        if let Some(left) = left {
            model.set_parameter("sec", &format!("{left}"));
        }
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
        if let Some(cutoff) = self.cutoff {
            model.set_parameter("cutoff", &format!("{cutoff:e}"));
        }
        let solution = model.solve();
        let ran_out = deadline.is_some_and(|d| Instant::now() >= d);
        let raw = solution.raw();
        Answer {
            assignment: columns.iter().map(|c| solution.col(*c) > 0.5).collect(),
            proven_optimal: raw.is_proven_optimal(),
            proven_infeasible: raw.is_proven_infeasible(),
            seconds_limit_reached: raw.is_seconds_limit_reached(),
            ran_out,
            best_possible: raw.best_possible_value(),
            status: format!(
                "status {:?}, secondary {:?}",
                raw.status(),
                raw.secondary_status()
            ),
        }
    }
}

/// How far above the start's objective the cutoff lies, so that a solution
/// as good as the start (up to CBC's tolerances) is still found.
const CUTOFF_MARGIN: f64 = 1e-7;

impl CbcSolver {
    /// Out of time: the start, if there is one, is the best found.
    fn start_or_time_out(
        &self,
        program: &BinaryProgram,
        start: Option<&Vec<bool>>,
        limit: f64,
    ) -> Result<Solved, SelectionError> {
        start
            .map(|s| Solved {
                assignment: s.clone(),
                optimal: false,
                bound: None,
            })
            .ok_or_else(|| self.time_out(program, limit))
    }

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
