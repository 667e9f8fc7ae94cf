//! Face selection: CBC against the brute-force oracle, the sharp-edge
//! constraints, and the true faces of generator buildings recovered from
//! their exact planes and dense meshes.

use crate::common;

use std::collections::BTreeSet;

use common::{Planes, scaffold_input, triangles_by_plane};

use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use structura::candidates::arrangement::{Candidates, arrange};
use structura::candidates::coverage::{Coverage, coverage};
use structura::candidates::scaffold::{
    Extent, Scaffold, ScaffoldInput, ScaffoldParams, build_scaffold,
};
use structura::exact::Rational;
use structura::selection::{
    Answer, BinaryProgram, BruteForce, CbcSolver, Constraint, Costs, Normalisation, SelectionError,
    SelectionMethod, SelectionParams, Solved, Solver, label_cells, select, select_start,
    select_within,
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
            .map(|i| structura::candidates::arrangement::CandidateId(i as u32))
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
    let (scaffold, candidates, _) = structura::candidates::partition::partition(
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
    // The labelling's selection is feasible, 2-manifold, and no better
    // than the optimum (which pinches).
    let costs = Costs::new(&candidates, &cover, scale, &SelectionParams::default());
    let labelling = label_cells(&candidates, &costs, &[]).unwrap();
    let start = program.assignment_of(&labelling.chosen);
    assert!(program.feasible(&start) && program.value(&start) >= pinched.energy - 1e-12);
    let mut started = program.clone();
    started.start = Some(start);
    let r = report(&select_start(&started).unwrap());
    assert!(
        r.watertight && r.manifold && r.non_manifold_vertices == 0,
        "{r:?}"
    );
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
fn the_labelling_of_a_clean_building_is_the_programs_optimum() {
    // Fitted planes face out of the building, as the cut assumes.
    for kind in [Kind::Box, Kind::Gable, Kind::Hip, Kind::LHip, Kind::TGable] {
        let house = generate(&SynthParams {
            kind,
            seed: 1,
            ..SynthParams::default()
        })
        .unwrap();
        let params = structura::pipeline::params::Params::default();
        let r = structura::pipeline::simplify::simplify(&house.mesh, &params).unwrap();
        let costs = Costs::new(
            &r.candidates,
            &r.coverage,
            normalisation(&house),
            &params.selection,
        );
        let program = BinaryProgram::of_costs(&r.candidates, &costs);
        let labelling = label_cells(&r.candidates, &costs, &[]).unwrap();
        let start = program.assignment_of(&labelling.chosen);
        assert!(program.feasible(&start), "{kind}");
        assert!((program.value(&start) - program.constant - labelling.energy).abs() < 1e-12);
        let optimum = select(&program, &CBC).unwrap().energy;
        assert!(
            (program.value(&start) - optimum).abs() < 1e-9,
            "{kind}: labelling {} optimum {optimum}",
            program.value(&start)
        );
    }
}

/// Every labelling of the free cells, the least energy.
fn least_labelling(energy: &structura::selection::cut::CutEnergy) -> f64 {
    // Cells of no facet (split in the partition) change nothing.
    let mut free: Vec<usize> = energy
        .terms()
        .iter()
        .flat_map(|t| [t.inner, t.outer])
        .filter(|&c| !energy.fixed(c))
        .map(|c| c as usize)
        .collect();
    free.sort_unstable();
    free.dedup();
    assert!((4..=20).contains(&free.len()), "{} free cells", free.len());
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

/// A block of 3 × 2 × 2 unit cubes, as exact planes, partitioned: 12
/// cells inside the box's border of cells.
fn cubes() -> (Scaffold<Rational>, Candidates) {
    let mut planes: Vec<([f64; 3], f64)> = Vec::new();
    for (axis, count) in [(0, 4), (1, 3), (2, 3)] {
        for k in 0..count {
            let mut n = [0.0; 3];
            n[axis] = 1.0;
            planes.push((n, -(k as f64)));
        }
    }
    let input = common::exact_input::<Rational>(&planes, &[], [[-0.5; 3], [3.5, 2.5, 2.5]]);
    let (scaffold, candidates, _) = structura::candidates::partition::partition(
        &input,
        &ScaffoldParams {
            extent: Extent::Local,
            ..ScaffoldParams::default()
        },
    )
    .unwrap();
    (scaffold, candidates)
}

#[test]
fn the_cut_is_the_least_energy_of_every_labelling_of_a_partition() {
    let (_, candidates) = cubes();
    let mut seed = 11u64;
    let mut unit = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..20 {
        let n = candidates.faces.len();
        let costs = Costs {
            fitting: (0..n).map(|_| -unit()).collect(),
            coverage: (0..n).map(|_| unit() * unit()).collect(),
            sharp: unit() * 0.1,
            constant: 0.43,
        };
        let energy = structura::selection::cell_energy(&candidates, &costs).unwrap();
        let cut = energy.minimum();
        let best = least_labelling(&energy);
        assert!(
            (energy.value(&cut) - best).abs() < 1e-12,
            "cut {} brute force {best}",
            energy.value(&cut)
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 24,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct("proptest-regressions/selection.txt"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn labellings_are_closed_and_2_manifold_whatever_the_energy(kind in 0usize..12, seed in 1u64..4, noise in prop::sample::select(vec![0.0, 0.05]), energies in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 64), sharp in 0.0..0.2f64) {
        let kind = Kind::ALL[kind];
        let house = generate(&SynthParams { kind, seed, noise, ..SynthParams::default() }).unwrap();
        let params = structura::pipeline::params::Params::default();
        let r = structura::pipeline::simplify::simplify(&house.mesh, &params).unwrap();
        // Made-up costs, drawn from the list in turn: cells inside and
        // outside in patches, which touch along edges and at vertices.
        let n = r.candidates.faces.len();
        let costs = Costs {
            fitting: (0..n).map(|f| -energies[(f * 13 + seed as usize) % 64].0).collect(),
            coverage: (0..n).map(|f| energies[(f * 7) % 64].1 * 0.6).collect(),
            sharp,
            constant: 0.43,
        };
        let labelling = label_cells(&r.candidates, &costs, &[]).unwrap();
        let mut program = BinaryProgram::of_costs(&r.candidates, &costs);
        let start = program.assignment_of(&labelling.chosen);
        prop_assert!(program.feasible(&start), "{kind} seed {seed}: the labelling breaks a constraint");
        program.start = Some(start);
        match select_start(&program) {
            Ok(selection) => {
                let assembled = structura::assembly::assemble(&r.scaffold, &r.candidates, &selection).unwrap();
                let mesh = assembled.triangle_mesh(&r.scaffold);
                let report = structura::mesh::MeshReport::new(&mesh, &structura::mesh::HygieneCounts::default());
                prop_assert!(report.watertight && report.manifold && report.non_manifold_vertices == 0 && report.consistently_oriented, "{kind} seed {seed}: {report:?}");
            }
            Err(SelectionError::Empty { .. }) => prop_assert!(labelling.chosen.iter().all(|&c| !c)),
            Err(e) => prop_assert!(false, "{kind} seed {seed}: {e}"),
        }
    }
}

/// A program too hard for its budget: the solver never answers in time.
struct NeverInTime;

impl Solver for NeverInTime {
    fn solve(&self, program: &BinaryProgram) -> Result<Solved, SelectionError> {
        Err(SelectionError::TimeOut {
            seconds: 0.0,
            variables: program.variables.len(),
            constraints: program.constraints.len(),
        })
    }
}

#[test]
fn a_program_out_of_time_gives_the_labellings_model_flagged() {
    let house = generate(&SynthParams {
        kind: Kind::TGable,
        seed: 2,
        noise: 0.05,
        ..SynthParams::default()
    })
    .unwrap();
    for method in [SelectionMethod::Program, SelectionMethod::Auto] {
        let mut params = structura::pipeline::params::Params::default();
        params.selection.method = method;
        // Auto runs the program on every part.
        params.selection.program_variables = usize::MAX;
        let r = structura::pipeline::simplify::simplify_with(
            &house.mesh,
            &params,
            &NeverInTime,
            &mut |_| {},
        )
        .unwrap();
        assert!(r.certificate.is_valid(), "{method}");
        assert_eq!(r.selection.answer, Answer::Cut, "{method}");
        assert!(
            r.selection.parts.iter().all(|p| p.stopped && !p.optimal),
            "{method}"
        );
        assert!(
            r.selection
                .parts
                .iter()
                .all(|p| p.program_energy.is_none() && p.cut_energy.is_some())
        );
        let cut = {
            params.selection.method = SelectionMethod::Cut;
            structura::pipeline::simplify::simplify(&house.mesh, &params).unwrap()
        };
        assert_eq!(cut.selection.faces, r.selection.faces, "{method}");
        assert!(
            cut.selection
                .parts
                .iter()
                .all(|p| !p.stopped && p.seconds == 0.0)
        );
    }
}

#[test]
fn auto_keeps_the_programs_answer_where_it_is_lower_and_the_cut_on_large_parts() {
    let house = generate(&SynthParams {
        kind: Kind::Pair,
        seed: 2,
        noise: 0.05,
        open_bottom: true,
        ..SynthParams::default()
    })
    .unwrap();
    let mut params = structura::pipeline::params::Params {
        importance: 0.002,
        ..Default::default()
    };
    // Parts of 871 and 2,345 variables: the program runs on the first.
    params.selection.program_variables = 1000;
    let auto = structura::pipeline::simplify::simplify(&house.mesh, &params).unwrap();
    params.selection.method = SelectionMethod::Program;
    let program = structura::pipeline::simplify::simplify(&house.mesh, &params).unwrap();
    assert!(program.selection.optimal);
    assert!(auto.selection.energy >= program.selection.energy - 1e-12);
    for (a, p) in auto.selection.parts.iter().zip(&program.selection.parts) {
        assert_eq!(a.variables, p.variables);
        let cut = a.cut_energy.unwrap();
        match a.variables <= params.selection.program_variables {
            // The program ran, and the kept answer is the lower.
            true => {
                let solved = a.program_energy.unwrap();
                assert!(a.optimal && (a.answer == Answer::Program) == (solved < cut));
                assert!((solved - p.program_energy.unwrap()).abs() < 1e-9);
            }
            false => assert!(a.answer == Answer::Cut && a.program_energy.is_none() && !a.stopped),
        }
    }
}
