//! A scenario with the robot description it names, loaded and checked.

use std::path::Path;

use anyhow::Context;
use crawler_robot::description::RobotDescription;
use crawler_robot::kinematics::ArmModel;
use crawler_sim::scenario::Scenario;

/// Everything a run needs before the world is built.
#[derive(Debug)]
pub struct Loaded {
    pub scenario: Scenario,
    pub description: RobotDescription,
    pub arm: ArmModel,
}

impl Loaded {
    /// Reads the scenario at `path` and the URDF it names.
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        let scenario = Scenario::read_file(path)?;
        let description = RobotDescription::read_file(scenario.urdf_path())?;
        let arm = ArmModel::from_description(&description)
            .with_context(|| format!("{}: the robot's arm", description.source_name()))?;
        Ok(Self {
            scenario,
            description,
            arm,
        })
    }
}
