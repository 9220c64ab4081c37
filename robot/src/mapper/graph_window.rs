//! `icp_pose_graph`'s window: the latest scans as the nodes of a [`PoseGraph`], each with
//! its odometry pose and its record, so that a solve revises their placements and a
//! dropped registration their outcomes.

use nalgebra::{Isometry3, Matrix6, Vector3};

use super::pose_graph::{PoseGraph, Tie, TieKind, Travel, moved_about_sensor};
use super::registration::Accepted;
use super::{
    MappedScan, MapperConfig, ModelUsed, Registration, Rejection, ScanOutcome, SceneShare,
};
use crate::mapping::pose_block::inverse;

/// A scan in the window.
#[derive(Debug, Clone)]
struct WindowScan {
    /// Its placement and outcome as they stand.
    mapped: MappedScan,
    /// Its odometry pose: base_link in the odometry's map.
    odometry_base: Isometry3<f64>,
    /// The laser on the robot.
    base_from_laser: Isometry3<f64>,
}

/// The new scan as the window receives it.
#[derive(Debug, Clone, Copy)]
pub(super) struct NewScan {
    /// Its index in the run.
    pub(super) index: u32,
    /// Its odometry pose: base_link in the odometry's map.
    pub(super) odometry_base: Isometry3<f64>,
    /// The laser on the robot.
    pub(super) base_from_laser: Isometry3<f64>,
    /// The laser in the map at the prior.
    pub(super) prior_laser: Isometry3<f64>,
    /// The prior's information (about the sensor, map axes), for the scene's share.
    pub(super) prior_information: Option<Matrix6<f64>>,
    /// The robot's heading at the prior (unit, map x-y plane).
    pub(super) heading: Vector3<f64>,
}

/// The sliding window of `icp_pose_graph`.
#[derive(Debug, Clone)]
pub(super) struct GraphWindow {
    graph: PoseGraph,
    scans: Vec<WindowScan>,
}

impl GraphWindow {
    /// An empty window by `config`.
    pub(super) fn new(config: &MapperConfig) -> Self {
        Self {
            graph: PoseGraph::new(config.pose_graph.travel_angle_deg.to_radians()),
            scans: Vec::new(),
        }
    }

    /// Whether scan `index` is in the window (and so can be tied to).
    pub(super) fn contains(&self, index: u32) -> bool {
        self.graph.pose(index).is_some()
    }

    /// The newest scan's covariance relative to the window's fixed oldest one.
    pub(super) fn newest_covariance(&self, config: &MapperConfig) -> Option<Matrix6<f64>> {
        self.graph.newest_covariance(config.icp.dof)
    }

    /// Adds `new` with its accepted registrations onto earlier scans in the window (`model
    /// scan, registration`) and solves the window; with none, `failure` is its outcome.
    /// Gives back the new scan and the earlier ones in the window as they now stand.
    pub(super) fn add(
        &mut self,
        new: NewScan,
        registrations: Vec<(u32, Accepted)>,
        failure: ScanOutcome,
        config: &MapperConfig,
    ) -> (MappedScan, Vec<MappedScan>) {
        let dof = config.icp.dof;
        let outcome = match summary(&registrations, &new) {
            Some(registration) => ScanOutcome::Registered(registration),
            None => failure,
        };
        self.graph.push_node(new.index, new.prior_laser);
        if self.scans.is_empty() && matches!(outcome, ScanOutcome::FirstScan) {
            self.graph.anchor_first(new.prior_laser);
        }
        if let Some(previous) = self.scans.last() {
            let covariance = config.odometry_noise.covariance_between(
                &previous.odometry_base,
                &new.odometry_base,
                dof,
            );
            let travel = Travel {
                base_from_to: previous.odometry_base.inverse() * new.odometry_base,
                from_laser: previous.base_from_laser,
                to_laser: new.base_from_laser,
            };
            if let Some(information) = inverse(&covariance, dof) {
                self.graph.add_tie(Tie {
                    from: previous.mapped.index,
                    to: new.index,
                    from_to: travel.sensor_from_to(),
                    information,
                    kind: TieKind::Odometry,
                    travel: Some(travel),
                });
            }
        }
        for (model_scan, accepted) in &registrations {
            let Some(model_laser) = self.graph.pose(*model_scan) else {
                continue;
            };
            let scene = accepted.scene;
            let seen = moved_about_sensor(&new.prior_laser, &scene.moved);
            self.graph.add_tie(Tie {
                from: *model_scan,
                to: new.index,
                from_to: model_laser.inverse() * seen,
                information: scene.information,
                kind: TieKind::Registration,
                travel: None,
            });
        }
        let at_prior = MappedScan {
            index: new.index,
            map_from_base: new.prior_laser * new.base_from_laser.inverse(),
            map_from_laser: new.prior_laser,
            outcome,
        };
        self.scans.push(WindowScan {
            mapped: at_prior.clone(),
            odometry_base: new.odometry_base,
            base_from_laser: new.base_from_laser,
        });
        self.graph.keep_latest(config.pose_graph.window_scans);
        let kept = self.graph.nodes().len();
        let excess = self.scans.len().saturating_sub(kept);
        self.scans.drain(..excess);
        self.solve_dropping_contradicted(config);
        self.place(&new);
        let mut placed: Vec<MappedScan> = self.scans.iter().map(|s| s.mapped.clone()).collect();
        // The new scan is the newest node, which the window always keeps.
        let newest = placed.pop().unwrap_or(at_prior);
        (newest, placed)
    }

    /// Solves the window, dropping the registrations it contradicts, and records each drop
    /// on its scan.
    fn solve_dropping_contradicted(&mut self, config: &MapperConfig) {
        let max_chi2 = config.pose_graph.max_tie_chi2;
        for (tie, chi2) in self.graph.solve_dropping(config.icp.dof, max_chi2) {
            self.mark_dropped(tie.to, chi2, max_chi2);
        }
    }

    /// Records on scan `index` that one of its registrations was dropped.
    fn mark_dropped(&mut self, index: u32, chi2: f64, max_chi2: f64) {
        let Some(scan) = self.scans.iter_mut().find(|s| s.mapped.index == index) else {
            return;
        };
        let ScanOutcome::Registered(registration) = &mut scan.mapped.outcome else {
            return;
        };
        let ModelUsed::PoseGraph { ties, dropped, .. } = &mut registration.model else {
            return;
        };
        *ties = ties.saturating_sub(1);
        *dropped += 1;
        if *ties == 0 {
            let dropped = *dropped;
            scan.mapped.outcome = ScanOutcome::Rejected {
                rejection: Rejection::ContradictedByLaterScans {
                    chi2,
                    max_chi2,
                    dropped,
                },
            };
        }
    }

    /// Every scan's placement from the solved window; the new scan's registration record
    /// gets the correction the window applied to its prior.
    fn place(&mut self, new: &NewScan) {
        for scan in &mut self.scans {
            let Some(map_from_laser) = self.graph.pose(scan.mapped.index) else {
                continue;
            };
            scan.mapped.map_from_laser = map_from_laser;
            scan.mapped.map_from_base = map_from_laser * scan.base_from_laser.inverse();
        }
        let Some(newest) = self.scans.last_mut() else {
            return;
        };
        if let ScanOutcome::Registered(registration) = &mut newest.mapped.outcome {
            let placed = newest.mapped.map_from_laser;
            registration.correction_m =
                (placed.translation.vector - new.prior_laser.translation.vector).norm();
            registration.correction_deg = placed
                .rotation
                .angle_to(&new.prior_laser.rotation)
                .to_degrees();
            registration.travel_angle_deg = Some(self.graph.travel_angle_rad().to_degrees());
        }
    }
}

/// The record of a scan's registrations together: the model scans' span and count, the
/// ICP figures summed (iterations) or averaged (RMS, inliers), the largest prior chi2, and
/// the scene's share of all of them against the prior. `None` without one.
fn summary(registrations: &[(u32, Accepted)], new: &NewScan) -> Option<Registration> {
    let first = registrations.iter().map(|(j, _)| *j).min()?;
    let last = registrations.iter().map(|(j, _)| *j).max()?;
    let count = registrations.len() as f64;
    let records = || registrations.iter().map(|(_, a)| &a.registration);
    let scene: Matrix6<f64> = registrations.iter().map(|(_, a)| a.scene.information).sum();
    Some(Registration {
        model: ModelUsed::PoseGraph {
            first,
            last,
            ties: u32::try_from(registrations.len()).unwrap_or(u32::MAX),
            dropped: 0,
        },
        iterations: records().map(|r| r.iterations).sum(),
        rms_m: records().map(|r| r.rms_m).sum::<f64>() / count,
        inlier_ratio: records().map(|r| r.inlier_ratio).sum::<f64>() / count,
        correction_m: 0.0,
        correction_deg: 0.0,
        prior_chi2: records().filter_map(|r| r.prior_chi2).reduce(f64::max),
        scene_share: new
            .prior_information
            .map(|prior| SceneShare::of(&scene, &prior, &new.heading)),
        travel_angle_deg: None,
    })
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point3, Vector6};

    use super::*;
    use crate::mapper::ModelError;
    use crate::mapper::registration::SceneMeasurement;

    fn scan(index: u32, x_m: f64) -> NewScan {
        let pose = Isometry3::translation(x_m, 0.0, 0.3);
        NewScan {
            index,
            odometry_base: pose,
            base_from_laser: Isometry3::identity(),
            prior_laser: pose,
            prior_information: None,
            heading: Vector3::x(),
        }
    }

    /// A registration that puts the scan `across_m` sideways of where the odometry does,
    /// with the information of a wall on each side (1 mm across, 0.05 deg).
    fn registration_across(model_scan: u32, across_m: f64) -> (u32, Accepted) {
        let information = Matrix6::from_diagonal(&Vector6::new(
            0.0,
            1e6,
            0.0,
            0.0,
            0.0,
            1.0 / 0.05f64.to_radians().powi(2),
        ));
        let record = Registration {
            model: ModelUsed::Nearest { scan: model_scan },
            iterations: 5,
            rms_m: 0.005,
            inlier_ratio: 0.9,
            correction_m: across_m,
            correction_deg: 0.0,
            prior_chi2: Some(1.0),
            scene_share: None,
            travel_angle_deg: None,
        };
        let accepted = Accepted {
            registration: record,
            correction: Isometry3::translation(0.0, across_m, 0.0),
            covariance: None,
            scene: SceneMeasurement {
                moved: Vector6::new(0.0, across_m, 0.0, 0.0, 0.0, 0.0),
                information,
            },
        };
        (model_scan, accepted)
    }

    /// After three scans 0.4 m apart that the registrations and the odometry agree on, a
    /// scan whose only registration puts it 10 cm sideways of the straight step the
    /// odometry holds to 2 mm: the window cannot place it there, drops the registration,
    /// and the scan's outcome says why, with the residual, keeping the scan where the odometry
    /// put it; 1 mm sideways is kept as a tie.
    #[test]
    fn a_scan_whose_every_registration_the_window_contradicts_is_rejected_with_its_residual() {
        let config = MapperConfig::default();
        let failure = || ScanOutcome::ModelFailed {
            error: ModelError::NoScanInWindow { window_m: 2.0 },
        };
        for (across_m, contradicted) in [(0.1, true), (0.001, false)] {
            let mut window = GraphWindow::new(&config);
            let (first, _) = window.add(scan(0, 0.0), Vec::new(), ScanOutcome::FirstScan, &config);
            assert_eq!(first.outcome, ScanOutcome::FirstScan);
            for i in 1..3u32 {
                let agreed = vec![registration_across(i - 1, 0.0)];
                window.add(scan(i, 0.4 * f64::from(i)), agreed, failure(), &config);
            }
            let (last, earlier) = window.add(
                scan(3, 1.2),
                vec![registration_across(2, across_m)],
                failure(),
                &config,
            );
            assert_eq!(earlier.len(), 3, "the earlier scans are in the window");
            let sideways_m = (last.map_from_laser * Point3::origin()).y;
            println!(
                "{across_m} m registered: {:?}, placed {sideways_m} m sideways",
                last.outcome
            );
            match (&last.outcome, contradicted) {
                (
                    ScanOutcome::Rejected {
                        rejection:
                            Rejection::ContradictedByLaterScans {
                                chi2,
                                max_chi2,
                                dropped: 1,
                            },
                    },
                    true,
                ) => {
                    assert!(chi2 > max_chi2, "chi2 {chi2}");
                    assert!(
                        sideways_m.abs() < 1e-3,
                        "kept where the odometry put it: {sideways_m} m"
                    );
                }
                (ScanOutcome::Registered(registration), false) => {
                    assert!(matches!(
                        registration.model,
                        ModelUsed::PoseGraph {
                            ties: 1,
                            dropped: 0,
                            ..
                        }
                    ));
                }
                (outcome, _) => panic!("{across_m} m: {outcome:?}"),
            }
        }
    }
}
