//! The campaign's distributions as SVG, one file per figure (`plots/<figure>.svg`): each
//! cell a column with its 5..95 % bar, its median and its mean, over the figure's range.
//! Plain SVG, written by hand: any browser or image viewer opens it.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::Path;

use super::summary::CampaignSummary;
use crawler_twin::{Error, Result};

const WIDTH: f64 = 720.0;
const HEIGHT: f64 = 360.0;
const LEFT: f64 = 70.0;
const BOTTOM: f64 = 40.0;
const TOP: f64 = 30.0;

/// Writes one SVG per figure of `summary` into `dir`.
pub fn write_plots(summary: &CampaignSummary, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(Error::io("creating", dir))?;
    let names: BTreeSet<&String> = summary
        .cells
        .iter()
        .flat_map(|c| c.figures.keys())
        .collect();
    for name in names {
        let svg = plot(summary, name);
        super::atomic::write_file(&dir.join(format!("{name}.svg")), svg.as_bytes())?;
    }
    Ok(())
}

/// The SVG of figure `name` over the cells.
fn plot(summary: &CampaignSummary, name: &str) -> String {
    let columns: Vec<(usize, &super::summary::FigureSummary)> = summary
        .cells
        .iter()
        .enumerate()
        .filter_map(|(i, cell)| cell.figures.get(name).map(|f| (i, f)))
        .collect();
    let low = columns
        .iter()
        .map(|(_, f)| f.min)
        .fold(f64::INFINITY, f64::min);
    let high = columns
        .iter()
        .map(|(_, f)| f.max)
        .fold(f64::NEG_INFINITY, f64::max);
    let (low, high) = if high > low {
        (low, high)
    } else {
        (low - 1.0, high + 1.0)
    };
    let plot_h = HEIGHT - TOP - BOTTOM;
    let y = |v: f64| TOP + plot_h * (1.0 - (v - low) / (high - low));
    let step = (WIDTH - LEFT - 20.0) / summary.cells.len().max(1) as f64;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{HEIGHT}\" \
         font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" \
         fill=\"white\"/>\n<text x=\"{LEFT}\" y=\"18\" font-size=\"13\">{} — {}</text>\n",
        escape(&summary.campaign),
        escape(name)
    );
    for k in 0..=4 {
        let v = low + (high - low) * f64::from(k) / 4.0;
        let _ = writeln!(
            svg,
            "<line x1=\"{LEFT}\" x2=\"{}\" y1=\"{y:.1}\" y2=\"{y:.1}\" stroke=\"#ddd\"/>\
             <text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{v:.3}</text>",
            WIDTH - 20.0,
            LEFT - 6.0,
            y(v) + 4.0,
            y = y(v)
        );
    }
    for (i, f) in columns {
        let x = LEFT + step * (i as f64 + 0.5);
        let _ = writeln!(
            svg,
            "<title>{}</title><line x1=\"{x:.1}\" x2=\"{x:.1}\" y1=\"{:.1}\" y2=\"{:.1}\" \
             stroke=\"#4477aa\" stroke-width=\"6\"/><line x1=\"{:.1}\" x2=\"{:.1}\" \
             y1=\"{:.1}\" y2=\"{:.1}\" stroke=\"black\" stroke-width=\"2\"/><circle cx=\"{x:.1}\" \
             cy=\"{:.1}\" r=\"3\" fill=\"#cc3311\"/><text x=\"{x:.1}\" y=\"{:.1}\" \
             text-anchor=\"middle\">{} (n={})</text>",
            escape(&summary.cells[i].cell),
            y(f.p5),
            y(f.p95),
            x - 8.0,
            x + 8.0,
            y(f.p50),
            y(f.p50),
            y(f.mean),
            HEIGHT - BOTTOM + 16.0,
            i + 1,
            f.count
        );
    }
    svg.push_str(
        "<text x=\"70\" y=\"352\" fill=\"#555\">bar: 5..95 %, black: median, red: mean; \
         hover a column for its cell</text>\n</svg>\n",
    );
    svg
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
