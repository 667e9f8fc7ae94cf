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
///
/// The result does not depend on the order of the merges (a merged group's
/// box holds its parts' boxes, so an overlap once found stays), which lets
/// a round sweep the groups by their least x: a group meets only the
/// groups that start before it ends in x, and a group merged in this round
/// is not met again until the next (its merged box is). A round then costs
/// about `g log g` plus the x-overlapping pairs of unmerged groups.
/// Comparing and uniting every overlapping pair made a noisy mesh of
/// 20,000 one-triangle regions spend 3.3 s here (issue 34's budget
/// overrun; 0.05 s now).
pub(crate) fn group(
    boxes: &[[[f64; 3]; 2]],
    whole: [[f64; 3]; 2],
    margin: f64,
) -> Vec<(Vec<usize>, [[f64; 3]; 2])> {
    let mut sets = UnionFind::<usize>::new(boxes.len());
    loop {
        let groups = collect(&mut sets, boxes, whole, margin);
        let mut order: Vec<usize> = (0..groups.len()).collect();
        order.sort_by(|&a, &b| groups[a].1[0][0].total_cmp(&groups[b].1[0][0]));
        // next[k]: the first place at or after k in `order` whose group
        // was not merged in this round (path halving, as in union-find).
        let mut next: Vec<usize> = (0..=order.len()).collect();
        let alive = |next: &mut Vec<usize>, mut k: usize| {
            while next[k] != k {
                next[k] = next[next[k]];
                k = next[k];
            }
            k
        };
        let mut merged = false;
        for (a, &i) in order.iter().enumerate() {
            let end = groups[i].1[1][0];
            let mut k = alive(&mut next, a + 1);
            while k < order.len() && groups[order[k]].1[0][0] <= end {
                let j = order[k];
                if overlap_in_plan(&groups[i].1, &groups[j].1) {
                    sets.union(groups[i].0[0], groups[j].0[0]);
                    merged = true;
                    next[k] = k + 1;
                }
                k = alive(&mut next, k + 1);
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
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut group_of_root: std::collections::HashMap<usize, usize> = Default::default();
    for i in 0..boxes.len() {
        let root = sets.find(i);
        let g = *group_of_root.entry(root).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(i);
    }
    groups
        .into_iter()
        .map(|members| {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The grouping as it was: every pair of the round's groups compared.
    fn every_pair(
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

    #[test]
    fn the_sweep_groups_as_comparing_every_pair_does() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let whole = [[-1.0, -1.0, -1.0], [101.0, 101.0, 11.0]];
        for (count, size) in [(200, 0.5), (500, 2.0), (50, 20.0), (1000, 0.05)] {
            let boxes: Vec<[[f64; 3]; 2]> = (0..count)
                .map(|_| {
                    let [x, y] = [uniform(0.0, 100.0), uniform(0.0, 100.0)];
                    let [w, h] = [uniform(0.0, size), uniform(0.0, size)];
                    [[x, y, 0.0], [x + w, y + h, 10.0]]
                })
                .collect();
            assert_eq!(
                group(&boxes, whole, 0.01),
                every_pair(&boxes, whole, 0.01),
                "{count} boxes of {size}"
            );
        }
        // A row where each box overlaps only the next: one group.
        let row: Vec<[[f64; 3]; 2]> = (0..300)
            .rev()
            .map(|i| {
                [
                    [f64::from(i) / 3.0, 0.0, 0.0],
                    [f64::from(i) / 3.0 + 0.4, 1.0, 1.0],
                ]
            })
            .collect();
        let groups = group(&row, whole, 1e-6);
        assert_eq!(groups.len(), 1);
        assert_eq!(groups[0].0, (0..300).collect::<Vec<_>>());
    }
}
