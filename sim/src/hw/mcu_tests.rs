//! The MCU drivers of `crawler-robot` against the emulated MCUs over an in-memory link
//! that can corrupt and drop frames; the base's watchdog.

use std::collections::VecDeque;
use std::io;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use crawler_robot::devices::{Accelerometer, ArmServos, DeviceError, TrackDrive, TrackSpeeds};
use crawler_robot::drivers::{ArmMcu, BaseMcu, McuConfig, McuLink};
use crawler_robot::kinematics::ArmJoints;
use crawler_robot::link::Transport;
use crawler_robot::mcu::{Frame, FrameReader, Request, Response};
use crawler_robot::time::Timestamp;

use super::{ArmHardware, ArmMcuDevice, BaseHardware, BaseMcuDevice, HardwareFault};

#[derive(Debug, Default)]
struct FakeBase {
    tracks_mps: (f64, f64),
    travel_m: (f64, f64),
    time_ms: u32,
}

impl BaseHardware for FakeBase {
    fn set_tracks_mps(&mut self, left_mps: f64, right_mps: f64) {
        self.tracks_mps = (left_mps, right_mps);
    }
    fn travel_m(&mut self) -> (f64, f64) {
        self.travel_m
    }
    fn specific_force_mps2(&mut self) -> Result<[f64; 3], HardwareFault> {
        Ok([0.1, -0.2, 9.81])
    }
    fn time_ms(&mut self) -> u32 {
        self.time_ms
    }
}

#[derive(Debug, Default)]
struct FakeArm {
    angles_rad: [f64; 3],
}

impl ArmHardware for FakeArm {
    fn set_targets_rad(&mut self, targets: [f64; 3]) -> Result<(), HardwareFault> {
        let limit_rad = 170_f64.to_radians();
        if targets[1].abs() > limit_rad {
            return Err(HardwareFault::TargetOutOfLimits {
                joint: 1,
                target_rad: targets[1],
                min_rad: -limit_rad,
                max_rad: limit_rad,
            });
        }
        self.angles_rad = targets;
        Ok(())
    }
    fn angles_rad(&mut self) -> [f64; 3] {
        self.angles_rad
    }
    fn time_ms(&mut self) -> u32 {
        0
    }
}

/// A link to a device behind `answer`, flipping a bit of the `flip`-th reply.
struct Link<F: FnMut(&[u8]) -> Vec<u8> + Send> {
    answer: F,
    replies: VecDeque<u8>,
    count: usize,
    flip: Option<usize>,
}

impl<F: FnMut(&[u8]) -> Vec<u8> + Send> Transport for Link<F> {
    fn write_all(&mut self, bytes: &[u8]) -> io::Result<()> {
        let mut reply = (self.answer)(bytes);
        if !reply.is_empty() {
            if self.flip == Some(self.count) {
                reply[3] ^= 0x10;
            }
            self.count += 1;
        }
        self.replies.extend(reply);
        Ok(())
    }
    fn read_timeout(&mut self, buf: &mut [u8], _: Duration) -> io::Result<usize> {
        let n = buf.len().min(self.replies.len());
        for (slot, b) in buf.iter_mut().zip(self.replies.drain(..n)) {
            *slot = b;
        }
        Ok(n)
    }
    fn describe(&self) -> String {
        "test link".into()
    }
    fn reconnect(&mut self) -> io::Result<()> {
        Ok(())
    }
}

fn config() -> McuConfig {
    McuConfig {
        reply_timeout: Duration::from_millis(20),
        retries: 2,
    }
}

fn base(flip: Option<usize>) -> (BaseMcu<impl Transport>, Arc<Mutex<FakeBase>>) {
    let hw = Arc::new(Mutex::new(FakeBase::default()));
    let shared = Arc::clone(&hw);
    let mut device = BaseMcuDevice::new(2000.0);
    let link = Link {
        answer: move |bytes: &[u8]| {
            let mut hw = shared.lock().expect("not poisoned");
            device.receive(bytes, &mut *hw)
        },
        replies: VecDeque::new(),
        count: 0,
        flip,
    };
    let driver = BaseMcu::new(
        McuLink::new(link, config()),
        2000.0,
        Box::new(|| Timestamp::ZERO),
    );
    (driver, hw)
}

fn arm(flip: Option<usize>) -> ArmMcu<impl Transport> {
    let mut hw = FakeArm::default();
    let mut device = ArmMcuDevice::new();
    let link = Link {
        answer: move |bytes: &[u8]| device.receive(bytes, &mut hw),
        replies: VecDeque::new(),
        count: 0,
        flip,
    };
    ArmMcu::new(McuLink::new(link, config()))
}

#[test]
fn the_base_driver_drives_reads_encoders_and_the_accelerometer() {
    let (mut driver, hw) = base(None);
    let speeds = TrackSpeeds {
        left_mps: 0.2,
        right_mps: -0.15,
    };
    driver.set_track_speeds(speeds).expect("accepted");
    assert_eq!(hw.lock().expect("lock").tracks_mps, (0.2, -0.15));
    hw.lock().expect("lock").travel_m = (1.2345, -0.5);
    let travel = driver.track_travel().expect("encoders");
    assert!(
        (travel.left_m - 1.2345).abs() < 1e-3 && (travel.right_m + 0.5).abs() < 1e-3,
        "{travel:?}"
    );
    let sample = driver.read_acceleration().expect("accelerometer");
    assert!(
        (sample.specific_force_mps2.z - 9.81).abs() < 1e-3,
        "{sample:?}"
    );
    let fast = TrackSpeeds {
        left_mps: 3.0,
        right_mps: 0.0,
    };
    assert!(matches!(
        driver.set_track_speeds(fast),
        Err(DeviceError::Rejected { .. })
    ));
}

#[test]
fn a_corrupted_reply_is_dropped_and_the_request_repeated() {
    let (mut driver, _) = base(Some(0));
    driver
        .set_track_speeds(TrackSpeeds::STOP)
        .expect("accepted on the second try");
    let stats = driver.link().stats();
    assert_eq!(
        (stats.corrupted_frames, stats.timeouts),
        (1, 1),
        "{stats:?}"
    );
}

#[test]
fn the_watchdog_stops_the_tracks_without_track_commands() {
    let mut hw = FakeBase::default();
    let mut device = BaseMcuDevice::new(2000.0);
    let frame = Request::SetTracks {
        left_mmps: 200,
        right_mmps: 200,
    }
    .to_frame(1)
    .encode();
    device.receive(&frame, &mut hw);
    assert_eq!(hw.tracks_mps, (0.2, 0.2));
    hw.time_ms = 400;
    device.tick(&mut hw);
    assert_eq!(hw.tracks_mps, (0.2, 0.2), "within the watchdog time");
    hw.time_ms = 501;
    device.tick(&mut hw);
    assert_eq!(hw.tracks_mps, (0.0, 0.0), "stopped after 500 ms");
    assert!(device.watchdog_stopped());
    // Reading the encoders does not feed the watchdog; only a track command restarts.
    let read = Request::ReadEncoders.to_frame(2).encode();
    device.receive(&read, &mut hw);
    assert_eq!(hw.tracks_mps, (0.0, 0.0));
}

#[test]
fn the_arm_driver_sets_and_reads_servos_and_reports_refusals() {
    let mut driver = arm(None);
    let targets = ArmJoints {
        shoulder_rad: 0.3,
        elbow_rad: -1.2,
        wrist_rad: 0.9,
    };
    driver.set_joint_targets(targets).expect("accepted");
    let read = driver.joint_angles().expect("angles");
    for (a, b) in read.to_array().iter().zip(targets.to_array()) {
        assert!((a - b).abs() < 1e-4, "{read:?}");
    }
    let beyond = ArmJoints {
        elbow_rad: 3.0,
        ..targets
    };
    let err = driver.set_joint_targets(beyond).expect_err("refused");
    assert!(format!("{err:?}").contains("RANGE"), "{err:?}");
}

/// A base whose accelerometer has failed.
struct FailedAccelerometer;

impl BaseHardware for FailedAccelerometer {
    fn set_tracks_mps(&mut self, _left_mps: f64, _right_mps: f64) {}
    fn travel_m(&mut self) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn specific_force_mps2(&mut self) -> Result<[f64; 3], HardwareFault> {
        Err(HardwareFault::Failed {
            device: "accelerometer",
            detail: "the twin tipped over".into(),
        })
    }
    fn time_ms(&mut self) -> u32 {
        0
    }
}

/// The one reply in `bytes`.
fn only_reply(bytes: &[u8]) -> Response {
    let lines = FrameReader::new().push(bytes);
    assert_eq!(lines.len(), 1, "{bytes:?}");
    Response::from_frame(&Frame::decode(&lines[0]).expect("a frame")).expect("a reply")
}

#[test]
fn a_hardware_fault_is_answered_with_its_nak_code_and_its_text() {
    let mut base = BaseMcuDevice::new(2000.0);
    let read = Request::ReadAccel.to_frame(1).encode();
    assert_eq!(
        only_reply(&base.receive(&read, &mut FailedAccelerometer)),
        Response::Nak {
            code: "FAULT".into(),
            reason: "accelerometer failed: the twin tipped over".into(),
        }
    );
    let mut arm = ArmMcuDevice::new();
    let set = Request::SetServos {
        mdeg: [0, 171_887, 0],
    }
    .to_frame(2)
    .encode();
    assert_eq!(
        only_reply(&arm.receive(&set, &mut FakeArm::default())),
        Response::Nak {
            code: "RANGE".into(),
            reason: "servo 1 target 171.89 deg outside -170.00..170.00 deg".into(),
        }
    );
}
