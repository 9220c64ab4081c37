//! Reference points: corners and edge points of a block, measured from sampled faces.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

use super::{XorShift64, assert_point_near, face, noisy, sample_face, transformed, unit};
use crate::evaluation::{
    Face, FeatureKind, MeasureConfig, ReferenceError, ReferenceFeature, measure_reference,
};

/// Grid spacing of the sampled faces, m.
const SPACING_M: f64 = 0.01;

/// A 0.5 x 0.4 x 0.3 m block on the floor, placed in the map by `map_from_block`: its top,
/// front (-x) and left (-y) faces, the floor in front of it, and the top-front-left corner.
struct Block {
    top: Face,
    front: Face,
    left: Face,
    floor: Face,
    corner_m: Point3<f64>,
    map_from_block: Isometry3<f64>,
}

impl Block {
    fn new(map_from_block: Isometry3<f64>) -> Self {
        let (x, y, z) = (
            unit(1.0, 0.0, 0.0),
            unit(0.0, 1.0, 0.0),
            unit(0.0, 0.0, 1.0),
        );
        let place = |face: Face| transformed(&face, &map_from_block);
        Self {
            top: place(face("top", Point3::new(0.25, 0.2, 0.3), z, x, 0.25, 0.2)),
            front: place(face("front", Point3::new(0.0, 0.2, 0.15), -x, y, 0.2, 0.15)),
            left: place(face(
                "left",
                Point3::new(0.25, 0.0, 0.15),
                -y,
                x,
                0.25,
                0.15,
            )),
            floor: place(face("floor", Point3::new(-0.3, 0.2, 0.0), z, x, 0.3, 0.4)),
            corner_m: map_from_block * Point3::new(0.0, 0.0, 0.3),
            map_from_block,
        }
    }

    /// A pose that is not axis-aligned: yawed 30 deg, pitched 5 deg, 2 m out.
    fn placed() -> Self {
        Self::new(Isometry3::from_parts(
            Translation3::new(2.0, 1.0, 0.1),
            UnitQuaternion::from_euler_angles(0.0, 5f64.to_radians(), 30f64.to_radians()),
        ))
    }

    /// The faces' points, sampled every `SPACING_M` within their rectangles.
    fn cloud_m(&self) -> Vec<Point3<f64>> {
        [&self.top, &self.front, &self.left, &self.floor]
            .iter()
            .flat_map(|face| sample_face(face, SPACING_M))
            .collect()
    }

    fn corner(&self) -> ReferenceFeature {
        ReferenceFeature::corner(
            "A",
            [self.top.clone(), self.front.clone(), self.left.clone()],
            self.corner_m,
        )
    }
}

/// The measurement of `feature`, which must succeed.
fn measured(
    feature: &ReferenceFeature,
    cloud_m: &[Point3<f64>],
) -> crate::evaluation::ReferenceMeasurement {
    measure_reference(feature, cloud_m, &MeasureConfig::default())
        .unwrap_or_else(|err| panic!("{err}"))
}

#[test]
fn noise_free_corner_is_recovered_within_a_micrometre() {
    let block = Block::placed();
    let measurement = measured(&block.corner(), &block.cloud_m());
    assert_eq!(measurement.kind, FeatureKind::Corner);
    println!(
        "noise-free corner error {:.2e} m, points per face {:?}",
        (measurement.measured_m - block.corner_m).norm(),
        measurement
            .faces
            .iter()
            .map(|f| f.points_used())
            .collect::<Vec<_>>()
    );
    assert_point_near(&measurement.measured_m, &block.corner_m, 1e-6, "corner A");
    assert!(
        (measurement.independence - 1.0).abs() < 1e-9,
        "{}",
        measurement.independence
    );
    for fit in &measurement.faces {
        assert!(
            fit.rms_m() < 1e-9,
            "face {}: rms {:e} m",
            fit.face,
            fit.rms_m()
        );
        assert!(
            fit.points_used() >= 500,
            "face {}: {} points",
            fit.face,
            fit.points_used()
        );
        // Every selected point is inside its face's shrunk rectangle: no neighbour mixed in.
        let face = [&block.top, &block.front, &block.left]
            .into_iter()
            .find(|f| f.name() == fit.face)
            .unwrap_or_else(|| panic!("unknown face {}", fit.face));
        let worst_m = fit
            .points_m
            .iter()
            .map(|p| face.plane().distance_m(p).abs())
            .fold(0.0, f64::max);
        assert!(
            worst_m < 1e-9,
            "face {}: a point {worst_m:e} m off its plane",
            fit.face
        );
    }
    let names: Vec<&str> = measurement.faces.iter().map(|f| f.face.as_str()).collect();
    assert_eq!(names, ["top", "front", "left"]);
}

#[test]
fn corner_with_10_mm_noise_is_within_3_mm() {
    let block = Block::placed();
    let cloud_m = noisy(&block.cloud_m(), 0.010, &mut XorShift64::new(2024));
    let measurement = measured(&block.corner(), &cloud_m);
    let error_m = (measurement.measured_m - block.corner_m).norm();
    let summary: Vec<String> = measurement
        .faces
        .iter()
        .map(|f| {
            format!(
                "{}: {} pts, rms {:.2} mm",
                f.face,
                f.points_used(),
                f.rms_m() * 1e3
            )
        })
        .collect();
    println!(
        "corner error {:.3} mm; {}",
        error_m * 1e3,
        summary.join("; ")
    );
    assert!(
        error_m < 0.003,
        "corner off by {:.3} mm ({summary:?})",
        error_m * 1e3
    );
}

#[test]
fn edge_point_is_the_point_of_the_line_nearest_the_nominal() {
    let block = Block::placed();
    // Nominal a little off the top-front edge, 5 cm along it.
    let nominal_m = block.map_from_block * Point3::new(0.01, 0.05, 0.295);
    let feature = ReferenceFeature::edge("B", [block.top.clone(), block.front.clone()], nominal_m);
    let measurement = measured(&feature, &block.cloud_m());
    assert_eq!(measurement.kind, FeatureKind::Edge);
    let expected_m = block.map_from_block * Point3::new(0.0, 0.05, 0.3);
    println!(
        "edge point error {:.2e} m",
        (measurement.measured_m - expected_m).norm()
    );
    assert_point_near(&measurement.measured_m, &expected_m, 1e-6, "edge point B");
    let offset_error_m = (measurement.offset_from_nominal_m() - (expected_m - nominal_m)).norm();
    assert!(
        offset_error_m < 1e-6,
        "offset from nominal off by {offset_error_m:e} m"
    );
}

#[test]
fn a_face_without_points_is_unsupported_and_named() {
    let block = Block::placed();
    let cloud_m: Vec<Point3<f64>> = [&block.top, &block.front, &block.floor]
        .iter()
        .flat_map(|face| sample_face(face, SPACING_M))
        .collect();
    let err = measure_reference(&block.corner(), &cloud_m, &MeasureConfig::default()).err();
    assert_eq!(
        err,
        Some(ReferenceError::UnsupportedFace {
            reference: "A".into(),
            face: "left".into(),
            points: 0,
            needed: 12
        })
    );
    let message = err.map(|e| e.to_string()).unwrap_or_default();
    assert!(
        message.contains("'A'") && message.contains("'left'"),
        "{message}"
    );
}

#[test]
fn a_single_scan_line_across_a_face_is_a_degenerate_face_fit() {
    let block = Block::placed();
    let mut cloud_m: Vec<Point3<f64>> = [&block.top, &block.front, &block.floor]
        .iter()
        .flat_map(|face| sample_face(face, SPACING_M))
        .collect();
    // The left face seen by one scan line only: 20 points along x at mid height.
    cloud_m.extend(
        (0..20).map(|i| block.map_from_block * Point3::new(0.03 + 0.01 * f64::from(i), 0.0, 0.15)),
    );
    let err = measure_reference(&block.corner(), &cloud_m, &MeasureConfig::default()).err();
    assert!(
        matches!(&err, Some(ReferenceError::FaceFit { face, .. }) if face == "left"),
        "{err:?}"
    );
}

#[test]
fn parallel_faces_do_not_make_a_corner() {
    let block = Block::placed();
    let feature = ReferenceFeature::corner(
        "C",
        [block.top.clone(), block.front.clone(), block.floor.clone()],
        block.corner_m,
    );
    match measure_reference(&feature, &block.cloud_m(), &MeasureConfig::default()) {
        Err(ReferenceError::NearlyParallel {
            reference,
            independence,
            ..
        }) => {
            assert_eq!(reference, "C");
            assert!(independence < 1e-9, "independence {independence:e}");
        }
        other => panic!("expected NearlyParallel, got {other:?}"),
    }
}

#[test]
fn bad_face_count_nominal_or_config_are_errors() {
    let block = Block::placed();
    let cloud_m = block.cloud_m();
    let mut feature = block.corner();
    feature.faces.push(block.floor.clone());
    assert_eq!(
        measure_reference(&feature, &cloud_m, &MeasureConfig::default()).err(),
        Some(ReferenceError::FaceCount {
            reference: "A".into(),
            count: 4
        })
    );
    let mut feature = block.corner();
    feature.nominal_m.x = f64::INFINITY;
    assert!(matches!(
        measure_reference(&feature, &cloud_m, &MeasureConfig::default()),
        Err(ReferenceError::NonFiniteNominal { .. })
    ));
    let config = MeasureConfig {
        band_m: 0.0,
        ..MeasureConfig::default()
    };
    let err = measure_reference(&block.corner(), &cloud_m, &config).err();
    assert!(
        matches!(&err, Some(ReferenceError::Config { source, .. }) if source.field == "band_m"),
        "{err:?}"
    );
}

#[test]
fn tight_radius_leaves_faces_unsupported() {
    let block = Block::placed();
    let config = MeasureConfig {
        radius_m: 0.01,
        ..MeasureConfig::default()
    };
    let err = measure_reference(&block.corner(), &block.cloud_m(), &config).err();
    // Within 1 cm of the corner every point is inside a 2 cm edge margin.
    assert!(
        matches!(&err, Some(ReferenceError::UnsupportedFace { face, points: 0, .. }) if face == "top"),
        "{err:?}"
    );
}

#[test]
fn corner_error_converts_to_the_crate_error() {
    let block = Block::placed();
    let result: crate::Result<Point3<f64>> = (|| {
        let measurement = measure_reference(&block.corner(), &[], &MeasureConfig::default())?;
        Ok(measurement.measured_m)
    })();
    let message = result.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(message.contains("face 'top' has 0 points"), "{message}");
}
