//! The simulator's error type.

use crawler_robot::description::DescriptionError;

use crate::scenario::ScenarioError;

/// Why the twin could not be built or could not go on.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SimError {
    /// The scenario file is unusable (wrapped in an `Arc` so a stored fault can be cloned).
    #[error(transparent)]
    Scenario(std::sync::Arc<ScenarioError>),
    /// The robot description is unusable.
    #[error(transparent)]
    Description(std::sync::Arc<DescriptionError>),
    /// The description lacks something the simulator needs (a track link, an arm joint).
    #[error("{source_name}: {detail}")]
    Model {
        /// The URDF file.
        source_name: String,
        /// What is missing.
        detail: String,
    },
    /// The robot tipped over: its body tilted past the scenario's limit.
    #[error(
        "the robot tipped over at t = {time_s:.3} s: body tilt {tilt_deg:.1} deg exceeds the limit \
         of {limit_deg:.1} deg (physics.tip_limit_deg); the run was stopped"
    )]
    TippedOver {
        /// Simulated time, s.
        time_s: f64,
        /// Angle between base_link z and world up, deg.
        tilt_deg: f64,
        /// The scenario's limit, deg.
        limit_deg: f64,
    },
    /// The simulation blew up: a non-finite state or a body moving impossibly fast.
    #[error(
        "the simulation became unstable at t = {time_s:.3} s: {detail}; try a smaller \
         physics.time_step_s"
    )]
    Unstable {
        /// Simulated time, s.
        time_s: f64,
        /// Which body and what value.
        detail: String,
    },
}

impl From<ScenarioError> for SimError {
    fn from(err: ScenarioError) -> Self {
        Self::Scenario(std::sync::Arc::new(err))
    }
}

impl From<DescriptionError> for SimError {
    fn from(err: DescriptionError) -> Self {
        Self::Description(std::sync::Arc::new(err))
    }
}

/// `Result` with [`SimError`].
pub type Result<T, E = SimError> = std::result::Result<T, E>;
