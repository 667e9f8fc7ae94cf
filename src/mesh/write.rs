//! Writing meshes: OFF, OBJ and PLY, polygonal faces allowed.
//!
//! Output goes to a temporary file in the destination's directory, which is
//! renamed over the destination only once everything is written and
//! flushed: a failure leaves nothing behind (and an existing file intact).

use std::io::{BufWriter, Write};
use std::path::Path;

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
    atomic_write(path, |out| match format {
        Format::Off => off::write(mesh, out),
        Format::Obj => obj::write(mesh, out),
        Format::Ply => ply::write(mesh, options.ply_encoding, None, out),
        Format::Stl => unreachable!("refused above"),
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
    atomic_write(path, |out| out.write_all(bytes)).map_err(|e| WriteError {
        path: path.to_path_buf(),
        kind: WriteErrorKind::Io(e),
    })
}

/// Runs `body` on a buffered temporary file beside `path`, then renames it to `path`.
pub(crate) fn atomic_write(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<&mut std::fs::File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let dir = match path.parent() {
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
    file.persist(path).map_err(|e| e.error)?;
    Ok(())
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
}
