//! A figure's unit and axis label, read off its name: the figures are named by what they
//! measure with the unit as the last word (`ate_rms_mm`, `max_error_ratio_pct`), and the
//! counts by what they count (`scans`, `planned.views`).

/// Name endings that give the unit, longest first where one ends another.
const SUFFIXES: [(&str, &str); 6] = [
    ("_mm", "mm"),
    ("_pct", "%"),
    ("_nats", "nats"),
    ("_deg", "deg"),
    ("_m", "m"),
    ("_s", "s"),
];

/// The figures that count things, by the last part of their name.
const COUNTS: [&str; 8] = [
    "scans",
    "arm_contacts",
    "rejected_scans",
    "views",
    "measured_voxels",
    "unsafe_skipped",
    "reference_points_measured",
    "reference_points_excluded",
];

/// The unit of figure `name` (`"mm"`, `"%"`, `"s"`, `"nats"`, `"count"`); `None` for a
/// figure without one (a sum of view qualities).
pub fn unit(name: &str) -> Option<&'static str> {
    let last = last_part(name);
    if COUNTS.contains(&last) {
        return Some("count");
    }
    SUFFIXES
        .iter()
        .find(|(suffix, _)| last.ends_with(suffix) && last.len() > suffix.len())
        .map(|(_, unit)| *unit)
}

/// The value axis's label for figure `name`: what it measures, in words, and its unit
/// (`max error ratio (%)`, `views (count)`).
pub fn axis_label(name: &str) -> String {
    let last = last_part(name);
    let quantity = match unit(name) {
        Some("count") | None => last,
        Some(_) => last.rsplit_once('_').map_or(last, |(head, _)| head),
    };
    let quantity = quantity.replace('_', " ");
    match unit(name) {
        Some(unit) => format!("{quantity} ({unit})"),
        None => quantity,
    }
}

/// The part of a dotted figure name after the last dot.
fn last_part(name: &str) -> &str {
    name.rsplit('.').next().unwrap_or(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_figure_of_a_run_has_the_unit_its_name_ends_with() {
        let cases = [
            ("mapping.icp_nearest.ate_rms_mm", Some("mm")),
            ("summary.max_error_ratio_pct", Some("%")),
            ("reference.c.error_ratio_pct", Some("%")),
            ("sim_time_s", Some("s")),
            ("mapping.odometry.map_score.mean_entropy_nats", Some("nats")),
            ("scans", Some("count")),
            ("arm_contacts", Some("count")),
            ("mapping.odometry.rejected_scans", Some("count")),
            ("planned.views", Some("count")),
            ("summary.reference_points_measured", Some("count")),
            ("planned.quality_sum", None),
            ("_mm", None),
        ];
        for (name, expected) in cases {
            assert_eq!(unit(name), expected, "{name}: {:?}", unit(name));
        }
    }

    #[test]
    fn the_axis_label_says_the_quantity_and_its_unit() {
        let cases = [
            ("summary.max_error_ratio_pct", "max error ratio (%)"),
            (
                "mapping.odometry.map_score.scan_offset_rms_mm",
                "scan offset rms (mm)",
            ),
            ("planned.views", "views (count)"),
            ("sim_time_s", "sim time (s)"),
            ("planned.quality_sum", "quality sum"),
        ];
        for (name, expected) in cases {
            assert_eq!(axis_label(name), expected, "{name}");
        }
    }
}
