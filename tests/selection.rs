//! Face selection: CBC against the brute-force oracle, the sharp-edge
//! constraints, and the true faces of generator buildings recovered from
//! their exact planes and dense meshes.

mod common;

use std::collections::BTreeSet;

use common::{Planes, scaffold_input, triangles_by_plane};

use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use structura::arrangement::{Candidates, arrange};
use structura::coverage::{Coverage, coverage};
use structura::exact::Rational;
use structura::scaffold::{Extent, Scaffold, ScaffoldInput, ScaffoldParams, build_scaffold};
use structura::selection::{
    BinaryProgram, BruteForce, CbcSolver, Constraint, Normalisation, SelectionError,
    SelectionParams, Solved, Solver, select, select_within,
};
use structura::synth::{Kind, SynthParams, Synthetic, generate};

const CBC: CbcSolver = CbcSolver {
    time_limit_seconds: 30.0,
};

/// A generator building, the scaffold input of its true planes and each plane's triangles.
type Building = (Synthetic, ScaffoldInput<Rational>, Vec<Vec<[[f64; 3]; 3]>>);

/// A generator building and the scaffold input of its true planes.
fn building(kind: Kind, planes: Planes) -> Building {
    let house = generate(&SynthParams {
        kind,
        seed: 2,
        edge_length: 0.5,
        ..SynthParams::default()
    })
    .unwrap();
    let input = scaffold_input(&house.model, planes);
    let triangles = triangles_by_plane(&house);
    (house, input, triangles)
}

fn normalisation(house: &Synthetic) -> Normalisation {
    let (min, max) = house.model.bounds();
    let e = [0, 1, 2].map(|i| max[i] - min[i]);
    Normalisation {
        input_faces: house.mesh.triangles.len(),
        model_area: 2.0 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]),
    }
}

fn stages(
    input: &ScaffoldInput<Rational>,
    triangles: &[Vec<[[f64; 3]; 3]>],
    extent: Extent,
) -> (Scaffold<Rational>, Candidates, Vec<Coverage>) {
    let scaffold = build_scaffold(
        input,
        &ScaffoldParams {
            extent,
            ..ScaffoldParams::default()
        },
    )
    .unwrap();
    let candidates = arrange(&scaffold);
    let cover = coverage(&scaffold, &candidates, triangles).unwrap();
    (scaffold, candidates, cover)
}

/// A building's candidates in box mode, their coverage and the binary
/// program with the default parameters.
fn default_program(
    kind: Kind,
    planes: Planes,
) -> (Synthetic, Candidates, Vec<Coverage>, BinaryProgram) {
    let (house, input, triangles) = building(kind, planes);
    let (_, candidates, cover) = stages(&input, &triangles, Extent::Box);
    let program = BinaryProgram::new(
        &candidates,
        &cover,
        normalisation(&house),
        &SelectionParams::default(),
    );
    (house, candidates, cover, program)
}

const KINDS: [Kind; 7] = [
    Kind::Gable,
    Kind::Hip,
    Kind::LHip,
    Kind::TGable,
    Kind::ChimneyDormer,
    Kind::Twin,
    Kind::Pair,
];

/// The chosen faces' total area is the model's.
fn assert_true_area(
    kind: Kind,
    house: &Synthetic,
    candidates: &Candidates,
    selection: &structura::selection::Selection,
) {
    let area: f64 = selection
        .faces
        .iter()
        .map(|f| candidates.faces[f.index()].area)
        .sum();
    let truth = house.model.area();
    assert!(
        (area - truth).abs() < 1e-6 * truth,
        "{kind}: {area} vs {truth}"
    );
}

#[test]
fn the_true_faces_of_generator_buildings_are_selected() {
    // Exact planes through the corners: the candidates tiling the model's
    // faces are exactly the fully covered ones, and exactly those are chosen.
    for kind in KINDS {
        let (house, candidates, cover, program) = default_program(kind, Planes::ThroughCorners);
        let selection = select(&program, &CBC).unwrap();
        // The fully covered candidates are exactly the ones tiling the model's faces.
        let covered: Vec<_> = (0..candidates.faces.len())
            .filter(|&i| cover[i].covered_area > 0.999 * candidates.faces[i].area)
            .map(|i| structura::arrangement::CandidateId(i as u32))
            .collect();
        assert_eq!(selection.faces, covered, "{kind}");
        assert_true_area(kind, &house, &candidates, &selection);
    }
}

/// Hands back a fixed answer, as a solver stopped by its time limit would.
struct Stopped(Vec<bool>);

impl Solver for Stopped {
    fn solve(&self, _: &BinaryProgram) -> Result<Solved, SelectionError> {
        Ok(Solved {
            assignment: self.0.clone(),
            optimal: false,
            bound: None,
        })
    }
}

#[test]
fn a_selection_says_whether_it_is_proven_optimal() {
    let (_, _, _, program) = default_program(Kind::Gable, Planes::ThroughCorners);
    let best = select(&program, &CBC).unwrap();
    assert!(best.optimal);
    let answer = CBC.solve(&program).unwrap().assignment;
    let stopped = select(&program, &Stopped(answer)).unwrap();
    assert_eq!((stopped.faces, stopped.optimal), (best.faces, false));
}

#[test]
fn fitted_planes_select_covered_faces_of_the_true_area() {
    // f64 fits: four-plane corners are only nearly concurrent and leave
    // slivers; the selection still covers the model's area with covered faces.
    for kind in KINDS {
        let (house, candidates, cover, program) = default_program(kind, Planes::Fitted);
        let selection = select(&program, &CBC).unwrap();
        for f in &selection.faces {
            let (face, c) = (&candidates.faces[f.index()], &cover[f.index()]);
            assert!(
                c.covered_area > 0.99 * face.area,
                "{kind}: a chosen face is {} covered",
                c.covered_area / face.area
            );
        }
        assert_true_area(kind, &house, &candidates, &selection);
    }
}

#[test]
fn sharp_edges_are_counted_so_complexity_acts() {
    // The cube in vertices mode: six squares, all chosen, twelve sharp edges.
    let (house, input, triangles) = building(Kind::Box, Planes::ThroughCorners);
    let (scaffold, candidates, cover) = stages(&input, &triangles, Extent::Vertices);
    assert_eq!(candidates.faces.len(), 6);
    let params = SelectionParams::default();
    let scale = normalisation(&house);
    let program = BinaryProgram::new(&candidates, &cover, scale, &params);
    let selection = select(&program, &CBC).unwrap();
    assert_eq!((selection.faces.len(), selection.sharp_edges), (6, 12));
    let support: usize = cover.iter().map(|c| c.support).sum();
    let uncovered: f64 = candidates
        .faces
        .iter()
        .zip(&cover)
        .map(|(f, c)| (f.area - c.covered_area).max(0.0))
        .sum();
    let expected = params.lambda_fitting * (1.0 - support as f64 / scale.input_faces as f64)
        + params.lambda_coverage * uncovered / scale.model_area
        + params.lambda_complexity * 12.0 / scaffold.edges.len() as f64;
    assert!(
        (selection.energy - expected).abs() < 1e-9,
        "{} vs {expected}",
        selection.energy
    );
    // With complexity alone, choosing nothing is best: there is no model.
    let only_complexity = SelectionParams {
        lambda_fitting: 0.0,
        lambda_coverage: 0.0,
        lambda_complexity: 1.0,
        ..params
    };
    let program = BinaryProgram::new(&candidates, &cover, scale, &only_complexity);
    assert_eq!(
        select(&program, &CBC),
        Err(SelectionError::Empty { candidates: 6 })
    );
}

#[test]
fn a_face_alone_on_an_edge_cannot_be_chosen() {
    // Box extent: candidates touching the box have box edges with fans of one.
    let (_, candidates, _, program) = default_program(Kind::Gable, Planes::Fitted);
    let lonely: BTreeSet<usize> = candidates
        .fans
        .iter()
        .filter(|f| f.len() == 1)
        .map(|f| f[0].index())
        .collect();
    assert!(!lonely.is_empty());
    assert!(lonely.iter().all(|v| program.fixed_to_zero.contains(v)));
    let selection = select(&program, &CBC).unwrap();
    assert!(selection.faces.iter().all(|f| !lonely.contains(&f.index())));
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 24,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct("proptest-regressions/selection.txt"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn cbc_finds_the_brute_force_optimum(supports in prop::collection::vec(0usize..200, 16), ratios in prop::collection::vec(0.0..1.0f64, 16), lambdas in [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64]) {
        // The hip house in vertices mode: 15 candidates, with made-up coverage.
        let (house, input, triangles) = building(Kind::Hip, Planes::ThroughCorners);
        let (_, candidates, _) = stages(&input, &triangles, Extent::Vertices);
        prop_assert_eq!(candidates.faces.len(), 15);
        let cover: Vec<Coverage> = candidates.faces.iter().enumerate().map(|(i, f)| Coverage { covered_area: ratios[i] * f.area, support: supports[i] }).collect();
        let params = SelectionParams { lambda_fitting: lambdas[0], lambda_coverage: lambdas[1], lambda_complexity: lambdas[2], ..SelectionParams::default() };
        let program = BinaryProgram::new(&candidates, &cover, normalisation(&house), &params);
        let cbc = CBC.solve(&program).unwrap();
        prop_assert!(cbc.optimal, "CBC proves its answer optimal without a time-out");
        let (cbc, brute) = (cbc.assignment, BruteForce.solve(&program).unwrap().assignment);
        prop_assert!(program.feasible(&cbc));
        prop_assert!((program.value(&cbc) - program.value(&brute)).abs() < 1e-7, "cbc {} vs brute {}", program.value(&cbc), program.value(&brute));
    }
}

/// Two programs side by side: `b`'s variables follow `a`'s, its constant dropped.
fn side_by_side(a: &BinaryProgram, b: &BinaryProgram) -> BinaryProgram {
    let n = a.variables.len();
    let mut both = a.clone();
    both.variables.extend(&b.variables);
    both.objective.extend(&b.objective);
    both.fixed_to_zero
        .extend(b.fixed_to_zero.iter().map(|v| v + n));
    both.constraints
        .extend(b.constraints.iter().map(|c| Constraint {
            terms: c.terms.iter().map(|&(v, k)| (v + n, k)).collect(),
            ..c.clone()
        }));
    both
}

/// The hip house in vertices mode (15 candidates) with made-up coverage.
fn made_up_program(supports: &[usize], ratios: &[f64]) -> BinaryProgram {
    let (house, input, triangles) = building(Kind::Hip, Planes::ThroughCorners);
    let (_, candidates, _) = stages(&input, &triangles, Extent::Vertices);
    let cover: Vec<Coverage> = candidates
        .faces
        .iter()
        .enumerate()
        .map(|(i, f)| Coverage {
            covered_area: ratios[i] * f.area,
            support: supports[i],
        })
        .collect();
    BinaryProgram::new(
        &candidates,
        &cover,
        normalisation(&house),
        &SelectionParams::default(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 12,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct("proptest-regressions/selection.txt"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn the_parts_optimum_is_the_whole_programs(supports in prop::collection::vec(0usize..400, 32), ratios in prop::collection::vec(0.0..1.0f64, 32)) {
        let (a, b) = (made_up_program(&supports[..16], &ratios[..16]), made_up_program(&supports[16..], &ratios[16..]));
        let both = side_by_side(&a, &b);
        let parts = both.parts();
        prop_assert_eq!(parts.len(), 2);
        prop_assert_eq!(parts[1].variables[0], a.variables.len());
        let brute = |p: &BinaryProgram| p.value(&BruteForce.solve(p).unwrap().assignment);
        let oracle = brute(&a) + brute(&b) - b.constant;
        let whole = CBC.solve(&both).unwrap();
        prop_assert!((both.value(&whole.assignment) - oracle).abs() < 1e-7);
        match select(&both, &CBC) {
            Ok(split) => {
                prop_assert!(split.optimal && split.parts.len() == 2);
                prop_assert!((split.energy - oracle).abs() < 1e-7, "split {} vs oracle {oracle}", split.energy);
            }
            Err(SelectionError::Empty { .. }) => prop_assert!((oracle - both.constant).abs() < 1e-12),
            Err(e) => prop_assert!(false, "{e}"),
        }
    }
}

/// Times out on programs of more than `.0` variables, solves the rest with CBC.
struct SmallOnly(usize);

impl Solver for SmallOnly {
    fn solve(&self, program: &BinaryProgram) -> Result<Solved, SelectionError> {
        if program.variables.len() > self.0 {
            return Err(SelectionError::TimeOut {
                seconds: 0.0,
                variables: program.variables.len(),
                constraints: program.constraints.len(),
            });
        }
        CBC.solve(program)
    }
}

#[test]
fn a_part_out_of_time_chooses_nothing_and_is_flagged() {
    let supports = [300; 16];
    let ratios = [1.0; 16];
    let small = made_up_program(&supports, &ratios);
    let large = default_program(Kind::Gable, Planes::ThroughCorners).3;
    let both = side_by_side(&large, &small);
    let selection = select(&both, &SmallOnly(small.variables.len())).unwrap();
    let [first, second] = &selection.parts[..] else {
        panic!("two parts: {:?}", selection.parts)
    };
    assert!(!first.solved && !first.optimal && first.faces == 0 && first.gap.is_none());
    assert!(second.solved && second.optimal && second.faces > 0);
    assert!(!selection.optimal);
    let alone = select(&small, &CBC).unwrap();
    let expected = alone.energy - small.constant + large.constant;
    assert!((selection.energy - expected).abs() < 1e-9);
    // When every part runs out, there is no model.
    assert!(matches!(
        select(&both, &SmallOnly(0)),
        Err(SelectionError::TimeOut { .. })
    ));
}

#[test]
fn a_deadline_already_passed_is_a_time_out() {
    let (_, candidates, _, program) = default_program(Kind::Gable, Planes::ThroughCorners);
    let past = std::time::Instant::now();
    let outcome = select_within(&program, Some(&candidates), &CBC, Some(past));
    assert!(
        matches!(outcome, Err(SelectionError::TimeOut { .. })),
        "{outcome:?}"
    );
}

#[test]
fn faces_that_pinch_at_a_vertex_are_cut_off() {
    // Two unit cubes meeting at the corner (1, 1, 1), every face of both
    // fully covered: the best edge-feasible choice is both cubes, which
    // pinch there; with the candidates given, a cut forbids that.
    let planes: Vec<([f64; 3], f64)> = (0..3)
        .flat_map(|axis| {
            (0..3).map(move |k| {
                let mut n = [0.0; 3];
                n[axis] = 1.0;
                (n, -(k as f64))
            })
        })
        .collect();
    let input = common::exact_input::<Rational>(&planes, &[], [[-0.5; 3], [2.5; 3]]);
    let (scaffold, candidates, _) = structura::partition::partition(
        &input,
        &ScaffoldParams {
            extent: Extent::Local,
            ..ScaffoldParams::default()
        },
    )
    .unwrap();
    let on_cube = |lo: f64, p: [f64; 3]| {
        let inside = p.iter().all(|c| (lo..=lo + 1.0).contains(c));
        inside && p.iter().any(|&c| c == lo || c == lo + 1.0)
    };
    let cover: Vec<Coverage> = candidates
        .faces
        .iter()
        .map(|f| {
            let n = f.outer.len() as f64;
            let mut c = [0.0; 3];
            for v in &f.outer {
                let p = scaffold.vertices[v.index()].point.to_f64();
                (0..3).for_each(|i| c[i] += p[i] / n);
            }
            match on_cube(0.0, c) || on_cube(1.0, c) {
                true => Coverage {
                    covered_area: f.area,
                    support: 50,
                },
                false => Coverage::default(),
            }
        })
        .collect();
    let scale = Normalisation {
        input_faces: 1000,
        model_area: 54.0,
    };
    let program = BinaryProgram::new(&candidates, &cover, scale, &SelectionParams::default());
    let report = |selection: &structura::selection::Selection| {
        let assembled = structura::assembly::assemble(&scaffold, &candidates, selection).unwrap();
        let mesh = assembled.triangle_mesh(&scaffold);
        structura::mesh::MeshReport::new(&mesh, &structura::mesh::HygieneCounts::default())
    };
    let pinched = select(&program, &CBC).unwrap();
    assert_eq!(pinched.faces.len(), 12);
    // These planes all face +x, +y or +z, so half the cube faces point in:
    // the cut's start is feasible but no better than the optimum.
    let start = structura::selection::cut_start(&program, &candidates).unwrap();
    assert!(program.feasible(&start) && program.value(&start) >= pinched.energy - 1e-12);
    assert_eq!(report(&pinched).non_manifold_vertices, 1);
    let cut = select_within(&program, Some(&candidates), &CBC, None).unwrap();
    assert!(cut.parts[0].pinch_cuts >= 1 && cut.optimal);
    let r = report(&cut);
    assert!(
        r.watertight && r.manifold && r.non_manifold_vertices == 0,
        "{r:?}"
    );
    assert!(cut.energy >= pinched.energy);
}

#[test]
fn the_cut_start_of_a_clean_building_is_its_optimum() {
    // Fitted planes face out of the building, as the start assumes.
    for kind in [Kind::Box, Kind::Gable, Kind::Hip, Kind::LHip, Kind::TGable] {
        let house = generate(&SynthParams {
            kind,
            seed: 1,
            ..SynthParams::default()
        })
        .unwrap();
        let params = structura::params::Params::default();
        let r = structura::simplify::simplify(&house.mesh, &params).unwrap();
        let program = BinaryProgram::new(
            &r.candidates,
            &r.coverage,
            normalisation(&house),
            &params.selection,
        );
        let start = structura::selection::cut_start(&program, &r.candidates).unwrap();
        assert!(program.feasible(&start), "{kind}");
        let optimum = select(&program, &CBC).unwrap().energy;
        assert!(
            (program.value(&start) - optimum).abs() < 1e-9,
            "{kind}: start {} optimum {optimum}",
            program.value(&start)
        );
    }
}
