//! OFF reader and writer (Geomview Object File Format, text variant).
//!
//! Accepted headers: `OFF`, with any of the `ST`, `C`, `N` prefixes (extra
//! per-vertex values are ignored), with the counts on the same line or the
//! next; a file whose first line holds only the counts is read as OFF too.
//! Colours after a face's indices are ignored. `#` starts a comment.
//! Binary OFF and 4D / nD OFF are refused with [`ReadErrorKind::Unsupported`].

use std::io::{self, Write};

use super::error::{ParseError, ReadErrorKind};
use super::text::{self, Lines};
use super::{PolygonMesh, VertexId};

/// Parses an OFF file.
pub(crate) fn read(bytes: &[u8]) -> Result<PolygonMesh, ParseError> {
    let mut lines = Lines::new(bytes);
    let (vertex_count, face_count) = header(&mut lines)?;
    let available = lines.remaining().len();
    // Only a loose bound (one token per element), so that a short file gets
    // the more specific error of the element where it goes wrong.
    text::check_text_capacity("vertices", vertex_count, 1, available)
        .map_err(|k| header_error(&lines, k))?;
    let after_vertices = available.saturating_sub(2 * vertex_count as usize);
    text::check_text_capacity("faces", face_count, 1, after_vertices)
        .map_err(|k| header_error(&lines, k))?;
    let (nv, nf) = (vertex_count as usize, face_count as usize);
    let mut mesh = PolygonMesh {
        positions: Vec::with_capacity(nv),
        ..PolygonMesh::default()
    };
    mesh.offsets.reserve(nf);
    for vertex in 0..nv {
        let (line, content) = next_or_truncated(&mut lines, "the vertex list", vertex, nv)?;
        mesh.positions.push(read_vertex(content, line, vertex)?);
    }
    for face in 0..nf {
        let (line, content) = next_or_truncated(&mut lines, "the face list", face, nf)?;
        read_face(content, line, face, nv, &mut mesh)?;
    }
    Ok(mesh)
}

fn header_error(lines: &Lines, kind: ReadErrorKind) -> ParseError {
    ParseError::at_line(lines.number(), kind)
}

/// Reads the keyword and the counts; returns (vertices, faces).
fn header(lines: &mut Lines) -> Result<(u64, u64), ParseError> {
    let (line, content) = lines
        .next_statement()
        .ok_or_else(|| ParseError::syntax_at_line(1, "missing OFF header"))?;
    let mut tokens = text::tokens(content).peekable();
    let first = tokens.peek().copied().unwrap_or_default();
    if first.ends_with(b"OFF") {
        check_keyword(first, line)?;
        tokens.next();
        if tokens.peek() == Some(&&b"BINARY"[..]) {
            return Err(ParseError::at_line(
                line,
                ReadErrorKind::Unsupported("binary OFF".into()),
            ));
        }
        if tokens.peek().is_none() {
            let (line, content) = lines.next_statement().ok_or_else(|| {
                ParseError::at_line(line, ReadErrorKind::Truncated("the OFF header".into()))
            })?;
            return counts(text::tokens(content), line);
        }
        return counts(tokens, line);
    }
    if text::parse::<u64>(first, line).is_ok() {
        return counts(tokens, line);
    }
    Err(ParseError::syntax_at_line(
        line,
        "expected the OFF keyword or the vertex and face counts",
    ))
}

fn check_keyword(keyword: &[u8], line: usize) -> Result<(), ParseError> {
    let prefix = &keyword[..keyword.len() - 3];
    if prefix.iter().any(|&b| b == b'4' || b == b'n') {
        return Err(ParseError::at_line(
            line,
            ReadErrorKind::Unsupported("4D or nD OFF".into()),
        ));
    }
    let known = prefix.iter().all(|b| b"STCN".contains(b));
    if !known {
        let word = super::text::shown(keyword);
        return Err(ParseError::syntax_at_line(
            line,
            format!("unknown OFF keyword '{word}'"),
        ));
    }
    Ok(())
}

fn counts<'a>(
    mut tokens: impl Iterator<Item = &'a [u8]>,
    line: usize,
) -> Result<(u64, u64), ParseError> {
    let mut next = || -> Result<u64, ParseError> {
        let token = tokens.next().ok_or_else(|| {
            ParseError::syntax_at_line(line, "expected the vertex and face counts")
        })?;
        text::parse(token, line)
    };
    let vertices = next()?;
    let faces = next()?;
    if vertices > u32::MAX as u64 {
        return Err(ParseError::at_line(
            line,
            ReadErrorKind::TooLarge("vertices"),
        ));
    }
    Ok((vertices, faces))
}

fn next_or_truncated<'a>(
    lines: &mut Lines<'a>,
    what: &str,
    index: usize,
    count: usize,
) -> Result<(usize, &'a [u8]), ParseError> {
    lines.next_statement().ok_or_else(|| {
        let kind =
            ReadErrorKind::Truncated(format!("{what} (item {} of {count} is missing)", index + 1));
        ParseError::at_line(lines.number(), kind)
    })
}

fn read_vertex(content: &[u8], line: usize, vertex: usize) -> Result<[f64; 3], ParseError> {
    let mut tokens = text::tokens(content);
    let mut p = [0.0f64; 3];
    for (axis, c) in p.iter_mut().enumerate() {
        let token = tokens.next().ok_or_else(|| {
            ParseError::syntax_at_line(
                line,
                format!("vertex {vertex} has {axis} coordinates, expected 3"),
            )
        })?;
        *c = text::parse(token, line)?;
    }
    super::check_position(&p, vertex).map_err(|kind| ParseError::at_line(line, kind))?;
    Ok(p)
}

fn read_face(
    content: &[u8],
    line: usize,
    face: usize,
    nv: usize,
    mesh: &mut PolygonMesh,
) -> Result<(), ParseError> {
    let mut tokens = text::tokens(content);
    let count: usize = text::parse(tokens.next().unwrap_or_default(), line)?;
    if count < 3 {
        return Err(ParseError::at_line(
            line,
            ReadErrorKind::FaceTooSmall { face, count },
        ));
    }
    for listed in 0..count {
        let token = tokens.next().ok_or_else(|| {
            ParseError::syntax_at_line(
                line,
                format!("face {face} announces {count} vertices but lists {listed}"),
            )
        })?;
        let index: i64 = text::parse(token, line)?;
        if index < 0 || index as u64 >= nv as u64 {
            let kind = ReadErrorKind::IndexOutOfRange {
                face,
                index,
                vertices: nv,
                one_based: false,
            };
            return Err(ParseError::at_line(line, kind));
        }
        mesh.indices.push(VertexId(index as u32));
    }
    mesh.offsets.push(mesh.indices.len());
    Ok(())
}

/// Writes `mesh` as OFF text.
pub(crate) fn write(mesh: &PolygonMesh, out: &mut impl Write) -> io::Result<()> {
    writeln!(out, "OFF")?;
    writeln!(out, "{} {} 0", mesh.positions.len(), mesh.face_count())?;
    for [x, y, z] in &mesh.positions {
        writeln!(out, "{x:?} {y:?} {z:?}")?;
    }
    for face in mesh.faces() {
        write!(out, "{}", face.len())?;
        for v in face {
            write!(out, " {}", v.0)?;
        }
        writeln!(out)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Location;

    fn err(text: &str) -> ParseError {
        read(text.as_bytes()).unwrap_err()
    }

    #[test]
    fn reads_polygons_colours_and_comments() {
        let mesh = read(b"COFF # coloured\n4 1 0\n0 0 0 1 0 0\n1 0 0 1 0 0\n# c\n1 1 0 1 0 0\n0 1 0 1 0 0\n4 0 1 2 3 255 0 0\n")
            .unwrap();
        assert_eq!(mesh.positions.len(), 4);
        assert_eq!(mesh.face(0), [0, 1, 2, 3].map(VertexId));
    }

    #[test]
    fn counts_may_share_the_keyword_line() {
        let mesh = read(b"OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").unwrap();
        assert_eq!(mesh.face_count(), 1);
    }

    #[test]
    fn errors_name_the_line() {
        let e = err("OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n");
        assert_eq!(e.location, Some(Location::Line(4)));
        assert!(matches!(e.kind, ReadErrorKind::MalformedNumber { .. }));
        let e = err("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
        assert_eq!(e.location, Some(Location::Line(6)));
        assert!(matches!(
            e.kind,
            ReadErrorKind::IndexOutOfRange { index: 3, .. }
        ));
        let e = err("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
        assert!(matches!(e.kind, ReadErrorKind::NonFinite { vertex: 1 }));
        let e = err("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
        assert!(matches!(
            e.kind,
            ReadErrorKind::FaceTooSmall { face: 0, count: 2 }
        ));
        let e = err("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
        assert!(matches!(e.kind, ReadErrorKind::Truncated(_)));
    }

    #[test]
    fn huge_counts_are_refused_before_allocation() {
        let e = err("OFF\n4000000000 1 0\n0 0 0\n");
        assert!(
            matches!(e.kind, ReadErrorKind::CountTooLarge { .. }),
            "{:?}",
            e.kind
        );
        let e = err("OFF\n1 99999999999999 0\n0 0 0\n");
        assert!(
            matches!(e.kind, ReadErrorKind::CountTooLarge { .. }),
            "{:?}",
            e.kind
        );
    }

    #[test]
    fn refuses_binary_and_nd_variants() {
        assert!(matches!(
            err("OFF BINARY\n").kind,
            ReadErrorKind::Unsupported(_)
        ));
        assert!(matches!(
            err("4OFF\n1 0 0\n").kind,
            ReadErrorKind::Unsupported(_)
        ));
    }

    #[test]
    fn writes_what_it_reads() {
        let mut mesh = PolygonMesh {
            positions: vec![[0.0, 0.0, 0.0], [1e-7, 0.0, 0.0], [0.0, 1e100, -0.5]],
            ..Default::default()
        };
        mesh.push_face([0, 1, 2].map(VertexId));
        let mut out = Vec::new();
        write(&mesh, &mut out).unwrap();
        assert_eq!(read(&out).unwrap(), mesh);
        // Beyond the coordinate limit the reader refuses what was written.
        mesh.positions[2][1] = 1e300;
        out.clear();
        write(&mesh, &mut out).unwrap();
        let e = read(&out).unwrap_err();
        assert!(
            matches!(e.kind, ReadErrorKind::TooFar { vertex: 2, .. }),
            "{e:?}"
        );
    }
}
