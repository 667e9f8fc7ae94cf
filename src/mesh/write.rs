//! Writing meshes: OFF, OBJ and PLY, polygonal faces allowed.
//!
//! Output goes to a temporary file in the destination's directory, which is
//! renamed over the destination only once everything is written and
//! flushed: a failure leaves nothing behind (and an existing file intact).

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::error::{WriteError, WriteErrorKind};
use super::{Format, PlyEncoding, PolygonMesh, obj, off, ply};

/// How to write a mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WriteOptions {
    /// The format; `None` chooses it by the path's extension.
    pub format: Option<Format>,
    /// The PLY body encoding (ignored for other formats).
    pub ply_encoding: PlyEncoding,
}

/// Writes `mesh` to `path` in the format named by its extension.
///
/// # Errors
/// [`WriteErrorKind::UnknownFormat`] for an extension other than `.off`,
/// `.obj` or `.ply`; [`WriteErrorKind::InvalidMesh`] for out-of-range
/// indices, faces of fewer than three vertices or non-finite positions;
/// [`WriteErrorKind::Io`] when the file cannot be written.
pub fn write_mesh(path: &Path, mesh: &PolygonMesh) -> Result<(), WriteError> {
    write_mesh_with(path, mesh, WriteOptions::default())
}

/// Writes `mesh` to `path` with explicit options. See [`write_mesh`].
///
/// # Errors
/// As [`write_mesh`].
pub fn write_mesh_with(
    path: &Path,
    mesh: &PolygonMesh,
    options: WriteOptions,
) -> Result<(), WriteError> {
    stage_mesh_with(path, mesh, options)?.commit()
}

/// Writes `mesh` as `format` into any writer (a buffer, a socket, standard
/// output; wrap a file in a `BufWriter`). The writer is not flushed.
///
/// # Errors
/// [`WriteErrorKind::UnknownFormat`] for STL (not writable),
/// [`WriteErrorKind::InvalidMesh`] as for [`write_mesh`], and
/// [`WriteErrorKind::Io`] when the writer fails.
///
/// ```
/// use structura::mesh::{Format, PlyEncoding, PolygonMesh, VertexId, write_mesh_to};
///
/// let mut triangle = PolygonMesh {
///     positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
///     ..PolygonMesh::default()
/// };
/// triangle.push_face([0, 1, 2].map(VertexId));
/// let mut bytes = Vec::new();
/// write_mesh_to(&mut bytes, &triangle, Format::Off, PlyEncoding::Ascii).unwrap();
/// assert!(bytes.starts_with(b"OFF\n3 1 0\n"));
/// ```
pub fn write_mesh_to(
    mut out: impl Write,
    mesh: &PolygonMesh,
    format: Format,
    ply_encoding: PlyEncoding,
) -> Result<(), WriteErrorKind> {
    if format == Format::Stl {
        return Err(WriteErrorKind::UnknownFormat("stl".into()));
    }
    validate(mesh).map_err(WriteErrorKind::InvalidMesh)?;
    Ok(write_body(&mut out, mesh, format, ply_encoding)?)
}

/// The bytes of a validated mesh in a writable format (not STL).
fn write_body(
    out: &mut impl Write,
    mesh: &PolygonMesh,
    format: Format,
    ply_encoding: PlyEncoding,
) -> std::io::Result<()> {
    match format {
        Format::Off => off::write(mesh, out),
        Format::Obj => obj::write(mesh, out),
        Format::Ply => ply::write(mesh, ply_encoding, None, out),
        Format::Stl => unreachable!("STL is refused before writing"),
    }
}

/// Writes `mesh` in full to a temporary file beside `path`, to be put in
/// place by [`StagedFile::commit`] or [`commit_all`]; dropped uncommitted,
/// it leaves nothing behind.
///
/// # Errors
/// As [`write_mesh`].
pub fn stage_mesh_with(
    path: &Path,
    mesh: &PolygonMesh,
    options: WriteOptions,
) -> Result<StagedFile, WriteError> {
    let fail = |kind| WriteError {
        path: path.to_path_buf(),
        kind,
    };
    let format = match options.format {
        Some(format) => format,
        None => {
            let extension = path
                .extension()
                .map(|e| e.to_string_lossy().into_owned())
                .unwrap_or_default();
            Format::from_extension(&extension)
                .ok_or_else(|| fail(WriteErrorKind::UnknownFormat(extension)))?
        }
    };
    if format == Format::Stl {
        return Err(fail(WriteErrorKind::UnknownFormat("stl".into())));
    }
    validate(mesh).map_err(|m| fail(WriteErrorKind::InvalidMesh(m)))?;
    stage(path, |out| {
        write_body(out, mesh, format, options.ply_encoding)
    })
    .map_err(|e| fail(WriteErrorKind::Io(e)))
}

/// Writes `mesh` as PLY with one RGB colour per face (for debug views in
/// MeshLab or CloudCompare).
///
/// # Errors
/// As [`write_mesh`], and [`WriteErrorKind::InvalidMesh`] when there is not
/// one colour per face.
pub fn write_ply_with_face_colours(
    path: &Path,
    mesh: &PolygonMesh,
    colours: &[[u8; 3]],
    encoding: PlyEncoding,
) -> Result<(), WriteError> {
    let fail = |kind| WriteError {
        path: path.to_path_buf(),
        kind,
    };
    if colours.len() != mesh.face_count() {
        let message = format!("{} colours for {} faces", colours.len(), mesh.face_count());
        return Err(fail(WriteErrorKind::InvalidMesh(message)));
    }
    validate(mesh).map_err(|m| fail(WriteErrorKind::InvalidMesh(m)))?;
    atomic_write(path, |out| ply::write(mesh, encoding, Some(colours), out))
        .map_err(|e| fail(WriteErrorKind::Io(e)))
}

fn validate(mesh: &PolygonMesh) -> Result<(), String> {
    if mesh.offsets.first() != Some(&0) || mesh.offsets.last() != Some(&mesh.indices.len()) {
        return Err("face offsets do not cover the index array".into());
    }
    if mesh.offsets.windows(2).any(|w| w[1] < w[0] + 3) {
        return Err("a face has fewer than 3 vertices".into());
    }
    if mesh.positions.len() > i32::MAX as usize {
        return Err("more than 2^31 - 1 vertices".into());
    }
    if let Some(v) = mesh
        .indices
        .iter()
        .find(|v| v.index() >= mesh.positions.len())
    {
        return Err(format!(
            "index {} is out of range for {} vertices",
            v.0,
            mesh.positions.len()
        ));
    }
    if let Some(v) = mesh
        .positions
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite()))
    {
        return Err(format!("vertex {v} is not finite"));
    }
    Ok(())
}

/// Writes `bytes` to `path` through a temporary file and a rename, so a
/// failure leaves nothing behind (for reports and other non-mesh outputs).
///
/// # Errors
/// [`WriteErrorKind::Io`] when the file cannot be written.
pub fn write_file_atomically(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    stage_bytes(path, bytes)?.commit()
}

/// Writes `bytes` in full to a temporary file beside `path`, to be put in
/// place by [`StagedFile::commit`] or [`commit_all`].
///
/// # Errors
/// [`WriteErrorKind::Io`] when the temporary file cannot be written.
pub fn stage_bytes(path: &Path, bytes: &[u8]) -> Result<StagedFile, WriteError> {
    stage(path, |out| out.write_all(bytes)).map_err(|e| WriteError {
        path: path.to_path_buf(),
        kind: WriteErrorKind::Io(e),
    })
}

/// An empty file under a temporary name beside `path`, for an output
/// written piece by piece ([`StagedFile::file_mut`]; a stream of lines) and
/// put in place by [`StagedFile::commit`].
///
/// # Errors
/// [`WriteErrorKind::Io`] when the temporary file cannot be made.
pub fn stage_empty(path: &Path) -> Result<StagedFile, WriteError> {
    stage(path, |_| Ok(())).map_err(|e| WriteError {
        path: path.to_path_buf(),
        kind: WriteErrorKind::Io(e),
    })
}

/// An output written in full and flushed to disk under a temporary name
/// beside its destination. [`commit`](Self::commit) renames it into place;
/// dropping it removes the temporary file, so an output that is never
/// committed leaves nothing behind.
#[derive(Debug)]
pub struct StagedFile {
    file: tempfile::NamedTempFile,
    /// The destination as named.
    path: PathBuf,
    /// The file the rename replaces: `path` resolved
    /// ([`resolve_destination`](super::resolve_destination)), so that a symbolic link
    /// stays a link and the file it points to is written.
    target: PathBuf,
}

impl StagedFile {
    /// The destination.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary file, to write more into before [`Self::commit`].
    pub fn file_mut(&mut self) -> &mut std::fs::File {
        self.file.as_file_mut()
    }

    /// Renames the temporary file to the destination (replacing a regular
    /// file there; through a symbolic link, the file it points to).
    ///
    /// # Errors
    /// [`WriteErrorKind::Io`] when the destination is a device, FIFO,
    /// socket or other special file (it is never replaced) or the rename
    /// fails; the temporary file is then removed.
    pub fn commit(self) -> Result<(), WriteError> {
        let path = self.path.clone();
        self.persist().map_err(|e| WriteError {
            path,
            kind: WriteErrorKind::Io(e),
        })
    }

    fn persist(self) -> std::io::Result<()> {
        // Written through `file_mut` since staging, perhaps.
        self.file.as_file().sync_all()?;
        super::destination::replaceable(&self.target)?;
        self.file
            .persist(&self.target)
            .map(drop)
            .map_err(|e| e.error)
    }
}

/// Puts every staged file in place, in order, once all of them are
/// written: the outputs of one run appear together or not at all. Should
/// a rename fail (they are renames within a folder, so this is rare), the
/// files already put in place by this call are removed again and the
/// others discarded.
///
/// # Errors
/// The first rename that failed.
pub fn commit_all(files: Vec<StagedFile>) -> Result<(), WriteError> {
    let mut done: Vec<PathBuf> = Vec::with_capacity(files.len());
    for file in files {
        let path = file.target.clone();
        if let Err(e) = file.commit() {
            for p in &done {
                let _ = std::fs::remove_file(p);
            }
            return Err(e);
        }
        done.push(path);
    }
    Ok(())
}

/// Runs `body` on a buffered temporary file beside `path`, then renames it to `path`.
pub(crate) fn atomic_write(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<&mut std::fs::File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    stage(path, body)?.persist()
}

/// Runs `body` on a buffered temporary file beside `path` and flushes it
/// to disk, leaving it under its temporary name.
fn stage(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<&mut std::fs::File>) -> std::io::Result<()>,
) -> std::io::Result<StagedFile> {
    // A path that does not resolve (its folder is missing) fails below,
    // when the temporary file cannot be made.
    let target =
        super::destination::resolve_destination(path).unwrap_or_else(|_| path.to_path_buf());
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut file = tempfile::Builder::new()
        .prefix(".structura-")
        .suffix(".tmp")
        .tempfile_in(dir)?;
    // Temporary files are private (0600); the result is an ordinary file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        file.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    {
        let mut out = BufWriter::new(file.as_file_mut());
        body(&mut out)?;
        out.flush()?;
    }
    file.as_file().sync_all()?;
    Ok(StagedFile {
        file,
        path: path.to_path_buf(),
        target,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{VertexId, read_mesh};

    fn square() -> PolygonMesh {
        let mut m = PolygonMesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
            ..Default::default()
        };
        m.push_face([0, 1, 2, 3].map(VertexId));
        m
    }

    #[test]
    fn writes_and_reads_back_every_format() {
        let dir = tempfile::tempdir().unwrap();
        for name in ["a.off", "a.obj", "a.ply"] {
            let path = dir.path().join(name);
            write_mesh(&path, &square()).unwrap();
            assert_eq!(read_mesh(&path).unwrap().1, square(), "{name}");
        }
        for encoding in [
            PlyEncoding::BinaryLittleEndian,
            PlyEncoding::BinaryBigEndian,
        ] {
            let path = dir.path().join("b.ply");
            write_mesh_with(
                &path,
                &square(),
                WriteOptions {
                    format: None,
                    ply_encoding: encoding,
                },
            )
            .unwrap();
            assert_eq!(read_mesh(&path).unwrap().1, square());
        }
    }

    #[test]
    fn face_colours_are_written_and_ignored_on_read() {
        let dir = tempfile::tempdir().unwrap();
        for encoding in [
            PlyEncoding::Ascii,
            PlyEncoding::BinaryLittleEndian,
            PlyEncoding::BinaryBigEndian,
        ] {
            let path = dir.path().join("c.ply");
            write_ply_with_face_colours(&path, &square(), &[[255, 0, 10]], encoding).unwrap();
            let text = std::fs::read(&path).unwrap();
            assert!(text.windows(18).any(|w| w == b"property uchar red"));
            assert_eq!(read_mesh(&path).unwrap().1, square());
        }
        let err = write_ply_with_face_colours(
            &dir.path().join("d.ply"),
            &square(),
            &[],
            PlyEncoding::Ascii,
        )
        .unwrap_err();
        assert!(matches!(err.kind, WriteErrorKind::InvalidMesh(_)));
    }

    #[test]
    fn failures_leave_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let mut bad = square();
        bad.indices[0] = VertexId(9);
        let path = dir.path().join("bad.off");
        let err = write_mesh(&path, &bad).unwrap_err();
        assert!(matches!(err.kind, WriteErrorKind::InvalidMesh(_)));
        assert!(matches!(
            write_mesh(&dir.path().join("x.stl"), &square())
                .unwrap_err()
                .kind,
            WriteErrorKind::UnknownFormat(_)
        ));
        let missing = dir.path().join("no/such/dir/a.off");
        assert!(matches!(
            write_mesh(&missing, &square()).unwrap_err().kind,
            WriteErrorKind::Io(_)
        ));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    /// A destination that became a special file after the command checked
    /// it (or a batch's file named after a building) is not replaced.
    #[cfg(unix)]
    #[test]
    fn a_commit_never_renames_over_a_special_file() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("m.obj");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let refused = write_mesh(&fifo, &square()).unwrap_err();
        assert!(refused.to_string().contains("FIFO"), "{refused}");
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn staged_files_appear_together_or_not_at_all() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.off"), dir.path().join("b.json"));
        let staged = vec![
            stage_mesh_with(&a, &square(), WriteOptions::default()).unwrap(),
            stage_bytes(&b, b"{}").unwrap(),
        ];
        assert!(
            !a.exists() && !b.exists(),
            "nothing is in place before the commit"
        );
        commit_all(staged).unwrap();
        assert_eq!(read_mesh(&a).unwrap().1, square());
        assert_eq!(std::fs::read(&b).unwrap(), b"{}");

        // The second destination is a folder: its rename fails, and the
        // first file, already in place, is taken away again.
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.off"), dir.path().join("b"));
        std::fs::create_dir(&b).unwrap();
        let staged = vec![
            stage_mesh_with(&a, &square(), WriteOptions::default()).unwrap(),
            stage_bytes(&b, b"{}").unwrap(),
        ];
        let err = commit_all(staged).unwrap_err();
        assert_eq!(err.path, b);
        let left: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left, vec![std::ffi::OsString::from("b")]);

        // Dropped uncommitted, a staged file leaves nothing.
        let dir = tempfile::tempdir().unwrap();
        drop(stage_bytes(&dir.path().join("c"), b"x").unwrap());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
