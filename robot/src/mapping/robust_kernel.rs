//! Robust kernels: how much a correspondence counts as its residual grows past what the
//! sensor's noise explains (iteratively reweighted least squares).

use serde::{Deserialize, Serialize};

/// The weight of a correspondence as a function of its residual in units of its expected
/// standard deviation `u = r / sigma` ([`RangeNoise`](super::RangeNoise)). `scale` is in
/// those units too, so the kernel follows the sensor model and not a distance picked for
/// one scene.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RobustKernel {
    /// Plain least squares: every correspondence within the distance counts fully.
    LeastSquares,
    /// Huber: quadratic up to `scale`, linear beyond (weight `scale / |u|`). Convex, so it
    /// never loses the basin least squares has. Huber's 95 %-efficiency constant is 1.345.
    Huber {
        /// Knee, in standard deviations; > 0.
        scale: f64,
    },
    /// Cauchy (Lorentzian): weight `1 / (1 + (u / scale)²)`; residuals far past `scale`
    /// fade without being cut. 2.385 is its 95 %-efficiency constant.
    Cauchy {
        /// Scale, in standard deviations; > 0.
        scale: f64,
    },
    /// Tukey's biweight: weight `(1 - (u / scale)²)²` inside `scale`, zero beyond: a
    /// correspondence past `scale` does not count at all. 4.685 is its 95 %-efficiency
    /// constant.
    Tukey {
        /// Cut-off, in standard deviations; > 0.
        scale: f64,
    },
}

impl Default for RobustKernel {
    fn default() -> Self {
        Self::Cauchy { scale: 2.385 }
    }
}

impl RobustKernel {
    /// The weight, in [0, 1], of a residual of `u` standard deviations.
    pub fn weight(self, u: f64) -> f64 {
        match self {
            Self::LeastSquares => 1.0,
            Self::Huber { scale } => {
                let u = u.abs();
                if u <= scale { 1.0 } else { scale / u }
            }
            Self::Cauchy { scale } => 1.0 / (1.0 + (u / scale).powi(2)),
            Self::Tukey { scale } => {
                let x = u / scale;
                if x.abs() < 1.0 {
                    (1.0 - x * x).powi(2)
                } else {
                    0.0
                }
            }
        }
    }

    /// The kernel's scale, if it has one.
    pub fn scale(self) -> Option<f64> {
        match self {
            Self::LeastSquares => None,
            Self::Huber { scale } | Self::Cauchy { scale } | Self::Tukey { scale } => Some(scale),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_one_at_zero_and_fall_as_documented() {
        for kernel in [
            RobustKernel::LeastSquares,
            RobustKernel::Huber { scale: 1.345 },
            RobustKernel::Cauchy { scale: 2.385 },
            RobustKernel::Tukey { scale: 4.685 },
        ] {
            assert_eq!(kernel.weight(0.0), 1.0, "{kernel:?}");
        }
        assert!((RobustKernel::Huber { scale: 2.0 }.weight(-4.0) - 0.5).abs() < 1e-12);
        assert!((RobustKernel::Cauchy { scale: 2.0 }.weight(2.0) - 0.5).abs() < 1e-12);
        assert_eq!(RobustKernel::Tukey { scale: 3.0 }.weight(3.0), 0.0);
        assert!((RobustKernel::Tukey { scale: 2.0 }.weight(1.0) - 0.5625).abs() < 1e-12);
    }
}
