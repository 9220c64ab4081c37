//! A seeded rubble pile: boxes and rocks (convex hulls of seeded random points) dropped as
//! dynamic bodies in a small rapier world of their own, left to settle for a fixed
//! simulated time, then frozen as the scene's ordinary boxes and meshes. Rapier stepped on
//! one thread is deterministic, so one seed gives one pile, bit for bit.

use crawler_robot::ConfigError;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier3d::parry::transformation::try_convex_hull;
use rapier3d::prelude::*;
use serde::Deserialize;

use super::BoxObstacle;
use super::heightmap::SceneHeightmap;
use super::rubble_world::SettlingWorld;
use super::scene_mesh::SceneMesh;
use super::surface::{FaceSurfaces, Surface};
use crate::convert;

/// A `[[scene.rubble]]` element: a pile generated from a seed.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RubbleElement {
    /// A name: the pieces are `<name>_box<k>` and `<name>_rock<k>`.
    pub name: String,
    /// The seed: the same seed gives the same pile, bit for bit.
    pub seed: u64,
    /// Centre of the footprint the pieces are dropped over, world x and y, m.
    pub center_m: [f64; 2],
    /// The footprint's extent along world x and y, m.
    pub footprint_m: [f64; 2],
    /// How many boxes. Default 0.
    #[serde(default)]
    pub boxes: usize,
    /// How many rocks. Default 0.
    #[serde(default)]
    pub rocks: usize,
    /// Each box edge is drawn uniformly from this range, m. Default 0.05..0.20 (bricks to
    /// breeze blocks at the robot's scale).
    #[serde(default = "default_box_size")]
    pub box_size_m: [f64; 2],
    /// Each rock's diameter is drawn uniformly from this range, m. Default 0.05..0.15.
    #[serde(default = "default_rock_size")]
    pub rock_size_m: [f64; 2],
    /// Random points each rock is the convex hull of. Default 12 (angular stones with
    /// 10..20 faces).
    #[serde(default = "default_rock_points")]
    pub rock_points: usize,
    /// Simulated time the pile settles for after the last piece is poured, before it is
    /// frozen, s. Default 3 (the piles tried came to rest, every body asleep, within 2).
    #[serde(default = "default_settle_s")]
    pub settle_s: f64,
    /// Friction coefficient of every piece, while settling and after. Default 0.8.
    #[serde(default = "super::scene::default_friction")]
    pub friction: f64,
    /// How the pieces reflect the laser (see `scene.box.surface`). Default `matte`.
    #[serde(default)]
    pub surface: Surface,
}

fn default_box_size() -> [f64; 2] {
    [0.05, 0.2]
}
fn default_rock_size() -> [f64; 2] {
    [0.05, 0.15]
}
fn default_rock_points() -> usize {
    12
}
fn default_settle_s() -> f64 {
    3.0
}

/// Most pieces one pile may have: the settling world stays small.
pub const MAX_RUBBLE_PIECES: usize = 500;
/// Time each poured piece is given to land before the next, s: a piece let go 1 cm above
/// the pile lands in about 0.1 s and mostly stops rolling within 0.4.
const DROP_INTERVAL_S: f64 = 0.4;
/// How far above the pile so far (its bounding sphere's bottom) a piece is let go, m.
const DROP_CLEARANCE_M: f64 = 0.01;
/// Density of every piece, kg/m^3 (concrete); only the ratio between pieces matters.
const DENSITY_KG_M3: f32 = 2400.0;

/// A piece as drawn: a box's half extents, or a rock's hull (vertices and triangles) in
/// its own frame.
enum Piece {
    Box([f64; 3]),
    Rock((Vec<Vector>, Vec<[u32; 3]>)),
}

/// The pile as the scene keeps it.
#[derive(Debug, Clone)]
pub struct Rubble {
    /// The settled boxes.
    pub boxes: Vec<BoxObstacle>,
    /// The settled rocks, in the world.
    pub rocks: Vec<SceneMesh>,
    /// The fastest piece's speed when frozen, m/s: near zero for a settled pile.
    pub residual_speed_mps: f64,
}

impl RubbleElement {
    /// `Ok`, or the error naming the field as `field` spells it.
    pub(super) fn validate(&self, field: &dyn Fn(&str) -> String) -> Result<(), ConfigError> {
        ConfigError::check_finite(&field("center_m"), &self.center_m)?;
        if !self.footprint_m.iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(ConfigError::new(
                field("footprint_m"),
                format!("{:?}", self.footprint_m),
                "two positive lengths, m",
            ));
        }
        for (name, [low, high]) in [
            ("box_size_m", self.box_size_m),
            ("rock_size_m", self.rock_size_m),
        ] {
            if !(low.is_finite() && high.is_finite() && low > 0.0 && low <= high) {
                return Err(ConfigError::new(
                    field(name),
                    format!("[{low}, {high}]"),
                    "a range of positive lengths, m, low first",
                ));
            }
        }
        if self.boxes + self.rocks == 0 || self.boxes + self.rocks > MAX_RUBBLE_PIECES {
            return Err(ConfigError::new(
                field("boxes"),
                self.boxes,
                format!(
                    "a pile of 1..={MAX_RUBBLE_PIECES} pieces with the rocks (rocks = {})",
                    self.rocks
                ),
            ));
        }
        if self.rocks > 0 && !(4..=256).contains(&self.rock_points) {
            return Err(ConfigError::new(
                field("rock_points"),
                self.rock_points,
                "4..=256 points (a hull needs 4 points)",
            ));
        }
        if !(self.settle_s.is_finite() && (0.0..=60.0).contains(&self.settle_s)) {
            return Err(ConfigError::new(
                field("settle_s"),
                self.settle_s,
                "a time within 0..=60 s",
            ));
        }
        ConfigError::check_non_negative(&field("friction"), self.friction)
    }

    /// Drops the pieces onto the ground plane z = 0 and the fixed scene (its boxes
    /// `obstacles`, `meshes` and `heightmaps`), lets them settle and freezes them.
    pub fn generate(
        &self,
        obstacles: &[BoxObstacle],
        meshes: &[SceneMesh],
        heightmaps: &[SceneHeightmap],
    ) -> Result<Rubble, String> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        colliders.insert(
            ColliderBuilder::halfspace(nalgebra::Unit::new_unchecked(Vector::Z))
                .friction(self.friction as f32)
                .build(),
        );
        for obstacle in obstacles {
            let pose = obstacle.world_from_box();
            let [hx, hy, hz] = obstacle.size_m.map(|s| (s / 2.0) as f32);
            colliders.insert(
                ColliderBuilder::cuboid(hx, hy, hz)
                    .position(convert::pose_from_isometry(&pose))
                    .friction(obstacle.friction as f32)
                    .build(),
            );
        }
        for mesh in meshes {
            // Its shape is in the world frame already.
            colliders.insert(
                ColliderBuilder::new(mesh.shape().clone())
                    .friction(mesh.friction as f32)
                    .build(),
            );
        }
        for map in heightmaps {
            colliders.insert(
                ColliderBuilder::new(map.shape().clone())
                    .position(map.world_from_shape())
                    .friction(map.friction as f32)
                    .build(),
            );
        }
        // The pieces' shapes first, then where each is dropped from.
        let mut shapes = Vec::with_capacity(self.boxes + self.rocks);
        for k in 0..self.boxes + self.rocks {
            shapes.push(if k < self.boxes {
                let [low, high] = self.box_size_m;
                let half: [f64; 3] = std::array::from_fn(|_| draw(&mut rng, low, high) / 2.0);
                let radius = half.iter().map(|h| h * h).sum::<f64>().sqrt();
                let [hx, hy, hz] = half.map(|h| h as f32);
                (
                    ColliderBuilder::cuboid(hx, hy, hz),
                    radius,
                    Piece::Box(half),
                )
            } else {
                let [low, high] = self.rock_size_m;
                let radius = draw(&mut rng, low, high) / 2.0;
                let points = rock_points(&mut rng, radius, self.rock_points);
                let hull = try_convex_hull(&points)
                    .map_err(|err| format!("rock {k}: its points have no convex hull: {err:?}"))?;
                let builder = ColliderBuilder::convex_hull(&hull.0)
                    .ok_or_else(|| format!("rock {k}: its points have no convex hull"))?;
                (builder, radius, Piece::Rock(hull))
            });
        }
        // Poured: one piece at a time, in a seeded random order, each let go at a random
        // point of the footprint just above the pile so far and given DROP_INTERVAL_S to
        // land before the next. (Dropped all at once from a column, the pieces fell metres
        // and scattered; poured, they heap up as rubble does.)
        let [cx, cy] = self.center_m;
        let [fx, fy] = self.footprint_m;
        let mut order: Vec<usize> = (0..shapes.len()).collect();
        for i in (1..order.len()).rev() {
            order.swap(i, rng.random_range(0..=i));
        }
        let mut world = SettlingWorld::new(bodies, colliders);
        // Where the footprint's terrain tops out: the first pieces are let go above it.
        let terrain_top_m = world.fixed_top_z_m(
            [cx - fx / 2.0, cy - fy / 2.0],
            [cx + fx / 2.0, cy + fy / 2.0],
        );
        let mut shapes: Vec<Option<_>> = shapes.into_iter().map(Some).collect();
        let mut pieces: Vec<Option<(RigidBodyHandle, Piece)>> =
            (0..shapes.len()).map(|_| None).collect();
        for k in order {
            let Some((builder, radius_m, piece)) = shapes[k].take() else {
                continue;
            };
            let top_m = world.top_z_m().max(terrain_top_m);
            let x = cx + draw(&mut rng, -fx / 2.0, fx / 2.0);
            let y = cy + draw(&mut rng, -fy / 2.0, fy / 2.0);
            let rotation = random_rotation(&mut rng);
            let z = top_m + radius_m + DROP_CLEARANCE_M;
            let pose = Isometry3::from_parts(Translation3::new(x, y, z), rotation);
            let body = world.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(convert::pose_from_isometry(&pose))
                    .build(),
            );
            let collider = builder
                .density(DENSITY_KG_M3)
                .friction(self.friction as f32)
                .build();
            world
                .colliders
                .insert_with_parent(collider, body, &mut world.bodies);
            pieces[k] = Some((body, piece));
            world.run(DROP_INTERVAL_S);
        }
        world.run(self.settle_s);
        let bodies = world.bodies;
        let pieces = pieces.into_iter().flatten();

        let mut rubble = Rubble {
            boxes: Vec::new(),
            rocks: Vec::new(),
            residual_speed_mps: 0.0,
        };
        for (k, (body, piece)) in pieces.enumerate() {
            let Some(body) = bodies.get(body) else {
                continue;
            };
            rubble.residual_speed_mps = rubble
                .residual_speed_mps
                .max(f64::from(body.linvel().length()));
            let world_from_piece = convert::isometry_from_pose(body.position());
            match piece {
                Piece::Box(half) => {
                    let (roll, pitch, yaw) = world_from_piece.rotation.euler_angles();
                    rubble.boxes.push(BoxObstacle {
                        name: format!("{}_box{k}", self.name),
                        size_m: half.map(|h| 2.0 * h),
                        center_m: world_from_piece.translation.vector.into(),
                        rpy_deg: [roll, pitch, yaw].map(f64::to_degrees),
                        friction: self.friction,
                        surface: self.surface,
                        face_surface: FaceSurfaces::default(),
                    });
                }
                Piece::Rock((hull_points, triangles)) => {
                    let vertices_m = hull_points
                        .iter()
                        .map(|p| world_from_piece * Point3::from(convert::vector3(*p)))
                        .collect();
                    let name = format!("{}_rock{}", self.name, k - self.boxes);
                    let rock = SceneMesh::new(
                        name.clone(),
                        vertices_m,
                        triangles,
                        Vec::new(),
                        (self.friction, self.surface),
                    )
                    .map_err(|err| format!("{name}: not a usable triangle mesh: {err}"))?;
                    rubble.rocks.push(rock);
                }
            }
        }
        Ok(rubble)
    }
}

/// Uniform in `low..=high` (exactly `low` for an empty range).
fn draw(rng: &mut ChaCha8Rng, low: f64, high: f64) -> f64 {
    if high > low {
        rng.random_range(low..=high)
    } else {
        low
    }
}

/// A uniformly random orientation (a normalised Gaussian quaternion would need a normal
/// sampler; Shoemake's three uniforms give the same distribution).
fn random_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    ))
}

/// `count` points on a rock of about `radius_m`: directions uniform on the sphere, each
/// at 60..100 % of the radius, squashed by up to a half along the rock's own z (stones lie
/// flat more often than not).
fn rock_points(rng: &mut ChaCha8Rng, radius_m: f64, count: usize) -> Vec<Vector> {
    let squash = draw(rng, 0.5, 1.0);
    (0..count)
        .map(|_| {
            let z: f64 = draw(rng, -1.0, 1.0);
            let azimuth = draw(rng, 0.0, std::f64::consts::TAU);
            let ring = (1.0 - z * z).sqrt();
            let r = radius_m * draw(rng, 0.6, 1.0);
            let p = Vector3::new(ring * azimuth.cos(), ring * azimuth.sin(), z * squash) * r;
            Vector::new(p.x as f32, p.y as f32, p.z as f32)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pile(seed: u64) -> RubbleElement {
        RubbleElement {
            name: "pile".into(),
            seed,
            center_m: [1.0, 0.0],
            footprint_m: [0.4, 0.4],
            boxes: 6,
            rocks: 6,
            box_size_m: default_box_size(),
            rock_size_m: default_rock_size(),
            rock_points: default_rock_points(),
            settle_s: default_settle_s(),
            friction: 0.8,
            surface: Surface::Matte,
        }
    }

    fn fingerprint(rubble: &Rubble) -> Vec<u64> {
        let boxes = rubble
            .boxes
            .iter()
            .flat_map(|b| b.center_m.into_iter().chain(b.rpy_deg).chain(b.size_m));
        let rocks = rubble
            .rocks
            .iter()
            .flat_map(|r| r.vertices_m.iter().flat_map(|p| [p.x, p.y, p.z]));
        boxes.chain(rocks).map(f64::to_bits).collect()
    }

    #[test]
    fn one_seed_gives_one_pile_bit_for_bit_and_another_seed_another() {
        let first = pile(7).generate(&[], &[], &[]).expect("generates");
        let again = pile(7).generate(&[], &[], &[]).expect("generates");
        let other = pile(8).generate(&[], &[], &[]).expect("generates");
        assert_eq!(fingerprint(&first), fingerprint(&again));
        assert_ne!(fingerprint(&first), fingerprint(&other));
        assert_eq!((first.boxes.len(), first.rocks.len()), (6, 6));
    }

    #[test]
    fn the_pile_settles_on_the_ground_near_its_footprint() {
        let rubble = pile(3).generate(&[], &[], &[]).expect("generates");
        assert!(
            rubble.residual_speed_mps < 0.05,
            "fastest piece still at {} m/s",
            rubble.residual_speed_mps
        );
        for rock in &rubble.rocks {
            let (low, high) = rock.z_range_m();
            assert!(low > -0.005, "{} sinks to z = {low} m", rock.name);
            assert!(
                high < 0.6,
                "{} rests at z up to {high} m: not piled",
                rock.name
            );
        }
        for b in &rubble.boxes {
            let [x, y, z] = b.center_m;
            assert!(z > 0.0 && z < 0.6, "{} at z = {z}", b.name);
            assert!((x - 1.0).hypot(y) < 0.8, "{} rolled to ({x}, {y})", b.name);
        }
    }
}
