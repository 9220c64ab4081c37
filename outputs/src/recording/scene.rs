//! The scene as the viewer shows it: the world frame (z up), the scenario's boxes, meshes
//! and height maps by name (no two names overlapping where the view opens), and the ground
//! as a grid, all static.

use crawler_sim::scenario::{Scenario, Surface};
use nalgebra::{Point3, UnitQuaternion, Vector3};

use super::framing::Framing;
use super::rr;
use super::screen::without_overlaps;
use super::{Recording, colors};

/// The root of everything placed in the world.
pub const WORLD: &str = "world";

/// Grid spacing of the drawn ground, m.
const GROUND_GRID_M: f64 = 0.5;

impl Recording {
    /// Logs the world frame and `scenario`'s scene, its names placed for the view opening
    /// as `framing` says.
    pub fn log_scene(&self, scenario: &Scenario, framing: &Framing) {
        self.log_static(WORLD, &rr::ViewCoordinates::RIGHT_HAND_Z_UP());
        let (mut low, mut high) = (scenario.robot.position_m, scenario.robot.position_m);
        let scene = &scenario.scene;
        // A rubble pile's pieces go unlabelled: their names would cover the pile. Of the
        // others, a box whose label would overlap an earlier one's where the view opens
        // goes unlabelled too (the viewer still names it under the pointer).
        let first_rubble_box = scene.first_rubble_box();
        let candidates: Vec<(Point3<f64>, &str)> = scene.boxes[..first_rubble_box]
            .iter()
            .map(|obstacle| (Point3::from(obstacle.center_m), obstacle.name.as_str()))
            .collect();
        let shown = without_overlaps(&candidates, Some(framing));
        for (index, obstacle) in scene.boxes.iter().enumerate() {
            let labels: &[&str] = if shown.get(index).copied().unwrap_or(false) {
                &[obstacle.name.as_str()]
            } else {
                &[]
            };
            let half: [f64; 3] = std::array::from_fn(|i| obstacle.size_m[i] / 2.0);
            let [roll, pitch, yaw] = obstacle.rpy_deg.map(f64::to_radians);
            let rotation = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
            let q = rotation.quaternion();
            let colour = if obstacle.surface == Surface::Dark {
                colors::SCENE_DARK
            } else {
                colors::SCENE
            };
            // The box's bounding sphere is enough to frame the scene.
            let radius = half.iter().map(|h| h * h).sum::<f64>().sqrt();
            for i in 0..3 {
                low[i] = low[i].min(obstacle.center_m[i] - radius);
                high[i] = high[i].max(obstacle.center_m[i] + radius);
            }
            self.log_static(
                format!("{WORLD}/scene/{}", obstacle.name),
                &rr::Boxes3D::from_centers_and_half_sizes(
                    [obstacle.center_m.map(|c| c as f32)],
                    [half.map(|h| h as f32)],
                )
                .with_quaternions([rr::Quaternion::from_xyzw([
                    q.i as f32, q.j as f32, q.k as f32, q.w as f32,
                ])])
                .with_colors([colour])
                .with_labels(labels.iter().copied()),
            );
        }
        let meshes = scene.meshes.iter().map(|m| {
            (
                &m.name,
                m.vertices_m.clone(),
                m.triangles.clone(),
                m.surface == Surface::Dark,
            )
        });
        let heightmaps = scene.heightmaps.iter().map(|h| {
            (
                &h.name,
                h.vertices_m(),
                h.triangles(),
                h.surface == Surface::Dark,
            )
        });
        for (name, vertices, triangles, dark) in meshes.chain(heightmaps) {
            for p in &vertices {
                for i in 0..3 {
                    low[i] = low[i].min(p[i]);
                    high[i] = high[i].max(p[i]);
                }
            }
            self.log_mesh(name, &vertices, &triangles, dark);
        }
        if scenario.scene.ground.enabled {
            self.log_ground(low, high, scenario.scene.ground.surface == Surface::Dark);
        }
    }

    /// A triangle mesh (world frame) as a `Mesh3D`, with area-weighted vertex normals so
    /// the viewer shades it.
    fn log_mesh(&self, name: &str, vertices_m: &[Point3<f64>], triangles: &[[u32; 3]], dark: bool) {
        let mut normals = vec![Vector3::<f64>::zeros(); vertices_m.len()];
        for t in triangles {
            let [a, b, c] = t.map(|i| vertices_m[i as usize]);
            let area_normal = (b - a).cross(&(c - a));
            for &i in t {
                normals[i as usize] += area_normal;
            }
        }
        let colour = if dark {
            colors::SCENE_DARK
        } else {
            colors::SCENE
        };
        self.log_static(
            format!("{WORLD}/scene/{name}"),
            &rr::Mesh3D::new(
                vertices_m
                    .iter()
                    .map(|p| [p.x as f32, p.y as f32, p.z as f32]),
            )
            .with_triangle_indices(triangles.iter().map(|&[a, b, c]| [a, b, c]))
            .with_vertex_normals(normals.iter().map(|n| {
                let n = n.try_normalize(1e-12).unwrap_or_else(Vector3::z);
                [n.x as f32, n.y as f32, n.z as f32]
            }))
            .with_albedo_factor(colour),
        );
    }

    /// The ground plane z = 0 as a grid over the scene's extent and a metre around it.
    fn log_ground(&self, low: [f64; 3], high: [f64; 3], dark: bool) {
        let snap = |v: f64, up: bool| {
            let cells = v / GROUND_GRID_M;
            (if up { cells.ceil() } else { cells.floor() }) * GROUND_GRID_M
        };
        let (x0, x1) = (snap(low[0] - 1.0, false), snap(high[0] + 1.0, true));
        let (y0, y1) = (snap(low[1] - 1.0, false), snap(high[1] + 1.0, true));
        let mut strips: Vec<[[f32; 3]; 2]> = Vec::new();
        let mut x = x0;
        while x <= x1 + 1e-9 {
            strips.push([[x as f32, y0 as f32, 0.0], [x as f32, y1 as f32, 0.0]]);
            x += GROUND_GRID_M;
        }
        let mut y = y0;
        while y <= y1 + 1e-9 {
            strips.push([[x0 as f32, y as f32, 0.0], [x1 as f32, y as f32, 0.0]]);
            y += GROUND_GRID_M;
        }
        let colour = if dark {
            colors::SCENE_DARK
        } else {
            colors::SCENE
        };
        self.log_static(
            format!("{WORLD}/scene/ground"),
            &rr::LineStrips3D::new(strips)
                .with_colors([colour])
                .with_radii([rr::Radius::new_ui_points(0.5)]),
        );
    }
}
