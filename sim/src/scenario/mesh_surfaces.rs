//! Surfaces of a mesh's groups, by the triangles the ray caster meets: parry's triangle mesh
//! merges vertices and drops degenerate triangles, so its triangle numbers are not the
//! file's; each of its triangles is found among the file's by its corners.

use std::collections::{BTreeMap, HashMap};

use crawler_robot::ConfigError;
use rapier3d::parry::shape::SharedShape;

use super::scene_mesh::MeshGroup;
use super::surface::Surface;

/// A triangle's corners as exact f32 bit patterns, in a fixed order: equal for the same
/// three points whatever their order and their vertex numbers.
type CornerKey = [[u32; 3]; 3];

fn key(corners: [[f32; 3]; 3]) -> CornerKey {
    let mut bits = corners.map(|c| c.map(f32::to_bits));
    bits.sort_unstable();
    bits
}

/// The surface of each of `shape`'s triangles (a triangle mesh built from `vertices` and
/// `triangles`), `default` except on the triangles of the groups `by_group` names. `Err`
/// naming (as its field) a group the mesh does not have.
pub(super) fn triangle_surfaces(
    shape: &SharedShape,
    vertices: &[[f32; 3]],
    triangles: &[[u32; 3]],
    groups: &[MeshGroup],
    default: Surface,
    by_group: &BTreeMap<String, Surface>,
) -> Result<Vec<Surface>, ConfigError> {
    let mut of_file = vec![default; triangles.len()];
    for (name, surface) in by_group {
        let group = groups.iter().find(|g| g.name == *name).ok_or_else(|| {
            let names: Vec<&str> = groups.iter().map(|g| g.name.as_str()).collect();
            ConfigError::without_value(
                name.as_str(),
                format!(
                    "a group of the mesh, which has no group '{name}' (its groups: {})",
                    if names.is_empty() {
                        "none".to_owned()
                    } else {
                        names.join(", ")
                    }
                ),
            )
        })?;
        for &t in &group.triangles {
            if let Some(slot) = of_file.get_mut(t as usize) {
                *slot = *surface;
            }
        }
    }
    let corner = |i: u32| vertices.get(i as usize).copied().unwrap_or([f32::NAN; 3]);
    let by_corners: HashMap<CornerKey, Surface> = triangles
        .iter()
        .zip(&of_file)
        .map(|(t, s)| (key(t.map(corner)), *s))
        .collect();
    let Some(mesh) = shape.as_trimesh() else {
        return Ok(Vec::new());
    };
    let mesh_vertices = mesh.vertices();
    Ok(mesh
        .indices()
        .iter()
        .map(|t| {
            let corners = t.map(|i| {
                let v = mesh_vertices[i as usize];
                [v.x, v.y, v.z]
            });
            by_corners.get(&key(corners)).copied().unwrap_or(default)
        })
        .collect())
}
