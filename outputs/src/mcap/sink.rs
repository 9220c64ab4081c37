//! A run as a ROS 2 bag: what the robot measured and believed, on the topics and frames a
//! ROS user expects, and (on the twin, or with a truth log) the truth beside it.
//!
//! Frames: `world` (the scene) -> `map` (the robot's start, static) -> `odom` -> `base_link`
//! -> every URDF link, with `base_link_truth` and `laser_truth` hanging from `world`.
//! `odom -> base_link` is the robot's own estimate at each scan (standing, or odometry
//! while driving); `map -> odom` is the paper's ICP correction in a mapping run and the
//! identity otherwise.
//!
//! Time: every message that belongs to a scan carries the scan's one time, its first
//! beam's (ROS's LaserScan stamp), as `scans.jsonl` and the TUM files do. The estimate
//! (`odom -> base_link` and the arm's joints) is on `/tf` at each scan's time and at a
//! steady [`ESTIMATE_PERIOD`] from the run's start: held at the first scan's before it,
//! linear between scans, and held after the last one to the end of a run taken standing
//! (a drive's estimate past its last scan is not recorded, so it stops there). A tf2
//! lookup at any scan's stamp thus interpolates and never extrapolates. `/imu/data_raw`
//! holds the controller's own reads and, on the twin, samples at [`IMU_PERIOD`] through
//! the whole run from a noise stream of their own.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Duration;

use crawler_robot::description::JointType;
use crawler_robot::kinematics::{ArmJoints, RobotLinkPoses};
use crawler_robot::mapper::MappingMethod;
use crawler_robot::sensing::{RecordedScan, scan_points};
use crawler_robot::time::Timestamp;
use nalgebra::{Isometry3, UnitQuaternion};

use super::bag::{RosBag, Topic};
use super::msg_types::{
    CLOCK, IMU, JOINT_STATE, LASER_SCAN, ODOMETRY, POINT_CLOUD2, STRING, TF_MESSAGE,
};
use super::ros_msgs::{self, StampedTransform};
use crawler_twin::evaluation::MappingEvaluation;
use crawler_twin::experiment::{RunEnd, RunSink};
use crawler_twin::formats::ScanLine;
use crawler_twin::session::{Loaded, RobotEvent, RunObserver, RunStart};
use crawler_twin::{Error, Result};

/// Robot time between two true poses and two `/clock` messages: 25 Hz.
const TRUTH_PERIOD: Duration = Duration::from_millis(40);
/// Robot time between two steady samples of the robot's estimate on `/tf`: 25 Hz.
pub const ESTIMATE_PERIOD: Duration = Duration::from_millis(40);
/// Robot time between two accelerometer samples of the bag's own: 100 Hz.
pub const IMU_PERIOD: Duration = Duration::from_millis(10);

/// The robot's estimate at one time: base_link in odom and the arm's joint angles.
#[derive(Debug, Clone, Copy)]
struct Estimate {
    stamp: Timestamp,
    odom_from_base: Isometry3<f64>,
    joints: ArmJoints,
    /// Whether the robot stood still then (a scan without motion).
    still: bool,
}

impl Estimate {
    /// The estimate at `stamp`, linearly between `self` and the later `next`.
    fn toward(&self, next: &Self, stamp: Timestamp) -> Self {
        let span_s = next.stamp.as_secs_f64() - self.stamp.as_secs_f64();
        let t = if span_s > 0.0 {
            ((stamp.as_secs_f64() - self.stamp.as_secs_f64()) / span_s).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let (a, b) = (&self.odom_from_base, &next.odom_from_base);
        let translation = a.translation.vector.lerp(&b.translation.vector, t);
        let rotation = a
            .rotation
            .try_slerp(&b.rotation, t, 1e-9)
            .unwrap_or(b.rotation);
        let (ja, jb) = (self.joints.to_array(), next.joints.to_array());
        Self {
            stamp,
            odom_from_base: Isometry3::from_parts(translation.into(), rotation),
            joints: ArmJoints::from_array(std::array::from_fn(|i| ja[i] + (jb[i] - ja[i]) * t)),
            still: self.still && next.still,
        }
    }
}

/// The frames the bag names.
pub mod frames {
    /// The scene's frame.
    pub const WORLD: &str = "world";
    /// The robot's map: its start pose, gravity-aligned.
    pub const MAP: &str = "map";
    /// The odometry frame.
    pub const ODOM: &str = "odom";
    /// The body.
    pub const BASE_LINK: &str = "base_link";
    /// The scan frame.
    pub const LASER: &str = "laser";
    /// The accelerometer's frame.
    pub const IMU_LINK: &str = "imu_link";
    /// base_link where it truly is.
    pub const BASE_LINK_TRUTH: &str = "base_link_truth";
    /// The laser where it truly is.
    pub const LASER_TRUTH: &str = "laser_truth";
}

/// The topics the bag holds.
pub mod topics {
    /// Every scan as the device gave it (`sensor_msgs/LaserScan`).
    pub const SCAN: &str = "/scan";
    /// Every scan's points by eq. (1) in `map` (`sensor_msgs/PointCloud2`).
    pub const SCAN_CLOUD: &str = "/scan_cloud";
    /// The transforms that change.
    pub const TF: &str = "/tf";
    /// The transforms that never change.
    pub const TF_STATIC: &str = "/tf_static";
    /// The arm's joint angles as the robot knows them (`sensor_msgs/JointState`).
    pub const JOINT_STATES: &str = "/joint_states";
    /// The accelerometer (`sensor_msgs/Imu`, acceleration only).
    pub const IMU: &str = "/imu/data_raw";
    /// The robot's own pose estimate at each scan (`nav_msgs/Odometry`, `odom`).
    pub const ODOM: &str = "/odom";
    /// The true pose of base_link in `map` at each scan's estimate (`nav_msgs/Odometry`).
    pub const GROUND_TRUTH: &str = "/ground_truth/odometry";
    /// The URDF (`std_msgs/String`, latched).
    pub const ROBOT_DESCRIPTION: &str = "/robot_description";
    /// Simulated (or robot) time (`rosgraph_msgs/Clock`).
    pub const CLOCK: &str = "/clock";

    /// A mapping method's poses at each scan (`nav_msgs/Odometry`, `map`).
    pub fn mapping_odometry(method: &str) -> String {
        format!("/mapping/{method}/odometry")
    }

    /// A mapping method's whole map at the end (`sensor_msgs/PointCloud2`, latched).
    pub fn mapping_cloud(method: &str) -> String {
        format!("/mapping/{method}/cloud")
    }
}

const fn topic<'a>(name: &'a str, msg: &'static super::msg_types::MsgType) -> Topic<'a> {
    Topic {
        name,
        msg,
        latched: false,
    }
}

/// One URDF joint as a transform: parent and child link, and whether it moves.
#[derive(Debug, Clone)]
struct JointFrame {
    parent: String,
    child: String,
    moving: bool,
}

/// Writes a run into a ROS 2 MCAP file as the session reports it: the bag's sink.
#[derive(Debug)]
pub struct McapSink {
    bag: RosBag,
    urdf: String,
    links: RobotLinkPoses,
    joints: Vec<JointFrame>,
    /// The accelerometer's axes in imu_link (a calibration's correction, else identity).
    imu_link_from_sensor: UnitQuaternion<f64>,
    world_from_map: Isometry3<f64>,
    has_truth: bool,
    last_clock: Option<Timestamp>,
    /// Each scan's index, the time its pose holds and base_link in odom then.
    scan_poses: Vec<(u32, Timestamp, Isometry3<f64>)>,
    /// The estimate at the last scan.
    last_estimate: Option<Estimate>,
    /// The next time of the estimate's steady grid not yet written.
    next_grid: Timestamp,
    end: Timestamp,
}

impl McapSink {
    /// A bag at `path` of a run of `loaded`'s robot.
    pub fn create(path: &Path, loaded: &Loaded) -> Result<Self> {
        let description = &loaded.description;
        let base_from_imu = loaded.base_from_imu()?;
        let bag = RosBag::create(path)?;
        let base_from_imu_link = description
            .fixed_transform(frames::BASE_LINK, frames::IMU_LINK)
            .map_or_else(UnitQuaternion::identity, |pose| pose.rotation);
        let links = RobotLinkPoses::new(description, &loaded.arm);
        let known: Vec<String> = links
            .base_from_links(ArmJoints::default())
            .into_iter()
            .map(|(name, _)| name.to_owned())
            .collect();
        let joints = description
            .joints()
            .iter()
            .filter(|joint| known.contains(&joint.parent.link) && known.contains(&joint.child.link))
            .map(|joint| JointFrame {
                parent: joint.parent.link.clone(),
                child: joint.child.link.clone(),
                moving: joint.joint_type != JointType::Fixed,
            })
            .collect();
        Ok(Self {
            bag,
            urdf: description.urdf_text().to_owned(),
            links,
            joints,
            imu_link_from_sensor: base_from_imu_link.inverse() * base_from_imu,
            world_from_map: Isometry3::identity(),
            has_truth: false,
            last_clock: None,
            scan_poses: Vec::new(),
            last_estimate: None,
            next_grid: Timestamp::ZERO,
            end: Timestamp::ZERO,
        })
    }

    /// Writes what is known only at the end and closes the file: each scan's truth from
    /// `lines`, and a mapping run's per-method poses, maps and `map -> odom`.
    pub fn finish(
        mut self,
        lines: &[ScanLine],
        mapping: Option<&MappingEvaluation>,
        end: Timestamp,
    ) -> Result<()> {
        self.end = self.end.max(end);
        self.hold_estimate_to_end();
        // The clock runs to the end, when nothing else ticked it there (a replay).
        self.tick_clock(self.end);
        self.write_line_truth(lines);
        if let Some(evaluation) = mapping {
            self.write_mapping(evaluation);
        }
        self.bag.finish()
    }

    /// The transforms of every URDF joint between the links the robot places, at `joints`:
    /// the fixed ones (`moving` false) or the moving ones.
    fn joint_transforms(
        &self,
        stamp: Timestamp,
        joints: ArmJoints,
        moving: bool,
    ) -> Vec<StampedTransform> {
        let base_from: BTreeMap<&str, Isometry3<f64>> =
            self.links.base_from_links(joints).into_iter().collect();
        self.joints
            .iter()
            .filter(|joint| joint.moving == moving)
            .filter_map(|joint| {
                let parent = base_from.get(joint.parent.as_str())?;
                let child = base_from.get(joint.child.as_str())?;
                Some(StampedTransform {
                    stamp,
                    parent: joint.parent.clone(),
                    child: joint.child.clone(),
                    parent_from_child: parent.inverse() * child,
                })
            })
            .collect()
    }

    fn write_tf(&mut self, transforms: &[StampedTransform], stamp: Timestamp) {
        if !transforms.is_empty() {
            self.bag.write(
                topic(topics::TF, &TF_MESSAGE),
                stamp,
                &ros_msgs::tf_message(transforms),
            );
        }
    }

    /// The arm as the robot read it at `stamp`, on `/joint_states`.
    fn write_joint_state(&mut self, stamp: Timestamp, joints: ArmJoints) {
        self.bag.write(
            topic(topics::JOINT_STATES, &JOINT_STATE),
            stamp,
            &ros_msgs::joint_state(stamp, &ArmJoints::NAMES, &joints.to_array()),
        );
    }

    /// The estimate on `/tf`: `odom -> base_link` and the moving joints, at its stamp.
    fn write_estimate(&mut self, estimate: &Estimate) {
        let mut transforms = vec![StampedTransform {
            stamp: estimate.stamp,
            parent: frames::ODOM.to_owned(),
            child: frames::BASE_LINK.to_owned(),
            parent_from_child: estimate.odom_from_base,
        }];
        transforms.extend(self.joint_transforms(estimate.stamp, estimate.joints, true));
        self.write_tf(&transforms, estimate.stamp);
    }

    /// The steady grid's samples before `next`'s stamp: `next` held before the first
    /// scan, linear from the last scan's estimate after it.
    fn fill_grid_before(&mut self, next: &Estimate) {
        while self.next_grid < next.stamp {
            let sample = match &self.last_estimate {
                None => Estimate {
                    stamp: self.next_grid,
                    ..*next
                },
                Some(last) => last.toward(next, self.next_grid),
            };
            self.write_estimate(&sample);
            self.next_grid = self.next_grid + ESTIMATE_PERIOD;
        }
    }

    /// A standing run's last estimate held on the grid to the run's end.
    fn hold_estimate_to_end(&mut self) {
        let Some(last) = self.last_estimate.filter(|last| last.still) else {
            return;
        };
        while self.next_grid <= self.end {
            self.write_estimate(&Estimate {
                stamp: self.next_grid,
                ..last
            });
            self.next_grid = self.next_grid + ESTIMATE_PERIOD;
        }
    }

    /// `/clock` at `stamp`, at most every [`TRUTH_PERIOD`].
    fn tick_clock(&mut self, stamp: Timestamp) {
        self.end = self.end.max(stamp);
        let due = self
            .last_clock
            .is_none_or(|last| stamp.saturating_since(last) >= TRUTH_PERIOD);
        if due {
            self.bag
                .write(topic(topics::CLOCK, &CLOCK), stamp, &ros_msgs::clock(stamp));
            self.last_clock = Some(stamp);
        }
    }

    /// The truth at `stamp` as frames: base_link and the laser in the world.
    fn write_truth_frames(
        &mut self,
        stamp: Timestamp,
        world_from_base: &Isometry3<f64>,
        world_from_laser: Option<&Isometry3<f64>>,
    ) {
        let mut transforms = vec![StampedTransform {
            stamp,
            parent: frames::WORLD.to_owned(),
            child: frames::BASE_LINK_TRUTH.to_owned(),
            parent_from_child: *world_from_base,
        }];
        if let Some(world_from_laser) = world_from_laser {
            transforms.push(StampedTransform {
                stamp,
                parent: frames::WORLD.to_owned(),
                child: frames::LASER_TRUTH.to_owned(),
                parent_from_child: *world_from_laser,
            });
        }
        self.write_tf(&transforms, stamp);
    }

    /// Each scan's truth (the twin's, or a truth log's) as `/ground_truth/odometry`, at the
    /// stamps of the robot's estimates, so that trajectory tools pair them exactly; on a
    /// device run also as the truth's frames.
    fn write_line_truth(&mut self, lines: &[ScanLine]) {
        for line in lines {
            let Some(truth) = line.truth else { continue };
            let stamp = line.first_beam();
            let world_from_base = truth.world_from_base.to_isometry();
            if !self.has_truth {
                let world_from_laser = truth.world_from_laser.to_isometry();
                self.write_truth_frames(stamp, &world_from_base, Some(&world_from_laser));
            }
            let map_from_base = self.world_from_map.inverse() * world_from_base;
            self.bag.write(
                topic(topics::GROUND_TRUTH, &ODOMETRY),
                stamp,
                &ros_msgs::odometry(stamp, frames::MAP, frames::BASE_LINK_TRUTH, &map_from_base),
            );
        }
    }

    fn write_mapping(&mut self, evaluation: &MappingEvaluation) {
        for method_map in &evaluation.maps {
            let method = method_map.method.key();
            let name = topics::mapping_odometry(method);
            let odometry_topic = topic(&name, &ODOMETRY);
            for placed in &method_map.map.scans {
                let Some(&(_, stamp, odom_from_base)) = self
                    .scan_poses
                    .iter()
                    .find(|(index, ..)| *index == placed.index)
                else {
                    continue;
                };
                self.bag.write(
                    odometry_topic,
                    stamp,
                    &ros_msgs::odometry(
                        stamp,
                        frames::MAP,
                        frames::BASE_LINK,
                        &placed.map_from_base,
                    ),
                );
                if method_map.method == MappingMethod::IcpInterpolated {
                    let transform = StampedTransform {
                        stamp,
                        parent: frames::MAP.to_owned(),
                        child: frames::ODOM.to_owned(),
                        parent_from_child: placed.map_from_base * odom_from_base.inverse(),
                    };
                    self.write_tf(&[transform], stamp);
                }
            }
            let cloud_name = topics::mapping_cloud(method);
            let points = method_map.map.cloud.positions_m();
            self.bag.write(
                Topic {
                    name: &cloud_name,
                    msg: &POINT_CLOUD2,
                    latched: true,
                },
                self.end,
                &ros_msgs::point_cloud(self.end, frames::MAP, &points),
            );
        }
    }
}

impl RunObserver for McapSink {
    fn started(&mut self, start: &RunStart<'_>) {
        self.world_from_map = start.world_from_map;
        self.has_truth = start.has_truth;
        let stamp = Timestamp::ZERO;
        let mapping = start.scenario.mapping.is_some();
        self.bag.metadata(
            "crawler_twin",
            BTreeMap::from([
                ("scenario".to_owned(), start.scenario.name.clone()),
                (
                    "scenario_file".to_owned(),
                    start.scenario.source.display().to_string(),
                ),
                ("truth".to_owned(), start.has_truth.to_string()),
            ]),
        );
        self.bag.write(
            Topic {
                name: topics::ROBOT_DESCRIPTION,
                msg: &STRING,
                latched: true,
            },
            stamp,
            &ros_msgs::string(&self.urdf),
        );
        let mut statics = self.joint_transforms(stamp, ArmJoints::default(), false);
        statics.push(StampedTransform {
            stamp,
            parent: frames::WORLD.to_owned(),
            child: frames::MAP.to_owned(),
            parent_from_child: self.world_from_map,
        });
        if !mapping {
            // A standing run's map and odom frames coincide for good.
            statics.push(StampedTransform {
                stamp,
                parent: frames::MAP.to_owned(),
                child: frames::ODOM.to_owned(),
                parent_from_child: Isometry3::identity(),
            });
        }
        self.bag.write(
            Topic {
                name: topics::TF_STATIC,
                msg: &TF_MESSAGE,
                latched: true,
            },
            stamp,
            &ros_msgs::tf_message(&statics),
        );
        if mapping {
            // Until the first registration, odom is the map.
            let transform = StampedTransform {
                stamp,
                parent: frames::MAP.to_owned(),
                child: frames::ODOM.to_owned(),
                parent_from_child: Isometry3::identity(),
            };
            self.write_tf(&[transform], stamp);
        }
        self.tick_clock(stamp);
    }

    fn event(&mut self, at: Timestamp, event: &RobotEvent<'_>) {
        self.tick_clock(at);
        match *event {
            RobotEvent::JointAngles(angles) => self.write_joint_state(at, angles),
            RobotEvent::Acceleration(sample) => {
                let force = self.imu_link_from_sensor * sample.specific_force_mps2;
                self.bag.write(
                    topic(topics::IMU, &IMU),
                    sample.stamp,
                    &ros_msgs::accelerometer_imu(sample.stamp, frames::IMU_LINK, &force),
                );
            }
            RobotEvent::TruePose {
                world_from_links,
                world_from_base,
                ..
            } => {
                let world_from_laser = world_from_links
                    .iter()
                    .find(|(link, _)| link == frames::LASER)
                    .map(|(_, pose)| *pose);
                self.write_truth_frames(at, &world_from_base, world_from_laser.as_ref());
            }
            RobotEvent::TracksCommanded(_)
            | RobotEvent::TrackTravel(_)
            | RobotEvent::JointTargets(_) => {}
        }
    }

    fn scan(&mut self, scan: &RecordedScan) {
        let laser = &scan.scan;
        let stamp = scan.stamp();
        self.tick_clock(laser.time_of_step(laser.geometry.last_step));
        self.bag.write(
            topic(topics::SCAN, &LASER_SCAN),
            stamp,
            &ros_msgs::laser_scan(laser, frames::LASER),
        );
        let (points, _) = scan_points(scan, &scan.map_from_base);
        let positions: Vec<_> = points.iter().map(|p| p.position_m).collect();
        self.bag.write(
            topic(topics::SCAN_CLOUD, &POINT_CLOUD2),
            stamp,
            &ros_msgs::point_cloud(stamp, frames::MAP, &positions),
        );
        // In a standing run odom is the map; in a driving one it is where odometry began.
        // The joints eq. (1) used: measured, or the commanded ones of a robot without
        // servo feedback, whose JointState is known only this way.
        let estimate = Estimate {
            stamp,
            odom_from_base: scan.map_from_base,
            joints: scan.joints,
            still: scan.motion.is_still(),
        };
        self.scan_poses
            .push((scan.index, stamp, estimate.odom_from_base));
        self.fill_grid_before(&estimate);
        self.write_estimate(&estimate);
        if self.next_grid <= stamp {
            self.next_grid = self.next_grid + ESTIMATE_PERIOD;
        }
        self.last_estimate = Some(estimate);
        self.bag.write(
            topic(topics::ODOM, &ODOMETRY),
            stamp,
            &ros_msgs::odometry(
                stamp,
                frames::ODOM,
                frames::BASE_LINK,
                &estimate.odom_from_base,
            ),
        );
        self.write_joint_state(stamp, scan.joints);
    }

    fn pose_period(&self) -> Option<Duration> {
        Some(TRUTH_PERIOD)
    }

    fn imu_period(&self) -> Option<Duration> {
        Some(IMU_PERIOD)
    }
}

impl RunSink for McapSink {
    fn finish(self: Box<Self>, end: &RunEnd<'_>) -> Result<()> {
        (*self).finish(
            &end.record.lines,
            end.evaluation.as_mapping(),
            end.record.end,
        )
    }

    fn failed(self: Box<Self>, _error: &Error) {
        // What was streamed stays readable; the run's error is the one to report.
        let _ = self.bag.finish();
    }
}
