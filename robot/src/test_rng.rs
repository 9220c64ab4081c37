//! A small deterministic pseudo-random generator for tests, so noisy tests are reproducible
//! without a dependency.

/// A small deterministic pseudo-random generator (xorshift64), so noisy tests are
/// reproducible without a dependency.
pub(crate) struct XorShift64(u64);

impl XorShift64 {
    /// A generator seeded with `seed` (0 is replaced, xorshift cannot leave 0).
    pub(crate) fn new(seed: u64) -> Self {
        Self(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        self.0 = x;
        x
    }

    /// Uniform in [0, 1).
    pub(crate) fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1_u64 << 53) as f64
    }

    /// Uniform in [low, high).
    pub(crate) fn between(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.uniform()
    }

    /// Standard normal (Box-Muller).
    pub(crate) fn gaussian(&mut self) -> f64 {
        let radius = (-2.0 * (1.0 - self.uniform()).ln()).sqrt();
        radius * (std::f64::consts::TAU * self.uniform()).cos()
    }

    /// An isotropic normal offset with standard deviation `sigma_m` per axis, m.
    pub(crate) fn offset_m(&mut self, sigma_m: f64) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(self.gaussian(), self.gaussian(), self.gaussian()) * sigma_m
    }
}
