//! Every tunable of the modelling stages, in one serde struct: the
//! analysis' fields, and each later stage's own struct, which checks its
//! own fields ([`Params::validate`] calls them in order).
//!
//! Tolerances live here and only here (`../shared/DESIGN.md`: "Exactness:
//! where tolerances may live"). Defaults are the thesis' (Bouzas 2019,
//! §3.2). A file of parameters is TOML (`.toml`) or JSON (`.json`); fields
//! left out keep their defaults, unknown fields are refused:
//!
//! ```
//! use structura::pipeline::params::{Distance, Params};
//!
//! let p: Params = toml::from_str("distance = { absolute = 0.25 }\nimportance = 0.02").unwrap();
//! assert_eq!(p.distance, Distance::Absolute(0.25));
//! assert_eq!(p.k_ring, 3);
//! p.validate().unwrap();
//! ```

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use crate::analysis::params::AnalysisParams;
pub use crate::geometry::{Distance, OutOfRange};
pub use crate::planes::input::{Ground, InputParams};

/// Every parameter of the pipeline: the analysis' at the top level (the
/// stages read them as [`AnalysisParams`], [`Params::analysis`]), then each
/// later stage's own struct (thesis §3.2 for the analysis' defaults).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Size of the vertex neighbourhood for planarity and seed planes, in
    /// edges (default 3; thesis §3.2.1). At least 1.
    pub k_ring: usize,
    /// Largest distance of a face's vertices from a region's plane for the
    /// face to join it, in region growing and refinement (default: the mean
    /// edge length; thesis §3.2.2).
    pub distance: Distance,
    /// A region's plane is fitted only to the faces whose normal (the mean
    /// of their vertices' k-ring plane normals) was within this angle of the
    /// region's normal when they joined, in degrees, in (0, 90] (default 20;
    /// 90 fits all faces, as the thesis does). Not in the thesis: faces of a
    /// neighbouring plane within the distance threshold of an edge would
    /// otherwise tilt the plane, and on noisy meshes the region then grows
    /// across shallow edges (see [`crate::analysis::segment`]).
    pub fit_angle_degrees: f64,
    /// Least area of an important region, as a share of the surface area
    /// of its building (a group of nearby mesh components; one under this
    /// share of the largest counts against the largest; see
    /// [`crate::analysis::importance::importance_areas`]), in (0, 1) (default
    /// 0.01 = 1 %; thesis §3.2.3, where the mesh is one building; lower
    /// levels add detail at a cost in time: docs/results.md, "Plane-count
    /// scaling"). Not 0:
    /// every region of noise would be a plane; very small values are
    /// bounded by the run's time limit instead.
    pub importance: f64,
    /// Refinement merges two regions only when their normals differ by less
    /// than this angle, in degrees, in (0, 90] (default 10; thesis §3.2.2).
    pub merge_angle_degrees: f64,
    /// Refinement merges two regions only when at least this share of one
    /// region's faces lies (all three vertices) within the distance
    /// threshold of the other's plane, in (0, 1] (default 0.2; thesis §3.2.2).
    pub merge_fraction: f64,
    /// Important regions are given one supporting plane when one plane
    /// lies within this root-mean-square distance of each of their planes
    /// over their vertices (default: a quarter of the mean edge length; 0
    /// turns it off). Not in the thesis; see [`crate::analysis::supporting`].
    pub coplanar: Distance,
    /// Two classes of coplanar regions facing opposite ways (the two sides
    /// of a slab too thin to model, such as the wall that two parts of a
    /// building share) get one plane, oriented each its own way, when it
    /// lies within this root-mean-square distance of each of their planes
    /// (default: a fortieth of the mean edge length, a tenth of `coplanar`;
    /// 0 turns it off). See [`crate::analysis::supporting`].
    pub opposite_coplanar: Distance,
    /// Supporting planes whose normal lies within this angle of horizontal
    /// (walls) or vertical (flat roofs and floors) are snapped to exactly
    /// vertical or horizontal planes, with exact zero components, through
    /// their regions' centroid (default 1; 0 turns it off; see
    /// [`crate::analysis::supporting`] and docs/benchmarks.md, "Snapping walls and
    /// flat roofs").
    pub snap_angle_degrees: f64,
    /// Near-concurrent corners made exactly concurrent: corner points
    /// within the tolerance are one corner, normals within the angle of
    /// vertical, horizontal or an adjacent wall are regularised (default:
    /// a quarter of the mean edge length and 2°; see [`crate::planes::corners`]).
    pub corners: crate::planes::corners::CornerParams,
    /// Parallel, orthogonal and symmetric normals made exact, each within
    /// its angle (default: all off; see [`crate::planes::regularity`]).
    pub regularity: crate::planes::regularity::RegularityParams,
    /// Closing planes: regions under the importance threshold that may
    /// close what important planes start (default: a tenth of the
    /// threshold beside important regions, a hundredth for caps; see
    /// [`crate::analysis::structure::ClosingParams`]).
    pub closing: crate::analysis::params::ClosingParams,
    /// The exact scaffold: box margin, line extent, which plane pairs make lines.
    pub scaffold: crate::candidates::scaffold::ScaffoldParams,
    /// Face selection: the energies' weights and the solver's time limit.
    pub selection: crate::selection::SelectionParams,
    /// The ground plane added to open meshes (default `auto`).
    pub ground: Ground,
}

/// One parameter as [`describe`] lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParamInfo {
    /// Its path in a parameter file (`corners.angle_degrees`); a
    /// [`Distance`] is named by its default form (`distance.mean_edge_length`,
    /// also given as `distance.absolute`).
    pub name: &'static str,
    /// Its default, as a parameter file writes it.
    pub default: serde_json::Value,
    /// The values it takes: the range [`Params::validate`] checks, or the
    /// choices.
    pub range: &'static str,
    /// What it does.
    pub doc: &'static str,
}

/// The parameters that are choices, not numbers checked against a range:
/// their name and choices.
const CHOICES: [(&str, &str); 5] = [
    ("ground", "auto, lowest, none, or {\"at\": HEIGHT}"),
    ("scaffold.extent", "local, box, vertices"),
    ("scaffold.lines", "all, graph"),
    ("selection.method", "auto, cut, program"),
    ("selection.program_variables", "an integer >= 0"),
];

/// What each parameter does, in a line (the fields' documentation has more).
const DOCS: [(&str, &str); 27] = [
    (
        "k_ring",
        "size of the vertex neighbourhood for planarity and seed planes, in edges",
    ),
    (
        "distance.mean_edge_length",
        "largest distance of a face's vertices from a region's plane for the face to join it, in mean edge lengths (or `distance.absolute`, in model units)",
    ),
    (
        "fit_angle_degrees",
        "a region's plane is fitted to the faces whose normal was within this angle of the region's when they joined",
    ),
    (
        "importance",
        "least area of an important region, as a share of its building's surface: the detail knob",
    ),
    (
        "merge_angle_degrees",
        "refinement merges two regions only when their normals differ by less than this angle",
    ),
    (
        "merge_fraction",
        "refinement merges two regions only when at least this share of one's faces lies within the distance threshold of the other's plane",
    ),
    (
        "coplanar.mean_edge_length",
        "important regions get one supporting plane when one plane lies within this RMS distance of each (0: off)",
    ),
    (
        "opposite_coplanar.mean_edge_length",
        "the two sides of a slab too thin to model get one plane when it lies within this RMS distance of each (0: off)",
    ),
    (
        "snap_angle_degrees",
        "supporting planes within this angle of vertical or horizontal are snapped to it exactly (0: off)",
    ),
    (
        "corners.tolerance.mean_edge_length",
        "corner points within this distance are made one corner (0: off)",
    ),
    (
        "corners.angle_degrees",
        "normals within this angle of vertical, horizontal or an adjacent wall are regularised at corners",
    ),
    (
        "regularity.parallel_degrees",
        "normals within this angle of parallel are made exactly parallel (0: off)",
    ),
    (
        "regularity.orthogonal_degrees",
        "normals within this angle of orthogonal are made exactly orthogonal (0: off)",
    ),
    (
        "regularity.symmetric_degrees",
        "normals within this angle of symmetric are made exactly symmetric (0: off)",
    ),
    (
        "closing.share",
        "regions beside important ones that may close them, as a share of the importance threshold",
    ),
    (
        "closing.cap_share",
        "regions that may cap an important plane's opening (a chimney's top), as a share of the threshold",
    ),
    (
        "scaffold.box_margin",
        "how far the bounding box is enlarged on every side, relative to its diagonal",
    ),
    (
        "scaffold.extent",
        "how far lines reach: local (an adaptive partition), box (the whole box), vertices (the original's)",
    ),
    (
        "scaffold.lines",
        "which plane pairs make lines (box and vertices extents): all pairs, or the structure graph's",
    ),
    (
        "scaffold.zone_margin",
        "how far a plane's zone reaches beyond its regions' hull, in distance thresholds (local extent)",
    ),
    (
        "selection.lambda_fitting",
        "λ_f, weight of data fitting in the selection's energy",
    ),
    ("selection.lambda_coverage", "λ_c, weight of coverage"),
    (
        "selection.lambda_complexity",
        "λ_m, weight of model complexity: higher drops small details",
    ),
    (
        "selection.time_limit_seconds",
        "wall-clock budget of the whole run, reading included",
    ),
    (
        "selection.method",
        "how faces are selected: the labelling, then CBC on small parts (auto); the labelling alone (cut); CBC on every part (program)",
    ),
    (
        "selection.program_variables",
        "with auto, the largest part (in variables) CBC is run on",
    ),
    (
        "ground",
        "the ground plane added to open meshes: at the terrain or the lowest z (auto), the lowest z, none, or a height",
    ),
];

/// Every parameter with its default, its range and what it does, in
/// parameter-file order: what `structura params` and Python's
/// `structura.params()` list. Ranges come from the checks
/// [`Params::validate`] runs, defaults from [`Params::default`].
pub fn describe() -> Vec<ParamInfo> {
    let defaults = Params::default();
    let analysis = defaults.analysis();
    let checks = analysis
        .checks()
        .into_iter()
        .chain(defaults.closing.checks())
        .chain(defaults.corners.checks())
        .chain(defaults.regularity.checks())
        .chain(defaults.scaffold.checks())
        .chain(defaults.selection.checks());
    let value = serde_json::to_value(&defaults).expect("parameters serialise");
    let at = |name: &str| {
        let pointer = format!("/{}", name.replace('.', "/"));
        value.pointer(&pointer).cloned().unwrap_or_default()
    };
    let doc = |name: &str| {
        DOCS.iter()
            .find(|(n, _)| *n == name)
            .map_or("", |(_, d)| *d)
    };
    let mut out: Vec<ParamInfo> = checks
        .map(|(name, _, range)| ParamInfo {
            name,
            default: at(name),
            range: range.expected(),
            doc: doc(name),
        })
        .collect();
    out.extend(CHOICES.iter().map(|&(name, range)| ParamInfo {
        name,
        default: at(name),
        range,
        doc: doc(name),
    }));
    out
}

impl Default for Params {
    /// The analysis' defaults are [`AnalysisParams::default`]'s, each
    /// later stage's its own struct's.
    fn default() -> Self {
        let analysis = AnalysisParams::default();
        Self {
            k_ring: analysis.k_ring,
            distance: analysis.distance,
            fit_angle_degrees: analysis.fit_angle_degrees,
            importance: analysis.importance,
            merge_angle_degrees: analysis.merge_angle_degrees,
            merge_fraction: analysis.merge_fraction,
            coplanar: analysis.coplanar,
            opposite_coplanar: analysis.opposite_coplanar,
            snap_angle_degrees: analysis.snap_angle_degrees,
            corners: crate::planes::corners::CornerParams::default(),
            regularity: crate::planes::regularity::RegularityParams::default(),
            closing: analysis.closing,
            scaffold: crate::candidates::scaffold::ScaffoldParams::default(),
            selection: crate::selection::SelectionParams::default(),
            ground: Ground::Auto,
        }
    }
}

/// Why parameters could not be loaded or are out of range.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ParamsError {
    /// A parameter is out of range. Remedy: use a value in the documented
    /// range (see [`Params`]).
    #[error("parameter {name} = {value} is out of range: {expected}")]
    OutOfRange {
        /// The field.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range.
        expected: &'static str,
    },
    /// Two parameters that do not go together. Remedy: change one of them,
    /// as the message says.
    #[error("{0}")]
    Conflict(&'static str),
    /// The parameter file cannot be read. Remedy: check the path and permissions.
    #[error("{}: cannot read the parameter file: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The parameter file is not valid TOML or JSON for [`Params`]. Remedy:
    /// fix the named field (unknown fields are refused, so typos show).
    #[error("{}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// What the parser said.
        message: String,
    },
    /// The file's extension is neither `.toml` nor `.json`. Remedy: rename it.
    #[error("{}: parameter files are .toml or .json", path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
}

impl From<OutOfRange> for ParamsError {
    fn from(e: OutOfRange) -> Self {
        ParamsError::OutOfRange {
            name: e.name,
            value: e.value,
            expected: e.expected,
        }
    }
}

impl Params {
    /// What made a written model, for its file's metadata
    /// ([`crate::assembly::cityjson::Carried::lineage`]): the tool and its
    /// version, and every parameter.
    pub fn lineage(&self) -> serde_json::Value {
        serde_json::json!({
            "tool": format!("structura {}", env!("CARGO_PKG_VERSION")),
            "parameters": self,
        })
    }

    /// Checks every parameter's range, each stage's own fields by its own
    /// `validate` ([`CornerParams::validate`](crate::planes::corners::CornerParams::validate),
    /// [`RegularityParams::validate`](crate::planes::regularity::RegularityParams::validate),
    /// [`ClosingParams::validate`](crate::analysis::structure::ClosingParams::validate),
    /// [`Params::validate_analysis`],
    /// [`SelectionParams::validate`](crate::selection::SelectionParams::validate),
    /// [`ScaffoldParams::validate`](crate::candidates::scaffold::ScaffoldParams::validate)),
    /// then the parameters that must go together. The pipeline calls it
    /// once, before any stage.
    ///
    /// # Errors
    /// [`ParamsError::OutOfRange`] naming the first bad parameter, or
    /// [`ParamsError::Conflict`].
    pub fn validate(&self) -> Result<(), ParamsError> {
        self.corners.validate()?;
        self.regularity.validate()?;
        self.validate_analysis()?;
        self.selection.validate()?;
        self.scaffold.validate()?;
        if self.selection.method == crate::selection::SelectionMethod::Cut
            && self.scaffold.extent != crate::candidates::scaffold::Extent::Local
        {
            return Err(ParamsError::Conflict(
                "selection.method = cut needs scaffold.extent = local (--extent local): the box \
                 and vertices extents have no cells to label",
            ));
        }
        Ok(())
    }

    /// The analysis' parameters: the flat fields of this struct and
    /// [`Params::closing`], as the analysis reads them.
    pub fn analysis(&self) -> AnalysisParams {
        AnalysisParams {
            k_ring: self.k_ring,
            distance: self.distance,
            fit_angle_degrees: self.fit_angle_degrees,
            importance: self.importance,
            merge_angle_degrees: self.merge_angle_degrees,
            merge_fraction: self.merge_fraction,
            coplanar: self.coplanar,
            opposite_coplanar: self.opposite_coplanar,
            snap_angle_degrees: self.snap_angle_degrees,
            closing: self.closing,
        }
    }

    /// What the candidates' exact input is made with: `ground`,
    /// `merge_angle_degrees`, `importance` and `scaffold.zone_margin`.
    pub fn input(&self) -> InputParams {
        InputParams {
            ground: self.ground,
            merge_angle_degrees: self.merge_angle_degrees,
            importance: self.importance,
            zone_margin: self.scaffold.zone_margin,
        }
    }

    /// Checks the analysis' fields ([`AnalysisParams::validate`]): what
    /// segmentation checks at its entry.
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate_analysis(&self) -> Result<(), OutOfRange> {
        self.analysis().validate()
    }

    /// Reads parameters from a `.toml` or `.json` file and validates them.
    ///
    /// # Errors
    /// [`ParamsError::Io`], [`ParamsError::UnknownFormat`],
    /// [`ParamsError::Parse`] and [`ParamsError::OutOfRange`].
    pub fn from_file(path: &Path) -> Result<Self, ParamsError> {
        let text = std::fs::read_to_string(path).map_err(|source| ParamsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let parse = |message: String| ParamsError::Parse {
            path: path.to_path_buf(),
            message,
        };
        let params: Params = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => toml::from_str(&text).map_err(|e| parse(e.to_string()))?,
            Some("json") => serde_json::from_str(&text).map_err(|e| parse(e.to_string()))?,
            _ => {
                return Err(ParamsError::UnknownFormat {
                    path: path.to_path_buf(),
                });
            }
        };
        params.validate()?;
        Ok(params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `describe` lists every field of a parameter file once, each with
    /// what it does; each number's range is the one `validate` checks (a
    /// value just outside it is refused naming the field, the default
    /// passes); each choice parses.
    #[test]
    fn every_parameter_is_described_with_its_checked_range() {
        fn leaves(prefix: &str, v: &serde_json::Value, out: &mut Vec<String>) {
            match v {
                serde_json::Value::Object(map) => {
                    for (k, v) in map {
                        let name = match prefix {
                            "" => k.clone(),
                            _ => format!("{prefix}.{k}"),
                        };
                        leaves(&name, v, out);
                    }
                }
                _ => out.push(prefix.to_string()),
            }
        }
        let mut expected = Vec::new();
        leaves(
            "",
            &serde_json::to_value(Params::default()).unwrap(),
            &mut expected,
        );
        expected.sort();
        let described = describe();
        let mut names: Vec<String> = described.iter().map(|p| p.name.to_string()).collect();
        names.sort();
        assert_eq!(names, expected);
        for p in &described {
            assert!(!p.doc.is_empty(), "{}", p.name);
            assert!(!p.default.is_null(), "{}", p.name);
            let outside = match p.range {
                "> 0 and finite" | ">= 1" | "in (0, 1]" | "in (0, 90]" => 0.0,
                ">= 0 and finite" => -1.0,
                "in (0, 1)" => 1.0,
                "in [0, 1]" => 1.5,
                "in [0, 45)" => 45.0,
                _ => continue,
            };
            let mut value = serde_json::to_value(Params::default()).unwrap();
            *value
                .pointer_mut(&format!("/{}", p.name.replace('.', "/")))
                .unwrap() = match p.default.is_u64() {
                true => serde_json::json!(outside as u64),
                false => serde_json::json!(outside),
            };
            let params: Params = serde_json::from_value(value).unwrap();
            match params.validate() {
                Err(ParamsError::OutOfRange { name, .. }) => assert_eq!(name, p.name),
                other => panic!("{} = {outside}: {other:?}", p.name),
            }
        }
        Params::default().validate().unwrap();
        for (name, choices) in [
            ("ground", &["auto", "lowest", "none"][..]),
            ("scaffold.extent", &["local", "box", "vertices"]),
            ("scaffold.lines", &["all", "graph"]),
            ("selection.method", &["auto", "cut", "program"]),
        ] {
            let listed = described.iter().find(|p| p.name == name).unwrap();
            for choice in choices {
                assert!(listed.range.contains(choice), "{name}: {choice}");
                let mut value = serde_json::to_value(Params::default()).unwrap();
                *value
                    .pointer_mut(&format!("/{}", name.replace('.', "/")))
                    .unwrap() = serde_json::json!(choice);
                serde_json::from_value::<Params>(value).unwrap();
            }
        }
    }

    #[test]
    fn defaults_are_the_thesis_values_and_valid() {
        let p = Params::default();
        p.validate().unwrap();
        assert_eq!(p.k_ring, 3);
        assert_eq!(p.distance.resolve(0.5), 0.5);
        assert_eq!(
            (p.importance, p.merge_angle_degrees, p.merge_fraction),
            (0.01, 10.0, 0.2)
        );
        // Not in the thesis: a quarter of the default distance threshold.
        assert_eq!(p.coplanar, Distance::MeanEdgeLength(0.25));
    }

    /// Each stage's view takes each field from the field of its name: a
    /// file that sets every one to a value of its own gets them all back.
    #[test]
    fn the_stage_views_take_every_field_from_its_own() {
        let text = "k_ring = 5\ndistance = { absolute = 0.7 }\nfit_angle_degrees = 31.0\n\
                    importance = 0.003\nmerge_angle_degrees = 7.0\nmerge_fraction = 0.4\n\
                    coplanar = { absolute = 0.05 }\nopposite_coplanar = { absolute = 0.02 }\n\
                    snap_angle_degrees = 0.5\nground = \"lowest\"\n\
                    [closing]\nshare = 0.3\ncap_share = 0.02\n[scaffold]\nzone_margin = 1.25\n";
        let p: Params = toml::from_str(text).unwrap();
        assert_eq!(
            p.analysis(),
            AnalysisParams {
                k_ring: 5,
                distance: Distance::Absolute(0.7),
                fit_angle_degrees: 31.0,
                importance: 0.003,
                merge_angle_degrees: 7.0,
                merge_fraction: 0.4,
                coplanar: Distance::Absolute(0.05),
                opposite_coplanar: Distance::Absolute(0.02),
                snap_angle_degrees: 0.5,
                closing: crate::analysis::ClosingParams {
                    share: 0.3,
                    cap_share: 0.02,
                },
            }
        );
        assert_eq!(
            p.input(),
            InputParams {
                ground: Ground::Lowest,
                merge_angle_degrees: 7.0,
                importance: 0.003,
                zone_margin: 1.25,
            }
        );
        assert_eq!(Params::default().analysis(), AnalysisParams::default());
    }

    #[test]
    fn the_cut_selection_without_cells_is_refused() {
        let mut p = Params::default();
        p.selection.method = crate::selection::SelectionMethod::Cut;
        p.validate().unwrap();
        p.scaffold.extent = crate::candidates::scaffold::Extent::Box;
        let e = p.validate().unwrap_err();
        assert!(matches!(e, ParamsError::Conflict(_)) && e.to_string().contains("--extent local"));
        p.selection.method = crate::selection::SelectionMethod::Auto;
        p.validate().unwrap();
    }

    #[test]
    fn out_of_range_values_are_named() {
        let bad = [
            Params {
                k_ring: 0,
                ..Params::default()
            },
            Params {
                distance: Distance::Absolute(0.0),
                ..Params::default()
            },
            Params {
                distance: Distance::MeanEdgeLength(f64::NAN),
                ..Params::default()
            },
            Params {
                importance: 1.0,
                ..Params::default()
            },
            Params {
                merge_angle_degrees: 0.0,
                ..Params::default()
            },
            Params {
                merge_fraction: 1.5,
                ..Params::default()
            },
            Params {
                coplanar: Distance::Absolute(-0.1),
                ..Params::default()
            },
            Params {
                scaffold: crate::candidates::scaffold::ScaffoldParams {
                    box_margin: 0.0,
                    ..Default::default()
                },
                ..Params::default()
            },
            Params {
                scaffold: crate::candidates::scaffold::ScaffoldParams {
                    zone_margin: f64::NAN,
                    ..Default::default()
                },
                ..Params::default()
            },
            Params {
                selection: crate::selection::SelectionParams {
                    lambda_complexity: 1.5,
                    ..Default::default()
                },
                ..Params::default()
            },
        ];
        let names = bad.map(|p| match p.validate() {
            Err(ParamsError::OutOfRange { name, .. }) => name,
            other => panic!("{other:?}"),
        });
        assert_eq!(
            names,
            [
                "k_ring",
                "distance.absolute",
                "distance.mean_edge_length",
                "importance",
                "merge_angle_degrees",
                "merge_fraction",
                "coplanar.absolute",
                "scaffold.box_margin",
                "scaffold.zone_margin",
                "selection.lambda_complexity"
            ]
        );
    }

    #[test]
    fn files_load_as_toml_and_json() {
        let dir = tempfile::tempdir().unwrap();
        let toml_path = dir.path().join("p.toml");
        std::fs::write(
            &toml_path,
            "k_ring = 2\ndistance = { mean_edge_length = 1.5 }\n",
        )
        .unwrap();
        let p = Params::from_file(&toml_path).unwrap();
        assert_eq!((p.k_ring, p.distance), (2, Distance::MeanEdgeLength(1.5)));
        let json_path = dir.path().join("p.json");
        std::fs::write(
            &json_path,
            r#"{"distance": {"absolute": 0.3}, "merge_fraction": 0.5}"#,
        )
        .unwrap();
        let p = Params::from_file(&json_path).unwrap();
        assert_eq!(
            (p.distance, p.merge_fraction),
            (Distance::Absolute(0.3), 0.5)
        );
        std::fs::write(&toml_path, "k_rings = 2\n").unwrap();
        assert!(matches!(
            Params::from_file(&toml_path),
            Err(ParamsError::Parse { .. })
        ));
        std::fs::write(&toml_path, "importance = 2.0\n").unwrap();
        assert!(matches!(
            Params::from_file(&toml_path),
            Err(ParamsError::OutOfRange { .. })
        ));
        let other = dir.path().join("p.yaml");
        std::fs::write(&other, "").unwrap();
        assert!(matches!(
            Params::from_file(&other),
            Err(ParamsError::UnknownFormat { .. })
        ));
    }
}
