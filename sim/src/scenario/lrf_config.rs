//! The emulated URG-04LX's error and noise model as documented scenario data
//! (`[sensors.lrf]`). Each default is stated on its field, with where it comes from.

use crawler_robot::ConfigError;
use serde::Deserialize;

/// The URG-04LX's 24-bit millisecond counter wraps at this, ms (the range of
/// `clock_offset_ms`).
pub const COUNTER_WRAP_MS: u64 = 1 << 24;

/// How the emulated URG-04LX measures. Every field is optional.
///
/// The step geometry, the 20..5600 mm reporting limits and the 100 ms sweep are the
/// device's (`ScanGeometry::URG_04LX`) and not configurable; what is configured here is
/// what depends on the unit and the scene: noise, and when a return is too weak. A unit's
/// systematic errors (offset, warm-up, distance and incidence terms) are the error
/// profile's (`[profile]`), drawn per robot.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LrfConfig {
    /// Scale of the per-reading noise, whose standard deviation is the measured
    /// repeatability of a 04LX-family sensor by distance and incidence (1.5..3.6 mm head-on
    /// over 0.25..1.75 m, 3.2..5.1 mm at 80 deg; `profile::measured_04lx`). Default 1. The
    /// datasheet's +-10 mm / 1 % is accuracy, made mostly of the systematic terms, and is
    /// not drawn as noise.
    pub noise_scale: f64,
    /// Angle between the beam and the surface normal past which the return is too weak to
    /// measure and the device reports weak reflection (code 1), deg. Default 80. A diffuse
    /// surface returns power in proportion to the cosine of the incidence angle, and the
    /// 10 mrad spot smears along the surface by 1/cos: at 80 deg the return is 17 % of the
    /// head-on one and the spot 5.8 times longer, where Kneip et al. (2009) and Okubo et al.
    /// (2009) see the URG-04LX's readings drop out.
    pub grazing_limit_deg: f64,
    /// Farthest range at which a `dark` surface seen head-on still returns, m; at
    /// incidence i it returns to `dark_max_range_m * sqrt(cos i)`, and beyond the device
    /// reports weak reflection (code 1). Default 1.0: the datasheet's 4.095 m is for white
    /// paper (reflectance about 0.9); a diffuse surface returns power in proportion to
    /// reflectance x cos(i) / r^2, so a dark surface of about 1/16 of that reflectance
    /// (0.05-0.06, black paint or rubber) gives the same signal at a quarter of the range,
    /// and at an angle nearer still.
    pub dark_max_range_m: f64,
    /// Incidence below which a `shiny` surface sends its mirror reflection straight back
    /// into the receiver and the device reports a strong reflective object (code 18), deg.
    /// Default 3. No measured figure exists for the URG-04LX (Kneip et al., 2009, report
    /// faulty readings on shiny surfaces without numbers): the value is the width of a
    /// polished surface's specular lobe, an assumption.
    pub shiny_glare_deg: f64,
    /// Incidence beyond which a `shiny` surface acts as a mirror: the beam goes on to what
    /// the surface reflects, and the reading is the whole path (a point behind the shiny
    /// surface, or no return). Default 45. No measured figure exists (Kneip et al., 2009:
    /// faulty readings on shiny surfaces at high incidence): the middle of the range of
    /// incidences, an assumption. Between the two the surface reads as a matte one.
    pub shiny_mirror_deg: f64,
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
            noise_scale: 1.0,
            grazing_limit_deg: 80.0,
            dark_max_range_m: 1.0,
            shiny_glare_deg: 3.0,
            shiny_mirror_deg: 45.0,
            clock_offset_ms: 0.0,
            clock_drift_ppm: 0.0,
            mirror_phase_ms: 0.0,
        }
    }
}

impl LrfConfig {
    /// `Ok`, or the error naming the field within this table (`noise_scale`).
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        // (field, value, lowest allowed, highest allowed), both ends included.
        let ranges = [
            ("noise_scale", self.noise_scale, 0.0, 100.0),
            ("grazing_limit_deg", self.grazing_limit_deg, 0.0, 90.0),
            ("dark_max_range_m", self.dark_max_range_m, 0.0, 100.0),
            ("shiny_glare_deg", self.shiny_glare_deg, 0.0, 90.0),
            ("shiny_mirror_deg", self.shiny_mirror_deg, 0.0, 90.0),
            (
                "clock_offset_ms",
                self.clock_offset_ms,
                0.0,
                (COUNTER_WRAP_MS - 1) as f64,
            ),
            ("clock_drift_ppm", self.clock_drift_ppm, -1000.0, 1000.0),
            ("mirror_phase_ms", self.mirror_phase_ms, 0.0, 99.999),
        ];
        ConfigError::check_ranges(&ranges)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_measured_noise_and_validate() {
        let config = LrfConfig::default();
        assert_eq!(config.noise_scale, 1.0);
        assert_eq!(config.validate(), Ok(()));
    }

    #[test]
    fn an_out_of_range_or_nan_value_is_named() {
        let config = LrfConfig {
            grazing_limit_deg: 95.0,
            ..LrfConfig::default()
        };
        let validate =
            |config: &LrfConfig| config.validate().map_err(|e| e.in_table("sensors.lrf"));
        let err = validate(&config).expect_err("95 deg");
        assert_eq!(err.field, "sensors.lrf.grazing_limit_deg");
        assert_eq!(err.value, "95");
        assert!(err.expected.contains("[0, 90]"), "{err}");
        let config = LrfConfig {
            noise_scale: f64::NAN,
            ..LrfConfig::default()
        };
        let err = validate(&config).expect_err("NaN");
        assert_eq!(err.field, "sensors.lrf.noise_scale");
        assert_eq!(err.value, "NaN");
        let config = LrfConfig {
            mirror_phase_ms: 100.0,
            ..LrfConfig::default()
        };
        let err = validate(&config).expect_err("a whole period");
        assert_eq!(err.field, "sensors.lrf.mirror_phase_ms");
    }
}
