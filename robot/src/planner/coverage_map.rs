//! What the robot knows of its region of interest from its own scans: each voxel unknown,
//! seen free (a beam passed through it), or measured (a beam ended in it), and how well
//! the best reading of a measured voxel measured it.

use std::collections::HashMap;
use std::ops::ControlFlow;

use nalgebra::{Isometry3, Point3, Vector3};

use super::error::PlannerError;
use super::measurement_quality::MeasurementQuality;
use super::region::Region;
use super::surface_prior::SurfacePrior;
use super::voxel_walk::Grid;
use crate::devices::RangeReading;
use crate::evaluation::{PlaneFitConfig, fit_plane_with};
use crate::sensing::RecordedScan;

/// Most voxels a map holds (80 MiB of cells).
const MAX_VOXELS: usize = 1 << 22;
/// The fit of a measured voxel's neighbours that gives its normal: six voxels at least,
/// their narrow spread in the plane a tenth of the wide one at least (a line of voxels has
/// no plane).
const NORMAL_FIT: PlaneFitConfig = PlaneFitConfig {
    min_points: 6,
    min_aspect_ratio: 0.1,
};
/// The URG-04LX's error code for a beam that found nothing: "possibly an object at 22 m",
/// beyond its range.
const NOTHING_WITHIN_RANGE: u16 = 0;

/// Where a returned beam ended: its voxel, its point and the surface's normal there (map
/// frame), as the map has it with the beam's scan in.
struct BeamEnd {
    voxel: [usize; 3],
    point_m: Point3<f64>,
    normal: Option<Vector3<f64>>,
}

/// One beam of a scan, in the laser frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Beam {
    /// It returned from this point.
    Return(Point3<f64>),
    /// It found nothing within the sensor's range, along this direction.
    NothingWithinRange(Vector3<f64>),
}

/// What the scans say of one voxel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VoxelState {
    /// No beam has reached it.
    #[default]
    Unknown,
    /// A beam passed through it.
    Free,
    /// A beam ended in it: a surface is there.
    Measured,
}

#[derive(Debug, Clone, Copy, Default)]
struct Cell {
    state: VoxelState,
    /// The best reading that ended in it: its range, m, and its unit direction (map
    /// frame). Its quality is worked out with the surface's normal as the map has it now,
    /// so that a reading and the next are judged alike.
    range_m: f32,
    direction: [f32; 3],
    /// A measured voxel touches it (of the 26 around it).
    beside_surface: bool,
    /// The robot's own body fills it (in part): a beam the planner casts stops there.
    robot_body: bool,
}

/// How many voxels of the map are in each state, and the measured ones' mean quality.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CoverageCounts {
    /// Voxels no beam has reached.
    pub unknown: usize,
    /// Voxels a beam passed through.
    pub free: usize,
    /// Voxels a beam ended in.
    pub measured: usize,
    /// The measured voxels' summed quality.
    pub quality_sum: f64,
}

/// A voxel map of a [`Region`] in the map frame.
#[derive(Debug, Clone)]
pub struct CoverageMap {
    region: Region,
    grid: Grid,
    cells: Vec<Cell>,
    /// Per column of voxels (x, y), the lowest layer a beam has reached (freed or
    /// measured), `u32::MAX` for none: what the arm may descend to where it cannot see.
    lowest_seen: Vec<u32>,
    /// Per layer of voxels (z), how many beams crossed one of its voxels and how many
    /// ended in one: how often a beam meets a surface at that height, as the scans found.
    layer_beams: Vec<[u32; 2]>,
    quality: MeasurementQuality,
    prior: SurfacePrior,
    /// The prior's chance of a surface in one voxel, kept with it: the beams' walks ask
    /// for it at every unseen voxel.
    prior_chance: f64,
}

impl CoverageMap {
    /// An all-unknown map of `region` in voxels of `voxel_m`, judging readings by
    /// `quality`.
    pub fn new(
        region: Region,
        voxel_m: f64,
        quality: MeasurementQuality,
    ) -> Result<Self, PlannerError> {
        region.validate()?;
        if !(voxel_m.is_finite() && voxel_m > 0.0) {
            return Err(crate::ConfigError::new("voxel_m", voxel_m, "a finite edge > 0, m").into());
        }
        let size_m = region.size_m();
        let dims_f = size_m.map(|edge| (edge / voxel_m).ceil().max(1.0));
        let voxels = dims_f.iter().map(|&cells| cells as u128).product::<u128>();
        if voxels > MAX_VOXELS as u128 {
            return Err(PlannerError::TooManyVoxels {
                size_m,
                voxel_m,
                voxels,
                max: MAX_VOXELS,
            });
        }
        let dims = dims_f.map(|cells| cells as usize);
        Ok(Self {
            region,
            grid: Grid {
                origin_m: Point3::from(region.min_m),
                voxel_m,
                dims,
            },
            cells: vec![Cell::default(); voxels as usize],
            lowest_seen: vec![u32::MAX; dims[0] * dims[1]],
            layer_beams: vec![[0, 0]; dims[2]],
            quality,
            prior: SurfacePrior::default(),
            prior_chance: SurfacePrior::default().chance_in(voxel_m),
        })
    }

    /// The region it maps.
    pub fn region(&self) -> &Region {
        &self.region
    }

    /// The voxel edge, m.
    pub fn voxel_m(&self) -> f64 {
        self.grid.voxel_m
    }

    /// The sensor model it judges readings by.
    pub fn quality_model(&self) -> &MeasurementQuality {
        &self.quality
    }

    /// The same map expecting unseen surfaces by `prior`.
    pub fn with_surface_prior(mut self, prior: SurfacePrior) -> Self {
        self.prior_chance = prior.chance_in(self.voxel_m());
        self.prior = prior;
        self
    }

    /// What it expects of unseen space.
    pub fn surface_prior(&self) -> &SurfacePrior {
        &self.prior
    }

    pub(super) fn grid(&self) -> &Grid {
        &self.grid
    }

    fn index(&self, voxel: [usize; 3]) -> usize {
        self.grid.index(voxel)
    }

    /// The state of the voxel holding `point_m` (map frame), `None` outside the region.
    pub fn state_at(&self, point_m: &Point3<f64>) -> Option<VoxelState> {
        self.grid
            .voxel_of(point_m)
            .map(|voxel| self.cells[self.index(voxel)].state)
    }

    /// Whether a beam has reached the column of voxels holding `point_m` (map frame) at or
    /// below the point's layer: where nothing was seen, whether something stands up to
    /// the point is unknown; where a beam reached lower, the space above what it reached
    /// was seen through. `None` outside the region.
    pub fn seen_at_or_below(&self, point_m: &Point3<f64>) -> Option<bool> {
        let [i, j, k] = self.grid.voxel_of(point_m)?;
        Some(self.lowest_seen[i + j * self.grid.dims[0]] as usize <= k)
    }

    /// Marks the column of `voxel` as reached at its layer.
    fn mark_seen(lowest_seen: &mut [u32], dims: [usize; 3], [i, j, k]: [usize; 3]) {
        let column = &mut lowest_seen[i + j * dims[0]];
        *column = (*column).min(u32::try_from(k).unwrap_or(u32::MAX));
    }

    /// Whether a measured voxel touches `voxel`.
    pub(super) fn beside_surface(&self, voxel: [usize; 3]) -> bool {
        self.cells[self.index(voxel)].beside_surface
    }

    /// A voxel's state and, measured, its best reading's quality.
    pub(super) fn cell(&self, voxel: [usize; 3]) -> (VoxelState, f64) {
        let cell = self.cells[self.index(voxel)];
        match cell.state {
            VoxelState::Measured => (cell.state, self.reading_quality(voxel, &cell)),
            _ => (cell.state, 0.0),
        }
    }

    /// Marks the voxels holding `points_m` (map frame), which fill the robot's own body
    /// (its links that do not move with the arm): the planner's beams stop there, as the
    /// sensor's do on its own deck and tracks.
    pub fn mark_robot_body(&mut self, points_m: impl IntoIterator<Item = Point3<f64>>) {
        for point in points_m {
            if let Some(voxel) = self.grid.voxel_of(&point) {
                let at = self.grid.index(voxel);
                self.cells[at].robot_body = true;
            }
        }
    }

    /// Whether the robot's body fills `voxel` (see [`CoverageMap::mark_robot_body`]).
    pub(super) fn is_robot_body(&self, voxel: [usize; 3]) -> bool {
        self.cells[self.index(voxel)].robot_body
    }

    /// A voxel's best reading so far: its range, m, and its unit direction, map frame
    /// (zero for a voxel never measured).
    pub(super) fn best_reading(&self, voxel: [usize; 3]) -> (f64, Vector3<f64>) {
        let cell = self.cells[self.index(voxel)];
        (
            f64::from(cell.range_m),
            Vector3::from(cell.direction.map(f64::from)),
        )
    }

    /// The quality of `cell`'s best reading with the surface's normal at `voxel` now.
    fn reading_quality(&self, voxel: [usize; 3], cell: &Cell) -> f64 {
        let direction = Vector3::from(cell.direction.map(f64::from));
        self.quality_along(voxel, f64::from(cell.range_m), &direction)
    }

    /// The quality of a reading along `direction` ending at `voxel` from `range_m`, with
    /// the surface's normal there as the map has it (met normally where it has none).
    pub(super) fn quality_along(
        &self,
        voxel: [usize; 3],
        range_m: f64,
        direction: &Vector3<f64>,
    ) -> f64 {
        let incidence = self
            .normal_at(voxel)
            .map_or(0.0, |normal| incidence_deg(direction, &normal));
        self.quality.of(range_m, incidence)
    }

    /// Every measured voxel: its centre (map frame) and its best reading's quality.
    pub fn measured(&self) -> Vec<(Point3<f64>, f64)> {
        let dims = self.grid.dims;
        let mut measured = Vec::new();
        for k in 0..dims[2] {
            for j in 0..dims[1] {
                for i in 0..dims[0] {
                    if let (VoxelState::Measured, quality) = self.cell([i, j, k]) {
                        measured.push((self.grid.centre_of([i, j, k]), quality));
                    }
                }
            }
        }
        measured
    }

    /// The voxels in each state.
    pub fn counts(&self) -> CoverageCounts {
        self.counts_in(&self.region)
    }

    /// The voxels in each state whose centres lie in `region`.
    pub fn counts_in(&self, region: &Region) -> CoverageCounts {
        let mut counts = CoverageCounts::default();
        for k in 0..self.grid.dims[2] {
            for j in 0..self.grid.dims[1] {
                for i in 0..self.grid.dims[0] {
                    if !region.contains(&self.grid.centre_of([i, j, k])) {
                        continue;
                    }
                    match self.cell([i, j, k]) {
                        (VoxelState::Unknown, _) => counts.unknown += 1,
                        (VoxelState::Free, _) => counts.free += 1,
                        (VoxelState::Measured, quality) => {
                            counts.measured += 1;
                            counts.quality_sum += quality;
                        }
                    }
                }
            }
        }
        counts
    }

    /// Adds a scan's readings, its laser frame at `map_from_laser`: each returned beam
    /// measures the voxel it ended in, at the quality its range and its incidence on the
    /// surface there give (the surface's normal from the measured voxels around it, once
    /// every beam of the scan is in), and frees the voxels it crossed that the surface it
    /// met cannot pass through (see [`CoverageMap::may_hold_end_surface`]); a beam that
    /// found nothing within the sensor's range frees the voxels along all of it.
    pub fn insert(
        &mut self,
        map_from_laser: &Isometry3<f64>,
        beams: impl IntoIterator<Item = Beam>,
    ) {
        let origin = map_from_laser * Point3::origin();
        let mut rays: Vec<(Vector3<f64>, f64, Option<[usize; 3]>)> = Vec::new();
        for beam in beams {
            let (ray, returned) = match beam {
                Beam::Return(point) => (map_from_laser * point - origin, true),
                Beam::NothingWithinRange(direction) => (
                    map_from_laser.rotation * direction.normalize() * self.quality.max_range_m,
                    false,
                ),
            };
            let range_m = ray.norm();
            if !(range_m.is_finite() && range_m > 0.0) {
                continue;
            }
            let end_voxel = returned
                .then(|| self.grid.voxel_of(&(origin + ray)))
                .flatten();
            if let Some(voxel) = end_voxel {
                let at = self.index(voxel);
                self.layer_beams[voxel[2]][1] = self.layer_beams[voxel[2]][1].saturating_add(1);
                self.cells[at].state = VoxelState::Measured;
                Self::mark_seen(&mut self.lowest_seen, self.grid.dims, voxel);
            }
            rays.push((ray / range_m, range_m, end_voxel));
        }
        let mut normals: HashMap<[usize; 3], Option<Vector3<f64>>> = HashMap::new();
        for &(direction, range_m, end_voxel) in &rays {
            let end = end_voxel.map(|voxel| BeamEnd {
                voxel,
                point_m: origin + direction * range_m,
                normal: *normals
                    .entry(voxel)
                    .or_insert_with(|| self.normal_at(voxel)),
            });
            let (grid, cells, lowest_seen, layers) = (
                &self.grid,
                &mut self.cells,
                &mut self.lowest_seen,
                &mut self.layer_beams,
            );
            grid.walk(
                &origin,
                &direction,
                range_m,
                |voxel, _| -> ControlFlow<()> {
                    if let Some(end) = &end {
                        if voxel == end.voxel {
                            return ControlFlow::Break(());
                        }
                        if Self::may_hold_end_surface(grid, voxel, end) {
                            return ControlFlow::Continue(());
                        }
                    }
                    let cell = &mut cells[grid.index(voxel)];
                    if cell.state == VoxelState::Unknown {
                        cell.state = VoxelState::Free;
                    }
                    Self::mark_seen(lowest_seen, grid.dims, voxel);
                    layers[voxel[2]][0] = layers[voxel[2]][0].saturating_add(1);
                    ControlFlow::Continue(())
                },
            );
        }
        for voxel in rays.iter().filter_map(|ray| ray.2) {
            for near in self.grid.neighbours(voxel, 1) {
                let at = self.grid.index(near);
                self.cells[at].beside_surface = true;
            }
        }
        for (direction, range_m, end_voxel) in rays {
            let Some(voxel) = end_voxel else { continue };
            let at = self.index(voxel);
            let cell = self.cells[at];
            let better = cell.range_m == 0.0
                || self.quality_along(voxel, range_m, &direction)
                    > self.reading_quality(voxel, &cell);
            if better {
                self.cells[at].range_m = range_m as f32;
                self.cells[at].direction =
                    [direction.x, direction.y, direction.z].map(|c| c as f32);
            }
        }
    }

    /// Whether the surface a beam met at `end_m` (in `end_voxel`, its normal `normal` as
    /// the map has it) may pass through `voxel`, which the beam crossed on its way: then
    /// the beam does not free it. A beam that meets a surface at a grazing angle runs
    /// within a voxel of it for several voxels before it ends (at 67 deg, 2.5 voxels);
    /// freeing them would leave the surface there unmeasured and no longer expected. The
    /// surface's plane passes through the voxel's cube when the centre lies within half an
    /// edge times the normal's summed components of it. Without a normal (too few
    /// measured voxels around the end yet) nothing is kept: keeping the voxels before
    /// every end would leave the air before each surface unknown, and a view that saw it
    /// worth seeing again.
    fn may_hold_end_surface(grid: &Grid, voxel: [usize; 3], end: &BeamEnd) -> bool {
        end.normal.is_some_and(|normal| {
            let offset_m = normal.dot(&(grid.centre_of(voxel) - end.point_m)).abs();
            offset_m <= 0.5 * grid.voxel_m * normal.abs().sum()
        })
    }

    /// Adds a recorded scan placed at `map_from_base` (its odometry's or the mapper's):
    /// [`CoverageMap::insert`] of its beams (eq. (1), each at its own time).
    pub fn insert_scan(&mut self, scan: &RecordedScan, map_from_base: &Isometry3<f64>) {
        let map_from_laser = map_from_base * scan.base_from_laser;
        self.insert(&map_from_laser, beams_of(scan));
    }

    /// The chance that the unseen `voxel` holds a surface. Level surfaces (the prior's
    /// level fraction of them) lie in layers (the map's z is the vertical: floors, treads,
    /// tops, and the air above them), so their chance is how often the scans' beams met a
    /// surface in the voxel's layer, from the prior's chance before any beam with the
    /// weight of one expected surface's worth of crossings; vertical ones cut across
    /// layers and keep the prior's chance. Beside a measured voxel, at least the prior's
    /// continuity chance.
    pub(super) fn surface_chance(&self, voxel: [usize; 3]) -> f64 {
        let prior = self.prior_chance.max(1e-9);
        let [crossed, ended] = self.layer_beams.get(voxel[2]).copied().unwrap_or([0, 0]);
        let in_layer =
            (f64::from(ended) + 1.0) / (f64::from(crossed) + f64::from(ended) + 1.0 / prior);
        let level = self.prior.level_fraction.clamp(0.0, 1.0);
        let learned = level * in_layer + (1.0 - level) * prior;
        if self.beside_surface(voxel) {
            self.prior.continuity_chance.max(learned)
        } else {
            learned
        }
    }

    /// The surface normal at a measured voxel: the plane fitted to the centres of the
    /// measured voxels within two of it (at least 6 of them, spread across the plane, not
    /// along a line).
    pub(super) fn normal_at(&self, voxel: [usize; 3]) -> Option<Vector3<f64>> {
        let centres: Vec<Point3<f64>> = self
            .grid
            .neighbours(voxel, 2)
            .filter(|&neighbour| self.cells[self.index(neighbour)].state == VoxelState::Measured)
            .map(|neighbour| self.grid.centre_of(neighbour))
            .collect();
        fit_plane_with(&centres, &NORMAL_FIT)
            .ok()
            .map(|fit| fit.plane.normal.into_inner())
    }
}

/// A recorded scan's beams in its laser frame: its returns (eq. (1), each at its own time)
/// and the beams that found nothing within range.
pub fn beams_of(scan: &RecordedScan) -> Vec<Beam> {
    let returns = scan.laser_points().map(|(_, point)| Beam::Return(point));
    let nothing = scan
        .scan
        .beams()
        .filter(|(_, _, reading)| {
            *reading
                == RangeReading::Error {
                    code: NOTHING_WITHIN_RANGE,
                }
        })
        .map(|(_, angle_rad, _)| {
            Beam::NothingWithinRange(Vector3::new(angle_rad.cos(), angle_rad.sin(), 0.0))
        });
    returns.chain(nothing).collect()
}

/// The angle between a ray and a surface's normal (either side), deg.
pub(super) fn incidence_deg(ray: &Vector3<f64>, normal: &Vector3<f64>) -> f64 {
    let cos = (ray.dot(normal) / (ray.norm() * normal.norm())).abs();
    cos.clamp(0.0, 1.0).acos().to_degrees()
}
