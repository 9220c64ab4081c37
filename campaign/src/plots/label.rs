//! A cell as its column's label says it: the scenario's file stem, each setting as
//! `field=value`, and the noise (`valley · profile.name=real · noise=default`), so a
//! column is read without looking its cell up.

use std::path::Path;

use crate::summary::CellSummary;

/// Between a label's parts on one line.
pub const SEPARATOR: &str = " · ";

/// The parts of `cell`'s label: scenario, settings in the cell's order, noise.
pub fn label_parts(cell: &CellSummary) -> Vec<String> {
    let scenario = Path::new(&cell.scenario).file_stem().map_or_else(
        || cell.scenario.clone(),
        |s| s.to_string_lossy().into_owned(),
    );
    let settings = cell.settings.iter().map(|setting| {
        let value = match &setting.value {
            toml::Value::String(text) => text.clone(),
            other => other.to_string(),
        };
        format!("{}={value}", setting.field)
    });
    std::iter::once(scenario)
        .chain(settings)
        .chain(std::iter::once(format!("noise={}", cell.noise.key())))
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::manifest::Setting;
    use crawler_twin::NoiseMode;

    /// A cell of `scenario` with `settings`, no runs.
    pub(crate) fn cell(scenario: &str, settings: &[(&str, toml::Value)]) -> CellSummary {
        CellSummary::empty(
            format!("scenario={scenario}"),
            scenario.to_owned(),
            settings
                .iter()
                .map(|(field, value)| Setting {
                    field: (*field).to_owned(),
                    value: value.clone(),
                })
                .collect(),
            NoiseMode::Default,
        )
    }

    #[test]
    fn a_cell_is_labelled_by_its_scenarios_stem_its_settings_and_its_noise() {
        let valley = cell(
            "/work/campaigns/../scenarios/valley.toml",
            &[
                ("drive.speed", toml::Value::Float(0.1)),
                ("profile.name", toml::Value::String("real".into())),
                ("sensors.lrf.beams", toml::Value::Integer(682)),
            ],
        );
        let label = label_parts(&valley).join(SEPARATOR);
        assert_eq!(
            label,
            "valley · drive.speed=0.1 · profile.name=real · sensors.lrf.beams=682 · noise=default"
        );
        let bare = cell("cave", &[]);
        assert_eq!(label_parts(&bare), ["cave", "noise=default"]);
    }
}
