//! The values of the real robot's error sources, each with its source. Tolerances are
//! drawn uniformly within their limits (a tolerance states limits, not a distribution;
//! uniform is the least-informed choice within them).

use serde::{Deserialize, Serialize};

use crawler_robot::ConfigError;

/// The arm's RC servos. The paper names RC servos without their model; the values are
/// those of the Hitec HS-645MG class (a standard-size analog servo of the paper's era).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ServoParams {
    /// Full width of the dead band, deg. Default 0.90: Hitec HS-645MG general
    /// specification, dead band width 8 us, at its stated 45 deg per 400 us of pulse
    /// (0.1125 deg/us): 8 x 0.1125 = 0.90 deg. The servo stops once the command is within
    /// half of it, so it rests up to 0.45 deg short of the command, on the side it came
    /// from.
    pub deadband_deg: f64,
    /// Play between the servo's output and its link, full width, deg. Default 0.62: the
    /// unloaded backlash measured on a Feetech STS3215 (Kotov, "A Low-Cost Platform for
    /// Measuring Backlash in Popular UART Servos", draft paper, 7.03 counts of 360/4096
    /// deg). No RC servo datasheet states backlash; this is the nearest published
    /// measurement of a hobby servo's gear train. The gravity load holds each link on one
    /// side of it.
    pub backlash_deg: f64,
    /// Largest offset of a servo's neutral, deg (uniform within +-). Default 0.45: a servo
    /// without feedback can be trimmed only to within its own dead band (half of 0.90 deg,
    /// above): its resting angle for one command is defined no better than that.
    pub zero_offset_limit_deg: f64,
}

impl Default for ServoParams {
    fn default() -> Self {
        Self {
            deadband_deg: 0.90,
            backlash_deg: 0.62,
            zero_offset_limit_deg: 0.45,
        }
    }
}

impl ServoParams {
    /// `Ok`, or the error naming the field within this table.
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_ranges(&[
            ("deadband_deg", self.deadband_deg, 0.0, 20.0),
            ("backlash_deg", self.backlash_deg, 0.0, 20.0),
            (
                "zero_offset_limit_deg",
                self.zero_offset_limit_deg,
                0.0,
                45.0,
            ),
        ])
    }
}

/// This robot's geometry against its description: ISO 2768-1 general tolerances, class m
/// ("medium", the default class of a machined part drawing without stated tolerances).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct KinematicParams {
    /// Each 160 mm link's length, +- mm. Default 0.5: ISO 2768-1 Table 1, class m, nominal
    /// sizes over 120 up to 400 mm.
    pub link_length_mm: f64,
    /// The 20 mm shoulder bracket's height, +- mm. Default 0.2: ISO 2768-1 Table 1, class m,
    /// over 6 up to 30 mm.
    pub shoulder_height_mm: f64,
    /// Each joint's zero (the link's direction on its hub), +- deg. Default 0.167: ISO
    /// 2768-1 Table 3, class m, angle whose shorter leg is over 120 up to 400 mm: 0 deg 10'.
    pub joint_zero_deg: f64,
    /// The sensor's scan origin on its bracket, per axis, +- mm. Default 0.2: ISO 2768-1
    /// Table 1, class m, over 6 up to 30 mm (the bracket's hole positions).
    pub sensor_mount_mm: f64,
    /// The sensor's orientation on its bracket, per axis, +- deg. Default 0.5: ISO 2768-1
    /// Table 3, class m, shorter leg over 10 up to 50 mm: 0 deg 30'.
    pub sensor_mount_deg: f64,
}

impl Default for KinematicParams {
    fn default() -> Self {
        Self {
            link_length_mm: 0.5,
            shoulder_height_mm: 0.2,
            joint_zero_deg: 10.0 / 60.0,
            sensor_mount_mm: 0.2,
            sensor_mount_deg: 0.5,
        }
    }
}

impl KinematicParams {
    /// `Ok`, or the error naming the field within this table.
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_ranges(&[
            ("link_length_mm", self.link_length_mm, 0.0, 20.0),
            ("shoulder_height_mm", self.shoulder_height_mm, 0.0, 20.0),
            ("joint_zero_deg", self.joint_zero_deg, 0.0, 10.0),
            ("sensor_mount_mm", self.sensor_mount_mm, 0.0, 20.0),
            ("sensor_mount_deg", self.sensor_mount_deg, 0.0, 10.0),
        ])
    }
}

/// The URG-04LX's systematic errors. The incidence table and the distance slope are
/// measurements (`lrf::measured_04lx`), switched as sources, not tuned here.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct LrfErrorParams {
    /// Peak-to-peak range drift while the sensor warms up, mm: at power-on every range is
    /// off by an amount drawn uniformly within +- half of it, which then settles. Default
    /// 15: Lee and Ehsani, "Comparison of two 2D laser scanners for sensing object
    /// distances, shapes, and surface patterns", Computers and Electronics in Agriculture
    /// 60 (2008): the URG-04LX's readings fluctuated 10-20 mm peak to peak and took 70 min
    /// to settle; 15 is the middle of that span.
    pub warmup_drift_pp_mm: f64,
    /// Time the drift takes to settle, min: the settling is taken as exponential, settled
    /// at 5 % of its start (three time constants). Default 70 (Lee and Ehsani, above). The
    /// curve's shape is not published for the URG-04LX: exponential is an assumption.
    pub warmup_settle_min: f64,
    /// Time from power-on to the run's start, min. Default 5: the paper does not say; a
    /// laboratory run a few minutes after switching the robot on (at 5 min the drift is
    /// 81 % of its start; a run minutes long sees it move by a few tenths of a mm).
    pub warmup_elapsed_min: f64,
    /// This unit's constant range offset, +- mm (uniform within). Default 3.1: what the
    /// datasheet's accuracy at normal incidence (+-10 mm for 60..1000 mm) leaves after the
    /// measured distance term (+-6.8 mm at the table's ends, `DISTANCE_SLOPE_MM_PER_M`),
    /// so a settled unit's systematic error at normal incidence stays within the datasheet
    /// (+-1 % beyond 1 m follows). The datasheet's figure is read as the bound of the
    /// systematic error: the repeatability (1.5..3.6 mm at 0 deg) is drawn per reading.
    pub unit_offset_limit_mm: f64,
    /// Full divergence of the beam, mrad: the spot a beam averages over, for mixed pixels.
    /// Default 10: the URG-04LX's spot of about 10 mrad, under 20 mm at 2 m (Hokuyo, as
    /// collected in the project's device reference).
    pub spot_divergence_mrad: f64,
}

impl Default for LrfErrorParams {
    fn default() -> Self {
        Self {
            warmup_drift_pp_mm: 15.0,
            warmup_settle_min: 70.0,
            warmup_elapsed_min: 5.0,
            unit_offset_limit_mm: 3.1,
            spot_divergence_mrad: 10.0,
        }
    }
}

impl LrfErrorParams {
    /// `Ok`, or the error naming the field within this table.
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_ranges(&[
            ("warmup_drift_pp_mm", self.warmup_drift_pp_mm, 0.0, 500.0),
            ("warmup_settle_min", self.warmup_settle_min, 1e-3, 10_000.0),
            ("warmup_elapsed_min", self.warmup_elapsed_min, 0.0, 1e6),
            (
                "unit_offset_limit_mm",
                self.unit_offset_limit_mm,
                0.0,
                500.0,
            ),
            (
                "spot_divergence_mrad",
                self.spot_divergence_mrad,
                0.0,
                100.0,
            ),
        ])
    }
}

/// The accelerometer's mounting.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AccelerometerErrorParams {
    /// The sensing axes' misalignment to the body about each axis, +- deg. Default 1.0:
    /// the package alignment error of +-1 deg in the data sheets of Analog Devices' analog
    /// MEMS accelerometers of the ADXL335 family (stated so for the ADXL316, Table 1); the
    /// board's own mounting in the body adds to it, so this is a lower bound.
    pub misalignment_deg: f64,
}

impl Default for AccelerometerErrorParams {
    fn default() -> Self {
        Self {
            misalignment_deg: 1.0,
        }
    }
}

impl AccelerometerErrorParams {
    /// `Ok`, or the error naming the field within this table.
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_ranges(&[("misalignment_deg", self.misalignment_deg, 0.0, 20.0)])
    }
}
