//! Mesh file formats: choice by extension, confirmation by content.

use std::fmt;
use std::path::Path;

use super::error::{ReadError, ReadErrorKind};

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// Object File Format (`.off`): text, polygonal faces. Read and written.
    Off,
    /// Wavefront OBJ (`.obj`): text, polygonal faces. Read and written.
    Obj,
    /// Polygon File Format (`.ply`): ASCII or binary, polygonal faces. Read and written.
    Ply,
    /// Stereolithography (`.stl`): ASCII or binary triangles. Read only.
    Stl,
}

/// The encoding of a PLY file's body.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize)]
pub enum PlyEncoding {
    /// Whitespace-separated text.
    #[default]
    Ascii,
    /// Little-endian binary (`binary_little_endian 1.0`).
    BinaryLittleEndian,
    /// Big-endian binary (`binary_big_endian 1.0`).
    BinaryBigEndian,
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Off => "OFF",
            Format::Obj => "OBJ",
            Format::Ply => "PLY",
            Format::Stl => "STL",
        })
    }
}

impl Format {
    /// The format named by an extension (case-insensitive, without the dot).
    pub fn from_extension(extension: &str) -> Option<Format> {
        match extension.to_ascii_lowercase().as_str() {
            "off" => Some(Format::Off),
            "obj" => Some(Format::Obj),
            "ply" => Some(Format::Ply),
            "stl" => Some(Format::Stl),
            _ => None,
        }
    }

    /// The format named by a path's extension.
    ///
    /// # Errors
    /// [`ReadErrorKind::UnknownFormat`] when the extension is missing or unknown;
    /// the error says what the content looks like when the file is readable.
    pub fn from_path(path: &Path) -> Result<Format, ReadError> {
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_default();
        Format::from_extension(&extension).ok_or_else(|| {
            let detected = head(path).and_then(|(bytes, size)| sniff_sized(&bytes, size));
            ReadError::new(
                path,
                None,
                ReadErrorKind::UnknownFormat {
                    extension,
                    detected,
                },
            )
        })
    }
}

/// The first 64 KiB of a file (enough to recognise a format, and safe on
/// a device without end) and the file's size, if it is a file.
fn head(path: &Path) -> Option<(Vec<u8>, u64)> {
    use std::io::Read;
    let file = std::fs::File::open(path).ok()?;
    let size = file.metadata().ok().filter(|m| m.is_file())?.len();
    let mut bytes = Vec::new();
    file.take(64 * 1024).read_to_end(&mut bytes).ok()?;
    Some((bytes, size))
}

/// The format the content looks like, from its first bytes, if any.
pub fn sniff(bytes: &[u8]) -> Option<Format> {
    sniff_sized(bytes, bytes.len() as u64)
}

/// As [`sniff`], from the first bytes of a file of `size` bytes.
fn sniff_sized(bytes: &[u8], size: u64) -> Option<Format> {
    if bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r\n") {
        return Some(Format::Ply);
    }
    if is_binary_stl_sized(bytes, size) {
        return Some(Format::Stl);
    }
    let first = first_statement(bytes)?;
    let keyword = first
        .split(|b| b.is_ascii_whitespace())
        .next()
        .unwrap_or_default();
    if keyword.ends_with(b"OFF") {
        Some(Format::Off)
    } else if keyword == b"solid" {
        Some(Format::Stl)
    } else if OBJ_KEYWORDS.contains(&keyword) {
        Some(Format::Obj)
    } else {
        None
    }
}

const OBJ_KEYWORDS: [&[u8]; 11] = [
    b"v", b"vt", b"vn", b"vp", b"f", b"o", b"g", b"s", b"mtllib", b"usemtl", b"l",
];

/// Whether the size matches a binary STL header's triangle count exactly.
pub fn is_binary_stl(bytes: &[u8]) -> bool {
    is_binary_stl_sized(bytes, bytes.len() as u64)
}

/// Whether `size` matches the triangle count of the binary STL header at
/// the start of `bytes`.
fn is_binary_stl_sized(bytes: &[u8], size: u64) -> bool {
    if bytes.len() < 84 {
        return false;
    }
    let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    84 + 50 * count == size
}

/// The first line that is neither blank nor a `#` comment, trimmed.
fn first_statement(bytes: &[u8]) -> Option<&[u8]> {
    bytes
        .split(|&b| b == b'\n')
        .map(|line| line.trim_ascii())
        .find(|line| !line.is_empty() && !line.starts_with(b"#"))
}

/// Checks that the content does not contradict the format chosen by extension.
pub fn confirm(path: &Path, format: Format, bytes: &[u8]) -> Result<(), ReadError> {
    if bytes.trim_ascii().is_empty() {
        return Err(ReadError::new(
            path,
            None,
            ReadErrorKind::Empty {
                vertices: 0,
                faces: 0,
            },
        ));
    }
    match sniff(bytes) {
        Some(found) if found != format => Err(ReadError::new(
            path,
            None,
            ReadErrorKind::ContentMismatch {
                expected: format,
                found: Some(found),
            },
        )),
        None if format == Format::Ply => Err(ReadError::new(
            path,
            None,
            ReadErrorKind::ContentMismatch {
                expected: format,
                found: None,
            },
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sniffs_each_format() {
        assert_eq!(sniff(b"OFF\n3 1 0\n"), Some(Format::Off));
        assert_eq!(sniff(b"# c\nCOFF\n"), Some(Format::Off));
        assert_eq!(sniff(b"ply\nformat ascii 1.0\n"), Some(Format::Ply));
        assert_eq!(sniff(b"# exported\nv 0 0 0\n"), Some(Format::Obj));
        assert_eq!(sniff(b"solid x\nfacet normal 0 0 1\n"), Some(Format::Stl));
        let mut stl = vec![0u8; 84 + 50];
        stl[80] = 1;
        assert_eq!(sniff(&stl), Some(Format::Stl));
        assert_eq!(sniff(b"hello"), None);
    }

    #[test]
    fn extension_is_case_insensitive() {
        assert_eq!(Format::from_extension("OfF"), Some(Format::Off));
        assert_eq!(Format::from_extension("json"), None);
    }

    #[test]
    fn mismatch_is_reported() {
        let err = confirm(Path::new("a.obj"), Format::Obj, b"OFF\n").unwrap_err();
        assert!(
            matches!(
                err.kind,
                ReadErrorKind::ContentMismatch {
                    found: Some(Format::Off),
                    ..
                }
            ),
            "{err}"
        );
        assert!(
            err.to_string()
                .starts_with("a.obj: the extension says OBJ but the content looks like OFF")
        );
    }
}
