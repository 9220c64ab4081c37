//! A run seen through the recording: the scene and the robot's model first, then what the
//! controller commands and reads (track speeds, joint angles, the accelerometer's tilt) as
//! time series, every scan, and the robot drawn from its URDF (on the twin at its true
//! pose, on a device from its measured joint angles and its own estimate of where it
//! stands); at the end the results against the truth and the report.

use crawler_robot::devices::{TrackSpeeds, TrackTravel};
use crawler_robot::kinematics::{ArmJoints, RobotLinkPoses};
use crawler_robot::planner::{CoverageMap, TakenView};
use crawler_robot::sensing::RecordedScan;
use crawler_robot::time::Timestamp;
use nalgebra::{Isometry3, UnitQuaternion};

use super::{Framing, RecordOptions, Recording, ScanRecorder, colors};
use crawler_twin::evaluation::Evaluation;
use crawler_twin::experiment::{RunEnd, RunSink};
use crawler_twin::session::{Loaded, RobotEvent, RunKind, RunObserver, RunStart};
use crawler_twin::{Error, Result};

/// Robot time between two logged true poses: 25 Hz, smooth in the viewer and small.
const POSE_PERIOD: std::time::Duration = std::time::Duration::from_millis(40);

/// Records a run into a [`Recording`] as the session reports it: the recording's sink.
#[derive(Debug)]
pub struct RecordingSink {
    recording: Recording,
    /// The scenario's name, the report's title.
    title: String,
    /// What could not be drawn (a mesh), for the run's warnings.
    warnings: Vec<String>,
    base_from_imu: UnitQuaternion<f64>,
    links: RobotLinkPoses,
    scans: Option<ScanRecorder>,
    world_from_map: Isometry3<f64>,
    has_truth: bool,
    /// The robot's own latest estimate of base_link in the map (a device run).
    estimated_map_from_base: Isometry3<f64>,
    last_travel: Option<TrackTravel>,
    true_path: Vec<Isometry3<f64>>,
    /// The last scan's time, index and base_link in the map, where a planned view is drawn.
    last_scan: Option<(Timestamp, u32, Isometry3<f64>)>,
    /// The commands in force (they hold until the next), drawn as steps.
    commanded: Option<TrackSpeeds>,
    targets: Option<ArmJoints>,
}

impl RecordingSink {
    /// Opens the recording `options` ask for (nothing, a file, a viewer) for a run of
    /// `loaded`, and logs its scene, its robot's model and the viewer's layout.
    pub fn open(options: &RecordOptions, loaded: &Loaded) -> Result<Self> {
        let scenario = &loaded.scenario;
        let recording = Recording::open(options, &scenario.name)?;
        let framing = Framing::of(scenario);
        recording.log_scene(scenario, &framing);
        let warnings = recording.log_robot_model(&loaded.description);
        // A scenario with nothing to run fails the run before the layout is looked at.
        let kind = crawler_twin::session::run_kind(loaded).unwrap_or(RunKind::Sensing);
        recording.send_layout(
            &framing,
            kind,
            &super::urdf_visuals::link_entity(loaded.description.root_link()),
        );
        Ok(Self {
            recording,
            title: scenario.name.clone(),
            warnings,
            base_from_imu: loaded.base_from_imu()?,
            links: RobotLinkPoses::new(&loaded.description, &loaded.arm),
            scans: None,
            world_from_map: Isometry3::identity(),
            has_truth: false,
            estimated_map_from_base: Isometry3::identity(),
            last_travel: None,
            true_path: Vec::new(),
            last_scan: None,
            commanded: None,
            targets: None,
        })
    }

    /// Draws the robot at its measured `joints` and its estimated pose (a device run).
    fn log_estimated_links(&self, joints: ArmJoints) {
        let world_from_base = self.world_from_map * self.estimated_map_from_base;
        self.recording.log_link_poses(
            self.links
                .base_from_links(joints)
                .into_iter()
                .map(|(link, base_from_link)| (link, world_from_base * base_from_link)),
        );
    }

    fn log_travel(&mut self, travel: TrackTravel) {
        if let Some(last) = self.last_travel {
            let dt_s = travel.stamp.as_secs_f64() - last.stamp.as_secs_f64();
            if dt_s > 0.0 {
                self.recording.at_time(travel.stamp);
                self.recording.scalar(
                    "plots/tracks/measured_left_mps",
                    (travel.left_m - last.left_m) / dt_s,
                );
                self.recording.scalar(
                    "plots/tracks/measured_right_mps",
                    (travel.right_m - last.right_m) / dt_s,
                );
            }
        }
        self.last_travel = Some(travel);
    }
}

impl RunObserver for RecordingSink {
    fn started(&mut self, start: &RunStart<'_>) {
        self.world_from_map = start.world_from_map;
        self.has_truth = start.has_truth;
        self.scans = Some(ScanRecorder::new(
            &self.recording,
            start.scenario,
            start.world_from_map,
        ));
    }

    fn event(&mut self, at: Timestamp, event: &RobotEvent<'_>) {
        if !self.recording.is_enabled() {
            return;
        }
        let recording = &self.recording;
        match *event {
            RobotEvent::TracksCommanded(speeds) => {
                log_step(recording, &mut self.commanded, at, speeds, log_speeds);
            }
            RobotEvent::TrackTravel(travel) => self.log_travel(travel),
            RobotEvent::JointTargets(targets) => {
                log_step(recording, &mut self.targets, at, targets, log_targets);
            }
            RobotEvent::JointAngles(angles) => {
                recording.at_time(at);
                for (name, value) in ArmJoints::NAMES.iter().zip(angles.to_array()) {
                    recording.scalar(
                        format!("plots/joints/{name}/measured_deg"),
                        value.to_degrees(),
                    );
                }
                if !self.has_truth {
                    self.log_estimated_links(angles);
                }
            }
            RobotEvent::Acceleration(sample) => {
                let force = self.base_from_imu * sample.specific_force_mps2;
                recording.at_time(sample.stamp);
                recording.scalar(
                    "plots/tilt/accelerometer_roll_deg",
                    force.y.atan2(force.z).to_degrees(),
                );
                recording.scalar(
                    "plots/tilt/accelerometer_pitch_deg",
                    (-force.x).atan2(force.y.hypot(force.z)).to_degrees(),
                );
            }
            RobotEvent::TruePose {
                world_from_links,
                world_from_base,
                scan,
            } => {
                match scan {
                    Some(index) => recording.at_scan(at, index),
                    None => recording.at_time(at),
                }
                recording.log_link_poses(
                    world_from_links
                        .iter()
                        .map(|(link, pose)| (link.as_str(), *pose)),
                );
                let (roll, pitch, _) = world_from_base.rotation.euler_angles();
                recording.scalar("plots/tilt/true_roll_deg", roll.to_degrees());
                recording.scalar("plots/tilt/true_pitch_deg", pitch.to_degrees());
                self.true_path.push(world_from_base);
            }
        }
    }

    fn scan(&mut self, scan: &RecordedScan) {
        self.last_scan = Some((scan.stamp(), scan.index, scan.map_from_base));
        if let Some(scans) = &self.scans {
            scans.record(&self.recording, scan);
        }
        if !self.has_truth && self.recording.is_enabled() {
            self.estimated_map_from_base = scan.map_from_base;
            self.recording.at_scan(scan.stamp(), scan.index);
            self.log_estimated_links(scan.joints);
            let (roll, pitch, _) = scan.map_from_base.rotation.euler_angles();
            self.recording
                .scalar("plots/tilt/estimated_roll_deg", roll.to_degrees());
            self.recording
                .scalar("plots/tilt/estimated_pitch_deg", pitch.to_degrees());
        }
    }

    fn view(&mut self, view: &TakenView, map: &CoverageMap) {
        let Some((stamp, index, map_from_base)) = self.last_scan else {
            return;
        };
        self.recording.at_scan(stamp, index);
        self.recording
            .log_view(&self.world_from_map, &map_from_base, view, map);
    }

    fn pose_period(&self) -> Option<std::time::Duration> {
        self.recording.is_enabled().then_some(POSE_PERIOD)
    }
}

impl RunSink for RecordingSink {
    fn finish(self: Box<Self>, end: &RunEnd<'_>) -> Result<()> {
        let recording = &self.recording;
        // The commands in force drawn on to the run's end.
        recording.at_time(end.record.end);
        if let Some(speeds) = self.commanded {
            log_speeds(recording, speeds);
        }
        if let Some(targets) = self.targets {
            log_targets(recording, targets);
        }
        recording.log_trajectory("ground_truth", &self.true_path, colors::TRUTH);
        match end.evaluation {
            Evaluation::Mapping(mapping) => recording.log_mapping(mapping),
            Evaluation::Sensing(sensing) => {
                recording.log_references(end.record.end, &sensing.report.reference_points);
            }
        }
        recording.log_report_text(&self.title, &end.report.table());
        self.recording.finish()
    }

    fn failed(self: Box<Self>, error: &Error) {
        // The recording keeps what the run did, and says how it ended; the run's error is
        // the one to report, so the recording's own is dropped.
        self.recording
            .log_trajectory("ground_truth", &self.true_path, colors::TRUTH);
        self.recording
            .log_report_text(&self.title, &format!("the run failed: {error}\n"));
        let _ = self.recording.finish();
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
}

/// A command `value` given at `at`, logged by `log` when it differs from the one `held`
/// before: its series are drawn as steps, each value held until the next.
fn log_step<T: Copy + PartialEq>(
    recording: &Recording,
    held: &mut Option<T>,
    at: Timestamp,
    value: T,
    log: fn(&Recording, T),
) {
    if *held != Some(value) {
        recording.at_time(at);
        log(recording, value);
        *held = Some(value);
    }
}

/// The commanded belt speeds, at the recording's current time.
fn log_speeds(recording: &Recording, speeds: TrackSpeeds) {
    recording.scalar("plots/tracks/commanded_left_mps", speeds.left_mps);
    recording.scalar("plots/tracks/commanded_right_mps", speeds.right_mps);
}

/// The arm's joint targets, deg, at the recording's current time.
fn log_targets(recording: &Recording, targets: ArmJoints) {
    for (name, value) in ArmJoints::NAMES.iter().zip(targets.to_array()) {
        recording.scalar(
            format!("plots/joints/{name}/target_deg"),
            value.to_degrees(),
        );
    }
}
