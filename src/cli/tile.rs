//! `structura info` on a CityJSON file of many buildings: a summary of
//! the tile (as `cjio info` gives one) instead of "pick one with --id".

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;
use structura::io::cityjson::{Read, Transform};

/// What `structura info TILE --json` prints.
#[derive(Serialize)]
pub struct TileSummary {
    file: String,
    format: structura::io::InputFormat,
    /// `Building` city objects.
    buildings: usize,
    /// Their `BuildingPart` children.
    parts: usize,
    /// Buildings whose surfaces make a closed planar model (the others
    /// are read as their surfaces, or cannot be used).
    closed: usize,
    /// Buildings without a usable LoD ≥ 2 geometry.
    unusable: usize,
    /// Buildings by the LoD read (`none` for those without LoD ≥ 2).
    lods: BTreeMap<String, usize>,
    /// Faces of the closed models.
    faces: usize,
    /// Buildings the reader repaired.
    repaired: usize,
    reference_system: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    transform: Option<TransformSummary>,
    /// The closed models' corners' bounding box, `[min, max]`.
    extent: Option<[[f64; 3]; 2]>,
    /// The first ids, for `--id`.
    first_ids: Vec<String>,
}

#[derive(Serialize)]
struct TransformSummary {
    scale: [f64; 3],
    translate: [f64; 3],
}

impl From<Transform> for TransformSummary {
    fn from(t: Transform) -> Self {
        TransformSummary {
            scale: t.scale,
            translate: t.translate,
        }
    }
}

impl TileSummary {
    /// The summary of what was read from `file`.
    pub fn of(file: &Path, format: structura::io::InputFormat, read: &Read) -> TileSummary {
        let mut lods = BTreeMap::new();
        let (mut closed, mut unusable, mut faces, mut repaired) = (0, 0, 0, 0);
        let mut corners = Vec::new();
        for b in &read.buildings {
            *lods
                .entry(b.lod.clone().unwrap_or_else(|| "none".into()))
                .or_insert(0) += 1;
            match &b.model {
                Ok(m) => {
                    closed += 1;
                    faces += m.faces.len();
                    corners.extend(m.vertices.iter().copied());
                }
                Err(_) if b.surfaces.is_empty() => unusable += 1,
                Err(_) => {}
            }
            repaired += usize::from(!b.repairs.is_empty());
        }
        let extent = (!corners.is_empty()).then(|| {
            let mut bounds = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
            for p in &corners {
                for i in 0..3 {
                    bounds[0][i] = bounds[0][i].min(p[i]);
                    bounds[1][i] = bounds[1][i].max(p[i]);
                }
            }
            bounds
        });
        TileSummary {
            file: file.display().to_string(),
            format,
            buildings: read.count,
            parts: read.buildings.iter().map(|b| b.parts).sum(),
            closed,
            unusable,
            lods,
            faces,
            repaired,
            reference_system: read.header.reference_system.clone(),
            transform: read.header.transform.map(Into::into),
            extent,
            first_ids: read
                .buildings
                .iter()
                .take(3)
                .map(|b| b.id.clone())
                .collect(),
        }
    }
}

impl std::fmt::Display for TileSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{} ({}, a tile: pick a building with --id)",
            self.file, self.format
        )?;
        writeln!(
            f,
            "  buildings         {} ({} parts)",
            self.buildings, self.parts
        )?;
        let lods: Vec<String> = self
            .lods
            .iter()
            .map(|(l, n)| format!("{n} × LoD {l}"))
            .collect();
        writeln!(f, "  LoD read          {}", lods.join(", "))?;
        writeln!(
            f,
            "  closed models     {} ({} faces); {} read as their surfaces, {} unusable; {} repaired",
            self.closed,
            self.faces,
            self.buildings - self.closed - self.unusable,
            self.unusable,
            self.repaired
        )?;
        let crs = self.reference_system.as_deref().unwrap_or("none");
        writeln!(f, "  reference system  {crs}")?;
        if let Some(t) = &self.transform {
            writeln!(
                f,
                "  transform         scale {:?}, translate {:?}",
                t.scale, t.translate
            )?;
        }
        if let Some([lo, hi]) = &self.extent {
            writeln!(f, "  extent            {lo:?} .. {hi:?}")?;
        }
        write!(f, "  ids               {}", self.first_ids.join(", "))?;
        if self.buildings > self.first_ids.len() {
            write!(f, ", …")?;
        }
        Ok(())
    }
}
