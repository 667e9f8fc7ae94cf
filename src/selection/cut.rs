//! The cell labelling's energy and its exact minimum, by one minimum s–t
//! cut (Boykov & Kolmogorov's construction for submodular pairwise
//! energies; petgraph's Dinic on integer capacities).
//!
//! Candidates from the partition ([`crate::candidates::partition`]) are facets between
//! two cells: `inner`, on the negative side of the facet's plane, and
//! `outer`. A labelling puts every cell inside or outside; the model is the
//! set of facets between an inside and an outside cell, so it is closed by
//! construction. Each facet costs `right` when its inner cell is inside and
//! its outer cell outside (the model's face points the way its plane
//! does), `wrong` the other way round, and nothing when both cells have the
//! same label. Cells touching the partition's box are outside. The energy
//! is submodular exactly when `right + wrong ≥ 0` for every facet, which
//! [`CutEnergy::new`] checks; then one minimum cut minimises it exactly.
//!
//! The capacities are the costs in integer quanta (the total in at most
//! 2^52 of them), so the flow is exact and the labelling is optimal for the
//! quantised energy; [`CutEnergy::value`] gives its f64 value, within one
//! quantum per facet of the minimum of the unquantised energy.

use petgraph::Graph;
use petgraph::algo::dinics;
use petgraph::graph::NodeIndex;
use petgraph::visit::EdgeRef;

/// Cells on this side of every facet of the box: outside.
pub const OUTSIDE: u32 = u32::MAX;

/// One facet's share of the energy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Term {
    /// The cell on the negative side of the facet's plane ([`OUTSIDE`] for none).
    pub inner: u32,
    /// The cell on its positive side ([`OUTSIDE`] for none).
    pub outer: u32,
    /// The cost when `inner` is inside and `outer` outside.
    pub right: f64,
    /// The cost when `outer` is inside and `inner` outside.
    pub wrong: f64,
}

/// A pairwise energy over the cells' labels, minimised by one cut.
#[derive(Clone, Debug)]
pub struct CutEnergy {
    cells: usize,
    fixed: Vec<bool>,
    terms: Vec<Term>,
}

/// A term breaks submodularity, or names a cell that does not exist.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CutEnergyError {
    /// `right + wrong < 0` (or not finite): no cut minimises such a term.
    #[error(
        "term {term} costs {right} one way and {wrong} the other: their sum must be finite and at least 0"
    )]
    NotSubmodular {
        /// The term's index.
        term: usize,
        /// Its `right` cost.
        right: f64,
        /// Its `wrong` cost.
        wrong: f64,
    },
    /// A term names a cell beyond the count.
    #[error("term {term} names cell {cell} of {cells}")]
    NoSuchCell {
        /// The term's index.
        term: usize,
        /// The cell named.
        cell: u32,
        /// How many cells there are.
        cells: usize,
    },
}

impl CutEnergy {
    /// The energy of `terms` over `cells` cells, those with `fixed` set
    /// outside.
    ///
    /// # Errors
    /// [`CutEnergyError`] for a term that is not submodular or names a
    /// cell that does not exist.
    pub fn new(cells: usize, fixed: Vec<bool>, terms: Vec<Term>) -> Result<Self, CutEnergyError> {
        for (k, t) in terms.iter().enumerate() {
            let finite = t.right.is_finite() && t.wrong.is_finite();
            if !finite || t.right + t.wrong < 0.0 {
                return Err(CutEnergyError::NotSubmodular {
                    term: k,
                    right: t.right,
                    wrong: t.wrong,
                });
            }
            for cell in [t.inner, t.outer] {
                if cell != OUTSIDE && cell as usize >= cells {
                    return Err(CutEnergyError::NoSuchCell {
                        term: k,
                        cell,
                        cells,
                    });
                }
            }
        }
        let mut fixed = fixed;
        fixed.resize(cells, false);
        Ok(CutEnergy {
            cells,
            fixed,
            terms,
        })
    }

    /// The number of cells.
    pub fn cells(&self) -> usize {
        self.cells
    }

    /// Whether cell `c` is outside by force.
    pub fn fixed(&self, c: u32) -> bool {
        c == OUTSIDE || self.fixed[c as usize]
    }

    /// The terms, one per facet.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// The energy of a labelling (`inside[c]` for each cell; fixed cells
    /// count as outside whatever it says).
    pub fn value(&self, inside: &[bool]) -> f64 {
        self.terms.iter().map(|t| self.term_value(t, inside)).sum()
    }

    /// One term's value under a labelling.
    pub fn term_value(&self, t: &Term, inside: &[bool]) -> f64 {
        let at = |c: u32| !self.fixed(c) && inside[c as usize];
        match (at(t.inner), at(t.outer)) {
            (true, false) => t.right,
            (false, true) => t.wrong,
            _ => 0.0,
        }
    }

    /// A labelling of least energy: the cells on the source's side of a
    /// minimum cut (the inside), fixed cells outside.
    pub fn minimum(&self) -> Vec<bool> {
        let quantum = self.quantum();
        let units = |x: f64| (x / quantum).round() as u64;
        let mut graph = Graph::<(), u64>::with_capacity(self.cells + 2, 4 * self.terms.len());
        let nodes: Vec<NodeIndex> = (0..self.cells + 2).map(|_| graph.add_node(())).collect();
        let (source, sink) = (nodes[self.cells], nodes[self.cells + 1]);
        // Fixed cells are the sink itself.
        let node = |c: u32| match self.fixed(c) {
            true => sink,
            false => nodes[c as usize],
        };
        let mut unary = vec![0i128; self.cells + 2];
        for t in &self.terms {
            let (i, o) = (node(t.inner), node(t.outer));
            if i == o {
                continue;
            }
            // E = s·[i ≠ o] + u·(x_i − x_o), with s = (right + wrong) / 2
            // and u = (right − wrong) / 2: a symmetric pair and two
            // unary terms (x = 1 inside, on the source's side).
            let s = units((t.right + t.wrong) / 2.0);
            if s > 0 {
                graph.add_edge(i, o, s);
                graph.add_edge(o, i, s);
            }
            let u = ((t.right - t.wrong) / 2.0 / quantum).round() as i128;
            unary[i.index()] += u;
            unary[o.index()] -= u;
        }
        for (c, &u) in unary.iter().enumerate().take(self.cells) {
            // u·x: a cost when inside (to the sink) for u > 0, a cost when
            // outside (from the source) for u < 0, up to a constant.
            match u.cmp(&0) {
                std::cmp::Ordering::Greater => {
                    graph.add_edge(nodes[c], sink, u as u64);
                }
                std::cmp::Ordering::Less => {
                    graph.add_edge(source, nodes[c], (-u) as u64);
                }
                std::cmp::Ordering::Equal => {}
            }
        }
        let (_, flows) = dinics(&graph, source, sink);
        let mut inside = reachable(&graph, &flows, source);
        inside.truncate(self.cells);
        for (c, x) in inside.iter_mut().enumerate() {
            *x &= !self.fixed[c];
        }
        inside
    }

    /// The unit costs are counted in: the largest total stays within 2^52.
    fn quantum(&self) -> f64 {
        let total: f64 = self
            .terms
            .iter()
            .map(|t| t.right.abs() + t.wrong.abs())
            .sum();
        if total > 0.0 {
            total / 2f64.powi(52)
        } else {
            1.0
        }
    }
}

/// The nodes reachable from `source` in the residual network.
fn reachable(graph: &Graph<(), u64>, flows: &[u64], source: NodeIndex) -> Vec<bool> {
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
            .filter(|e| flows[e.id().index()] > 0)
            .map(|e| e.source());
        let next: Vec<NodeIndex> = forward.chain(backward).collect();
        for m in next {
            if !seen[m.index()] {
                seen[m.index()] = true;
                stack.push(m);
            }
        }
    }
    seen
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::ChaCha8Rng;
    use rand_core::{Rng, SeedableRng};

    /// Every labelling's energy, the least of them.
    fn brute_force(energy: &CutEnergy) -> f64 {
        let free: Vec<usize> = (0..energy.cells())
            .filter(|&c| !energy.fixed(c as u32))
            .collect();
        (0u64..1 << free.len())
            .map(|mask| {
                let mut inside = vec![false; energy.cells()];
                for (bit, &c) in free.iter().enumerate() {
                    inside[c] = mask >> bit & 1 == 1;
                }
                energy.value(&inside)
            })
            .fold(f64::INFINITY, f64::min)
    }

    fn random_energy(rng: &mut ChaCha8Rng, cells: usize) -> CutEnergy {
        let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let fixed: Vec<bool> = (0..cells).map(|_| unit() < 0.2).collect();
        let terms = (0..3 * cells)
            .map(|_| {
                let pick = |x: f64| match (x * (cells + 1) as f64) as usize {
                    c if c >= cells => OUTSIDE,
                    c => c as u32,
                };
                let (inner, outer) = (pick(unit()), pick(unit()));
                let right = unit() * 2.0 - 1.0;
                let wrong = -right + unit();
                Term {
                    inner,
                    outer,
                    right,
                    wrong,
                }
            })
            .collect();
        CutEnergy::new(cells, fixed, terms).unwrap()
    }

    #[test]
    fn the_cut_is_the_least_energy_of_every_labelling() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for cells in [1, 2, 5, 9, 14] {
            for _ in 0..20 {
                let energy = random_energy(&mut rng, cells);
                let cut = energy.minimum();
                let best = brute_force(&energy);
                let tolerance = 1e-12 * (1.0 + energy.terms().len() as f64);
                assert!(
                    (energy.value(&cut) - best).abs() <= tolerance,
                    "{cells} cells: cut {} brute force {best}",
                    energy.value(&cut)
                );
                assert!((0..cells).all(|c| !(energy.fixed(c as u32) && cut[c])));
            }
        }
    }

    #[test]
    fn a_term_that_breaks_submodularity_is_refused() {
        let term = Term {
            inner: 0,
            outer: 1,
            right: -1.0,
            wrong: 0.5,
        };
        assert!(matches!(
            CutEnergy::new(2, vec![], vec![term]),
            Err(CutEnergyError::NotSubmodular { term: 0, .. })
        ));
        let beyond = Term {
            outer: 5,
            wrong: 1.0,
            ..term
        };
        assert!(matches!(
            CutEnergy::new(2, vec![], vec![beyond]),
            Err(CutEnergyError::NoSuchCell { cell: 5, .. })
        ));
    }

    #[test]
    fn a_supported_box_is_inside_and_a_reversed_one_outside() {
        // One cell, four facets to the outside, each supported facing out.
        let out = |right, wrong| Term {
            inner: 0,
            outer: OUTSIDE,
            right,
            wrong,
        };
        let energy = CutEnergy::new(1, vec![], vec![out(-1.0, 2.0); 4]).unwrap();
        assert_eq!(energy.minimum(), vec![true]);
        // The same facets facing in: the cell is better outside.
        let reversed = |right, wrong| Term {
            inner: OUTSIDE,
            outer: 0,
            right,
            wrong,
        };
        let energy = CutEnergy::new(1, vec![], vec![reversed(-1.0, 2.0); 4]).unwrap();
        assert_eq!(energy.minimum(), vec![false]);
    }
}
