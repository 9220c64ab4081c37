//! Reading rerun recordings back in the tests, with rerun's own decoder.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use re_log_encoding::DecoderApp;
use re_log_types::{LogMsg, StoreKind};

use super::root;

/// What a recording holds for one entity.
#[derive(Debug, Default)]
pub struct Entity {
    /// Rows logged on the timelines.
    pub rows: usize,
    /// Rows logged for all times.
    pub static_rows: usize,
    /// The timelines its rows are on.
    pub timelines: BTreeSet<String>,
    /// Instances in the last row of each component, by component identifier.
    pub last_instances: BTreeMap<String, usize>,
}

/// Decodes the recording at `path` (its data store; the layout is a separate store).
pub fn read_recording(path: &Path) -> (BTreeMap<String, Entity>, bool) {
    let file = std::fs::File::open(path).unwrap_or_else(|err| panic!("{}: {err}", path.display()));
    let mut entities: BTreeMap<String, Entity> = BTreeMap::new();
    let mut has_layout = false;
    for message in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let message = message.unwrap_or_else(|err| panic!("{}: {err}", path.display()));
        let LogMsg::ArrowMsg(store, arrow) = message else {
            continue;
        };
        if store.kind() == StoreKind::Blueprint {
            has_layout = true;
            continue;
        }
        let chunk = re_chunk::Chunk::from_arrow_msg(&arrow).expect("a chunk");
        let path = chunk.entity_path().to_string();
        let entity = entities
            .entry(path.trim_start_matches('/').to_owned())
            .or_default();
        if chunk.is_static() {
            entity.static_rows += chunk.num_rows();
        } else {
            entity.rows += chunk.num_rows();
            entity
                .timelines
                .extend(chunk.timelines().keys().map(ToString::to_string));
        }
        for descriptor in chunk.component_descriptors() {
            let component = descriptor.component;
            if let Some(last) = chunk.iter_component_offsets(component).last() {
                entity
                    .last_instances
                    .insert(component.to_string(), last.len);
            }
        }
    }
    (entities, has_layout)
}

pub fn entity<'a>(entities: &'a BTreeMap<String, Entity>, path: &str) -> &'a Entity {
    entities.get(path).unwrap_or_else(|| {
        panic!(
            "no entity {path} in the recording; it holds {:?}",
            entities.keys().collect::<Vec<_>>()
        )
    })
}

pub fn instances(entity: &Entity, component: &str) -> usize {
    entity
        .last_instances
        .get(component)
        .copied()
        .unwrap_or_else(|| panic!("no {component} in {:?}", entity.last_instances))
}

/// The link names of the crawler's URDF.
pub fn urdf_links() -> Vec<String> {
    let text = std::fs::read_to_string(root().join("urdf/crawler.urdf")).expect("urdf");
    text.split("<link name=\"")
        .skip(1)
        .filter_map(|rest| rest.split('"').next().map(str::to_owned))
        .collect()
}

/// The layout's 3D eye: (view path, position, look target), from the recording's
/// blueprint store; `None` if the layout sets none.
pub fn read_eye_controls(path: &Path) -> Option<(String, [f32; 3], [f32; 3])> {
    use re_sdk_types::components::Position3D;
    let file = std::fs::File::open(path).unwrap_or_else(|err| panic!("{}: {err}", path.display()));
    for message in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let message = message.unwrap_or_else(|err| panic!("{}: {err}", path.display()));
        let LogMsg::ArrowMsg(store, arrow) = message else {
            continue;
        };
        if store.kind() != StoreKind::Blueprint {
            continue;
        }
        let chunk = re_chunk::Chunk::from_arrow_msg(&arrow).expect("a chunk");
        let entity = chunk.entity_path().to_string();
        let Some(view) = entity.strip_suffix("/EyeControls3D") else {
            continue;
        };
        let first = |component: &'static str| -> [f32; 3] {
            chunk
                .iter_component::<Position3D>(component.into())
                .flat_map(|batch| batch.to_vec())
                .next()
                .unwrap_or_else(|| panic!("{entity}: no {component}"))
                .0
                .0
        };
        return Some((
            view.trim_start_matches('/').to_owned(),
            first("EyeControls3D:position"),
            first("EyeControls3D:look_target"),
        ));
    }
    None
}
