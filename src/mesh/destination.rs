//! Where a command may write: output paths checked before any work.
//!
//! Every output is written to a temporary file beside it and renamed into
//! place ([`StagedFile`](super::StagedFile)). A rename replaces whatever the
//! name held, so a path that names a device (`/dev/full`), a FIFO or a
//! socket would turn that node into a plain file, and a path that names
//! the input, or the same file as another output under a second spelling
//! (`out/sub/../sub/m.obj`, a symbolic link, a hard link), would overwrite
//! it. [`check_destinations`] refuses all of these, naming the path and its
//! role, before the command reads its input.
//!
//! Paths are compared as they [`resolve_destination`]: symbolic links followed, the
//! folder made canonical. Writing to a symbolic link writes the file it
//! points to (as a shell's `>` does), and the staged write puts the new
//! file there, leaving the link in place.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

/// Symbolic links followed before a path is called a loop (Linux's limit).
const MAX_LINKS: usize = 40;

/// An output path that must not be written.
#[derive(Debug, thiserror::Error)]
pub enum DestinationError {
    /// The path ends in `/`: it names a folder.
    #[error("{}: the {role} ends in '/', which names a folder, not a file", path.display())]
    TrailingSlash {
        /// What the path is for, such as `model (-o)`.
        role: String,
        /// The path as given.
        path: PathBuf,
    },
    /// The folder the file would go into does not exist.
    #[error("{}: its folder does not exist", path.display())]
    NoFolder {
        /// What the path is for.
        role: String,
        /// The path as given.
        path: PathBuf,
    },
    /// The path names a folder.
    #[error("{}: is a folder, not a file", path.display())]
    Folder {
        /// What the path is for.
        role: String,
        /// The path as given.
        path: PathBuf,
    },
    /// The path names a device, FIFO, socket or other special file.
    #[error(
        "{}: the {role} is a {kind}, not a regular file; structura writes whole files and puts them in place by a rename, which would replace it",
        path.display()
    )]
    Special {
        /// What the path is for.
        role: String,
        /// The path as given.
        path: PathBuf,
        /// What the node is: `character device`, `FIFO`, …
        kind: &'static str,
    },
    /// The path names an input of the run.
    #[error("{}: the {role} is the input {}; it would be overwritten", path.display(), input.display())]
    Input {
        /// What the path is for.
        role: String,
        /// The path as given.
        path: PathBuf,
        /// The input, as given.
        input: PathBuf,
    },
    /// Two outputs name one file.
    #[error("{} is named both as the {first} and the {second}{}", path.display(),
        if path == other { String::new() } else { format!(" (as {})", other.display()) })]
    Same {
        /// The first output's role.
        first: String,
        /// The second output's role.
        second: String,
        /// The second output's path, as given.
        path: PathBuf,
        /// The first output's path, as given.
        other: PathBuf,
    },
    /// The path cannot be resolved: a loop of symbolic links, a name that
    /// is not a file name (`..`), or a folder that cannot be read.
    #[error("{}: the {role} cannot be resolved: {source}", path.display())]
    Unresolvable {
        /// What the path is for.
        role: String,
        /// The path as given.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
}

/// The file a write to `path` changes: symbolic links followed (a dangling
/// one gives the path it points to), the folder made canonical, the file
/// itself not required to exist.
///
/// # Errors
/// When a link cannot be read, links loop, the path has no file name
/// (`/`, `a/..`) or its folder cannot be made canonical (it does not exist).
pub fn resolve_destination(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    let mut links = 0;
    while fs::symlink_metadata(&p).is_ok_and(|m| m.file_type().is_symlink()) {
        links += 1;
        if links > MAX_LINKS {
            return Err(io::Error::other("too many levels of symbolic links"));
        }
        let target = fs::read_link(&p)?;
        p = match p.parent() {
            Some(folder) => folder.join(target),
            None => target,
        };
    }
    let name = p
        .file_name()
        .ok_or_else(|| io::Error::other("the path has no file name"))?
        .to_owned();
    let folder = match p.parent() {
        Some(f) if !f.as_os_str().is_empty() => f,
        _ => Path::new("."),
    };
    Ok(fs::canonicalize(folder)?.join(name))
}

/// What kind of special file `meta` describes, or `None` for a regular
/// file or a folder.
fn special_kind(meta: &fs::Metadata) -> Option<&'static str> {
    let kind = meta.file_type();
    if kind.is_file() || kind.is_dir() {
        return None;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_char_device() {
            return Some("character device");
        }
        if kind.is_block_device() {
            return Some("block device");
        }
        if kind.is_fifo() {
            return Some("FIFO");
        }
        if kind.is_socket() {
            return Some("socket");
        }
    }
    Some("special file")
}

/// The node `path` names, when it exists: (device, inode) on Unix, which
/// also tells hard links to one file apart from distinct files.
fn identity(path: &Path) -> Option<(u64, u64)> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        None
    }
}

/// Whether `path`, as given, ends in a separator.
fn ends_in_separator(path: &Path) -> bool {
    let text = path.as_os_str().to_string_lossy();
    text.ends_with('/') || (cfg!(windows) && text.ends_with('\\'))
}

/// Whether two resolved paths name one file: the same path, or one node.
fn one_file(a: &Path, b: &Path) -> bool {
    a == b || identity(a).is_some_and(|i| identity(b) == Some(i))
}

/// Checks that each output (its role, such as `model (-o)`, and path) can
/// be written without replacing something it must not: its folder exists;
/// it is not a folder, a device, a FIFO, a socket or another special file;
/// it does not end in `/`; it is none of `inputs` (those that do not exist
/// are left to the reader); and no two outputs name one file, under any
/// spelling. Run it before any work, so that a bad path costs nothing.
///
/// # Errors
/// The first [`DestinationError`] found, outputs in the order given.
///
/// ```
/// use std::path::Path;
/// use structura::mesh::{DestinationError, check_destinations};
///
/// let dir = tempfile::tempdir().unwrap();
/// let model = dir.path().join("m.obj");
/// let report = dir.path().join("sub/../m.obj");
/// std::fs::create_dir(dir.path().join("sub")).unwrap();
/// let outputs = [("model (-o)", model.as_path()), ("report (--report)", report.as_path())];
/// let refused = check_destinations(&[], &outputs).unwrap_err();
/// assert!(matches!(refused, DestinationError::Same { .. }));
/// assert!(check_destinations(&[], &outputs[..1]).is_ok());
/// ```
pub fn check_destinations(
    inputs: &[&Path],
    outputs: &[(&str, &Path)],
) -> Result<(), DestinationError> {
    let inputs: Vec<(&Path, PathBuf)> = inputs
        .iter()
        .filter_map(|&p| fs::canonicalize(p).ok().map(|c| (p, c)))
        .collect();
    let mut seen: Vec<(&str, &Path, PathBuf)> = Vec::with_capacity(outputs.len());
    for &(role, path) in outputs {
        let role_of = || role.to_string();
        if ends_in_separator(path) {
            return Err(DestinationError::TrailingSlash {
                role: role_of(),
                path: path.to_path_buf(),
            });
        }
        let folder = path.parent().filter(|p| !p.as_os_str().is_empty());
        if folder.is_some_and(|f| !f.is_dir()) {
            return Err(DestinationError::NoFolder {
                role: role_of(),
                path: path.to_path_buf(),
            });
        }
        let resolved = resolve_destination(path).map_err(|source| {
            if source.kind() == io::ErrorKind::NotFound {
                // A dangling link into a folder that does not exist.
                DestinationError::NoFolder {
                    role: role_of(),
                    path: path.to_path_buf(),
                }
            } else {
                DestinationError::Unresolvable {
                    role: role_of(),
                    path: path.to_path_buf(),
                    source,
                }
            }
        })?;
        if let Ok(meta) = fs::metadata(&resolved) {
            if meta.is_dir() {
                return Err(DestinationError::Folder {
                    role: role_of(),
                    path: path.to_path_buf(),
                });
            }
            if let Some(kind) = special_kind(&meta) {
                return Err(DestinationError::Special {
                    role: role_of(),
                    path: path.to_path_buf(),
                    kind,
                });
            }
        }
        if let Some((input, _)) = inputs.iter().find(|(_, c)| one_file(c, &resolved)) {
            return Err(DestinationError::Input {
                role: role_of(),
                path: path.to_path_buf(),
                input: input.to_path_buf(),
            });
        }
        if let Some((first, other, _)) = seen.iter().find(|(_, _, r)| one_file(r, &resolved)) {
            return Err(DestinationError::Same {
                first: (*first).to_string(),
                second: role_of(),
                path: path.to_path_buf(),
                other: other.to_path_buf(),
            });
        }
        seen.push((role, path, resolved));
    }
    Ok(())
}

/// A building id as a file name, reversibly: letters, digits, `-`, `_`
/// and `.` stay, every other byte of the id's UTF-8 becomes `%XX`
/// (upper-case hex), and so does a leading `.` (no hidden files, no `.` or
/// `..`). Distinct ids give distinct names, and a name never holds a
/// separator, so it stays inside its folder. The empty id is `%`, which
/// no other id gives. [`id_of_file_name`] reverses it.
///
/// ```
/// use structura::mesh::{file_name_of_id, id_of_file_name};
///
/// assert_eq!(file_name_of_id("NL.IMBAG.Pand.0503"), "NL.IMBAG.Pand.0503");
/// assert_eq!(file_name_of_id("a/b"), "a%2Fb");
/// assert_eq!(file_name_of_id("a_b"), "a_b");
/// assert_eq!(file_name_of_id("../x"), "%2E.%2Fx");
/// assert_eq!(id_of_file_name("%2E.%2Fx").as_deref(), Some("../x"));
/// ```
#[must_use]
pub fn file_name_of_id(id: &str) -> String {
    if id.is_empty() {
        return "%".into();
    }
    let mut name = String::with_capacity(id.len());
    for (i, byte) in id.bytes().enumerate() {
        let kept =
            byte.is_ascii_alphanumeric() || matches!(byte, b'-' | b'_') || (byte == b'.' && i > 0);
        if kept {
            name.push(char::from(byte));
        } else {
            name.push_str(&format!("%{byte:02X}"));
        }
    }
    name
}

/// The id [`file_name_of_id`] made `name` from, or `None` when no id
/// gives it.
#[must_use]
pub fn id_of_file_name(name: &str) -> Option<String> {
    if name == "%" {
        return Some(String::new());
    }
    let bytes = name.as_bytes();
    let mut id = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            if hex.bytes().any(|b| b.is_ascii_lowercase()) {
                return None;
            }
            id.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            id.push(bytes[i]);
            i += 1;
        }
    }
    let id = String::from_utf8(id).ok()?;
    (file_name_of_id(&id) == name).then_some(id)
}

/// Whether the file system of the folder `dir` takes names that differ
/// only in ASCII case for one file (as macOS and Windows do by default),
/// found by creating a probe file with upper-case letters in its name and
/// looking for it under the lower-case name. The names
/// [`file_name_of_id`] makes are ASCII, so on such a folder ids that
/// differ only in case would share a file: [`case_collision`] finds them.
///
/// # Errors
/// When the probe cannot be created in `dir`.
pub fn folds_case(dir: &Path) -> std::io::Result<bool> {
    use std::os::unix::fs::MetadataExt;
    let probe = tempfile::Builder::new()
        .prefix(".structura-CASE-probe-")
        .tempfile_in(dir)?;
    let name = probe
        .path()
        .file_name()
        .expect("a temporary file has a name");
    let lower = dir.join(name.to_string_lossy().to_ascii_lowercase());
    match std::fs::metadata(&lower) {
        Ok(other) => {
            let mine = probe.as_file().metadata()?;
            Ok((other.dev(), other.ino()) == (mine.dev(), mine.ino()))
        }
        Err(_) => Ok(false),
    }
}

/// The first two of `names` that are one name when ASCII case is ignored,
/// as indices (for a folder that [`folds_case`]).
#[must_use]
pub fn case_collision<S: AsRef<str>>(names: &[S]) -> Option<(usize, usize)> {
    let mut seen: std::collections::HashMap<String, usize> = Default::default();
    for (j, name) in names.iter().enumerate() {
        if let Some(&i) = seen.get(&name.as_ref().to_ascii_lowercase()) {
            return Some((i, j));
        }
        seen.insert(name.as_ref().to_ascii_lowercase(), j);
    }
    None
}

/// Refuses to put a file in place over `target` when `target` is not a
/// regular file (a device, FIFO, socket; a folder fails the rename
/// anyway): the last line of defence behind [`check_destinations`], for
/// files named later (a batch's per-building files) or changed since.
pub(crate) fn replaceable(target: &Path) -> io::Result<()> {
    match fs::symlink_metadata(target) {
        Ok(meta) => match special_kind(&meta) {
            Some(kind) => Err(io::Error::other(format!(
                "it is a {kind}, not a regular file, and is not replaced"
            ))),
            None => Ok(()),
        },
        Err(_) => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_equal_but_for_case_collide() {
        assert_eq!(case_collision(&["a", "B", "c", "b"]), Some((1, 3)));
        assert_eq!(case_collision(&["a%2Fb", "a%2FB", "A_b"]), Some((0, 1)));
        assert_eq!(case_collision(&["a", "a_", "a-"]), None);
        assert_eq!(case_collision::<&str>(&[]), None);
    }

    #[test]
    fn links_resolve_to_what_they_point_to() {
        let dir = tempfile::tempdir().unwrap();
        let d = fs::canonicalize(dir.path()).unwrap();
        fs::write(d.join("a.obj"), "x").unwrap();
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink("a.obj", d.join("l.obj")).unwrap();
            std::os::unix::fs::symlink("nowhere.obj", d.join("dangling.obj")).unwrap();
            std::os::unix::fs::symlink("loop2", d.join("loop1")).unwrap();
            std::os::unix::fs::symlink("loop1", d.join("loop2")).unwrap();
            assert_eq!(
                resolve_destination(&d.join("l.obj")).unwrap(),
                d.join("a.obj")
            );
            assert_eq!(
                resolve_destination(&d.join("dangling.obj")).unwrap(),
                d.join("nowhere.obj")
            );
            assert!(resolve_destination(&d.join("loop1")).is_err());
        }
        fs::create_dir(d.join("sub")).unwrap();
        assert_eq!(
            resolve_destination(&d.join("sub/../a.obj")).unwrap(),
            d.join("a.obj")
        );
        assert_eq!(
            resolve_destination(&d.join("new.obj")).unwrap(),
            d.join("new.obj")
        );
        assert!(resolve_destination(&d.join("missing/x.obj")).is_err());
        assert!(resolve_destination(&d.join("sub/..")).is_err());
    }

    #[test]
    fn id_file_names_are_reversible_and_stay_in_their_folder() {
        let ids = [
            "a/b", "a_b", "a%2Fb", "", ".", "..", "../../x", ".hidden", "x.", "straße", "a b", "A",
            "a", "%", "%2",
        ];
        let names: Vec<String> = ids.iter().map(|id| file_name_of_id(id)).collect();
        let distinct: std::collections::BTreeSet<&String> = names.iter().collect();
        assert_eq!(distinct.len(), ids.len(), "{names:?}");
        for (id, name) in ids.iter().zip(&names) {
            assert_eq!(id_of_file_name(name).as_deref(), Some(*id), "{name}");
            assert!(
                !name.is_empty() && !name.starts_with('.') && !name.contains('/'),
                "{name}"
            );
            assert_eq!(Path::new(name).components().count(), 1, "{name}");
        }
        assert_eq!(file_name_of_id("straße"), "stra%C3%9Fe");
        for not_made in ["a%2fb", "%2", "a%", "%41", ".x", "a/b"] {
            assert_eq!(id_of_file_name(not_made), None, "{not_made}");
        }
    }

    #[test]
    fn every_refusal_names_its_path() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        fs::write(d.join("in.off"), "OFF").unwrap();
        fs::create_dir(d.join("folder")).unwrap();
        let input = d.join("in.off");
        let check = |outputs: &[(&str, &Path)]| check_destinations(&[input.as_path()], outputs);
        let m = d.join("m.obj");
        assert!(check(&[("model", &m), ("report", &d.join("r.json"))]).is_ok());
        let slash = PathBuf::from(format!("{}/", d.join("x.json").display()));
        let cases: Vec<(Vec<(&str, PathBuf)>, &str)> = vec![
            (vec![("model", slash)], "ends in '/'"),
            (
                vec![("model", d.join("missing/m.obj"))],
                "folder does not exist",
            ),
            (vec![("model", d.join("folder"))], "is a folder"),
            (vec![("model", d.join("folder/../in.off"))], "is the input"),
            (
                vec![("model", m.clone()), ("report", d.join("folder/../m.obj"))],
                "both as the model and the report (as",
            ),
            (
                vec![("model", m.clone()), ("report", m.clone())],
                "both as the model and the report",
            ),
        ];
        for (outputs, says) in cases {
            let named: Vec<(&str, &Path)> =
                outputs.iter().map(|(r, p)| (*r, p.as_path())).collect();
            let message = check(&named).unwrap_err().to_string();
            assert!(message.contains(says), "{message}");
            let last = &outputs.last().unwrap().1;
            assert!(message.contains(&*last.to_string_lossy()), "{message}");
        }
        #[cfg(unix)]
        {
            fs::hard_link(&input, d.join("hard.off")).unwrap();
            let hard = d.join("hard.off");
            assert!(matches!(
                check(&[("model", &hard)]),
                Err(DestinationError::Input { .. })
            ));
            let null = Path::new("/dev/null");
            let refused = check(&[("report", null)]).unwrap_err();
            assert!(
                refused.to_string().contains("character device"),
                "{refused}"
            );
            assert!(replaceable(null).is_err());
            assert!(replaceable(&input).is_ok());
            assert!(replaceable(&d.join("new")).is_ok());
        }
    }
}
