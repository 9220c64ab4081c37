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

/// Every chunk of the recording at `path` with the store it belongs to (the data's, or a
/// layout's), in the file's order.
fn chunks(path: &Path) -> impl Iterator<Item = (re_log_types::StoreId, re_chunk::Chunk)> {
    let file = std::fs::File::open(path).unwrap_or_else(|err| panic!("{}: {err}", path.display()));
    let name = path.display().to_string();
    DecoderApp::decode_lazy(std::io::BufReader::new(file)).filter_map(move |message| {
        let message = message.unwrap_or_else(|err| panic!("{name}: {err}"));
        let LogMsg::ArrowMsg(store, arrow) = message else {
            return None;
        };
        Some((
            store,
            re_chunk::Chunk::from_arrow_msg(&arrow).expect("a chunk"),
        ))
    })
}

/// Every value of `component` (e.g. `"Scalars:scalars"`) that `chunk` holds, in order.
fn values<C: re_sdk_types::Component>(chunk: &re_chunk::Chunk, component: &'static str) -> Vec<C> {
    chunk
        .iter_component::<C>(component.into())
        .flat_map(|batch| batch.to_vec())
        .collect()
}

/// Decodes the recording at `path` (its data store; the layout is a separate store).
pub fn read_recording(path: &Path) -> (BTreeMap<String, Entity>, bool) {
    let mut entities: BTreeMap<String, Entity> = BTreeMap::new();
    let mut has_layout = false;
    for (store, chunk) in chunks(path) {
        if store.kind() == StoreKind::Blueprint {
            has_layout = true;
            continue;
        }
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

/// The 3D eye of the last layout's view named `view_name`: (view path, position, look
/// target); `None` if it sets none.
pub fn read_eye_controls(path: &Path, view_name: &str) -> Option<(String, [f32; 3], [f32; 3])> {
    use re_sdk_types::components::Position3D;
    let (wanted, _) = read_layout(path)
        .into_iter()
        .find(|(_, view)| view.name == view_name)?;
    let mut eye = None;
    for (store, chunk) in chunks(path) {
        if store.kind() != StoreKind::Blueprint {
            continue;
        }
        let entity = chunk.entity_path().to_string();
        if entity.trim_start_matches('/') != format!("{wanted}/EyeControls3D") {
            continue;
        }
        let first = |component: &'static str| -> [f32; 3] {
            values::<Position3D>(&chunk, component)
                .first()
                .unwrap_or_else(|| panic!("{entity}: no {component}"))
                .0
                .0
        };
        eye = Some((
            wanted.clone(),
            first("EyeControls3D:position"),
            first("EyeControls3D:look_target"),
        ));
    }
    eye
}

/// A view of a recording's layout.
#[derive(Debug, Default, Clone)]
pub struct LayoutView {
    /// Its kind (`3D`, `TimeSeries`, `TextDocument`...).
    pub class: String,
    /// Its title.
    pub name: String,
    /// Its origin entity.
    pub origin: String,
    /// The entity queries it shows (none set: all under its origin).
    pub contents: Vec<String>,
    /// Its value axis, for a plot that sets one.
    pub scalar_range: Option<[f64; 2]>,
    /// The archetypes of the properties it sets (`EyeControls3D`, `PlotLegend`...).
    pub properties: BTreeSet<String>,
}

/// The views of the last layout the recording at `path` sends (the one the viewer shows
/// when it has read the file), by their blueprint path.
pub fn read_layout(path: &Path) -> BTreeMap<String, LayoutView> {
    use re_sdk_types::blueprint::components::{QueryExpression, ViewClass, ViewOrigin};
    use re_sdk_types::components::{Name, Range1D};
    let mut layouts: Vec<(re_log_types::StoreId, BTreeMap<String, LayoutView>)> = Vec::new();
    for (store, chunk) in chunks(path) {
        if store.kind() != StoreKind::Blueprint {
            continue;
        }
        if layouts.last().is_none_or(|(last, _)| *last != store) {
            layouts.push((store.clone(), BTreeMap::new()));
        }
        let views = &mut layouts.last_mut().expect("a layout").1;
        let entity = chunk.entity_path().to_string();
        let entity = entity.trim_start_matches('/');
        let Some(rest) = entity.strip_prefix("view/") else {
            continue;
        };
        let (id, property) = rest.split_once('/').unwrap_or((rest, ""));
        let view = views.entry(format!("view/{id}")).or_default();
        match property {
            "" => {
                view.class = values::<ViewClass>(&chunk, "ViewBlueprint:class_identifier")
                    .first()
                    .map(|class| class.0.as_str().to_owned())
                    .unwrap_or_default();
                view.name = values::<Name>(&chunk, "ViewBlueprint:display_name")
                    .first()
                    .map(|name| name.0.as_str().to_owned())
                    .unwrap_or_default();
                view.origin = values::<ViewOrigin>(&chunk, "ViewBlueprint:space_origin")
                    .first()
                    .map(|origin| origin.0.0.as_str().trim_start_matches('/').to_owned())
                    .unwrap_or_default();
            }
            "ViewContents" => {
                view.contents = values::<QueryExpression>(&chunk, "ViewContents:query")
                    .iter()
                    .map(|query| query.0.as_str().to_owned())
                    .collect();
            }
            other => {
                if other == "ScalarAxis" {
                    view.scalar_range = values::<Range1D>(&chunk, "ScalarAxis:range")
                        .first()
                        .map(|range| range.0.0);
                }
                view.properties.insert(other.to_owned());
            }
        }
    }
    layouts.pop().map(|(_, views)| views).unwrap_or_default()
}

/// Every value of every scalar series under `prefix` in the recording at `path`, by its
/// entity path.
pub fn read_scalars(path: &Path, prefix: &str) -> BTreeMap<String, Vec<f64>> {
    use re_sdk_types::components::Scalar;
    let mut series: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for (store, chunk) in chunks(path) {
        if store.kind() == StoreKind::Blueprint {
            continue;
        }
        let entity = chunk.entity_path().to_string();
        let entity = entity.trim_start_matches('/');
        if !entity.starts_with(prefix) || chunk.is_static() {
            continue;
        }
        let scalars = values::<Scalar>(&chunk, "Scalars:scalars");
        series
            .entry(entity.to_owned())
            .or_default()
            .extend(scalars.iter().map(|scalar| scalar.0.0));
    }
    series
}

/// Checks the last layout of the recording at `path`: every plot it shows holds data, and
/// its value axis holds every value of its series with room above the highest for its
/// legend (a row of about 8 % of the plot per series, and a margin), so that the legend,
/// at the top right, covers none. Returns the layout's views.
pub fn assert_plots_fit_their_data(path: &Path) -> BTreeMap<String, LayoutView> {
    let layout = read_layout(path);
    let scalars = read_scalars(path, "plots/");
    let plots: Vec<&LayoutView> = layout
        .values()
        .filter(|view| view.class == "TimeSeries")
        .collect();
    assert!(!plots.is_empty(), "no plot in {layout:#?}");
    for plot in plots {
        let series: Vec<&Vec<f64>> = scalars
            .iter()
            .filter(|(entity, _)| entity.starts_with(&format!("{}/", plot.origin)))
            .map(|(_, values)| values)
            .collect();
        let values: Vec<f64> = series.iter().flat_map(|v| v.iter().copied()).collect();
        assert!(!values.is_empty(), "{}: a plot without data", plot.name);
        let [low, high] = plot
            .scalar_range
            .unwrap_or_else(|| panic!("{}: no value axis set", plot.name));
        let (min, max) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        let room = (high - max) / (high - low);
        let legend = (0.05 + 0.07 * series.len() as f64).min(0.5);
        println!(
            "{}: {} series over {min:.3}..{max:.3}, axis {low:.3}..{high:.3}, {:.0} % above the data",
            plot.name,
            series.len(),
            room * 100.0
        );
        assert!(
            low <= min && room >= legend,
            "{}: axis {low}..{high} for data {min}..{max} leaves {room:.2} of it for a \
             legend of {} rows",
            plot.name,
            series.len()
        );
    }
    layout
}
