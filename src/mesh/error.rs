//! Errors of mesh reading and writing. Every error names the file; read
//! errors also name the line (text formats) or byte offset (binary formats).

use std::fmt;
use std::path::{Path, PathBuf};

use super::Format;

/// Where in a file a read error was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// A 1-based line number (text formats and text headers).
    Line(usize),
    /// A 0-based byte offset (binary formats).
    Byte(u64),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(n) => write!(f, "line {n}"),
            Location::Byte(n) => write!(f, "byte {n}"),
        }
    }
}

/// A mesh file could not be read.
///
/// Displayed as `path:line 12: what is wrong` (or `path:byte 84: …`).
#[derive(Debug)]
pub struct ReadError {
    /// The file.
    pub path: PathBuf,
    /// Where in the file, when the problem has a place.
    pub location: Option<Location>,
    /// What is wrong.
    pub kind: ReadErrorKind,
}

impl ReadError {
    pub(crate) fn new(path: &Path, location: Option<Location>, kind: ReadErrorKind) -> Self {
        Self {
            path: path.to_path_buf(),
            location,
            kind,
        }
    }

    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        Self::new(path, None, ReadErrorKind::Io(source))
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.location {
            Some(at) => write!(f, "{}:{at}: {}", self.path.display(), self.kind),
            None => write!(f, "{}: {}", self.path.display(), self.kind),
        }
    }
}

impl std::error::Error for ReadError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            ReadErrorKind::Io(e) => Some(e),
            _ => None,
        }
    }
}

/// What is wrong with a mesh file. Each variant says what to do about it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadErrorKind {
    /// The file is missing or unreadable: check the path and permissions.
    #[error("cannot read the file: {0}")]
    Io(#[source] std::io::Error),
    /// The extension names no supported format: use .off, .obj, .ply or .stl.
    #[error("unknown mesh format '{extension}' (supported: .off, .obj, .ply, .stl){}",
        detected.map(|d| format!("; the content looks like {d}, rename the file")).unwrap_or_default())]
    UnknownFormat {
        /// The extension as found (empty when there is none).
        extension: String,
        /// The format the content looks like, if any.
        detected: Option<Format>,
    },
    /// The content contradicts the extension: rename the file or convert it.
    #[error("the extension says {expected} but the content {}",
        found.map(|d| format!("looks like {d}")).unwrap_or_else(|| format!("is not {expected}")))]
    ContentMismatch {
        /// The format named by the extension.
        expected: Format,
        /// The format the content looks like, if recognised.
        found: Option<Format>,
    },
    /// A valid file using a variant of the format that is not supported.
    #[error("unsupported: {0}")]
    Unsupported(String),
    /// The file breaks the format's grammar.
    #[error("{0}")]
    Syntax(String),
    /// A number could not be parsed: fix the token.
    #[error("malformed number '{token}'")]
    MalformedNumber {
        /// The offending token (truncated to 40 characters).
        token: String,
    },
    /// A coordinate is NaN or infinite (or overflows f64): fix or drop the vertex.
    #[error("vertex {vertex} has a non-finite coordinate (NaN or infinite)")]
    NonFinite {
        /// 0-based index of the vertex.
        vertex: usize,
    },
    /// A coordinate lies beyond ±[`COORDINATE_LIMIT`](super::COORDINATE_LIMIT),
    /// where areas, volumes and plane fits overflow f64: fix or drop the vertex.
    #[error(
        "vertex {vertex} has the coordinate {value:e}, beyond ±{:e}, where areas and volumes overflow: fix or drop the vertex",
        super::COORDINATE_LIMIT
    )]
    TooFar {
        /// 0-based index of the vertex.
        vertex: usize,
        /// The coordinate.
        value: f64,
    },
    /// A face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {index}, but the file has {vertices} vertices{}",
        if *one_based { " (indices here are 1-based)" } else { "" })]
    IndexOutOfRange {
        /// 0-based index of the face.
        face: usize,
        /// The index as written in the file.
        index: i64,
        /// How many vertices there are.
        vertices: usize,
        /// Whether the format counts from 1 (OBJ).
        one_based: bool,
    },
    /// A face with fewer than three vertices: remove it.
    #[error("face {face} has {count} vertices; a face needs at least 3")]
    FaceTooSmall {
        /// 0-based index of the face.
        face: usize,
        /// Its number of vertices.
        count: usize,
    },
    /// The file holds no mesh.
    #[error("empty mesh: {vertices} vertices, {faces} faces")]
    Empty {
        /// Vertices found.
        vertices: usize,
        /// Faces found.
        faces: usize,
    },
    /// Hygiene left nothing: every face was degenerate or repeated.
    #[error("no valid face: all {faces} faces are degenerate (zero area) or repeated")]
    NoValidFaces {
        /// Faces as stored.
        faces: usize,
    },
    /// The file ends before the data its header or syntax announced.
    #[error("the file ends inside {0}: it is truncated")]
    Truncated(String),
    /// A header announces more elements than the file can hold; nothing was allocated.
    #[error(
        "the header announces {count} {element}, but the remaining {available_bytes} bytes can hold at most {capacity}"
    )]
    CountTooLarge {
        /// What is counted ("vertices", "faces", …).
        element: String,
        /// The announced count.
        count: u64,
        /// The bytes left in the file after the header.
        available_bytes: u64,
        /// The most such elements those bytes can hold.
        capacity: u64,
    },
    /// More faces than the caller's limit (`structura simplify --max-faces`):
    /// raise the limit or simplify the mesh in parts.
    #[error("{faces} faces, more than the limit of {limit}")]
    TooManyFaces {
        /// Faces found (as stored, or triangles after hygiene).
        faces: usize,
        /// The limit.
        limit: usize,
    },
    /// The file holds more bytes than its face limit allows
    /// ([`HEADER_ALLOWANCE`](super::HEADER_ALLOWANCE) plus
    /// [`BYTES_PER_FACE`](super::BYTES_PER_FACE) a face), or a stream or
    /// device gives more than [`STREAM_LIMIT`](super::STREAM_LIMIT); it was
    /// not read further. Raise `--max-faces`, or write the stream to a file.
    #[error("{}", if *stream {
        format!("more than {limit} bytes from a stream or device, the most read from one (1 GiB, or 64 KiB and 1 KiB a face of --max-faces)")
    } else {
        format!("the file holds more than {limit} bytes, more than its face limit allows (64 KiB and 1 KiB a face): raise --max-faces")
    })]
    FileTooLarge {
        /// The limit in bytes.
        limit: u64,
        /// Whether the input is a stream or device rather than a file.
        stream: bool,
    },
    /// More than 2³² − 1 vertices or faces: split the mesh.
    #[error("too many {0}: indices are 32-bit")]
    TooLarge(&'static str),
}

/// A read error before the file name is attached (inside a format reader).
#[derive(Debug)]
pub(crate) struct ParseError {
    pub location: Option<Location>,
    pub kind: ReadErrorKind,
}

impl ParseError {
    pub fn at_line(line: usize, kind: ReadErrorKind) -> Self {
        Self {
            location: Some(Location::Line(line)),
            kind,
        }
    }

    pub fn at_byte(offset: usize, kind: ReadErrorKind) -> Self {
        Self {
            location: Some(Location::Byte(offset as u64)),
            kind,
        }
    }

    pub fn syntax_at_line(line: usize, message: impl Into<String>) -> Self {
        Self::at_line(line, ReadErrorKind::Syntax(message.into()))
    }

    pub fn in_file(self, path: &Path) -> ReadError {
        ReadError::new(path, self.location, self.kind)
    }
}

/// A mesh could not be written. Nothing is left at the destination.
#[derive(Debug, thiserror::Error)]
#[error("{}: {kind}", path.display())]
pub struct WriteError {
    /// The destination.
    pub path: PathBuf,
    /// What went wrong.
    #[source]
    pub kind: WriteErrorKind,
}

/// What went wrong while writing a mesh.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteErrorKind {
    /// The destination directory is missing or not writable, or the disk is full.
    #[error("cannot write: {0}")]
    Io(#[from] std::io::Error),
    /// The extension names no writable format: use .off, .obj or .ply.
    #[error("cannot write format '{0}' (writable: .off, .obj, .ply)")]
    UnknownFormat(String),
    /// The mesh itself is invalid (a bug in the caller).
    #[error("invalid mesh: {0}")]
    InvalidMesh(String),
}
