//! A compared rig in the recording: its cloud, and every grid point of the judged faces
//! coloured by whether the rig covered it (`twin compare`).

use nalgebra::Point3;

use super::rr;
use super::rr::datatypes::Rgba32;
use super::scans::to_f32;
use super::scene::WORLD;
use super::{Recording, colors};
use crawler_twin::evaluation::{FaceGrid, PointHash};

/// A covered grid point.
const COVERED: Rgba32 = Rgba32::from_rgb(60, 200, 70);
/// An exposed grid point no measured point came near.
const MISSED: Rgba32 = Rgba32::from_rgb(230, 50, 40);

impl Recording {
    /// Logs rig `rig`'s cloud (`points`, world) under `world/compare/<rig>/cloud`,
    /// coloured by height, its scan origins (`sensors`) under `world/compare/<rig>/sensor`,
    /// and `grids` under `world/compare/<rig>/coverage`: green where
    /// a point the rig measured on that face is near, red where not. Static: a compare
    /// has no timeline.
    pub fn log_rig(
        &self,
        rig: &str,
        points: &[Point3<f64>],
        sensors: &[Point3<f64>],
        grids: &[FaceGrid],
        on_faces: &[Vec<Point3<f64>>],
    ) {
        if !self.is_enabled() {
            return;
        }
        let (low, high) = points.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p.z), hi.max(p.z))
        });
        self.log_static(
            format!("{WORLD}/compare/{rig}/cloud"),
            &rr::Points3D::new(points.iter().map(to_f32))
                .with_colors(points.iter().map(|p| colors::ramp(p.z, low, high)))
                .with_radii([rr::Radius::new_scene_units(0.002)]),
        );
        self.log_static(
            format!("{WORLD}/compare/{rig}/sensor"),
            &rr::Points3D::new(sensors.iter().map(to_f32))
                .with_colors([colors::MEASURED])
                .with_radii([rr::Radius::new_scene_units(0.006)]),
        );
        let mut grid = Vec::new();
        let mut colours = Vec::new();
        for (face, points) in grids.iter().zip(on_faces) {
            let hash = PointHash::new(points);
            for point in &face.points {
                grid.push(to_f32(&point.point_m));
                colours.push(if hash.any_near(&point.point_m) {
                    COVERED
                } else {
                    MISSED
                });
            }
        }
        self.log_static(
            format!("{WORLD}/compare/{rig}/coverage"),
            &rr::Points3D::new(grid)
                .with_colors(colours)
                .with_radii([rr::Radius::new_scene_units(0.003)]),
        );
    }
}
