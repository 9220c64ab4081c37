//! The k-d tree answers as a brute-force search does, also for the sets a scan gives: all
//! points at one height, long runs sharing a coordinate, and coincident points.

use nalgebra::Point3;

use super::XorShift64;
use crate::mapping::nearest::NearestPoints;

/// A levelled scan's kind of set: a wall at x = 2 m (one x for 200 points), a floor row
/// at y = -1 m, 40 copies of one point, all at z = 0.
fn awkward_points() -> Vec<Point3<f64>> {
    let wall = (0..200).map(|i| Point3::new(2.0, -1.0 + 0.01 * f64::from(i), 0.0));
    let row = (0..150).map(|i| Point3::new(-1.0 + 0.02 * f64::from(i), -1.0, 0.0));
    let copies = std::iter::repeat_n(Point3::new(0.5, 0.5, 0.0), 40);
    wall.chain(row).chain(copies).collect()
}

#[test]
fn the_tree_agrees_with_brute_force_on_a_levelled_scan_with_duplicates() {
    let points_m = awkward_points();
    let tree = NearestPoints::new(&points_m).expect("the tree builds");
    let mut rng = XorShift64::new(5);
    let mut worst_m: f64 = 0.0;
    for _ in 0..2000 {
        let query_m = Point3::new(
            rng.between(-1.5, 2.5),
            rng.between(-1.5, 1.5),
            rng.between(-0.1, 0.1),
        );
        let (index, distance_sq_m2) = tree.nearest(&query_m).expect("an answer");
        let brute_m2 = points_m
            .iter()
            .map(|p| (p - query_m).norm_squared())
            .fold(f64::INFINITY, f64::min);
        assert!(
            ((points_m[index] - query_m).norm_squared() - distance_sq_m2).abs() < 1e-12,
            "the distance is not the returned point's"
        );
        worst_m = worst_m.max(distance_sq_m2.sqrt() - brute_m2.sqrt());
    }
    // The tree ranks in f32: a near-tie may go to a point a micrometre farther.
    assert!(
        worst_m < 1e-5,
        "nearest found up to {worst_m:.3e} m too far"
    );
}

#[test]
fn the_n_nearest_are_the_closest_by_brute_force() {
    let points_m = awkward_points();
    let tree = NearestPoints::new(&points_m).expect("the tree builds");
    let query_m = Point3::new(2.01, 0.003, 0.0);
    let found = tree.nearest_n(&query_m, 8);
    let mut distances_m: Vec<f64> = points_m.iter().map(|p| (p - query_m).norm()).collect();
    distances_m.sort_by(f64::total_cmp);
    let farthest_found_m = found
        .iter()
        .map(|&i| (points_m[i] - query_m).norm())
        .fold(0.0, f64::max);
    assert_eq!(found.len(), 8);
    assert!(
        farthest_found_m <= distances_m[7] + 1e-6,
        "8th nearest at {farthest_found_m} m, brute force {} m",
        distances_m[7]
    );
}
