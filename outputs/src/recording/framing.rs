//! Where the recording's 3D view opens: on the experiment, not on the whole scene. The
//! region is the robot at its start, what the run measures (reference points, stairs, a
//! comparison's region, a mapping drive's path), or, with none of those, the terrain
//! within the sensor's reach (meshes, height maps, rubble), or else the reach ahead; the eye looks at its centre from behind the robot,
//! to its left and above, far enough to hold it all.

use crawler_sim::scenario::{FaceRef, Scenario, SceneFace};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// The robot's extent around base_link with the arm raised, m: what the view must hold of
/// it (x back/forward, y right/left, z down/up).
const ROBOT_LOW_M: [f64; 3] = [-0.3, -0.25, 0.0];
const ROBOT_HIGH_M: [f64; 3] = [0.3, 0.25, 0.6];
/// How far the region reaches when the scenario names nothing to measure, m: the
/// URG-04LX's accurate range (1 % of the distance up to 4 m; the twin's scenes lie
/// within 2 m).
const SENSED_AHEAD_M: f64 = 2.0;
/// Half-width of a mapping drive's swath, m (the corridor's walls).
const DRIVE_SWATH_M: f64 = 0.6;
/// The eye's direction from the target in the robot's start frame: back, left, up.
const EYE_DIRECTION: [f64; 3] = [-0.45, 1.0, 0.9];
/// Eye distance per metre of the region's bounding-sphere radius: its sphere fills a
/// view of about 50 deg.
const DISTANCE_PER_RADIUS: f64 = 2.4;
/// The nearest the eye comes to the target, m.
const MIN_DISTANCE_M: f64 = 1.0;
/// The eye of the view that follows the robot, in base_link, m:
/// behind, to its left and above, near enough that the robot fills a third of the view.
pub const FOLLOW_EYE_IN_BASE_M: [f64; 3] = [-1.1, 0.8, 0.9];
/// Where that view looks, in base_link, m: the body's centre.
pub const FOLLOW_TARGET_IN_BASE_M: [f64; 3] = [0.0, 0.0, 0.1];

/// The 3D view's opening eye, in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Framing {
    /// The region's lower corner, m.
    pub low_m: Point3<f64>,
    /// The region's upper corner, m.
    pub high_m: Point3<f64>,
    /// Where the eye looks (the region's centre), m.
    pub target_m: Point3<f64>,
    /// Where the eye is, m.
    pub eye_m: Point3<f64>,
    /// The robot's centre at its start, m: labels keep clear of it.
    pub robot_centre_m: Point3<f64>,
}

impl Framing {
    /// The framing of `scenario`'s experiment.
    pub fn of(scenario: &Scenario) -> Self {
        let start = &scenario.robot;
        let [roll, pitch, yaw] = start.rpy_deg.map(f64::to_radians);
        let world_from_start = Isometry3::from_parts(
            Translation3::from(Vector3::from(start.position_m)),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        );
        let mut region = Region::default();
        region.add_box(&world_from_start, ROBOT_LOW_M, ROBOT_HIGH_M);
        let robot_only = region;
        for reference in &scenario.reference {
            region.add(Point3::from(reference.position_m));
        }
        if let Some(stairs) = &scenario.stairs {
            let faces = stairs.treads.iter().chain(&stairs.risers);
            // The ground is infinite; the steps bound the region.
            for face in faces.filter(|face| !matches!(face, FaceRef::Ground)) {
                if let Some(face) = scenario.scene.face(face) {
                    region.add_face(&face);
                }
            }
        }
        if let Some(compare) = &scenario.compare {
            region.add(Point3::from(compare.region_m.min));
            region.add(Point3::from(compare.region_m.max));
        }
        if let Some(mapping) = &scenario.mapping {
            let ahead = mapping.drive.distance_m + ROBOT_HIGH_M[0];
            region.add_box(
                &world_from_start,
                [0.0, -DRIVE_SWATH_M, 0.0],
                [ahead, DRIVE_SWATH_M, ROBOT_HIGH_M[2]],
            );
        }
        if region == robot_only {
            // Nothing named to measure: the terrain in the sensor's reach (meshes, height
            // maps, rubble), else the reach ahead.
            let reach = Vector3::repeat(SENSED_AHEAD_M);
            let start = Point3::from(start.position_m);
            let (near, far) = (start - reach, start + reach);
            let scene = &scenario.scene;
            let rubble_boxes = scene.rubble_boxes();
            let terrain = scene
                .meshes
                .iter()
                .flat_map(|mesh| mesh.vertices_m.iter().copied())
                .chain(scene.heightmaps.iter().flat_map(|map| map.vertices_m()))
                .chain(rubble_boxes.iter().map(|b| Point3::from(b.center_m)));
            for point in terrain {
                if (0..3).all(|i| point[i] >= near[i] && point[i] <= far[i]) {
                    region.add(point);
                }
            }
            if region == robot_only {
                region.add_box(
                    &world_from_start,
                    [0.0, -SENSED_AHEAD_M / 2.0, 0.0],
                    [SENSED_AHEAD_M, SENSED_AHEAD_M / 2.0, ROBOT_HIGH_M[2]],
                );
            }
        }
        let (low_m, high_m) = (region.low, region.high);
        let target_m = nalgebra::center(&low_m, &high_m);
        let mut framing = Self {
            low_m,
            high_m,
            target_m,
            eye_m: target_m,
            robot_centre_m: world_from_start * Point3::from(FOLLOW_TARGET_IN_BASE_M),
        };
        let direction = world_from_start.rotation * Vector3::from(EYE_DIRECTION).normalize();
        let distance_m = (DISTANCE_PER_RADIUS * framing.radius_m()).max(MIN_DISTANCE_M);
        framing.eye_m = target_m + direction * distance_m;
        framing
    }

    /// The radius of the framed region's bounding sphere, m.
    pub fn radius_m(&self) -> f64 {
        (self.high_m - self.low_m).norm() / 2.0
    }

    /// The eye's line of sight, a unit vector (`None` if the eye sits on its target).
    pub fn sight(&self) -> Option<Vector3<f64>> {
        (self.target_m - self.eye_m).try_normalize(1e-9)
    }

    /// `v` without its component along the line of sight: as it lies on the screen.
    pub fn across_sight(&self, v: Vector3<f64>) -> Vector3<f64> {
        self.sight().map_or(v, |sight| v - sight * sight.dot(&v))
    }

    /// Up on the screen, in the world: z across the line of sight (z itself if the eye
    /// looks straight down or has no sight).
    pub fn screen_up(&self) -> Vector3<f64> {
        self.across_sight(Vector3::z())
            .try_normalize(1e-6)
            .unwrap_or_else(Vector3::z)
    }
}

/// An axis-aligned box grown point by point.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Region {
    low: Point3<f64>,
    high: Point3<f64>,
}

impl Default for Region {
    fn default() -> Self {
        Self {
            low: Point3::from([f64::INFINITY; 3]),
            high: Point3::from([f64::NEG_INFINITY; 3]),
        }
    }
}

impl Region {
    fn add(&mut self, point: Point3<f64>) {
        self.low = self.low.inf(&point);
        self.high = self.high.sup(&point);
    }

    /// Adds the corners of the rectangle `face`.
    fn add_face(&mut self, face: &SceneFace) {
        let v_axis = face.normal.cross(&face.u_axis);
        for (su, sv) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            self.add(
                face.center_m
                    + face.u_axis.into_inner() * (su * face.half_u_m)
                    + v_axis * (sv * face.half_v_m),
            );
        }
    }

    /// Adds the corners of the box `low..high` of the frame `world_from_frame`.
    fn add_box(&mut self, world_from_frame: &Isometry3<f64>, low: [f64; 3], high: [f64; 3]) {
        for corner in 0..8 {
            let pick = |axis: usize| {
                if corner & (1 << axis) == 0 {
                    low[axis]
                } else {
                    high[axis]
                }
            };
            self.add(world_from_frame * Point3::new(pick(0), pick(1), pick(2)));
        }
    }
}
