//! Eq. (1) of the paper: p = 0H_r * rH_s * p_s, for every valid beam of a scan.

use nalgebra::{Isometry3, Point3};
use serde::{Deserialize, Serialize};

use super::record::RecordedScan;
use crate::cloud::CloudPoint;
use crate::devices::{LaserScan, RangeReading};

/// What became of a scan's beams.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ScanPointStats {
    /// Beams in the scan.
    pub beams: usize,
    /// Beams that became points.
    pub points: usize,
    /// Beams with an error code (never turned into points).
    pub error_codes: usize,
}

/// The valid beams of `scan` as points in the laser frame (eq. (1)'s p_s: the reading less
/// the range finder's calibrated `range_offset_m`, along the step's angle in the scan
/// plane, z = 0), with their steps; error codes are left out.
pub fn laser_points(
    scan: &LaserScan,
    range_offset_m: f64,
) -> impl Iterator<Item = (u16, Point3<f64>)> + '_ {
    scan.beams()
        .filter_map(move |(step, angle_rad, reading)| match reading {
            RangeReading::Distance { range_m } => {
                let r_m = range_m - range_offset_m;
                Some((
                    step,
                    Point3::new(r_m * angle_rad.cos(), r_m * angle_rad.sin(), 0.0),
                ))
            }
            RangeReading::Error { .. } => None,
        })
}

impl RecordedScan {
    /// The scan's valid beams as points in the laser frame at the scan's time (its first
    /// beam's, [`RecordedScan::stamp`]), with their steps ([`laser_points`], less the
    /// calibrated range offset): each beam moved from where the sensor was when the mirror
    /// passed it by the scan's [`ScanMotion`] (nothing moves for a scan taken still).
    pub fn laser_points(&self) -> impl Iterator<Item = (u16, Point3<f64>)> + '_ {
        let geometry = self.scan.geometry;
        let first_s = geometry.time_of_step(geometry.first_step).as_secs_f64();
        let still = self.motion.is_still();
        laser_points(&self.scan, self.range_offset_m).map(move |(step, point)| {
            if still {
                return (step, point);
            }
            let dt_s = geometry.time_of_step(step).as_secs_f64() - first_s;
            let then = self
                .motion
                .laser_ref_from_laser(&self.base_from_laser, dt_s);
            (step, then * point)
        })
    }
}

/// The 3D points of a recorded scan in the frame `frame_from_base` maps base_link into
/// (its map_from_base, or the world's for a viewer): each valid beam's laser-frame point
/// ([`laser_points`]) mapped by `frame_from_base * base_from_laser`. Error codes are
/// counted, never turned into points.
pub fn scan_points(
    scan: &RecordedScan,
    frame_from_base: &Isometry3<f64>,
) -> (Vec<CloudPoint>, ScanPointStats) {
    let frame_from_laser = frame_from_base * scan.base_from_laser;
    let mut points = Vec::with_capacity(scan.scan.ranges_mm.len());
    for (step, in_laser) in scan.laser_points() {
        points.push(CloudPoint {
            position_m: frame_from_laser * in_laser,
            scan_index: scan.index,
            step,
        });
    }
    let stats = ScanPointStats {
        beams: scan.scan.ranges_mm.len(),
        points: points.len(),
        error_codes: scan.scan.ranges_mm.len() - points.len(),
    };
    (points, stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::devices::ScanGeometry;
    use crate::time::Timestamp;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    fn recorded(
        scan: LaserScan,
        base_from_laser: Isometry3<f64>,
        map_from_base: Isometry3<f64>,
        range_offset_m: f64,
    ) -> RecordedScan {
        RecordedScan {
            index: 7,
            sweep: 0,
            target: crate::sensing::ScanTarget::Pitch { pitch_rad: 0.0 },
            scan,
            joints: crate::kinematics::ArmJoints::default(),
            tilt: crate::sensing::TiltEstimate::default(),
            base_from_laser,
            map_from_base,
            range_offset_m,
            motion: crate::sensing::ScanMotion::default(),
        }
    }

    #[test]
    fn eq_1_maps_the_front_beam_through_both_transforms_and_skips_error_codes() {
        let geometry = ScanGeometry::URG_04LX;
        let mut ranges_mm = vec![5; geometry.beam_count()];
        let front = usize::from(geometry.front_step - geometry.first_step);
        ranges_mm[front] = 1000;
        let scan = LaserScan {
            stamp: Timestamp::ZERO,
            geometry,
            ranges_mm,
            device_stamp_ms: None,
        };
        let map_from_base = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.0),
            UnitQuaternion::from_euler_angles(0.0, -10f64.to_radians(), 0.0),
        );
        // Laser 0.5 m up, pitched 90 deg nose-down in base_link: the front beam points down.
        let base_from_laser = Isometry3::new(
            Vector3::new(0.1, 0.0, 0.5),
            Vector3::y() * std::f64::consts::FRAC_PI_2,
        );
        let scan = recorded(scan, base_from_laser, map_from_base, 0.0);
        let (points, stats) = scan_points(&scan, &map_from_base);
        assert_eq!(
            stats,
            ScanPointStats {
                beams: 682,
                points: 1,
                error_codes: 681
            }
        );
        let expected = map_from_base * Point3::new(0.1, 0.0, -0.5);
        let error_m = (points[0].position_m - expected).norm();
        assert!(
            error_m < 1e-12,
            "point {:?} vs {expected:?}",
            points[0].position_m
        );
        assert_eq!((points[0].scan_index, points[0].step), (7, 384));

        // A calibrated range offset of +20 mm (the device reads long) shortens the beam.
        let scan = RecordedScan {
            range_offset_m: 0.02,
            ..scan
        };
        let (points, _) = scan_points(&scan, &map_from_base);
        let expected = map_from_base * Point3::new(0.1, 0.0, -0.48);
        let error_m = (points[0].position_m - expected).norm();
        assert!(
            error_m < 1e-12,
            "point {:?} vs {expected:?}",
            points[0].position_m
        );
    }

    #[test]
    fn a_moving_scan_places_each_beam_where_the_sensor_was_when_the_mirror_passed_it() {
        // Driving forward at 0.2 m/s: a beam after the first was taken from further ahead,
        // so in the laser frame at the scan's time (its first beam) it lies ahead by v * dt.
        let geometry = ScanGeometry::URG_04LX;
        let left = geometry.front_step + 256; // +90 deg
        let mut ranges_mm = vec![5; geometry.beam_count()];
        ranges_mm[0] = 1000;
        ranges_mm[usize::from(left - geometry.first_step)] = 1000;
        let scan = LaserScan {
            stamp: Timestamp::ZERO,
            geometry,
            ranges_mm,
            device_stamp_ms: None,
        };
        let base_from_laser = Isometry3::translation(0.14, 0.0, 0.3);
        let still = recorded(scan, base_from_laser, Isometry3::identity(), 0.0);
        let moving = RecordedScan {
            motion: crate::sensing::ScanMotion {
                base_velocity_mps: [0.2, 0.0, 0.0],
                ..Default::default()
            },
            ..still.clone()
        };
        let dt_s = geometry.time_of_step(left).as_secs_f64()
            - geometry.time_of_step(geometry.first_step).as_secs_f64();
        let points = |scan: &RecordedScan| scan.laser_points().collect::<Vec<_>>();
        let (still_points, moving_points) = (points(&still), points(&moving));
        assert_eq!(still_points.len(), 2);
        let first_shift_m = (moving_points[0].1 - still_points[0].1).norm();
        let left_shift = moving_points[1].1 - still_points[1].1;
        assert!(first_shift_m < 1e-12, "first beam moved {first_shift_m} m");
        assert!(
            (left_shift - Vector3::new(0.2 * dt_s, 0.0, 0.0)).norm() < 1e-12,
            "left beam moved {left_shift:?}, expected {} m ahead",
            0.2 * dt_s
        );
    }
}
