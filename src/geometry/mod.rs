//! Plain f64 geometry shared by the stages: vector arithmetic on `[f64; 3]`,
//! boxes, distances given in units of the mesh, and the ranges parameters
//! are checked against.

pub(crate) mod boxes;
pub(crate) mod vector;

use serde::{Deserialize, Serialize};

/// A distance parameter: a multiple of the mesh's mean edge length or an
/// absolute distance in model units (segmentation's threshold, thesis
/// §3.2.2, and the tolerances given the same way).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Distance {
    /// This multiple of the mesh's mean edge length (default: 1, the thesis' choice).
    MeanEdgeLength(f64),
    /// An absolute distance in model units.
    Absolute(f64),
}

impl Distance {
    /// The value, with the first name for a multiple and the second for an
    /// absolute distance (field names for range errors).
    pub(crate) fn named(self, names: [&'static str; 2]) -> (&'static str, f64) {
        match self {
            Distance::MeanEdgeLength(m) => (names[0], m),
            Distance::Absolute(d) => (names[1], d),
        }
    }

    /// The threshold in model units for a mesh of this mean edge length.
    pub fn resolve(self, mean_edge_length: f64) -> f64 {
        match self {
            Distance::MeanEdgeLength(multiple) => multiple * mean_edge_length,
            Distance::Absolute(d) => d,
        }
    }
}

/// A parameter outside its range: the field (its path in a parameter file,
/// as `corners.angle_degrees`), the value given and the allowed range. Each
/// stage's parameter struct checks its own fields with it;
/// [`crate::pipeline::params::ParamsError::OutOfRange`] carries it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutOfRange {
    /// The field.
    pub name: &'static str,
    /// The value given.
    pub value: f64,
    /// The allowed range.
    pub expected: &'static str,
}

/// The first of `checks` (field, value, whether it is in range, the range)
/// that is out of range.
pub(crate) fn first_out_of_range<const N: usize>(
    checks: [(&'static str, f64, bool, &'static str); N],
) -> Result<(), OutOfRange> {
    match checks.into_iter().find(|c| !c.2) {
        Some((name, value, _, expected)) => Err(OutOfRange {
            name,
            value,
            expected,
        }),
        None => Ok(()),
    }
}
