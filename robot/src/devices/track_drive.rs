//! The track drive: track speeds in, track travel (encoders) out.

use super::DeviceError;
use crate::time::Timestamp;

/// Commanded belt speeds of the two crawlers, m/s, positive forward.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackSpeeds {
    /// Left crawler belt speed, m/s.
    pub left_mps: f64,
    /// Right crawler belt speed, m/s.
    pub right_mps: f64,
}

impl TrackSpeeds {
    /// Both tracks still.
    pub const STOP: Self = Self {
        left_mps: 0.0,
        right_mps: 0.0,
    };

    /// Both tracks at `speed_mps`: straight ahead (or back, if negative).
    pub const fn straight(speed_mps: f64) -> Self {
        Self {
            left_mps: speed_mps,
            right_mps: speed_mps,
        }
    }

    /// Tracks in opposite directions: turning on the spot, counter-clockwise seen from
    /// above for positive `speed_mps`.
    pub const fn spin(speed_mps: f64) -> Self {
        Self {
            left_mps: -speed_mps,
            right_mps: speed_mps,
        }
    }
}

/// Belt travel of each crawler since the drive started, as its encoder measures it, metres.
///
/// Belt travel is what the sprocket turned, not how far the robot moved: the difference is
/// slip, which is why skid-steer odometry drifts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackTravel {
    /// When the encoders were read.
    pub stamp: Timestamp,
    /// Left belt travel, m.
    pub left_m: f64,
    /// Right belt travel, m.
    pub right_m: f64,
}

/// A skid-steer track drive.
pub trait TrackDrive {
    /// Commands both belt speeds; the drive holds them until the next command.
    fn set_track_speeds(&mut self, speeds: TrackSpeeds) -> Result<(), DeviceError>;

    /// Reads both encoders.
    fn track_travel(&mut self) -> Result<TrackTravel, DeviceError>;
}
