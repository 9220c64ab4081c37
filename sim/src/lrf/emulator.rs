//! The emulated URG-04LX: a sweep of 682 beams cast against the static scene, each from
//! the laser pose at its own time, through the device's error and noise model.
//!
//! `scan` waits for the next scan start (a multiple of 100 ms), steps the physics through
//! the sweep, and returns as soon as the last measurable step (725, 70.8 ms after the
//! stamp) has passed, as a GD request to the real device returns once its range is
//! measured. The rest of the 100 ms turn is the host's: the next `scan` waits for the
//! following start.

use crawler_robot::devices::{LaserScan, ScanGeometry};
use crawler_robot::time::Timestamp;
use nalgebra::{Isometry3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rapier3d::math::Vector;

use super::device_clock::DeviceClock;
use super::reading_model::ReadingModel;
use super::scan_truth::ScanTruth;
use super::scene_caster::{RayHit, SceneRayCaster};
use super::spot::Spot;
use super::sweep::{SweepTiming, interpolate_pose};
use crate::error::{Result, SimError};
use crate::noise_mode::NoiseMode;
use crate::profile::RobotErrors;
use crate::scenario::LrfConfig;
use crate::scenario::Scene;
use crate::world::SimWorld;

/// The URDF link whose frame is the scan origin (x = step 384, z = the scan plane's
/// normal).
pub const LASER_LINK: &str = "laser";

/// ChaCha stream of the range noise, so it is independent of the other sensors' noise
/// drawn from the same seed.
const NOISE_STREAM: u64 = 1;

/// One emulated URG-04LX looking at one static scene.
#[derive(Debug, Clone)]
pub struct LrfEmulator {
    geometry: ScanGeometry,
    timing: SweepTiming,
    caster: SceneRayCaster,
    model: ReadingModel,
    /// Beam directions in the laser frame, steps `first_step..=last_step`.
    beams_in_laser: Vec<Vector3<f64>>,
    /// The range noise; `None` in [`NoiseMode::None`].
    noise: Option<ChaCha8Rng>,
    /// The scan frame on the laser link (the sensor's mount on its bracket).
    laser_from_scan: Isometry3<f64>,
    /// The spot's rays, when mixed pixels are modelled.
    spot: Option<Spot>,
    /// The device's millisecond counter, which stamps each scan.
    clock: DeviceClock,
}

impl LrfEmulator {
    /// A URG-04LX seeing `scene`, measuring as `config` says, with its noise drawn from a
    /// stream seeded by `seed`.
    pub fn new(scene: &Scene, config: &LrfConfig, seed: u64, noise: NoiseMode) -> Self {
        Self::with_errors(scene, config, seed, noise, &RobotErrors::none())
    }

    /// The same with `errors`' range errors, sensor mount and mixed pixels.
    pub fn with_errors(
        scene: &Scene,
        config: &LrfConfig,
        seed: u64,
        noise: NoiseMode,
        errors: &RobotErrors,
    ) -> Self {
        let geometry = ScanGeometry::URG_04LX;
        let beams_in_laser: Vec<Vector3<f64>> = (geometry.first_step..=geometry.last_step)
            .map(|step| {
                let angle_rad = geometry.angle_rad(step);
                Vector3::new(angle_rad.cos(), angle_rad.sin(), 0.0)
            })
            .collect();
        let mount = &errors.kinematics;
        let [roll, pitch, yaw] = mount.sensor_mount_rad;
        let laser_from_scan = Isometry3::from_parts(
            nalgebra::Translation3::from(Vector3::from(mount.sensor_mount_m)),
            nalgebra::UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        );
        let spot = errors
            .mixed_pixel_divergence_rad
            .map(|divergence| Spot::new(&beams_in_laser, divergence));
        let noise = match noise {
            NoiseMode::None => None,
            NoiseMode::Default => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(NOISE_STREAM);
                Some(rng)
            }
        };
        Self {
            geometry,
            timing: SweepTiming::with_phase(
                geometry,
                // Validated with the scenario; anything else is no phase.
                std::time::Duration::try_from_secs_f64(config.mirror_phase_ms * 1e-3)
                    .unwrap_or_default(),
            ),
            caster: SceneRayCaster::from_scene(scene),
            model: ReadingModel::new(config, &geometry).with_errors(errors.lrf),
            beams_in_laser,
            noise,
            laser_from_scan,
            spot,
            clock: DeviceClock::new(config.clock_offset_ms, config.clock_drift_ppm),
        }
    }

    /// The device's millisecond counter.
    pub fn clock(&self) -> &DeviceClock {
        &self.clock
    }

    /// The counter, to reset it (`RS`).
    pub fn clock_mut(&mut self) -> &mut DeviceClock {
        &mut self.clock
    }

    /// The device's step geometry.
    pub fn geometry(&self) -> ScanGeometry {
        self.geometry
    }

    /// The static scene it casts against.
    pub fn caster(&self) -> &SceneRayCaster {
        &self.caster
    }

    /// The error and noise model.
    pub fn reading_model(&self) -> &ReadingModel {
        &self.model
    }

    /// The raw readings without noise (still whole millimetres, error codes and the unit's
    /// systematic errors at the run's start) of all 682 beams from one fixed pose: ray
    /// casting alone, with no physics. For benchmarks and geometry checks.
    pub fn cast_scan_at(&self, world_from_laser: &Isometry3<f64>) -> Vec<u16> {
        let pose = world_from_laser * self.laser_from_scan;
        let limit_m = self.model.cast_limit_m();
        (0..self.beams_in_laser.len())
            .map(|index| {
                self.model
                    .reading_mm(self.cast_beam(&pose, index, limit_m), None, 0.0)
            })
            .collect()
    }

    /// One scan from a pose that holds still for the whole sweep, with the reading model's
    /// noise drawn as in [`LrfEmulator::scan`]: a stop-scan-go rig scanning without physics
    /// (`twin compare`).
    pub fn scan_still_at(&mut self, world_from_laser: &Isometry3<f64>) -> Vec<u16> {
        let pose = world_from_laser * self.laser_from_scan;
        let limit_m = self.model.cast_limit_m();
        (0..self.beams_in_laser.len())
            .map(|index| {
                let hit = self.cast_beam(&pose, index, limit_m);
                self.model.reading_mm(hit, self.noise.as_mut(), 0.0)
            })
            .collect()
    }

    /// Beam `index` cast from the scan frame `pose` (world): mirrored on by a shiny surface
    /// at high incidence, else its range mixed over the spot when mixed pixels are modelled.
    fn cast_beam(&self, pose: &Isometry3<f64>, index: usize, limit_m: f32) -> Option<RayHit> {
        let origin = rapier_vector(&pose.translation.vector);
        let beam = self.beams_in_laser.get(index)?;
        let direction = rapier_vector(&(pose.rotation * beam));
        let hit = self.caster.cast_ray_in_world(origin, direction, limit_m);
        if let Some(first) = hit
            && self.model.mirrors(&first)
        {
            return self.mirrored(origin, direction, first, limit_m);
        }
        match &self.spot {
            Some(spot) => spot.mix(&self.caster, index, origin, &pose.rotation, hit, limit_m),
            None => hit,
        }
    }

    /// The beam that `first`, a shiny surface, mirrors on: what it meets next, at the whole
    /// path's length (one reflection; the device cannot tell the path from a straight one).
    fn mirrored(
        &self,
        origin: Vector,
        direction: Vector,
        first: RayHit,
        limit_m: f32,
    ) -> Option<RayHit> {
        let normal = first.normal;
        let reflected = direction - 2.0 * direction.dot(normal) * normal;
        // Leave the surface by a tenth of a millimetre so the cast does not meet it again.
        let start = origin + direction * first.range_m + normal * 1e-4;
        let second =
            self.caster
                .cast_ray_in_world(start, reflected.normalize(), limit_m - first.range_m)?;
        Some(RayHit {
            range_m: first.range_m + second.range_m,
            ..second
        })
    }

    /// One scan, with the physics of `world` stepped through its sweep: waits for the next
    /// scan start at or after `world`'s time, casts each beam from the laser pose at its
    /// own time, and returns once the last measurable step has passed, with the scan's
    /// ground truth. Fails if the world fails during the sweep (the robot tipped over, the
    /// simulation became unstable) or the robot has no laser link.
    pub fn scan(&mut self, world: &mut SimWorld) -> Result<(LaserScan, ScanTruth)> {
        let stamp = self.timing.next_scan_start(world.time());
        let beam_times = self.timing.beam_times(stamp);
        let first_beam_time = stamp + self.geometry.time_of_step(self.geometry.first_step);
        let limit_m = self.model.cast_limit_m();
        let mut beams = beam_times.iter().enumerate().peekable();
        let mut ranges_mm = Vec::with_capacity(beam_times.len());
        let mut truth = None;
        let mut start_time = world.time();
        let mut start_pose = laser_pose(world)? * self.laser_from_scan;
        let mut start_base = world.world_from_base();
        while beams.peek().is_some() {
            world.step()?;
            let end_time = world.time();
            let end_pose = laser_pose(world)? * self.laser_from_scan;
            let end_base = world.world_from_base();
            if truth.is_none() && first_beam_time < end_time {
                truth = Some(ScanTruth {
                    stamp,
                    first_beam_time,
                    world_from_base: interpolate_pose(
                        &start_base,
                        start_time,
                        &end_base,
                        end_time,
                        first_beam_time,
                    ),
                    world_from_laser: interpolate_pose(
                        &start_pose,
                        start_time,
                        &end_pose,
                        end_time,
                        first_beam_time,
                    ),
                });
            }
            // The beams whose time is within this step, [start_time, end_time).
            while let Some((index, &beam_time)) =
                beams.next_if(|&(_, &beam_time)| beam_time < end_time)
            {
                let pose =
                    interpolate_pose(&start_pose, start_time, &end_pose, end_time, beam_time);
                let hit = self.cast_beam(&pose, index, limit_m);
                ranges_mm.push(self.model.reading_mm(
                    hit,
                    self.noise.as_mut(),
                    beam_time.as_secs_f64(),
                ));
            }
            start_time = end_time;
            start_pose = end_pose;
            start_base = end_base;
        }
        let scan = LaserScan {
            stamp,
            geometry: self.geometry,
            ranges_mm,
            device_stamp_ms: Some(self.clock.reading_ms(stamp)),
        };
        // The first beam's time lies inside the sweep, so the loop recorded it; the fallback
        // is the pose at the end of the sweep.
        let truth = truth.unwrap_or(ScanTruth {
            stamp,
            first_beam_time,
            world_from_base: start_base,
            world_from_laser: start_pose,
        });
        Ok((scan, truth))
    }

    /// When the scan that `scan` would take at `now` is stamped.
    pub fn next_scan_start(&self, now: Timestamp) -> Timestamp {
        self.timing.next_scan_start(now)
    }

    /// The motor turns at `rpm` from the scan after `now` on (SCIP `CR`): the next scan
    /// starts when it would have, and each after it one new period later; each step passes
    /// its share of the new period. A speed of 0 is ignored (the mirror does not stop).
    pub fn set_motor_rpm(&mut self, rpm: u32, now: Timestamp) {
        if rpm == 0 {
            return;
        }
        let next = self.timing.next_scan_start(now);
        self.geometry.scan_period = std::time::Duration::from_secs_f64(60.0 / f64::from(rpm));
        self.timing = SweepTiming::with_phase(
            self.geometry,
            std::time::Duration::from_nanos(next.as_nanos()),
        );
    }

    /// The receiver in high-sensitivity mode or not (SCIP `HS`; `ReadingModel`).
    pub fn set_high_sensitivity(&mut self, high: bool) {
        self.model.set_high_sensitivity(high);
    }
}

fn laser_pose(world: &SimWorld) -> Result<Isometry3<f64>> {
    world
        .world_from_link(LASER_LINK)
        .ok_or_else(missing_laser_link)
}

/// The error for a robot without a laser link.
pub(crate) fn missing_laser_link() -> SimError {
    SimError::Model {
        source_name: "robot description".into(),
        detail: format!(
            "the emulated URG-04LX scans from the link '{LASER_LINK}', and the robot has none"
        ),
    }
}

fn rapier_vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Translation3, UnitQuaternion};

    use super::*;
    use crate::lrf::LrfErrorCode;
    use crate::scenario::{BoxObstacle, Surface};

    /// A wall 6 m wide whose near face is the plane x = `face_x_m`.
    fn wall_scene(face_x_m: f64) -> Scene {
        Scene {
            boxes: vec![BoxObstacle {
                name: "wall".into(),
                size_m: [0.2, 6.0, 2.0],
                center_m: [face_x_m + 0.1, 0.0, 1.0],
                rpy_deg: [0.0; 3],
                friction: 0.8,
                surface: Surface::Matte,
                face_surface: Default::default(),
            }],
            ..Scene::default()
        }
    }

    fn emulator(scene: &Scene) -> LrfEmulator {
        LrfEmulator::new(scene, &LrfConfig::default(), 0, NoiseMode::None)
    }

    fn level_at(x: f64, z: f64) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(x, 0.0, z), UnitQuaternion::identity())
    }

    #[test]
    fn a_beam_straddling_a_depth_edge_reads_the_power_weighted_mix_of_both_surfaces() {
        // A near wall at 1 m ending at y = 0 in front of a far wall at 2 m; the front beam
        // aimed 0.5 mm inside the near wall's edge. Of the spot's five rays (its centre,
        // and a quarter of the 10 mrad divergence, 2.5 mm at 1 m, off it across and along
        // the scan plane) four hit the near wall and one the far one; each returns power
        // cos(incidence) / r^2: (4 x 1 x 1.0 + 0.25 x 2.0) / (4 + 0.25) = 1.0588 m.
        let wall = |name: &str, x_m: f64, y_m: f64, width_m: f64| BoxObstacle {
            name: name.into(),
            size_m: [0.2, width_m, 2.0],
            center_m: [x_m + 0.1, y_m, 0.0],
            rpy_deg: [0.0; 3],
            friction: 0.8,
            surface: Surface::Matte,
            face_surface: Default::default(),
        };
        let scene = Scene {
            boxes: vec![wall("near", 1.0, 0.5, 1.0), wall("far", 2.0, 0.0, 4.0)],
            ..Scene::default()
        };
        let errors = RobotErrors {
            mixed_pixel_divergence_rad: Some(0.01),
            ..RobotErrors::none()
        };
        let mixed =
            LrfEmulator::with_errors(&scene, &LrfConfig::default(), 0, NoiseMode::None, &errors);
        let single = emulator(&scene);
        let aim = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.5),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.0005_f64.atan()),
        );
        let front =
            usize::from(ScanGeometry::URG_04LX.front_step - ScanGeometry::URG_04LX.first_step);
        let (one_ray, spot) = (
            single.cast_scan_at(&aim)[front],
            mixed.cast_scan_at(&aim)[front],
        );
        println!("at the edge: one ray {one_ray} mm, the spot {spot} mm");
        assert_eq!(one_ray, 1000);
        assert_eq!(spot, 1059);
        // Away from the edge, on one plane, the spot reads as one ray does.
        let plain = level_at(0.0, 0.5) * Isometry3::translation(0.0, 0.3, 0.0);
        let (one_ray, spot) = (
            single.cast_scan_at(&plain)[front],
            mixed.cast_scan_at(&plain)[front],
        );
        assert!(
            one_ray.abs_diff(spot) <= 1,
            "{one_ray} vs {spot} mm on a plane"
        );
    }

    #[test]
    fn a_shiny_surface_at_high_incidence_mirrors_the_beam_to_what_it_reflects() {
        // A mirror whose face passes through (1, 0) with normal (-cos 60, sin 60): the front
        // beam meets it at 60 deg and goes on along (0.5, 0.866) to a matte wall at y = 1,
        // 1 / 0.866 = 1.1547 m further: the device reads the whole path, 2.1547 m.
        let yaw_deg: f64 = -60.0;
        let (c, s) = (yaw_deg.to_radians().cos(), yaw_deg.to_radians().sin());
        let mirror = BoxObstacle {
            name: "mirror".into(),
            size_m: [0.02, 0.5, 2.0],
            center_m: [1.0 + 0.01 * c, 0.01 * s, 0.5],
            rpy_deg: [0.0, 0.0, yaw_deg],
            friction: 0.8,
            surface: Surface::Shiny,
            face_surface: Default::default(),
        };
        let wall = BoxObstacle {
            name: "wall".into(),
            size_m: [6.0, 0.2, 2.0],
            center_m: [0.0, 1.1, 0.5],
            rpy_deg: [0.0; 3],
            friction: 0.8,
            surface: Surface::Matte,
            face_surface: Default::default(),
        };
        let scene = Scene {
            boxes: vec![mirror.clone(), wall.clone()],
            ..Scene::default()
        };
        let front =
            usize::from(ScanGeometry::URG_04LX.front_step - ScanGeometry::URG_04LX.first_step);
        let mirrored = emulator(&scene).cast_scan_at(&level_at(0.0, 0.5))[front];
        println!("front beam via the mirror: {mirrored} mm");
        assert_eq!(mirrored, 2155);
        // The same surface matte reads the mirror itself.
        let matte = Scene {
            boxes: vec![
                BoxObstacle {
                    surface: Surface::Matte,
                    ..mirror
                },
                wall,
            ],
            ..Scene::default()
        };
        assert_eq!(
            emulator(&matte).cast_scan_at(&level_at(0.0, 0.5))[front],
            1000
        );
    }

    #[test]
    fn a_beam_at_angle_a_reads_d_over_cos_a() {
        let lrf = emulator(&wall_scene(1.0));
        let raw = lrf.cast_scan_at(&level_at(0.0, 0.3));
        assert_eq!(raw.len(), 682);
        let g = lrf.geometry();
        for step in [384_u16, 300, 450, 250, 520] {
            let angle_rad = g.angle_rad(step);
            let expected_mm = 1000.0 / angle_rad.cos();
            let read_mm = f64::from(raw[usize::from(step - g.first_step)]);
            println!(
                "step {step} ({:.2} deg): {read_mm} mm, d/cos(a) = {expected_mm:.2} mm",
                angle_rad.to_degrees()
            );
            assert!((read_mm - expected_mm).abs() <= 0.5 + 1e-3, "step {step}");
        }
    }

    #[test]
    fn a_wall_under_20_mm_is_too_close_and_none_is_no_return() {
        let too_close = emulator(&wall_scene(0.01)).cast_scan_at(&level_at(0.0, 0.3));
        let front = too_close[384 - 44];
        assert_eq!(front, LrfErrorCode::TooClose.code(), "wall 10 mm ahead");
        let nothing = emulator(&Scene::default()).cast_scan_at(&level_at(0.0, 0.3));
        assert!(
            nothing
                .iter()
                .all(|&raw| raw == LrfErrorCode::NoReturn.code()),
            "an empty scene: {:?}",
            &nothing[..8]
        );
    }

    #[test]
    fn the_sensor_pose_turns_the_scan() {
        // Turned 90 deg left, the wall ahead in the world is on the sensor's right: step
        // 384 - 256 = 128 looks at it head-on.
        let lrf = emulator(&wall_scene(1.0));
        let turned = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.3),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
        );
        let raw = lrf.cast_scan_at(&turned);
        assert_eq!(raw[128 - 44], 1000);
        assert_eq!(raw[384 - 44], LrfErrorCode::NoReturn.code());
    }
}
