//! From a ray hit to the raw value the URG-04LX reports: the error model (which beams give
//! error codes) and the range noise (Gaussian, sigma from the datasheet), then rounding
//! to integer millimetres.
//!
//! In order: no surface within the cast limit -> no return; a surface nearer than DMIN ->
//! too close; a grazing incidence or a dark surface beyond its range -> weak reflection;
//! otherwise the true range plus noise, rounded, and checked against DMIN and DMAX as the
//! device checks its own measurement (so noise can push a wall at 5.59 m out of range).
//! A real unit's range offset (the error profile's warm-up drift) is added to every range
//! before the noise. Mixed pixels are the emulator's spot (`spot`); not modelled:
//! specular surfaces.

use crawler_robot::devices::ScanGeometry;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::error_code::LrfErrorCode;
use super::scene_caster::{RayHit, Surface};
use crate::scenario::LrfConfig;

/// Turns ray hits into raw readings.
#[derive(Debug, Clone)]
pub struct ReadingModel {
    min_range_mm: u16,
    max_range_mm: u16,
    sigma_near_m: f64,
    near_limit_m: f64,
    sigma_fraction_far: f64,
    /// Cosine of the grazing limit: smaller cosines are too weak.
    cos_grazing_limit: f64,
    dark_max_range_m: f64,
    /// Added to every true range, m (0 for the ideal device).
    offset_m: f64,
}

impl ReadingModel {
    /// The model of `config` for a device with `geometry`'s reporting limits.
    pub fn new(config: &LrfConfig, geometry: &ScanGeometry) -> Self {
        Self {
            min_range_mm: geometry.min_range_mm,
            max_range_mm: geometry.max_range_mm,
            sigma_near_m: config.noise_sigma_near_mm * 1e-3,
            near_limit_m: config.noise_near_limit_m,
            sigma_fraction_far: config.noise_sigma_fraction_far,
            cos_grazing_limit: config.grazing_limit_deg.to_radians().cos(),
            dark_max_range_m: config.dark_max_range_m,
            offset_m: 0.0,
        }
    }

    /// The same model reading every range `offset_m` long (negative: short).
    pub fn with_offset(mut self, offset_m: f64) -> Self {
        self.offset_m = offset_m;
        self
    }

    /// Standard deviation of the range noise at `range_m`, m.
    pub fn sigma_m(&self, range_m: f64) -> f64 {
        if range_m <= self.near_limit_m {
            self.sigma_near_m
        } else {
            self.sigma_fraction_far * range_m
        }
    }

    /// How far a ray must be cast so that a surface that noise can bring inside DMAX is
    /// found: DMAX plus six standard deviations there, m.
    pub fn cast_limit_m(&self) -> f32 {
        let max_range_m = f64::from(self.max_range_mm) * 1e-3;
        (max_range_m + 6.0 * self.sigma_m(max_range_m)) as f32
    }

    /// The raw value for `hit`: a distance in mm, or an error code. With `noise`, the
    /// range gets a Gaussian error drawn from it; without, the reading is exact (still
    /// rounded to whole millimetres).
    pub fn reading_mm(&self, hit: Option<RayHit>, noise: Option<&mut ChaCha8Rng>) -> u16 {
        match self.classify(hit, noise) {
            Ok(range_mm) => range_mm,
            Err(error) => error.code(),
        }
    }

    fn classify(
        &self,
        hit: Option<RayHit>,
        noise: Option<&mut ChaCha8Rng>,
    ) -> Result<u16, LrfErrorCode> {
        let hit = hit.ok_or(LrfErrorCode::NoReturn)?;
        let true_range_m = f64::from(hit.range_m);
        let min_range_m = f64::from(self.min_range_mm) * 1e-3;
        if !true_range_m.is_finite() {
            // Not a place on a surface (a degenerate ray): nothing measurable.
            return Err(LrfErrorCode::NoReturn);
        }
        if true_range_m < min_range_m {
            return Err(LrfErrorCode::TooClose);
        }
        if f64::from(hit.cos_incidence) < self.cos_grazing_limit {
            return Err(LrfErrorCode::WeakReflection);
        }
        if hit.surface == Surface::Dark && true_range_m > self.dark_max_range_m {
            return Err(LrfErrorCode::WeakReflection);
        }
        let measured_m = true_range_m
            + self.offset_m
            + match noise {
                Some(rng) => {
                    let standard: f64 = rng.sample(StandardNormal);
                    standard * self.sigma_m(true_range_m)
                }
                None => 0.0,
            };
        let measured_mm = (measured_m * 1e3).round();
        if measured_mm < f64::from(self.min_range_mm) {
            Err(LrfErrorCode::TooClose)
        } else if measured_mm > f64::from(self.max_range_mm) {
            Err(LrfErrorCode::NoReturn)
        } else {
            // In DMIN..=DMAX, so it fits a u16.
            Ok(measured_mm as u16)
        }
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    fn model() -> ReadingModel {
        ReadingModel::new(&LrfConfig::default(), &ScanGeometry::URG_04LX)
    }

    fn hit(range_m: f32, incidence_deg: f32, surface: Surface) -> Option<RayHit> {
        Some(RayHit {
            range_m,
            cos_incidence: incidence_deg.to_radians().cos(),
            surface,
        })
    }

    #[test]
    fn each_situation_gives_its_code() {
        let m = model();
        let cases = [
            (None, 0, "no surface"),
            (hit(5.7, 0.0, Surface::Bright), 0, "beyond DMAX"),
            (hit(0.01, 0.0, Surface::Bright), 19, "closer than DMIN"),
            (hit(0.0, 90.0, Surface::Bright), 19, "inside a solid"),
            (hit(f32::NAN, 0.0, Surface::Bright), 0, "a degenerate hit"),
            (hit(2.0, 80.5, Surface::Bright), 1, "grazing"),
            (
                hit(2.0, 79.5, Surface::Bright),
                2000,
                "steep but measurable",
            ),
            (hit(1.2, 0.0, Surface::Dark), 1, "dark beyond its range"),
            (hit(0.9, 0.0, Surface::Dark), 900, "dark within its range"),
            (hit(0.0204, 0.0, Surface::Bright), 20, "DMIN"),
            (hit(5.6, 0.0, Surface::Bright), 5600, "DMAX"),
            (hit(1.2344, 0.0, Surface::Bright), 1234, "rounded down"),
            (hit(1.2346, 0.0, Surface::Bright), 1235, "rounded up"),
        ];
        for (hit, expected, what) in cases {
            let raw = m.reading_mm(hit, None);
            assert_eq!(raw, expected, "{what}: {hit:?} read {raw}");
        }
    }

    #[test]
    fn sigma_is_10_mm_to_1_m_and_1_percent_beyond() {
        let m = model();
        assert_eq!(m.sigma_m(0.5), 0.01);
        assert_eq!(m.sigma_m(1.0), 0.01);
        assert!((m.sigma_m(3.0) - 0.03).abs() < 1e-12);
        let limit_m = m.cast_limit_m();
        assert!((limit_m - 5.936).abs() < 1e-4, "cast limit {limit_m} m");
    }

    #[test]
    fn noisy_readings_have_the_datasheet_spread_and_no_bias() {
        let m = model();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for (range_m, sigma_mm) in [(0.5_f32, 10.0), (3.0, 30.0)] {
            let n = 20_000;
            let errors_mm: Vec<f64> = (0..n)
                .map(|_| {
                    let raw = m.reading_mm(hit(range_m, 0.0, Surface::Bright), Some(&mut rng));
                    f64::from(raw) - f64::from(range_m) * 1e3
                })
                .collect();
            let mean_mm = errors_mm.iter().sum::<f64>() / n as f64;
            let std_mm = (errors_mm.iter().map(|e| (e - mean_mm).powi(2)).sum::<f64>()
                / (n - 1) as f64)
                .sqrt();
            println!("{range_m} m: mean error {mean_mm:.3} mm, std {std_mm:.3} mm");
            assert!(
                mean_mm.abs() < 0.5,
                "mean error {mean_mm} mm at {range_m} m"
            );
            assert!(
                (std_mm / sigma_mm - 1.0).abs() < 0.03,
                "std {std_mm} mm at {range_m} m, expected {sigma_mm}"
            );
        }
    }
}
