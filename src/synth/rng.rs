//! Portable randomness: ChaCha8 streams and distributions built from raw
//! 64-bit words with IEEE arithmetic and `libm`, so a seed gives the same
//! numbers on every platform and with any number of threads.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// What a stream is used for: each purpose draws from its own ChaCha8
/// stream of the seed, so enabling one perturbation does not change another.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Purpose {
    Shape = 1,
    Transform = 2,
    Holes = 3,
    Bumps = 4,
    Noise = 5,
    /// Surface samples of `metrics` (not the generator).
    Sampling = 6,
}

/// A deterministic random stream.
pub(crate) struct Stream(ChaCha8Rng);

impl Stream {
    /// The stream of `seed` for `purpose`.
    pub(crate) fn new(seed: u64, purpose: Purpose) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(purpose as u64);
        Self(rng)
    }

    /// Uniform in [0, 1), 53 random bits.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// A pair of independent standard normal numbers (Box–Muller, with `libm`).
    pub(crate) fn normal_pair(&mut self) -> [f64; 2] {
        let u1 = 1.0 - self.unit(); // in (0, 1]
        let u2 = self.unit();
        let r = (-2.0 * libm::log(u1)).sqrt();
        let t = 2.0 * std::f64::consts::PI * u2;
        [r * libm::cos(t), r * libm::sin(t)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let draw = |seed, purpose| {
            let mut s = Stream::new(seed, purpose);
            [s.next(), s.next()]
        };
        assert_eq!(draw(7, Purpose::Noise), draw(7, Purpose::Noise));
        assert_ne!(draw(7, Purpose::Noise), draw(8, Purpose::Noise));
        assert_ne!(draw(7, Purpose::Noise), draw(7, Purpose::Shape));
    }

    #[test]
    fn normal_numbers_have_unit_variance() {
        let mut s = Stream::new(1, Purpose::Noise);
        let n = 20_000;
        let xs: Vec<f64> = (0..n / 2).flat_map(|_| s.normal_pair()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.04, "{var}");
    }

    impl Stream {
        fn next(&mut self) -> u64 {
            self.0.next_u64()
        }
    }
}
