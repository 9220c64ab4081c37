//! `twin compare` in the recording: the scene, then each rig's cloud and coverage, then the
//! comparison's table; laid out as a tab per rig beside a legend, the table below.

use crawler_sim::scenario::Scenario;
use crawler_twin::Result;
use crawler_twin::compare::{CompareObserver, Comparison, Rig, RigView};

use super::blueprint::LEGEND_ENTITY;
use super::{Framing, RecordOptions, Recording, rr};

/// What the colours of a comparison's views mean.
const LEGEND: &str = "\
**One tab per rig**: the scene with what that rig measured.

- **Cloud**: the rig's points, coloured by height, low blue to high red.
- **Green grid point**: a point of a judged face that the rig covered (a point it measured \
  on that face lies near).
- **Red grid point**: an exposed point of a judged face that it missed.
- **Red dots**: where the rig's sensor was at each scan.

The table below gives the coverage per face and of the whole region, the reference \
points, the density and the standoff.
";

/// Records a comparison: the recording's observer of `twin compare`.
#[derive(Debug)]
pub struct CompareRecording {
    recording: Option<Recording>,
    /// The recording's title, and its report's.
    title: String,
}

impl CompareRecording {
    /// Opens the recording `options` ask for (nothing, a file, a viewer) of a comparison
    /// of `rigs` in `scenario`'s scene, and logs the scene, the layout and its legend.
    pub fn open(options: &RecordOptions, scenario: &Scenario, rigs: &[Rig]) -> Result<Self> {
        let title = format!("{} compare", scenario.name);
        let recording = Recording::open(options, &title)?;
        let framing = Framing::of(scenario);
        recording.log_scene(scenario, &framing);
        let names: Vec<&str> = rigs.iter().map(|rig| rig.name()).collect();
        recording.send_compare_layout(&framing, &names);
        recording.log_static(LEGEND_ENTITY, &rr::TextDocument::from_markdown(LEGEND));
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
