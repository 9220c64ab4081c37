//! A planned run's views in the recording: the coverage map as the robot has it after each
//! view (its measured voxels, coloured by how well they were measured), the view's scan
//! origin and facing, and what the planner expected of it beside what it got.

use crawler_robot::planner::{CoverageMap, TakenView};
use nalgebra::{Isometry3, Point3, Vector3};

use super::rr;
use super::scans::to_f32;
use super::scene::WORLD;
use super::{Recording, colors};

impl Recording {
    /// Logs view `view` (the map frame at `world_from_map`, the robot's base_link at
    /// `map_from_base`) with `map` after it, at the current time: `world/planner/coverage` (measured voxels, quality 0 blue .. 1 red),
    /// `world/planner/view` (the scan origin and the laser's facing), and the plots
    /// `plots/planner_gain/{expected, actual}`, `plots/planner_map/{measured_voxels,
    /// quality_sum}` and how well each facing point is read, `plots/planner_facing/<index>`.
    pub fn log_view(
        &self,
        world_from_map: &Isometry3<f64>,
        map_from_base: &Isometry3<f64>,
        view: &TakenView,
        map: &CoverageMap,
    ) {
        if !self.is_enabled() {
            return;
        }
        let measured = map.measured();
        self.log(
            format!("{WORLD}/planner/coverage"),
            &rr::Points3D::new(
                measured
                    .iter()
                    .map(|(centre, _)| to_f32(&(world_from_map * centre))),
            )
            .with_colors(
                measured
                    .iter()
                    .map(|(_, quality)| colors::ramp(*quality, 0.0, 1.0)),
            )
            .with_radii([rr::Radius::new_scene_units((0.4 * map.voxel_m()) as f32)]),
        );
        let target = view.view.target;
        let origin = Point3::new(target.x_m, 0.0, target.z_m);
        let facing = Vector3::new(target.pitch_rad.cos(), 0.0, -target.pitch_rad.sin()) * 0.1;
        let world_from_base = world_from_map * map_from_base;
        let start = world_from_base * origin;
        let along = world_from_base * facing;
        self.log(
            format!("{WORLD}/planner/view"),
            &rr::Arrows3D::from_vectors([[along.x as f32, along.y as f32, along.z as f32]])
                .with_origins([to_f32(&start)])
                .with_colors([colors::MEASURED])
                .with_labels([format!(
                    "{} {}: expected {:.1}, got {:.1}",
                    view.kind,
                    view.action,
                    view.view.gain.total(),
                    view.actual_gain
                )]),
        );
        self.scalar("plots/planner_gain/expected", view.view.gain.total());
        self.scalar("plots/planner_gain/actual", view.actual_gain);
        self.scalar(
            "plots/planner_map/measured_voxels",
            view.counts.measured as f64,
        );
        self.scalar("plots/planner_map/quality_sum", view.counts.quality_sum);
        for (index, quality) in view.facing_quality.iter().enumerate() {
            let path = format!("plots/planner_facing/{index}");
            // A facing point is styled once, before its first value.
            if !self.has_series(&path) {
                let name = format!("point {index}");
                self.style_series(&path, &name, colors::series(index), false);
            }
            self.scalar(path, *quality);
        }
    }
}
