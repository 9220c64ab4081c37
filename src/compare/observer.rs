//! What `twin compare` shows as it goes: the scene, each rig's cloud and coverage, and the
//! comparison; the rerun recording is one such observer (the outputs crate's).

use crawler_sim::scenario::Scenario;
use nalgebra::Point3;

use super::{Comparison, Rig};
use crate::error::Result;
use crate::evaluation::FaceGrid;

/// One rig at the first stand, world frame.
#[derive(Debug, Clone, Copy)]
pub struct RigView<'a> {
    /// The rig.
    pub rig: Rig,
    /// Every point it measured, world frame, m.
    pub points: &'a [Point3<f64>],
    /// Where its sensor was for each scan, world frame, m.
    pub sensors: &'a [Point3<f64>],
    /// The judged faces' grids.
    pub grids: &'a [FaceGrid],
    /// The measured points on each of `grids`' faces.
    pub on_faces: &'a [Vec<Point3<f64>>],
}

/// Sees a comparison as it goes; every hook does nothing by default.
pub trait CompareObserver {
    /// The comparison starts in `scenario`'s scene.
    fn started(&mut self, _scenario: &Scenario) {}

    /// A rig was measured at the first stand.
    fn rig(&mut self, _view: &RigView<'_>) {}

    /// The comparison is complete: writes what it keeps and closes.
    fn finished(&mut self, _comparison: &Comparison) -> Result<()> {
        Ok(())
    }
}

/// Shows nothing.
impl CompareObserver for () {}
