//! The property tests' small helpers: a seeded SplitMix64 generator for the instances a proptest
//! seed stands for, and the relative difference the cost checks use. Each test crate includes
//! this file with `#[path = "…/testing/random.rs"] mod random;`.
#![allow(dead_code)] // each test crate uses a part

/// The relative difference of two costs (absolute below 1).
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1.0)
}

/// SplitMix64.
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    #[allow(clippy::cast_precision_loss)]
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// `n` friction factors in `[0.2, 3.2)`, about 5 % of them NaN (no data).
    #[allow(clippy::cast_possible_truncation)]
    pub fn friction_factors(&mut self, n: usize) -> Vec<f32> {
        (0..n)
            .map(|_| {
                if self.unit() < 0.05 {
                    f32::NAN
                } else {
                    0.2 + (self.unit() * 3.0) as f32
                }
            })
            .collect()
    }

    /// Uniform in `0..n` (`n > 0`).
    #[allow(clippy::cast_possible_truncation)]
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}
