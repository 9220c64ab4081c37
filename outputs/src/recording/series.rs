//! How the recording's time series are drawn: each series' name in its plot's legend and
//! its colour, commands as steps (a command holds until the next), and each plot's value
//! axis fitted to its data with room above it for the legend, so the legend covers none.

use std::collections::{BTreeMap, BTreeSet};

use super::rr;
use super::rr::components::{AggregationPolicy, InterpolationMode};
use super::rr::datatypes::Rgba32;
use super::{Recording, colors};
use crawler_robot::kinematics::ArmJoints;

/// What a plot holds: the range of its values and of their times, and its series.
#[derive(Debug, Clone, Default)]
pub(super) struct PlotData {
    /// The smallest and largest value logged (finite values only).
    range: Option<(f64, f64)>,
    /// The first and last time a value was logged at, ns of sim_time.
    span_ns: Option<(i64, i64)>,
    /// Every series path logged into it.
    series: BTreeSet<String>,
}

/// The plots of a recording, by their origin (`plots/<name>`).
pub(super) type Plots = BTreeMap<String, PlotData>;

/// How series not yet logged are to be drawn, by their path.
pub(super) type Styles = BTreeMap<String, rr::SeriesLines>;

/// A legend row's share of a plot's height, and the legend's own margins: a plot of the
/// layouts in a 1600 x 1000 window is about 250 points high, a legend row about 20.
const LEGEND_ROW_SHARE: f64 = 0.08;
const LEGEND_MARGIN_SHARE: f64 = 0.07;
/// The most of a plot the legend's room takes: past it the legend may cover the top.
const LEGEND_MAX_SHARE: f64 = 0.55;
/// Margin below and above the data, as a share of its span.
const DATA_MARGIN_SHARE: f64 = 0.05;

/// The plot that the series at `path` is drawn in: its first two path segments.
pub(super) fn plot_of(path: &str) -> Option<&str> {
    let path = path.trim_start_matches('/');
    let mut slashes = path.match_indices('/').map(|(at, _)| at);
    let _plots = slashes.next()?;
    Some(slashes.next().map_or(path, |end| &path[..end]))
}

impl PlotData {
    /// Adds `value` of the series at `path`, logged at `at_ns`; whether it is the series'
    /// first.
    pub(super) fn add(&mut self, path: &str, value: f64, at_ns: i64) -> bool {
        let first = !self.series.contains(path);
        if first {
            self.series.insert(path.to_owned());
        }
        let (low, high) = self.range.unwrap_or((value, value));
        self.range = Some((low.min(value), high.max(value)));
        let (start, end) = self.span_ns.unwrap_or((at_ns, at_ns));
        self.span_ns = Some((start.min(at_ns), end.max(at_ns)));
        first
    }

    /// The first and last time of a value, ns of sim_time.
    pub(super) fn span_ns(&self) -> Option<(i64, i64)> {
        self.span_ns
    }

    /// The value axis that shows every value and leaves room above them for a legend of
    /// one row per series; `None` for a plot without data.
    pub(super) fn fitted_axis(&self) -> Option<[f64; 2]> {
        let (low, high) = self.range?;
        let span = high - low;
        let span = if span > 1e-9 * high.abs().max(low.abs()) && span > 0.0 {
            span
        } else {
            // A flat series: a span around it.
            high.abs().max(1.0) * 0.2
        };
        let low = low - DATA_MARGIN_SHARE * span;
        let high = high + DATA_MARGIN_SHARE * span;
        let legend = (LEGEND_MARGIN_SHARE + LEGEND_ROW_SHARE * self.series.len() as f64)
            .min(LEGEND_MAX_SHARE);
        // The legend's share of the whole axis lies above the data.
        let total = (high - low) / (1.0 - legend);
        Some([low, low + total])
    }
}

impl Recording {
    /// Sets how the series at `path` is drawn: `name` in the legend, `colour`, and as a
    /// step held to the next value when `step`. It is logged (for all times) with the
    /// series' first value, so that a series never logged leaves nothing behind.
    pub fn style_series(&self, path: &str, name: &str, colour: Rgba32, step: bool) {
        let mut lines = rr::SeriesLines::new()
            .with_names([name])
            .with_colors([colour]);
        if step {
            // Steps are few: each drawn where it is, never averaged into its neighbours.
            lines = lines
                .with_interpolation_mode(InterpolationMode::StepAfter)
                .with_aggregation_policy(AggregationPolicy::Off);
        }
        let path = path.trim_start_matches('/');
        if self.has_series(path) {
            self.log_static(path, &lines);
        } else {
            self.styles.borrow_mut().insert(path.to_owned(), lines);
        }
    }

    /// Whether the series at `path` (no leading slash) has a value logged.
    pub(super) fn has_series(&self, path: &str) -> bool {
        plot_of(path).is_some_and(|plot| {
            self.plots
                .borrow()
                .get(plot)
                .is_some_and(|data| data.series.contains(path))
        })
    }

    /// Notes `value` of the series at `path` (no leading slash) in its plot, logging the
    /// series' style with its first value.
    pub(super) fn note_value(&self, path: &str, value: f64) {
        let Some(plot) = plot_of(path) else { return };
        let at_ns = self.now_ns.get();
        let mut plots = self.plots.borrow_mut();
        let first = match plots.get_mut(plot) {
            Some(data) => data.add(path, value, at_ns),
            None => plots
                .entry(plot.to_owned())
                .or_default()
                .add(path, value, at_ns),
        };
        drop(plots);
        if first {
            let style = self.styles.borrow_mut().remove(path);
            if let Some(style) = style {
                self.log_static(path, &style);
            }
        }
    }

    /// Styles the robot's own series: the commanded (steps) and measured track speeds, the
    /// body's tilt from the accelerometer, the truth and the robot's estimate, a planned
    /// run's gains and coverage map, and each arm joint's target (steps) and measured
    /// angle.
    pub(super) fn style_robot_series(&self) {
        for (side, commanded, measured) in [
            ("left", colors::LEFT_COMMANDED, colors::LEFT_MEASURED),
            ("right", colors::RIGHT_COMMANDED, colors::RIGHT_MEASURED),
        ] {
            self.style_series(
                &format!("plots/tracks/commanded_{side}_mps"),
                &format!("{side} commanded"),
                commanded,
                true,
            );
            self.style_series(
                &format!("plots/tracks/measured_{side}_mps"),
                &format!("{side} measured"),
                measured,
                false,
            );
        }
        for (angle, [accelerometer, truth, estimate]) in
            [("roll", colors::ROLL), ("pitch", colors::PITCH)]
        {
            self.style_series(
                &format!("plots/tilt/accelerometer_{angle}_deg"),
                &format!("{angle}, accelerometer"),
                accelerometer,
                false,
            );
            self.style_series(
                &format!("plots/tilt/true_{angle}_deg"),
                &format!("{angle}, true"),
                truth,
                false,
            );
            self.style_series(
                &format!("plots/tilt/estimated_{angle}_deg"),
                &format!("{angle}, estimated"),
                estimate,
                false,
            );
        }
        for (path, name, colour) in [
            ("plots/planner_gain/expected", "expected", colors::series(0)),
            ("plots/planner_gain/actual", "actual", colors::series(1)),
            (
                "plots/planner_map/measured_voxels",
                "measured voxels",
                colors::series(0),
            ),
            (
                "plots/planner_map/quality_sum",
                "quality sum",
                colors::series(1),
            ),
        ] {
            self.style_series(path, name, colour, false);
        }
        for (name, [target, measured]) in ArmJoints::NAMES.iter().zip(colors::JOINTS) {
            let short = name.split('_').next().unwrap_or(name);
            self.style_series(
                &format!("plots/joints/{name}/target_deg"),
                &format!("{short} target"),
                target,
                true,
            );
            self.style_series(
                &format!("plots/joints/{name}/measured_deg"),
                &format!("{short} measured"),
                measured,
                false,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_series_is_drawn_in_the_plot_of_its_first_two_segments() {
        assert_eq!(
            plot_of("plots/tracks/commanded_left_mps"),
            Some("plots/tracks")
        );
        assert_eq!(
            plot_of("/plots/icp_rms/icp_nearest/rms_mm"),
            Some("plots/icp_rms")
        );
        assert_eq!(plot_of("plots/tilt"), Some("plots/tilt"));
        assert_eq!(plot_of("report"), None);
    }

    #[test]
    fn the_fitted_axis_holds_the_data_below_the_legend() {
        let mut plot = PlotData::default();
        for (series, value) in [("a", -1.0), ("a", 3.0), ("b", 1.0), ("c", 2.0), ("d", 0.0)] {
            plot.add(series, value, 0);
        }
        let [low, high] = plot.fitted_axis().expect("data");
        let legend_share = LEGEND_MARGIN_SHARE + 4.0 * LEGEND_ROW_SHARE;
        let legend_bottom = high - legend_share * (high - low);
        assert!(low < -1.0, "the lowest value is inside: {low}");
        assert!(
            legend_bottom > 3.0,
            "the highest value {} lies below the legend from {legend_bottom}",
            3.0
        );
        let mut flat = PlotData::default();
        flat.add("a", 0.2, 0);
        let [low, high] = flat.fitted_axis().expect("data");
        assert!(
            low < 0.2 && high > 0.2 && high - low > 0.01,
            "{low}..{high}"
        );
        assert_eq!(PlotData::default().fitted_axis(), None);
    }
}
