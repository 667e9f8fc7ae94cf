//! Axis-aligned boxes, `[min, max]`: the bounds of points, enlarged by a
//! margin, and grouped into buildings by overlap in plan.

use petgraph::unionfind::UnionFind;

/// The smallest and largest coordinates of `positions` (infinite when
/// there are none).
pub(crate) fn bounds(positions: impl IntoIterator<Item = [f64; 3]>) -> [[f64; 3]; 2] {
    let (mut min, mut max) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in positions {
        for i in 0..3 {
            min[i] = min[i].min(p[i]);
            max[i] = max[i].max(p[i]);
        }
    }
    [min, max]
}

/// The box enlarged on every side by the largest power of two not above
/// `margin × diagonal`. The pad depends on the box's size only, so the
/// enlarged box moves with the mesh: rounding the bounds to a grid anchored
/// at the origin instead (as before 2026-12-14) shifted the box against a
/// translated building by up to a grid step, which changed the candidates
/// and, measured on a generated l-gable moved by 6e5, the selected model.
pub(crate) fn enlarged_box([min, max]: [[f64; 3]; 2], margin: f64) -> [[f64; 3]; 2] {
    let diagonal = (0..3)
        .map(|i| (max[i] - min[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    let pad = f64::powi(2.0, (margin * diagonal).log2().floor() as i32);
    [min.map(|c| c - pad), max.map(|c| c + pad)]
}

/// Groups boxes whose enlarged boxes overlap in plan until no two groups'
/// boxes do; returns each group's members (in increasing order) and box,
/// groups ordered by their first member.
pub(crate) fn group(
    boxes: &[[[f64; 3]; 2]],
    whole: [[f64; 3]; 2],
    margin: f64,
) -> Vec<(Vec<usize>, [[f64; 3]; 2])> {
    let mut sets = UnionFind::<usize>::new(boxes.len());
    loop {
        let groups = collect(&mut sets, boxes, whole, margin);
        let mut merged = false;
        for i in 0..groups.len() {
            for j in i + 1..groups.len() {
                if overlap_in_plan(&groups[i].1, &groups[j].1) {
                    merged |= sets.union(groups[i].0[0], groups[j].0[0]);
                }
            }
        }
        if !merged {
            return groups;
        }
    }
}

fn collect(
    sets: &mut UnionFind<usize>,
    boxes: &[[[f64; 3]; 2]],
    whole: [[f64; 3]; 2],
    margin: f64,
) -> Vec<(Vec<usize>, [[f64; 3]; 2])> {
    let mut groups: Vec<(usize, Vec<usize>)> = Vec::new();
    for i in 0..boxes.len() {
        let root = sets.find(i);
        match groups.iter_mut().find(|(r, _)| *r == root) {
            Some(g) => g.1.push(i),
            None => groups.push((root, vec![i])),
        }
    }
    groups
        .into_iter()
        .map(|(_, members)| {
            let mut union = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
            for &i in &members {
                for a in 0..3 {
                    union[0][a] = union[0][a].min(boxes[i][0][a]);
                    union[1][a] = union[1][a].max(boxes[i][1][a]);
                }
            }
            let mut bounds = enlarged_box(union, margin);
            for a in 0..3 {
                bounds[0][a] = bounds[0][a].max(whole[0][a]);
                bounds[1][a] = bounds[1][a].min(whole[1][a]);
            }
            (bounds[0][2], bounds[1][2]) = (whole[0][2], whole[1][2]);
            (members, bounds)
        })
        .collect()
}

fn overlap_in_plan(a: &[[f64; 3]; 2], b: &[[f64; 3]; 2]) -> bool {
    (0..2).all(|i| a[0][i] <= b[1][i] && b[0][i] <= a[1][i])
}
