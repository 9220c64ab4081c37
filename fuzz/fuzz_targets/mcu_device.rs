//! Arbitrary bytes from a host into the emulated base and arm MCUs (what `twin serve`
//! reads from any client): none may panic, and every byte they answer with is a frame the
//! drivers' reader takes whole.
#![no_main]

use crawler_robot::mcu::{Frame, FrameReader};
use crawler_sim::hw::{ArmHardware, ArmMcuDevice, BaseHardware, BaseMcuDevice, HardwareFault};
use libfuzzer_sys::fuzz_target;

/// Hardware that answers with fixed values.
struct Hardware {
    time_ms: u32,
}

impl BaseHardware for Hardware {
    fn set_tracks_mps(&mut self, _left_mps: f64, _right_mps: f64) {}

    fn travel_m(&mut self) -> (f64, f64) {
        (0.25, -0.5)
    }

    fn specific_force_mps2(&mut self) -> Result<[f64; 3], HardwareFault> {
        Ok([0.1, 0.0, 9.8])
    }

    fn time_ms(&mut self) -> u32 {
        self.time_ms = self.time_ms.wrapping_add(1);
        self.time_ms
    }
}

impl ArmHardware for Hardware {
    fn set_targets_rad(&mut self, targets: [f64; 3]) -> Result<(), HardwareFault> {
        match targets.iter().position(|t| !t.is_finite()) {
            None => Ok(()),
            Some(joint) => Err(HardwareFault::TargetOutOfLimits {
                joint,
                target_rad: targets[joint],
                min_rad: f64::MIN,
                max_rad: f64::MAX,
            }),
        }
    }

    fn angles_rad(&mut self) -> [f64; 3] {
        [0.1, -0.2, 0.3]
    }

    fn time_ms(&mut self) -> u32 {
        self.time_ms = self.time_ms.wrapping_add(1);
        self.time_ms
    }
}

/// Every byte of `reply` is in whole frames that decode.
fn assert_frames(reply: &[u8]) {
    let mut reader = FrameReader::new();
    let lines = reader.push(reply);
    let whole: usize = lines.iter().map(|line| line.len() + 1).sum();
    assert_eq!(whole, reply.len(), "reply bytes outside frames: {reply:?}");
    for line in lines {
        Frame::decode(&line).expect("the device writes frames that decode");
    }
}

fuzz_target!(|data: &[u8]| {
    let mut hardware = Hardware { time_ms: 0 };
    let mut base = BaseMcuDevice::new(2000.0);
    let mut arm = ArmMcuDevice::new();
    for chunk in data.chunks(64) {
        assert_frames(&base.receive(chunk, &mut hardware));
        base.tick(&mut hardware);
        assert_frames(&arm.receive(chunk, &mut hardware));
    }
});
