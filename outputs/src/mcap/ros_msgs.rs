//! The twin's and the robot's data as CDR-encoded ROS 2 messages, frames and units as ROS
//! has them (REP 103: m, rad, x forward, z up; REP 117 for readings without a range).

use crawler_robot::devices::{LaserScan, ScanGeometry};
use crawler_robot::time::Timestamp;
use nalgebra::{Isometry3, Point3, Vector3};

use super::cdr::CdrWriter;

/// A stamped transform: `child` in `parent` (`parent_from_child`).
#[derive(Debug, Clone)]
pub struct StampedTransform {
    /// When it held.
    pub stamp: Timestamp,
    /// The frame it is expressed in.
    pub parent: String,
    /// The frame it places.
    pub child: String,
    /// `parent_from_child`.
    pub parent_from_child: Isometry3<f64>,
}

fn time(cdr: &mut CdrWriter, stamp: Timestamp) {
    let nanos = stamp.as_nanos();
    cdr.i32(i32::try_from(nanos / 1_000_000_000).unwrap_or(i32::MAX));
    // Below 1e9, so it fits.
    cdr.u32((nanos % 1_000_000_000) as u32);
}

fn header(cdr: &mut CdrWriter, stamp: Timestamp, frame_id: &str) {
    time(cdr, stamp);
    cdr.string(frame_id);
}

fn vector3(cdr: &mut CdrWriter, v: &Vector3<f64>) {
    cdr.f64(v.x);
    cdr.f64(v.y);
    cdr.f64(v.z);
}

fn pose(cdr: &mut CdrWriter, pose: &Isometry3<f64>) {
    vector3(cdr, &pose.translation.vector);
    let q = pose.rotation.quaternion();
    cdr.f64(q.i);
    cdr.f64(q.j);
    cdr.f64(q.k);
    cdr.f64(q.w);
}

/// A reading of the URG-04LX as `sensor_msgs/LaserScan` has it, m: a distance as itself;
/// error code 0 (nothing within range, "possibly an object at 22 m") as +inf, REP 117's
/// "no return"; every other error code (weak reflection, interference, a non-measurable
/// step) as NaN, REP 117's "erroneous reading".
pub fn ros_range_m(raw_mm: u16, geometry: &ScanGeometry) -> f32 {
    if raw_mm >= geometry.min_range_mm {
        f32::from(raw_mm) / 1000.0
    } else if raw_mm == 0 {
        f32::INFINITY
    } else {
        f32::NAN
    }
}

/// `sensor_msgs/LaserScan` of `scan` in `frame_id`: the device's step geometry (its
/// angles, one step's time as `time_increment`, the sweep's period as `scan_time`, its
/// range limits) and every reading, no intensities.
pub fn laser_scan(scan: &LaserScan, frame_id: &str) -> Vec<u8> {
    let geometry = &scan.geometry;
    let steps = f64::from(geometry.steps_per_turn);
    let mut cdr = CdrWriter::new();
    // Stamped at the first beam, as `laser_geometry` and `urg_node` take it.
    header(&mut cdr, scan.first_beam_stamp(), frame_id);
    cdr.f32(geometry.angle_rad(geometry.first_step) as f32);
    cdr.f32(geometry.angle_rad(geometry.last_step) as f32);
    cdr.f32((std::f64::consts::TAU / steps) as f32);
    cdr.f32((geometry.scan_period.as_secs_f64() / steps) as f32);
    cdr.f32(geometry.scan_period.as_secs_f32());
    cdr.f32(f32::from(geometry.min_range_mm) / 1000.0);
    cdr.f32(f32::from(geometry.max_range_mm) / 1000.0);
    let ranges: Vec<f32> = scan
        .ranges_mm
        .iter()
        .map(|&raw| ros_range_m(raw, geometry))
        .collect();
    cdr.f32_sequence(&ranges);
    cdr.f32_sequence(&[]);
    cdr.into_bytes()
}

/// `sensor_msgs/PointCloud2` of `points` in `frame_id`: one row of float32 x, y, z.
pub fn point_cloud(stamp: Timestamp, frame_id: &str, points: &[Point3<f64>]) -> Vec<u8> {
    const POINT_STEP: u32 = 12;
    const FLOAT32: u8 = 7;
    let width = u32::try_from(points.len()).unwrap_or(u32::MAX);
    let mut cdr = CdrWriter::new();
    header(&mut cdr, stamp, frame_id);
    cdr.u32(1);
    cdr.u32(width);
    cdr.sequence_len(3);
    for (offset, name) in [(0, "x"), (4, "y"), (8, "z")] {
        cdr.string(name);
        cdr.u32(offset);
        cdr.u8(FLOAT32);
        cdr.u32(1);
    }
    cdr.bool(false);
    cdr.u32(POINT_STEP);
    cdr.u32(POINT_STEP.saturating_mul(width));
    let mut data = Vec::with_capacity(points.len() * POINT_STEP as usize);
    for point in points {
        for coordinate in [point.x, point.y, point.z] {
            data.extend_from_slice(&(coordinate as f32).to_le_bytes());
        }
    }
    cdr.byte_sequence(&data);
    cdr.bool(true);
    cdr.into_bytes()
}

/// `tf2_msgs/TFMessage` of `transforms`.
pub fn tf_message(transforms: &[StampedTransform]) -> Vec<u8> {
    let mut cdr = CdrWriter::new();
    cdr.sequence_len(transforms.len());
    for transform in transforms {
        header(&mut cdr, transform.stamp, &transform.parent);
        cdr.string(&transform.child);
        pose(&mut cdr, &transform.parent_from_child);
    }
    cdr.into_bytes()
}

/// `sensor_msgs/JointState`: positions of the named joints, rad; no velocity or effort.
pub fn joint_state(stamp: Timestamp, names: &[&str], positions_rad: &[f64]) -> Vec<u8> {
    let mut cdr = CdrWriter::new();
    header(&mut cdr, stamp, "");
    cdr.sequence_len(names.len());
    for name in names {
        cdr.string(name);
    }
    cdr.f64_sequence(positions_rad);
    cdr.f64_sequence(&[]);
    cdr.f64_sequence(&[]);
    cdr.into_bytes()
}

/// `sensor_msgs/Imu` of an accelerometer alone: the specific force in `frame_id`, m/s^2;
/// orientation and angular velocity marked absent (covariance element 0 = -1), the
/// acceleration's covariance unknown (zeros).
pub fn accelerometer_imu(
    stamp: Timestamp,
    frame_id: &str,
    specific_force_mps2: &Vector3<f64>,
) -> Vec<u8> {
    let absent = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut cdr = CdrWriter::new();
    header(&mut cdr, stamp, frame_id);
    cdr.f64_array(&[0.0, 0.0, 0.0, 1.0]);
    cdr.f64_array(&absent);
    vector3(&mut cdr, &Vector3::zeros());
    cdr.f64_array(&absent);
    vector3(&mut cdr, specific_force_mps2);
    cdr.f64_array(&[0.0; 9]);
    cdr.into_bytes()
}

/// `nav_msgs/Odometry`: `child_frame_id` at `frame_from_child` in `frame_id`; no twist,
/// covariances unknown (zeros).
pub fn odometry(
    stamp: Timestamp,
    frame_id: &str,
    child_frame_id: &str,
    frame_from_child: &Isometry3<f64>,
) -> Vec<u8> {
    let mut cdr = CdrWriter::new();
    header(&mut cdr, stamp, frame_id);
    cdr.string(child_frame_id);
    pose(&mut cdr, frame_from_child);
    cdr.f64_array(&[0.0; 36]);
    vector3(&mut cdr, &Vector3::zeros());
    vector3(&mut cdr, &Vector3::zeros());
    cdr.f64_array(&[0.0; 36]);
    cdr.into_bytes()
}

/// `std_msgs/String`.
pub fn string(data: &str) -> Vec<u8> {
    let mut cdr = CdrWriter::new();
    cdr.string(data);
    cdr.into_bytes()
}

/// `rosgraph_msgs/Clock` at `stamp`.
pub fn clock(stamp: Timestamp) -> Vec<u8> {
    let mut cdr = CdrWriter::new();
    time(&mut cdr, stamp);
    cdr.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_codes_follow_rep_117() {
        let urg = ScanGeometry::URG_04LX;
        assert_eq!(ros_range_m(1234, &urg), 1.234);
        assert_eq!(ros_range_m(20, &urg), 0.02);
        assert_eq!(ros_range_m(0, &urg), f32::INFINITY);
        for code in [1, 2, 7, 8, 9, 10, 18, 19] {
            assert!(ros_range_m(code, &urg).is_nan(), "code {code}");
        }
    }

    #[test]
    fn a_clock_splits_seconds_and_nanoseconds() {
        let bytes = clock(Timestamp::from_nanos(3_250_000_001));
        assert_eq!(&bytes[4..8], &3i32.to_le_bytes());
        assert_eq!(&bytes[8..12], &250_000_001u32.to_le_bytes());
    }
}
