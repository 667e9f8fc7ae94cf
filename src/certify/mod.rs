//! Certification: what the model is, checked exactly, and what the file
//! written from it is, read back.
//!
//! [`certify`] triangulates the assembled model on the scaffold's exact
//! vertices and gives its [`Certificate`]: topology and validity of the
//! triangles, the sign of each component's exact volume, and the pairs of
//! triangles that meet other than along shared edges and vertices
//! ([`certificate`], decided exactly). [`written`] certifies a file as
//! written, after rounding, as its reader gets it.

pub mod certificate;
pub mod written;

use serde::Serialize;

use crate::assembly::Assembled;
use crate::candidates::scaffold::Scaffold;
use crate::exact::{Number, Rational, Sign, det3};
use crate::mesh::{HygieneCounts, MeshReport, Topology, TriangleMesh};
use certificate::self_intersections;

/// What the result is certified to be.
#[derive(Clone, Debug, Serialize)]
pub struct Certificate {
    /// Topology and validity of the triangulated result (watertight,
    /// 2-manifold, oriented, Euler characteristic and genus per component).
    pub report: MeshReport,
    /// Whether every component's exact volume is positive (faces point outwards).
    pub outward: bool,
    /// Pairs of triangles that meet other than along shared edges and vertices (none for a valid model).
    pub self_intersections: usize,
}

impl Certificate {
    /// What the certificate says, for messages: `watertight yes,
    /// 2-manifold yes, oriented yes, outward yes, 0 self-intersection(s)`.
    pub fn verdict(&self) -> String {
        let r = &self.report;
        let yes = |b: bool| if b { "yes" } else { "no" };
        format!(
            "watertight {}, 2-manifold {}, oriented {}, outward {}, {} self-intersection(s)",
            yes(r.watertight),
            yes(r.manifold),
            yes(r.consistently_oriented),
            yes(self.outward),
            self.self_intersections
        )
    }

    /// Whether the model is watertight, 2-manifold, consistently and
    /// outwardly oriented, and free of self-intersections.
    pub fn is_valid(&self) -> bool {
        self.report.watertight
            && self.report.manifold
            && self.report.consistently_oriented
            && self.outward
            && self.self_intersections == 0
    }
}

/// Whether every component of a mesh (faces joined through shared edges,
/// as its [`MeshReport`] counts them) is closed and oriented and encloses
/// a positive volume, the volume's sign decided exactly: six times the
/// signed volume about the origin, the sum of `p · (q × r)` over its
/// triangles `(p, q, r)`, in rationals. The report's f64 volume can have
/// the wrong sign, or none (a cube of 1e-110 underflows to 0).
/// `triangles` gives each triangle's exact corners, in the order of the
/// mesh `report` and `topology` describe.
pub fn outward_exactly<'a, N: Number + 'a>(
    triangles: impl IntoIterator<Item = [&'a [N; 3]; 3]>,
    topology: &Topology,
    report: &MeshReport,
) -> bool {
    if report.per_component.iter().any(|c| c.volume.is_none()) {
        return false;
    }
    let components = crate::mesh::face_components(topology);
    let mut six_volumes = vec![N::zero(); report.per_component.len()];
    for ([p, q, r], &c) in triangles.into_iter().zip(&components) {
        let term = det3([
            [&p[0], &p[1], &p[2]],
            [&q[0], &q[1], &q[2]],
            [&r[0], &r[1], &r[2]],
        ]);
        six_volumes[c as usize] = six_volumes[c as usize].add(&term);
    }
    six_volumes.iter().all(|v| v.sign() == Sign::Positive)
}

/// [`outward_exactly`] of a mesh whose f64 positions are taken as the
/// exact values they are (false when one is not a number).
fn mesh_outward_exactly(mesh: &TriangleMesh, topology: &Topology, report: &MeshReport) -> bool {
    let exact: Option<Vec<[Rational; 3]>> = mesh
        .positions
        .iter()
        .map(|p| {
            let [x, y, z] = p.map(Rational::from_f64);
            Some([x?, y?, z?])
        })
        .collect();
    exact.is_some_and(|e| {
        let corners = mesh.triangles.iter().map(|t| t.map(|v| &e[v.index()]));
        outward_exactly(corners, topology, report)
    })
}

/// The triangulated result and its certificate. Outward is decided on the
/// scaffold's exact corners ([`outward_exactly`]), not on their rounding.
pub fn certify(
    scaffold: &Scaffold<Rational>,
    assembled: &Assembled,
) -> (TriangleMesh, Certificate) {
    let mesh = assembled.triangle_mesh(scaffold);
    let topology = Topology::new(&mesh);
    let report = MeshReport::with_topology(&mesh, &topology, &HygieneCounts::default());
    // The mesh's triangles are the assembled ones, in the same order.
    let corners = assembled
        .triangles
        .iter()
        .flatten()
        .map(|t| t.map(|v| &scaffold.vertices[v.index()].point.coords));
    let outward = outward_exactly(corners, &topology, &report);
    let self_intersections = self_intersections(scaffold, assembled).len();
    (
        mesh,
        Certificate {
            report,
            outward,
            self_intersections,
        },
    )
}
