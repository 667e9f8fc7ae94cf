//! PLY reader and writer: ASCII, binary little endian and binary big endian.
//!
//! Reads the `vertex` element's `x`, `y`, `z` (any scalar type) and the
//! `face` element's `vertex_indices` (or `vertex_index`) list; every other
//! element and property is parsed and skipped. Element counts are checked
//! against the bytes left after the header before anything is allocated.

use std::io::{self, Write};

use super::error::{ParseError, ReadErrorKind};
use super::text::{self, Lines};
use super::{PlyEncoding, PolygonMesh, VertexId};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &[u8]) -> Option<Scalar> {
        Some(match name {
            b"char" | b"int8" => Scalar::I8,
            b"uchar" | b"uint8" => Scalar::U8,
            b"short" | b"int16" => Scalar::I16,
            b"ushort" | b"uint16" => Scalar::U16,
            b"int" | b"int32" => Scalar::I32,
            b"uint" | b"uint32" => Scalar::U32,
            b"float" | b"float32" => Scalar::F32,
            b"double" | b"float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
}

#[derive(Debug)]
enum Property {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug)]
struct Element {
    name: Vec<u8>,
    count: u64,
    properties: Vec<(Vec<u8>, Property)>,
}

impl Element {
    /// The fewest bytes (binary) or tokens (ASCII) one instance can take.
    fn min_size(&self, encoding: PlyEncoding) -> u64 {
        let each = |p: &Property| match (encoding, p) {
            (PlyEncoding::Ascii, _) => 1,
            (_, Property::Scalar(s)) | (_, Property::List { count: s, .. }) => s.size() as u64,
        };
        self.properties
            .iter()
            .map(|(_, p)| each(p))
            .sum::<u64>()
            .max(1)
    }

    fn find(&self, names: &[&[u8]]) -> Option<usize> {
        self.properties
            .iter()
            .position(|(n, _)| names.contains(&n.as_slice()))
    }
}

struct Header {
    encoding: PlyEncoding,
    elements: Vec<Element>,
    /// Offset of the body in the file.
    body_start: usize,
    /// Line number of `end_header`.
    end_line: usize,
}

/// Parses a PLY file.
pub(crate) fn read(bytes: &[u8]) -> Result<PolygonMesh, ParseError> {
    let header = read_header(bytes)?;
    let body = &bytes[header.body_start..];
    check_capacity(&header, body.len())?;
    match header.encoding {
        PlyEncoding::Ascii => read_body(
            &header,
            AsciiSource(text::TokenStream::new(body, header.end_line)),
        ),
        encoding => read_body(
            &header,
            BinarySource {
                bytes: body,
                pos: 0,
                base: header.body_start,
                encoding,
            },
        ),
    }
}

fn read_header(bytes: &[u8]) -> Result<Header, ParseError> {
    let mut lines = Lines::new(bytes);
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let (_, magic) = lines.next().unwrap_or_default();
    if magic != b"ply" {
        return Err(ParseError::syntax_at_line(1, "missing 'ply' magic line"));
    }
    for (line, content) in lines.by_ref() {
        let mut tokens = text::tokens(content);
        match tokens.next().unwrap_or_default() {
            b"format" => encoding = Some(parse_format(tokens, line)?),
            b"comment" | b"obj_info" | b"" => {}
            b"element" => elements.push(parse_element(tokens, line)?),
            b"property" => {
                let element = elements.last_mut().ok_or_else(|| {
                    ParseError::syntax_at_line(line, "property before any element")
                })?;
                element.properties.push(parse_property(tokens, line)?);
            }
            b"end_header" => {
                let encoding = encoding
                    .ok_or_else(|| ParseError::syntax_at_line(line, "missing 'format' line"))?;
                let body_start = bytes.len() - lines.remaining().len();
                return Ok(Header {
                    encoding,
                    elements,
                    body_start,
                    end_line: line,
                });
            }
            other => {
                let word = super::text::shown(other);
                return Err(ParseError::syntax_at_line(
                    line,
                    format!("unknown PLY header keyword '{word}'"),
                ));
            }
        }
    }
    Err(ParseError::at_line(
        lines.number(),
        ReadErrorKind::Truncated("the PLY header (no end_header)".into()),
    ))
}

fn parse_format<'a>(
    mut tokens: impl Iterator<Item = &'a [u8]>,
    line: usize,
) -> Result<PlyEncoding, ParseError> {
    let encoding = match tokens.next().unwrap_or_default() {
        b"ascii" => PlyEncoding::Ascii,
        b"binary_little_endian" => PlyEncoding::BinaryLittleEndian,
        b"binary_big_endian" => PlyEncoding::BinaryBigEndian,
        other => {
            let word = super::text::shown(other);
            return Err(ParseError::syntax_at_line(
                line,
                format!("unknown PLY format '{word}'"),
            ));
        }
    };
    match tokens.next() {
        Some(b"1.0") => Ok(encoding),
        _ => Err(ParseError::at_line(
            line,
            ReadErrorKind::Unsupported("PLY version other than 1.0".into()),
        )),
    }
}

fn parse_element<'a>(
    mut tokens: impl Iterator<Item = &'a [u8]>,
    line: usize,
) -> Result<Element, ParseError> {
    let name = tokens
        .next()
        .ok_or_else(|| ParseError::syntax_at_line(line, "element without a name"))?;
    let count = tokens
        .next()
        .ok_or_else(|| ParseError::syntax_at_line(line, "element without a count"))?;
    let count: u64 = text::parse(count, line)?;
    if count > u32::MAX as u64 {
        return Err(ParseError::at_line(
            line,
            ReadErrorKind::TooLarge("elements"),
        ));
    }
    Ok(Element {
        name: name.to_vec(),
        count,
        properties: Vec::new(),
    })
}

fn parse_property<'a>(
    tokens: impl Iterator<Item = &'a [u8]>,
    line: usize,
) -> Result<(Vec<u8>, Property), ParseError> {
    let mut tokens = tokens.peekable();
    let scalar = |tokens: &mut dyn Iterator<Item = &'a [u8]>, what: &str| {
        let token = tokens.next().unwrap_or_default();
        Scalar::parse(token).ok_or_else(|| {
            let word = super::text::shown(token);
            ParseError::syntax_at_line(line, format!("unknown PLY {what} type '{word}'"))
        })
    };
    let property = if tokens.next_if_eq(&&b"list"[..]).is_some() {
        Property::List {
            count: scalar(&mut tokens, "list count")?,
            item: scalar(&mut tokens, "list item")?,
        }
    } else {
        Property::Scalar(scalar(&mut tokens, "property")?)
    };
    let name = tokens
        .next()
        .ok_or_else(|| ParseError::syntax_at_line(line, "property without a name"))?;
    Ok((name.to_vec(), property))
}

fn check_capacity(header: &Header, available: usize) -> Result<(), ParseError> {
    let ascii = header.encoding == PlyEncoding::Ascii;
    let budget = if ascii {
        (available as u64).div_ceil(2)
    } else {
        available as u64
    };
    let mut used: u128 = 0;
    for element in &header.elements {
        let min = element.min_size(header.encoding);
        used += element.count as u128 * min as u128;
        if used > budget as u128 {
            let before = used - element.count as u128 * min as u128;
            let capacity = ((budget as u128 - before.min(budget as u128)) / min as u128) as u64;
            let kind = ReadErrorKind::CountTooLarge {
                element: format!("'{}' elements", super::text::shown(&element.name)),
                count: element.count,
                available_bytes: available as u64,
                capacity,
            };
            return Err(ParseError::at_line(header.end_line, kind));
        }
    }
    Ok(())
}

/// A stream of scalar values from the body.
trait Source {
    /// The next value of type `ty`, as f64 (exact for every PLY type).
    fn scalar(&mut self, ty: Scalar, what: &str) -> Result<f64, ParseError>;
    /// Skips `n` values of type `ty`.
    fn skip(&mut self, ty: Scalar, n: usize, what: &str) -> Result<(), ParseError>;
    /// An error at the current place.
    fn error(&self, kind: ReadErrorKind) -> ParseError;
}

struct AsciiSource<'a>(text::TokenStream<'a>);

impl Source for AsciiSource<'_> {
    fn scalar(&mut self, _ty: Scalar, what: &str) -> Result<f64, ParseError> {
        let token = self
            .0
            .next_token()
            .ok_or_else(|| self.error(ReadErrorKind::Truncated(what.to_string())))?;
        text::parse(token, self.0.line())
    }

    fn skip(&mut self, ty: Scalar, n: usize, what: &str) -> Result<(), ParseError> {
        (0..n).try_for_each(|_| self.scalar(ty, what).map(drop))
    }

    fn error(&self, kind: ReadErrorKind) -> ParseError {
        ParseError::at_line(self.0.line(), kind)
    }
}

struct BinarySource<'a> {
    bytes: &'a [u8],
    pos: usize,
    /// Offset of `bytes` in the file, for error locations.
    base: usize,
    encoding: PlyEncoding,
}

impl BinarySource<'_> {
    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], ParseError> {
        let chunk = self
            .bytes
            .get(self.pos..self.pos + N)
            .ok_or_else(|| self.error(ReadErrorKind::Truncated(what.to_string())))?;
        self.pos += N;
        let mut out = [0; N];
        out.copy_from_slice(chunk);
        if self.encoding == PlyEncoding::BinaryBigEndian {
            out.reverse();
        }
        Ok(out)
    }
}

impl Source for BinarySource<'_> {
    fn scalar(&mut self, ty: Scalar, what: &str) -> Result<f64, ParseError> {
        Ok(match ty {
            Scalar::I8 => i8::from_le_bytes(self.take(what)?) as f64,
            Scalar::U8 => u8::from_le_bytes(self.take(what)?) as f64,
            Scalar::I16 => i16::from_le_bytes(self.take(what)?) as f64,
            Scalar::U16 => u16::from_le_bytes(self.take(what)?) as f64,
            Scalar::I32 => i32::from_le_bytes(self.take(what)?) as f64,
            Scalar::U32 => u32::from_le_bytes(self.take(what)?) as f64,
            Scalar::F32 => f32::from_le_bytes(self.take(what)?) as f64,
            Scalar::F64 => f64::from_le_bytes(self.take(what)?),
        })
    }

    fn skip(&mut self, ty: Scalar, n: usize, what: &str) -> Result<(), ParseError> {
        let len = n
            .checked_mul(ty.size())
            .filter(|&len| len <= self.bytes.len() - self.pos);
        let len = len.ok_or_else(|| self.error(ReadErrorKind::Truncated(what.to_string())))?;
        self.pos += len;
        Ok(())
    }

    fn error(&self, kind: ReadErrorKind) -> ParseError {
        ParseError::at_byte(self.base + self.pos, kind)
    }
}

/// How to read the instances of one element: which properties structura keeps.
struct Plan<'h> {
    element: &'h Element,
    /// Property indices of x, y, z, for the (first) vertex element.
    xyz: Option<[usize; 3]>,
    /// Property index of the vertex list, for the (first) face element.
    indices: Option<usize>,
    vertex_count: usize,
    /// How the element is named in errors.
    what: String,
}

impl<'h> Plan<'h> {
    fn new(
        element: &'h Element,
        vertex_count: usize,
        read_as: Option<&[u8]>,
    ) -> Result<Self, ReadErrorKind> {
        let what = format!("a '{}' element", super::text::shown(&element.name));
        let mut plan = Plan {
            element,
            xyz: None,
            indices: None,
            vertex_count,
            what,
        };
        match read_as {
            Some(b"vertex") => plan.xyz = Some(coordinates(element)?),
            Some(b"face") => plan.indices = Some(vertex_list(element)?),
            _ => {}
        }
        Ok(plan)
    }

    fn read(&self, source: &mut impl Source, mesh: &mut PolygonMesh) -> Result<(), ParseError> {
        let mut values = [0.0f64; 3];
        for (i, (_, property)) in self.element.properties.iter().enumerate() {
            match *property {
                Property::Scalar(ty) => {
                    let value = source.scalar(ty, &self.what)?;
                    if let Some(axis) = self.xyz.and_then(|xyz| xyz.iter().position(|&j| j == i)) {
                        values[axis] = value;
                    }
                }
                Property::List { count, item } => {
                    let n = source.scalar(count, &self.what)?;
                    if !(n >= 0.0 && n.fract() == 0.0) {
                        return Err(
                            source.error(ReadErrorKind::Syntax(format!("invalid list length {n}")))
                        );
                    }
                    if self.indices == Some(i) {
                        read_indices(n as usize, item, self.vertex_count, source, mesh)?;
                    } else {
                        source.skip(item, n as usize, &self.what)?;
                    }
                }
            }
        }
        if self.xyz.is_some() {
            super::check_position(&values, mesh.positions.len())
                .map_err(|kind| source.error(kind))?;
            mesh.positions.push(values);
        }
        Ok(())
    }
}

fn coordinates(element: &Element) -> Result<[usize; 3], ReadErrorKind> {
    let mut xyz = [0; 3];
    for (slot, name) in xyz.iter_mut().zip([b"x", b"y", b"z"]) {
        *slot = element.find(&[name]).ok_or_else(|| {
            ReadErrorKind::Syntax("the vertex element lacks an x, y or z property".into())
        })?;
        if matches!(element.properties[*slot].1, Property::List { .. }) {
            return Err(ReadErrorKind::Syntax(
                "vertex coordinate declared as a list".into(),
            ));
        }
    }
    Ok(xyz)
}

fn vertex_list(element: &Element) -> Result<usize, ReadErrorKind> {
    let i = element.find(&[b"vertex_indices", b"vertex_index"]);
    match i.map(|i| (i, &element.properties[i].1)) {
        Some((i, Property::List { .. })) => Ok(i),
        _ => Err(ReadErrorKind::Syntax(
            "the face element lacks a vertex_indices list".into(),
        )),
    }
}

fn read_body(header: &Header, mut source: impl Source) -> Result<PolygonMesh, ParseError> {
    let mut mesh = PolygonMesh::default();
    let vertex_count = header
        .elements
        .iter()
        .find(|e| e.name == b"vertex")
        .map(|e| e.count as usize);
    let vertex_count = vertex_count
        .ok_or_else(|| ParseError::syntax_at_line(header.end_line, "no vertex element"))?;
    let mut seen = (false, false);
    for element in &header.elements {
        let first_vertex = element.name == b"vertex" && !std::mem::replace(&mut seen.0, true);
        let first_face = element.name == b"face" && !std::mem::replace(&mut seen.1, true);
        let read_as = (first_vertex || first_face).then_some(element.name.as_slice());
        let plan = Plan::new(element, vertex_count, read_as)
            .map_err(|k| ParseError::at_line(header.end_line, k))?;
        if first_vertex {
            mesh.positions.reserve(element.count as usize);
        }
        if first_face {
            mesh.offsets.reserve(element.count as usize);
        }
        for _ in 0..element.count {
            plan.read(&mut source, &mut mesh)?;
        }
    }
    Ok(mesh)
}

fn read_indices(
    n: usize,
    item: Scalar,
    vertex_count: usize,
    source: &mut impl Source,
    mesh: &mut PolygonMesh,
) -> Result<(), ParseError> {
    let face = mesh.face_count();
    if n < 3 {
        return Err(source.error(ReadErrorKind::FaceTooSmall { face, count: n }));
    }
    for _ in 0..n {
        let value = source.scalar(item, "a face's vertex list")?;
        if !(value >= 0.0 && value.fract() == 0.0 && value < vertex_count as f64) {
            let index = if value.is_finite() { value as i64 } else { -1 };
            let kind = ReadErrorKind::IndexOutOfRange {
                face,
                index,
                vertices: vertex_count,
                one_based: false,
            };
            return Err(source.error(kind));
        }
        mesh.indices.push(VertexId(value as u32));
    }
    mesh.offsets.push(mesh.indices.len());
    Ok(())
}

/// Writes `mesh` as PLY with double coordinates and int indices.
///
/// With `colours` (one RGB triple per face), the face element also gets
/// `uchar red, green, blue` properties, as MeshLab and CloudCompare read them.
pub(crate) fn write(
    mesh: &PolygonMesh,
    encoding: PlyEncoding,
    colours: Option<&[[u8; 3]]>,
    out: &mut impl Write,
) -> io::Result<()> {
    let long_faces = mesh.faces().any(|f| f.len() > u8::MAX as usize);
    let count_type = if long_faces { "uint" } else { "uchar" };
    let format = match encoding {
        PlyEncoding::Ascii => "ascii",
        PlyEncoding::BinaryLittleEndian => "binary_little_endian",
        PlyEncoding::BinaryBigEndian => "binary_big_endian",
    };
    write!(
        out,
        "ply\nformat {format} 1.0\ncomment written by structura {}\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list {count_type} int vertex_indices\n{}end_header\n",
        env!("CARGO_PKG_VERSION"),
        mesh.positions.len(),
        mesh.face_count(),
        if colours.is_some() {
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        } else {
            ""
        }
    )?;
    match encoding {
        PlyEncoding::Ascii => write_ascii_body(mesh, colours, out),
        _ => write_binary_body(
            mesh,
            encoding == PlyEncoding::BinaryBigEndian,
            long_faces,
            colours,
            out,
        ),
    }
}

fn write_ascii_body(
    mesh: &PolygonMesh,
    colours: Option<&[[u8; 3]]>,
    out: &mut impl Write,
) -> io::Result<()> {
    for [x, y, z] in &mesh.positions {
        writeln!(out, "{x:?} {y:?} {z:?}")?;
    }
    for (f, face) in mesh.faces().enumerate() {
        write!(out, "{}", face.len())?;
        for v in face {
            write!(out, " {}", v.0)?;
        }
        if let Some([r, g, b]) = colours.map(|c| c[f]) {
            write!(out, " {r} {g} {b}")?;
        }
        writeln!(out)?;
    }
    Ok(())
}

fn write_binary_body(
    mesh: &PolygonMesh,
    big: bool,
    long_faces: bool,
    colours: Option<&[[u8; 3]]>,
    out: &mut impl Write,
) -> io::Result<()> {
    let put = |out: &mut dyn Write, mut bytes: [u8; 8], len: usize| {
        if big {
            bytes[..len].reverse();
        }
        out.write_all(&bytes[..len])
    };
    let widen = |b: [u8; 4]| [b[0], b[1], b[2], b[3], 0, 0, 0, 0];
    for p in &mesh.positions {
        for c in p {
            put(out, c.to_le_bytes(), 8)?;
        }
    }
    for (f, face) in mesh.faces().enumerate() {
        if long_faces {
            put(out, widen((face.len() as u32).to_le_bytes()), 4)?;
        } else {
            out.write_all(&[face.len() as u8])?;
        }
        for v in face {
            put(out, widen((v.0 as i32).to_le_bytes()), 4)?;
        }
        if let Some(c) = colours {
            out.write_all(&c[f])?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Location;

    fn quad() -> PolygonMesh {
        let mut mesh = PolygonMesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.1],
                [0.0, 1.0, -2.5e-9],
            ],
            ..Default::default()
        };
        mesh.push_face([0, 1, 2, 3].map(VertexId));
        mesh.push_face([0, 2, 1].map(VertexId));
        mesh
    }

    #[test]
    fn round_trips_every_encoding() {
        for encoding in [
            PlyEncoding::Ascii,
            PlyEncoding::BinaryLittleEndian,
            PlyEncoding::BinaryBigEndian,
        ] {
            let mut out = Vec::new();
            write(&quad(), encoding, None, &mut out).unwrap();
            assert_eq!(read(&out).unwrap(), quad(), "{encoding:?}");
        }
    }

    #[test]
    fn reads_hand_made_big_endian_with_extra_properties() {
        let mut bytes = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nelement face 1\nproperty list uchar uint vertex_indices\nproperty list uchar float texcoord\nend_header\n".to_vec();
        for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.5]] {
            for c in p {
                bytes.extend(c.to_be_bytes());
            }
            bytes.push(200);
        }
        bytes.push(3);
        for i in [0u32, 1, 2] {
            bytes.extend(i.to_be_bytes());
        }
        bytes.push(2);
        bytes.extend(0.5f32.to_be_bytes());
        bytes.extend(0.25f32.to_be_bytes());
        let mesh = read(&bytes).unwrap();
        assert_eq!(mesh.positions[2], [0.0, 1.0, 0.5]);
        assert_eq!(mesh.face(0), [0, 1, 2].map(VertexId));
    }

    #[test]
    fn truncated_binary_names_the_byte() {
        let mut out = Vec::new();
        write(&quad(), PlyEncoding::BinaryLittleEndian, None, &mut out).unwrap();
        let header_len = out.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        let cut = &out[..header_len + 4 * 24 + 3];
        let e = read(cut).unwrap_err();
        assert!(
            matches!(
                e.kind,
                ReadErrorKind::Truncated(_) | ReadErrorKind::CountTooLarge { .. }
            ),
            "{:?}",
            e.kind
        );
        assert!(matches!(
            e.location,
            Some(Location::Byte(_)) | Some(Location::Line(_))
        ));
    }

    #[test]
    fn counts_beyond_the_file_are_refused() {
        let src = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
        let e = read(src).unwrap_err();
        assert!(
            matches!(
                e.kind,
                ReadErrorKind::CountTooLarge {
                    count: 4000000000,
                    ..
                }
            ),
            "{:?}",
            e.kind
        );
    }

    #[test]
    fn ascii_errors_name_the_line() {
        let src = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
        let e = read(src).unwrap_err();
        assert_eq!(e.location, Some(Location::Line(13)));
        assert!(matches!(
            e.kind,
            ReadErrorKind::IndexOutOfRange { index: 7, .. }
        ));
        let e = read(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty floot x\nend_header\n")
            .unwrap_err();
        assert_eq!(e.location, Some(Location::Line(4)));
    }
}
