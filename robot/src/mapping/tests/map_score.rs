//! The map score on walls of known thickness: it measures the thickness, grows when a
//! copy of the wall is shifted (a misregistered scan), and leaves single lines unscored.

use nalgebra::Point3;

use crate::cloud::CloudPoint;
use crate::mapping::{MapScore, MapScoreConfig};
use crate::test_rng::XorShift64;

/// Horizontal scan lines on the wall y = `offset_m`, 2 m long, every 5 mm along x, at
/// `lines` heights 15 mm apart, each point off the plane by normal noise of `sigma_m`;
/// each line a scan, numbered from `first_scan`.
fn wall(
    lines: u32,
    first_scan: u32,
    offset_m: f64,
    sigma_m: f64,
    rng: &mut XorShift64,
) -> Vec<CloudPoint> {
    (0..lines)
        .flat_map(|line| (0..400_u16).map(move |i| (line, i)))
        .map(|(line, i)| {
            let position_m = Point3::new(
                f64::from(i) * 0.005,
                offset_m + sigma_m * rng.gaussian(),
                0.1 + 0.015 * f64::from(line),
            );
            CloudPoint::new(position_m, first_scan + line, i)
        })
        .collect()
}

#[test]
fn the_plane_rms_is_the_walls_thickness() {
    let mut rng = XorShift64::new(7);
    let sigma_m = 0.004;
    let score = MapScore::of(
        &wall(12, 0, 0.0, sigma_m, &mut rng),
        &MapScoreConfig::default(),
    );
    let rms_mm = score.plane_rms_mm.expect("a wall is scored");
    // A neighbourhood's smallest variance is a little under the noise's (n - 1 of n
    // degrees of freedom, and the fitted plane takes some of it).
    assert!(
        (rms_mm - 4.0).abs() < 0.4,
        "plane RMS {rms_mm:.2} mm for 4 mm of noise"
    );
    // The scans agree: their mean offsets differ by the noise averaged over their points
    // in a neighbourhood (some 40 of them).
    let offset_mm = score.scan_offset_rms_mm.expect("several scans per patch");
    assert!(offset_mm < 1.0, "scan offsets {offset_mm:.2} mm");
    assert!(
        score.scored_points * 4 * 10 > score.points * 9,
        "{} of {} points' neighbourhoods scored (every fourth centred)",
        score.scored_points,
        score.points
    );
}

#[test]
fn a_shifted_copy_of_the_wall_scores_worse_the_further_it_is() {
    let config = MapScoreConfig::default();
    let score = |shift_m: f64| {
        let mut rng = XorShift64::new(11);
        let mut points = wall(6, 0, 0.0, 0.004, &mut rng);
        points.extend(wall(6, 6, shift_m, 0.004, &mut rng));
        MapScore::of(&points, &config)
    };
    let scores: Vec<MapScore> = [0.0, 0.01, 0.02, 0.04].into_iter().map(score).collect();
    for pair in scores.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        assert!(
            b.plane_rms_mm > a.plane_rms_mm
                && b.mean_entropy_nats > a.mean_entropy_nats
                && b.scan_offset_rms_mm > a.scan_offset_rms_mm,
            "a further shift scores no worse: {a:?} then {b:?}"
        );
    }
    // Two walls 40 mm apart: half of it as RMS thickness, with the noise.
    let doubled_mm = scores[3].plane_rms_mm.expect("scored");
    assert!(
        (doubled_mm - 20.4).abs() < 2.0,
        "doubled wall {doubled_mm:.1} mm"
    );
    // Half the scans 40 mm from the others: each 20 mm from their mean.
    let offset_mm = scores[3].scan_offset_rms_mm.expect("scored");
    assert!(
        (offset_mm - 20.0).abs() < 1.5,
        "scan offsets {offset_mm:.1} mm"
    );
}

#[test]
fn a_single_scan_line_is_not_scored() {
    let mut rng = XorShift64::new(3);
    let score = MapScore::of(
        &wall(1, 0, 0.0, 0.004, &mut rng),
        &MapScoreConfig::default(),
    );
    assert_eq!(score.scored_points, 0, "{score:?}");
    assert_eq!(score.plane_rms_mm, None);
    assert_eq!(score.mean_entropy_nats, None);
}

#[test]
fn an_empty_or_non_finite_map_has_no_score() {
    let config = MapScoreConfig::default();
    assert_eq!(MapScore::of(&[], &config).points, 0);
    let score = MapScore::of(
        &[CloudPoint::new(Point3::new(f64::NAN, 0.0, 0.0), 0, 0)],
        &config,
    );
    assert_eq!((score.points, score.scored_points), (0, 0));
}

#[test]
fn settings_out_of_range_are_named() {
    let bad = MapScoreConfig {
        radius_m: -0.1,
        ..MapScoreConfig::default()
    };
    let err = bad.validate().expect_err("negative radius");
    assert_eq!(err.field, "radius_m");
    let bad = MapScoreConfig {
        min_spread_fraction: 1.5,
        ..MapScoreConfig::default()
    };
    assert_eq!(
        bad.validate().expect_err("fraction").field,
        "min_spread_fraction"
    );
}
