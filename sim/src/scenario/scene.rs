//! The static world: ground and boxes.

use serde::Deserialize;

use super::check_finite;

/// Everything in the world that is not the robot. Scenes are data: every shape the robot
/// meets is listed here.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The ground plane z = 0. Default: present, friction 0.8, not dark.
    #[serde(default)]
    pub ground: Ground,
    /// Boxes: walls, steps, slopes, obstacles.
    #[serde(default, rename = "box")]
    pub boxes: Vec<BoxObstacle>,
}

/// The infinite ground plane at world z = 0.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Ground {
    /// Whether there is a ground plane. Default true; a scene of boxes alone may turn it off.
    pub enabled: bool,
    /// Friction coefficient. Default 0.8 (rubber on concrete or wood).
    pub friction: f64,
    /// Whether the surface is dark (black rubber, asphalt, dark carpet): the emulated
    /// URG-04LX gets a return from it only up to `sensors.lrf.dark_max_range_m` and reports
    /// a weak-reflection error beyond. Default false (a bright, diffuse floor).
    pub dark: bool,
}

impl Default for Ground {
    fn default() -> Self {
        Self {
            enabled: true,
            friction: 0.8,
            dark: false,
        }
    }
}

/// A solid box in the world.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxObstacle {
    /// A name for reports and the viewer.
    pub name: String,
    /// Full edge lengths along the box's own x, y, z, m.
    pub size_m: [f64; 3],
    /// Centre in the world, m.
    pub center_m: [f64; 3],
    /// Orientation: roll, pitch, yaw (fixed axes), deg. Default level.
    #[serde(default)]
    pub rpy_deg: [f64; 3],
    /// Friction coefficient. Default 0.8.
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Whether the surface is dark (black paint, rubber, absorbent foam): the emulated
    /// URG-04LX gets a return from it only up to `sensors.lrf.dark_max_range_m` and reports
    /// a weak-reflection error beyond. Default false (a bright, diffuse surface such as
    /// white paper or painted wood, as the datasheet's ranges are stated for).
    #[serde(default)]
    pub dark: bool,
}

fn default_friction() -> f64 {
    0.8
}

impl Scene {
    pub(super) fn validate(&self) -> Result<(), (String, String)> {
        if !(self.ground.friction.is_finite() && self.ground.friction >= 0.0) {
            return Err((
                "scene.ground.friction".into(),
                format!("{} must be a non-negative number", self.ground.friction),
            ));
        }
        for (index, obstacle) in self.boxes.iter().enumerate() {
            let field = |name: &str| format!("scene.box[{index}] ('{}').{name}", obstacle.name);
            check_finite(&field("center_m"), &obstacle.center_m)?;
            check_finite(&field("rpy_deg"), &obstacle.rpy_deg)?;
            if !obstacle.size_m.iter().all(|s| s.is_finite() && *s > 0.0) {
                return Err((
                    field("size_m"),
                    format!("{:?} must be three positive lengths", obstacle.size_m),
                ));
            }
            if !(obstacle.friction.is_finite() && obstacle.friction >= 0.0) {
                return Err((
                    field("friction"),
                    format!("{} must be a non-negative number", obstacle.friction),
                ));
            }
        }
        Ok(())
    }
}
