//! The plots' font: Noto Sans, compiled in (the `ttf-noto-sans` crate) and registered
//! with plotters, so a bitmap has text on a machine without fonts and the labels are
//! measured the same everywhere. The SVG names the family only (`Noto Sans, sans-serif`):
//! its viewer draws it with Noto Sans if it has it, else with its own sans-serif.

use std::sync::OnceLock;

use ab_glyph::FontRef;
use plotters::style::{FontDesc, FontFamily, FontStyle, register_font};

use crawler_twin::{Error, Result};

/// The family the plots ask for, as CSS lists it.
pub const FAMILY: FontFamily<'static> = FontFamily::Name("Noto Sans, sans-serif");

/// The font, read once per process and registered with plotters as [`FAMILY`].
pub fn face() -> Result<&'static FontRef<'static>> {
    static FACE: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FACE.get_or_init(|| {
        let bytes = ttf_noto_sans::REGULAR;
        let registered = register_font(FAMILY.as_str(), FontStyle::Normal, bytes).is_ok();
        FontRef::try_from_slice(bytes).ok().filter(|_| registered)
    })
    .as_ref()
    .ok_or_else(|| {
        Error::format(
            "the plots' font (Noto Sans, compiled in)",
            "not a TrueType font that ab_glyph reads",
        )
    })
}

/// The width in px of `text` at font size `size` (plotters' size: the line's height);
/// from the characters' count when the font cannot measure it.
pub fn text_width(text: &str, size: f64) -> f64 {
    FontDesc::new(FAMILY, size, FontStyle::Normal)
        .box_size(text)
        .map_or(0.6 * size * text.chars().count() as f64, |(w, _)| {
            f64::from(w)
        })
}
