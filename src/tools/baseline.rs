//! Baselines to compare structura with at equal size: QEM edge collapse
//! (meshoptimizer's simplifier through the `meshopt` crate).
//!
//! meshoptimizer works on f32 positions; they are taken relative to the
//! mesh's lowest corner (so map coordinates keep their precision), and the
//! result reuses the input's own f64 vertices (edge collapse only removes
//! vertices and re-indexes triangles).

use crate::mesh::{TriangleMesh, VertexId};

/// The mesh simplified by QEM edge collapse towards `faces` triangles:
/// meshoptimizer stops above the target when no further collapse keeps the
/// topology (measured: 56 for a target of 48 on easy3d-building.off), and
/// never returns more than the input. Unused vertices are dropped.
pub fn qem(mesh: &TriangleMesh, faces: usize) -> TriangleMesh {
    let lowest = [0, 1, 2].map(|i| {
        mesh.positions
            .iter()
            .map(|p| p[i])
            .fold(f64::INFINITY, f64::min)
    });
    let local: Vec<[f32; 3]> = mesh
        .positions
        .iter()
        .map(|p| [0, 1, 2].map(|i| (p[i] - lowest[i]) as f32))
        .collect();
    let indices: Vec<u32> = mesh.triangles.iter().flat_map(|t| t.map(|v| v.0)).collect();
    let bytes = meshopt::typed_to_bytes(&local);
    let adapter = meshopt::VertexDataAdapter::new(bytes, std::mem::size_of::<[f32; 3]>(), 0)
        .expect("tightly packed f32 positions");
    let kept = meshopt::simplify(
        &indices,
        &adapter,
        faces.min(mesh.triangles.len()) * 3,
        f32::MAX,
        meshopt::SimplifyOptions::None,
        None,
    );
    compact(mesh, &kept)
}

fn compact(mesh: &TriangleMesh, indices: &[u32]) -> TriangleMesh {
    let mut remap = vec![u32::MAX; mesh.positions.len()];
    let mut positions = Vec::new();
    let mut index = |v: u32| {
        if remap[v as usize] == u32::MAX {
            remap[v as usize] = positions.len() as u32;
            positions.push(mesh.positions[v as usize]);
        }
        VertexId(remap[v as usize])
    };
    let triangles = indices
        .chunks_exact(3)
        .map(|t| [index(t[0]), index(t[1]), index(t[2])])
        .collect();
    TriangleMesh {
        positions,
        triangles,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::{Kind, SynthParams, generate};

    #[test]
    fn qem_reaches_the_target_size_and_keeps_a_box_a_box() {
        let house = generate(&SynthParams {
            kind: Kind::Box,
            seed: 1,
            ..SynthParams::default()
        })
        .unwrap();
        let simplified = qem(&house.mesh, 12);
        assert!(
            simplified.triangles.len() <= 12 && simplified.triangles.len() >= 10,
            "{}",
            simplified.triangles.len()
        );
        // Every kept vertex is an input vertex, bit for bit.
        assert!(
            simplified
                .positions
                .iter()
                .all(|p| house.mesh.positions.contains(p))
        );
        let d = crate::tools::metrics::distances(&house.mesh, &simplified, None, 1);
        assert!(d.hausdorff < 1e-3 * d.diagonal, "{d:?}");
    }
}
