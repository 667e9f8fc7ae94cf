//! Coverage of candidate faces by their regions' triangles.

use crate::common;

use structura::candidates::arrangement::Candidates;
use structura::candidates::coverage::{CoverageError, coverage};
use structura::candidates::scaffold::{PlaneId, Scaffold};
use structura::exact::Rational;
use structura::mesh::Point3;

/// Candidates of the roof with a chimney (vertices mode: the chimney is an island of the roof).
fn roof_with_chimney() -> (Scaffold<Rational>, Candidates) {
    let (planes, adjacency) = common::roof_with_chimney();
    common::vertices_mode(&common::exact_input::<Rational>(
        &planes,
        &adjacency,
        [[0.0; 3], [10.0, 6.0, 4.0]],
    ))
}

/// A grid of `n × n` squares (two triangles each) over [x0, x1] × [y0, y1] at height z.
fn grid(n: usize, [x0, x1]: [f64; 2], [y0, y1]: [f64; 2], z: f64) -> Vec<[Point3; 3]> {
    let at = |i: usize, j: usize| {
        [
            x0 + (x1 - x0) * i as f64 / n as f64,
            y0 + (y1 - y0) * j as f64 / n as f64,
            z,
        ]
    };
    (0..n)
        .flat_map(|i| {
            (0..n).flat_map(move |j| {
                [
                    [at(i, j), at(i + 1, j), at(i + 1, j + 1)],
                    [at(i, j), at(i + 1, j + 1), at(i, j + 1)],
                ]
            })
        })
        .collect()
}

#[test]
fn a_holed_candidate_is_covered_except_its_hole() {
    let (scaffold, candidates) = roof_with_chimney();
    let mut triangles = vec![Vec::new(); scaffold.region_count()];
    // The roof region: two triangles over the whole roof, chimney footprint included.
    triangles[0] = grid(1, [0.0, 10.0], [0.0, 6.0], 3.0);
    let cover = coverage(&scaffold, &candidates, &triangles).unwrap();
    let roof: Vec<usize> = (0..candidates.faces.len())
        .filter(|&i| candidates.faces[i].plane == PlaneId(0))
        .collect();
    let holed = *roof
        .iter()
        .find(|&&i| !candidates.faces[i].holes.is_empty())
        .unwrap();
    let inner = *roof
        .iter()
        .find(|&&i| candidates.faces[i].holes.is_empty())
        .unwrap();
    assert!(
        (cover[holed].covered_area - 59.0).abs() < 1e-9,
        "{:?}",
        cover[holed]
    );
    assert!(
        (cover[inner].covered_area - 1.0).abs() < 1e-9,
        "{:?}",
        cover[inner]
    );
    // The centroids (10/3, 2) and (20/3, 4) both lie in the holed face.
    assert_eq!((cover[holed].support, cover[inner].support), (2, 0));
    // No other plane has triangles.
    assert!(
        (0..candidates.faces.len())
            .filter(|i| !roof.contains(i))
            .all(|i| cover[i].covered_area == 0.0 && cover[i].support == 0)
    );
}

#[test]
fn coverage_is_proportional_to_the_triangles_given() {
    let (scaffold, candidates) = roof_with_chimney();
    let mut triangles = vec![Vec::new(); scaffold.region_count()];
    // A dense grid over the left half of the roof only: x ∈ [0, 5].
    triangles[0] = grid(20, [0.0, 5.0], [0.0, 6.0], 3.0);
    let cover = coverage(&scaffold, &candidates, &triangles).unwrap();
    let holed = (0..candidates.faces.len())
        .find(|&i| candidates.faces[i].plane == PlaneId(0) && !candidates.faces[i].holes.is_empty())
        .unwrap();
    // Left half of the roof (30) minus the chimney's left part ([4, 5] × [2, 3]: 1).
    assert!(
        (cover[holed].covered_area - 29.0).abs() < 1e-9,
        "{:?}",
        cover[holed]
    );
    // 800 triangles; those whose centroid falls in the chimney square are not support.
    assert!(
        cover[holed].support < 800 && cover[holed].support > 750,
        "{:?}",
        cover[holed]
    );
}

#[test]
fn tilted_planes_report_true_areas() {
    // The gable house's south roof (area 10·√13) covered by its own two triangles.
    let (planes, adjacency) = common::gable_house_planes();
    let (scaffold, candidates) = common::vertices_mode(&common::exact_input::<Rational>(
        &planes,
        &adjacency,
        [[0.0; 3], [10.0, 6.0, 5.0]],
    ));
    let mut triangles = vec![Vec::new(); 7];
    let (a, b, c, d) = (
        [0.0, 0.0, 3.0],
        [10.0, 0.0, 3.0],
        [10.0, 3.0, 5.0],
        [0.0, 3.0, 5.0],
    );
    triangles[5] = vec![[a, b, c], [a, c, d]];
    let cover = coverage(&scaffold, &candidates, &triangles).unwrap();
    let south = candidates
        .faces
        .iter()
        .position(|f| f.plane == PlaneId(5))
        .unwrap();
    assert!(
        (cover[south].covered_area - 10.0 * 13f64.sqrt()).abs() < 1e-9,
        "{:?}",
        cover[south]
    );
    assert!((candidates.faces[south].area - cover[south].covered_area).abs() < 1e-9);
    assert_eq!(cover[south].support, 2);
    assert_eq!(
        coverage(&scaffold, &candidates, &triangles[..3]),
        Err(CoverageError {
            given: 3,
            regions: 7
        })
    );
}
