//! The recording's colours: points by height on a blue-to-red ramp, fixed colours for
//! error-code beams, the trajectories and the results.

use super::rr::datatypes::Rgba32;

/// A colour for `value` between `low` and `high` (clamped): blue, cyan, green, yellow,
/// red, so heights read as on a relief map.
pub fn ramp(value: f64, low: f64, high: f64) -> Rgba32 {
    const STOPS: [[f64; 3]; 5] = [
        [40.0, 70.0, 230.0],
        [30.0, 200.0, 230.0],
        [60.0, 200.0, 70.0],
        [240.0, 220.0, 40.0],
        [230.0, 50.0, 40.0],
    ];
    let span = high - low;
    let t = if span > 0.0 && value.is_finite() {
        ((value - low) / span).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let position = t * (STOPS.len() - 1) as f64;
    let index = (position.floor() as usize).min(STOPS.len() - 2);
    let fraction = position - index as f64;
    let [r, g, b] = std::array::from_fn(|c| {
        let channel = STOPS[index][c] * (1.0 - fraction) + STOPS[index + 1][c] * fraction;
        channel.round().clamp(0.0, 255.0) as u8
    });
    Rgba32::from_rgb(r, g, b)
}

/// An error-code beam by its code: 0 (no return in range) grey, 1 (too weak: grazing or
/// dark) orange, any other code (too near, device errors) magenta.
pub fn error_code(code: u16) -> Rgba32 {
    match code {
        0 => Rgba32::from_rgb(150, 150, 150),
        1 => Rgba32::from_rgb(250, 140, 20),
        _ => Rgba32::from_rgb(230, 30, 200),
    }
}

/// The ground-truth trajectory and true reference points.
pub const TRUTH: Rgba32 = Rgba32::from_rgb(30, 200, 60);
/// The odometry trajectory.
pub const ODOMETRY: Rgba32 = Rgba32::from_rgb(200, 200, 200);
/// A measured reference point.
pub const MEASURED: Rgba32 = Rgba32::from_rgb(240, 50, 50);
/// Reference labels and the leader lines to their points.
pub const LABEL_LEADER: Rgba32 = Rgba32::from_rgb(235, 235, 235);
/// Scene boxes (dark ones are drawn darker).
pub const SCENE: Rgba32 = Rgba32::from_rgb(170, 160, 140);
/// Scene boxes with a dark (low-reflectance) surface.
pub const SCENE_DARK: Rgba32 = Rgba32::from_rgb(70, 65, 60);
/// The robot's links.
pub const ROBOT: Rgba32 = Rgba32::from_rgb(230, 150, 40);

/// The colour of a mapping method's map and trajectory.
pub fn method(method: crawler_robot::mapper::MappingMethod) -> Rgba32 {
    use crawler_robot::mapper::MappingMethod;
    match method {
        MappingMethod::Odometry => ODOMETRY,
        MappingMethod::IcpNearest => Rgba32::from_rgb(60, 140, 250),
        MappingMethod::IcpInterpolated => Rgba32::from_rgb(250, 90, 200),
        MappingMethod::IcpLocalMap => Rgba32::from_rgb(60, 200, 120),
        MappingMethod::IcpPoseGraph => Rgba32::from_rgb(240, 200, 40),
    }
}

/// Distinct hues for series without colours of their own, in turn; the first three also
/// in a lighter shade, for a measured value beside its command.
const HUES: [Rgba32; 6] = [
    Rgba32::from_rgb(40, 110, 240),
    Rgba32::from_rgb(235, 110, 20),
    Rgba32::from_rgb(60, 190, 80),
    Rgba32::from_rgb(220, 60, 160),
    Rgba32::from_rgb(240, 200, 40),
    Rgba32::from_rgb(30, 200, 230),
];
const LIGHT_HUES: [Rgba32; 3] = [
    Rgba32::from_rgb(130, 190, 255),
    Rgba32::from_rgb(255, 190, 120),
    Rgba32::from_rgb(160, 230, 150),
];

/// The left track's commanded speed, and its measured one (lighter).
pub const LEFT_COMMANDED: Rgba32 = HUES[0];
pub const LEFT_MEASURED: Rgba32 = LIGHT_HUES[0];
/// The right track's commanded speed, and its measured one (lighter).
pub const RIGHT_COMMANDED: Rgba32 = HUES[1];
pub const RIGHT_MEASURED: Rgba32 = LIGHT_HUES[1];
/// The body's roll from the accelerometer (light, noisy), true, and as estimated.
pub const ROLL: [Rgba32; 3] = [
    Rgba32::from_rgb(150, 170, 230),
    Rgba32::from_rgb(40, 80, 230),
    Rgba32::from_rgb(30, 200, 230),
];
/// The body's pitch from the accelerometer (light, noisy), true, and as estimated.
pub const PITCH: [Rgba32; 3] = [
    Rgba32::from_rgb(240, 170, 150),
    Rgba32::from_rgb(230, 60, 40),
    Rgba32::from_rgb(240, 200, 40),
];
/// Each arm joint's target and measured angle (shoulder, elbow, wrist; in
/// `ArmJoints::NAMES` order).
pub const JOINTS: [[Rgba32; 2]; 3] = [
    [HUES[0], LIGHT_HUES[0]],
    [HUES[1], LIGHT_HUES[1]],
    [HUES[2], LIGHT_HUES[2]],
];

/// The `index`th of a set of series without colours of their own: distinct hues in turn.
pub fn series(index: usize) -> Rgba32 {
    HUES[index % HUES.len()]
}
