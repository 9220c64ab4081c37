//! The rectangular region of interest of a face.

use nalgebra::{Point3, Unit, Vector3};

use super::{face, unit};
use crate::evaluation::{Face, FaceError};

/// A 1 m x 0.6 m face in the plane z = 0.5, u along x, v along y.
fn table() -> Face {
    face(
        "table",
        Point3::new(2.0, 0.0, 0.5),
        unit(0.0, 0.0, 1.0),
        unit(1.0, 0.0, 0.0),
        0.5,
        0.3,
    )
}

#[test]
fn select_keeps_points_in_band_inside_the_shrunk_rectangle_and_radius() {
    let points_m = [
        Point3::new(2.0, 0.0, 0.5),   // 0: centre
        Point3::new(2.0, 0.0, 0.529), // 1: inside the 3 cm band
        Point3::new(2.0, 0.0, 0.469), // 2: below the band
        Point3::new(2.47, 0.0, 0.5),  // 3: 3 cm from the u edge, inside 2 cm margin
        Point3::new(2.49, 0.0, 0.5),  // 4: 1 cm from the u edge: in the margin
        Point3::new(2.0, -0.29, 0.5), // 5: 1 cm from the v edge: in the margin
        Point3::new(2.0, 0.27, 0.5),  // 6: 3 cm from the v edge
        Point3::new(2.6, 0.0, 0.5),   // 7: outside the rectangle
        Point3::new(1.55, 0.2, 0.5),  // 8: inside, 0.49 m from the centre
    ];
    let selected = |around| table().select(&points_m, 0.03, 0.02, around);
    let expected: Vec<Point3<f64>> = [0, 1, 3, 6, 8].iter().map(|&i| points_m[i]).collect();
    assert_eq!(selected(None), expected);
    let near: Vec<Point3<f64>> = [0, 1, 3, 6].iter().map(|&i| points_m[i]).collect();
    assert_eq!(selected(Some((Point3::new(2.0, 0.0, 0.5), 0.48))), near);
    // Bounds are inclusive: a point exactly at the band edge counts.
    assert_eq!(
        table()
            .select(&[Point3::new(2.0, 0.0, 0.75)], 0.25, 0.0, None)
            .len(),
        1
    );
}

#[test]
fn select_degenerate_settings_give_no_points() {
    let points_m = [Point3::new(2.0, 0.0, 0.5)];
    assert!(
        table().select(&points_m, 0.03, 0.31, None).is_empty(),
        "margin beyond half v"
    );
    assert!(
        table().select(&points_m, -0.01, 0.0, None).is_empty(),
        "negative band"
    );
    assert!(
        table().select(&points_m, f64::NAN, 0.0, None).is_empty(),
        "NaN band"
    );
    let far = Some((Point3::new(2.0, 0.0, 0.5), f64::NAN));
    assert!(
        table().select(&points_m, 0.03, 0.0, far).is_empty(),
        "NaN radius"
    );
}

#[test]
fn v_axis_is_normal_cross_u() {
    let riser = face(
        "riser",
        Point3::origin(),
        unit(-1.0, 0.0, 0.0),
        unit(0.0, 1.0, 0.0),
        0.4,
        0.04,
    );
    assert!((riser.v_axis().into_inner() - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
}

#[test]
fn try_new_refuses_what_is_not_a_rectangle() {
    let z = unit(0.0, 0.0, 1.0);
    let tilted_u = unit(1.0, 0.0, 0.01);
    let err = Face::try_new("f", Point3::origin(), z, tilted_u, 0.5, 0.5).err();
    assert!(
        matches!(&err, Some(FaceError::AxisNotInPlane { face, .. }) if face == "f"),
        "{err:?}"
    );
    let err = Face::try_new("f", Point3::origin(), z, unit(1.0, 0.0, 0.0), 0.5, 0.0).err();
    assert!(
        matches!(err, Some(FaceError::InvalidExtent { .. })),
        "{err:?}"
    );
    let nan = Unit::new_unchecked(Vector3::new(f64::NAN, 0.0, 0.0));
    let err = Face::try_new("f", Point3::origin(), z, nan, 0.5, 0.5).err();
    assert!(matches!(err, Some(FaceError::NonFinite { .. })), "{err:?}");
}
