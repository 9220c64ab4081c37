//! The default layout: the 3D view of the world, opening on the experiment ([`Framing`]),
//! with the time series beside it and the report below them.

use super::rr::blueprint::components::{PanelState, PlayState};
use super::rr::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel,
    Spatial3DView, TextDocumentView, TimePanel, TimeSeriesView, Vertical,
};
use super::rr::log::LogMsg;
use super::rr::{self, EntityPath, RecordingStream, RecordingStreamResult, StoreKind};
use re_sdk_types::blueprint::archetypes::EyeControls3D;

use super::framing::Framing;
use super::open::APPLICATION_ID;
use super::results::REPORT_ENTITY;
use super::scene::WORLD;
use super::{Recording, SIM_TIME};

impl Recording {
    /// Sends the default layout, its 3D view opening as `framing` says; `mapping` (a run
    /// that drives, the only kind that commands the tracks) adds the track speeds, the ICP
    /// and the mapping-error plots.
    pub fn send_layout(&self, framing: &Framing, mapping: bool) {
        let Some(stream) = &self.stream else { return };
        self.framing.set(Some(*framing));
        let mut plots: Vec<ContainerLike> = Vec::new();
        if mapping {
            plots.push(
                TimeSeriesView::new("Track speeds (m/s)")
                    .with_origin("plots/tracks")
                    .into(),
            );
        }
        plots.extend::<[ContainerLike; 2]>([
            TimeSeriesView::new("Body tilt (deg)")
                .with_origin("plots/tilt")
                .into(),
            TimeSeriesView::new("Arm joints (deg)")
                .with_origin("plots/joints")
                .into(),
        ]);
        if mapping {
            plots.push(
                TimeSeriesView::new("ICP RMS (mm) and iterations")
                    .with_origin("plots/icp")
                    .into(),
            );
            plots.push(
                TimeSeriesView::new("Position error (mm)")
                    .with_origin("plots/mapping")
                    .into(),
            );
        }
        let world: ContainerLike = Spatial3DView::new("World").with_origin(WORLD).into();
        let world_view = match &world {
            ContainerLike::View(view) => view.blueprint_path(),
            _ => EntityPath::root(),
        };
        let left = Vertical::new([
            world,
            TextDocumentView::new("Report")
                .with_origin(REPORT_ENTITY)
                .into(),
        ])
        .with_row_shares([3.0, 1.0]);
        let root = Horizontal::new([left.into(), Vertical::new(plots).into()])
            .with_column_shares([3.0, 2.0]);
        // On sim_time, following the latest data: a file opens on the run's end (the whole
        // cloud, the results), a live run is followed as it goes.
        let time = TimePanel::new()
            .with_timeline(SIM_TIME)
            .with_play_state(PlayState::Following);
        // The side panels start collapsed, leaving the window to the views.
        let blueprint = Blueprint::new(root)
            .with_time_panel(time)
            .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
            .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed));
        let eye = EyeControls3D::new()
            .with_position(to_f32(&framing.eye_m))
            .with_look_target(to_f32(&framing.target_m))
            .with_eye_up([0.0, 0.0, 1.0]);
        if let Err(err) = send_with_view_property(stream, &blueprint, &world_view, &eye) {
            self.fail(format!("sending the layout: {err}"));
        }
    }
}

fn to_f32(point: &nalgebra::Point3<f64>) -> [f32; 3] {
    [point.x as f32, point.y as f32, point.z as f32]
}

/// Sends `blueprint` to `stream` with `eye` as the property of the view at `view_path`,
/// which rerun's Rust blueprint API cannot set (its Python one can): the blueprint is
/// built into memory, the property logged into the same blueprint store, and both sent
/// before the blueprint's activation.
fn send_with_view_property(
    stream: &RecordingStream,
    blueprint: &Blueprint,
    view_path: &EntityPath,
    eye: &EyeControls3D,
) -> RecordingStreamResult<()> {
    let (capture, storage) = rr::RecordingStreamBuilder::new(APPLICATION_ID).memory()?;
    blueprint.send(&capture, BlueprintActivation::default())?;
    let messages = storage.take();
    let blueprint_store = messages
        .iter()
        .map(LogMsg::store_id)
        .find(|store| store.kind() == StoreKind::Blueprint)
        .cloned();
    let Some(blueprint_store) = blueprint_store else {
        return Ok(());
    };
    let (property, property_storage) = rr::RecordingStreamBuilder::new(APPLICATION_ID)
        .recording_id(blueprint_store.recording_id().clone())
        .blueprint()
        .memory()?;
    property.set_time_sequence("blueprint", 0);
    property.log(format!("{view_path}/EyeControls3D"), eye)?;
    let property_messages: Vec<LogMsg> = property_storage
        .take()
        .into_iter()
        .filter(|msg| matches!(msg, LogMsg::ArrowMsg(..)) && *msg.store_id() == blueprint_store)
        .collect();
    let mut pending = Some(property_messages);
    for msg in messages {
        if *msg.store_id() != blueprint_store {
            continue;
        }
        if matches!(msg, LogMsg::BlueprintActivationCommand(_)) {
            for extra in pending.take().unwrap_or_default() {
                stream.record_msg(extra);
            }
        }
        stream.record_msg(msg);
    }
    for extra in pending.take().unwrap_or_default() {
        stream.record_msg(extra);
    }
    Ok(())
}
