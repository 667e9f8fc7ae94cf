//! The pure-Rust backend: [`BigRational`] wraps `num_rational::BigRational`.

use std::fmt;

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{Signed, ToPrimitive, Zero};

use super::number::{Number, Sign, round_to_f64};

/// An exact rational computed in pure Rust (num-rational): the second backend.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct BigRational(pub num_rational::BigRational);

impl fmt::Display for BigRational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

fn integer(n: BigInt) -> BigRational {
    BigRational(num_rational::BigRational::from_integer(n))
}

impl Number for BigRational {
    const NAME: &'static str = "num-rational";

    fn zero() -> Self {
        BigRational(num_rational::BigRational::zero())
    }

    fn from_i64(n: i64) -> Self {
        integer(BigInt::from(n))
    }

    fn from_f64(x: f64) -> Option<Self> {
        num_rational::BigRational::from_float(x).map(BigRational)
    }

    fn parse(text: &str) -> Option<Self> {
        text.parse::<num_rational::BigRational>()
            .ok()
            .map(BigRational)
    }

    fn add(&self, other: &Self) -> Self {
        BigRational(&self.0 + &other.0)
    }

    fn sub(&self, other: &Self) -> Self {
        BigRational(&self.0 - &other.0)
    }

    fn mul(&self, other: &Self) -> Self {
        BigRational(&self.0 * &other.0)
    }

    fn div(&self, other: &Self) -> Self {
        assert!(!other.is_zero(), "exact division by zero");
        BigRational(&self.0 / &other.0)
    }

    fn neg(&self) -> Self {
        BigRational(-&self.0)
    }

    fn sign(&self) -> Sign {
        if self.0.is_zero() {
            Sign::Zero
        } else if self.0.is_negative() {
            Sign::Negative
        } else {
            Sign::Positive
        }
    }

    fn numer(&self) -> Self {
        integer(self.0.numer().clone())
    }

    fn denom(&self) -> Self {
        integer(self.0.denom().clone())
    }

    fn gcd(&self, other: &Self) -> Self {
        integer(self.0.numer().gcd(other.0.numer()))
    }

    fn lcm(&self, other: &Self) -> Self {
        integer(self.0.numer().lcm(other.0.numer()))
    }

    fn to_f64(&self) -> f64 {
        if self.0.is_zero() {
            return 0.0;
        }
        let p = self.0.numer().abs();
        let q = self.0.denom();
        let quotient = |s: i64| {
            let (num, den) = if s >= 0 {
                (&p << s as usize, q.clone())
            } else {
                (p.clone(), q << (-s) as usize)
            };
            let (m, r) = num.div_rem(&den);
            (m.to_u64().expect("quotient below 2^56"), !r.is_zero())
        };
        round_to_f64(self.0.is_negative(), p.bits(), q.bits(), quotient)
    }
}
