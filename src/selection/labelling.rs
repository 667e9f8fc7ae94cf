//! Selection by labelling the partition's cells inside or outside.
//!
//! Every closed selection of partition facets is the boundary of a set of
//! cells, so a labelling of the cells is a selection that closes by
//! construction. The labelling minimises the program's own energy
//! ([`Costs`]) in three steps:
//!
//! 1. **The cut.** [`CutEnergy`] over the cells: a candidate facet on the
//!    boundary costs its data fitting and coverage when it faces out (its
//!    inner cell inside, as the data on its plane faces), and its coverage
//!    *minus* its fitting when it faces in. One minimum cut minimises this
//!    exactly. The program counts a facet's support whichever way it faces;
//!    that term rewards separating two cells and is not submodular, so no
//!    cut minimises it, and the cut takes the side the data gives. Nor is
//!    the complexity term: on a 2-manifold boundary it is a sum over pairs
//!    of cells round each edge, with negative weights between the cells
//!    diagonally opposite where two planes cross; its submodular part alone
//!    (the other weights) charges a face for every edge where another plane
//!    crosses it, even where the boundary goes straight on, and measured
//!    farther from the input on three of four real cases (docs/benchmarks.md,
//!    "Selection by a minimum cut"), so the cut leaves complexity to step 3.
//!    Planes whose support says nothing of the side (the ground plane: its
//!    coverage is the whole mesh projected onto it) are tried both ways:
//!    the labelling runs once with them as they are and once reversed, and
//!    keeps the lower energy.
//! 2. **Repair.** Where the boundary is not 2-manifold (four or more
//!    boundary facets at an edge: two inside cells touching only along it;
//!    or two fans of boundary facets meeting only at a vertex), a cell round
//!    the spot changes side, the one whose change costs least, each cell at
//!    most once and then only from inside to outside, until no spot is
//!    left. This ends after at most two changes per cell.
//! 3. **Descent.** Cells, one at a time and in pairs across a facet, change
//!    side while that lowers the program's energy (support counted either
//!    way, sharp edges counted exactly) and keeps the boundary 2-manifold.
//!
//! The result is the boundary of a set of cells, closed and 2-manifold at
//! every edge and vertex: a selection the program accepts, found in
//! near-linear time, optimal for the cut's energy before steps 2 and 3.

use std::collections::BTreeSet;

use serde::Serialize;

use super::Costs;
use super::cut::{CutEnergy, OUTSIDE, Term};
use crate::candidates::arrangement::Candidates;
use crate::candidates::scaffold::PlaneId;

/// What the labelling did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LabellingFigures {
    /// Cells of the partition.
    pub cells: usize,
    /// Cells inside the model.
    pub inside_cells: usize,
    /// The cut's own energy at its minimum (of the start kept).
    pub cut_energy: f64,
    /// Whether the start kept had the two-sided planes reversed.
    pub reversed: bool,
    /// Cells that changed side to make the boundary 2-manifold.
    pub repairs: usize,
    /// Cells that changed side in the descent.
    pub descent_flips: usize,
}

/// Cells inside or outside, and the candidates between them.
#[derive(Clone, Debug, PartialEq)]
pub struct Labelling {
    /// For each cell, whether it is inside.
    pub inside: Vec<bool>,
    /// For each candidate, whether it lies between an inside and an
    /// outside cell (it is chosen).
    pub chosen: Vec<bool>,
    /// The program's energy of the chosen candidates, less the constant.
    pub energy: f64,
    /// What it took.
    pub figures: LabellingFigures,
}

/// The labelling of `candidates`' cells for these costs (see the module
/// documentation), `two_sided` being the planes whose support says
/// nothing of the side the solid is on; None when the candidates come
/// from no partition (no cells), or a cost is not finite.
pub fn label_cells(
    candidates: &Candidates,
    costs: &Costs,
    two_sided: &[PlaneId],
) -> Option<Labelling> {
    let surface = Surface::new(candidates, costs)?;
    let mut best = surface.labelling(false, two_sided)?;
    let reversed_matters = candidates
        .faces
        .iter()
        .any(|f| two_sided.contains(&f.plane));
    if reversed_matters
        && let Some(other) = surface.labelling(true, two_sided)
        && other.energy < best.energy
    {
        best = other;
    }
    Some(best)
}

/// The cut's energy over `candidates`' cells (step 1 of the module
/// documentation, no plane reversed), or None without cells (or with a
/// cost that is not finite).
pub fn cell_energy(candidates: &Candidates, costs: &Costs) -> Option<CutEnergy> {
    Surface::new(candidates, costs)?.cut_energy(false, &[])
}

/// The most rounds of the descent over all cells.
const ROUNDS: usize = 64;

/// A place where the boundary may fail to be 2-manifold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Spot {
    Edge(u32),
    Vertex(u32),
}

/// The cells, their facets, and the edges and vertices between them, with
/// a labelling.
#[derive(Clone)]
struct Surface<'a> {
    candidates: &'a Candidates,
    /// The program's cost of each candidate on the boundary.
    cost: Vec<f64>,
    /// Its data-fitting share (at most 0).
    fitting: Vec<f64>,
    /// The cost of a sharp edge.
    sharp: f64,
    fixed: Vec<bool>,
    /// The candidates of each cell.
    of_cell: Vec<Vec<u32>>,
    /// The edges (fans of two or more) of each candidate.
    edges_of: Vec<Vec<u32>>,
    /// Round each point: the candidates with it, and its two neighbours on each.
    round: Vec<Vec<(u32, [u32; 2])>>,
    inside: Vec<bool>,
    /// Energy changes smaller than this are no change.
    tiny: f64,
}

impl<'a> Surface<'a> {
    fn new(candidates: &'a Candidates, costs: &Costs) -> Option<Self> {
        let cells = candidates.cell_count as usize;
        if cells == 0 || candidates.cells.len() != candidates.faces.len() {
            return None;
        }
        let mut fixed = vec![false; cells];
        for &c in &candidates.boundary_cells {
            fixed[c as usize] = true;
        }
        let mut of_cell = vec![Vec::new(); cells];
        for (f, pair) in candidates.cells.iter().enumerate() {
            for &c in pair.iter().filter(|&&c| c != OUTSIDE) {
                of_cell[c as usize].push(f as u32);
            }
        }
        let mut edges_of = vec![Vec::new(); candidates.faces.len()];
        for (e, fan) in candidates.fans.iter().enumerate() {
            if fan.len() >= 2 {
                fan.iter().for_each(|f| edges_of[f.index()].push(e as u32));
            }
        }
        let cost: Vec<f64> = (0..candidates.faces.len())
            .map(|f| costs.fitting[f] + costs.coverage[f])
            .collect();
        let largest = cost.iter().fold(costs.sharp, |m, c| m.max(c.abs()));
        Some(Surface {
            candidates,
            cost,
            fitting: costs.fitting.clone(),
            sharp: costs.sharp,
            fixed,
            of_cell,
            edges_of,
            round: points_round(candidates),
            inside: vec![false; cells],
            tiny: largest * 1e-12,
        })
    }

    /// The three steps from the cut, with the `two_sided` planes
    /// `reversed` or not; None when a cost is not finite.
    fn labelling(&self, reversed: bool, two_sided: &[PlaneId]) -> Option<Labelling> {
        let energy = self.cut_energy(reversed, two_sided)?;
        let mut surface = self.clone();
        surface.inside = energy.minimum();
        let cut_energy = energy.value(&surface.inside);
        let repairs = surface.repair();
        let descent_flips = surface.descend();
        let chosen: Vec<bool> = (0..self.candidates.faces.len() as u32)
            .map(|f| surface.boundary(f))
            .collect();
        let sharp_edges = (0..self.candidates.fans.len() as u32)
            .filter(|&e| surface.is_sharp(e))
            .count();
        let energy = (0..chosen.len())
            .filter(|&f| chosen[f])
            .map(|f| self.cost[f])
            .sum::<f64>()
            + self.sharp * sharp_edges as f64;
        Some(Labelling {
            figures: LabellingFigures {
                cells: surface.inside.len(),
                inside_cells: surface.inside.iter().filter(|&&x| x).count(),
                cut_energy,
                reversed,
                repairs,
                descent_flips,
            },
            inside: surface.inside,
            chosen,
            energy,
        })
    }

    /// The cut's energy (step 1): each facet's cost facing out, its
    /// coverage less its fitting facing in; the `two_sided` planes'
    /// facets the other way round when `reversed`. None when a cost is not
    /// finite or a coverage negative (a bug upstream: the program refuses
    /// it too).
    fn cut_energy(&self, reversed: bool, two_sided: &[PlaneId]) -> Option<CutEnergy> {
        let faces = &self.candidates.faces;
        let terms = (0..faces.len())
            .map(|f| {
                let [mut inner, mut outer] = self.candidates.cells[f];
                if reversed && two_sided.contains(&faces[f].plane) {
                    std::mem::swap(&mut inner, &mut outer);
                }
                Term {
                    inner,
                    outer,
                    right: self.cost[f],
                    wrong: self.cost[f] - 2.0 * self.fitting[f],
                }
            })
            .collect();
        CutEnergy::new(self.inside.len(), self.fixed.clone(), terms).ok()
    }

    fn at(&self, c: u32) -> bool {
        c != OUTSIDE && self.inside[c as usize]
    }

    /// Whether candidate `f` lies between an inside and an outside cell.
    fn boundary(&self, f: u32) -> bool {
        let [a, b] = self.candidates.cells[f as usize];
        self.at(a) != self.at(b)
    }

    /// The boundary facets of edge `e`.
    fn on_edge(&self, e: u32) -> impl Iterator<Item = u32> + '_ {
        self.candidates.fans[e as usize]
            .iter()
            .map(|f| f.0)
            .filter(|&f| self.boundary(f))
    }

    /// Whether two boundary facets of different planes meet at edge `e`.
    fn is_sharp(&self, e: u32) -> bool {
        let faces = &self.candidates.faces;
        let mut planes = self.on_edge(e).map(|f| faces[f as usize].plane);
        planes
            .next()
            .is_some_and(|first| planes.any(|p| p != first))
    }

    fn bad(&self, spot: Spot) -> bool {
        match spot {
            Spot::Edge(e) => !matches!(self.on_edge(e).count(), 0 | 2),
            Spot::Vertex(p) => self.fans_round(p) > 1,
        }
    }

    /// How many edge-connected fans the boundary facets round point `p` form.
    fn fans_round(&self, p: u32) -> usize {
        let facets: Vec<[u32; 2]> = self.round[p as usize]
            .iter()
            .filter(|(f, _)| self.boundary(*f))
            .map(|(_, w)| *w)
            .collect();
        let mut sets = petgraph::unionfind::UnionFind::<usize>::new(facets.len());
        for i in 0..facets.len() {
            for j in i + 1..facets.len() {
                if facets[i].iter().any(|w| facets[j].contains(w)) {
                    sets.union(i, j);
                }
            }
        }
        (0..facets.len()).filter(|&i| sets.find(i) == i).count()
    }

    /// The edges and vertices that cell `c`'s side decides.
    fn spots_of(&self, c: u32) -> BTreeSet<Spot> {
        let mut spots = BTreeSet::new();
        for &f in &self.of_cell[c as usize] {
            spots.extend(self.edges_of[f as usize].iter().map(|&e| Spot::Edge(e)));
            let face = &self.candidates.faces[f as usize];
            for p in face.outer.iter().chain(face.holes.iter().flatten()) {
                spots.insert(Spot::Vertex(p.0));
            }
        }
        spots
    }

    /// The cells whose side decides `spot`, that may change.
    fn cells_round(&self, spot: Spot) -> Vec<u32> {
        let facets: Vec<u32> = match spot {
            Spot::Edge(e) => self.candidates.fans[e as usize]
                .iter()
                .map(|f| f.0)
                .collect(),
            Spot::Vertex(p) => self.round[p as usize].iter().map(|(f, _)| *f).collect(),
        };
        let mut cells: Vec<u32> = facets
            .iter()
            .flat_map(|&f| self.candidates.cells[f as usize])
            .filter(|&c| c != OUTSIDE && !self.fixed[c as usize])
            .collect();
        cells.sort_unstable();
        cells.dedup();
        cells
    }

    /// The change of the program's energy when every cell of `cells`
    /// changes side.
    fn delta(&mut self, cells: &[u32]) -> f64 {
        let mut facets: Vec<u32> = cells
            .iter()
            .flat_map(|&c| self.of_cell[c as usize].iter().copied())
            .collect();
        facets.sort_unstable();
        facets.dedup();
        let mut edges: Vec<u32> = facets
            .iter()
            .flat_map(|&f| self.edges_of[f as usize].iter().copied())
            .collect();
        edges.sort_unstable();
        edges.dedup();
        let energy = |s: &Self| -> f64 {
            let faces: f64 = facets
                .iter()
                .filter(|&&f| s.boundary(f))
                .map(|&f| s.cost[f as usize])
                .sum();
            faces + s.sharp * edges.iter().filter(|&&e| s.is_sharp(e)).count() as f64
        };
        let before = energy(self);
        self.flip_all(cells);
        let after = energy(self);
        self.flip_all(cells);
        after - before
    }

    fn flip_all(&mut self, cells: &[u32]) {
        for &c in cells {
            self.inside[c as usize] = !self.inside[c as usize];
        }
    }

    /// Makes the boundary 2-manifold (step 2 of the module documentation);
    /// returns the cells changed.
    fn repair(&mut self) -> usize {
        let mut queue: BTreeSet<Spot> = (0..self.candidates.fans.len() as u32)
            .map(Spot::Edge)
            .chain((0..self.round.len() as u32).map(Spot::Vertex))
            .filter(|&s| self.bad(s))
            .collect();
        let mut changed = vec![false; self.inside.len()];
        let mut flips = 0;
        while let Some(spot) = queue.pop_first() {
            if !self.bad(spot) {
                continue;
            }
            let round = self.cells_round(spot);
            let fresh: Vec<u32> = round
                .iter()
                .copied()
                .filter(|&c| !changed[c as usize])
                .collect();
            let choices = match fresh.is_empty() {
                false => fresh,
                true => round.into_iter().filter(|&c| self.at(c)).collect(),
            };
            let Some(best) = self.cheapest(&choices) else {
                continue;
            };
            self.flip_all(&[best]);
            changed[best as usize] = true;
            flips += 1;
            queue.extend(self.spots_of(best));
        }
        flips
    }

    /// The cell among `choices` whose change of side costs least (the
    /// first such, by id).
    fn cheapest(&mut self, choices: &[u32]) -> Option<u32> {
        let mut best: Option<(f64, u32)> = None;
        for &c in choices {
            let d = self.delta(&[c]);
            if best.is_none_or(|(b, _)| d < b) {
                best = Some((d, c));
            }
        }
        best.map(|(_, c)| c)
    }

    /// Changes the side of cells, one at a time and in pairs across a
    /// facet, while that lowers the energy and keeps the boundary
    /// 2-manifold (step 3); returns the cells changed. Each round tries
    /// the moves near the cells the round before changed (every move in
    /// the first), in increasing order.
    fn descend(&mut self) -> usize {
        let mut flips = 0;
        let mut near: BTreeSet<u32> = (0..self.inside.len() as u32)
            .filter(|&c| !self.fixed[c as usize])
            .collect();
        for _ in 0..ROUNDS {
            let mut changed = BTreeSet::new();
            for &c in &near {
                let mut moves = vec![vec![c]];
                for &f in &self.of_cell[c as usize] {
                    let [a, b] = self.candidates.cells[f as usize];
                    let other = if a == c { b } else { a };
                    let tried = other < c && near.contains(&other);
                    if other != OUTSIDE && other != c && !tried && !self.fixed[other as usize] {
                        moves.push(vec![c, other]);
                    }
                }
                for m in moves {
                    if self.try_move(&m) {
                        flips += m.len();
                        changed.extend(m);
                    }
                }
            }
            if changed.is_empty() {
                break;
            }
            near = changed
                .iter()
                .flat_map(|&c| self.neighbours(c))
                .chain(changed.iter().copied())
                .collect();
        }
        flips
    }

    /// Changes the side of `cells` when that lowers the energy and keeps
    /// the boundary 2-manifold.
    fn try_move(&mut self, cells: &[u32]) -> bool {
        if self.delta(cells) >= -self.tiny {
            return false;
        }
        self.flip_all(cells);
        let spots: BTreeSet<Spot> = cells.iter().flat_map(|&c| self.spots_of(c)).collect();
        if spots.into_iter().any(|s| self.bad(s)) {
            self.flip_all(cells);
            return false;
        }
        true
    }

    /// The cells that share a facet with cell `c`, and may change.
    fn neighbours(&self, c: u32) -> Vec<u32> {
        self.of_cell[c as usize]
            .iter()
            .flat_map(|&f| self.candidates.cells[f as usize])
            .filter(|&o| o != OUTSIDE && o != c && !self.fixed[o as usize])
            .collect()
    }
}

/// Round each point of the candidates: the candidates with it on a ring,
/// and its two neighbours on that ring.
fn points_round(candidates: &Candidates) -> Vec<Vec<(u32, [u32; 2])>> {
    let points = candidates
        .faces
        .iter()
        .flat_map(|f| f.outer.iter().chain(f.holes.iter().flatten()))
        .map(|p| p.index() + 1)
        .max()
        .unwrap_or(0);
    let mut round = vec![Vec::new(); points];
    for (f, face) in candidates.faces.iter().enumerate() {
        for ring in std::iter::once(&face.outer).chain(&face.holes) {
            let n = ring.len();
            for k in 0..n {
                let [before, after] = [ring[(k + n - 1) % n], ring[(k + 1) % n]];
                round[ring[k].index()].push((f as u32, [before.0, after.0]));
            }
        }
    }
    round
}
