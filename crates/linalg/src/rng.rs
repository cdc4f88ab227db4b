//! SplitMix64 (Steele, Lea and Flood 2014): a tiny, fast, seeded generator of good quality.
//!
//! Self-contained, so that ik-solver's random restarts and the test kit's random robots draw
//! reproducible numbers from a seed without a random-number dependency.

/// SplitMix64: 64 random bits per step from a 64-bit state.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1): the top 53 bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// Uniform in [lo, hi) (finite `lo` ≤ `hi`; also where `hi − lo` overflows, e.g. limits
    /// of ±1.7e308).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let (width, u) = (hi - lo, self.unit());
        if width.is_finite() { lo + width * u } else { lo * (1.0 - u) + hi * u }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_numbers_in_range() {
        let (mut a, mut b) = (SplitMix64::new(42), SplitMix64::new(42));
        for _ in 0..1000 {
            assert_eq!(a.next_u64(), b.next_u64());
            let u = a.uniform(-2.0, 3.0);
            assert!((-2.0..3.0).contains(&u));
            b.unit();
        }
        // a range wider than the largest f64: still finite, inside it
        let mut c = SplitMix64::new(7);
        for _ in 0..1000 {
            let u = c.uniform(-f64::MAX, f64::MAX);
            assert!(u.is_finite() && (-f64::MAX..=f64::MAX).contains(&u), "{u}");
        }
        // the published first output of seed 0
        assert_eq!(SplitMix64::new(0).next_u64(), 0xE220_A839_7B1D_CDAF);
    }
}
