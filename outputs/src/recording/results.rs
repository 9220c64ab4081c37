//! A run's results in the recording: the report as a text document, the reference points
//! true and measured with their errors, the trajectories, and each mapping method's map
//! growing scan by scan with its registration diagnostics.

use super::rr::datatypes::Rgba32;
use crawler_robot::mapper::{MapResult, ScanOutcome};
use crawler_robot::time::Timestamp;
use nalgebra::{Isometry3, Point3, Vector3};

use super::framing::Framing;
use super::rr;
use super::scans::{scan_part, to_f32};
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
    /// times; its name is labelled at its end when the recording ends, beside the others'.
    pub fn log_trajectory(&self, name: &str, world_from_base: &[Isometry3<f64>], colour: Rgba32) {
        if world_from_base.is_empty() {
            return;
        }
        let strip: Vec<Point3<f64>> = world_from_base
            .iter()
            .map(|pose| Point3::from(pose.translation.vector))
            .collect();
        // A robot that stood still has no path to name, and its label would cover the
        // points it measured.
        let (low, high) = strip.iter().fold(
            (
                Point3::from([f64::INFINITY; 3]),
                Point3::from([f64::NEG_INFINITY; 3]),
            ),
            |(low, high), p| (low.inf(p), high.sup(p)),
        );
        if let Some(end) = strip.last()
            && (high - low).amax() > MIN_LABELLED_PATH_M
        {
            let mut ends = self.trajectory_ends.borrow_mut();
            ends.retain(|(other, _, _)| other != name);
            ends.push((name.to_owned(), *end, colour));
        }
        self.log_static(
            format!("{WORLD}/trajectory/{name}"),
            &rr::LineStrips3D::new([strip.iter().map(to_f32).collect::<Vec<_>>()])
                .with_colors([colour])
                .with_radii([rr::Radius::new_ui_points(1.5)]),
        );
    }

    /// Labels every trajectory logged at its end: the names stacked upward on the screen
    /// of the opening view, one line apart, each joined to its end by a leader in its
    /// colour, so that no two overlap however close the ends lie.
    pub(super) fn label_trajectories(&self) {
        let ends = std::mem::take(&mut *self.trajectory_ends.borrow_mut());
        if ends.is_empty() {
            return;
        }
        let points: Vec<Point3<f64>> = ends.iter().map(|(_, end, _)| *end).collect();
        let anchors = stacked_anchors(&points, self.framing.get().as_ref());
        let colours: Vec<Rgba32> = ends.iter().map(|(_, _, colour)| *colour).collect();
        self.log_static(
            format!("{WORLD}/trajectory/leaders"),
            &rr::LineStrips3D::new(
                points
                    .iter()
                    .zip(&anchors)
                    .map(|(end, anchor)| [to_f32(end), to_f32(anchor)]),
            )
            .with_colors(colours.clone()),
        );
        self.log_static(
            format!("{WORLD}/trajectory/labels"),
            &rr::Points3D::new(anchors.iter().map(to_f32))
                .with_colors(colours)
                .with_radii([rr::Radius::new_ui_points(2.0)])
                .with_labels(ends.iter().map(|(name, _, _)| name.as_str())),
        );
    }

    /// Logs mapping method `key`'s result: its trajectory, its map growing at each scan's
    /// time (each scan's part as its own entity under `world/map/<key>`), and per scan its
    /// position error and (registered scans) ICP RMS and iterations.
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
        let (error_path, rms_path, iterations_path) = (
            format!("plots/mapping/{key}"),
            format!("plots/icp_rms/{key}"),
            format!("plots/icp_iterations/{key}"),
        );
        for path in [&error_path, &rms_path, &iterations_path] {
            self.style_series(path, key, colour, false);
        }
        // Each scan's points once, under the map's entity, at the scan's time: the map at
        // any time is every part logged by then.
        let mut cloud = map.cloud.iter().peekable();
        let entity = format!("{WORLD}/map/{key}");
        for ((scan, stamp), diagnostics) in map.scans.iter().zip(stamps).zip(&metrics.scans) {
            let mut part: Vec<[f32; 3]> = Vec::new();
            while let Some(point) = cloud.next_if(|p| p.scan_index <= scan.index) {
                part.push(to_f32(&(world_from_map * point.position_m)));
            }
            self.at_scan(*stamp, scan.index);
            self.log(
                scan_part(&entity, scan.index),
                &rr::Points3D::new(part)
                    .with_colors([colour])
                    .with_radii([rr::Radius::new_ui_points(1.5)]),
            );
            if let Some(error_mm) = diagnostics.position_error_mm {
                self.scalar(error_path.as_str(), error_mm);
            }
            if let ScanOutcome::Registered(registration) = &diagnostics.outcome {
                self.scalar(rms_path.as_str(), registration.rms_m * 1e3);
                self.scalar(iterations_path.as_str(), registration.iterations as f64);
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
const MIN_LABELLED_PATH_M: f64 = 0.1;

/// How far the first trajectory label sits above the ends, and how far apart the labels
/// are, in radii of the framed region (a label's line is about a twentieth of the view's
/// height, which spans about 2.2 radii at the target).
const STACK_OFFSET_PER_RADIUS: f64 = 0.2;
const STACK_SPACING_PER_RADIUS: f64 = 0.12;
/// The same without a framing, m.
const STACK_OFFSET_M: f64 = 0.3;
const STACK_SPACING_M: f64 = 0.15;

/// Where the labels of `ends` go: above their centre on the screen of `framing`'s eye
/// (up across the line of sight), one above the other in the order given.
fn stacked_anchors(ends: &[Point3<f64>], framing: Option<&Framing>) -> Vec<Point3<f64>> {
    let centre = centroid(ends);
    let (up, offset_m, spacing_m) =
        framing.map_or((Vector3::z(), STACK_OFFSET_M, STACK_SPACING_M), |framing| {
            let radius_m = framing.radius_m();
            (
                framing.screen_up(),
                STACK_OFFSET_PER_RADIUS * radius_m,
                STACK_SPACING_PER_RADIUS * radius_m,
            )
        });
    let highest = ends
        .iter()
        .map(|p| p.coords.dot(&up))
        .fold(f64::NEG_INFINITY, f64::max);
    // Start above the highest end, so that no label lies on a path.
    let base = centre + up * (highest - centre.dot(&up) + offset_m);
    (0..ends.len())
        .map(|i| Point3::from(base + up * (spacing_m * i as f64)))
        .collect()
}

/// How far a reference label sits from its point, in radii of the framed region: outside
/// the cluster of points, near enough to read as the point's.
const LABEL_OFFSET_PER_RADIUS: f64 = 0.1;
/// The offset without a framing, m.
const LABEL_OFFSET_M: f64 = 0.1;

/// How far a label keeps from the robot's centre across the line of sight, m: the body's
/// half-length with the arm beside it.
const ROBOT_CLEARANCE_M: f64 = 0.35;

/// Where each point's label goes: out from the points' centre, across the line of sight
/// of `framing`'s eye (so that the labels spread on the screen as the points do; up on the
/// screen for a point in line with the centre), and out of the robot's way on the screen.
fn label_anchors(points: &[Point3<f64>], framing: Option<&Framing>) -> Vec<Point3<f64>> {
    let centre = centroid(points);
    let offset_m = framing.map_or(LABEL_OFFSET_M, |framing| {
        LABEL_OFFSET_PER_RADIUS * framing.radius_m()
    });
    let across = |v: Vector3<f64>| framing.map_or(v, |framing| framing.across_sight(v));
    points
        .iter()
        .map(|point| {
            let direction = across(point.coords - centre)
                .try_normalize(1e-3)
                .or_else(|| across(Vector3::z()).try_normalize(1e-3))
                .unwrap_or_else(Vector3::z);
            let anchor = point + direction * offset_m;
            let Some(framing) = framing else {
                return anchor;
            };
            // On the robot, it is moved straight out of the robot's disc on the screen.
            let from_robot = across(anchor - framing.robot_centre_m);
            let clear_m = from_robot.norm();
            if clear_m >= ROBOT_CLEARANCE_M {
                return anchor;
            }
            let away = from_robot.try_normalize(1e-6).unwrap_or(direction);
            anchor + away * (ROBOT_CLEARANCE_M - clear_m)
        })
        .collect()
}

/// The mean of `points` (the origin for none).
fn centroid(points: &[Point3<f64>]) -> Vector3<f64> {
    points
        .iter()
        .fold(Vector3::zeros(), |sum, p| sum + p.coords)
        / points.len().max(1) as f64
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

    /// The corridor's ends: six trajectories ending within centimetres of each other.
    #[test]
    fn trajectory_labels_stack_one_line_apart_on_the_screen() {
        let ends: Vec<Point3<f64>> = [
            [5.50, 0.00, 0.07],
            [5.48, 0.24, 0.07],
            [5.51, 0.01, 0.07],
            [5.50, -0.01, 0.07],
            [5.49, 0.02, 0.07],
            [5.52, 0.00, 0.07],
        ]
        .map(Point3::from)
        .to_vec();
        let framing = Framing {
            low_m: Point3::new(-0.3, -0.6, 0.0),
            high_m: Point3::new(5.8, 0.6, 0.6),
            target_m: Point3::new(2.75, 0.0, 0.3),
            eye_m: Point3::new(0.0, 6.0, 5.5),
            robot_centre_m: Point3::new(0.0, 0.0, 0.1),
        };
        let anchors = stacked_anchors(&ends, Some(&framing));
        let radius_m = framing.radius_m();
        let on_screen = |v: Vector3<f64>| framing.across_sight(v);
        for (i, a) in anchors.iter().enumerate() {
            for b in &anchors[i + 1..] {
                let apart_m = on_screen(a - b).norm();
                assert!(
                    apart_m >= STACK_SPACING_PER_RADIUS * radius_m - 1e-9,
                    "labels {apart_m:.3} m apart on the screen"
                );
            }
            // Above every end on the screen, so that no label lies on a path.
            let up = on_screen(Vector3::z()).normalize();
            for end in &ends {
                let above_m = (a - end).dot(&up);
                assert!(above_m > 0.0, "a label {above_m:.3} m above an end");
            }
        }
    }
}
