//! Where a plot's parts go, so that no two column labels overlap: each label is wrapped
//! into lines no wider than its column; when a part of it is wider still, every label is
//! turned upright, one part a line, and the columns widened to hold them. The picture
//! grows with the cells rather than crowding them.

use super::label::SEPARATOR;

/// Room left of the plot for the value axis's ticks and label, px.
pub const LEFT: u32 = 80;
/// Room right of the plot, px.
pub const RIGHT: u32 = 20;
/// Room above the plot for the title and the legend, px.
pub const TOP: u32 = 62;
/// The plot's height, px.
pub const PLOT_HEIGHT: u32 = 300;
/// The plot's least width, px.
pub const MIN_PLOT_WIDTH: u32 = 640;
/// A column's least width, px.
const MIN_COLUMN: f64 = 36.0;
/// One label line's height, px.
pub const LINE: f64 = 15.0;
/// Space kept free between two columns' labels, and between labels and the axis, px.
pub const GAP: f64 = 10.0;

/// The plot's layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The picture's width, px.
    pub width: u32,
    /// The picture's height, px.
    pub height: u32,
    /// Each column's width, px.
    pub column: f64,
    /// The height below the plot that the labels take, px.
    pub label_area: u32,
    /// Whether the labels are upright (read bottom to top).
    pub upright: bool,
    /// Each column's label lines.
    pub lines: Vec<Vec<String>>,
}

impl Layout {
    /// The layout of columns labelled `labels` (each a list of parts), with `width` the
    /// width in px of a text in the labels' font.
    pub fn of(labels: &[Vec<String>], width: &dyn Fn(&str) -> f64) -> Self {
        let count = labels.len().max(1);
        let column = (f64::from(MIN_PLOT_WIDTH) / count as f64).max(MIN_COLUMN);
        let room = column - GAP;
        let wrapped: Vec<Vec<String>> = labels.iter().map(|l| wrap(l, room, width)).collect();
        let fits = wrapped.iter().flatten().all(|line| width(line) <= room);
        let (column, upright, lines) = if fits {
            (column, false, wrapped)
        } else {
            let most = labels.iter().map(Vec::len).max().unwrap_or(1) as f64;
            (column.max(most * LINE + GAP), true, labels.to_vec())
        };
        let label_area = if upright {
            lines.iter().flatten().map(|l| width(l)).fold(0.0, f64::max)
        } else {
            lines.iter().map(Vec::len).max().unwrap_or(0) as f64 * LINE
        } + 2.0 * GAP;
        let label_area = label_area.ceil() as u32;
        Self {
            width: LEFT + RIGHT + (column * count as f64).ceil() as u32,
            height: TOP + PLOT_HEIGHT + label_area,
            column,
            label_area,
            upright,
            lines,
        }
    }

    /// The span left to right that column `i`'s label takes, px from the plot's left edge.
    #[cfg(test)]
    pub fn label_span(&self, i: usize, width: &dyn Fn(&str) -> f64) -> (f64, f64) {
        let centre = self.column * (i as f64 + 0.5);
        let half = if self.upright {
            self.lines[i].len() as f64 * LINE / 2.0
        } else {
            self.lines[i].iter().map(|l| width(l)).fold(0.0, f64::max) / 2.0
        };
        (centre - half, centre + half)
    }
}

/// `parts` joined into as few lines as fit `room` px, in order; a part wider than `room`
/// takes a line of its own.
fn wrap(parts: &[String], room: f64, width: &dyn Fn(&str) -> f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for part in parts {
        match lines.last_mut() {
            Some(line) if width(&format!("{line}{SEPARATOR}{part}")) <= room => {
                line.push_str(SEPARATOR);
                line.push_str(part);
            }
            _ => lines.push(part.clone()),
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 7 px a character, about the labels' font.
    fn width(text: &str) -> f64 {
        7.0 * text.chars().count() as f64
    }

    fn labels(count: usize, parts: &[&str]) -> Vec<Vec<String>> {
        (0..count)
            .map(|i| {
                parts
                    .iter()
                    .map(|p| format!("{p}{i}"))
                    .chain([format!("n={i}")])
                    .collect()
            })
            .collect()
    }

    /// Asserts that no two labels of `layout` overlap and each keeps the gap.
    fn assert_apart(layout: &Layout) {
        for i in 1..layout.lines.len() {
            let (left, right) = (
                layout.label_span(i - 1, &width),
                layout.label_span(i, &width),
            );
            assert!(
                left.1 + GAP <= right.0 + 1e-9,
                "labels {} and {i} overlap: {left:?} and {right:?} ({layout:?})",
                i - 1
            );
        }
    }

    #[test]
    fn few_short_labels_lie_flat_and_are_wrapped_into_their_columns() {
        let layout = Layout::of(
            &labels(4, &["valley", "profile.name=real", "noise=default"]),
            &width,
        );
        println!("{layout:?}");
        assert!(!layout.upright);
        assert_eq!(layout.width, LEFT + RIGHT + MIN_PLOT_WIDTH);
        assert!(layout.lines[0].len() > 1, "{:?}", layout.lines[0]);
        assert_apart(&layout);
    }

    #[test]
    fn many_long_labels_stand_upright_in_widened_columns() {
        let parts = [
            "map_score",
            "sensors.lrf.noise_scale=0.5",
            "mapping.icp.max_iterations=30",
            "noise=default",
        ];
        for count in [8, 64] {
            let layout = Layout::of(&labels(count, &parts), &width);
            println!(
                "{count} cells: upright {}, column {} px, width {} px",
                layout.upright, layout.column, layout.width
            );
            assert!(layout.upright);
            assert!(layout.column >= 5.0 * LINE + GAP, "{}", layout.column);
            let longest = 7.0 * "mapping.icp.max_iterations=30".len() as f64;
            assert!(
                f64::from(layout.label_area) >= longest,
                "{}",
                layout.label_area
            );
            assert_apart(&layout);
        }
    }

    #[test]
    fn one_cell_and_no_cell_have_a_layout() {
        for labels in [labels(1, &["valley"]), Vec::new()] {
            let layout = Layout::of(&labels, &width);
            println!("{layout:?}");
            assert!(layout.width >= MIN_PLOT_WIDTH && layout.height > PLOT_HEIGHT);
        }
    }
}
