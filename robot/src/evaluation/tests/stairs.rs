//! Stairs: rise and run of every step from sampled treads and risers.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::{XorShift64, face, noisy, sample_face, transformed, unit};
use crate::evaluation::{
    Face, FaceFailure, MissingValue, StairsConfig, StairsError, StairsMeasurement, measure_stairs,
};

/// Rise and run of the test staircase, m.
const RISE_M: f64 = 0.08;
const RUN_M: f64 = 0.08;
/// Steps of the test staircase.
const STEPS: usize = 5;
/// Grid spacing of the sampled surfaces, m.
const SPACING_M: f64 = 0.005;

/// A staircase of `STEPS` steps climbing +x from x = 0, 0.8 m wide, placed by
/// `map_from_stairs`: the floor in front, each tread (the top one a 0.4 m landing) and
/// each riser, as faces that are both the sampled surfaces and the regions of interest.
struct Staircase {
    treads: Vec<Face>,
    risers: Vec<Face>,
}

impl Staircase {
    fn new(map_from_stairs: &Isometry3<f64>) -> Self {
        let (x, y, z) = (
            unit(1.0, 0.0, 0.0),
            unit(0.0, 1.0, 0.0),
            unit(0.0, 0.0, 1.0),
        );
        let place = |face: Face| transformed(&face, map_from_stairs);
        let mut treads = vec![place(face(
            "floor",
            Point3::new(-0.3, 0.0, 0.0),
            z,
            x,
            0.3,
            0.4,
        ))];
        let mut risers = Vec::new();
        for k in 1..=STEPS {
            let kf = k as f64;
            let (start_m, depth_m) = ((kf - 1.0) * RUN_M, if k == STEPS { 0.4 } else { RUN_M });
            treads.push(place(face(
                &format!("tread {k}"),
                Point3::new(start_m + depth_m / 2.0, 0.0, kf * RISE_M),
                z,
                x,
                depth_m / 2.0,
                0.4,
            )));
            risers.push(place(face(
                &format!("riser {k}"),
                Point3::new(start_m, 0.0, (kf - 0.5) * RISE_M),
                -x,
                y,
                0.4,
                RISE_M / 2.0,
            )));
        }
        Self { treads, risers }
    }

    /// Yawed 20 deg and 3 m away, on a floor 5 cm up.
    fn placed() -> Self {
        Self::new(&Isometry3::from_parts(
            Translation3::new(3.0, -1.0, 0.05),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 20f64.to_radians()),
        ))
    }

    /// Every surface sampled every `SPACING_M`, except the faces named in `hidden`.
    fn cloud_m(&self, hidden: &[&str]) -> Vec<Point3<f64>> {
        self.treads
            .iter()
            .chain(&self.risers)
            .filter(|face| !hidden.contains(&face.name()))
            .flat_map(|face| sample_face(face, SPACING_M))
            .collect()
    }

    fn measure(&self, cloud_m: &[Point3<f64>], config: &StairsConfig) -> StairsMeasurement {
        measure_stairs(cloud_m, &self.treads, &self.risers, config)
            .unwrap_or_else(|err| panic!("{err}"))
    }
}

/// "step k: rise .. mm, run .. mm" lines for a failure message.
fn summary(measurement: &StairsMeasurement) -> String {
    let mm = |value: &Result<f64, MissingValue>| match value {
        Ok(value_m) => format!("{:.4} mm", value_m * 1e3),
        Err(missing) => format!("missing ({missing})"),
    };
    measurement
        .steps
        .iter()
        .map(|s| {
            format!(
                "step {}: rise {}, run {}",
                s.step,
                mm(&s.rise_m),
                mm(&s.run_m)
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Largest |value - expected| over the present values, and how many there are, m.
fn worst_error_m(
    values: impl Iterator<Item = Result<f64, MissingValue>>,
    expected_m: f64,
) -> (f64, usize) {
    values.flatten().fold((0.0, 0), |(worst, count), v| {
        (f64::max(worst, (v - expected_m).abs()), count + 1)
    })
}

#[test]
fn five_noise_free_steps_give_80_mm_rise_and_run_within_a_hundredth_of_a_mm() {
    let stairs = Staircase::placed();
    let measurement = stairs.measure(&stairs.cloud_m(&[]), &StairsConfig::default());
    let table = summary(&measurement);
    let (rise_error_m, rises) =
        worst_error_m(measurement.steps.iter().map(|s| s.rise_m.clone()), RISE_M);
    let (run_error_m, runs) =
        worst_error_m(measurement.steps.iter().map(|s| s.run_m.clone()), RUN_M);
    println!("{table}\nworst rise error {rise_error_m:.2e} m, run {run_error_m:.2e} m");
    assert_eq!((rises, runs), (STEPS, STEPS - 1), "{table}");
    assert!(
        rise_error_m < 1e-5,
        "rise off by {:.2e} mm\n{table}",
        rise_error_m * 1e3
    );
    assert!(
        run_error_m < 1e-5,
        "run off by {:.2e} mm\n{table}",
        run_error_m * 1e3
    );
    assert_eq!(
        measurement.steps[STEPS - 1].run_m,
        Err(MissingValue::NoNextRiser { step: STEPS })
    );
    let up = measurement
        .up
        .map(|u| u.into_inner())
        .unwrap_or_else(Vector3::zeros);
    assert!((up - Vector3::z()).norm() < 1e-9, "up {up:?}");
    for step in &measurement.steps {
        assert!(
            step.tread_points_used > 100 && step.riser_points_used > 100,
            "{step:?}"
        );
    }
}

#[test]
fn five_mm_noise_gives_rise_and_run_within_a_mm() {
    // Each face offset is known to about sigma / sqrt(N) = 5 mm / sqrt(1400) = 0.13 mm, a
    // difference of two to 0.19 mm: 1 mm is five standard deviations.
    let stairs = Staircase::placed();
    let cloud_m = noisy(&stairs.cloud_m(&[]), 0.005, &mut XorShift64::new(11));
    let measurement = stairs.measure(&cloud_m, &StairsConfig::default());
    let table = summary(&measurement);
    println!("{table}");
    let (rise_error_m, _) =
        worst_error_m(measurement.steps.iter().map(|s| s.rise_m.clone()), RISE_M);
    let (run_error_m, _) = worst_error_m(measurement.steps.iter().map(|s| s.run_m.clone()), RUN_M);
    assert!(
        rise_error_m < 1e-3,
        "rise off by {:.3} mm\n{table}",
        rise_error_m * 1e3
    );
    assert!(
        run_error_m < 1e-3,
        "run off by {:.3} mm\n{table}",
        run_error_m * 1e3
    );
}

#[test]
fn a_hidden_riser_leaves_its_runs_missing_and_the_rest_measured() {
    let stairs = Staircase::placed();
    let measurement = stairs.measure(&stairs.cloud_m(&["riser 3"]), &StairsConfig::default());
    let table = summary(&measurement);
    let unsupported = Err(MissingValue::Face(FaceFailure::TooFewPoints {
        face: "riser 3".into(),
        points: 0,
        needed: 12,
    }));
    assert_eq!(measurement.steps[1].run_m, unsupported, "{table}");
    assert_eq!(measurement.steps[2].run_m, unsupported, "{table}");
    assert_eq!(measurement.steps[2].riser_points_used, 0);
    assert!(measurement.risers[2].is_err());
    let (rise_error_m, rises) =
        worst_error_m(measurement.steps.iter().map(|s| s.rise_m.clone()), RISE_M);
    let (run_error_m, runs) =
        worst_error_m(measurement.steps.iter().map(|s| s.run_m.clone()), RUN_M);
    assert_eq!((rises, runs), (STEPS, 2), "{table}");
    assert!(rise_error_m < 1e-5 && run_error_m < 1e-5, "{table}");
}

#[test]
fn zero_edge_margin_lets_risers_into_the_treads() {
    // Why the margin exists: at 0 the strip of riser k + 1 within the band above tread k
    // is selected with it (its edge is the tread's) and shifts the tread's level; the
    // robust centroid drops most of that strip, but not all of it.
    let stairs = Staircase::placed();
    let cloud_m = stairs.cloud_m(&[]);
    let worst_rise_error_m = |edge_margin_m: f64| {
        let config = StairsConfig {
            edge_margin_m,
            ..StairsConfig::default()
        };
        let measurement = stairs.measure(&cloud_m, &config);
        println!("edge margin {edge_margin_m}:\n{}", summary(&measurement));
        worst_error_m(measurement.steps.iter().map(|s| s.rise_m.clone()), RISE_M).0
    };
    let without_margin_m = worst_rise_error_m(0.0);
    let with_margin_m = worst_rise_error_m(StairsConfig::default().edge_margin_m);
    assert!(
        without_margin_m > 0.05e-3 && with_margin_m < 1e-6,
        "rise error {:.4} mm without the margin, {:.6} mm with it",
        without_margin_m * 1e3,
        with_margin_m * 1e3
    );
}

#[test]
fn input_that_is_no_staircase_is_an_error() {
    let stairs = Staircase::placed();
    let cloud_m = stairs.cloud_m(&[]);
    let config = StairsConfig::default();
    assert_eq!(
        measure_stairs(&cloud_m, &stairs.treads[..1], &[], &config).err(),
        Some(StairsError::TooFewTreads { count: 1 })
    );
    let err = measure_stairs(&cloud_m, &stairs.treads, &stairs.risers[..3], &config).err();
    assert_eq!(
        err,
        Some(StairsError::RiserCount {
            treads: 6,
            risers: 3
        })
    );
    let message = err.map(|e| e.to_string()).unwrap_or_default();
    assert!(
        message.contains("5 steps) need 5 risers, 3 given"),
        "{message}"
    );
    let config = StairsConfig {
        band_m: f64::NAN,
        ..StairsConfig::default()
    };
    assert!(matches!(
        measure_stairs(&cloud_m, &stairs.treads, &stairs.risers, &config),
        Err(StairsError::Config(c)) if c.field == "band_m"
    ));
}
