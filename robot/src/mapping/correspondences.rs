//! Pairing source points with their nearest target points, and dropping the outliers.

use nalgebra::{Isometry3, Point3};

use super::OutlierRejection;
use super::nearest::NearestPoints;

/// A source point (moved into the target frame by the current estimate) and its nearest
/// target point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Correspondence {
    /// The source point in the target frame, m.
    pub(super) source_in_target_m: Point3<f64>,
    /// Its nearest target point, target frame, m.
    pub(super) target_m: Point3<f64>,
    /// The index of that target point.
    pub(super) target_index: usize,
    /// Their squared distance, m².
    pub(super) distance_sq_m2: f64,
}

/// Fills `pairs` with every source point whose nearest target point (after moving it by
/// `target_from_source`) is within `max_distance_m`.
pub(super) fn find_correspondences(
    pairs: &mut Vec<Correspondence>,
    tree: &NearestPoints,
    source_m: &[Point3<f64>],
    target_m: &[Point3<f64>],
    target_from_source: &Isometry3<f64>,
    max_distance_m: f64,
) {
    pairs.clear();
    let max_distance_sq_m2 = max_distance_m * max_distance_m;
    for source_point in source_m {
        let source_in_target_m = target_from_source * source_point;
        let Some((index, distance_sq_m2)) = tree.nearest(&source_in_target_m) else {
            continue;
        };
        if distance_sq_m2 <= max_distance_sq_m2
            && let Some(target_point) = target_m.get(index)
        {
            pairs.push(Correspondence {
                source_in_target_m,
                target_m: *target_point,
                target_index: index,
                distance_sq_m2,
            });
        }
    }
}

/// Keeps the correspondences `rejection` accepts (in no particular order).
pub(super) fn reject_outliers(pairs: &mut Vec<Correspondence>, rejection: &OutlierRejection) {
    let by_distance =
        |a: &Correspondence, b: &Correspondence| a.distance_sq_m2.total_cmp(&b.distance_sq_m2);
    match *rejection {
        OutlierRejection::None => {}
        OutlierRejection::Trimmed { keep_fraction } => {
            let keep = ((keep_fraction * pairs.len() as f64).ceil() as usize).min(pairs.len());
            if keep < pairs.len() {
                pairs.select_nth_unstable_by(keep, by_distance);
                pairs.truncate(keep);
            }
        }
        OutlierRejection::MedianMultiple { factor } => {
            if pairs.is_empty() {
                return;
            }
            let middle = pairs.len() / 2;
            let (_, median, _) = pairs.select_nth_unstable_by(middle, by_distance);
            let limit_sq_m2 = factor * factor * median.distance_sq_m2;
            pairs.retain(|pair| pair.distance_sq_m2 <= limit_sq_m2);
        }
    }
}

/// Root mean square of `residual_m` over `pairs`, m; 0 for none.
pub(super) fn rms_m(pairs: &[Correspondence], residual_m: impl Fn(&Correspondence) -> f64) -> f64 {
    if pairs.is_empty() {
        return 0.0;
    }
    let sum: f64 = pairs.iter().map(|pair| residual_m(pair).powi(2)).sum();
    (sum / pairs.len() as f64).sqrt()
}
