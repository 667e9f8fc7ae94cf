//! The analysis' own parameters: planarity, segmentation, structure and
//! supporting planes (thesis §3.2). [`crate::pipeline::params::Params`]
//! keeps them as its top-level fields (so parameter files name them
//! `k_ring`, `importance`, … with `closing.share` and `closing.cap_share`)
//! and hands them to the analysis as this struct
//! ([`Params::analysis`](crate::pipeline::params::Params::analysis)); the
//! fields' documentation is there.

use serde::{Deserialize, Serialize};

use crate::geometry::{Check, Distance, OutOfRange, Range, first_out_of_range};

/// What planarity, segmentation, structure and the supporting planes read
/// (each field is documented on [`Params`](crate::pipeline::params::Params)
/// under the same name).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalysisParams {
    /// Size of the vertex neighbourhood for planarity and seed planes, in edges.
    pub k_ring: usize,
    /// Largest distance of a face's vertices from a region's plane for the face to join it.
    pub distance: Distance,
    /// A region's plane is fitted only to faces within this angle of its normal, in degrees.
    pub fit_angle_degrees: f64,
    /// Least area of an important region, as a share of its building's surface area.
    pub importance: f64,
    /// Refinement merges regions whose normals differ by less than this angle, in degrees.
    pub merge_angle_degrees: f64,
    /// Refinement merges regions when this share of one lies within the distance of the other.
    pub merge_fraction: f64,
    /// Important regions within this distance of one plane get that one supporting plane.
    pub coplanar: Distance,
    /// Opposite coplanar classes within this distance get one plane, oriented each its own way.
    pub opposite_coplanar: Distance,
    /// Supporting planes within this angle of vertical or horizontal are snapped to it, in degrees.
    pub snap_angle_degrees: f64,
    /// Closing planes: regions under the importance threshold that may close what important planes start.
    pub closing: ClosingParams,
}

impl Default for AnalysisParams {
    fn default() -> Self {
        AnalysisParams {
            k_ring: 3,
            distance: Distance::MeanEdgeLength(1.0),
            fit_angle_degrees: 20.0,
            importance: 0.01,
            merge_angle_degrees: 10.0,
            merge_fraction: 0.2,
            coplanar: Distance::MeanEdgeLength(0.25),
            opposite_coplanar: Distance::MeanEdgeLength(0.025),
            snap_angle_degrees: 1.0,
            closing: ClosingParams::default(),
        }
    }
}

impl AnalysisParams {
    /// Checks every field (`closing` first, the order of
    /// [`Params::validate`](crate::pipeline::params::Params::validate)).
    ///
    /// # Errors
    /// The first field out of range, named as in a parameter file.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        self.closing.validate()?;
        first_out_of_range(self.checks())
    }

    /// Each checked field with its value and range ([`ClosingParams`]'s
    /// apart).
    pub(crate) fn checks(&self) -> Vec<Check> {
        let (distance_name, distance) = self
            .distance
            .named(["distance.mean_edge_length", "distance.absolute"]);
        let (coplanar_name, coplanar) = self
            .coplanar
            .named(["coplanar.mean_edge_length", "coplanar.absolute"]);
        let (opposite_name, opposite) = self.opposite_coplanar.named([
            "opposite_coplanar.mean_edge_length",
            "opposite_coplanar.absolute",
        ]);
        vec![
            ("k_ring", self.k_ring as f64, Range::AtLeastOne),
            (distance_name, distance, Range::Positive),
            ("importance", self.importance, Range::OpenUnit),
            ("fit_angle_degrees", self.fit_angle_degrees, Range::Angle),
            (
                "merge_angle_degrees",
                self.merge_angle_degrees,
                Range::Angle,
            ),
            ("merge_fraction", self.merge_fraction, Range::Share),
            (coplanar_name, coplanar, Range::NonNegative),
            (opposite_name, opposite, Range::NonNegative),
            (
                "snap_angle_degrees",
                self.snap_angle_degrees,
                Range::SmallAngle,
            ),
        ]
    }
}

/// Closing planes (issue 19's decision 3): regions under the importance
/// threshold that join the structure graph so that selection can close
/// what an important plane starts (a dormer's walls beside its important
/// top, a chimney's top among its walls). Both shares are of the
/// importance threshold at the default importance or above (a finer
/// `importance` does not lower them; see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClosingParams {
    /// Least area of a clean region bordering important ones, in (0, 1]
    /// (default 0.1, the tenth; 1 takes none).
    pub share: f64,
    /// Least area of a cap, a clean region whose every neighbour is a
    /// clean node, in (0, 1] (default 0.01; 1 takes none).
    pub cap_share: f64,
}

impl Default for ClosingParams {
    fn default() -> Self {
        ClosingParams {
            share: 0.1,
            cap_share: 0.01,
        }
    }
}

impl ClosingParams {
    /// Checks both shares (in (0, 1]).
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), OutOfRange> {
        first_out_of_range(self.checks())
    }

    /// Each checked field with its value and range.
    pub(crate) fn checks(&self) -> Vec<Check> {
        vec![
            ("closing.share", self.share, Range::Share),
            ("closing.cap_share", self.cap_share, Range::Share),
        ]
    }
}
