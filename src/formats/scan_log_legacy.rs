//! `scans.jsonl` lines written before every output took a scan's first beam as its time:
//! they carry `stamp_ns` (step 0) and poses that hold at the front step (384, 33.2 ms
//! after the first beam). Read, they are moved to the first beam by the line's own motion,
//! so a replay of an old run places its beams as the run did.

use crawler_robot::devices::ScanGeometry;

use super::StoredPose;
use super::scan_log::ScanLine;

/// Whether `text` is a line of the old layout (a step-0 `stamp_ns`, no `first_beam_ns`).
pub(super) fn is_legacy(text: &str) -> bool {
    text.contains("\"stamp_ns\"") && !text.contains("\"first_beam_ns\"")
}

/// The line `text` of the old layout, in the new one. A standing scan's poses are
/// unchanged; a moving one's estimate and arm pose move back by the recorded motion, and
/// so does its truth (the old line kept no truer motion: a sub-millimetre approximation
/// at the robot's speeds, where the estimate is exact).
pub(super) fn read_line(text: &str) -> serde_json::Result<ScanLine> {
    let mut value: serde_json::Value = serde_json::from_str(text)?;
    let fields = value
        .as_object_mut()
        .ok_or_else(|| serde::de::Error::custom("a scan record is a JSON object"))?;
    let stamp_ns = fields
        .remove("stamp_ns")
        .and_then(|v| v.as_u64())
        .ok_or_else(|| serde::de::Error::custom("stamp_ns: not a count of nanoseconds"))?;
    let first_step = fields
        .get("first_step")
        .and_then(serde_json::Value::as_u64)
        .and_then(|v| u16::try_from(v).ok())
        .ok_or_else(|| serde::de::Error::custom("first_step: not a step"))?;
    let geometry = ScanGeometry {
        first_step,
        ..ScanGeometry::URG_04LX
    };
    let first_after_step0_ns =
        u64::try_from(geometry.time_of_step(first_step).as_nanos()).unwrap_or(u64::MAX);
    fields.insert(
        "first_beam_ns".to_owned(),
        stamp_ns.saturating_add(first_after_step0_ns).into(),
    );
    let mut line: ScanLine = serde_json::from_value(value)?;
    if line.motion.is_still() {
        return Ok(line);
    }
    let dt_s = geometry.time_of_step(first_step).as_secs_f64()
        - geometry.time_of_step(geometry.front_step).as_secs_f64();
    let base_then = line.motion.base_ref_from_base(dt_s);
    let base_from_laser = line.base_from_laser.to_isometry();
    let laser_then = line.motion.laser_ref_from_laser(&base_from_laser, dt_s);
    line.map_from_base = StoredPose::from_isometry(&(line.map_from_base.to_isometry() * base_then));
    line.base_from_laser =
        StoredPose::from_isometry(&line.motion.base_from_laser_after(&base_from_laser, dt_s));
    if let Some(truth) = &mut line.truth {
        truth.world_from_base =
            StoredPose::from_isometry(&(truth.world_from_base.to_isometry() * base_then));
        truth.world_from_laser =
            StoredPose::from_isometry(&(truth.world_from_laser.to_isometry() * laser_then));
    }
    Ok(line)
}
