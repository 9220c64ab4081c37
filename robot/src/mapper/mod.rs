//! The mapper of paper sec. VI: every scan placed by odometry, then (for the ICP methods)
//! corrected by registering it against a model built from earlier scans; the map is all
//! scans at their corrected poses. Three methods share the code so that one run compares
//! them: odometry only, ICP against the nearest-height earlier scan, and ICP against the
//! paper's interpolated model scan (eq. 2-8).

mod config;
mod method;
mod run;

pub use config::MapperConfig;
pub use method::MappingMethod;
pub use run::{MapResult, MappedScan, ModelUsed, ScanOutcome, map_scans};

#[cfg(test)]
mod tests;
