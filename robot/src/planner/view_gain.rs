//! What a planar scan from a given pose would add to a coverage map: the unknown voxels its
//! beams would reach, each weighted by how well a reading there would measure a surface,
//! and how much better it would measure the surfaces already seen.

use std::collections::{BTreeMap, HashMap};
use std::ops::ControlFlow;

use nalgebra::{Isometry3, Point3, Vector3};

use super::coverage_map::{CoverageMap, VoxelState};
use super::region::Region;
use crate::devices::ScanGeometry;

/// Least improvement of a measured voxel's quality a view is credited with.
pub(super) const MIN_QUALITY_GAIN: f64 = 0.05;

/// A planar scan as the planner considers it: where its laser frame would be, and which of
/// the device's steps it casts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarView {
    /// The laser frame in the map frame.
    pub map_from_laser: Isometry3<f64>,
    /// The device's steps and range.
    pub geometry: ScanGeometry,
    /// Every this many steps is cast (the gain scales back by it). 1 casts them all.
    pub step_stride: u16,
}

impl PlanarView {
    /// The scan's origin (map frame) and each cast beam's unit direction.
    fn beams(&self) -> (Point3<f64>, impl Iterator<Item = Vector3<f64>> + '_) {
        let geometry = self.geometry;
        let steps = (geometry.first_step..=geometry.last_step)
            .step_by(usize::from(self.step_stride.max(1)))
            .map(move |step| {
                let angle_rad = geometry.angle_rad(step);
                self.map_from_laser.rotation * Vector3::new(angle_rad.cos(), angle_rad.sin(), 0.0)
            });
        (self.map_from_laser * Point3::origin(), steps)
    }
}

/// A view's expected gain.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ViewGain {
    /// Unknown voxels its beams would be expected to reach (a beam stops at a measured
    /// voxel, and at an unknown one with the surface prior's chance).
    pub unknown_voxels: f64,
    /// The expected quality of the surfaces they would measure there.
    pub unknown_quality: f64,
    /// How much better it would measure the measured voxels its beams end on (the new
    /// quality over the best so far, where it is better), summed.
    pub quality_gain: f64,
    /// What it would add to the facing points, by their weights (measured surfaces):
    /// their exact beams are cast, not the strided ones.
    pub facing_gain: f64,
}

impl ViewGain {
    /// The gain in measured-voxel equivalents: the quality new voxels would be measured at
    /// plus the quality added to voxels measured before.
    pub fn total(&self) -> f64 {
        self.unknown_quality + self.quality_gain + self.facing_gain
    }

    fn add(&mut self, other: &Self) {
        self.unknown_voxels += other.unknown_voxels;
        self.unknown_quality += other.unknown_quality;
        self.quality_gain += other.quality_gain;
        self.facing_gain += other.facing_gain;
    }

    fn scaled(self, by: f64) -> Self {
        Self {
            unknown_voxels: self.unknown_voxels * by,
            unknown_quality: self.unknown_quality * by,
            quality_gain: self.quality_gain * by,
            facing_gain: self.facing_gain,
        }
    }
}

impl CoverageMap {
    /// The expected gain of `view` in the region of `interest`: each cast beam walks the
    /// map from the scan's origin up to the device's range, through unknown voxels while
    /// no surface stops it (each holds one with the surface prior's chance), ending on the
    /// first measured voxel; it counts what it would measure inside `interest` only, and is
    /// stopped by what lies anywhere in the map.
    pub fn gain_of(&self, view: &PlanarView, interest: &Region) -> ViewGain {
        let mut gain = ViewGain::default();
        self.credit_view(view, interest, |_, credit| gain.add(&credit));
        gain.scaled(f64::from(view.step_stride.max(1)))
    }

    /// The expected gains of the scans `views` taken one after another (a sweep), each
    /// the part it adds to those before it: a voxel that several would measure is credited
    /// once, with the most any of them adds there, to the scans that raise it (the map is
    /// not updated between them, so what one scan measures stops the next one's beams only
    /// where the map already does). The parts sum to the sweep's gain; voxels are merged
    /// in order, so the sums are the same on every run.
    pub fn gains_of_views(&self, views: &[PlanarView], interest: &Region) -> Vec<ViewGain> {
        let mut best: BTreeMap<[usize; 3], ViewGain> = BTreeMap::new();
        views
            .iter()
            .map(|view| {
                let mut this: BTreeMap<[usize; 3], ViewGain> = BTreeMap::new();
                self.credit_view(view, interest, |voxel, credit| {
                    this.entry(voxel).or_default().add(&credit);
                });
                let mut part = ViewGain::default();
                for (voxel, credit) in this {
                    let kept = best.entry(voxel).or_default();
                    if credit.total() > kept.total() {
                        part.add(&ViewGain {
                            unknown_voxels: credit.unknown_voxels - kept.unknown_voxels,
                            unknown_quality: credit.unknown_quality - kept.unknown_quality,
                            quality_gain: credit.quality_gain - kept.quality_gain,
                            facing_gain: 0.0,
                        });
                        *kept = credit;
                    }
                }
                part.scaled(f64::from(view.step_stride.max(1)))
            })
            .collect()
    }

    /// Gives `credit` what each cast beam of `view` is expected to add at each voxel of
    /// the region of `interest` (unscaled by the stride).
    fn credit_view(
        &self,
        view: &PlanarView,
        interest: &Region,
        mut credit: impl FnMut([usize; 3], ViewGain),
    ) {
        let max_range_m = self.cast_range_m(&view.geometry);
        let min_range_m = f64::from(view.geometry.min_range_mm) * 1e-3;
        let (origin, directions) = view.beams();
        for direction in directions {
            self.beam_gain(
                &origin,
                &direction,
                min_range_m,
                max_range_m,
                interest,
                &mut credit,
            );
        }
    }

    /// How much of the unseen space that blocks the arm `view` would see: of the points
    /// `blocking` (map frame: where the arm's moves to better views would reach lower than
    /// any beam has seen), the columns whose cast beams would reach down to the point's
    /// layer, each counted once, weighted by the chance its beam gets there past unseen
    /// surfaces (the prior's).
    pub fn unseen_reach(&self, view: &PlanarView, blocking: &[Point3<f64>]) -> f64 {
        let mut lowest: HashMap<[usize; 2], usize> = HashMap::new();
        for point in blocking {
            if let Some([i, j, k]) = self.grid().voxel_of(point) {
                let layer = lowest.entry([i, j]).or_insert(k);
                *layer = (*layer).min(k);
            }
        }
        if lowest.is_empty() {
            return 0.0;
        }
        let max_range_m = self.cast_range_m(&view.geometry);
        // Ordered, so that the sum is the same on every run.
        let mut reached: BTreeMap<[usize; 2], f64> = BTreeMap::new();
        let (origin, directions) = view.beams();
        for direction in directions {
            let mut reaches = 1.0;
            self.grid()
                .walk(&origin, &direction, max_range_m, |voxel, _| {
                    let [i, j, k] = voxel;
                    if lowest.get(&[i, j]).is_some_and(|&layer| k <= layer) {
                        let chance = reached.entry([i, j]).or_insert(0.0);
                        *chance = chance.max(reaches);
                    }
                    self.pass_through(voxel, &mut reaches)
                });
        }
        reached.values().sum()
    }

    /// A cast beam at `voxel` on its way: stopped by the robot's body and by a measured
    /// voxel, past an unknown one with the chance it holds no surface (taken from
    /// `reaches`), on through free space.
    pub(super) fn pass_through(&self, voxel: [usize; 3], reaches: &mut f64) -> ControlFlow<()> {
        if self.is_robot_body(voxel) {
            return ControlFlow::Break(());
        }
        match self.cell(voxel).0 {
            VoxelState::Measured => ControlFlow::Break(()),
            VoxelState::Unknown => {
                *reaches *= 1.0 - self.surface_chance(voxel);
                ControlFlow::Continue(())
            }
            VoxelState::Free => ControlFlow::Continue(()),
        }
    }

    /// How far a cast beam goes: the sensor's range, or the quality model's if shorter.
    fn cast_range_m(&self, geometry: &ScanGeometry) -> f64 {
        self.quality_model()
            .max_range_m
            .min(f64::from(geometry.max_range_mm) * 1e-3)
    }

    /// One beam's gain (see [`CoverageMap::gain_of`]): through unknown voxels it goes on
    /// only while no surface stops it, each holding one with the prior's chance; a surface
    /// met there would be measured at the quality its range and the prior's orientations
    /// give.
    fn beam_gain(
        &self,
        origin: &Point3<f64>,
        direction: &Vector3<f64>,
        min_range_m: f64,
        max_range_m: f64,
        interest: &Region,
        credit: &mut impl FnMut([usize; 3], ViewGain),
    ) {
        let quality = *self.quality_model();
        let prior = *self.surface_prior();
        let mut reaches = 1.0;
        let mut entered_m = 0.0;
        self.grid()
            .walk(origin, direction, max_range_m, |voxel, leaves_m| {
                let range_m = 0.5 * (entered_m + leaves_m);
                entered_m = leaves_m;
                if range_m < min_range_m {
                    return ControlFlow::Continue(());
                }
                if self.is_robot_body(voxel) {
                    return ControlFlow::Break(());
                }
                let counts = interest.contains(&self.grid().centre_of(voxel));
                let surface_chance = self.surface_chance(voxel);
                match self.cell(voxel) {
                    (VoxelState::Unknown, _) if !counts => {
                        reaches *= 1.0 - surface_chance;
                        ControlFlow::Continue(())
                    }
                    (VoxelState::Measured, _) if !counts => ControlFlow::Break(()),
                    (VoxelState::Unknown, _) => {
                        credit(
                            voxel,
                            ViewGain {
                                unknown_voxels: reaches,
                                unknown_quality: reaches
                                    * surface_chance
                                    * prior.expected_quality(&quality, range_m, direction),
                                quality_gain: 0.0,
                                facing_gain: 0.0,
                            },
                        );
                        reaches *= 1.0 - surface_chance;
                        ControlFlow::Continue(())
                    }
                    (VoxelState::Free, _) => ControlFlow::Continue(()),
                    (VoxelState::Measured, best) => {
                        // Improvements within the margin are the estimate's own error
                        // (the voxel's centre for the reading's end), not a better
                        // reading.
                        let better = self.quality_along(voxel, range_m, direction) - best;
                        if better > MIN_QUALITY_GAIN {
                            credit(
                                voxel,
                                ViewGain {
                                    quality_gain: reaches * better,
                                    ..ViewGain::default()
                                },
                            );
                        }
                        ControlFlow::Break(())
                    }
                }
            });
    }
}
