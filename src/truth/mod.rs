//! Ground truth: what only the simulator (or the truth log of a `twin serve`) knows, put
//! into the robot's map frame for evaluation, and attached to a run's scans.

mod map_truth;
mod scan_truths;

pub use map_truth::{MapTruth, nominal_start};
pub use scan_truths::{TruthSource, attach_truth};
