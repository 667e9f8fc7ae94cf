//! Any input the commands take: a mesh file (OFF, OBJ, PLY, STL) or a
//! building of a CityJSON file (`.json`, `.city.json`) or CityJSONSeq file
//! (`.jsonl`).
//!
//! A CityJSON building is read by [`cityjson::read_cityjson`] (as
//! `structura synth --cityjson` reads it too: its highest LoD of 2 or
//! more, rings repaired ([`repair`]), faces within the planarity tolerance
//! of 1 cm) into a [`model::PolygonalModel`], whose faces are triangulated
//! on their own corners ([`model::PolygonalModel::triangulate`]). A
//! building whose surfaces make no closed planar model (open, parts that
//! touch along an edge, faces not planar) is read as its surfaces are, each
//! triangulated in its own plane, holes included. The triangles then go
//! through the same hygiene as a mesh file's.
//!
//! ```no_run
//! let input = structura::io::load_input(
//!     std::path::Path::new("tile.city.json"),
//!     Some("NL.IMBAG.Pand.0503100000028341"),
//!     usize::MAX,
//! )?;
//! println!("{} triangles", input.cleaned.mesh.face_count());
//! # Ok::<(), structura::io::InputError>(())
//! ```

pub mod model;
pub(crate) mod densify;
pub mod repair;
pub(crate) mod shared_walls;
pub mod cityjson;

use std::fmt;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::io::cityjson::{
    CityBuilding, CityJsonError, Header, Read, Unusable, read_cityjson_within,
};
use crate::io::model::Polygon3;
use crate::io::repair::Repairs;
use crate::mesh::{self, Cleaned, Format, PolygonMesh, ReadError, ReadErrorKind};

/// The planarity tolerance CityJSON faces are read with (1 cm, as
/// `structura synth --planarity-tolerance` defaults to).
pub const CITYJSON_PLANARITY: f64 = 0.01;

/// What an input file is. Serialised as `off`, `obj`, `ply`, `stl`,
/// `cityjson` or `cityjsonseq`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputFormat {
    /// A mesh file.
    Mesh(Format),
    /// A CityJSON file.
    CityJson,
    /// A CityJSONSeq file (one feature per line).
    CityJsonSeq,
}

impl fmt::Display for InputFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputFormat::Mesh(format) => format.fmt(f),
            InputFormat::CityJson => f.write_str("CityJSON"),
            InputFormat::CityJsonSeq => f.write_str("CityJSONSeq"),
        }
    }
}

impl Serialize for InputFormat {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            InputFormat::Mesh(format) => format.serialize(serializer),
            InputFormat::CityJson => serializer.serialize_str("cityjson"),
            InputFormat::CityJsonSeq => serializer.serialize_str("cityjsonseq"),
        }
    }
}

impl InputFormat {
    /// The format a path names: CityJSON for `.json` (`.city.json`),
    /// CityJSONSeq for `.jsonl`, else a mesh format by its extension.
    ///
    /// # Errors
    /// [`ReadErrorKind::UnknownFormat`] for any other extension.
    pub fn of(path: &Path) -> Result<InputFormat, ReadError> {
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match extension.as_deref() {
            Some("json") => Ok(InputFormat::CityJson),
            Some("jsonl") => Ok(InputFormat::CityJsonSeq),
            _ => Format::from_path(path).map(InputFormat::Mesh),
        }
    }
}

/// A loaded input.
#[derive(Clone, Debug)]
pub struct Input {
    /// What the file is.
    pub format: InputFormat,
    /// The CityJSON building's id (`None` for a mesh file).
    pub building: Option<String>,
    /// What the CityJSON reader repaired in the building's surfaces
    /// ([`repair::repair`]; nothing for a mesh file).
    pub repairs: Repairs,
    /// The CityJSON file's reference system and transform (none for a
    /// mesh file).
    pub header: Header,
    /// The CityJSON building's attributes (empty for a mesh file).
    pub attributes: serde_json::Map<String, serde_json::Value>,
    /// The cleaned triangle mesh and what cleaning changed.
    pub cleaned: Cleaned,
}

/// Why an input could not be loaded; every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InputError {
    /// The mesh file cannot be read (see [`ReadErrorKind`]).
    #[error(transparent)]
    Mesh(#[from] ReadError),
    /// The CityJSON file cannot be read, has no such building, or the
    /// building cannot be used (see [`CityJsonError`]).
    #[error(transparent)]
    CityJson(#[from] CityJsonError),
    /// The CityJSON file has several buildings and none was named: pick
    /// one with `--id` (the message lists the first ids).
    #[error("{}: {count} buildings ({}{}): pick one with --id", path.display(), first.join(", "), if *count > first.len() { ", …" } else { "" })]
    Ambiguous {
        /// The file.
        path: PathBuf,
        /// Buildings in the file.
        count: usize,
        /// The first few ids.
        first: Vec<String>,
    },
    /// An `--id` was given for a mesh file, which holds no buildings.
    #[error("{}: --id names a CityJSON building, but this is a {format} mesh", path.display())]
    IdForMesh {
        /// The file.
        path: PathBuf,
        /// Its format.
        format: Format,
    },
}

/// Which building of a CityJSON file to load.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pick<'a> {
    /// The only one: an error ([`InputError::Ambiguous`]) when there are several.
    Only,
    /// The one with this id.
    Id(&'a str),
    /// The only one when there is one, else the one with this id (what
    /// `compare` does, whose two files may hold one building or many).
    IdIfSeveral(&'a str),
}

/// Loads a mesh file, or the building `building` of a CityJSON file (the
/// only one when it has one), refusing more than `max_faces` triangles.
///
/// # Errors
/// [`InputError`], naming the file.
pub fn load_input(
    path: &Path,
    building: Option<&str>,
    max_faces: usize,
) -> Result<Input, InputError> {
    load_input_picking(path, building.map_or(Pick::Only, Pick::Id), max_faces)
}

/// As [`load_input`], with the building chosen by `pick` (ignored for a
/// mesh file, but for [`Pick::Id`], which is an error there).
///
/// # Errors
/// As [`load_input`].
pub fn load_input_picking(
    path: &Path,
    pick: Pick<'_>,
    max_faces: usize,
) -> Result<Input, InputError> {
    load_input_within(path, pick, max_faces, None)
}

/// As [`load_input_picking`], stopping with [`CityJsonError::TimeLimit`]
/// once `deadline` has passed while a CityJSON file is read (a mesh file's
/// reading is linear in its size and is not stopped), so that a run's
/// budget covers its input.
///
/// # Errors
/// As [`load_input`], and [`CityJsonError::TimeLimit`].
pub fn load_input_within(
    path: &Path,
    pick: Pick<'_>,
    max_faces: usize,
    deadline: Option<std::time::Instant>,
) -> Result<Input, InputError> {
    let format = InputFormat::of(path)?;
    let InputFormat::Mesh(mesh_format) = format else {
        return load_building(path, format, pick, max_faces, deadline);
    };
    if matches!(pick, Pick::Id(_)) {
        return Err(InputError::IdForMesh {
            path: path.to_path_buf(),
            format: mesh_format,
        });
    }
    let loaded = mesh::load_limited(path, max_faces)?;
    Ok(Input {
        format,
        building: None,
        repairs: Repairs::default(),
        header: Header::default(),
        attributes: Default::default(),
        cleaned: loaded.cleaned,
    })
}

fn load_building(
    path: &Path,
    format: InputFormat,
    pick: Pick<'_>,
    max_faces: usize,
    deadline: Option<std::time::Instant>,
) -> Result<Input, InputError> {
    // Only the building asked for by id is read (and repaired).
    let only = match pick {
        Pick::Id(id) => Some(id),
        Pick::Only | Pick::IdIfSeveral(_) => None,
    };
    let Read {
        buildings,
        count,
        header,
    } = read_cityjson_within(path, CITYJSON_PLANARITY, only, deadline)?;
    let id = match pick {
        Pick::Id(id) => Some(id),
        Pick::IdIfSeveral(id) if count > 1 => Some(id),
        Pick::Only | Pick::IdIfSeveral(_) => None,
    };
    let chosen = match id {
        Some(id) => buildings.into_iter().find(|b| b.id == id).ok_or_else(|| {
            CityJsonError::UnknownBuilding {
                path: path.to_path_buf(),
                id: id.to_string(),
                count,
            }
        })?,
        None if count == 1 => buildings.into_iter().next().expect("one building"),
        None if count == 0 => {
            return Err(CityJsonError::Invalid {
                path: path.to_path_buf(),
                message: "the file has no building".into(),
            }
            .into());
        }
        None => {
            return Err(InputError::Ambiguous {
                path: path.to_path_buf(),
                count,
                first: buildings.iter().take(3).map(|b| b.id.clone()).collect(),
            });
        }
    };
    let cleaned = building_mesh(path, &chosen, max_faces)?;
    Ok(Input {
        format,
        building: Some(chosen.id),
        repairs: chosen.repairs,
        header,
        attributes: chosen.attributes,
        cleaned,
    })
}

/// The cleaned triangles of one building read from the CityJSON file
/// `path` (see the module documentation), refusing more than `max_faces`.
///
/// # Errors
/// [`InputError::CityJson`] when the building has no usable geometry,
/// [`InputError::Mesh`] when it has too many triangles or none survive
/// hygiene; both name the file (and the building).
pub fn building_mesh(
    path: &Path,
    building: &CityBuilding,
    max_faces: usize,
) -> Result<Cleaned, InputError> {
    let unusable = |reason: Unusable| CityJsonError::Unusable {
        path: path.to_path_buf(),
        id: building.id.clone(),
        reason,
    };
    let triangles = match &building.model {
        Ok(model) => model.triangulate().map_err(|m| unusable(m.into()))?,
        // Surfaces that make no closed planar model (open, non-manifold
        // where parts touch along an edge, or not planar) are read as
        // they are: a mesh may be all of that.
        Err(Unusable::Model(_)) if !building.surfaces.is_empty() => {
            surface_triangles(&building.surfaces)
        }
        Err(reason) => return Err(unusable(reason.clone()).into()),
    };
    if triangles.face_count() > max_faces {
        let kind = ReadErrorKind::TooManyFaces {
            faces: triangles.face_count(),
            limit: max_faces,
        };
        return Err(ReadError {
            path: path.to_path_buf(),
            location: None,
            kind,
        }
        .into());
    }
    Ok(
        mesh::clean(&PolygonMesh::from_triangles(&triangles)).map_err(|kind| ReadError {
            path: path.to_path_buf(),
            location: None,
            kind,
        })?,
    )
}

/// The surfaces' triangles, corners with equal coordinates made one
/// vertex, each surface (holes included) triangulated in its own plane.
fn surface_triangles(surfaces: &[Polygon3]) -> crate::mesh::TriangleMesh {
    use crate::mesh::VertexId;
    let mut mesh = crate::mesh::TriangleMesh::default();
    let mut index: std::collections::HashMap<[u64; 3], VertexId> = Default::default();
    let mut id = |p: &[f64; 3], mesh: &mut crate::mesh::TriangleMesh| {
        *index.entry(p.map(f64::to_bits)).or_insert_with(|| {
            mesh.positions.push(*p);
            VertexId(mesh.positions.len() as u32 - 1)
        })
    };
    let mut triangulator = crate::mesh::Triangulator::default();
    for surface in surfaces {
        let outer: Vec<VertexId> = surface.outer.iter().map(|p| id(p, &mut mesh)).collect();
        let holes: Vec<Vec<VertexId>> = surface
            .holes
            .iter()
            .map(|h| h.iter().map(|p| id(p, &mut mesh)).collect())
            .collect();
        let holes: Vec<&[VertexId]> = holes.iter().map(Vec::as_slice).collect();
        let mut triangles = std::mem::take(&mut mesh.triangles);
        triangulator.triangulate_with_holes(&mesh.positions, &outer, &holes, &mut triangles);
        mesh.triangles = triangles;
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_tells_cityjson_from_meshes() {
        let of = |name: &str| InputFormat::of(Path::new(name));
        assert_eq!(of("a.json").unwrap(), InputFormat::CityJson);
        assert_eq!(of("a.city.json").unwrap(), InputFormat::CityJson);
        assert_eq!(of("a.JSONL").unwrap(), InputFormat::CityJsonSeq);
        assert_eq!(of("a.obj").unwrap(), InputFormat::Mesh(Format::Obj));
        assert!(of("a.txt").is_err());
        assert_eq!(
            serde_json::to_string(&InputFormat::CityJsonSeq).unwrap(),
            "\"cityjsonseq\""
        );
        assert_eq!(
            serde_json::to_string(&InputFormat::Mesh(Format::Ply)).unwrap(),
            "\"ply\""
        );
    }
}
