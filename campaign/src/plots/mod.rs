//! The campaign's distributions as plots, one figure each, drawn by plotters twice from
//! the same strokes: `plots/<figure>.svg` for a browser or a paper, `plots/<figure>.png`
//! for anything that shows pictures. Each cell that has the figure is a column labelled
//! by its scenario and settings, with its 5..95 % bar, median and mean, and the paper's
//! value as a dashed line where the summary has one. A figure with no finite value is
//! still drawn, with a note saying so.

mod bitmap;
mod chart;
mod figure_plot;
mod font;
mod label;
mod layout;
mod range;
mod text_bitmap;
mod unit;

use std::collections::BTreeSet;
use std::path::Path;

use plotters::prelude::{IntoDrawingArea, SVGBackend};

use self::figure_plot::FigurePlot;
use self::layout::Layout;
use self::text_bitmap::TextBitmap;
use crate::summary::CampaignSummary;
use crawler_twin::{Error, Result};

/// The most columns a plot draws: past that the picture (36 px a column at least) is
/// wider than anything shows, and its bitmap tens of megabytes.
const MAX_COLUMNS: usize = 500;

/// Writes `<figure>.svg` and `<figure>.png` for every figure of `summary` into `dir`;
/// refuses a campaign of more than [`MAX_COLUMNS`] cells, before writing any.
pub fn write_plots(summary: &CampaignSummary, dir: &Path) -> Result<()> {
    if summary.cells.len() > MAX_COLUMNS {
        return Err(Error::format(
            dir.display(),
            format!(
                "{} cells, more than the {MAX_COLUMNS} a plot draws (summary.json and \
                 summary.csv have them all)",
                summary.cells.len()
            ),
        ));
    }
    let face = font::face()?;
    std::fs::create_dir_all(dir).map_err(Error::io("creating", dir))?;
    let names: BTreeSet<&String> = summary
        .cells
        .iter()
        .flat_map(|c| c.figures.keys())
        .collect();
    for name in names {
        let plot = FigurePlot::of(summary, name);
        let svg_path = dir.join(format!("{name}.svg"));
        let svg = svg(&plot).map_err(|err| Error::format(svg_path.display(), err))?;
        crate::atomic::write_file(&svg_path, svg.as_bytes())?;
        let png_path = dir.join(format!("{name}.png"));
        let png = png(&plot, face).map_err(|err| Error::format(png_path.display(), err))?;
        crate::atomic::write_file(&png_path, &png)?;
    }
    Ok(())
}

/// How much wider than Noto Sans an SVG viewer's own sans-serif may set a label (DejaVu
/// Sans, the widest common one, about a tenth): the layout leaves that room.
const OTHER_FONT_SLACK: f64 = 1.12;

/// The layout of `plot`, its labels measured in the plots' font.
fn layout(plot: &FigurePlot) -> Layout {
    let labels: Vec<Vec<String>> = plot.columns.iter().map(|c| c.label.clone()).collect();
    Layout::of(&labels, &|text| {
        OTHER_FONT_SLACK * font::text_width(text, chart::LABEL_SIZE)
    })
}

/// `plot` as SVG text.
fn svg(plot: &FigurePlot) -> Result<String, String> {
    let layout = layout(plot);
    let mut text = String::new();
    {
        let root =
            SVGBackend::with_string(&mut text, (layout.width, layout.height)).into_drawing_area();
        chart::draw(&root, plot, &layout).map_err(|err| err.to_string())?;
    }
    Ok(text)
}

/// `plot` as PNG bytes, its text in `face`.
fn png(plot: &FigurePlot, face: &'static ab_glyph::FontRef<'static>) -> Result<Vec<u8>, String> {
    let layout = layout(plot);
    let (width, height) = (layout.width, layout.height);
    let mut rgb = vec![255; width as usize * height as usize * 3];
    {
        let root = TextBitmap::new(&mut rgb, (width, height), face).into_drawing_area();
        chart::draw(&root, plot, &layout).map_err(|err| err.to_string())?;
    }
    bitmap::png_bytes(&rgb, width, height).map_err(|err| err.to_string())
}

#[cfg(test)]
mod tests;
