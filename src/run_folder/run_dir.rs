//! A run's output folder: the report, the cloud and, for a mapping run, each method's
//! trajectory.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crawler_robot::cloud::{PointCloud, write_ply};
use crawler_robot::mapper::MappingMethod;
use crawler_robot::time::Timestamp;
use nalgebra::Isometry3;

use crate::error::{Error, Result};
use crate::evaluation::{Evaluation, MappingEvaluation, SensingEvaluation};
use crate::experiment::{RunEnd, RunSink};
use crate::formats::{RunReport, write_tum};
use crate::session::RunObserver;

/// A run's output folder; as a sink it writes the report, the cloud and the trajectories
/// once the run is evaluated.
#[derive(Debug, Clone)]
pub struct RunDir {
    path: PathBuf,
}

impl RunDir {
    /// The folder `path`, created if missing.
    pub fn create(path: &Path) -> Result<Self> {
        std::fs::create_dir_all(path).map_err(Error::io("creating", path))?;
        Ok(Self {
            path: path.to_owned(),
        })
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `name` in the folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// Writes what `evaluation` measured: the report, the cloud and, for a mapping run, the
    /// trajectories.
    pub fn write(&self, evaluation: &Evaluation) -> Result<()> {
        match evaluation {
            Evaluation::Sensing(sensing) => self.write_sensing(sensing),
            Evaluation::Mapping(mapping) => self.write_mapping(mapping),
        }
    }

    /// Writes `report.json` and `cloud.ply` of a sensing run.
    pub fn write_sensing(&self, evaluation: &SensingEvaluation) -> Result<()> {
        RunReport::Sensing(Box::new(evaluation.report.clone())).write(&self.file("report.json"))?;
        self.write_cloud(&evaluation.cloud)
    }

    /// Writes `report.json`, `cloud.ply` (the paper's method's map) and
    /// `trajectory_{ground_truth,<method>}.tum` of a mapping run (the ground truth's where
    /// it is known).
    pub fn write_mapping(&self, evaluation: &MappingEvaluation) -> Result<()> {
        if let Some(truth) = &evaluation.true_map_from_base {
            self.write_trajectory("ground_truth", &evaluation.stamps, truth)?;
        }
        for method in &evaluation.maps {
            let poses: Vec<Isometry3<f64>> =
                method.map.scans.iter().map(|s| s.map_from_base).collect();
            self.write_trajectory(method.method.key(), &evaluation.stamps, &poses)?;
            if method.method == MappingMethod::IcpInterpolated {
                self.write_cloud(&method.map.cloud)?;
            }
        }
        RunReport::Mapping(Box::new(evaluation.report.clone())).write(&self.file("report.json"))
    }

    fn write_cloud(&self, cloud: &PointCloud) -> Result<()> {
        let path = self.file("cloud.ply");
        let file = File::create(&path).map_err(Error::io("creating", &path))?;
        write_ply(cloud, BufWriter::new(file)).map_err(Error::io("writing", &path))
    }

    fn write_trajectory(
        &self,
        name: &str,
        stamps: &[Timestamp],
        poses: &[Isometry3<f64>],
    ) -> Result<()> {
        let path = self.file(&format!("trajectory_{name}.tum"));
        let file = File::create(&path).map_err(Error::io("creating", &path))?;
        let timed: Vec<(Timestamp, Isometry3<f64>)> =
            stamps.iter().copied().zip(poses.iter().copied()).collect();
        write_tum(BufWriter::new(file), &timed).map_err(Error::io("writing", &path))
    }
}

/// The folder sees nothing of the run as it goes.
impl RunObserver for RunDir {}

impl RunSink for RunDir {
    fn finish(self: Box<Self>, end: &RunEnd<'_>) -> Result<()> {
        self.write(end.evaluation)
    }
}
