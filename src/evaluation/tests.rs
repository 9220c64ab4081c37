//! The evaluation's pieces on values small enough to check by hand.

use crawler_robot::evaluation::Face;
use nalgebra::{Isometry3, Point3, Unit, Vector3};

use super::metrics::{face_error, position_errors_m};
use super::*;

#[test]
fn rms_and_percentile_follow_their_definitions() {
    assert_eq!(rms(&[]), 0.0);
    assert!((rms(&[3.0, 4.0]) - (12.5f64).sqrt()).abs() < 1e-12);
    let values: Vec<f64> = (1..=20).rev().map(f64::from).collect();
    // floor(20 * 0.95) = 19: the largest of 20 sorted values.
    assert_eq!(percentile(&values, 0.95), 20.0);
    assert_eq!(percentile(&values, 0.5), 11.0);
    assert_eq!(percentile(&[], 0.95), 0.0);
    assert_eq!(percentile(&[2.0], 1.0), 2.0);
}

#[test]
fn the_rank_correlation_follows_its_definition() {
    let a = [1.0, 2.0, 3.0, 4.0, 5.0];
    // Any increasing function of a ranks alike, any decreasing one opposite.
    let up = a.map(|x: f64| x.exp());
    let down = a.map(|x| -x * x);
    assert_eq!(spearman(&a, &up), Some(1.0));
    assert_eq!(spearman(&a, &down), Some(-1.0));
    // Ranks 0 1 2 3 4 against 1 0 2 4 3 (a textbook case): 1 - 6 * 4 / (5 * 24) = 0.8.
    let swapped = [2.0, 1.0, 3.0, 5.0, 4.0];
    let rho = spearman(&a, &swapped).expect("defined");
    assert!((rho - 0.8).abs() < 1e-12, "rho {rho}");
    // Ties share their mean rank: [1, 1, 2] has ranks 0.5 0.5 2.
    let rho = spearman(&[1.0, 1.0, 2.0], &[1.0, 2.0, 3.0]).expect("defined");
    assert!((rho - 0.866_025_403_784_438_6).abs() < 1e-12, "rho {rho}");
    assert_eq!(spearman(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]), None);
    assert_eq!(spearman(&[1.0, 2.0], &[1.0, 2.0]), None);
    assert_eq!(spearman(&[1.0, f64::NAN, 3.0], &[1.0, 2.0, 3.0]), None);
}

#[test]
fn the_trajectory_error_is_the_rms_of_the_position_errors() {
    let truth = [
        Isometry3::translation(0.0, 0.0, 0.0),
        Isometry3::translation(1.0, 0.0, 0.0),
    ];
    let placed = [
        Isometry3::translation(0.003, 0.004, 0.0),
        Isometry3::translation(1.0, 0.0, 0.012),
    ];
    let errors = position_errors_m(&placed, &truth);
    assert!((errors[0] - 0.005).abs() < 1e-12 && (errors[1] - 0.012).abs() < 1e-12);
    let ate = ate_rms_mm(&placed, &truth);
    let expected = ((25.0 + 144.0) / 2.0f64).sqrt();
    assert!(
        (ate - expected).abs() < 1e-9,
        "ATE {ate} mm, expected {expected}"
    );
}

fn wall(name: &str, x_m: f64) -> Face {
    Face::try_new(
        name,
        Point3::new(x_m, 0.0, 0.5),
        Unit::new_normalize(Vector3::new(-1.0, 0.0, 0.0)),
        Unit::new_normalize(Vector3::new(0.0, 1.0, 0.0)),
        1.0,
        0.5,
    )
    .expect("a valid face")
}

#[test]
fn a_face_is_placed_and_oriented_from_points_spread_over_it() {
    let face = wall("wall:-x", 2.0);
    // A 5 mm offset toward the robot, over a grid on the face.
    let points: Vec<Point3<f64>> = (0..20)
        .flat_map(|i| {
            (0..10).map(move |j| {
                Point3::new(1.995, -0.9 + 0.09 * f64::from(i), 0.1 + 0.08 * f64::from(j))
            })
        })
        .collect();
    let error = face_error(&face, &points);
    let offset = error.offset_mm.expect("placed");
    assert!((offset - 5.0).abs() < 1e-6, "offset {offset} mm");
    let angle = error.angle_deg.expect("oriented");
    assert!(angle < 1e-6, "angle {angle} deg");
    assert_eq!(error.points, 200);
    // Two scan lines 1 cm apart across it: placed, not oriented.
    let line: Vec<Point3<f64>> = (0..40)
        .map(|i| {
            let z_m = if i % 2 == 0 { 0.295 } else { 0.305 };
            Point3::new(2.0, -0.9 + 0.045 * f64::from(i), z_m)
        })
        .collect();
    let error = face_error(&face, &line);
    assert!(
        error.offset_mm.is_some() && error.angle_deg.is_none(),
        "{error:?}"
    );
    assert!(error.missing.is_some_and(|m| m.contains("not oriented")));
}

#[test]
fn points_near_an_edge_shared_by_two_faces_are_left_out() {
    let back = wall("back:-x", 2.0);
    let floor = Face::try_new(
        "ground",
        Point3::new(1.0, 0.0, 0.0),
        Unit::new_normalize(Vector3::z()),
        Unit::new_normalize(Vector3::x()),
        1.0,
        1.0,
    )
    .expect("a valid face");
    let points = [
        Point3::new(1.99, 0.0, 0.01), // at the edge: within 30 mm of both
        Point3::new(1.99, 0.0, 0.4),  // on the wall only
        Point3::new(1.0, 0.0, 0.005), // on the floor only
    ];
    let seen = |position_m| SeenPoint {
        position_m,
        seen_from_m: Some(Point3::new(0.0, 0.0, 0.5)),
    };
    let kept = without_shared_edges(&points.map(seen), &[back.clone(), floor.clone()], 0.03);
    assert_eq!(kept, vec![points[1], points[2]]);
}

#[test]
fn a_face_counts_only_for_points_seen_from_its_front() {
    // A 20 mm slab: its underside seen from below, its top 20 mm above within the band.
    let face = |name: &str, z: f64, up: bool| {
        Face::try_new(
            name,
            Point3::new(0.0, 0.0, z),
            Unit::new_normalize(Vector3::z() * if up { 1.0 } else { -1.0 }),
            Unit::new_normalize(Vector3::x()),
            1.0,
            1.0,
        )
        .expect("a valid face")
    };
    let (under, top) = (face("roof:-z", 0.40, false), face("roof:+z", 0.42, true));
    let from_below = SeenPoint {
        position_m: Point3::new(0.1, 0.0, 0.401),
        seen_from_m: Some(Point3::new(0.0, 0.0, 0.2)),
    };
    let unknown_origin = SeenPoint {
        seen_from_m: None,
        ..from_below
    };
    let kept = without_shared_edges(&[from_below, unknown_origin], &[under, top], 0.03);
    assert_eq!(
        kept,
        vec![from_below.position_m],
        "seen from below: the underside's"
    );
}

/// The scenario `text`, read as if it were a file in `scenarios/` (its paths relative to it).
fn inline_scenario(text: &str) -> crawler_sim::scenario::Scenario {
    let source = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/inline.toml");
    crawler_sim::scenario::Scenario::from_toml_str(text, &source).expect("a valid scenario")
}

/// A 0.4 m cube on the ground, judged in a region around it.
fn cube_scene() -> (
    crawler_sim::scenario::Scenario,
    crawler_sim::scenario::Region,
) {
    let text = "name = \"cube\"\n[robot]\nurdf = \"../urdf/crawler.urdf\"\n\
                [[scene.box]]\nname = \"cube\"\nsize_m = [0.4, 0.4, 0.4]\ncenter_m = [1.0, 0.0, 0.2]\n";
    let scenario = inline_scenario(text);
    let region = crawler_sim::scenario::Region {
        min: [0.6, -0.4, -0.01],
        max: [1.4, 0.4, 0.5],
    };
    (scenario, region)
}

#[test]
fn only_exposed_face_area_inside_the_region_is_gridded() {
    let (scenario, region) = cube_scene();
    let grids = face_grids(&scenario, &region);
    let area = |name: &str| {
        grids
            .iter()
            .find(|g| g.face.to_string() == name)
            .map_or(0.0, FaceGrid::area_m2)
    };
    // The ground: 0.8 x 0.8 m minus the cube's 0.4 x 0.4 m footprint.
    assert!(
        (area("ground") - (0.64 - 0.16)).abs() < 1e-9,
        "{}",
        area("ground")
    );
    assert!((area("cube:+z") - 0.16).abs() < 1e-9, "{}", area("cube:+z"));
    assert!((area("cube:-x") - 0.16).abs() < 1e-9, "{}", area("cube:-x"));
    assert_eq!(area("cube:-z"), 0.0, "the underside rests on the ground");
}

#[test]
fn a_point_covers_the_face_it_lies_on_and_even_points_have_an_even_density() {
    let (scenario, region) = cube_scene();
    let grids = face_grids(&scenario, &region);
    // Points 5 mm apart over the cube's front face (x = 0.8), down to 2 mm above the floor.
    let points: Vec<Point3<f64>> = (0..80)
        .flat_map(|i| (0..80).map(move |j| (i, j)))
        .map(|(i, j)| {
            Point3::new(
                0.8,
                -0.2 + 0.0025 + 0.005 * f64::from(i),
                0.002 + 0.005 * f64::from(j),
            )
        })
        .filter(|p| p.z < 0.4)
        .collect();
    let on_faces = points_on_faces(&grids, &points);
    let coverage = evaluate_coverage(&grids, &on_faces);
    let face = |name: &str| {
        coverage
            .faces
            .iter()
            .find(|f| f.face == name)
            .unwrap_or_else(|| panic!("{name} judged"))
    };
    assert_eq!(face("cube:-x").covered, 1.0);
    assert_eq!(face("cube:-x").points, points.len());
    assert_eq!(
        face("ground").covered,
        0.0,
        "the wall's foot is not the floor"
    );
    let density = face("cube:-x").density.expect("points on the face");
    // 100 points in each 50 mm cell: 40000 per m2, the same everywhere.
    assert!(
        (density.median_per_m2 - 40_000.0).abs() < 1e-6,
        "{density:?}"
    );
    assert!(
        density.cv < 1e-9 && (density.peak_to_median - 1.0).abs() < 1e-9,
        "{density:?}"
    );
    // The front face of the exposed ground (0.48 m2), top (0.16) and four sides (0.64).
    let whole = coverage.scene.covered;
    assert!(
        (whole - 0.16 / (0.48 + 0.16 + 0.64)).abs() < 1e-9,
        "{whole}"
    );
}

#[test]
fn a_mesh_resting_on_a_face_covers_what_it_rests_on() {
    // A 1 x 1 m slab 0.1 m thick, and the chamfered block (0.3 x 0.6 m) standing on it.
    let text = "name = \"t\"\n[robot]\nurdf = \"../urdf/crawler.urdf\"\n\
                [[scene.box]]\nname = \"slab\"\nsize_m = [1.0, 1.0, 0.1]\ncenter_m = [1.0, 0.0, 0.05]\n\
                [[scene.mesh]]\nname = \"block\"\nfile = \"meshes/block.obj\"\n\
                position_m = [1.0, 0.0, 0.1]\n";
    let scenario = inline_scenario(text);
    let region = crawler_sim::scenario::Region {
        min: [0.4, -0.6, -0.01],
        max: [1.6, 0.6, 0.5],
    };
    let grids = face_grids(&scenario, &region);
    let area = |name: &str| {
        grids
            .iter()
            .find(|g| g.face.to_string() == name)
            .map_or(0.0, FaceGrid::area_m2)
    };
    // 1 m^2 less the block's 0.18 m^2 footprint, to a grid cell along its border.
    let slab_top = area("slab:+z");
    assert!(
        (slab_top - 0.82).abs() < 0.02,
        "the slab's exposed top: {slab_top} m^2"
    );
}

#[test]
fn a_curved_face_is_judged_on_its_triangles() {
    // A ridge along y: 0.1 m high at x = 1.0, down to the floor 0.2 m either side; each
    // slope 0.2236 m across and 0.2 m along y.
    let text = "name = \"t\"\n[robot]\nurdf = \"../urdf/crawler.urdf\"\n\
                [[scene.heightmap]]\nname = \"ridge\"\nheights_m = [[0.0, 0.1, 0.0], [0.0, 0.1, 0.0]]\n\
                size_x_m = 0.4\nsize_y_m = 0.2\ncenter_m = [1.0, 0.0, 0.0]\n";
    let scenario = inline_scenario(text);
    let region = crawler_sim::scenario::Region {
        min: [0.7, -0.2, -0.01],
        max: [1.3, 0.2, 0.3],
    };
    let grids = face_grids(&scenario, &region);
    let ridge = grids
        .iter()
        .find(|g| g.face.to_string() == "heightmap:ridge")
        .expect("the ridge is judged as a curved face");
    let slopes_m2 = 2.0 * (0.2f64.powi(2) + 0.1f64.powi(2)).sqrt() * 0.2;
    assert!(
        (ridge.area_m2() - slopes_m2).abs() < 1e-6,
        "ridge area {} m2, its slopes {slopes_m2} m2",
        ridge.area_m2()
    );
    let on_ridge = |lift_m: f64| -> Vec<Point3<f64>> {
        (0..=100)
            .flat_map(|i| (0..=50).map(move |j| (i, j)))
            .map(|(i, j)| {
                let x = 0.8 + 0.004 * f64::from(i);
                let z = 0.1 * (1.0 - (x - 1.0).abs() / 0.2);
                Point3::new(x, -0.1 + 0.004 * f64::from(j), z + lift_m)
            })
            .collect()
    };
    let index = grids
        .iter()
        .position(|g| g.face.to_string() == "heightmap:ridge")
        .expect("the ridge");
    let judged = |points: &[Point3<f64>]| {
        let on_faces = points_on_faces(&grids, points);
        let coverage = evaluate_coverage(&grids, &on_faces);
        let ridge = coverage.faces.iter().find(|f| f.face == "heightmap:ridge");
        (ridge.map_or(0.0, |f| f.covered), on_faces[index].len())
    };
    // Only the points along its foot, on the floor as well, may go to the floor instead.
    let (on, points) = judged(&on_ridge(0.0));
    assert!(
        on > 0.99 && points >= 101 * 51 - 2 * 51,
        "points on it: covered {on}, {points} of {} points given to it",
        101 * 51
    );
    let (off, points) = judged(&on_ridge(0.02));
    assert!(
        off == 0.0 && points == 0,
        "20 mm above it: covered {off}, {points} points given to it"
    );
}
