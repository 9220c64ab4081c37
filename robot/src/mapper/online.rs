//! The incremental mapper: scans added one at a time, as the robot takes them, each placed
//! at once against the scans placed before it.

use nalgebra::{Isometry3, Matrix6, Point3};

use super::graph_window::{GraphWindow, NewScan};
use super::prior::planar_heading;
use super::registration::{ScanPrior, register};
use super::{MapperConfig, MappingMethod, ModelError, ModelUsed, ScanOutcome};
use crate::cloud::CloudPoint;
use crate::mapping::pose_block::inverse;
use crate::mapping::{Bracket, ModelScan, PlacedScan, choose_bracket, nearest_height};
use crate::sensing::RecordedScan;

/// One scan as placed.
#[derive(Debug, Clone, PartialEq)]
pub struct MappedScan {
    /// The scan's index in the run.
    pub index: u32,
    /// base_link in the map frame, as placed.
    pub map_from_base: Isometry3<f64>,
    /// The laser in the map frame, as placed.
    pub map_from_laser: Isometry3<f64>,
    /// How it was placed.
    pub outcome: ScanOutcome,
}

impl MappedScan {
    /// `scan`'s valid beams as map points at this placement (`scan` is the recorded scan
    /// this placement is of).
    pub fn points_of(&self, scan: &RecordedScan) -> Vec<CloudPoint> {
        scan.laser_points()
            .map(|(step, p)| CloudPoint::new(self.map_from_laser * p, scan.index, step))
            .collect()
    }
}

/// What [`Mapper::add_scan`] gives back: the placement and the scan's points in the map.
#[derive(Debug, Clone, PartialEq)]
pub struct AddedScan {
    /// Where the scan went and why.
    pub scan: MappedScan,
    /// Its valid beams as map points, at the placed pose.
    pub points: Vec<CloudPoint>,
    /// `icp_pose_graph` only: the earlier scans still in its window, as the new scan's ties
    /// moved them (a dropped registration shows in their outcome); their points move with
    /// them ([`MappedScan::points_of`]). Empty for the other methods.
    pub revised: Vec<MappedScan>,
}

/// Places scans one by one by one [`MappingMethod`].
///
/// The correction of the latest accepted registration is carried forward: each scan's
/// prior is its odometry pose moved by it, so odometry drift is corrected once and not
/// re-accumulated. A registration is accepted if it converged, its RMS is within
/// `max_rms_m`, enough of the scan matched, and it moves the prior by at most `max_jump_m`
/// and `max_jump_deg`; otherwise the scan keeps its prior and the outcome says why.
#[derive(Debug, Clone)]
pub struct Mapper {
    method: MappingMethod,
    config: MapperConfig,
    placed: Vec<PlacedScan>,
    /// The scan indices of `placed`, in order.
    indices: Vec<u32>,
    map_from_odometry: Isometry3<f64>,
    /// The odometry pose of the previous scan and the covariance of its placement (about
    /// its sensor, map axes): where the next prior starts.
    previous: Option<(Isometry3<f64>, Matrix6<f64>)>,
    /// `icp_pose_graph`'s sliding window.
    window: GraphWindow,
}

impl Mapper {
    /// An empty map placed by `method` with `config`.
    pub fn new(method: MappingMethod, config: MapperConfig) -> Self {
        Self {
            method,
            config,
            placed: Vec::new(),
            indices: Vec::new(),
            map_from_odometry: Isometry3::identity(),
            previous: None,
            window: GraphWindow::new(&config),
        }
    }

    /// The method.
    pub fn method(&self) -> MappingMethod {
        self.method
    }

    /// Scans kept as models so far (every scan with a finite pose).
    pub fn len(&self) -> usize {
        self.placed.len()
    }

    /// Whether no scan has been kept.
    pub fn is_empty(&self) -> bool {
        self.placed.is_empty()
    }

    /// Places `scan` (its `map_from_base` is the odometry pose) against the scans placed
    /// so far, and keeps it as a model for the next ones.
    pub fn add_scan(&mut self, scan: &RecordedScan) -> AddedScan {
        let prior_base = self.map_from_odometry * scan.map_from_base;
        let prior_laser = prior_base * scan.base_from_laser;
        let points_in_laser: Vec<(u16, Point3<f64>)> = scan.laser_points().collect();
        let height_m = prior_laser.translation.z;
        // The prior: the previous placement's uncertainty plus the odometry's since.
        let noise = &self.config.odometry_noise;
        let dof = self.config.icp.dof;
        let covariance = match &self.previous {
            Some((odometry, covariance)) => {
                covariance + noise.covariance_between(odometry, &scan.map_from_base, dof)
            }
            None => Matrix6::zeros(),
        };
        let prior = ScanPrior {
            sensor_m: Point3::from(prior_laser.translation.vector),
            heading: planar_heading(&prior_base),
            covariance: Some(covariance),
        };
        let finite = is_finite(&scan.map_from_base) && is_finite(&scan.base_from_laser);
        if self.method == MappingMethod::IcpPoseGraph && finite {
            return self.add_to_window(scan, prior_base, prior_laser, &prior);
        }
        let model = match self.method {
            MappingMethod::Odometry => Err(ScanOutcome::Odometry),
            // A scan without a finite pose is tied to nothing.
            MappingMethod::IcpPoseGraph => {
                Err(failed(no_scan_in_window(self.config.model_window_m)))
            }
            _ if self.placed.is_empty() => Err(ScanOutcome::FirstScan),
            MappingMethod::IcpNearest => self.nearest_model(height_m, &prior_base).map_err(failed),
            MappingMethod::IcpInterpolated => self
                .interpolated_model(height_m, &prior_base)
                .map_err(failed),
            MappingMethod::IcpLocalMap => self.local_map_model(&prior_base).map_err(failed),
        };
        let (outcome, correction, posterior) = match model {
            Err(outcome) => (outcome, Isometry3::identity(), covariance),
            Ok((model_used, model_points)) => {
                let source: Vec<Point3<f64>> = points_in_laser
                    .iter()
                    .map(|(_, p)| prior_laser * p)
                    .collect();
                match register(&source, &model_points, model_used, &prior, &self.config) {
                    Ok(accepted) => (
                        ScanOutcome::Registered(accepted.registration),
                        accepted.correction,
                        accepted.covariance.unwrap_or(covariance),
                    ),
                    Err(rejection) => (
                        ScanOutcome::Rejected { rejection },
                        Isometry3::identity(),
                        covariance,
                    ),
                }
            }
        };
        if is_finite(&scan.map_from_base) && posterior.iter().all(|c| c.is_finite()) {
            self.previous = Some((scan.map_from_base, posterior));
        }
        let map_from_base = correction * prior_base;
        let map_from_laser = correction * prior_laser;
        if matches!(outcome, ScanOutcome::Registered(_)) {
            self.map_from_odometry = map_from_base * scan.map_from_base.inverse();
        }
        let mapped = MappedScan {
            index: scan.index,
            map_from_base,
            map_from_laser,
            outcome,
        };
        self.keep_as_model(scan, &mapped, height_m);
        AddedScan {
            points: mapped.points_of(scan),
            scan: mapped,
            revised: Vec::new(),
        }
    }

    /// Keeps `scan` at `mapped` as a model for the next scans, at the sensor height of its
    /// prior. A scan whose pose is not finite cannot serve as one: keeping it would fail
    /// every later scan's model too.
    fn keep_as_model(&mut self, scan: &RecordedScan, mapped: &MappedScan, height_m: f64) {
        if is_finite(&mapped.map_from_base) && is_finite(&scan.base_from_laser) {
            self.placed.push(PlacedScan {
                world_from_base: mapped.map_from_base,
                base_from_laser: scan.base_from_laser,
                height_m,
                points_in_laser_m: scan.laser_points().map(|(_, p)| p).collect(),
            });
            self.indices.push(scan.index);
        }
    }

    /// `icp_pose_graph`: registers `scan` (at its prior, `prior_base` and `prior_laser`) against
    /// each of the latest earlier scans in the window, ties them in, solves the window and
    /// moves every scan in it to the solution.
    fn add_to_window(
        &mut self,
        scan: &RecordedScan,
        prior_base: Isometry3<f64>,
        prior_laser: Isometry3<f64>,
        prior: &ScanPrior,
    ) -> AddedScan {
        let candidates: Vec<usize> = self
            .candidates(&prior_base)
            .into_iter()
            .filter(|&i| self.window.contains(self.indices[i]))
            .collect();
        let take = self
            .config
            .pose_graph
            .registrations_per_scan
            .min(candidates.len());
        let source: Vec<Point3<f64>> = scan.laser_points().map(|(_, p)| prior_laser * p).collect();
        let mut registrations = Vec::new();
        let mut rejection = None;
        for &i in candidates[candidates.len() - take..].iter().rev() {
            let model_scan = self.indices[i];
            let model = self.placed[i].points_in_world_m();
            let used = ModelUsed::Nearest { scan: model_scan };
            match register(&source, &model, used, prior, &self.config) {
                Ok(accepted) => registrations.push((model_scan, accepted)),
                Err(err) => {
                    rejection.get_or_insert(err);
                }
            }
        }
        let failure = match rejection {
            _ if self.placed.is_empty() => ScanOutcome::FirstScan,
            Some(rejection) => ScanOutcome::Rejected { rejection },
            None => failed(no_scan_in_window(self.config.model_window_m)),
        };
        let new = NewScan {
            index: scan.index,
            odometry_base: scan.map_from_base,
            base_from_laser: scan.base_from_laser,
            prior_laser,
            prior_information: prior
                .covariance
                .and_then(|c| inverse(&c, self.config.icp.dof)),
            heading: prior.heading,
        };
        let (newest, revised) = self.window.add(new, registrations, failure, &self.config);
        for earlier in &revised {
            if let Some(i) = self.indices.iter().rposition(|&i| i == earlier.index) {
                self.placed[i].world_from_base = earlier.map_from_base;
            }
        }
        let covariance = self
            .window
            .newest_covariance(&self.config)
            .unwrap_or_else(Matrix6::zeros);
        self.previous = Some((scan.map_from_base, covariance));
        self.map_from_odometry = newest.map_from_base * scan.map_from_base.inverse();
        self.keep_as_model(scan, &newest, prior_laser.translation.z);
        AddedScan {
            points: newest.points_of(scan),
            scan: newest,
            revised,
        }
    }

    /// The placed scans that can serve as a model for a scan at `prior_base`: those whose
    /// base stood within [`MapperConfig::model_window_m`] of it, in order.
    fn candidates(&self, prior_base: &Isometry3<f64>) -> Vec<usize> {
        let here = prior_base.translation.vector.xy();
        let window_m = self.config.model_window_m;
        (0..self.placed.len())
            .filter(|&i| {
                (self.placed[i].world_from_base.translation.vector.xy() - here).norm() <= window_m
            })
            .collect()
    }

    /// The heights of `candidates`.
    fn heights(&self, candidates: &[usize]) -> Vec<f64> {
        candidates
            .iter()
            .map(|&i| self.placed[i].height_m)
            .collect()
    }

    /// The earlier scan nearest in height, as placed.
    fn nearest_model(
        &self,
        height_m: f64,
        prior_base: &Isometry3<f64>,
    ) -> Result<(ModelUsed, Vec<Point3<f64>>), ModelError> {
        let candidates = self.candidates(prior_base);
        match nearest_height(&self.heights(&candidates), height_m) {
            Ok(Some(nearest)) => {
                let nearest = candidates[nearest];
                Ok((
                    ModelUsed::Nearest {
                        scan: self.indices[nearest],
                    },
                    self.placed[nearest].points_in_world_m(),
                ))
            }
            Ok(None) => Err(no_scan_in_window(self.config.model_window_m)),
            Err(err) => Err(err.into()),
        }
    }

    /// The last [`MapperConfig::local_map_scans`] candidates together, as placed.
    fn local_map_model(
        &self,
        prior_base: &Isometry3<f64>,
    ) -> Result<(ModelUsed, Vec<Point3<f64>>), ModelError> {
        let candidates = self.candidates(prior_base);
        let take = self.config.local_map_scans.min(candidates.len());
        let chosen = &candidates[candidates.len() - take..];
        let (Some(&first), Some(&last)) = (chosen.first(), chosen.last()) else {
            return Err(no_scan_in_window(self.config.model_window_m));
        };
        let points = chosen
            .iter()
            .flat_map(|&i| self.placed[i].points_in_world_m())
            .collect();
        Ok((
            ModelUsed::LocalMap {
                first: self.indices[first],
                last: self.indices[last],
                scans: u32::try_from(take).unwrap_or(u32::MAX),
            },
            points,
        ))
    }

    /// The model of eq. 2-8 between the bracketing earlier scans, or the nearest-height one
    /// when none brackets the height.
    fn interpolated_model(
        &self,
        height_m: f64,
        prior_base: &Isometry3<f64>,
    ) -> Result<(ModelUsed, Vec<Point3<f64>>), ModelError> {
        let candidates = self.candidates(prior_base);
        match choose_bracket(&self.heights(&candidates), height_m) {
            Ok(Bracket::Interpolated { lower, upper, .. }) => {
                let (lower, upper) = (candidates[lower], candidates[upper]);
                let model = ModelScan::interpolate(
                    &self.placed[lower],
                    &self.placed[upper],
                    height_m,
                    self.config.interpolation,
                )
                .map_err(ModelError::from)?;
                Ok((
                    ModelUsed::Interpolated {
                        lower: self.indices[lower],
                        upper: self.indices[upper],
                        r: model.r,
                    },
                    model.points_in_world_m,
                ))
            }
            Ok(Bracket::NoBracket { nearest }) => {
                let nearest = candidates[nearest];
                Ok((
                    ModelUsed::NoBracket {
                        scan: self.indices[nearest],
                    },
                    self.placed[nearest].points_in_world_m(),
                ))
            }
            Ok(Bracket::Empty) => Err(no_scan_in_window(self.config.model_window_m)),
            Err(err) => Err(err.into()),
        }
    }
}

fn is_finite(pose: &Isometry3<f64>) -> bool {
    pose.translation.vector.iter().all(|c| c.is_finite())
        && pose.rotation.coords.iter().all(|c| c.is_finite())
}

/// No earlier scan stood within the window.
fn no_scan_in_window(window_m: f64) -> ModelError {
    ModelError::NoScanInWindow { window_m }
}

/// No model: the scan keeps its prior, and the outcome says why.
fn failed(error: ModelError) -> ScanOutcome {
    ScanOutcome::ModelFailed { error }
}
