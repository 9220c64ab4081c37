//! The robot as its URDF draws it: every link's `<visual>` shapes, static, under the link's
//! entity, whose transform the run logs over time (see [`Recording::log_link_poses`]).

use std::path::Path;

use super::rr::datatypes::Rgba32;
use crawler_robot::description::{Geometry, RobotDescription, pose_to_isometry};
use nalgebra::Isometry3;

use super::rr;
use super::scene::WORLD;
use super::{Recording, colors};

/// The entity of URDF link `link`.
pub fn link_entity(link: &str) -> String {
    format!("{WORLD}/robot/{link}")
}

impl Recording {
    /// Logs every link's visual shapes of `description`. Meshes are loaded from files next to
    /// the URDF; a mesh that cannot be read (a `package://` path, a missing file) is drawn as
    /// nothing and named in the returned notes.
    pub fn log_robot_model(&self, description: &RobotDescription) -> Vec<String> {
        let mut notes = Vec::new();
        let urdf_dir = Path::new(description.source_name())
            .parent()
            .unwrap_or_else(|| Path::new("."));
        for link in description.links() {
            for (index, visual) in link.visual.iter().enumerate() {
                let entity = format!("{}/visual_{index}", link_entity(&link.name));
                let colour = visual
                    .material
                    .as_ref()
                    .and_then(|m| m.color.as_ref())
                    .map_or(colors::ROBOT, |c| {
                        let [r, g, b, a] = c.rgba.0.map(|v| (v.clamp(0.0, 1.0) * 255.0) as u8);
                        Rgba32::from_unmultiplied_rgba(r, g, b, a)
                    });
                let origin = pose_to_isometry(&visual.origin);
                match &visual.geometry {
                    Geometry::Box { size } => {
                        self.log_visual_pose(&entity, &origin, None);
                        let half = size.0.map(|s| (s / 2.0) as f32);
                        self.log_static(
                            entity.as_str(),
                            &rr::Boxes3D::from_half_sizes([half])
                                .with_colors([colour])
                                .with_fill_mode(rr::FillMode::Solid),
                        );
                    }
                    Geometry::Cylinder { radius, length } => {
                        self.log_visual_pose(&entity, &origin, None);
                        self.log_static(
                            entity.as_str(),
                            &rr::Cylinders3D::from_lengths_and_radii(
                                [*length as f32],
                                [*radius as f32],
                            )
                            .with_colors([colour])
                            .with_fill_mode(rr::FillMode::Solid),
                        );
                    }
                    Geometry::Capsule { radius, length } => {
                        self.log_visual_pose(&entity, &origin, None);
                        // rerun's capsule runs from its origin along +z; URDF's is centred.
                        self.log_static(
                            entity.as_str(),
                            &rr::Capsules3D::from_lengths_and_radii(
                                [*length as f32],
                                [*radius as f32],
                            )
                            .with_translations([[0.0, 0.0, -(*length as f32) / 2.0]])
                            .with_colors([colour]),
                        );
                    }
                    Geometry::Sphere { radius } => {
                        self.log_visual_pose(&entity, &origin, None);
                        self.log_static(
                            entity.as_str(),
                            &rr::Ellipsoids3D::from_radii([*radius as f32])
                                .with_colors([colour])
                                .with_fill_mode(rr::FillMode::Solid),
                        );
                    }
                    Geometry::Mesh { filename, scale } => {
                        let path = urdf_dir.join(filename);
                        match rr::Asset3D::from_file_path(&path) {
                            Ok(asset) => {
                                self.log_visual_pose(&entity, &origin, scale.as_ref().map(|s| s.0));
                                self.log_static(entity.as_str(), &asset);
                            }
                            Err(err) => notes.push(format!(
                                "link '{}' visual {index}: mesh {} not drawn: {err}",
                                link.name,
                                path.display()
                            )),
                        }
                    }
                }
            }
        }
        notes
    }

    /// Logs each `(link, world_from_link)` at the current time.
    pub fn log_link_poses<'a>(&self, poses: impl IntoIterator<Item = (&'a str, Isometry3<f64>)>) {
        for (link, world_from_link) in poses {
            self.log(link_entity(link), &transform(&world_from_link, None));
        }
    }

    fn log_visual_pose(
        &self,
        entity: &str,
        link_from_visual: &Isometry3<f64>,
        scale: Option<[f64; 3]>,
    ) {
        self.log_static(entity, &transform(link_from_visual, scale));
    }
}

/// `parent_from_child` (and a scale) as rerun's transform.
pub fn transform(parent_from_child: &Isometry3<f64>, scale: Option<[f64; 3]>) -> rr::Transform3D {
    let t = parent_from_child.translation.vector;
    let q = parent_from_child.rotation.quaternion();
    let transform = rr::Transform3D::from_translation_rotation(
        [t.x as f32, t.y as f32, t.z as f32],
        rr::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]),
    );
    match scale {
        Some(s) => transform.with_scale(s.map(|v| v as f32)),
        None => transform,
    }
}
