//! The rigs `twin compare` sets side by side: the paper's arm, and the conventional 3D rigs
//! it claims to beat, each with the scans it takes standing still and where it takes them.

use std::path::Path;

use crawler_robot::description::RobotDescription;
use crawler_robot::kinematics::ArmJoints;
use crawler_robot::rig::RigModel;
use crawler_robot::sensing::{ScanTarget, SensingController, TiltEstimate};
use nalgebra::{Isometry3, UnitQuaternion};
use serde::Serialize;

use super::planned::take_planned;
use super::scans::{TakenScans, take_scans};
use super::stand::Stand;
use crate::error::{Error, Result};
use crate::session::Loaded;
use crawler_robot::planner::PlannerConfig;
use crawler_sim::NoiseMode;

/// The URG-04LX's scan period, s (100 ms a sweep): a stop-scan-go rig waits one per scan.
pub const SCAN_PERIOD_S: f64 = 0.1;

/// A sensor rig on the crawler's body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Rig {
    /// The paper's arm, carrying out the scenario's own sensing plan.
    Arm,
    /// A nodding (pitching) unit on the body, as Kurt3D's.
    Nodding,
    /// A rolling unit, turning the sensor about the forward axis.
    Rolling,
    /// Fixed tilted sensors.
    Fixed,
    /// The arm moved by the view planner (`[planner]`, docs/planner.md): its views chosen
    /// from its own scans as it goes, stop-scan-go as every rig.
    Planned,
}

impl Rig {
    /// The paper's arm and the conventional rigs, in the order they are reported.
    pub const ALL: [Rig; 4] = [Rig::Arm, Rig::Nodding, Rig::Rolling, Rig::Fixed];

    /// The rigs `twin compare` sets side by side when none are named: [`Rig::ALL`], and
    /// the planned arm when the scenario has a `[planner]`.
    pub fn defaults_for(scenario: &crawler_sim::scenario::Scenario) -> Vec<Rig> {
        let mut rigs = Self::ALL.to_vec();
        if scenario.planner.is_some() {
            rigs.push(Self::Planned);
        }
        rigs
    }

    /// The rig's name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Arm => "arm",
            Self::Nodding => "nodding",
            Self::Rolling => "rolling",
            Self::Fixed => "fixed",
            Self::Planned => "planned",
        }
    }

    /// The rig called `name`; an error lists the names.
    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .chain([Self::Planned])
            .find(|rig| rig.name() == name.trim())
            .ok_or_else(|| {
                Error::setting(
                    "--rigs",
                    format!(
                        "'{name}' is not a rig; the rigs are arm, nodding, rolling, fixed, \
                         planned"
                    ),
                )
            })
    }

    /// Where the rig's motion comes from.
    pub fn source(self) -> &'static str {
        match self {
            Self::Arm => "the paper's arm, the scenario's sweeps (sec. IV)",
            Self::Nodding => {
                "Kurt3D's AIS 3D LRF: 120 deg pitch span in 128 planes (its coarsest vertical \
                 resolution), stop-scan-go (Surmann et al. 2003)"
            }
            Self::Rolling => {
                "a half turn about the forward axis (a scan plane holding its rotation axis \
                 covers every direction in 180 deg), 128 planes as the nodding rig"
            }
            Self::Fixed => "three fixed URG-04LX pitched 0, 30 and 60 deg down (a stated choice)",
            Self::Planned => "the arm moved by the view planner, the scenario's [planner]",
        }
    }

    /// Scans a moving rig takes over its joint's span; 1 per sensor for a fixed rig (the
    /// arm's come from the scenario's plan, and this is not asked of it).
    fn planes(self) -> usize {
        match self {
            Self::Nodding | Self::Rolling => 128,
            Self::Arm | Self::Fixed | Self::Planned => 1,
        }
    }

    /// The rig's description, beside the scenario's robot description (`rigs/<name>.urdf`
    /// in its folder); `None` for the arm, planned or not.
    fn description_path(self, robot_urdf: &Path) -> Option<std::path::PathBuf> {
        let folder = robot_urdf.parent().unwrap_or(Path::new("."));
        (!matches!(self, Self::Arm | Self::Planned))
            .then(|| folder.join("rigs").join(format!("{}.urdf", self.name())))
    }
}

/// One scan a rig takes standing still.
#[derive(Debug, Clone)]
pub struct PlannedScan {
    /// Which sweep of the plan (the sensor, for a fixed rig).
    pub sweep: usize,
    /// What the rig was set to.
    pub target: ScanTarget,
    /// The arm's joint angles (zero for a rig).
    pub joints: ArmJoints,
    /// rH_s of eq. (1): the laser in base_link.
    pub base_from_laser: Isometry3<f64>,
    /// Links that must stay clear of the scene, in base_link: the arm's, or the laser's.
    pub links: Vec<(String, Isometry3<f64>)>,
    /// Time to move here from the previous scan at the joints' rated speed, s.
    pub move_s: f64,
}

/// A rig ready to plan its scans.
#[derive(Debug, Clone)]
pub enum LoadedRig {
    /// The arm of the scenario's robot.
    Arm,
    /// A conventional rig read from its description.
    Model(Rig, RigModel),
    /// The arm moved by the view planner as the scenario's `[planner]` says.
    Planned(Box<PlannerConfig>),
}

impl LoadedRig {
    /// Loads `rig` for the scenario `loaded`; the planned arm needs its `[planner]`.
    pub fn load(rig: Rig, loaded: &Loaded) -> Result<Self> {
        if rig == Rig::Planned {
            let config = loaded.scenario.planner.clone().ok_or_else(|| {
                Error::setting(
                    "--rigs planned",
                    format!(
                        "scenario '{}' has no [planner] table: add one with the region and \
                         budget_s (see scenarios/valley.toml)",
                        loaded.scenario.name
                    ),
                )
            })?;
            return Ok(Self::Planned(Box::new(config)));
        }
        match rig.description_path(&loaded.scenario.urdf_path()) {
            None => Ok(Self::Arm),
            Some(path) => {
                let description = RobotDescription::read_file(&path)?;
                Ok(Self::Model(rig, RigModel::from_description(&description)?))
            }
        }
    }

    /// What the rig takes at `stand`: its planned scans through the URG-04LX emulation
    /// (those out of reach counted as blocked), or the planner's views of the `judged`
    /// region (world) as it chooses them; `seed` seeds the sensor noise.
    pub fn take(
        &self,
        loaded: &Loaded,
        stand: &Stand,
        judged: &crawler_sim::scenario::Region,
        seed: u64,
        noise: NoiseMode,
    ) -> Result<TakenScans> {
        match self {
            Self::Planned(config) => take_planned(loaded, stand, config, judged, seed, noise),
            Self::Arm | Self::Model(..) => {
                let (plan, unreachable) = self.plan(loaded, &stand.tilt())?;
                let mut taken = take_scans(&loaded.scenario, stand, &plan, seed, noise);
                taken.blocked += unreachable;
                Ok(taken)
            }
        }
    }

    /// The scans at a stand with body tilt `tilt`, in order, and how many planned targets
    /// are out of reach there: the scenario's sweeps for the arm, the joint's span in even
    /// steps for each sensor of a rig.
    pub fn plan(&self, loaded: &Loaded, tilt: &TiltEstimate) -> Result<(Vec<PlannedScan>, usize)> {
        match self {
            Self::Arm => plan_arm(loaded, tilt),
            Self::Model(rig, model) => plan_model(*rig, model).map(|scans| (scans, 0)),
            Self::Planned(_) => Err(Error::setting(
                "--rigs planned",
                "the planned arm chooses its scans as it goes; it has no plan ahead",
            )),
        }
    }
}

fn plan_arm(loaded: &Loaded, tilt: &TiltEstimate) -> Result<(Vec<PlannedScan>, usize)> {
    let controller = SensingController::new(&loaded.arm, UnitQuaternion::identity());
    let limits = loaded.arm.joint_limits();
    let mut last: Option<ArmJoints> = None;
    let mut scans = Vec::new();
    let mut unreachable = 0;
    for (index, sweep) in loaded.scenario.sensing.sweeps.iter().enumerate() {
        for (target, joints) in controller.each_sweep_target(index, sweep, tilt) {
            let Ok(joints) = joints else {
                unreachable += 1;
                continue;
            };
            let move_s = last.map_or(0.0, |from| from.move_time_s(joints, &limits));
            last = Some(joints);
            scans.push(PlannedScan {
                sweep: index,
                target,
                joints,
                base_from_laser: loaded.arm.base_from_laser(joints),
                links: loaded.arm.link_poses(joints),
                move_s,
            });
        }
    }
    if loaded.scenario.sensing.sweeps.is_empty() {
        return Err(Error::setting(
            "sensing.sweep",
            "the arm has no sweep to compare; the scenario's plan is empty",
        ));
    }
    Ok((scans, unreachable))
}

fn plan_model(rig: Rig, model: &RigModel) -> Result<Vec<PlannedScan>> {
    let angles = model.sweep_angles_rad(rig.planes()).ok_or_else(|| {
        Error::setting(
            format!("rig {}", rig.name()),
            "a moving rig needs at least 2 planes",
        )
    })?;
    let velocity = model.joint().map_or(f64::INFINITY, |j| j.velocity_radps);
    let mut scans = Vec::new();
    for sensor in 0..model.sensor_count() {
        let mut last = None;
        for &angle_rad in &angles {
            let Some(base_from_laser) = model.base_from_sensor(sensor, angle_rad) else {
                continue;
            };
            let move_s = last.map_or(0.0, |from: f64| (angle_rad - from).abs() / velocity);
            last = Some(angle_rad);
            scans.push(PlannedScan {
                sweep: sensor,
                target: ScanTarget::Rig { sensor, angle_rad },
                joints: ArmJoints::default(),
                base_from_laser,
                // The case is the crawler's laser link (the same URG-04LX) wherever it sits.
                links: vec![(LASER_CASE_LINK.to_owned(), base_from_laser)],
                move_s,
            });
        }
    }
    Ok(scans)
}

/// The crawler's link whose collision box is the URG-04LX case.
const LASER_CASE_LINK: &str = "laser";
