//! Height-map terrain: a `[[scene.heightmap]]` element's grid of heights (inline rows, or a
//! grayscale PNG), and the loaded terrain as parry's height field.

use std::io::BufReader;
use std::path::Path;

use crawler_robot::ConfigError;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::shape::{HeightFieldFlags, SharedShape};
use rapier3d::parry::utils::Array2;
use serde::Deserialize;

use super::mesh_file::SceneFileError;
use super::surface::Surface;

/// Largest grid a height map may have, samples: 4 million (a 2048 x 2048 image).
pub const MAX_HEIGHTMAP_SAMPLES: usize = 1 << 22;

/// A `[[scene.heightmap]]` element: a regular grid of heights over a rectangle. Row 0 is
/// the rectangle's +y edge (an image's top row, as a map is read north-up), columns run
/// along +x; each sample is a vertex, so an r x c grid has (r - 1) x (c - 1) cells.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeightmapElement {
    /// A name for reports, faces (`heightmap:<name>`) and the viewer.
    pub name: String,
    /// The extent along the map's x (its columns), m.
    pub size_x_m: f64,
    /// The extent along the map's y (its rows), m.
    pub size_y_m: f64,
    /// Where the rectangle's centre at height 0 goes in the world, m.
    pub center_m: [f64; 3],
    /// Orientation: roll, pitch, yaw (fixed axes), deg. Default level.
    #[serde(default)]
    pub rpy_deg: [f64; 3],
    /// Heights as rows of numbers, m (at least 2 x 2, every row as long). Give this or
    /// `png`.
    #[serde(default)]
    pub heights_m: Option<Vec<Vec<f64>>>,
    /// A grayscale PNG (16-bit or 8-bit), relative to the scenario's folder; each pixel's
    /// count times `height_scale_m` is its height. Give this or `heights_m`.
    #[serde(default)]
    pub png: Option<String>,
    /// Metres per PNG count (required with `png`): 1e-4 gives a 16-bit image a 6.5 m range
    /// in 0.1 mm steps.
    #[serde(default)]
    pub height_scale_m: Option<f64>,
    /// Friction coefficient. Default 0.8.
    #[serde(default = "super::scene::default_friction")]
    pub friction: f64,
    /// How it reflects the laser (see `scene.box.surface`). Default `matte`.
    #[serde(default)]
    pub surface: Surface,
}

impl HeightmapElement {
    /// `Ok`, or the error naming the field as `field` spells it.
    pub(super) fn validate(&self, field: &dyn Fn(&str) -> String) -> Result<(), ConfigError> {
        ConfigError::check_finite(&field("center_m"), &self.center_m)?;
        ConfigError::check_finite(&field("rpy_deg"), &self.rpy_deg)?;
        for (name, size) in [("size_x_m", self.size_x_m), ("size_y_m", self.size_y_m)] {
            if !(size.is_finite() && size > 0.0) {
                return Err(ConfigError::new(field(name), size, "a positive length, m"));
            }
        }
        ConfigError::check_non_negative(&field("friction"), self.friction)?;
        match (&self.heights_m, &self.png, self.height_scale_m) {
            (Some(rows), None, None) => check_grid(rows).map_err(|err| ConfigError {
                field: field("heights_m"),
                ..err
            }),
            (None, Some(_), Some(scale)) if scale.is_finite() && scale > 0.0 => Ok(()),
            (None, Some(_), Some(scale)) => Err(ConfigError::new(
                field("height_scale_m"),
                scale,
                "a positive number of metres per count",
            )),
            (None, Some(_), None) => Err(ConfigError::without_value(
                field("height_scale_m"),
                "the metres per count: it is required with `png`",
            )),
            (Some(_), None, Some(scale)) => Err(ConfigError::new(
                field("height_scale_m"),
                scale,
                "no value with `heights_m`: it applies to `png` only; `heights_m` are in metres",
            )),
            (Some(_), Some(png), _) => Err(ConfigError::new(
                field("png"),
                format!("'{png}'"),
                "no file with `heights_m`: give either `heights_m` or `png`, not both",
            )),
            (None, None, _) => Err(ConfigError::without_value(
                field("heights_m"),
                "the heights as `heights_m` rows or a `png` file: both are missing",
            )),
        }
    }

    /// The heights, m: the inline rows, or the PNG (resolved against `folder`) read and
    /// scaled.
    pub(super) fn heights(&self, folder: &Path) -> Result<Vec<Vec<f64>>, SceneFileError> {
        match (&self.heights_m, &self.png) {
            (Some(rows), _) => Ok(rows.clone()),
            (None, Some(png)) => {
                let scale = self.height_scale_m.unwrap_or(1.0);
                let counts = read_gray_png(&folder.join(png))?;
                Ok(counts
                    .into_iter()
                    .map(|row| row.into_iter().map(|c| f64::from(c) * scale).collect())
                    .collect())
            }
            (None, None) => Ok(Vec::new()),
        }
    }
}

/// `Ok` for at least 2 x 2 finite heights in rows of one length; the error names the
/// field `heights_m`, its value the grid's shape or the row at fault.
fn check_grid(rows: &[Vec<f64>]) -> Result<(), ConfigError> {
    let field = "heights_m";
    let columns = rows.first().map_or(0, Vec::len);
    if rows.len() < 2 || columns < 2 {
        return Err(ConfigError::new(
            field,
            format!("{} rows of {columns}", rows.len()),
            "at least 2 rows of 2 heights: a height map needs them",
        ));
    }
    if rows.len() * columns > MAX_HEIGHTMAP_SAMPLES {
        return Err(ConfigError::new(
            field,
            format!("{} x {columns} samples", rows.len()),
            format!("at most {MAX_HEIGHTMAP_SAMPLES} samples"),
        ));
    }
    for (i, row) in rows.iter().enumerate() {
        if row.len() != columns {
            return Err(ConfigError::new(
                field,
                format!("row {i} has {} heights", row.len()),
                format!("every row as long as row 0 ({columns} heights)"),
            ));
        }
        if let Some(h) = row.iter().find(|h| !h.is_finite()) {
            return Err(ConfigError::new(
                field,
                format!("row {i} holds {h}"),
                "finite heights, m",
            ));
        }
    }
    Ok(())
}

/// A grayscale PNG's samples, rows top to bottom: 16-bit or 8-bit gray, nothing else.
pub fn read_gray_png(path: &Path) -> Result<Vec<Vec<u16>>, SceneFileError> {
    let file = std::fs::File::open(path).map_err(|err| SceneFileError::Io {
        path: path.to_owned(),
        err,
    })?;
    let parse = |message: String| SceneFileError::Parse {
        path: path.to_owned(),
        format: "PNG",
        message,
    };
    let mut decoder = png::Decoder::new(BufReader::new(file));
    decoder.set_transformations(png::Transformations::IDENTITY);
    let mut reader = decoder.read_info().map_err(|e| parse(e.to_string()))?;
    let info = reader.info();
    let (width, height) = (info.width as usize, info.height as usize);
    let bytes_per_sample = match (info.color_type, info.bit_depth) {
        (png::ColorType::Grayscale, png::BitDepth::Sixteen) => 2,
        (png::ColorType::Grayscale, png::BitDepth::Eight) => 1,
        (color, depth) => {
            return Err(SceneFileError::Content {
                path: path.to_owned(),
                detail: format!(
                    "a {color:?} image of {} bits a sample: a height map must be 16-bit or \
                     8-bit grayscale",
                    depth as u8
                ),
            });
        }
    };
    if width < 2 || height < 2 || width * height > MAX_HEIGHTMAP_SAMPLES {
        return Err(SceneFileError::Content {
            path: path.to_owned(),
            detail: format!(
                "{width} x {height} pixels: a height map needs 2 x 2 to \
                 {MAX_HEIGHTMAP_SAMPLES} samples"
            ),
        });
    }
    let mut buffer = vec![0; width * height * bytes_per_sample];
    let frame = reader
        .next_frame(&mut buffer)
        .map_err(|e| parse(e.to_string()))?;
    let line = frame.line_size;
    Ok((0..height)
        .map(|row| {
            let bytes = &buffer[row * line..row * line + width * bytes_per_sample];
            match bytes_per_sample {
                2 => bytes
                    .chunks_exact(2)
                    .map(|b| u16::from_be_bytes([b[0], b[1]]))
                    .collect(),
                _ => bytes.iter().map(|&b| u16::from(b)).collect(),
            }
        })
        .collect())
}

/// A height map in the world.
#[derive(Debug, Clone)]
pub struct SceneHeightmap {
    /// The element's name.
    pub name: String,
    /// Heights, m, row 0 at the +y edge, columns along +x.
    pub heights_m: Vec<Vec<f64>>,
    /// Extent along the map's x and y, m.
    pub size_m: [f64; 2],
    /// The map's frame (centre of the rectangle at height 0, z up) in the world.
    pub world_from_map: Isometry3<f64>,
    /// Friction coefficient.
    pub friction: f64,
    /// How it reflects the laser.
    pub surface: Surface,
    shape: SharedShape,
    world_from_shape: Pose,
}

impl SceneHeightmap {
    /// The element with its heights (checked by [`HeightmapElement::validate`]'s rules;
    /// the error names the field `heights_m`).
    pub(super) fn new(
        element: &HeightmapElement,
        heights_m: Vec<Vec<f64>>,
    ) -> Result<Self, ConfigError> {
        check_grid(&heights_m)?;
        let (rows, columns) = (heights_m.len(), heights_m[0].len());
        // parry's height field has y up, rows along its z and columns along its x; a
        // +90 deg roll turns it into the map's frame: its z = the map's -y (row 0 at +y).
        let data = (0..columns)
            .flat_map(|j| heights_m.iter().map(move |row| row[j] as f32))
            .collect();
        let heights = Array2::new(rows, columns, data);
        let scale = Vector::new(element.size_x_m as f32, 1.0, element.size_y_m as f32);
        let shape = SharedShape::heightfield_with_flags(
            heights,
            scale,
            HeightFieldFlags::FIX_INTERNAL_EDGES,
        );
        let [x, y, z] = element.center_m;
        let [roll, pitch, yaw] = element.rpy_deg.map(f64::to_radians);
        let world_from_map = Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        );
        let map_from_shape = Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
        Ok(Self {
            name: element.name.clone(),
            heights_m,
            size_m: [element.size_x_m, element.size_y_m],
            world_from_map,
            friction: element.friction,
            surface: element.surface,
            shape,
            world_from_shape: crate::convert::pose_from_isometry(
                &(world_from_map * map_from_shape),
            ),
        })
    }

    /// The parry height field, posed by [`Self::world_from_shape`].
    pub fn shape(&self) -> &SharedShape {
        &self.shape
    }

    /// Where the height field lies in the world (its own frame has y up).
    pub fn world_from_shape(&self) -> Pose {
        self.world_from_shape
    }

    /// Rows and columns of samples.
    pub fn grid(&self) -> (usize, usize) {
        (
            self.heights_m.len(),
            self.heights_m.first().map_or(0, Vec::len),
        )
    }

    /// The sample at `row`, `column` as a world point, m.
    pub fn vertex_m(&self, row: usize, column: usize) -> Point3<f64> {
        let (rows, columns) = self.grid();
        let [sx, sy] = self.size_m;
        let x = -sx / 2.0 + sx * column as f64 / (columns - 1) as f64;
        let y = sy / 2.0 - sy * row as f64 / (rows - 1) as f64;
        self.world_from_map * Point3::new(x, y, self.heights_m[row][column])
    }

    /// Every sample as a world point, row by row.
    pub fn vertices_m(&self) -> Vec<Point3<f64>> {
        let (rows, columns) = self.grid();
        (0..rows)
            .flat_map(|i| (0..columns).map(move |j| (i, j)))
            .map(|(i, j)| self.vertex_m(i, j))
            .collect()
    }

    /// Two triangles per cell over [`Self::vertices_m`], counter-clockwise seen from
    /// above (the map's +z).
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        let (rows, columns) = self.grid();
        let index = |i: usize, j: usize| (i * columns + j) as u32;
        let mut triangles = Vec::with_capacity(2 * (rows - 1) * (columns - 1));
        for i in 0..rows - 1 {
            for j in 0..columns - 1 {
                // Row i is further along +y than row i + 1.
                let (a, b, c, d) = (
                    index(i + 1, j),
                    index(i + 1, j + 1),
                    index(i, j + 1),
                    index(i, j),
                );
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            }
        }
        triangles
    }

    /// The lowest and highest z of the terrain, m.
    pub fn z_range_m(&self) -> (f64, f64) {
        self.vertices_m()
            .iter()
            .fold((f64::MAX, f64::MIN), |(low, high), p| {
                (low.min(p.z), high.max(p.z))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn element(heights_m: Vec<Vec<f64>>) -> HeightmapElement {
        HeightmapElement {
            name: "t".into(),
            size_x_m: 2.0,
            size_y_m: 1.0,
            center_m: [1.0, 0.0, 0.0],
            rpy_deg: [0.0; 3],
            heights_m: Some(heights_m),
            png: None,
            height_scale_m: None,
            friction: 0.8,
            surface: Surface::Matte,
        }
    }

    #[test]
    fn rows_of_unequal_length_are_refused_by_row() {
        let bad = element(vec![vec![0.0, 0.1, 0.2], vec![0.0, 0.1]]);
        let err = bad.validate(&|f| f.to_owned()).expect_err("an error");
        assert_eq!(err.field, "heights_m");
        assert!(err.to_string().contains("row 1 has 2 heights"), "{err}");
        assert_eq!(err.expected, "every row as long as row 0 (3 heights)");
        let nan = element(vec![vec![0.0, 0.1], vec![f64::NAN, 0.1]]);
        assert!(
            nan.validate(&|f| f.to_owned())
                .expect_err("an error")
                .expected
                .contains("finite")
        );
    }

    #[test]
    fn the_samples_lie_where_the_height_field_puts_them() {
        // A ramp rising 0.1 m per column along x, row 0 (the +y edge) 0.05 m higher.
        let rows = vec![vec![0.05, 0.15, 0.25], vec![0.0, 0.1, 0.2]];
        let map = SceneHeightmap::new(&element(rows.clone()), rows).expect("loads");
        assert!((map.vertex_m(0, 0) - Point3::new(0.0, 0.5, 0.05)).norm() < 1e-12);
        assert!((map.vertex_m(1, 2) - Point3::new(2.0, -0.5, 0.2)).norm() < 1e-12);
        for vertex in map.vertices_m() {
            let p = Vector::new(vertex.x as f32, vertex.y as f32, vertex.z as f32);
            let distance_m = map
                .shape()
                .distance_to_point(&map.world_from_shape(), p, false);
            assert!(
                distance_m < 1e-5,
                "{vertex:?} is {distance_m} m off the field"
            );
        }
    }
}
