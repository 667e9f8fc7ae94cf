//! An exhaustive solver for tiny programs: the test oracle for CBC.

use super::{BinaryProgram, SelectionError, Solved, Solver, Variable};

/// Tries every assignment of the face variables; the edge-use and sharp
/// variables then take their cheapest feasible values. For at most 22 faces.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BruteForce;

impl Solver for BruteForce {
    fn solve(&self, program: &BinaryProgram) -> Result<Solved, SelectionError> {
        let faces: Vec<usize> = (0..program.variables.len())
            .filter(|&v| matches!(program.variables[v], Variable::Face(_)))
            .collect();
        if faces.len() > 22 {
            return Err(SelectionError::TooLarge(faces.len()));
        }
        let mut best: Option<(f64, Vec<bool>)> = None;
        for mask in 0u64..1 << faces.len() {
            let mut assignment = vec![false; program.variables.len()];
            for (bit, &v) in faces.iter().enumerate() {
                assignment[v] = mask >> bit & 1 == 1;
            }
            complete(program, &mut assignment);
            if program.feasible(&assignment) {
                let value = program.value(&assignment);
                if best.as_ref().is_none_or(|(b, _)| value < *b - 1e-12) {
                    best = Some((value, assignment));
                }
            }
        }
        best.map(|(value, assignment)| Solved {
            assignment,
            optimal: true,
            bound: Some(value),
        })
        .ok_or_else(|| SelectionError::Solver("no feasible assignment".into()))
    }
}

/// Sets each edge-use variable to half its fan's chosen faces (when that is
/// 0 or 1) and each sharp variable to 1 exactly when a pair forces it.
pub(super) fn complete(program: &BinaryProgram, assignment: &mut [bool]) {
    for c in &program.constraints {
        if let Some(&(used, -2.0)) = c.terms.last() {
            let chosen = c.terms[..c.terms.len() - 1]
                .iter()
                .filter(|(v, _)| assignment[*v])
                .count();
            assignment[used] = chosen == 2;
        }
    }
    for c in &program.constraints {
        if let [(i, _), (j, _), (sharp, -1.0)] = c.terms[..]
            && matches!(program.variables[sharp], Variable::Sharp(_))
            && assignment[i]
            && assignment[j]
        {
            assignment[sharp] = true;
        }
    }
}
