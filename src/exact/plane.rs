//! Exact planes `a·x + b·y + c·z + d = 0`, kept as coprime integers, and
//! the point of three planes.

use super::number::{Number, Sign};
use super::point::ExactPoint;

/// An oriented plane `a·x + b·y + c·z + d = 0` with exact coefficients.
///
/// **Invariant:** the coefficients are coprime integers and `(a, b, c) ≠ 0`.
/// This is the canonical form of the oriented plane (scaling by a positive
/// factor changes nothing), so two `ExactPlane`s are equal exactly when they
/// are the same oriented plane. The positive side is where the expression is
/// positive, the side the normal `(a, b, c)` points to.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExactPlane<N> {
    coefficients: [N; 4],
}

/// A plane's coefficients rounded to f64, for a filter in front of
/// [`ExactPlane::side`]: [`ApproxPlane::side`] answers only when the
/// exact value at the point is provably non-zero, and then with its sign
/// ([`ExactPlane::side_filtered`] falls back to the exact test otherwise).
///
/// The bound: every coefficient and coordinate is the correctly rounded
/// f64 of the exact value (relative error at most `u = 2^-53`), and the
/// evaluation `a·x + b·y + c·z + d` takes three products and three sums,
/// so the computed value differs from the exact one by at most
/// `8u · (|a·x| + |b·y| + |c·z| + |d|)` (the standard bound
/// `γ_5 · Σ|terms|` with room to spare), plus `(|a| + |b| + |c| + 1) ·
/// 2^-1000` for coordinates and products below the normal range (whose
/// rounding error is absolute, at most `2^-1075`). A value beyond that bound has the exact value's sign.
/// Non-finite intermediate values never decide.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproxPlane {
    coefficients: [f64; 4],
}

impl ApproxPlane {
    /// The f64 rounding of `plane`'s coefficients.
    pub fn of<N: Number>(plane: &ExactPlane<N>) -> ApproxPlane {
        ApproxPlane {
            coefficients: plane.coefficients.clone().map(|c| c.to_f64()),
        }
    }

    /// The side of the plane the point whose coordinates round to `p`
    /// lies on, when the bound proves it; None otherwise.
    pub fn side(&self, p: [f64; 3]) -> Option<Sign> {
        let [a, b, c, d] = self.coefficients;
        let terms = [a * p[0], b * p[1], c * p[2], d];
        let value = terms[0] + terms[1] + terms[2] + terms[3];
        let magnitude: f64 = terms.iter().map(|t| t.abs()).sum();
        let tiny = (a.abs() + b.abs() + c.abs() + 1.0) * f64::powi(2.0, -1000);
        super::filter::sign_beyond(value, 4.0 * f64::EPSILON * magnitude + tiny)
    }

    /// The normal's f64 components, with their rounding bounds.
    pub fn normal_bounded(&self) -> [super::filter::Bounded; 3] {
        [0, 1, 2].map(|i| super::filter::Bounded::rounded(self.coefficients[i]))
    }
}

/// Quantisation of fitted planes to a grid, so exact numbers stay small.
///
/// The plane is scaled to a unit normal; each normal component is rounded
/// to a multiple of `2^-normal_bits` and the offset to a multiple of
/// `2^-offset_bits` (model units). What it changes: with
/// `η = 0.87 · 2^-normal_bits` (half a grid cell's diagonal, bounding the
/// change of the normal vector) and `ε = 2^-(offset_bits + 1)`, every point
/// of the original plane within distance `R` of the origin lies within
/// `(η·R + ε) / (1 − η)` of the quantised plane. With the defaults
/// (`normal_bits = 24`, `offset_bits = 20`): 4.8e-7 units near the origin,
/// 5.2e-5 units at 1 km. Keep coordinates near the origin (translate the
/// model first) to keep this small. The coefficients then fit in about
/// `normal_bits + log2(|offset|) + offset_bits` bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Quantisation {
    /// Bits after the binary point kept in each unit-normal component.
    pub normal_bits: u32,
    /// Bits after the binary point kept in the offset.
    pub offset_bits: u32,
}

impl Default for Quantisation {
    fn default() -> Self {
        Quantisation {
            normal_bits: 24,
            offset_bits: 20,
        }
    }
}

impl<N: Number> ExactPlane<N> {
    /// The plane with these coefficients, brought to canonical form; None
    /// when `(a, b, c) = 0`.
    pub fn from_coefficients(coefficients: [N; 4]) -> Option<Self> {
        if coefficients[..3].iter().all(Number::is_zero) {
            return None;
        }
        let lcm = coefficients
            .iter()
            .fold(N::from_i64(1), |l, c| l.lcm(&c.denom()));
        let integers = coefficients.map(|c| c.mul(&lcm));
        let gcd = integers.iter().fold(N::zero(), |g, c| g.gcd(c));
        Some(ExactPlane {
            coefficients: integers.map(|c| c.div(&gcd)),
        })
    }

    /// The plane `normal · x + offset = 0`, converted exactly: every finite
    /// f64 is a rational, so nothing is rounded. None for a zero or
    /// non-finite normal or a non-finite offset.
    ///
    /// This is one of the two places where f64 becomes exact (with
    /// [`ExactPoint::from_f64`]).
    pub fn from_f64(normal: [f64; 3], offset: f64) -> Option<Self> {
        let [a, b, c] = normal;
        let coefficients = [a, b, c, offset].map(N::from_f64);
        if coefficients.iter().any(Option::is_none) {
            return None;
        }
        Self::from_coefficients(coefficients.map(|c| c.expect("checked")))
    }

    /// The plane `normal · x + offset = 0` after [`Quantisation`]: the
    /// normal is scaled to unit length and both are rounded to the grid.
    /// None when the normal is zero or anything is not finite.
    pub fn from_f64_quantised(normal: [f64; 3], offset: f64, grid: Quantisation) -> Option<Self> {
        let length = normal.iter().map(|c| c * c).sum::<f64>().sqrt();
        if !(length.is_finite() && length > 0.0 && offset.is_finite()) {
            return None;
        }
        let round = |x: f64, bits: u32| {
            (x * f64::powi(2.0, bits as i32)).round() / f64::powi(2.0, bits as i32)
        };
        let unit = normal.map(|c| round(c / length, grid.normal_bits));
        Self::from_f64(unit, round(offset / length, grid.offset_bits))
    }

    /// The axis-aligned plane `x[axis] = value`, normal `+e_axis`.
    ///
    /// # Panics
    /// When `axis > 2` or `value` is not finite.
    pub fn axis_aligned(axis: usize, value: f64) -> Self {
        let mut normal = [0.0; 3];
        normal[axis] = 1.0;
        Self::from_f64(normal, -value).expect("finite axis-aligned plane")
    }

    /// `(a, b, c, d)`.
    pub fn coefficients(&self) -> &[N; 4] {
        &self.coefficients
    }

    /// The normal `(a, b, c)`.
    pub fn normal(&self) -> [N; 3] {
        [0, 1, 2].map(|i| self.coefficients[i].clone())
    }

    /// The plane with the opposite orientation.
    pub fn flipped(&self) -> Self {
        ExactPlane {
            coefficients: self.coefficients.clone().map(|c| c.neg()),
        }
    }

    /// `a·x + b·y + c·z + d` at `p`.
    pub fn eval(&self, p: &ExactPoint<N>) -> N {
        let [a, b, c, d] = &self.coefficients;
        let [x, y, z] = &p.coords;
        a.mul(x).add(&b.mul(y)).add(&c.mul(z)).add(d)
    }

    /// Which side of the plane `p` lies on (exact).
    pub fn side(&self, p: &ExactPoint<N>) -> Sign {
        self.eval(p).sign()
    }

    /// Whether `p` lies exactly on the plane.
    pub fn contains(&self, p: &ExactPoint<N>) -> bool {
        self.eval(p).is_zero()
    }

    /// [`ExactPlane::side`], filtered: `approx` is [`ApproxPlane::of`]
    /// this plane and `p_approx` is `p.to_f64()`. The same answer, in f64
    /// when the filter can prove it ([`super::filter`]).
    pub fn side_filtered(
        &self,
        approx: &ApproxPlane,
        p: &ExactPoint<N>,
        p_approx: [f64; 3],
    ) -> Sign {
        super::filter::decide(|| approx.side(p_approx), || self.side(p))
    }

    /// [`ExactPlane::contains`], filtered as [`ExactPlane::side_filtered`].
    pub fn contains_filtered(
        &self,
        approx: &ApproxPlane,
        p: &ExactPoint<N>,
        p_approx: [f64; 3],
    ) -> bool {
        self.side_filtered(approx, p, p_approx) == Sign::Zero
    }

    /// Whether the normals of this plane and `other` are parallel (in
    /// either sense), filtered: `approx` and `other_approx` are the planes'
    /// [`ApproxPlane::of`]. The normals' cross product is zero exactly
    /// when they are; a component the filter proves non-zero answers.
    pub fn parallel_filtered(
        &self,
        approx: &ApproxPlane,
        other: &ExactPlane<N>,
        other_approx: &ApproxPlane,
    ) -> bool {
        let (u, v) = (approx.normal_bounded(), other_approx.normal_bounded());
        let sign = super::filter::decide(
            || {
                [(1, 2), (2, 0), (0, 1)].into_iter().find_map(|(i, j)| {
                    (u[i] * v[j] - u[j] * v[i])
                        .sign()
                        .filter(|s| *s != Sign::Zero)
                })
            },
            || {
                let zero = super::number::cross(&self.normal(), &other.normal())
                    .iter()
                    .all(Number::is_zero);
                if zero { Sign::Zero } else { Sign::Positive }
            },
        );
        sign == Sign::Zero
    }

    /// The coefficients rounded to f64, scaled so that the normal has unit length.
    ///
    /// Coefficients beyond f64's range (planes whose offsets corner
    /// merging chained through many exact points, [`crate::planes::corners`]) are
    /// first divided exactly by the largest normal coefficient's magnitude,
    /// so that they neither overflow nor lose their ratios.
    pub fn to_f64(&self) -> ([f64; 3], f64) {
        let [a, b, c, d] = self.coefficients.clone().map(|x| x.to_f64());
        let length = (a * a + b * b + c * c).sqrt();
        if length.is_finite() && length > 0.0 && d.is_finite() {
            return ([a / length, b / length, c / length], d / length);
        }
        let magnitude = |x: &N| {
            if x.sign() == Sign::Negative {
                x.neg()
            } else {
                x.clone()
            }
        };
        let largest = self.coefficients[..3]
            .iter()
            .map(magnitude)
            .max()
            .expect("three normal coefficients");
        let [a, b, c, d] = self.coefficients.clone().map(|x| x.div(&largest).to_f64());
        let length = (a * a + b * b + c * c).sqrt();
        ([a / length, b / length, c / length], d / length)
    }
}

/// The common point of three planes, or None when their normals are
/// linearly dependent (two parallel planes, or three through one line).
///
/// The result does not depend on the order of the planes: it is the unique
/// solution of the system, computed exactly by Cramer's rule.
pub fn triple_point<N: Number>(
    p: &ExactPlane<N>,
    q: &ExactPlane<N>,
    r: &ExactPlane<N>,
) -> Option<ExactPoint<N>> {
    let coords = N::solve3([p, q, r].map(ExactPlane::coefficients))?;
    super::filter::note_construction();
    Some(ExactPoint { coords })
}
