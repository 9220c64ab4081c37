//! What one plot shows, taken out of the summary: the figure's name and axis, and a
//! column for each cell that has the figure, labelled by its cell and run count.

use super::label::label_parts;
use super::unit::axis_label;
use crate::summary::{CampaignSummary, FigureSummary};

/// One cell's column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Its label's parts: scenario, settings, noise, then the runs it is over.
    pub label: Vec<String>,
    /// The figure over the cell's runs.
    pub figure: FigureSummary,
}

/// One figure over the campaign's cells.
#[derive(Debug, Clone, PartialEq)]
pub struct FigurePlot {
    /// The title: the campaign and the figure's name.
    pub title: String,
    /// The value axis's label, with the unit.
    pub axis: String,
    /// The columns, in the cells' order.
    pub columns: Vec<Column>,
}

impl FigurePlot {
    /// Figure `name` over the cells of `summary` that have it.
    pub fn of(summary: &CampaignSummary, name: &str) -> Self {
        let columns = summary
            .cells
            .iter()
            .filter_map(|cell| {
                let figure = *cell.figures.get(name)?;
                let mut label = label_parts(cell);
                label.push(format!("n={}", figure.count));
                Some(Column { label, figure })
            })
            .collect();
        Self {
            title: format!("{}: {name}", summary.campaign),
            axis: axis_label(name),
            columns,
        }
    }

    /// Whether a column has the paper's value, finite (and so the plot its line).
    pub fn has_paper(&self) -> bool {
        self.columns
            .iter()
            .any(|c| c.figure.paper.is_some_and(f64::is_finite))
    }

    /// Every value a mark is drawn at: the bars' ends, medians, means and paper values.
    pub fn marks(&self) -> impl Iterator<Item = f64> + '_ {
        self.columns.iter().flat_map(|c| {
            let f = &c.figure;
            [f.p5, f.p50, f.p95, f.mean].into_iter().chain(f.paper)
        })
    }
}
