//! A whole run's scans placed at once: the loop over the incremental [`Mapper`].

use super::{MappedScan, Mapper, MapperConfig, MappingMethod, ScanOutcome};
use crate::cloud::PointCloud;
use crate::mapping::{MapScore, MapScoreConfig};
use crate::sensing::RecordedScan;

/// A mapped run: every scan's placement and the map.
#[derive(Debug, Clone)]
pub struct MapResult {
    /// The method.
    pub method: MappingMethod,
    /// Every scan, in order.
    pub scans: Vec<MappedScan>,
    /// All scans' points at their placed poses, map frame.
    pub cloud: PointCloud,
}

impl MapResult {
    /// An empty map of `method`.
    pub fn new(method: MappingMethod) -> Self {
        Self {
            method,
            scans: Vec::new(),
            cloud: PointCloud::new(),
        }
    }

    /// Scans whose registration was rejected (odometry pose kept).
    pub fn rejected_scans(&self) -> usize {
        self.count(|o| matches!(o, ScanOutcome::Rejected { .. }))
    }

    /// Scans whose registration was accepted.
    pub fn registered_scans(&self) -> usize {
        self.count(|o| matches!(o, ScanOutcome::Registered(_)))
    }

    /// Scans for which no model could be built (odometry pose kept).
    pub fn model_failed_scans(&self) -> usize {
        self.count(|o| matches!(o, ScanOutcome::ModelFailed { .. }))
    }

    /// The map's sharpness, scored without the truth (see [`MapScore`]).
    pub fn score(&self, config: &MapScoreConfig) -> MapScore {
        MapScore::of(self.cloud.points(), config)
    }

    fn count(&self, keep: impl Fn(&ScanOutcome) -> bool) -> usize {
        self.scans.iter().filter(|s| keep(&s.outcome)).count()
    }
}

/// Places `scans` (their `map_from_base` is the odometry pose) by `method`: one
/// [`Mapper::add_scan`] per scan, in order.
pub fn map_scans(
    scans: &[RecordedScan],
    method: MappingMethod,
    config: &MapperConfig,
) -> MapResult {
    let mut mapper = Mapper::new(method, *config);
    let mut result = MapResult::new(method);
    for scan in scans {
        let added = mapper.add_scan(scan);
        for revised in added.revised {
            if let Some(earlier) = result
                .scans
                .iter_mut()
                .rev()
                .find(|s| s.index == revised.index)
            {
                *earlier = revised;
            }
        }
        result.scans.push(added.scan);
    }
    // The points last, at the final placements (icp_pose_graph revises earlier ones).
    for (scan, mapped) in scans.iter().zip(&result.scans) {
        result.cloud.extend(mapped.points_of(scan));
    }
    result
}
