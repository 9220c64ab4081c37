//! Fitting one face: select its points in the cloud, fit a robust plane through them.

use nalgebra::Point3;

use super::{
    Face, FitError, Plane, PlaneFitConfig, RobustFitConfig, RobustPlaneFit, fit_plane_robust_with,
};

/// The measured plane of one face, with the points it was fitted to.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceFit {
    /// The face's name.
    pub face: String,
    /// The points the region of interest selected, map frame, m (see [`Face::select`]);
    /// `fit.inliers` says which of them the robust fit kept.
    pub points_m: Vec<Point3<f64>>,
    /// The robust fit; its plane is oriented like the face's normal.
    pub fit: RobustPlaneFit,
}

impl FaceFit {
    /// The fitted plane, oriented like the face's normal, map frame.
    pub fn plane(&self) -> Plane {
        self.fit.fit.plane
    }

    /// RMS distance of the kept points from the fitted plane, m.
    pub fn rms_m(&self) -> f64 {
        self.fit.fit.rms_m
    }

    /// Points the final fit used (selected points minus the dropped outliers).
    pub fn points_used(&self) -> usize {
        self.fit.fit.count
    }
}

/// Why a face has no measured plane.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FaceFailure {
    /// The region of interest holds too few points: the face was not seen (occluded, out of
    /// range, outside the scan), or the region is too tight.
    #[error("face '{face}' has {points} points in its region of interest, needs {needed}")]
    TooFewPoints {
        /// The face.
        face: String,
        /// Points selected.
        points: usize,
        /// Points needed (`min_points_per_face`).
        needed: usize,
    },
    /// The selected points give no plane (collinear: a single scan line across the face).
    #[error("face '{face}': {source}")]
    Fit {
        /// The face.
        face: String,
        /// What the plane fit found.
        source: FitError,
    },
}

impl FaceFailure {
    /// The face that failed.
    pub fn face(&self) -> &str {
        match self {
            Self::TooFewPoints { face, .. } | Self::Fit { face, .. } => face,
        }
    }
}

/// How the points of a face are picked and how many it needs.
#[derive(Debug, Clone, Copy)]
pub(super) struct FaceSelection {
    /// See [`Face::select`], m.
    pub band_m: f64,
    /// See [`Face::select`], m.
    pub edge_margin_m: f64,
    /// See [`Face::select`]: a centre (map frame, m) and radius, m.
    pub around: Option<(Point3<f64>, f64)>,
    /// Fewest points a face needs, before and after the robust cut.
    pub min_points: usize,
}

/// Selects the points of `face` in `cloud_points_m` and fits a robust plane through them,
/// oriented like the face's normal. The fit keeps at least `selection.min_points` points.
pub(super) fn fit_face(
    face: &Face,
    cloud_points_m: &[Point3<f64>],
    selection: &FaceSelection,
    fit: &RobustFitConfig,
) -> Result<FaceFit, FaceFailure> {
    let points_m = face.select(
        cloud_points_m,
        selection.band_m,
        selection.edge_margin_m,
        selection.around,
    );
    let needed = selection.min_points.max(fit.fit.needed_points());
    if points_m.len() < needed {
        return Err(FaceFailure::TooFewPoints {
            face: face.name().to_owned(),
            points: points_m.len(),
            needed,
        });
    }
    let config = RobustFitConfig {
        fit: PlaneFitConfig {
            min_points: needed,
            ..fit.fit
        },
        ..*fit
    };
    let mut robust =
        fit_plane_robust_with(&points_m, &config).map_err(|source| FaceFailure::Fit {
            face: face.name().to_owned(),
            source,
        })?;
    robust.fit.plane = robust.fit.plane.oriented_like(&face.normal());
    Ok(FaceFit {
        face: face.name().to_owned(),
        points_m,
        fit: robust,
    })
}
