//! `twin bench replay`: a run's commands played back open loop on the twin, timed. Another
//! engine given the same [`CommandSchedule`] steps the same robot through the same motion,
//! so their real-time factors and their convergence in the time step compare directly (the
//! MuJoCo anchor, `scripts/mujoco_anchor.py`, reads this bench's `--json`).

use std::path::PathBuf;
use std::time::Instant;

use crawler_robot::devices::{ScanGeometry, TrackSpeeds};
use crawler_robot::kinematics::ArmJoints;
use crawler_sim::{NoiseMode, SimBackend, SimWorld};
use serde::Serialize;

use super::schedule::{Command, CommandSchedule};
use super::{Stats, no_laser};
use crate::error::{Error, Result};
use crate::experiment::{Experiment, parse_setting};
use crate::progress::{Progress, Task};
use crate::session::Loaded;

/// Where the replayed commands come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ScheduleSource {
    /// Recorded first, from one run of the scenario's ideal twin
    /// ([`CommandSchedule::record`]).
    Record,
    /// Read from a file that `--schedule-out` wrote.
    File(PathBuf),
}

/// Whether the replay scans.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReplayScans {
    /// Physics only.
    None,
    /// One 682-beam scan each 100 ms sweep, as a URG-04LX scanning all the time gives:
    /// every beam cast from the laser's pose at the first step of the sweep, and each
    /// reading made by the reading model (no noise).
    EverySweep,
}

/// How a bench prints what it measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BenchOutput {
    /// A line for a reader.
    Text,
    /// One JSON object, for a script.
    Json,
}

/// What `twin bench replay` does.
#[derive(Debug, Clone)]
pub struct Replay {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Fields set in the replayed world, as `twin run --set` takes them
    /// (`physics.time_step_s=0.002`); the recorded run keeps the scenario's own.
    pub settings: Vec<String>,
    /// The commands to replay.
    pub schedule: ScheduleSource,
    /// Where to write the commands replayed, as JSON, if anywhere.
    pub schedule_out: Option<PathBuf>,
    /// Physics only, or scanning too.
    pub scans: ReplayScans,
    /// Number of timed replays; 0 for one untimed replay that measures the motion
    /// (contacts, the laser's track) instead.
    pub runs: usize,
    /// Text or JSON.
    pub output: BenchOutput,
}

/// What a replay measured (`--json`): the timed replays' cost, or with `--runs 0` the
/// motion of one untimed replay.
#[derive(Debug, Serialize)]
struct ReplayResult {
    scenario: String,
    time_step_s: f64,
    commands: usize,
    scans_per_run: u64,
    runs: usize,
    sim_s: f64,
    steps: u64,
    /// Wall time a step, us (timed replays only).
    step_us: Option<Stats>,
    /// Simulated over wall time (timed replays only).
    real_time_factor: Option<Stats>,
    /// base_link's position at the end, m.
    final_position_m: [f64; 3],
    /// base_link's yaw at the end, rad.
    final_yaw_rad: f64,
    /// The motion, from the untimed replay (`--runs 0` only).
    motion: Option<Trace>,
}

/// The motion of an untimed replay.
#[derive(Debug, Default, Serialize)]
struct Trace {
    /// Solver contact points a step, mean.
    contacts_per_step: f64,
    /// The most solver contact points of one step.
    contacts_max: usize,
    /// The laser's position at each of the recorded run's scans (its first beam), m:
    /// linear between the steps either side of the scan's time.
    laser_at_scans_m: Vec<[f64; 3]>,
    #[serde(skip)]
    contacts: usize,
}

/// The cost of one replay, and where it left the robot.
struct Timed {
    wall_s: f64,
    steps: u64,
    sim_s: f64,
    scans: u64,
    world_from_base: nalgebra::Isometry3<f64>,
}

/// Runs `twin bench replay`: the schedule recorded or read, written if asked, then
/// replayed once to measure the motion and `runs` times timed.
pub(super) fn replay(bench: &Replay, progress: &dyn Progress) -> Result<String> {
    let mut experiment = Experiment::load(&bench.scenario)?;
    let schedule = match &bench.schedule {
        ScheduleSource::Record => CommandSchedule::record(&experiment)?,
        ScheduleSource::File(path) => CommandSchedule::read(path)?,
    };
    if schedule.scenario != experiment.scenario().name {
        return Err(Error::setting(
            "--schedule",
            format!(
                "the schedule is of scenario '{}', not of {}'s '{}'",
                schedule.scenario,
                bench.scenario.display(),
                experiment.scenario().name
            ),
        ));
    }
    if let Some(path) = &bench.schedule_out {
        schedule.write(path)?;
    }
    for setting in &bench.settings {
        let (field, value) = parse_setting(setting)?;
        experiment = experiment.with_field(&field, value)?;
    }
    let loaded = experiment.loaded();
    let (last, step_us, rtf, motion) = if bench.runs == 0 {
        let mut trace = Trace::default();
        let last = replay_once(loaded, &schedule, bench.scans, Some(&mut trace))?;
        trace.contacts_per_step = trace.contacts as f64 / last.steps.max(1) as f64;
        (last, None, None, Some(trace))
    } else {
        let mut task = Task::start(progress, "bench replay", Some(bench.runs as u64), "runs");
        let mut step_us = Vec::with_capacity(bench.runs);
        let mut rtf = Vec::with_capacity(bench.runs);
        let mut last = None;
        for _ in 0..bench.runs {
            let timed = replay_once(loaded, &schedule, bench.scans, None)?;
            step_us.push(timed.wall_s * 1e6 / timed.steps.max(1) as f64);
            rtf.push(timed.sim_s / timed.wall_s);
            task.advance();
            last = Some(timed);
        }
        drop(task);
        let last = last.ok_or_else(|| Error::setting("--runs", "no replay ran"))?;
        (
            last,
            Some(Stats::of(&mut step_us)),
            Some(Stats::of(&mut rtf)),
            None,
        )
    };
    let (_, _, final_yaw_rad) = last.world_from_base.rotation.euler_angles();
    let result = ReplayResult {
        scenario: schedule.scenario.clone(),
        time_step_s: loaded.scenario.physics.time_step_s,
        commands: schedule.commands.len(),
        scans_per_run: last.scans,
        runs: bench.runs,
        sim_s: last.sim_s,
        steps: last.steps,
        step_us,
        real_time_factor: rtf,
        final_position_m: last.world_from_base.translation.vector.into(),
        final_yaw_rad,
        motion,
    };
    match bench.output {
        BenchOutput::Json => serde_json::to_string(&result)
            .map_err(|err| Error::format("the replay's result", format!("not written: {err}"))),
        BenchOutput::Text => Ok(result.line()),
    }
}

/// The twin the schedule is replayed on: `loaded`'s world with no errors drawn and no
/// noise, as the schedule was recorded (the ideal twin, seed 0).
fn robot_for(loaded: &Loaded) -> Result<SimBackend> {
    let world = SimWorld::new(&loaded.scenario, &loaded.description)?;
    Ok(SimBackend::new(
        world,
        &loaded.scenario,
        0,
        NoiseMode::None,
    )?)
}

/// One replay on a fresh twin, timed from the first step to the last.
fn replay_once(
    loaded: &Loaded,
    schedule: &CommandSchedule,
    scans: ReplayScans,
    trace: Option<&mut Trace>,
) -> Result<Timed> {
    let mut robot = robot_for(loaded)?;
    let start = Instant::now();
    let (steps, scans) = play(&mut robot, schedule, scans, trace)?;
    let wall_s = start.elapsed().as_secs_f64();
    Ok(Timed {
        wall_s,
        steps,
        sim_s: robot.world().time().as_secs_f64(),
        scans,
        world_from_base: robot.world().world_from_base(),
    })
}

/// Steps `robot` to the schedule's end, each command applied at the first step at or
/// after its time; the steps taken and the scans cast.
fn play(
    robot: &mut SimBackend,
    schedule: &CommandSchedule,
    scans: ReplayScans,
    mut trace: Option<&mut Trace>,
) -> Result<(u64, u64)> {
    let sweep_ns = u64::try_from(ScanGeometry::URG_04LX.scan_period.as_nanos()).unwrap_or(0);
    let mut commands = schedule.commands.iter().peekable();
    let mut scan_times = schedule.scans_ns.iter().copied().peekable();
    let mut next_sweep_ns = 0;
    let (mut steps, mut scans_cast) = (0, 0);
    loop {
        let now_ns = robot.world().time().as_nanos();
        if now_ns >= schedule.end_ns {
            break;
        }
        while let Some(timed) = commands.next_if(|timed| timed.at_ns <= now_ns) {
            let world = robot.world_mut();
            match timed.command {
                Command::TracksMps([left_mps, right_mps]) => world.set_track_speeds(TrackSpeeds {
                    left_mps,
                    right_mps,
                }),
                Command::JointsRad(rad) => world.set_joint_targets(ArmJoints::from_array(rad)),
            }
        }
        if scans == ReplayScans::EverySweep && now_ns >= next_sweep_ns {
            next_sweep_ns += sweep_ns;
            std::hint::black_box(robot.lrf().cast_scan_at(&world_from_laser(robot)?));
            scans_cast += 1;
        }
        let before = trace.is_some().then(|| laser_position(robot)).transpose()?;
        robot.world_mut().step()?;
        steps += 1;
        if let (Some(trace), Some(before)) = (trace.as_deref_mut(), before) {
            let contacts = robot.world().solver_contact_count();
            trace.contacts += contacts;
            trace.contacts_max = trace.contacts_max.max(contacts);
            let after_ns = robot.world().time().as_nanos();
            let after = laser_position(robot)?;
            while let Some(at_ns) = scan_times.next_if(|&at_ns| at_ns < after_ns) {
                let r = at_ns.saturating_sub(now_ns) as f64 / (after_ns - now_ns) as f64;
                trace
                    .laser_at_scans_m
                    .push((before + (after - before) * r).into());
            }
        }
    }
    Ok((steps, scans_cast))
}

/// The laser's pose in the world now.
fn world_from_laser(robot: &SimBackend) -> Result<nalgebra::Isometry3<f64>> {
    robot.world().world_from_link("laser").ok_or_else(no_laser)
}

/// The laser's position in the world now.
fn laser_position(robot: &SimBackend) -> Result<nalgebra::Vector3<f64>> {
    Ok(world_from_laser(robot)?.translation.vector)
}

impl ReplayResult {
    fn line(&self) -> String {
        let scans = if self.scans_per_run > 0 {
            format!(", {} scans", self.scans_per_run)
        } else {
            String::new()
        };
        let measured = match (&self.step_us, &self.real_time_factor, &self.motion) {
            (Some(step), Some(rtf), _) => format!(
                "step median {:.1} us (min {:.1}, max {:.1}) over {} runs; real-time factor \
                 median {:.1}x",
                step.median, step.min, step.max, self.runs, rtf.median
            ),
            (_, _, Some(motion)) => format!(
                "{:.1} contacts a step (at most {})",
                motion.contacts_per_step, motion.contacts_max
            ),
            _ => String::new(),
        };
        format!(
            "replay of the {} commands of '{}' ({:.1} s in {} steps of {} ms{scans}): {measured}; \
             base_link at the end ({:.4}, {:.4}) m, yaw {:.3} deg",
            self.commands,
            self.scenario,
            self.sim_s,
            self.steps,
            self.time_step_s * 1e3,
            self.final_position_m[0],
            self.final_position_m[1],
            self.final_yaw_rad.to_degrees(),
        )
    }
}

#[cfg(test)]
mod tests {
    use std::cell::RefCell;
    use std::rc::Rc;

    use crawler_robot::time::Timestamp;
    use nalgebra::Isometry3;

    use super::*;
    use crate::experiment::{RunEnd, RunSink};
    use crate::session::{RobotEvent, RunObserver};

    /// A true pose of base_link and its time, ns.
    type StampedPose = (u64, Isometry3<f64>);

    /// The last true pose of base_link a run reported.
    struct LastPose(Rc<RefCell<Option<StampedPose>>>);

    impl RunObserver for LastPose {
        fn event(&mut self, at: Timestamp, event: &RobotEvent<'_>) {
            if let RobotEvent::TruePose {
                world_from_base, ..
            } = event
            {
                *self.0.borrow_mut() = Some((at.as_nanos(), *world_from_base));
            }
        }

        fn pose_period(&self) -> Option<std::time::Duration> {
            Some(std::time::Duration::from_millis(40))
        }
    }

    impl RunSink for LastPose {
        fn finish(self: Box<Self>, _end: &RunEnd<'_>) -> Result<()> {
            Ok(())
        }
    }

    /// Open loop, the commands alone give the motion the controller's closed loop gave:
    /// the twin is deterministic, and reading its sensors moves nothing. So MuJoCo, given
    /// the same schedule, is set against the very motion of the twin's experiment.
    #[test]
    fn a_replay_of_a_runs_commands_retraces_the_run_bit_for_bit() {
        let corridor = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/corridor.toml");
        let experiment = Experiment::load(corridor)
            .and_then(|e| e.with_field("mapping.drive.distance_m", 0.6))
            .unwrap_or_else(|err| panic!("{err}"));
        let last = Rc::new(RefCell::new(None));
        let schedule =
            CommandSchedule::record_with(&experiment, vec![Box::new(LastPose(Rc::clone(&last)))])
                .unwrap_or_else(|err| panic!("{err}"));
        let (at_ns, recorded) = last.take().expect("the run reported its true pose");
        let tracks = schedule
            .commands
            .iter()
            .filter(|c| matches!(c.command, Command::TracksMps(_)))
            .count();
        println!(
            "{} commands ({tracks} of the tracks) over {} ns; the last true pose at {at_ns} ns: {:?}",
            schedule.commands.len(),
            schedule.end_ns,
            recorded.translation
        );
        assert!(tracks >= 2 && schedule.commands.len() > 20, "{schedule:?}");
        assert!(
            !schedule.scans_ns.is_empty() && schedule.scans_ns.is_sorted(),
            "{:?}",
            schedule.scans_ns
        );
        let to_last_pose = CommandSchedule {
            end_ns: at_ns,
            ..schedule
        };
        let loaded = experiment
            .with_profile(crawler_sim::profile::ProfileName::Ideal)
            .unwrap_or_else(|err| panic!("{err}"));
        let mut robot = robot_for(loaded.loaded()).unwrap_or_else(|err| panic!("{err}"));
        play(&mut robot, &to_last_pose, ReplayScans::None, None)
            .unwrap_or_else(|err| panic!("{err}"));
        let replayed = robot.world().world_from_base();
        assert_eq!(
            replayed, recorded,
            "replayed {replayed:?}, recorded {recorded:?}"
        );
    }
}
