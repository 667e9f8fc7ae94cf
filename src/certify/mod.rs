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
use crate::exact::Rational;
use crate::mesh::{HygieneCounts, MeshReport, TriangleMesh};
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

/// The triangulated result and its certificate.
pub fn certify(
    scaffold: &Scaffold<Rational>,
    assembled: &Assembled,
) -> (TriangleMesh, Certificate) {
    let mesh = assembled.triangle_mesh(scaffold);
    let report = MeshReport::new(&mesh, &HygieneCounts::default());
    let outward = report
        .per_component
        .iter()
        .all(|c| c.volume.is_some_and(|v| v > 0.0));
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
