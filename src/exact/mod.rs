//! The exact geometry kernel: exact planes, plane-triple points, lines of
//! two planes, and every sign predicate the scaffold and the arrangements
//! ask (`../shared/DESIGN.md`, "Exactness").
//!
//! **Architecture invariant.** This module is the one exactness boundary:
//! f64 becomes exact only in [`ExactPlane::from_f64`] (or its quantised
//! variant) and [`ExactPoint::from_f64`], and every determinant and sign
//! test of later stages is asked of this module. No predicate here has a
//! tolerance. Every point is the intersection of three planes
//! ([`triple_point`]); lines are never intersected with each other, since
//! the crossing of `line(a, b)` with `line(a, c)` is the point of `a, b, c`.
//!
//! The number type sits behind the [`Number`] trait with two backends,
//! `RugRational` (GMP; feature `rug`, the default) and `BigRational`
//! (pure Rust; feature `num-rational`), each present only with its
//! feature. Kernel code is generic over it;
//! [`Rational`] is the default backend.
//!
//! # Example
//!
//! ```
//! use structura::exact::{ExactPlane, Line, Rational, Sign, triple_point};
//!
//! let plane = |n: [f64; 3], d: f64| ExactPlane::<Rational>::from_f64(n, d).unwrap();
//! // A gable roof: two slopes meeting at the ridge z = 5 above y = 3, cut by the gable x = 0.
//! let south = plane([0.0, -2.0, 3.0], -15.0 + 6.0);
//! let north = plane([0.0, 2.0, 3.0], -15.0 - 6.0);
//! let gable = plane([-1.0, 0.0, 0.0], 0.0);
//! let apex = triple_point(&south, &north, &gable).unwrap();
//! assert_eq!(apex.to_f64(), [0.0, 3.0, 5.0]);
//! let ridge = Line::of(&south, &north).unwrap();
//! assert!(ridge.contains(&apex));
//! assert_eq!(gable.side(&apex), Sign::Zero);
//! ```

mod number;
pub mod filter;
mod point;
mod plane;
mod line;
mod frame;
mod region;

#[cfg(feature = "num-rational")]
mod num_backend;
#[cfg(feature = "rug")]
mod rug_backend;

pub use frame::{
    Direction2, Frame, Point2, angle_half, area_sign_filtered, cmp_angle, cmp_angle_filtered,
    cmp_turn_filtered, inside_polygon, orient2d, segments_meet, sides, twice_area_f64,
};
pub use line::Line;
pub use number::{Number, Sign};
pub(crate) use number::{cross, det3, dot};
pub use plane::{ApproxPlane, ExactPlane, Quantisation, triple_point};
pub use point::ExactPoint;
pub use region::{BoxSide, ExactBox};

#[cfg(feature = "num-rational")]
pub use num_backend::BigRational;
#[cfg(feature = "rug")]
pub use rug_backend::RugRational;

/// The default exact number type: GMP rationals when the `rug` feature is on.
#[cfg(feature = "rug")]
pub type Rational = RugRational;
/// The default exact number type: num-rational when the `rug` feature is off.
#[cfg(all(not(feature = "rug"), feature = "num-rational"))]
pub type Rational = BigRational;

#[cfg(not(any(feature = "rug", feature = "num-rational")))]
compile_error!("structura needs an exact backend: enable the `rug` or the `num-rational` feature");

#[cfg(test)]
mod tests;
