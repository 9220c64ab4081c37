//! What became of one scan in the mapper: which model it was registered against and how
//! well, or why it kept its odometry pose. Every case is typed and carries its numbers.

use serde::{Deserialize, Serialize};

use super::Rejection;
use crate::mapping::{BracketError, InterpolationError};

/// Which earlier scans a registration used as its model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ModelUsed {
    /// One earlier scan, as it was placed.
    Nearest {
        /// Its index in the run.
        scan: u32,
    },
    /// The interpolated model between two earlier scans, with the ratio of eq. (3).
    Interpolated {
        /// The lower scan (h1).
        lower: u32,
        /// The upper scan (h2).
        upper: u32,
        /// r of eq. (3).
        r: f64,
    },
    /// No earlier scan brackets the height: the nearest-height one, as the fallback.
    NoBracket {
        /// Its index in the run.
        scan: u32,
    },
    /// The last few earlier scans together, as placed.
    LocalMap {
        /// The first of them.
        first: u32,
        /// The last of them.
        last: u32,
        /// How many.
        scans: u32,
    },
    /// Each of several earlier scans on its own, every registration a tie in the window
    /// of poses solved together.
    PoseGraph {
        /// The earliest scan registered against.
        first: u32,
        /// The latest.
        last: u32,
        /// Registrations kept as ties.
        ties: u32,
        /// Registrations accepted at first and dropped later, contradicted by the window.
        dropped: u32,
    },
}

/// Why no model could be built for a scan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(rename_all = "snake_case")]
pub enum ModelError {
    /// The heights could not be compared to choose the model scans.
    #[error(transparent)]
    Bracket(#[from] BracketError),
    /// The interpolated model of eq. 2-8 is not defined for the chosen scans.
    #[error(transparent)]
    Interpolation(#[from] InterpolationError),
    /// Every earlier scan stood further away than the model window: none shares enough of
    /// the scene with this one.
    #[error("no earlier scan stood within {window_m} m (the mapper's model_window_m)")]
    NoScanInWindow {
        /// The window, m.
        window_m: f64,
    },
}

/// An accepted registration: the model and the ICP's diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Registration {
    /// The model the scan was registered against.
    pub model: ModelUsed,
    /// ICP iterations.
    pub iterations: usize,
    /// RMS residual at the answer, m.
    pub rms_m: f64,
    /// Fraction of the scan's points matched.
    pub inlier_ratio: f64,
    /// The correction's translation, m.
    pub correction_m: f64,
    /// The correction's rotation, deg.
    pub correction_deg: f64,
    /// The correction's squared Mahalanobis distance under the prior (how many prior
    /// standard deviations, squared, the scene moved the pose); absent without a prior.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prior_chi2: Option<f64>,
    /// Which directions the scene fixed and which the prior held; absent without a prior.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene_share: Option<SceneShare>,
    /// `icp_pose_graph` only: the angle its window estimated, when the scan was added,
    /// from the direction the odometry says the robot travelled to the one the sensor saw
    /// (minus the sensor's mount yaw: a sensor turned on its bracket sees the travel turned
    /// the other way), deg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub travel_angle_deg: Option<f64>,
}

/// What became of one scan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "OutcomeRecord", from = "OutcomeRecord")]
pub enum ScanOutcome {
    /// The first scan of an ICP method: nothing earlier to register against, so it starts
    /// the map at its odometry pose.
    FirstScan,
    /// Placed by odometry alone: the method registers nothing.
    Odometry,
    /// Registered, and the correction accepted.
    Registered(Registration),
    /// No model could be built from the earlier scans: the prior is kept.
    ModelFailed {
        /// Why.
        error: ModelError,
    },
    /// The registration failed or diverged (past the mapper's bounds): the prior is kept.
    Rejected {
        /// Why, with the numbers.
        rejection: Rejection,
    },
}

impl ScanOutcome {
    /// The accepted registration, if the scan was registered.
    pub fn registration(&self) -> Option<&Registration> {
        match self {
            Self::Registered(registration) => Some(registration),
            _ => None,
        }
    }
}

/// How an outcome is written: tagged by `kind`, failures with their text as `reason`
/// beside the typed cause (the text is derived; reading ignores it).
#[derive(Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum OutcomeRecord {
    FirstScan,
    Odometry,
    Registered(Registration),
    ModelFailed {
        #[serde(default)]
        reason: String,
        error: ModelError,
    },
    Rejected {
        #[serde(default)]
        reason: String,
        rejection: Rejection,
    },
}

impl From<ScanOutcome> for OutcomeRecord {
    fn from(outcome: ScanOutcome) -> Self {
        match outcome {
            ScanOutcome::FirstScan => Self::FirstScan,
            ScanOutcome::Odometry => Self::Odometry,
            ScanOutcome::Registered(registration) => Self::Registered(registration),
            ScanOutcome::ModelFailed { error } => Self::ModelFailed {
                reason: error.to_string(),
                error,
            },
            ScanOutcome::Rejected { rejection } => Self::Rejected {
                reason: rejection.to_string(),
                rejection,
            },
        }
    }
}

impl From<OutcomeRecord> for ScanOutcome {
    fn from(record: OutcomeRecord) -> Self {
        match record {
            OutcomeRecord::FirstScan => Self::FirstScan,
            OutcomeRecord::Odometry => Self::Odometry,
            OutcomeRecord::Registered(registration) => Self::Registered(registration),
            OutcomeRecord::ModelFailed { error, .. } => Self::ModelFailed { error },
            OutcomeRecord::Rejected { rejection, .. } => Self::Rejected { rejection },
        }
    }
}

/// Which directions of a scan's pose the scene fixed: for each of the robot's axes the
/// share of the combined information (scene and prior) that came from the scene, in
/// [0, 1]. Near 1 the registration decided; near 0 the odometry (and tilt) prior held it:
/// in a corridor with bare walls `along` is near 0 while `across` and `yaw` are near 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SceneShare {
    /// Along the robot's heading.
    pub along: f64,
    /// Across it, in the ground plane.
    pub across: f64,
    /// The heading itself.
    pub yaw: f64,
}

impl SceneShare {
    /// The shares of `scene` in `scene + prior` (informations about the sensor, map axes,
    /// `[x, y, z, rotation]`) along `heading` (unit, map x-y plane), across it, and in yaw.
    pub fn of(
        scene: &nalgebra::Matrix6<f64>,
        prior: &nalgebra::Matrix6<f64>,
        heading: &nalgebra::Vector3<f64>,
    ) -> Self {
        use crate::mapping::pose_block::quadratic_form;
        use nalgebra::Vector6;
        let share = |direction: Vector6<f64>| {
            let s = quadratic_form(scene, &direction);
            let p = quadratic_form(prior, &direction);
            if s + p > 0.0 { s / (s + p) } else { 0.0 }
        };
        Self {
            along: share(Vector6::new(heading.x, heading.y, 0.0, 0.0, 0.0, 0.0)),
            across: share(Vector6::new(-heading.y, heading.x, 0.0, 0.0, 0.0, 0.0)),
            yaw: share(Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0)),
        }
    }
}
