//! Wavefront OBJ reader and writer (geometry only).
//!
//! Reads `v` positions (a 4th weight or trailing colours are ignored) and
//! `f` faces (`i`, `i/t`, `i//n`, `i/t/n`; negative indices count back
//! from the last vertex read). Every other statement of the OBJ
//! specification (texture coordinates, normals, groups, materials, lines,
//! free-form geometry) is skipped; a statement the specification does not
//! know is an error, so that a garbled file does not pass silently.

use std::io::{self, Write};

use super::error::{ParseError, ReadErrorKind};
use super::text::{self, Lines};
use super::{PolygonMesh, VertexId};

/// Statements that are valid OBJ but carry nothing structura reads.
const SKIPPED: &[&[u8]] = &[
    b"vt",
    b"vn",
    b"vp",
    b"l",
    b"p",
    b"o",
    b"g",
    b"s",
    b"mg",
    b"usemtl",
    b"mtllib",
    b"usemap",
    b"maplib",
    b"cstype",
    b"deg",
    b"bmat",
    b"step",
    b"curv",
    b"curv2",
    b"surf",
    b"parm",
    b"trim",
    b"hole",
    b"scrv",
    b"sp",
    b"end",
    b"con",
    b"bevel",
    b"c_interp",
    b"d_interp",
    b"lod",
    b"shadow_obj",
    b"trace_obj",
    b"ctech",
    b"stech",
];

/// The largest 1-based vertex index seen, and where, to check once all vertices are known.
struct MaxIndex {
    index: i64,
    face: usize,
    line: usize,
}

/// Parses an OBJ file.
pub(crate) fn read(bytes: &[u8]) -> Result<PolygonMesh, ParseError> {
    let mut mesh = PolygonMesh::default();
    let mut max = MaxIndex {
        index: 0,
        face: 0,
        line: 0,
    };
    let mut lines = Lines::new(bytes);
    while let Some((line, content)) = lines.next_statement() {
        let mut tokens = text::tokens(content);
        let keyword = tokens.next().unwrap_or_default();
        match keyword {
            b"v" => read_vertex(tokens, line, &mut mesh)?,
            b"f" => read_face(tokens, line, &mut mesh, &mut max)?,
            k if SKIPPED.contains(&k) => {}
            k => {
                let word: String = super::text::shown(k);
                return Err(ParseError::syntax_at_line(
                    line,
                    format!("unknown OBJ statement '{word}'"),
                ));
            }
        }
    }
    let vertices = mesh.positions.len();
    if max.index > vertices as i64 {
        let kind = ReadErrorKind::IndexOutOfRange {
            face: max.face,
            index: max.index,
            vertices,
            one_based: true,
        };
        return Err(ParseError::at_line(max.line, kind));
    }
    Ok(mesh)
}

fn read_vertex<'a>(
    mut tokens: impl Iterator<Item = &'a [u8]>,
    line: usize,
    mesh: &mut PolygonMesh,
) -> Result<(), ParseError> {
    let vertex = mesh.positions.len();
    if vertex >= u32::MAX as usize {
        return Err(ParseError::at_line(
            line,
            ReadErrorKind::TooLarge("vertices"),
        ));
    }
    let mut p = [0.0f64; 3];
    for (axis, c) in p.iter_mut().enumerate() {
        let token = tokens.next().ok_or_else(|| {
            ParseError::syntax_at_line(
                line,
                format!("vertex {} has {axis} coordinates, expected 3", vertex + 1),
            )
        })?;
        *c = text::parse(token, line)?;
    }
    super::check_position(&p, vertex).map_err(|kind| ParseError::at_line(line, kind))?;
    mesh.positions.push(p);
    Ok(())
}

fn read_face<'a>(
    tokens: impl Iterator<Item = &'a [u8]>,
    line: usize,
    mesh: &mut PolygonMesh,
    max: &mut MaxIndex,
) -> Result<(), ParseError> {
    let face = mesh.face_count();
    let defined = mesh.positions.len() as i64;
    let start = mesh.indices.len();
    for token in tokens {
        let position = token.split(|&b| b == b'/').next().unwrap_or_default();
        let written: i64 = text::parse(position, line)?;
        let resolved = if written < 0 {
            defined + written + 1
        } else {
            written
        };
        if resolved < 1 || resolved > u32::MAX as i64 {
            mesh.indices.truncate(start);
            let kind = ReadErrorKind::IndexOutOfRange {
                face,
                index: written,
                vertices: defined as usize,
                one_based: true,
            };
            return Err(ParseError::at_line(line, kind));
        }
        if resolved > max.index {
            *max = MaxIndex {
                index: resolved,
                face,
                line,
            };
        }
        mesh.indices.push(VertexId((resolved - 1) as u32));
    }
    let count = mesh.indices.len() - start;
    if count < 3 {
        return Err(ParseError::at_line(
            line,
            ReadErrorKind::FaceTooSmall { face, count },
        ));
    }
    mesh.offsets.push(mesh.indices.len());
    Ok(())
}

/// Writes `mesh` as OBJ text (positions and faces only).
pub(crate) fn write(mesh: &PolygonMesh, out: &mut impl Write) -> io::Result<()> {
    writeln!(out, "# written by structura {}", env!("CARGO_PKG_VERSION"))?;
    for [x, y, z] in &mesh.positions {
        writeln!(out, "v {x:?} {y:?} {z:?}")?;
    }
    for face in mesh.faces() {
        write!(out, "f")?;
        for v in face {
            write!(out, " {}", v.0 as u64 + 1)?;
        }
        writeln!(out)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Location;

    #[test]
    fn reads_slashes_negative_indices_and_skips_the_rest() {
        let src = b"mtllib a.mtl\no x\nv 0 0 0\nv 1 0 0\nv 1 1 0 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\nusemtl m\nf 1/1/1 2//1 -1\n";
        let mesh = read(src).unwrap();
        assert_eq!(mesh.face(0), [0, 1, 2].map(VertexId));
    }

    #[test]
    fn forward_references_are_resolved_at_the_end() {
        let mesh = read(b"f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
        assert_eq!(mesh.face_count(), 1);
        let e = read(b"v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\nf 1 2 5\n").unwrap_err();
        assert_eq!(e.location, Some(Location::Line(5)));
        assert!(matches!(
            e.kind,
            ReadErrorKind::IndexOutOfRange {
                index: 5,
                vertices: 3,
                ..
            }
        ));
    }

    #[test]
    fn errors_name_the_line() {
        let e = read(b"v 0 0 0\nv 1 0\n").unwrap_err();
        assert_eq!(e.location, Some(Location::Line(2)));
        let e = read(b"v 0 0 0\nv 1 0 0\nf 1 2\n").unwrap_err();
        assert!(matches!(
            e.kind,
            ReadErrorKind::FaceTooSmall { count: 2, .. }
        ));
        let e = read(b"v 0 0 0\nf 0 1 1\n").unwrap_err();
        assert!(matches!(
            e.kind,
            ReadErrorKind::IndexOutOfRange { index: 0, .. }
        ));
        let e = read(b"v 0 0 inf\n").unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::NonFinite { vertex: 0 }));
        let e = read(b"v 0 0 0\n\x01garbage\n").unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::Syntax(_)));
        assert_eq!(e.location, Some(Location::Line(2)));
    }

    #[test]
    fn writes_what_it_reads() {
        let mut mesh = PolygonMesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.25],
            ],
            ..Default::default()
        };
        mesh.push_face([0, 1, 2, 3].map(VertexId));
        let mut out = Vec::new();
        write(&mesh, &mut out).unwrap();
        assert_eq!(read(&out).unwrap(), mesh);
    }
}
