//! Synthetic scenes: the paper's corridor (two walls 2 m apart with boxes against them,
//! Fig. 10) as a sampled point set and as a ray-cast level scan, and a 3-d room.

use nalgebra::{Isometry3, Point2, Point3, Vector2};

/// Corridor walls at y = ±1 m; boxes against them as (x_min, x_max, depth from the wall)
/// and the wall's side (+1 for y = +1).
const BOXES: [(f64, f64, f64, f64); 3] = [
    (-1.6, -1.2, 0.3, 1.0),
    (0.9, 1.3, 0.25, -1.0),
    (2.0, 2.5, 0.35, 1.0),
];

/// Points every `spacing_m` along the corridor's walls for x in [-3, 3] m and along the
/// exposed faces of its boxes, in the plane z = `z_m`. About 600 points at 2.5 cm.
pub(super) fn corridor_points(z_m: f64, spacing_m: f64) -> Vec<Point3<f64>> {
    let mut points_m = Vec::new();
    let mut segment = |from: Point2<f64>, to: Point2<f64>| {
        let steps = ((to - from).norm() / spacing_m).round().max(1.0) as usize;
        for i in 0..steps {
            let p = from + (to - from) * (i as f64 / steps as f64);
            points_m.push(Point3::new(p.x, p.y, z_m));
        }
    };
    for side in [1.0, -1.0] {
        let mut x = -3.0;
        for &(x_min, x_max, depth, box_side) in BOXES.iter().filter(|b| b.3 == side) {
            segment(Point2::new(x, side), Point2::new(x_min, side));
            let inner = side - box_side * depth;
            segment(Point2::new(x_min, side), Point2::new(x_min, inner));
            segment(Point2::new(x_min, inner), Point2::new(x_max, inner));
            segment(Point2::new(x_max, inner), Point2::new(x_max, side));
            x = x_max;
        }
        segment(Point2::new(x, side), Point2::new(3.0, side));
    }
    points_m
}

/// The corridor's surfaces as 2-d segments (walls from x = -6 to 9 m, every box face).
fn corridor_segments() -> Vec<(Point2<f64>, Point2<f64>)> {
    let mut segments = vec![
        (Point2::new(-6.0, 1.0), Point2::new(9.0, 1.0)),
        (Point2::new(-6.0, -1.0), Point2::new(9.0, -1.0)),
    ];
    for &(x_min, x_max, depth, side) in &BOXES {
        let inner = side - side * depth;
        let corners = [
            Point2::new(x_min, side),
            Point2::new(x_min, inner),
            Point2::new(x_max, inner),
            Point2::new(x_max, side),
        ];
        segments.extend(corners.windows(2).map(|w| (w[0], w[1])));
    }
    segments
}

/// A level scan of the corridor like the URG-04LX's: 683 beams over 240 deg, 4 m range,
/// from `world_from_laser` (whose z, roll and pitch are ignored: the scan is level); the
/// returns in the laser frame (z = 0), m. Beams along the corridor find nothing in range.
pub(super) fn corridor_scan(world_from_laser: &Isometry3<f64>) -> Vec<Point3<f64>> {
    ray_cast(world_from_laser, &corridor_segments(), 4.0)
}

/// The same scan with the corridor closed by end walls at x = -6 m and 9 m and no range
/// limit: all 683 beams return, the size of a full scan.
pub(super) fn closed_corridor_scan(world_from_laser: &Isometry3<f64>) -> Vec<Point3<f64>> {
    let mut segments = corridor_segments();
    segments.push((Point2::new(-6.0, -1.0), Point2::new(-6.0, 1.0)));
    segments.push((Point2::new(9.0, -1.0), Point2::new(9.0, 1.0)));
    ray_cast(world_from_laser, &segments, f64::INFINITY)
}

/// The returns of 683 beams over 240 deg from `world_from_laser` on `segments` within
/// `max_range_m`, in the laser frame, m.
fn ray_cast(
    world_from_laser: &Isometry3<f64>,
    segments: &[(Point2<f64>, Point2<f64>)],
    max_range_m: f64,
) -> Vec<Point3<f64>> {
    const BEAMS: usize = 683;
    let fov_rad = 240_f64.to_radians();
    let origin = Point2::new(
        world_from_laser.translation.x,
        world_from_laser.translation.y,
    );
    let (_, _, yaw_rad) = world_from_laser.rotation.euler_angles();
    (0..BEAMS)
        .filter_map(|beam| {
            let angle_rad = -0.5 * fov_rad + fov_rad * beam as f64 / (BEAMS - 1) as f64;
            let direction = Vector2::new((yaw_rad + angle_rad).cos(), (yaw_rad + angle_rad).sin());
            let range_m = segments
                .iter()
                .filter_map(|(a, b)| ray_hit_m(&origin, &direction, a, b))
                .fold(f64::INFINITY, f64::min);
            (range_m <= max_range_m)
                .then(|| Point3::new(range_m * angle_rad.cos(), range_m * angle_rad.sin(), 0.0))
        })
        .collect()
}

/// Distance along the ray `origin + t direction` to the segment a-b, if it hits.
fn ray_hit_m(
    origin: &Point2<f64>,
    direction: &Vector2<f64>,
    a: &Point2<f64>,
    b: &Point2<f64>,
) -> Option<f64> {
    let edge = b - a;
    let denominator = direction.perp(&edge);
    if denominator.abs() < 1e-12 {
        return None;
    }
    let offset = a - origin;
    let t = offset.perp(&edge) / denominator;
    let s = offset.perp(direction) / denominator;
    (t > 0.0 && (0.0..=1.0).contains(&s)).then_some(t)
}

/// A 4 m x 3 m x 2 m room (floor, four walls, no ceiling) with a 0.6 m x 0.4 m x 0.5 m box
/// on the floor off-centre, sampled on a grid of `spacing_m`.
pub(super) fn room_points(spacing_m: f64) -> Vec<Point3<f64>> {
    let mut points_m = Vec::new();
    let mut rectangle =
        |corner: Point3<f64>, u: nalgebra::Vector3<f64>, v: nalgebra::Vector3<f64>| {
            let (nu, nv) = (
                (u.norm() / spacing_m).round() as usize,
                (v.norm() / spacing_m).round() as usize,
            );
            for i in 0..=nu {
                for j in 0..=nv {
                    points_m.push(corner + u * (i as f64 / nu as f64) + v * (j as f64 / nv as f64));
                }
            }
        };
    use nalgebra::Vector3 as V;
    rectangle(
        Point3::new(-2.0, -1.5, 0.0),
        V::new(4.0, 0.0, 0.0),
        V::new(0.0, 3.0, 0.0),
    );
    rectangle(
        Point3::new(-2.0, -1.5, 0.0),
        V::new(4.0, 0.0, 0.0),
        V::new(0.0, 0.0, 2.0),
    );
    rectangle(
        Point3::new(-2.0, 1.5, 0.0),
        V::new(4.0, 0.0, 0.0),
        V::new(0.0, 0.0, 2.0),
    );
    rectangle(
        Point3::new(-2.0, -1.5, 0.0),
        V::new(0.0, 3.0, 0.0),
        V::new(0.0, 0.0, 2.0),
    );
    rectangle(
        Point3::new(2.0, -1.5, 0.0),
        V::new(0.0, 3.0, 0.0),
        V::new(0.0, 0.0, 2.0),
    );
    let box_corner = Point3::new(0.4, -0.7, 0.0);
    rectangle(box_corner, V::new(0.6, 0.0, 0.0), V::new(0.0, 0.0, 0.5));
    rectangle(box_corner, V::new(0.0, 0.4, 0.0), V::new(0.0, 0.0, 0.5));
    rectangle(
        box_corner + V::new(0.0, 0.0, 0.5),
        V::new(0.6, 0.0, 0.0),
        V::new(0.0, 0.4, 0.0),
    );
    points_m
}
