//! Property tests over random synthetic buildings (needs `--features testing`).

use proptest::prelude::*;
use structura::mesh::{HygieneCounts, MeshReport};
use structura::synth::testing;

/// 32 cases, or `PROPTEST_CASES` when set (`with_cases` alone would ignore it).
fn config() -> ProptestConfig {
    match std::env::var("PROPTEST_CASES") {
        Ok(_) => ProptestConfig::default(),
        Err(_) => ProptestConfig::with_cases(32),
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn clean_buildings_are_closed_and_on_their_planes(s in testing::clean_building()) {
        let r = MeshReport::new(&s.mesh, &HygieneCounts::default());
        prop_assert!(r.watertight && r.manifold && r.consistently_oriented);
        let size = s.model.size();
        for (t, p) in s.mesh.triangles.iter().zip(&s.triangle_planes) {
            for v in t {
                let d = s.model.planes[p.index()].distance(s.mesh.positions[v.index()]);
                prop_assert!(d.abs() < 1e-9 * size, "{}", d);
            }
        }
        prop_assert!((r.surface_area - s.model.area()).abs() < 1e-9 * s.model.area());
    }

    #[test]
    fn perturbed_buildings_keep_their_truth_consistent(s in testing::building()) {
        prop_assert_eq!(s.triangle_planes.len(), s.mesh.triangles.len());
        let r = MeshReport::new(&s.mesh, &HygieneCounts::default());
        prop_assert!(r.manifold);
        prop_assert_eq!(r.watertight, !s.params.open_bottom);
    }
}
