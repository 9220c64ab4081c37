//! `twin compare` in the recording: the scene, then each rig's cloud and coverage, then the
//! comparison's table.

use crawler_sim::scenario::Scenario;
use crawler_twin::Result;
use crawler_twin::compare::{CompareObserver, Comparison, RigView};

use super::{RecordOptions, Recording};

/// Records a comparison: the recording's observer of `twin compare`.
#[derive(Debug)]
pub struct CompareRecording {
    recording: Option<Recording>,
    /// The recording's title, and its report's.
    title: String,
}

impl CompareRecording {
    /// Opens the recording `options` ask for (nothing, a file, a viewer) of a comparison
    /// in `scenario`'s scene, and logs the scene.
    pub fn open(options: &RecordOptions, scenario: &Scenario) -> Result<Self> {
        let title = format!("{} compare", scenario.name);
        let recording = Recording::open(options, &title)?;
        recording.log_scene(scenario);
        Ok(Self {
            recording: Some(recording),
            title,
        })
    }
}

impl CompareObserver for CompareRecording {
    fn rig(&mut self, view: &RigView<'_>) {
        if let Some(recording) = &self.recording {
            recording.log_rig(
                view.rig.name(),
                view.points,
                view.sensors,
                view.grids,
                view.on_faces,
            );
        }
    }

    fn finished(&mut self, comparison: &Comparison) -> Result<()> {
        let Some(recording) = self.recording.take() else {
            return Ok(());
        };
        recording.log_report_text(&self.title, &comparison.table());
        recording.finish()
    }
}
