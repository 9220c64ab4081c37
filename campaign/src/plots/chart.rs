//! One figure drawn on any plotters backend (the SVG and the bitmap take the same
//! strokes): the title, a legend of the marks, the value axis with plotters' round ticks,
//! and per column the 5..95 % bar, the median, the mean and the paper's value as a dashed
//! line; under the plot each column's label, laid out by [`Layout`].

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::figure_plot::FigurePlot;
use super::font::FAMILY;
use super::layout::{GAP, LEFT, LINE, Layout, RIGHT, TOP};
use super::range::value_range;
use crate::summary::FigureSummary;

/// The labels' font size (plotters' size: the line's height).
pub const LABEL_SIZE: f64 = 14.0;
const TITLE_SIZE: f64 = 19.0;
const AXIS_SIZE: f64 = 15.0;
const TICK_SIZE: f64 = 14.0;

const BAR: RGBColor = RGBColor(0x77, 0xaa, 0xdd);
const MEDIAN: RGBColor = BLACK;
const MEAN: RGBColor = RGBColor(0xcc, 0x33, 0x11);
const PAPER: RGBColor = RGBColor(0x22, 0x88, 0x33);
const NOTE: RGBColor = RGBColor(0x55, 0x55, 0x55);

/// Half a bar's width: a fifth of its column, at most this many px.
const BAR_HALF_PX: f64 = 12.0;
/// The mean's dot radius, px.
const MEAN_RADIUS: u32 = 4;

/// The marks the legend names, in its order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mark {
    Bar,
    Median,
    Mean,
    Paper,
}

impl Mark {
    fn text(self) -> &'static str {
        match self {
            Self::Bar => "5..95 % of runs",
            Self::Median => "median",
            Self::Mean => "mean",
            Self::Paper => "paper",
        }
    }
}

/// Draws `plot` on `root`, laid out by `layout`.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &FigurePlot,
    layout: &Layout,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let left = LEFT as i32;
    root.draw(&Text::new(
        plot.title.clone(),
        (left, 8),
        (FAMILY, TITLE_SIZE).into_font(),
    ))?;
    let mut legend = vec![Mark::Bar, Mark::Median, Mark::Mean];
    if plot.has_paper() {
        legend.push(Mark::Paper);
    }
    draw_legend(root, &legend, (left, 40))?;

    let range = value_range(plot.marks());
    let count = plot.columns.len().max(1);
    let mut chart = ChartBuilder::on(root)
        .margin_top(TOP)
        .margin_right(RIGHT)
        .x_label_area_size(layout.label_area)
        .y_label_area_size(LEFT)
        .build_cartesian_2d(0.0..count as f64, range.clone().unwrap_or(0.0..1.0))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_labels(if range.is_ok() { 8 } else { 0 })
        .max_light_lines(0)
        .bold_line_style(BLACK.mix(0.12))
        .label_style((FAMILY, TICK_SIZE))
        .axis_desc_style((FAMILY, AXIS_SIZE))
        .y_desc(plot.axis.clone())
        .draw()?;

    let plot_area = chart.plotting_area();
    let (x_px, y_px) = plot_area.get_pixel_range();
    let (x0, bottom) = (f64::from(x_px.start), y_px.end);
    let column_px = f64::from(x_px.end - x_px.start) / count as f64;
    if let Err(reason) = range {
        let centre = ((x_px.start + x_px.end) / 2, (y_px.start + y_px.end) / 2);
        root.draw(&Text::new(
            reason,
            centre,
            text_style(HPos::Center, false).color(&NOTE),
        ))?;
    } else {
        let half = (BAR_HALF_PX / column_px).min(0.2);
        for (i, column) in plot.columns.iter().enumerate() {
            draw_column(plot_area, i as f64 + 0.5, &column.figure, half)?;
        }
    }
    draw_labels(root, layout, (x0, bottom + GAP as i32), column_px)?;
    root.present()
}

/// One column's marks at `x` (data units), the bar `half` wide; the marks at values that
/// are not finite left out.
fn draw_column<DB: DrawingBackend>(
    area: &DrawingArea<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    x: f64,
    f: &FigureSummary,
    half: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    if f.p5.is_finite() && f.p95.is_finite() {
        area.draw(&Rectangle::new(
            [(x - half, f.p5), (x + half, f.p95)],
            BAR.filled(),
        ))?;
    }
    if f.p50.is_finite() {
        area.draw(&PathElement::new(
            [(x - 1.6 * half, f.p50), (x + 1.6 * half, f.p50)],
            MEDIAN.stroke_width(2),
        ))?;
    }
    if f.mean.is_finite() {
        area.draw(&Circle::new((x, f.mean), MEAN_RADIUS, MEAN.filled()))?;
    }
    if let Some(paper) = f.paper.filter(|p| p.is_finite()) {
        area.draw(&DashedPathElement::new(
            [(x - 0.46, paper), (x + 0.46, paper)],
            6,
            4,
            PAPER.stroke_width(2),
        ))?;
    }
    Ok(())
}

/// The columns' labels under the plot, from `(x0, top)` (px), `column_px` a column.
fn draw_labels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &Layout,
    (x0, top): (f64, i32),
    column_px: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for (i, lines) in layout.lines.iter().enumerate() {
        let centre = x0 + column_px * (i as f64 + 0.5);
        if layout.upright {
            let first = centre - lines.len() as f64 * LINE / 2.0;
            for (j, line) in lines.iter().enumerate() {
                let x = (first + j as f64 * LINE).round() as i32;
                root.draw(&Text::new(
                    line.clone(),
                    (x, top),
                    text_style(HPos::Right, true),
                ))?;
            }
        } else {
            for (j, line) in lines.iter().enumerate() {
                let y = top + (j as f64 * LINE).round() as i32;
                root.draw(&Text::new(
                    line.clone(),
                    (centre.round() as i32, y),
                    text_style(HPos::Center, false),
                ))?;
            }
        }
    }
    Ok(())
}

/// The labels' style, anchored at its top and at `h`; upright: turned to read bottom to
/// top, its top to the right.
fn text_style(h: HPos, upright: bool) -> TextStyle<'static> {
    let font = (FAMILY, LABEL_SIZE).into_font();
    let font = if upright {
        font.transform(FontTransform::Rotate270)
    } else {
        font
    };
    TextStyle::from(font).pos(Pos::new(h, VPos::Top))
}

/// The legend, one sample and name per mark, in a row from `at` (px).
fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    marks: &[Mark],
    at: (i32, i32),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (mut x, y) = at;
    let style =
        TextStyle::from((FAMILY, LABEL_SIZE).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for mark in marks {
        match mark {
            Mark::Bar => root.draw(&Rectangle::new(
                [(x + 6, y - 7), (x + 14, y + 7)],
                BAR.filled(),
            ))?,
            Mark::Median => root.draw(&PathElement::new(
                [(x, y), (x + 20, y)],
                MEDIAN.stroke_width(2),
            ))?,
            Mark::Mean => root.draw(&Circle::new((x + 10, y), MEAN_RADIUS, MEAN.filled()))?,
            Mark::Paper => root.draw(&DashedPathElement::new(
                [(x, y), (x + 22, y)],
                6,
                4,
                PAPER.stroke_width(2),
            ))?,
        }
        root.draw(&Text::new(mark.text(), (x + 28, y), style.clone()))?;
        let text = super::font::text_width(mark.text(), LABEL_SIZE);
        x += 28 + text.ceil() as i32 + 24;
    }
    Ok(())
}
