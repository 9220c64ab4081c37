//! The figures a mapped run is measured by: trajectory error, map error and each
//! obstacle face's position, as plain functions of placed and true values.

use crawler_robot::evaluation::{Face, fit_plane_robust};
use nalgebra::{Isometry3, Point3};

use crate::formats::report::FaceError;

/// Half thickness of an obstacle face's region of interest, m: the map's error there is
/// odometry drift plus noise, a few centimetres.
const FACE_BAND_M: f64 = 0.08;
/// Margin from the face's edges, m.
const FACE_MARGIN_M: f64 = 0.03;

/// Root mean square of `values`; 0 for none.
pub fn rms(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt()
}

/// The `fraction` (0..=1) percentile of `values` by the nearest-rank-below rule (the
/// value at index `floor(n * fraction)` of the sorted values, the largest if beyond);
/// 0 for none.
pub fn percentile(values: &[f64], fraction: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let index = (sorted.len() as f64 * fraction) as usize;
    sorted.get(index).or(sorted.last()).copied().unwrap_or(0.0)
}

/// Spearman's rank correlation of the pairs `(a[i], b[i])`: Pearson's correlation of
/// their ranks, ties sharing their mean rank. `None` for fewer than 3 pairs, lengths that
/// differ, a non-finite value, or a side whose values are all equal.
pub fn spearman(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.len() != b.len() || a.len() < 3 || a.iter().chain(b).any(|v| !v.is_finite()) {
        return None;
    }
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let mean = (n - 1.0) / 2.0;
    let (mut covariance, mut va, mut vb) = (0.0, 0.0, 0.0);
    for (x, y) in ra.iter().zip(&rb) {
        covariance += (x - mean) * (y - mean);
        va += (x - mean).powi(2);
        vb += (y - mean).powi(2);
    }
    (va > 0.0 && vb > 0.0).then(|| covariance / (va * vb).sqrt())
}

/// The rank of each of `values` from 0, ties at their mean rank.
fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let mut ranks = vec![0.0; values.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start;
        while end + 1 < order.len() && values[order[end + 1]] == values[order[start]] {
            end += 1;
        }
        for &index in &order[start..=end] {
            ranks[index] = (start + end) as f64 / 2.0;
        }
        start = end + 1;
    }
    ranks
}

/// Each placed base_link position's distance from the true one, m, scan by scan.
pub fn position_errors_m(
    placed_map_from_base: &[Isometry3<f64>],
    true_map_from_base: &[Isometry3<f64>],
) -> Vec<f64> {
    placed_map_from_base
        .iter()
        .zip(true_map_from_base)
        .map(|(placed, truth)| (placed.translation.vector - truth.translation.vector).norm())
        .collect()
}

/// The absolute trajectory error (RMS of the position errors), mm.
pub fn ate_rms_mm(
    placed_map_from_base: &[Isometry3<f64>],
    true_map_from_base: &[Isometry3<f64>],
) -> f64 {
    rms(&position_errors_m(placed_map_from_base, true_map_from_base)) * 1e3
}

/// Where the map puts `face`: the plane fitted to the map's `points` near it, against the
/// true face (both map frame). The normal is reported only when the points spread over
/// the face well beyond their scatter off it: points along one or two scan lines place
/// the face (their centroid) but do not orient it.
pub fn face_error(face: &Face, points: &[Point3<f64>]) -> FaceError {
    let selected = face.select(points, FACE_BAND_M, FACE_MARGIN_M, None);
    match fit_plane_robust(&selected, 5, 3.0) {
        Ok(fit) => {
            let plane = fit.fit.plane.oriented_like(&face.normal());
            let offset_m = face.normal().dot(&(fit.fit.centroid_m - face.center_m()));
            let oriented = fit.fit.is_oriented();
            FaceError {
                face: face.name().to_owned(),
                offset_mm: Some(offset_m * 1e3),
                angle_deg: oriented.then(|| {
                    plane
                        .normal
                        .dot(&face.normal())
                        .clamp(-1.0, 1.0)
                        .acos()
                        .to_degrees()
                }),
                points: fit.fit.count,
                missing: (!oriented).then(|| {
                    format!(
                        "its points do not spread over the face (spread ratio {:.1e}, thickness \
                         ratio {:.2}): placed, not oriented",
                        fit.fit.aspect_ratio, fit.fit.thickness_ratio
                    )
                }),
            }
        }
        Err(err) => FaceError {
            face: face.name().to_owned(),
            offset_mm: None,
            angle_deg: None,
            points: selected.len(),
            missing: Some(err.to_string()),
        },
    }
}
