//! A run's results in the recording: the report as a text document, the reference points
//! true and measured with their errors, the trajectories, and each mapping method's map
//! growing scan by scan with its registration diagnostics.

use super::rr::datatypes::Rgba32;
use crawler_robot::mapper::{MapResult, ScanOutcome};
use crawler_robot::time::Timestamp;
use nalgebra::{Isometry3, Point3, Vector3};

use super::framing::Framing;
use super::rr;
use super::scans::to_f32;
use super::scene::WORLD;
use super::{Recording, colors};
use crawler_twin::evaluation::MappingEvaluation;
use crawler_twin::formats::report::{MethodMetrics, ReferenceResult};

/// The report document.
pub const REPORT_ENTITY: &str = "report";

impl Recording {
    /// Logs the run's report table as a markdown document.
    pub fn log_report_text(&self, title: &str, table: &str) {
        self.log_static(
            REPORT_ENTITY,
            &rr::TextDocument::from_markdown(format!("# {title}\n\n```\n{table}```\n")),
        );
    }

    /// Logs the measured reference points at `end`: true (green) and measured (red) in the
    /// world, the error vector between them, and each point's label (its name and errors)
    /// on a leader line pushed out from the points' centre, so that labels of nearby
    /// points stay apart.
    pub fn log_references(&self, end: Timestamp, rows: &[ReferenceResult]) {
        if rows.is_empty() {
            return;
        }
        self.at_time(end);
        let truth: Vec<[f32; 3]> = rows
            .iter()
            .map(|r| r.true_in_world_m.map(|c| c as f32))
            .collect();
        let measured: Vec<[f32; 3]> = rows
            .iter()
            .map(|r| r.measured_in_world_m.map(|c| c as f32))
            .collect();
        self.log(
            format!("{WORLD}/reference/true"),
            &rr::Points3D::new(truth.iter().copied())
                .with_colors([colors::TRUTH])
                .with_radii([rr::Radius::new_scene_units(0.008)]),
        );
        self.log(
            format!("{WORLD}/reference/measured"),
            &rr::Points3D::new(measured.iter().copied())
                .with_colors([colors::MEASURED])
                .with_radii([rr::Radius::new_scene_units(0.008)]),
        );
        self.log(
            format!("{WORLD}/reference/error"),
            &rr::LineStrips3D::new(truth.iter().zip(&measured).map(|(t, m)| [*t, *m]))
                .with_colors([colors::MEASURED]),
        );
        let true_points: Vec<Point3<f64>> = rows
            .iter()
            .map(|r| Point3::from(r.true_in_world_m))
            .collect();
        let anchors: Vec<[f32; 3]> = label_anchors(&true_points, self.framing.get().as_ref())
            .iter()
            .map(to_f32)
            .collect();
        self.log(
            format!("{WORLD}/reference/leaders"),
            &rr::LineStrips3D::new(truth.iter().zip(&anchors).map(|(t, a)| [*t, *a]))
                .with_colors([colors::LABEL_LEADER]),
        );
        self.log(
            format!("{WORLD}/reference/labels"),
            &rr::Points3D::new(anchors.iter().copied())
                .with_colors([colors::LABEL_LEADER])
                .with_radii([rr::Radius::new_ui_points(1.0)])
                .with_labels(rows.iter().map(|r| {
                    let ratio = r
                        .row
                        .distances
                        .error_ratio_pct
                        .map_or_else(String::new, |pct| format!(" ({pct:.2} %)"));
                    format!("{}: {:+.1} mm{ratio}", r.row.name, r.row.distances.error_mm)
                })),
        );
    }

    /// Logs the trajectory `name` (base_link in the world over the run) as one line for all
    /// times.
    pub fn log_trajectory(&self, name: &str, world_from_base: &[Isometry3<f64>], colour: Rgba32) {
        if world_from_base.is_empty() {
            return;
        }
        let strip: Vec<[f32; 3]> = world_from_base
            .iter()
            .map(|pose| to_f32(&Point3::from(pose.translation.vector)))
            .collect();
        // A robot that stood still has no path to name, and its label would cover the
        // points it measured.
        let (low, high) = strip.iter().fold(
            ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]),
            |(low, high), p| {
                (
                    std::array::from_fn(|i| low[i].min(p[i])),
                    std::array::from_fn(|i| high[i].max(p[i])),
                )
            },
        );
        let extent_m = (0..3).map(|i| high[i] - low[i]).fold(0.0, f32::max);
        let labels: Vec<&str> = if extent_m > MIN_LABELLED_PATH_M {
            vec![name]
        } else {
            Vec::new()
        };
        self.log_static(
            format!("{WORLD}/trajectory/{name}"),
            &rr::LineStrips3D::new([strip])
                .with_colors([colour])
                .with_radii([rr::Radius::new_ui_points(1.5)])
                .with_labels(labels),
        );
    }

    /// Logs mapping method `key`'s result: its trajectory, its map growing at each scan's
    /// time, and per scan its position error and (registered scans) ICP RMS and
    /// iterations.
    pub fn log_method(
        &self,
        key: &str,
        map: &MapResult,
        stamps: &[Timestamp],
        world_from_map: &Isometry3<f64>,
        metrics: &MethodMetrics,
        colour: Rgba32,
    ) {
        if !self.is_enabled() {
            return;
        }
        let poses: Vec<Isometry3<f64>> = map
            .scans
            .iter()
            .map(|scan| world_from_map * scan.map_from_base)
            .collect();
        self.log_trajectory(key, &poses, colour);
        let mut grown: Vec<[f32; 3]> = Vec::with_capacity(map.cloud.len());
        let mut cloud = map.cloud.iter().peekable();
        for ((scan, stamp), diagnostics) in map.scans.iter().zip(stamps).zip(&metrics.scans) {
            while let Some(point) = cloud.next_if(|p| p.scan_index <= scan.index) {
                grown.push(to_f32(&(world_from_map * point.position_m)));
            }
            self.at_scan(*stamp, scan.index);
            self.log(
                format!("{WORLD}/map/{key}"),
                &rr::Points3D::new(grown.iter().copied())
                    .with_colors([colour])
                    .with_radii([rr::Radius::new_ui_points(1.5)]),
            );
            if let Some(error_mm) = diagnostics.position_error_mm {
                self.scalar(format!("plots/mapping/{key}/position_error_mm"), error_mm);
            }
            if let ScanOutcome::Registered(registration) = &diagnostics.outcome {
                self.scalar(format!("plots/icp/{key}/rms_mm"), registration.rms_m * 1e3);
                self.scalar(
                    format!("plots/icp/{key}/iterations"),
                    registration.iterations as f64,
                );
            }
        }
    }
}

impl Recording {
    /// Logs every method's map, trajectory and diagnostics of a mapping run.
    pub fn log_mapping(&self, evaluation: &MappingEvaluation) {
        for method in &evaluation.maps {
            if let Some(metrics) = evaluation.report.mapping.get(&method.method) {
                self.log_method(
                    method.method.key(),
                    &method.map,
                    &evaluation.stamps,
                    &evaluation.world_from_map,
                    metrics,
                    colors::method(method.method),
                );
            }
        }
    }
}

/// The shortest path whose trajectory is labelled, m.
const MIN_LABELLED_PATH_M: f32 = 0.1;

/// How far a reference label sits from its point, in radii of the framed region: outside
/// the cluster of points, near enough to read as the point's.
const LABEL_OFFSET_PER_RADIUS: f64 = 0.1;
/// The offset without a framing, m.
const LABEL_OFFSET_M: f64 = 0.1;

/// Where each point's label goes: out from the points' centre, across the line of sight
/// of `framing`'s eye (so that the labels spread on the screen as the points do; up on the
/// screen for a point in line with the centre).
fn label_anchors(points: &[Point3<f64>], framing: Option<&Framing>) -> Vec<Point3<f64>> {
    let centre = points
        .iter()
        .fold(Vector3::zeros(), |sum, p| sum + p.coords)
        / points.len().max(1) as f64;
    let (sight, offset_m) = framing.map_or((None, LABEL_OFFSET_M), |framing| {
        let radius_m = (framing.high_m - framing.low_m).norm() / 2.0;
        (
            (framing.target_m - framing.eye_m).try_normalize(1e-9),
            LABEL_OFFSET_PER_RADIUS * radius_m,
        )
    });
    let across = |v: Vector3<f64>| sight.map_or(v, |s| v - s * s.dot(&v));
    points
        .iter()
        .map(|point| {
            let direction = across(point.coords - centre)
                .try_normalize(1e-3)
                .or_else(|| across(Vector3::z()).try_normalize(1e-3))
                .unwrap_or_else(Vector3::z);
            point + direction * offset_m
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table I's layout: three points on the far wall's top edge, three on its bottom edge.
    #[test]
    fn labels_of_nearby_points_move_apart() {
        let points: Vec<Point3<f64>> = [
            [0.7, -0.5, 0.0],
            [0.7, 0.0, 0.0],
            [0.7, 0.5, 0.0],
            [0.7, -0.5, -0.61],
            [0.7, 0.0, -0.61],
            [0.7, 0.5, -0.61],
        ]
        .map(Point3::from)
        .to_vec();
        let anchors = label_anchors(&points, None);
        let closest = |set: &[Point3<f64>]| {
            let mut best = f64::INFINITY;
            for (i, a) in set.iter().enumerate() {
                for b in &set[i + 1..] {
                    best = best.min((a - b).norm());
                }
            }
            best
        };
        let (points_m, labels_m) = (closest(&points), closest(&anchors));
        assert!(
            labels_m >= points_m,
            "labels {labels_m} m apart, points {points_m} m"
        );
        for (point, anchor) in points.iter().zip(&anchors) {
            let offset_m = (anchor - point).norm();
            assert!((offset_m - LABEL_OFFSET_M).abs() < 1e-12, "{offset_m}");
        }
    }
}
