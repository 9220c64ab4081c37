//! The paper's ways of measuring a reference point, as far as its figures and Table I show
//! them: the measured point is read off the cloud, either the cloud point nearest the
//! corner or edge where the scene places it (what a person clicking the corner of the
//! plotted cloud picks), or the point nearest it on one face: the end of the outermost scan
//! line that reaches that face, which on a face seen at a grazing angle lies a line's
//! spacing (up to 150 mm on the valley's far wall) short of the corner.

use nalgebra::Point3;

use super::Face;

/// The cloud point nearest `nominal_m` (map frame), if one lies within `search_radius_m`;
/// `None` for an empty neighbourhood. Non-finite points are never picked.
pub fn read_off_cloud(
    points_m: &[Point3<f64>],
    nominal_m: &Point3<f64>,
    search_radius_m: f64,
) -> Option<Point3<f64>> {
    nearest(points_m.iter(), nominal_m, search_radius_m)
}

/// The point of `points_m` (map frame) nearest `nominal_m` among those on `faces[on]`, if
/// one lies within `search_radius_m`: on a face means within `band_m` of its nominal
/// plane, inside its rectangle grown by the band, and nearer its plane than any other of
/// `faces` (the point's own face at the corner they share). `None` for no such point or
/// no face `on`.
pub fn read_on_face(
    points_m: &[Point3<f64>],
    faces: &[Face],
    on: usize,
    nominal_m: &Point3<f64>,
    search_radius_m: f64,
    band_m: f64,
) -> Option<Point3<f64>> {
    let face = faces.get(on)?;
    let plane_distance = |f: &Face, p: &Point3<f64>| f.normal().dot(&(p - f.center_m())).abs();
    let on_face = points_m.iter().filter(|p| {
        let d = *p - face.center_m();
        let own_m = plane_distance(face, p);
        own_m <= band_m
            && face.u_axis().dot(&d).abs() <= face.half_extent_u_m() + band_m
            && face.v_axis().dot(&d).abs() <= face.half_extent_v_m() + band_m
            && faces
                .iter()
                .enumerate()
                .all(|(i, other)| i == on || plane_distance(other, p) > own_m)
    });
    nearest(on_face, nominal_m, search_radius_m)
}

fn nearest<'a>(
    points_m: impl Iterator<Item = &'a Point3<f64>>,
    nominal_m: &Point3<f64>,
    search_radius_m: f64,
) -> Option<Point3<f64>> {
    points_m
        .map(|p| (p, (p - nominal_m).norm()))
        .filter(|(_, d)| d.is_finite() && *d <= search_radius_m)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(p, _)| *p)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Unit, Vector3};

    use super::*;

    fn face(name: &str, center: [f64; 3], normal: Vector3<f64>, u: Vector3<f64>) -> Face {
        Face::try_new(
            name,
            Point3::from(center),
            Unit::new_normalize(normal),
            Unit::new_normalize(u),
            0.5,
            0.5,
        )
        .expect("a face")
    }

    #[test]
    fn each_face_gives_its_own_nearest_point_to_the_corner() {
        // A floor z = 0 (x < 0) and a wall x = 0 (z > 0) meeting at the origin: floor
        // lines every 30 mm, wall lines every 150 mm, as a grazing view spaces them.
        let floor = face("floor", [-0.5, 0.0, 0.0], Vector3::z(), Vector3::x());
        let wall = face("wall", [0.0, 0.0, 0.5], -Vector3::x(), Vector3::y());
        let mut points: Vec<Point3<f64>> = (1..10)
            .map(|k| Point3::new(-0.03 * f64::from(k) + 0.01, 0.0, 0.001))
            .collect();
        points.extend((0..4).map(|k| Point3::new(-0.002, 0.0, 0.12 + 0.15 * f64::from(k))));
        let faces = [floor, wall];
        let corner = Point3::origin();
        let on_floor = read_on_face(&points, &faces, 0, &corner, 0.25, 0.03).expect("floor");
        let on_wall = read_on_face(&points, &faces, 1, &corner, 0.25, 0.03).expect("wall");
        assert!(
            (on_floor - Point3::new(-0.02, 0.0, 0.001)).norm() < 1e-12,
            "{on_floor}"
        );
        assert!(
            (on_wall - Point3::new(-0.002, 0.0, 0.12)).norm() < 1e-12,
            "{on_wall}"
        );
        assert_eq!(read_off_cloud(&points, &corner, 0.25), Some(on_floor));
        assert_eq!(read_on_face(&points, &faces, 2, &corner, 0.25, 0.03), None);
        assert_eq!(read_on_face(&points, &faces, 1, &corner, 0.1, 0.03), None);
    }
}
