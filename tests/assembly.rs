//! From true planes to a certified model: selection, merging, orientation
//! and exact triangulation on generator buildings.

use crate::common;

use common::{Planes, scaffold_input, triangles_by_plane};
use structura::assembly::assemble;
use structura::candidates::coverage::coverage;
use structura::candidates::scaffold::ScaffoldParams;
use structura::candidates::{Built, build_candidates};
use structura::certify::certificate::self_intersections;
use structura::exact::Rational;
use structura::mesh::{HygieneCounts, MeshReport};
use structura::selection::{BinaryProgram, CbcSolver, Normalisation, SelectionParams, select};
use structura::synth::{Kind, SynthParams, generate};

fn kinds() -> impl Iterator<Item = Kind> {
    Kind::ALL.into_iter()
}

/// Runs the exact stages on a kind's true planes; returns the report of the
/// triangulated result, its polygon count and the model's face count and volume.
fn run(kind: Kind, planes: Planes) -> (MeshReport, usize, usize, f64, usize) {
    run_with(kind, planes, SelectionParams::default())
}

fn run_with(
    kind: Kind,
    planes: Planes,
    params: SelectionParams,
) -> (MeshReport, usize, usize, f64, usize) {
    let house = generate(&SynthParams {
        kind,
        seed: 4,
        edge_length: 0.5,
        ..SynthParams::default()
    })
    .unwrap();
    let input = scaffold_input::<Rational>(&house.model, planes);
    let Built {
        scaffold,
        candidates,
        ..
    } = build_candidates(&input, &ScaffoldParams::default()).unwrap();
    let cover = coverage(&scaffold, &candidates, &triangles_by_plane(&house)).unwrap();
    let (min, max) = house.model.bounds();
    let e = [0, 1, 2].map(|i| max[i] - min[i]);
    let scale = Normalisation {
        input_faces: house.mesh.triangles.len(),
        model_area: 2.0 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]),
    };
    let program = BinaryProgram::new(&candidates, &cover, scale, &params);
    let selection = select(
        &program,
        &CbcSolver {
            time_limit_seconds: 30.0,
        },
    )
    .unwrap();
    let assembled = assemble(&scaffold, &candidates, &selection).unwrap();
    assert!(assembled.consistently_oriented, "{kind}");
    let crossings = self_intersections(&scaffold, &assembled);
    assert!(
        crossings.is_empty(),
        "{kind}: triangles {crossings:?} meet improperly"
    );
    let mesh = assembled.triangle_mesh(&scaffold);
    let report = MeshReport::new(&mesh, &HygieneCounts::default());
    let holes = assembled.polygons.iter().map(|p| p.holes.len()).sum();
    (
        report,
        assembled.polygons.len(),
        house.model.faces.len(),
        house.model.volume(),
        holes,
    )
}

#[test]
fn exact_true_planes_give_back_every_kind_as_a_closed_outward_solid() {
    for kind in kinds() {
        let (report, polygons, faces, volume, _) = run(kind, Planes::ThroughCorners);
        assert!(
            report.watertight && report.manifold && report.consistently_oriented,
            "{kind}: {report:?}"
        );
        assert_eq!(polygons, faces, "{kind}: one polygon per model face");
        let v = report.volume.unwrap();
        assert!(
            (v - volume).abs() < 1e-9 * volume,
            "{kind}: volume {v} vs {volume}"
        );
        let genus_zero = report.per_component.iter().all(|c| c.genus == Some(0));
        assert!(genus_zero, "{kind}");
    }
}

#[test]
fn fitted_planes_give_closed_outward_solids_of_the_true_volume() {
    for kind in kinds() {
        let (report, _, _, volume, _) = run(kind, Planes::Fitted);
        assert!(
            report.watertight && report.manifold && report.consistently_oriented,
            "{kind}: {report:?}"
        );
        let v = report.volume.unwrap();
        assert!(
            (v - volume).abs() < 1e-6 * volume,
            "{kind}: volume {v} vs {volume}"
        );
    }
}

#[test]
fn a_heavy_complexity_weight_drops_small_details_but_keeps_the_solid_closed() {
    // With complexity weighted heavily, the chimney's five small faces cost
    // more in sharp edges than they gain in fitting: the optimum drops them
    // (and may drop the dormer) and closes the roof under them; the solid
    // stays closed, within the details' few percent of the volume.
    let heavy = SelectionParams {
        lambda_fitting: 0.1,
        lambda_coverage: 0.1,
        lambda_complexity: 0.8,
        ..SelectionParams::default()
    };
    for planes in [Planes::ThroughCorners, Planes::Fitted] {
        let (report, polygons, faces, volume, _) = run_with(Kind::ChimneyDormer, planes, heavy);
        assert!(
            report.watertight && report.manifold && report.consistently_oriented,
            "{report:?}"
        );
        assert!(polygons < faces, "{polygons} polygons for {faces} faces");
        let v = report.volume.unwrap();
        assert!((v - volume).abs() < 0.03 * volume, "volume {v} vs {volume}");
    }
    // With the default weights every face is kept, and the slope the chimney
    // passes through keeps its hole.
    let (_, polygons, faces, _, holes) = run(Kind::ChimneyDormer, Planes::ThroughCorners);
    assert_eq!(polygons, faces);
    assert!(holes >= 1);
}

#[test]
fn the_certificate_catches_overlapping_triangles() {
    let house = generate(&SynthParams {
        kind: Kind::Gable,
        seed: 4,
        edge_length: 0.5,
        ..SynthParams::default()
    })
    .unwrap();
    let input = scaffold_input::<Rational>(&house.model, Planes::ThroughCorners);
    let Built {
        scaffold,
        candidates,
        ..
    } = build_candidates(&input, &ScaffoldParams::default()).unwrap();
    let cover = coverage(&scaffold, &candidates, &triangles_by_plane(&house)).unwrap();
    let scale = Normalisation {
        input_faces: house.mesh.triangles.len(),
        model_area: 1000.0,
    };
    let selection = select(
        &BinaryProgram::new(&candidates, &cover, scale, &SelectionParams::default()),
        &CbcSolver {
            time_limit_seconds: 30.0,
        },
    )
    .unwrap();
    let mut assembled = assemble(&scaffold, &candidates, &selection).unwrap();
    assert!(self_intersections(&scaffold, &assembled).is_empty());
    // Split a quadrilateral polygon along its other diagonal as well: the new
    // triangles overlap the old ones in their plane.
    let quad = assembled
        .polygons
        .iter()
        .position(|p| p.outer.len() == 4 && p.holes.is_empty())
        .unwrap();
    let [a, b, c, d] = [0, 1, 2, 3].map(|k| assembled.polygons[quad].outer[k]);
    assembled.triangles[quad].extend([[a, b, d], [b, c, d]]);
    assert!(!self_intersections(&scaffold, &assembled).is_empty());
}
