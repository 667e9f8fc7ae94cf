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
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("parameter {name} = {value} is out of range: {expected}")]
pub struct OutOfRange {
    /// The field.
    pub name: &'static str,
    /// The value given.
    pub value: f64,
    /// The allowed range.
    pub expected: &'static str,
}

/// The ranges parameters are checked against, each with the words an
/// [`OutOfRange`] error gives for it. NaN is in none of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Range {
    /// `> 0 and finite`.
    Positive,
    /// `>= 0 and finite`.
    NonNegative,
    /// `>= 1`.
    AtLeastOne,
    /// `in (0, 1)`.
    OpenUnit,
    /// `in (0, 1]`: a share.
    Share,
    /// `in [0, 1]`: a weight.
    Weight,
    /// `in [0, 45)`: a tolerance angle in degrees, 0 turning it off.
    SmallAngle,
    /// `in (0, 90]`: an angle between normals in degrees.
    Angle,
}

impl Range {
    fn contains(self, x: f64) -> bool {
        match self {
            Range::Positive => x.is_finite() && x > 0.0,
            Range::NonNegative => x.is_finite() && x >= 0.0,
            Range::AtLeastOne => x >= 1.0,
            Range::OpenUnit => x > 0.0 && x < 1.0,
            Range::Share => x > 0.0 && x <= 1.0,
            Range::Weight => (0.0..=1.0).contains(&x),
            Range::SmallAngle => (0.0..45.0).contains(&x),
            Range::Angle => x > 0.0 && x <= 90.0,
        }
    }

    pub(crate) fn expected(self) -> &'static str {
        match self {
            Range::Positive => "> 0 and finite",
            Range::NonNegative => ">= 0 and finite",
            Range::AtLeastOne => ">= 1",
            Range::OpenUnit => "in (0, 1)",
            Range::Share => "in (0, 1]",
            Range::Weight => "in [0, 1]",
            Range::SmallAngle => "in [0, 45)",
            Range::Angle => "in (0, 90]",
        }
    }
}

/// A parameter's check: its field, its value, its range.
pub(crate) type Check = (&'static str, f64, Range);

/// The first of `checks` (field, value, its range) that is out of range.
pub(crate) fn first_out_of_range(
    checks: impl IntoIterator<Item = Check>,
) -> Result<(), OutOfRange> {
    match checks
        .into_iter()
        .find(|&(_, value, range)| !range.contains(value))
    {
        Some((name, value, range)) => Err(OutOfRange {
            name,
            value,
            expected: range.expected(),
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_hold_their_bounds_as_their_words_say_and_never_nan() {
        let cases = [
            (Range::Positive, [0.0, f64::INFINITY], [1e-300, 5.0]),
            (Range::NonNegative, [-1e-300, f64::INFINITY], [0.0, 5.0]),
            (Range::AtLeastOne, [0.0, 0.5], [1.0, 9.0]),
            (Range::OpenUnit, [0.0, 1.0], [1e-9, 0.5]),
            (Range::Share, [0.0, 1.0 + 1e-12], [1.0, 0.5]),
            (Range::Weight, [-1e-12, 1.0 + 1e-12], [0.0, 1.0]),
            (Range::SmallAngle, [-1e-12, 45.0], [0.0, 44.9]),
            (Range::Angle, [0.0, 90.0 + 1e-12], [90.0, 1e-9]),
        ];
        for (range, outside, inside) in cases {
            for x in outside.into_iter().chain([f64::NAN]) {
                let e = first_out_of_range([("f", x, range)]).unwrap_err();
                assert_eq!(
                    (e.name, e.expected),
                    ("f", range.expected()),
                    "{range:?} {x}"
                );
            }
            for x in inside {
                assert_eq!(
                    first_out_of_range([("f", x, range)]),
                    Ok(()),
                    "{range:?} {x}"
                );
            }
        }
        // The first failing check is the one named.
        let e = first_out_of_range([
            ("a", 1.0, Range::Share),
            ("b", 2.0, Range::Share),
            ("c", 3.0, Range::Share),
        ]);
        assert_eq!(e.unwrap_err().name, "b");
    }
}
