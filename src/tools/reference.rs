//! Reference results: the exact scaffold, the candidate faces, the chosen
//! faces and the output of one input, as a line-oriented text document
//! (the format is specified in `docs/reference.md`).
//!
//! Everything in the document is exact or a count: plane coefficients are
//! integers, vertex coordinates reduced rationals (`p/q`, as
//! [`Number`]'s `Display` writes them), faces lists of vertex indices. Both
//! exact backends therefore give the same text, and any other
//! implementation that starts from the same planes can be compared with it
//! line by line. `fixtures/reference/` holds the documents of the project's
//! reference inputs; `tests/reference.rs` recomputes them.

use std::fmt::Write;

use crate::analysis::structure::analyse;
use crate::candidates::arrangement::Candidates;
use crate::candidates::build_candidates;
use crate::candidates::scaffold::{PlaneKind, PointId, Scaffold, ScaffoldInput};
use crate::exact::{ExactPlane, Number};
use crate::mesh::TriangleMesh;
use crate::pipeline::params::Params;
use crate::pipeline::simplify::{Simplified, scaffold_input, simplify};

/// The first line of every document: the format and its version.
pub const FORMAT: &str = "structura-reference 1";

/// The same scaffold input in another exact backend (coefficients are
/// converted through their exact decimal text).
///
/// # Panics
/// Never for planes made by the kernel: their coefficients are integers both backends parse.
pub fn convert_input<M: Number, N: Number>(input: &ScaffoldInput<M>) -> ScaffoldInput<N> {
    let convert = |p: &ExactPlane<M>| {
        let c = p
            .coefficients()
            .clone()
            .map(|x| N::parse(&x.to_string()).expect("exact decimal text parses"));
        ExactPlane::from_coefficients(c).expect("a kernel plane has a non-zero normal")
    };
    ScaffoldInput {
        planes: input.planes.iter().map(convert).collect(),
        adjacency: input.adjacency.clone(),
        bounding_box: input.bounding_box,
        zones: input.zones.clone(),
    }
}

/// The reference document of `mesh` under `params`: `source` (one line,
/// saying where the mesh comes from), the input counts, then the scaffold
/// and candidates computed with backend `N`, then the selection and output
/// of [`simplify`] (or its error).
///
/// # Errors
/// A stage error before the scaffold (bad parameters, no important region,
/// a non-finite plane). Errors of later stages are part of the document.
pub fn document<N: Number>(
    source: &str,
    mesh: &TriangleMesh,
    params: &Params,
) -> Result<String, crate::Error> {
    let analysis = analyse(mesh, &params.analysis())?;
    let (input, support) = scaffold_input(mesh, &analysis, params)?;
    let ground = support.ground.is_some();
    let input: ScaffoldInput<N> = convert_input(&input);
    let built = build_candidates(&input, &params.scaffold)?;
    let (scaffold, candidates) = (built.scaffold, built.candidates);
    let mut out = format!("{FORMAT}\nsource {source}\n");
    let _ = writeln!(
        out,
        "input vertices {} faces {}\nground_plane {ground}",
        mesh.positions.len(),
        mesh.triangles.len()
    );
    out += &scaffold_section(&input, &scaffold);
    out += &candidates_section(&candidates);
    out += &match simplify(mesh, params) {
        Ok(result) => output_section(&result),
        Err(e) => format!("outcome error {e}\n"),
    };
    Ok(out)
}

fn ids(list: impl IntoIterator<Item = u32>) -> String {
    list.into_iter().map(|i| format!(" {i}")).collect()
}

fn ring(points: &[PointId]) -> String {
    ids(points.iter().map(|p| p.0))
}

fn scaffold_section<N: Number>(input: &ScaffoldInput<N>, scaffold: &Scaffold<N>) -> String {
    let mut out = String::new();
    let [min, max] = scaffold.bounding_box;
    let _ = writeln!(out, "box {min:?} {max:?}");
    let _ = writeln!(out, "planes {}", scaffold.planes.len());
    for (i, (plane, kind)) in scaffold.planes.iter().zip(&scaffold.kinds).enumerate() {
        let kind = match kind {
            PlaneKind::Region(r) => format!("region {r}"),
            PlaneKind::Box { axis, upper } => {
                format!(
                    "box {}{}",
                    ["x", "y", "z"][*axis as usize],
                    if *upper { "+" } else { "-" }
                )
            }
        };
        let [a, b, c, d] = plane.coefficients();
        let _ = writeln!(out, "plane {i} {kind} {a} {b} {c} {d}");
    }
    let _ = writeln!(out, "adjacency {}", input.adjacency.len());
    for [a, b] in &input.adjacency {
        let _ = writeln!(out, "pair {} {}", a.0, b.0);
    }
    let _ = writeln!(out, "vertices {}", scaffold.vertices.len());
    for (i, v) in scaffold.vertices.iter().enumerate() {
        let [x, y, z] = &v.point.coords;
        let _ = writeln!(
            out,
            "vertex {i} {x} {y} {z} planes{}",
            ids(v.planes.iter().map(|p| p.0))
        );
    }
    let _ = writeln!(out, "edges {}", scaffold.edges.len());
    for (i, e) in scaffold.edges.iter().enumerate() {
        let planes = &scaffold.lines[e.line.index()].planes;
        let _ = writeln!(
            out,
            "edge {i}{} planes{}",
            ring(&e.ends),
            ids(planes.iter().map(|p| p.0))
        );
    }
    out
}

fn face_line(
    out: &mut String,
    tag: &str,
    i: usize,
    plane: u32,
    outer: &[PointId],
    holes: &[Vec<PointId>],
) {
    let _ = write!(out, "{tag} {i} plane {plane} outer{}", ring(outer));
    for hole in holes {
        let _ = write!(out, " hole{}", ring(hole));
    }
    out.push('\n');
}

fn candidates_section(candidates: &Candidates) -> String {
    let mut out = format!("candidates {}\n", candidates.faces.len());
    for (i, f) in candidates.faces.iter().enumerate() {
        face_line(&mut out, "candidate", i, f.plane.0, &f.outer, &f.holes);
    }
    out
}

fn output_section(result: &Simplified) -> String {
    let mut out = format!(
        "selected {}{}\n",
        result.selection.faces.len(),
        ids(result.selection.faces.iter().map(|f| f.0))
    );
    let polygons = &result.assembled.polygons;
    let _ = writeln!(out, "polygons {}", polygons.len());
    for (i, p) in polygons.iter().enumerate() {
        face_line(&mut out, "polygon", i, p.plane.0, &p.outer, &p.holes);
    }
    let c = &result.certificate;
    let r = &c.report;
    let _ = writeln!(
        out,
        "output vertices {} edges {} triangles {}",
        r.vertices, r.edges, r.faces
    );
    let _ = writeln!(
        out,
        "certificate valid {} watertight {} manifold {} oriented {} outward {} self_intersections {} components {} euler {} genus {}",
        c.is_valid(),
        r.watertight,
        r.manifold,
        r.consistently_oriented,
        c.outward,
        c.self_intersections,
        r.components,
        r.euler_characteristic,
        r.genus.map_or("undefined".into(), |g| g.to_string())
    );
    out
}

/// Where two documents first differ.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Difference {
    /// The 1-based line number.
    pub line: usize,
    /// The expected line (None past the end).
    pub expected: Option<String>,
    /// The actual line (None past the end).
    pub actual: Option<String>,
}

impl std::fmt::Display for Difference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let show = |l: &Option<String>| l.clone().unwrap_or_else(|| "(end of document)".into());
        write!(
            f,
            "line {}:\n  expected: {}\n  actual:   {}",
            self.line,
            show(&self.expected),
            show(&self.actual)
        )
    }
}

/// The first line where `actual` differs from `expected`; None when they are equal.
pub fn first_difference(expected: &str, actual: &str) -> Option<Difference> {
    let (mut e, mut a) = (expected.lines(), actual.lines());
    for line in 1.. {
        match (e.next(), a.next()) {
            (None, None) => return None,
            (x, y) if x != y => {
                return Some(Difference {
                    line,
                    expected: x.map(str::to_owned),
                    actual: y.map(str::to_owned),
                });
            }
            _ => {}
        }
    }
    unreachable!("the loop returns at the end of both documents")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_difference_names_its_line() {
        assert_eq!(first_difference("a\nb\n", "a\nb\n"), None);
        let d = first_difference("a\nb\nc\n", "a\nx\nc\n").unwrap();
        assert_eq!(
            (d.line, d.expected.as_deref(), d.actual.as_deref()),
            (2, Some("b"), Some("x"))
        );
        let d = first_difference("a\n", "a\nb\n").unwrap();
        assert_eq!(
            (d.line, d.expected.as_deref(), d.actual.as_deref()),
            (2, None, Some("b"))
        );
        assert!(d.to_string().contains("(end of document)"));
    }
}
