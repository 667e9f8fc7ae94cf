//! A feasible starting assignment for the solver, from a minimum cut of the
//! partition's cells.
//!
//! Candidates from a partition ([`crate::partition`]) are facets between
//! two cells, the one on the negative side of the facet's plane (inside,
//! since supporting planes point out of the building) and the one on the
//! positive side. Every closed selection is the boundary of a set of
//! cells, so labelling cells inside or outside gives a closed selection.
//! The labelling here minimises, by one minimum s–t cut (Dinic's algorithm,
//! `petgraph`), a submodular stand-in for the program's energy: a facet the
//! data supports (negative cost) asks its inner cell to be inside and its
//! outer cell outside, each with its reward; a facet with a positive cost
//! costs that much when cut; cells touching the box's sides are outside.
//! Sharp edges are not counted. Where two inside cells touch only along an
//! edge (four facets of the boundary there), the cell round it whose flip
//! costs least changes side, until every edge has zero or two; the edge
//! and sharp variables are then set to match. A start changes no proven
//! optimum: it lets the solver prune, and it is the answer only when the
//! time runs out before the solver finds a better one.

use petgraph::Graph;
use petgraph::algo::dinics;
use petgraph::visit::EdgeRef;

use super::{BinaryProgram, Variable};
use crate::arrangement::Candidates;

/// Large enough to keep a boundary cell outside: more than all costs together.
fn infinite(program: &BinaryProgram) -> f64 {
    1.0 + program.objective.iter().map(|c| c.abs()).sum::<f64>()
}

/// The start for `program` from `candidates`' cells, or None when the
/// candidates come from no partition or the cut's boundary is not a
/// feasible assignment.
pub fn cut_start(program: &BinaryProgram, candidates: &Candidates) -> Option<Vec<bool>> {
    if candidates.cells.len() != candidates.faces.len() || candidates.cell_count == 0 {
        return None;
    }
    let cells = candidates.cell_count as usize;
    let mut graph = Graph::<(), f64>::with_capacity(cells + 2, 2 * program.variables.len());
    let nodes: Vec<_> = (0..cells + 2).map(|_| graph.add_node(())).collect();
    let (source, sink) = (nodes[cells], nodes[cells + 1]);
    let node = |c: u32| {
        if c == u32::MAX {
            sink
        } else {
            nodes[c as usize]
        }
    };
    for &c in &candidates.boundary_cells {
        graph.add_edge(node(c), sink, infinite(program));
    }
    for (v, variable) in program.variables.iter().enumerate() {
        let Variable::Face(f) = variable else {
            continue;
        };
        let [inner, outer] = candidates.cells[f.index()].map(node);
        let cost = program.objective[v];
        if cost < 0.0 {
            graph.add_edge(source, inner, -cost);
            graph.add_edge(outer, sink, -cost);
        } else if cost > 0.0 {
            graph.add_edge(inner, outer, cost);
            graph.add_edge(outer, inner, cost);
        }
    }
    let (_, flows) = dinics(&graph, source, sink);
    let mut inside = reachable(&graph, &flows, source);
    inside.truncate(cells);
    let faces: Vec<(usize, [u32; 2])> = program
        .variables
        .iter()
        .enumerate()
        .filter_map(|(v, x)| match x {
            Variable::Face(f) => Some((v, candidates.cells[f.index()])),
            _ => None,
        })
        .collect();
    let mut fixed = vec![false; cells];
    candidates
        .boundary_cells
        .iter()
        .for_each(|&c| fixed[c as usize] = true);
    repair(program, &faces, &mut inside, &fixed);
    let mut assignment = vec![false; program.variables.len()];
    for &(v, cells) in &faces {
        assignment[v] = separates(&inside, cells);
    }
    if program.fixed_to_zero.iter().any(|&v| assignment[v]) {
        return None;
    }
    super::brute::complete(program, &mut assignment);
    program.feasible(&assignment).then_some(assignment)
}

/// Whether a facet between these cells is on the boundary of the inside.
fn separates(inside: &[bool], [a, b]: [u32; 2]) -> bool {
    let at = |c: u32| c != u32::MAX && inside[c as usize];
    at(a) != at(b)
}

/// The most cells flipped while repairing a labelling.
const REPAIRS: usize = 256;

/// Flips cells until every edge has zero or two boundary facets: at an
/// edge with four (two inside cells touching only along it), the cell
/// round it whose flip costs least, by the facets' costs, changes side.
fn repair(
    program: &BinaryProgram,
    faces: &[(usize, [u32; 2])],
    inside: &mut [bool],
    fixed: &[bool],
) {
    let mut faces_of: Vec<Vec<(usize, [u32; 2])>> = vec![Vec::new(); inside.len()];
    let mut local = vec![usize::MAX; program.variables.len()];
    for (i, &(v, cells)) in faces.iter().enumerate() {
        local[v] = i;
        for c in cells.into_iter().filter(|&c| c != u32::MAX) {
            faces_of[c as usize].push((v, cells));
        }
    }
    for _ in 0..REPAIRS {
        let bad = program.constraints.iter().find(|c| {
            matches!(c.terms.last(), Some(&(_, -2.0)))
                && c.terms[..c.terms.len() - 1]
                    .iter()
                    .filter(|(v, _)| separates(inside, faces[local[*v]].1))
                    .count()
                    > 2
        });
        let Some(bad) = bad else { return };
        let round: Vec<u32> = bad.terms[..bad.terms.len() - 1]
            .iter()
            .flat_map(|(v, _)| faces[local[*v]].1)
            .filter(|&c| c != u32::MAX && !fixed[c as usize])
            .collect();
        let delta = |c: u32| -> f64 {
            faces_of[c as usize]
                .iter()
                .map(|&(v, cells)| {
                    let sign = if separates(inside, cells) { -1.0 } else { 1.0 };
                    sign * program.objective[v]
                })
                .sum()
        };
        let Some(best) = round
            .into_iter()
            .min_by(|&a, &b| delta(a).total_cmp(&delta(b)).then(a.cmp(&b)))
        else {
            return;
        };
        inside[best as usize] = !inside[best as usize];
    }
}

/// The nodes reachable from `source` in the residual network.
fn reachable(
    graph: &Graph<(), f64>,
    flows: &[f64],
    source: petgraph::graph::NodeIndex,
) -> Vec<bool> {
    let mut seen = vec![false; graph.node_count()];
    let mut stack = vec![source];
    seen[source.index()] = true;
    while let Some(n) = stack.pop() {
        let forward = graph
            .edges_directed(n, petgraph::Direction::Outgoing)
            .filter(|e| flows[e.id().index()] < *e.weight())
            .map(|e| e.target());
        let backward = graph
            .edges_directed(n, petgraph::Direction::Incoming)
            .filter(|e| flows[e.id().index()] > 0.0)
            .map(|e| e.source());
        let next: Vec<_> = forward.chain(backward).collect();
        for m in next {
            if !seen[m.index()] {
                seen[m.index()] = true;
                stack.push(m);
            }
        }
    }
    seen
}
