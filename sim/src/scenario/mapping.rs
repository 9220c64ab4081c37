//! The moving-mapping experiment of a scenario: how the robot drives and scans, how the
//! mapper is configured, and which scene faces the map is measured at.

use crawler_robot::ConfigError;
use crawler_robot::mapper::MapperConfig;
use crawler_robot::sensing::DrivePlan;
use serde::Deserialize;

use super::Scene;
use super::experiment::{FaceRef, check_face};

/// `[mapping]`: a moving run and its evaluation.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MappingSpec {
    /// How the robot drives and moves the sensor.
    pub drive: DrivePlan,
    /// The mapper's registration settings; every field has a default.
    #[serde(default)]
    pub mapper: MapperConfig,
    /// What the map is measured at.
    #[serde(default)]
    pub evaluation: MappingEvaluationSpec,
}

/// `[mapping.evaluation]`.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MappingEvaluationSpec {
    /// Obstacle faces whose position the map recovers (`<box>:<side>`).
    #[serde(default)]
    pub obstacle_faces: Vec<FaceRef>,
}

impl MappingSpec {
    /// `Ok`, or the error naming the field (`mapping.drive.speed_mps`).
    pub(super) fn validate(&self, scene: &Scene) -> Result<(), ConfigError> {
        self.drive
            .validate()
            .map_err(|err| err.in_table("mapping.drive"))?;
        self.mapper
            .validate()
            .map_err(|err| err.in_table("mapping.mapper"))?;
        for face in &self.evaluation.obstacle_faces {
            check_face(scene, "mapping.evaluation.obstacle_faces", face)?;
        }
        Ok(())
    }
}
