//! The GMP backend: [`RugRational`] wraps `rug::Rational`.

use std::fmt;

use rug::{Integer, Rational};

use super::number::{Number, Sign, round_to_f64};

/// An exact rational computed by GMP (through rug): the default backend.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RugRational(pub Rational);

impl fmt::Display for RugRational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

fn integer(n: Integer) -> RugRational {
    RugRational(Rational::from(n))
}

impl Number for RugRational {
    const NAME: &'static str = "rug";

    fn zero() -> Self {
        RugRational(Rational::new())
    }

    fn from_i64(n: i64) -> Self {
        RugRational(Rational::from(n))
    }

    fn from_f64(x: f64) -> Option<Self> {
        Rational::from_f64(x).map(RugRational)
    }

    fn parse(text: &str) -> Option<Self> {
        text.parse::<Rational>().ok().map(RugRational)
    }

    fn add(&self, other: &Self) -> Self {
        RugRational(Rational::from(&self.0 + &other.0))
    }

    fn sub(&self, other: &Self) -> Self {
        RugRational(Rational::from(&self.0 - &other.0))
    }

    fn mul(&self, other: &Self) -> Self {
        RugRational(Rational::from(&self.0 * &other.0))
    }

    fn div(&self, other: &Self) -> Self {
        assert!(!other.is_zero(), "exact division by zero");
        RugRational(Rational::from(&self.0 / &other.0))
    }

    fn neg(&self) -> Self {
        RugRational(Rational::from(-&self.0))
    }

    fn sign(&self) -> Sign {
        Sign::of(self.0.cmp0())
    }

    fn numer(&self) -> Self {
        integer(self.0.numer().clone())
    }

    fn denom(&self) -> Self {
        integer(self.0.denom().clone())
    }

    fn gcd(&self, other: &Self) -> Self {
        integer(Integer::from(self.0.numer().gcd_ref(other.0.numer())))
    }

    fn lcm(&self, other: &Self) -> Self {
        integer(Integer::from(self.0.numer().lcm_ref(other.0.numer())))
    }

    fn solve3(rows: [&[Self; 4]; 3]) -> Option<[Self; 3]> {
        if !rows
            .iter()
            .flat_map(|r| r.iter())
            .all(|c| *c.0.denom() == 1)
        {
            return super::number::cramer(rows);
        }
        let a = |i: usize, j: usize| rows[i][j].0.numer();
        // The six 2 × 2 minors of rows 1 and 2 (columns x < y), shared by
        // the four 3 × 3 determinants; products accumulate in place.
        let pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
        let minors = pairs.map(|(x, y)| {
            let mut m = Integer::from(a(1, x) * a(2, y));
            m -= a(1, y) * a(2, x);
            m
        });
        let minor = |x: usize, y: usize| {
            let k = pairs
                .iter()
                .position(|&p| p == (x.min(y), x.max(y)))
                .expect("a pair of distinct columns");
            (x > y, &minors[k])
        };
        // The determinant of columns (x, y, z) of the 3 × 4 matrix, by the
        // first row: a₀ₓ·m(y,z) − a₀ᵧ·m(x,z) + a₀₂·m(x,y).
        let det = |[x, y, z]: [usize; 3]| {
            let mut d = Integer::new();
            for (column, (swapped, m), plus) in [
                (x, minor(y, z), true),
                (y, minor(x, z), false),
                (z, minor(x, y), true),
            ] {
                if plus != swapped {
                    d += a(0, column) * m;
                } else {
                    d -= a(0, column) * m;
                }
            }
            d
        };
        let denominator = det([0, 1, 2]);
        if denominator == 0 {
            return None;
        }
        // Replacing column k by −d negates the determinant with d in its place.
        let coordinate =
            |cols: [usize; 3]| RugRational(Rational::from((-det(cols), denominator.clone())));
        Some([
            coordinate([3, 1, 2]),
            coordinate([0, 3, 2]),
            coordinate([0, 1, 3]),
        ])
    }

    fn to_f64(&self) -> f64 {
        if self.is_zero() {
            return 0.0;
        }
        let p = Integer::from(self.0.numer().abs_ref());
        let q = self.0.denom();
        let quotient = |s: i64| {
            let (num, den) = if s >= 0 {
                (Integer::from(&p << s as u32), q.clone())
            } else {
                (p.clone(), Integer::from(q << (-s) as u32))
            };
            let (m, r) = num.div_rem(den);
            (m.to_u64().expect("quotient below 2^56"), r != 0)
        };
        round_to_f64(
            self.0.cmp0().is_lt(),
            p.significant_bits() as u64,
            q.significant_bits() as u64,
            quotient,
        )
    }
}
