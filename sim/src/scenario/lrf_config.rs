//! The emulated URG-04LX's error and noise model as documented scenario data
//! (`[sensors.lrf]`). Each default is stated on its field, with where it comes from.

use serde::Deserialize;

/// The URG-04LX's 24-bit millisecond counter wraps at this, ms (the range of
/// `clock_offset_ms`).
pub const COUNTER_WRAP_MS: u64 = 1 << 24;

/// How the emulated URG-04LX measures. Every field is optional.
///
/// The step geometry, the 20..5600 mm reporting limits and the 100 ms sweep are the
/// device's (`ScanGeometry::URG_04LX`) and not configurable; what is configured here is
/// what depends on the unit and the scene: noise, and when a return is too weak.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LrfConfig {
    /// Standard deviation of the range noise up to `noise_near_limit_m`, mm. Default 10:
    /// the datasheet's accuracy of +-10 mm for 60..1000 mm, read as one standard deviation.
    pub noise_sigma_near_mm: f64,
    /// Range up to which the noise is `noise_sigma_near_mm`, m. Default 1.0 (the
    /// datasheet's boundary between its two accuracy statements).
    pub noise_near_limit_m: f64,
    /// Standard deviation of the range noise beyond `noise_near_limit_m`, as a fraction of
    /// the range. Default 0.01: the datasheet's +-1 % of range for 1000..4095 mm (continuous
    /// with the near value at 1 m).
    pub noise_sigma_fraction_far: f64,
    /// Angle between the beam and the surface normal past which the return is too weak to
    /// measure and the device reports weak reflection (code 1), deg. Default 80. A diffuse
    /// surface returns power in proportion to the cosine of the incidence angle, and the
    /// 10 mrad spot smears along the surface by 1/cos: at 80 deg the return is 17 % of the
    /// head-on one and the spot 5.8 times longer, where Kneip et al. (2009) and Okubo et al.
    /// (2009) see the URG-04LX's readings drop out.
    pub grazing_limit_deg: f64,
    /// Farthest range at which a surface the scenario marks `dark` still returns, m; beyond,
    /// the device reports weak reflection (code 1). Default 1.0: the datasheet's 4.095 m is
    /// for white paper (reflectance about 0.9); returned power falls as reflectance / r^2,
    /// so a dark surface of about 1/16 of that reflectance (0.05-0.06, black paint or
    /// rubber) gives the same signal at a quarter of the range.
    pub dark_max_range_m: f64,
    /// The device counter's reading when the run starts, ms (0..2^24). Default 0. A unit
    /// powered up an arbitrary time before reads anything; set it near 2^24 to see the
    /// counter wrap.
    pub clock_offset_ms: f64,
    /// How fast the device counter runs against true time, parts per million (positive:
    /// fast). Default 0, the exact twin.
    pub clock_drift_ppm: f64,
    /// Where the mirror stands when the run starts: the first scan starts this long after
    /// time zero, ms, in [0, 100). Default 0. A real unit's mirror turns from power-on, so
    /// its phase against the robot's motion is a matter of chance: the moving runs' scans
    /// fall a fraction of a period earlier or later, which moves each scan's pose and
    /// height (`twin study --set sensors.lrf.mirror_phase_ms=...` shows by how much).
    pub mirror_phase_ms: f64,
}

impl Default for LrfConfig {
    fn default() -> Self {
        Self {
            noise_sigma_near_mm: 10.0,
            noise_near_limit_m: 1.0,
            noise_sigma_fraction_far: 0.01,
            grazing_limit_deg: 80.0,
            dark_max_range_m: 1.0,
            clock_offset_ms: 0.0,
            clock_drift_ppm: 0.0,
            mirror_phase_ms: 0.0,
        }
    }
}

impl LrfConfig {
    /// `Ok`, or the dotted field (under `prefix`) and what is wrong with it.
    pub(crate) fn validate(&self, prefix: &str) -> Result<(), (String, String)> {
        // (field, value, lowest allowed, highest allowed), both ends included.
        let ranges = [
            ("noise_sigma_near_mm", self.noise_sigma_near_mm, 0.0, 1000.0),
            ("noise_near_limit_m", self.noise_near_limit_m, 0.0, 10.0),
            (
                "noise_sigma_fraction_far",
                self.noise_sigma_fraction_far,
                0.0,
                0.5,
            ),
            ("grazing_limit_deg", self.grazing_limit_deg, 0.0, 90.0),
            ("dark_max_range_m", self.dark_max_range_m, 0.0, 100.0),
            (
                "clock_offset_ms",
                self.clock_offset_ms,
                0.0,
                (COUNTER_WRAP_MS - 1) as f64,
            ),
            ("clock_drift_ppm", self.clock_drift_ppm, -1000.0, 1000.0),
            ("mirror_phase_ms", self.mirror_phase_ms, 0.0, 99.999),
        ];
        crate::profile::check_ranges(prefix, &ranges)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_the_datasheet_and_validate() {
        let config = LrfConfig::default();
        assert_eq!(config.noise_sigma_near_mm, 10.0);
        assert_eq!(config.noise_sigma_fraction_far, 0.01);
        assert_eq!(config.validate("sensors.lrf"), Ok(()));
    }

    #[test]
    fn an_out_of_range_or_nan_value_is_named() {
        let config = LrfConfig {
            grazing_limit_deg: 95.0,
            ..LrfConfig::default()
        };
        let (field, detail) = config.validate("sensors.lrf").expect_err("95 deg");
        assert_eq!(field, "sensors.lrf.grazing_limit_deg");
        assert!(detail.contains("[0, 90]"), "{detail}");
        let config = LrfConfig {
            noise_sigma_near_mm: f64::NAN,
            ..LrfConfig::default()
        };
        let (field, _) = config.validate("sensors.lrf").expect_err("NaN");
        assert_eq!(field, "sensors.lrf.noise_sigma_near_mm");
        let config = LrfConfig {
            mirror_phase_ms: 100.0,
            ..LrfConfig::default()
        };
        let (field, _) = config.validate("sensors.lrf").expect_err("a whole period");
        assert_eq!(field, "sensors.lrf.mirror_phase_ms");
    }
}
