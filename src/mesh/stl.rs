//! STL reader, ASCII and binary.
//!
//! STL stores every triangle with its own three corners; they are read as
//! separate vertices and joined by the exact-duplicate merge of
//! [`clean`](super::clean). Binary files are recognised by their size
//! (84 + 50 × the announced triangle count), so a binary header that
//! happens to begin with `solid` is read correctly. Normals and attribute
//! bytes are ignored: orientation comes from the corner order.

use super::error::{ParseError, ReadErrorKind};
use super::format::is_binary_stl;
use super::text::{self, TokenStream};
use super::{PolygonMesh, VertexId};

const HEADER: usize = 84;
const RECORD: usize = 50;

/// Parses an STL file.
pub(crate) fn read(bytes: &[u8]) -> Result<PolygonMesh, ParseError> {
    if is_binary_stl(bytes) {
        return read_binary(bytes);
    }
    if bytes.trim_ascii_start().starts_with(b"solid") {
        return read_ascii(bytes);
    }
    if bytes.len() < HEADER {
        return Err(ParseError::at_byte(
            bytes.len(),
            ReadErrorKind::Truncated("the 84-byte binary STL header".into()),
        ));
    }
    let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    let available = (bytes.len() - HEADER) as u64;
    if count * RECORD as u64 > available {
        let kind = ReadErrorKind::CountTooLarge {
            element: "triangles".into(),
            count,
            available_bytes: available,
            capacity: available / RECORD as u64,
        };
        return Err(ParseError::at_byte(80, kind));
    }
    let extra = available - count * RECORD as u64;
    Err(ParseError::at_byte(
        80,
        ReadErrorKind::Syntax(format!(
            "binary STL with {extra} bytes after its {count} triangles"
        )),
    ))
}

/// Reads a binary STL whose size has been checked.
fn read_binary(bytes: &[u8]) -> Result<PolygonMesh, ParseError> {
    let mut mesh = PolygonMesh::default();
    let count = (bytes.len() - HEADER) / RECORD;
    if count as u64 * 3 > u32::MAX as u64 {
        return Err(ParseError::at_byte(80, ReadErrorKind::TooLarge("vertices")));
    }
    mesh.positions.reserve(count * 3);
    for (triangle, record) in bytes[HEADER..].chunks_exact(RECORD).enumerate() {
        for corner in 0..3 {
            let at = 12 + corner * 12;
            let c = |i: usize| {
                let b = &record[at + 4 * i..at + 4 * i + 4];
                f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64
            };
            let p = [c(0), c(1), c(2)];
            if let Err(kind) = super::check_position(&p, mesh.positions.len()) {
                return Err(ParseError::at_byte(HEADER + triangle * RECORD + at, kind));
            }
            mesh.positions.push(p);
        }
        let first = mesh.positions.len() as u32 - 3;
        mesh.push_face([first, first + 1, first + 2].map(VertexId));
    }
    Ok(mesh)
}

/// Tokens of an ASCII STL, with their line numbers.
struct Tokens<'a>(TokenStream<'a>);

impl<'a> Tokens<'a> {
    fn next(&mut self) -> Option<&'a [u8]> {
        self.0.next_token()
    }

    fn skip_line(&mut self) {
        self.0.skip_line();
    }

    fn line(&self) -> usize {
        self.0.line()
    }

    fn expect(&mut self, word: &str) -> Result<(), ParseError> {
        match self.next() {
            Some(t) if t == word.as_bytes() => Ok(()),
            Some(t) => {
                let found = super::text::shown(t);
                Err(ParseError::syntax_at_line(
                    self.line(),
                    format!("expected '{word}', found '{found}'"),
                ))
            }
            None => Err(self.truncated()),
        }
    }

    fn coordinate(&mut self) -> Result<f64, ParseError> {
        let token = self.next().ok_or_else(|| self.truncated())?;
        text::parse(token, self.line())
    }

    fn truncated(&self) -> ParseError {
        ParseError::at_line(
            self.line(),
            ReadErrorKind::Truncated("an ASCII STL solid".into()),
        )
    }
}

fn read_ascii(bytes: &[u8]) -> Result<PolygonMesh, ParseError> {
    let mut mesh = PolygonMesh::default();
    let mut tokens = Tokens(TokenStream::new(bytes, 0));
    while let Some(first) = tokens.next() {
        if first != b"solid" {
            let found = super::text::shown(first);
            return Err(ParseError::syntax_at_line(
                tokens.line(),
                format!("expected 'solid', found '{found}'"),
            ));
        }
        tokens.skip_line();
        read_solid(&mut tokens, &mut mesh)?;
    }
    Ok(mesh)
}

fn read_solid(tokens: &mut Tokens, mesh: &mut PolygonMesh) -> Result<(), ParseError> {
    loop {
        match tokens.next() {
            Some(b"facet") => read_facet(tokens, mesh)?,
            Some(b"endsolid") => {
                tokens.skip_line();
                return Ok(());
            }
            Some(t) => {
                let found = super::text::shown(t);
                let message = format!("expected 'facet' or 'endsolid', found '{found}'");
                return Err(ParseError::syntax_at_line(tokens.line(), message));
            }
            None => return Err(tokens.truncated()),
        }
    }
}

fn read_facet(tokens: &mut Tokens, mesh: &mut PolygonMesh) -> Result<(), ParseError> {
    tokens.expect("normal")?;
    for _ in 0..3 {
        tokens.coordinate()?;
    }
    tokens.expect("outer")?;
    tokens.expect("loop")?;
    let face = mesh.face_count();
    let mut count = 0;
    loop {
        match tokens.next() {
            Some(b"vertex") => {
                let p = [
                    tokens.coordinate()?,
                    tokens.coordinate()?,
                    tokens.coordinate()?,
                ];
                let vertex = mesh.positions.len();
                super::check_position(&p, vertex)
                    .map_err(|kind| ParseError::at_line(tokens.line(), kind))?;
                if vertex >= u32::MAX as usize {
                    return Err(ParseError::at_line(
                        tokens.line(),
                        ReadErrorKind::TooLarge("vertices"),
                    ));
                }
                mesh.positions.push(p);
                mesh.indices.push(VertexId(vertex as u32));
                count += 1;
            }
            Some(b"endloop") => break,
            Some(_) => {
                return Err(ParseError::syntax_at_line(
                    tokens.line(),
                    "expected 'vertex' or 'endloop'",
                ));
            }
            None => return Err(tokens.truncated()),
        }
    }
    if count < 3 {
        return Err(ParseError::at_line(
            tokens.line(),
            ReadErrorKind::FaceTooSmall { face, count },
        ));
    }
    mesh.offsets.push(mesh.indices.len());
    tokens.expect("endfacet")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Location;

    const ASCII: &[u8] = b"solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";

    pub(crate) fn binary(triangles: &[[[f32; 3]; 3]], header: &[u8]) -> Vec<u8> {
        let mut bytes = vec![0u8; 80];
        bytes[..header.len()].copy_from_slice(header);
        bytes.extend((triangles.len() as u32).to_le_bytes());
        for t in triangles {
            bytes.extend([0u8; 12]);
            for p in t {
                for c in p {
                    bytes.extend(c.to_le_bytes());
                }
            }
            bytes.extend([0u8; 2]);
        }
        bytes
    }

    #[test]
    fn reads_ascii() {
        let mesh = read(ASCII).unwrap();
        assert_eq!(mesh.positions.len(), 3);
        assert_eq!(mesh.face_count(), 1);
    }

    #[test]
    fn reads_binary_even_when_the_header_says_solid() {
        let tri = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.5]];
        let mesh = read(&binary(&[tri, tri], b"solid lies")).unwrap();
        assert_eq!(mesh.face_count(), 2);
        assert_eq!(mesh.positions[2], [0.0, 1.0, 0.5]);
    }

    #[test]
    fn truncated_binary_is_refused() {
        let tri = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.5]];
        let bytes = binary(&[tri, tri], b"");
        let e = read(&bytes[..bytes.len() - 1]).unwrap_err();
        assert!(
            matches!(
                e.kind,
                ReadErrorKind::CountTooLarge {
                    count: 2,
                    capacity: 1,
                    ..
                }
            ),
            "{:?}",
            e.kind
        );
        assert!(matches!(
            read(&bytes[..40]).unwrap_err().kind,
            ReadErrorKind::Truncated(_)
        ));
    }

    #[test]
    fn ascii_errors_name_the_line() {
        let bad = String::from_utf8_lossy(ASCII).replace("vertex 1 0 0", "vertex 1 q 0");
        let e = read(bad.as_bytes()).unwrap_err();
        assert_eq!(e.location, Some(Location::Line(5)));
        let e = read(&ASCII[..60]).unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::Truncated(_)));
    }
}
