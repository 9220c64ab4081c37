//! Total-least-squares plane fit: the plane that minimises the squared perpendicular
//! distances, through the centroid with the covariance's smallest eigenvector as normal.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Unit, Vector3};

use super::{ConfigError, FitError, Plane};

/// Limits of [`fit_plane_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneFitConfig {
    /// Fewest points accepted. Values below 3 act as 3. Default 3.
    pub min_points: usize,
    /// Smallest accepted ratio of the second-smallest to the largest covariance eigenvalue
    /// (the in-plane aspect ratio of the point spread, squared): below it the points are
    /// called collinear and the plane's rotation about their line is undefined. Default
    /// 1e-6, i.e. the narrow in-plane spread (standard deviation) must be at least 0.1 % of
    /// the wide one. Must be finite and positive.
    pub min_aspect_ratio: f64,
}

impl Default for PlaneFitConfig {
    fn default() -> Self {
        Self {
            min_points: 3,
            min_aspect_ratio: 1e-6,
        }
    }
}

impl PlaneFitConfig {
    /// The points a fit needs with this configuration (at least 3).
    pub fn needed_points(&self) -> usize {
        self.min_points.max(3)
    }

    /// An error if a field is out of range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.min_aspect_ratio.is_finite() && self.min_aspect_ratio > 0.0 {
            Ok(())
        } else {
            Err(ConfigError::new(
                "min_aspect_ratio",
                self.min_aspect_ratio,
                "a finite ratio > 0",
            ))
        }
    }
}

/// A fitted plane with the diagnostics that say how far to trust it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneFit {
    /// The plane, map frame. The normal's sign is the eigen-solver's: orient it with
    /// [`Plane::oriented_like`].
    pub plane: Plane,
    /// Centroid of the fitted points, on the plane, map frame, m.
    pub centroid_m: Point3<f64>,
    /// Root mean square perpendicular distance of the points from the plane, m.
    pub rms_m: f64,
    /// Largest perpendicular distance of a point from the plane, m.
    pub max_residual_m: f64,
    /// Points fitted.
    pub count: usize,
    /// Eigenvalues of the points' covariance, ascending: the variance across the plane,
    /// then along the narrow and the wide in-plane direction, m².
    pub eigenvalues_m2: [f64; 3],
    /// Second-smallest over largest eigenvalue: how far from collinear the points are
    /// (0 on a line, 1 for an isotropic in-plane spread). Always >= the configured minimum.
    pub aspect_ratio: f64,
    /// Smallest over second-smallest eigenvalue: how flat the points are relative to their
    /// narrow in-plane spread (0 for a perfect plane, 1 when no plane stands out).
    pub thickness_ratio: f64,
}

/// Smallest narrow-over-wide in-plane spread (eigenvalue ratio) of a fit whose normal is
/// trusted: a single scan line across a face has none.
pub const MIN_ORIENTED_ASPECT: f64 = 1e-3;
/// Largest off-plane over narrow in-plane spread (eigenvalue ratio) of a fit whose normal
/// is trusted: a single noisy scan line spreads along its beams and would pass for a plane
/// tilted toward the sensor.
pub const MAX_ORIENTED_THICKNESS: f64 = 0.05;

impl PlaneFit {
    /// Whether the fit fixes its normal: its points spread across the plane well beyond
    /// their scatter off it, and not along one line only.
    pub fn is_oriented(&self) -> bool {
        self.aspect_ratio >= MIN_ORIENTED_ASPECT && self.thickness_ratio <= MAX_ORIENTED_THICKNESS
    }
}

/// Fits a plane to `points_m` (map frame, m) with the default [`PlaneFitConfig`].
pub fn fit_plane(points_m: &[Point3<f64>]) -> Result<PlaneFit, FitError> {
    fit_plane_with(points_m, &PlaneFitConfig::default())
}

/// Fits a plane to `points_m` (map frame, m) by total least squares: through the centroid,
/// normal along the eigenvector of the smallest eigenvalue of the covariance
/// (nalgebra's `SymmetricEigen`).
///
/// Errors: fewer than [`PlaneFitConfig::needed_points`] points, a non-finite coordinate,
/// collinear or coincident points ([`FitError::Degenerate`]), a covariance that overflows.
pub fn fit_plane_with(
    points_m: &[Point3<f64>],
    config: &PlaneFitConfig,
) -> Result<PlaneFit, FitError> {
    config.validate()?;
    let count = points_m.len();
    let needed = config.needed_points();
    if count < needed {
        return Err(FitError::TooFewPoints { count, needed });
    }
    if let Some((index, p)) = points_m
        .iter()
        .enumerate()
        .find(|(_, p)| !p.iter().all(|c| c.is_finite()))
    {
        return Err(FitError::NonFinite {
            index,
            x: p.x,
            y: p.y,
            z: p.z,
        });
    }
    let n = count as f64;
    let centroid_m = Point3::from(
        points_m
            .iter()
            .fold(Vector3::zeros(), |sum, p| sum + p.coords)
            / n,
    );
    let covariance = points_m.iter().fold(Matrix3::zeros(), |sum, p| {
        let d = p - centroid_m;
        sum + d * d.transpose()
    }) / n;
    if !(centroid_m.iter().all(|c| c.is_finite()) && covariance.iter().all(|c| c.is_finite())) {
        return Err(FitError::OutOfRange { count });
    }
    let eigen = SymmetricEigen::try_new(covariance, f64::EPSILON, 1000)
        .ok_or(FitError::NoConvergence { count })?;
    let mut order = [0_usize, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let eigenvalues_m2 = order.map(|i| eigen.eigenvalues[i].max(0.0));
    let [smallest, middle, largest] = eigenvalues_m2;
    let aspect_ratio = if largest > 0.0 { middle / largest } else { 0.0 };
    if aspect_ratio < config.min_aspect_ratio {
        return Err(FitError::Degenerate {
            count,
            aspect_ratio,
            min_aspect_ratio: config.min_aspect_ratio,
        });
    }
    let normal = Unit::try_new(eigen.eigenvectors.column(order[0]).into_owned(), 0.5)
        .ok_or(FitError::NoConvergence { count })?;
    let plane = Plane::through(&centroid_m, normal);
    let (sum_squares, max_residual_m) = points_m.iter().fold((0.0, 0.0_f64), |(sum, max), p| {
        let r = plane.distance_m(p).abs();
        (sum + r * r, max.max(r))
    });
    Ok(PlaneFit {
        plane,
        centroid_m,
        rms_m: (sum_squares / n).sqrt(),
        max_residual_m,
        count,
        eigenvalues_m2,
        aspect_ratio,
        thickness_ratio: smallest / middle,
    })
}
