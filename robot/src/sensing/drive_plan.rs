//! The paper's moving mapping run (sec. VI-C) as scenario data: drive straight at a set
//! speed while the arm moves the sensor up and down, and scan every so many metres of travel.

use serde::{Deserialize, Serialize};

use crate::ConfigError;

/// How the robot drives and moves the sensor while mapping.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrivePlan {
    /// Belt speed of both tracks, m/s.
    pub speed_mps: f64,
    /// Stop after this much odometric travel, m.
    pub distance_m: f64,
    /// Scan every this much odometric travel, m. Default 0.4 (the paper's 40 cm).
    #[serde(default = "default_scan_every_m")]
    pub scan_every_m: f64,
    /// Sensor x in base_link while it moves up and down, m.
    pub sensor_x_m: f64,
    /// Lowest scan-origin height above the upper surface, mm.
    pub low_above_top_mm: f64,
    /// Highest scan-origin height above the upper surface, mm.
    pub high_above_top_mm: f64,
    /// Period of the up-and-down (triangle) motion, s; chosen against the scan interval
    /// so that the scans fall at scattered heights.
    pub period_s: f64,
    /// Control tick: arm setpoint, odometry and tilt update, s. Default 0.02.
    #[serde(default = "default_control_interval_s")]
    pub control_interval_s: f64,
    /// Time constant of the accelerometer low-pass for the tilt while driving, s.
    /// Default 0.5.
    #[serde(default = "default_tilt_time_constant_s")]
    pub tilt_time_constant_s: f64,
    /// Skid-steer effective tread over the geometric tread (see
    /// [`OdometryConfig`](crate::odometry::OdometryConfig)). Default 1.
    #[serde(default = "default_tread_factor")]
    pub effective_tread_factor: f64,
    /// Time constant of the servos' approach to a command, as the host predicts its arm
    /// from its commands without angle feedback
    /// ([`ServoResponse`](crate::kinematics::ServoResponse)), s; 0: at the rated speed
    /// until it arrives. Default 0, the twin's servos' (`physics.servo_response_s`).
    #[serde(default = "default_servo_response_s")]
    pub servo_response_s: f64,
}

fn default_scan_every_m() -> f64 {
    0.4
}
fn default_control_interval_s() -> f64 {
    0.02
}
fn default_tilt_time_constant_s() -> f64 {
    0.5
}
fn default_tread_factor() -> f64 {
    1.0
}
fn default_servo_response_s() -> f64 {
    crate::kinematics::ServoResponse::default().time_constant_s
}

impl DrivePlan {
    /// The sensor's height above the upper surface at time `t_s` into the run, m: a
    /// triangle wave from the lowest height up and back.
    pub fn height_above_top_m(&self, t_s: f64) -> f64 {
        let phase = (t_s / self.period_s).rem_euclid(1.0);
        let up_down = 1.0 - (2.0 * phase - 1.0).abs();
        (self.low_above_top_mm + (self.high_above_top_mm - self.low_above_top_mm) * up_down) * 1e-3
    }

    /// About how many scans the drive takes: one at the start and one every
    /// `scan_every_m` of odometric travel short of `distance_m` (what a run's progress
    /// counts towards; the odometry's steps may add or drop the last one).
    pub fn scan_count(&self) -> usize {
        let count = (self.distance_m / self.scan_every_m - 1e-9).ceil();
        if count.is_finite() && count >= 1.0 {
            count as usize
        } else {
            1
        }
    }

    /// Checks the numbers; the error names the field within the plan's own table
    /// (`speed_mps`), which the caller puts its table in front of.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::check_all_positive(&[
            ("speed_mps", self.speed_mps),
            ("distance_m", self.distance_m),
            ("scan_every_m", self.scan_every_m),
            ("period_s", self.period_s),
            ("control_interval_s", self.control_interval_s),
            ("tilt_time_constant_s", self.tilt_time_constant_s),
            ("effective_tread_factor", self.effective_tread_factor),
        ])?;
        if !(self.low_above_top_mm.is_finite()
            && self.high_above_top_mm.is_finite()
            && self.low_above_top_mm < self.high_above_top_mm)
        {
            return Err(ConfigError::new(
                "low_above_top_mm",
                self.low_above_top_mm,
                format!(
                    "a finite height below high_above_top_mm ({}), mm",
                    self.high_above_top_mm
                ),
            ));
        }
        if !(self.servo_response_s.is_finite() && (0.0..=1.0).contains(&self.servo_response_s)) {
            return Err(ConfigError::new(
                "servo_response_s",
                self.servo_response_s,
                "a time constant in [0, 1], s",
            ));
        }
        if !self.sensor_x_m.is_finite() {
            return Err(ConfigError::new(
                "sensor_x_m",
                self.sensor_x_m,
                "a finite position, m",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
impl DrivePlan {
    /// The corridor's drive for tests: 7 m at 0.2 m/s, a scan every 0.4 m, the sensor 140 mm
    /// ahead on a wave 50..340 mm above the upper surface.
    pub(crate) fn corridor_wave() -> Self {
        Self {
            speed_mps: 0.2,
            distance_m: 7.0,
            scan_every_m: 0.4,
            sensor_x_m: 0.14,
            low_above_top_mm: 50.0,
            high_above_top_mm: 340.0,
            period_s: 3.1,
            control_interval_s: 0.02,
            tilt_time_constant_s: 0.5,
            effective_tread_factor: 1.0,
            servo_response_s: default_servo_response_s(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_drive_counts_a_scan_at_the_start_and_every_spacing_short_of_its_end() {
        let plan = |distance_m: f64| DrivePlan {
            distance_m,
            ..DrivePlan::corridor_wave()
        };
        // Scans at 0, 0.4, ... while the travel is short of the distance.
        for (distance_m, scans) in [(7.0, 18), (4.0, 10), (4.1, 11), (0.1, 1)] {
            let count = plan(distance_m).scan_count();
            println!("{distance_m} m: {count} scans");
            assert_eq!(count, scans, "{distance_m} m");
        }
    }
}
