//! How a scene surface reflects the URG-04LX's 785 nm beam, as scenario data: a whole
//! element carries one (`surface = "dark"`), and a box may give single faces their own
//! (`face_surface = { "-x" = "shiny" }`). What each does to a reading is the range finder's
//! model (`[sensors.lrf]`, `lrf::ReadingModel`).

use std::collections::BTreeMap;

use crawler_robot::ConfigError;
use serde::{Deserialize, Serialize};

/// A surface's optical kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Surface {
    /// A bright diffuse surface: white paper, painted walls, wood, concrete. The neutral
    /// surface the datasheet's ranges and the measured incidence table are stated for; the
    /// default everywhere.
    #[default]
    Matte,
    /// A dark, absorbent surface (black paint, rubber, foam): its echo is weak, so it
    /// returns only at short range, shorter still at an angle (`sensors.lrf.dark_max_range_m`).
    Dark,
    /// A glossy or polished surface (metal, glass, lacquer): a glint head-on, and at high
    /// incidence a mirror, whose reading is the path to what it reflects
    /// (`sensors.lrf.shiny_glare_deg`, `sensors.lrf.shiny_mirror_deg`).
    Shiny,
}

impl Surface {
    /// The scenario's name of the surface.
    pub fn key(self) -> &'static str {
        match self {
            Self::Matte => "matte",
            Self::Dark => "dark",
            Self::Shiny => "shiny",
        }
    }
}

/// The six faces of a box, by the box's own axis and side, as faces are named elsewhere
/// (`far_block:-x`).
pub const BOX_FACE_KEYS: [&str; 6] = ["+x", "-x", "+y", "-y", "+z", "-z"];

/// Surfaces of single faces of a box, keyed `+x`, `-x`, `+y`, `-y`, `+z`, `-z`; a face not
/// named has the box's `surface`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(transparent)]
pub struct FaceSurfaces(pub BTreeMap<String, Surface>);

impl FaceSurfaces {
    /// `Ok`, or the error naming the key (under `field`) that names no face.
    pub(super) fn validate(&self, field: &str) -> Result<(), ConfigError> {
        match self.0.keys().find(|k| !BOX_FACE_KEYS.contains(&k.as_str())) {
            Some(key) => Err(ConfigError::without_value(
                format!("{field}.{key}"),
                format!(
                    "a key naming a box face, one of {} ('{key}' is not a box face)",
                    BOX_FACE_KEYS.join(", ")
                ),
            )),
            None => Ok(()),
        }
    }

    /// The surface of each face in [`BOX_FACE_KEYS`] order, `default` where none is named.
    pub fn resolve(&self, default: Surface) -> [Surface; 6] {
        BOX_FACE_KEYS.map(|key| self.0.get(key).copied().unwrap_or(default))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_resolve_to_their_own_surface_or_the_boxs() {
        let faces = FaceSurfaces(BTreeMap::from([
            ("-x".to_owned(), Surface::Shiny),
            ("+z".to_owned(), Surface::Dark),
        ]));
        assert_eq!(faces.validate("scene.box[0].face_surface"), Ok(()));
        assert_eq!(
            faces.resolve(Surface::Matte),
            [
                Surface::Matte,
                Surface::Shiny,
                Surface::Matte,
                Surface::Matte,
                Surface::Dark,
                Surface::Matte
            ]
        );
        let bad = FaceSurfaces(BTreeMap::from([("x".to_owned(), Surface::Shiny)]));
        let err = bad.validate("scene.box[0].face_surface").expect_err("x");
        assert_eq!(err.field, "scene.box[0].face_surface.x");
        assert!(err.expected.contains("+x, -x"), "{err}");
    }
}
