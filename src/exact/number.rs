//! The narrow number trait of the exact kernel, and correctly rounded
//! conversion to f64 shared by its backends.

use std::cmp::Ordering;
use std::fmt::{Debug, Display};
use std::hash::Hash;

/// The sign of an exact value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub enum Sign {
    /// Less than zero.
    Negative,
    /// Exactly zero.
    Zero,
    /// Greater than zero.
    Positive,
}

impl Sign {
    /// The sign of an ordering against zero.
    pub fn of(ordering: Ordering) -> Sign {
        match ordering {
            Ordering::Less => Sign::Negative,
            Ordering::Equal => Sign::Zero,
            Ordering::Greater => Sign::Positive,
        }
    }

    /// The opposite sign.
    pub fn flip(self) -> Sign {
        match self {
            Sign::Negative => Sign::Positive,
            Sign::Zero => Sign::Zero,
            Sign::Positive => Sign::Negative,
        }
    }
}

/// An exact rational number: what the kernel computes with.
///
/// Values are always in canonical form (reduced, positive denominator), so
/// `Eq` and `Hash` are equality of values. Two implementations exist:
/// `RugRational` (GMP, feature `rug`, the default) and `BigRational` (pure
/// Rust, feature `num-rational`), each present only with its feature;
/// they give identical results.
pub trait Number: Clone + Eq + Ord + Hash + Debug + Display + Send + Sync + 'static {
    /// The backend's name, for reports and benchmarks.
    const NAME: &'static str;

    /// Zero.
    fn zero() -> Self;
    /// The integer `n`.
    fn from_i64(n: i64) -> Self;
    /// The exact value of a finite f64 (every finite f64 is a dyadic rational); None for NaN and infinities.
    fn from_f64(x: f64) -> Option<Self>;
    /// Parses `p` or `p/q` in decimal, as `Display` writes it.
    fn parse(text: &str) -> Option<Self>;

    /// `self + other`.
    fn add(&self, other: &Self) -> Self;
    /// `self − other`.
    fn sub(&self, other: &Self) -> Self;
    /// `self × other`.
    fn mul(&self, other: &Self) -> Self;
    /// `self ÷ other`.
    ///
    /// # Panics
    /// When `other` is zero (a broken invariant of the caller: every division
    /// in the kernel is by a determinant already tested non-zero).
    fn div(&self, other: &Self) -> Self;
    /// `−self`.
    fn neg(&self) -> Self;
    /// The sign.
    fn sign(&self) -> Sign;

    /// The numerator of the reduced form (an integer).
    fn numer(&self) -> Self;
    /// The denominator of the reduced form (a positive integer).
    fn denom(&self) -> Self;
    /// The greatest common divisor of two integers (non-negative).
    fn gcd(&self, other: &Self) -> Self;
    /// The least common multiple of two integers (non-negative).
    fn lcm(&self, other: &Self) -> Self;

    /// The nearest f64 (ties to even); ±∞ beyond the f64 range.
    fn to_f64(&self) -> f64;

    /// Whether the value is zero.
    fn is_zero(&self) -> bool {
        self.sign() == Sign::Zero
    }

    /// The point where `a·x + b·y + c·z + d = 0` for each of the three
    /// rows `[a, b, c, d]`, by Cramer's rule, or None when its
    /// determinant is zero. `rows` holds integers (a plane's canonical
    /// coefficients), so a backend may compute the determinants in integer
    /// arithmetic and reduce once per coordinate; the result is the same
    /// exact point.
    fn solve3(rows: [&[Self; 4]; 3]) -> Option<[Self; 3]> {
        cramer(rows)
    }
}

/// `u × v`.
pub(crate) fn cross<N: Number>(u: &[N; 3], v: &[N; 3]) -> [N; 3] {
    let c = |i: usize, j: usize| u[i].mul(&v[j]).sub(&u[j].mul(&v[i]));
    [c(1, 2), c(2, 0), c(0, 1)]
}

/// `u · v`.
pub(crate) fn dot<N: Number>(u: &[N; 3], v: &[N; 3]) -> N {
    u[0].mul(&v[0]).add(&u[1].mul(&v[1])).add(&u[2].mul(&v[2]))
}

/// The 3 × 3 determinant of rows `r`.
pub(crate) fn det3<N: Number>(r: [[&N; 3]; 3]) -> N {
    let minor = |i: usize, j: usize| r[1][i].mul(r[2][j]).sub(&r[1][j].mul(r[2][i]));
    r[0][0]
        .mul(&minor(1, 2))
        .sub(&r[0][1].mul(&minor(0, 2)))
        .add(&r[0][2].mul(&minor(0, 1)))
}

/// Cramer's rule for the 3 × 3 system of `rows` (see [`Number::solve3`]).
pub(crate) fn cramer<N: Number>(rows: [&[N; 4]; 3]) -> Option<[N; 3]> {
    let m = |i: usize| [&rows[i][0], &rows[i][1], &rows[i][2]];
    let det = det3([m(0), m(1), m(2)]);
    if det.is_zero() {
        return None;
    }
    let minus_d = rows.map(|row| row[3].neg());
    let coordinate = |column: usize| {
        let replaced = |i: usize| {
            let mut row = m(i);
            row[column] = &minus_d[i];
            row
        };
        det3([replaced(0), replaced(1), replaced(2)]).div(&det)
    };
    Some([coordinate(0), coordinate(1), coordinate(2)])
}

/// Rounds `±p / q` (p, q > 0 integers of `p_bits` and `q_bits` significant
/// bits) to the nearest f64, ties to even. `quotient(s)` must return
/// `⌊p · 2^s / q⌋` (which has at most 56 bits) and whether the division
/// left a remainder.
pub(crate) fn round_to_f64(
    negative: bool,
    p_bits: u64,
    q_bits: u64,
    quotient: impl Fn(i64) -> (u64, bool),
) -> f64 {
    let e0 = p_bits as i64 - q_bits as i64;
    // p/q lies in [2^(e0-1), 2^(e0+1)), so m = ⌊p·2^s/q⌋ lies in [2^54, 2^56).
    let s = 55 - e0;
    let (m, inexact) = quotient(s);
    let m_bits = 64 - m.leading_zeros() as i64;
    let exponent = m_bits - 1 - s; // p/q ∈ [2^exponent, 2^(exponent+1))
    let magnitude = if exponent > 1023 {
        f64::INFINITY
    } else if exponent < -1075 {
        0.0
    } else {
        let precision = (exponent + 1075).min(53); // significand bits available
        let drop = m_bits - precision;
        let kept = m >> drop;
        let rest = m & ((1u64 << drop) - 1);
        let half = 1u64 << (drop - 1);
        let up = rest > half || (rest == half && (inexact || kept & 1 == 1));
        scale(kept + up as u64, drop - s)
    };
    if negative { -magnitude } else { magnitude }
}

/// `m · 2^e` for m ≤ 2^53 and −1074 ≤ e ≤ 971: exact, since the caller
/// rounded `m` to the bits the result's binade holds (overflow gives ∞).
fn scale(m: u64, e: i64) -> f64 {
    debug_assert!((-1074..=971).contains(&e));
    let power = if e >= -1022 {
        f64::from_bits(((e + 1023) as u64) << 52)
    } else {
        f64::from_bits(1u64 << (e + 1074))
    };
    m as f64 * power
}
