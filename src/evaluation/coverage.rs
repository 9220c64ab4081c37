//! How much of a scene a cloud covers, and how evenly: each scene face inside a region is
//! sampled on a grid, a grid point is covered when a measured point lies near it, and the
//! points on each face are counted in cells for their density (`twin compare`).

use std::collections::HashMap;

use crawler_sim::scenario::{CurvedFace, FaceRef, Region, Scenario, SceneFace};
use nalgebra::{Point3, Vector3};
use serde::Serialize;

use super::metrics::percentile;

/// Spacing of the grid each face is sampled on, m: cell centres 10 mm apart.
pub const COVERAGE_GRID_M: f64 = 0.01;
/// A grid point is covered when a measured point lies within this of it, m.
pub const COVERAGE_RADIUS_M: f64 = 0.01;
/// Side of the cells a face's point density is counted in, m.
pub const DENSITY_CELL_M: f64 = 0.05;
/// A measured point counts toward a face's density within this of its plane, m.
const ON_FACE_M: f64 = 0.01;
/// A grid point is exposed when the point this far out along the face normal is in free
/// space (not inside a box, not below the ground), m.
const EXPOSURE_OFFSET_M: f64 = 0.001;
/// A density cell counts when at least this fraction of it is exposed face.
const MIN_CELL_EXPOSED: f64 = 0.5;

/// What a face is judged on: its rectangle, or a curved face's triangles.
#[derive(Debug, Clone)]
pub enum FaceShape {
    /// A flat face: a box side, the ground, a planar mesh group or height map.
    Flat(SceneFace),
    /// A face on no single plane: a rock, a mound, a curved mesh group.
    Curved(CurvedFace),
}

/// One exposed grid point of a face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPoint {
    /// Where it is, world, m.
    pub point_m: Point3<f64>,
    /// Its density cell: (u, v, 0) cells of a flat face's rectangle, world cubes of a
    /// curved face.
    pub cell: (i64, i64, i64),
    /// The face area it stands for, m² ([`COVERAGE_GRID_M`] squared on a flat face).
    pub area_m2: f64,
}

/// One scene face and its exposed grid points inside the region (none for a face wholly
/// outside it, or buried).
#[derive(Debug, Clone)]
pub struct FaceGrid {
    /// The face, as the scenario names it (`far_block:-x`, `ground`, `mesh:pile_rock3`).
    pub face: FaceRef,
    /// Its rectangle or triangles in the world.
    pub shape: FaceShape,
    /// The exposed grid points.
    pub points: Vec<GridPoint>,
}

impl FaceGrid {
    /// The exposed area the grid stands for, m².
    pub fn area_m2(&self) -> f64 {
        self.points.iter().fold(0.0, |sum, p| sum + p.area_m2)
    }

    /// How far `point` lies off the face, m, when it lies over it: off a flat face's
    /// plane with its foot in the rectangle grown by [`ON_FACE_M`], or from a curved
    /// face's nearest point.
    fn offset_m(&self, point: &Point3<f64>) -> Option<f64> {
        match &self.shape {
            FaceShape::Flat(rect) => face_offset(rect, point).map(|(off, _, _)| off.abs()),
            FaceShape::Curved(curved) => Some(curved.distance_m(point)),
        }
    }

    /// The density cell `point` (on the face) falls in; `None` off a flat face's
    /// rectangle.
    fn cell_of(&self, point: &Point3<f64>) -> Option<(i64, i64, i64)> {
        match &self.shape {
            FaceShape::Flat(rect) => face_offset(rect, point).map(|(_, cu, cv)| {
                (
                    ((cu + rect.half_u_m) / DENSITY_CELL_M).floor() as i64,
                    ((cv + rect.half_v_m) / DENSITY_CELL_M).floor() as i64,
                    0,
                )
            }),
            FaceShape::Curved(_) => Some(cube_cell(point)),
        }
    }
}

/// The world cube of [`DENSITY_CELL_M`] a curved face's point counts in.
fn cube_cell(point: &Point3<f64>) -> (i64, i64, i64) {
    let cell = |c: f64| (c / DENSITY_CELL_M).floor() as i64;
    (cell(point.x), cell(point.y), cell(point.z))
}

/// The exposed grids of every face of `scenario`'s scene inside `region`: the flat faces
/// in the scene's face order, then the curved ones (sampled on their triangles at the
/// grid's spacing; exposed where either side is free, as a mesh's winding may face
/// inward); a face with no exposed area there has an empty grid (it still claims the
/// points measured on it).
pub fn face_grids(scenario: &Scenario, region: &Region) -> Vec<FaceGrid> {
    let scene = &scenario.scene;
    let free = |p: &Point3<f64>| !scene.is_solid_at(p);
    let flat = scene.face_refs().into_iter().filter_map(|face| {
        let rect = scene.face(&face)?;
        // A mesh group's rectangle bounds its triangles: only the points on them count.
        let points = grid_on(&rect, region)
            .into_iter()
            .filter(|p| {
                scene.face_contains(&face, &p.point_m)
                    && free(&(p.point_m + rect.normal.into_inner() * EXPOSURE_OFFSET_M))
            })
            .collect::<Vec<_>>();
        Some(FaceGrid {
            face,
            shape: FaceShape::Flat(rect),
            points,
        })
    });
    let curved = scene.curved_faces().into_iter().map(|(face, curved)| {
        let points = curved
            .samples(COVERAGE_GRID_M)
            .into_iter()
            .filter(|s| {
                let p = s.point_m;
                let out = s.normal.into_inner() * EXPOSURE_OFFSET_M;
                region.contains(&[p.x, p.y, p.z]) && (free(&(p + out)) || free(&(p - out)))
            })
            .map(|s| GridPoint {
                point_m: s.point_m,
                cell: cube_cell(&s.point_m),
                area_m2: s.area_m2,
            })
            .collect();
        FaceGrid {
            face,
            shape: FaceShape::Curved(curved),
            points,
        }
    });
    flat.chain(curved).collect()
}

/// The grid points of `rect` inside `region`, with their density cells: the grid is
/// clipped to the region's extent along the face's axes first, so the ground's 200 m face
/// costs no more than the region.
fn grid_on(rect: &SceneFace, region: &Region) -> Vec<GridPoint> {
    let u = rect.u_axis.into_inner();
    let v = rect.normal.cross(&u);
    let corners = (0..8).map(|k| {
        Point3::from(Vector3::from_fn(|i, _| {
            if k & (1 << i) == 0 {
                region.min[i]
            } else {
                region.max[i]
            }
        }))
    });
    let (mut u_range, mut v_range) = ((f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
    for corner in corners {
        let offset = corner - rect.center_m;
        let (cu, cv) = (offset.dot(&u), offset.dot(&v));
        u_range = (u_range.0.min(cu), u_range.1.max(cu));
        v_range = (v_range.0.min(cv), v_range.1.max(cv));
    }
    let cells = |half: f64, (low, high): (f64, f64)| {
        let first = ((low.max(-half) + half) / COVERAGE_GRID_M).floor().max(0.0) as i64;
        let last = ((high.min(half) + half) / COVERAGE_GRID_M).ceil() as i64;
        let count = (2.0 * half / COVERAGE_GRID_M).round() as i64;
        first..last.min(count)
    };
    let per_cell = (DENSITY_CELL_M / COVERAGE_GRID_M).round() as i64;
    let mut points = Vec::new();
    for i in cells(rect.half_u_m, u_range) {
        for j in cells(rect.half_v_m, v_range) {
            let cu = -rect.half_u_m + (i as f64 + 0.5) * COVERAGE_GRID_M;
            let cv = -rect.half_v_m + (j as f64 + 0.5) * COVERAGE_GRID_M;
            let point = rect.center_m + u * cu + v * cv;
            if region.contains(&[point.x, point.y, point.z]) {
                points.push(GridPoint {
                    point_m: point,
                    cell: (i / per_cell, j / per_cell, 0),
                    area_m2: COVERAGE_GRID_M * COVERAGE_GRID_M,
                });
            }
        }
    }
    points
}

/// Measured points hashed into cubes of [`COVERAGE_RADIUS_M`]: "is there a point within
/// the radius" looks at 27 cubes.
#[derive(Debug)]
pub struct PointHash {
    cubes: HashMap<(i64, i64, i64), Vec<Point3<f64>>>,
}

impl PointHash {
    /// The hash of `points` (world, m).
    pub fn new(points: &[Point3<f64>]) -> Self {
        let mut cubes: HashMap<_, Vec<_>> = HashMap::new();
        for point in points
            .iter()
            .filter(|p| p.coords.iter().all(|c| c.is_finite()))
        {
            cubes.entry(cube_of(point)).or_default().push(*point);
        }
        Self { cubes }
    }

    /// Whether a point lies within [`COVERAGE_RADIUS_M`] of `query`.
    pub fn any_near(&self, query: &Point3<f64>) -> bool {
        let (x, y, z) = cube_of(query);
        let radius_sq = COVERAGE_RADIUS_M * COVERAGE_RADIUS_M;
        (-1..=1).any(|dx| {
            (-1..=1).any(|dy| {
                (-1..=1).any(|dz| {
                    self.cubes
                        .get(&(x + dx, y + dy, z + dz))
                        .is_some_and(|cube| {
                            cube.iter().any(|p| (p - query).norm_squared() <= radius_sq)
                        })
                })
            })
        })
    }
}

fn cube_of(point: &Point3<f64>) -> (i64, i64, i64) {
    let cell = |c: f64| (c / COVERAGE_RADIUS_M).floor() as i64;
    (cell(point.x), cell(point.y), cell(point.z))
}

/// Each measured point (world, m) given to the face it lies on, in `grids`' order: the
/// nearest face within [`ON_FACE_M`] (a flat face's plane, with its foot in the rectangle
/// grown by that; a curved face's triangles). So a point on a wall just above the floor covers the wall, not the
/// floor along the wall's foot; points on no face (the robot's body, beyond the scene's
/// faces) are dropped.
pub fn points_on_faces(grids: &[FaceGrid], points: &[Point3<f64>]) -> Vec<Vec<Point3<f64>>> {
    let mut on_faces = vec![Vec::new(); grids.len()];
    for point in points {
        let nearest = grids
            .iter()
            .enumerate()
            .filter_map(|(index, grid)| {
                grid.offset_m(point)
                    .filter(|&off| off <= ON_FACE_M)
                    .map(|off| (index, off))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((index, _)) = nearest {
            on_faces[index].push(*point);
        }
    }
    on_faces
}

/// `point`'s offset from `rect`'s plane along its normal and its in-plane coordinates
/// (u, v), m; `None` when its foot is outside the rectangle grown by [`ON_FACE_M`].
fn face_offset(rect: &SceneFace, point: &Point3<f64>) -> Option<(f64, f64, f64)> {
    let u = rect.u_axis.into_inner();
    let v = rect.normal.cross(&u);
    let offset = point - rect.center_m;
    let (cu, cv) = (offset.dot(&u), offset.dot(&v));
    (cu.abs() <= rect.half_u_m + ON_FACE_M && cv.abs() <= rect.half_v_m + ON_FACE_M)
        .then(|| (offset.dot(&rect.normal), cu, cv))
}

/// The fraction of `grid` covered by `points`, 0..=1.
pub fn covered_fraction(grid: &FaceGrid, points: &PointHash) -> f64 {
    if grid.points.is_empty() {
        return 0.0;
    }
    let covered: f64 = grid
        .points
        .iter()
        .filter(|p| points.any_near(&p.point_m))
        .fold(0.0, |sum, p| sum + p.area_m2);
    covered / grid.area_m2()
}

/// Point density over a face's (or the scene's) cells that hold points, points per m².
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Density {
    /// Cells counted: at least half exposed, at least one point.
    pub cells: usize,
    /// Median density, points/m².
    pub median_per_m2: f64,
    /// 95th percentile, points/m².
    pub p95_per_m2: f64,
    /// Highest cell, points/m².
    pub max_per_m2: f64,
    /// Coefficient of variation (standard deviation over mean): 0 is perfectly even.
    pub cv: f64,
    /// Highest cell over the median: where points pile up (a rotating scanner's
    /// accumulation points) it is large.
    pub peak_to_median: f64,
}

impl Density {
    fn of(densities: &[f64]) -> Option<Self> {
        if densities.is_empty() {
            return None;
        }
        let n = densities.len() as f64;
        let mean = densities.iter().sum::<f64>() / n;
        let variance = densities.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n;
        let median = percentile(densities, 0.5);
        let max = densities.iter().copied().fold(0.0, f64::max);
        Some(Self {
            cells: densities.len(),
            median_per_m2: median,
            p95_per_m2: percentile(densities, 0.95),
            max_per_m2: max,
            cv: if mean > 0.0 {
                variance.sqrt() / mean
            } else {
                0.0
            },
            peak_to_median: if median > 0.0 { max / median } else { 0.0 },
        })
    }
}

/// One face's coverage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaceCoverage {
    /// The face.
    pub face: String,
    /// Its exposed area inside the region, m².
    pub area_m2: f64,
    /// Fraction of that area with a measured point within [`COVERAGE_RADIUS_M`], 0..=1.
    pub covered: f64,
    /// Measured points on the face (nearest to it, within 10 mm of its plane).
    pub points: usize,
    /// Their density; `None` when no cell holds a point.
    pub density: Option<Density>,
}

/// A cloud's coverage of the region's faces, each and all together.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Coverage {
    /// The whole region: area-weighted over every exposed face.
    pub scene: FaceCoverage,
    /// Each exposed face, in the scene's order.
    pub faces: Vec<FaceCoverage>,
}

/// The coverage of `grids` by `on_faces` (each face's points, world, m, from
/// [`points_on_faces`]), with each face's density; faces without exposed area are left out.
pub fn evaluate_coverage(grids: &[FaceGrid], on_faces: &[Vec<Point3<f64>>]) -> Coverage {
    let cell_area_m2 = DENSITY_CELL_M * DENSITY_CELL_M;
    let mut all_densities = Vec::new();
    let (mut all_area, mut all_covered, mut all_points) = (0.0, 0.0, 0);
    let faces = grids
        .iter()
        .zip(on_faces)
        .filter(|(grid, _)| !grid.points.is_empty())
        .map(|(grid, points)| {
            let covered = covered_fraction(grid, &PointHash::new(points));
            let densities = face_densities(grid, points, cell_area_m2);
            let on_face: usize = densities.iter().map(|(count, _)| count).sum();
            let densities: Vec<f64> = densities
                .into_iter()
                .filter(|&(count, _)| count > 0)
                .map(|(count, area)| count as f64 / area)
                .collect();
            all_densities.extend_from_slice(&densities);
            all_area += grid.area_m2();
            all_covered += covered * grid.area_m2();
            all_points += on_face;
            FaceCoverage {
                face: grid.face.to_string(),
                area_m2: grid.area_m2(),
                covered,
                points: on_face,
                density: Density::of(&densities),
            }
        })
        .collect();
    Coverage {
        scene: FaceCoverage {
            face: "scene".to_owned(),
            area_m2: all_area,
            covered: if all_area > 0.0 {
                all_covered / all_area
            } else {
                0.0
            },
            points: all_points,
            density: Density::of(&all_densities),
        },
        faces,
    }
}

/// Each usable density cell of `grid` (at least half exposed): the points in it and its
/// exposed area, m².
fn face_densities(grid: &FaceGrid, points: &[Point3<f64>], cell_area_m2: f64) -> Vec<(usize, f64)> {
    let mut exposed: HashMap<(i64, i64, i64), f64> = HashMap::new();
    for point in &grid.points {
        *exposed.entry(point.cell).or_default() += point.area_m2;
    }
    let mut counts: HashMap<(i64, i64, i64), usize> = HashMap::new();
    for point in points {
        let Some(cell) = grid.cell_of(point) else {
            continue;
        };
        if exposed.contains_key(&cell) {
            *counts.entry(cell).or_default() += 1;
        }
    }
    let mut cells: Vec<_> = exposed
        .into_iter()
        .filter(|&(_, area_m2)| area_m2 >= MIN_CELL_EXPOSED * cell_area_m2)
        .map(|(cell, area_m2)| (counts.get(&cell).copied().unwrap_or(0), area_m2))
        .collect();
    cells.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    cells
}
