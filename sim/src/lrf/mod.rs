//! The emulated Hokuyo URG-04LX: 682 beams (steps 44..=725 of 1024) swept in 100 ms,
//! cast against the static scene from the laser pose at each beam's own time, and turned
//! into the device's integer-millimetre readings and error codes by its noise and error
//! model.
//!
//! One concept per file (the configuration, [`LrfConfig`], is scenario data): the error
//! codes (`error_code`), the scene ray caster (`scene_caster`), the noise and error model
//! (`reading_model`), the sweep timing (`sweep`), and the emulator that runs them
//! (`emulator`).

mod device_clock;
mod emulator;
mod error_code;
mod reading_model;
mod scan_truth;
mod scene_caster;
mod spot;
mod sweep;

pub use crate::scenario::LrfConfig;
pub use crate::scenario::Surface;
pub use device_clock::{COUNTER_WRAP_MS, DeviceClock};
pub(crate) use emulator::missing_laser_link;
pub use emulator::{LASER_LINK, LrfEmulator};
pub use error_code::LrfErrorCode;
pub use reading_model::ReadingModel;
pub use scan_truth::ScanTruth;
pub use scene_caster::{RayHit, SceneRayCaster};
pub use sweep::{SweepTiming, interpolate_pose};
