//! Robust plane fit: total least squares, refitted after dropping the points far from the
//! plane, until the set of kept points no longer changes.

use nalgebra::Point3;

use super::{ConfigError, FitError, PlaneFit, PlaneFitConfig, fit_plane_with};

/// Parameters of [`fit_plane_robust_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustFitConfig {
    /// Refits after the first one, at most. Default 5.
    pub max_iterations: usize,
    /// Points whose residual exceeds `k_sigma * max(rms, rms_floor_m)` are dropped, `rms`
    /// being that of the current fit. Default 3. Must be finite and positive.
    pub k_sigma: f64,
    /// Lower bound on the RMS in the threshold, m, so that on (nearly) noise-free data
    /// round-off residuals are not mistaken for outliers. Default 0.001 (1 mm, below the
    /// URG-04LX's noise). Must be finite and >= 0.
    pub rms_floor_m: f64,
    /// The limits of each fit; its minimum point count is also the fewest points the
    /// robust fit keeps. Default [`PlaneFitConfig::default`].
    pub fit: PlaneFitConfig,
}

impl Default for RobustFitConfig {
    fn default() -> Self {
        Self {
            max_iterations: 5,
            k_sigma: 3.0,
            rms_floor_m: 0.001,
            fit: PlaneFitConfig::default(),
        }
    }
}

impl RobustFitConfig {
    /// An error if a field is out of range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if !(self.k_sigma.is_finite() && self.k_sigma > 0.0) {
            return Err(ConfigError::new(
                "k_sigma",
                self.k_sigma,
                "a finite factor > 0",
            ));
        }
        ConfigError::check_length("rms_floor_m", self.rms_floor_m, true)?;
        self.fit.validate().map_err(|err| err.in_table("fit"))
    }
}

/// Why the robust fit stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobustStop {
    /// The threshold of the last fit keeps exactly the points that fit used.
    Converged,
    /// `max_iterations` refits were done and the kept set was still changing.
    MaxIterations,
    /// The next cut would keep fewer points than the fit needs; the last fit is returned.
    TooFewInliers,
}

/// A robust plane fit: the last fit, which points it kept, and how it got there.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustPlaneFit {
    /// The fit over the kept points (its `count` is their number).
    pub fit: PlaneFit,
    /// Per input point, whether the last fit used it.
    pub inliers: Vec<bool>,
    /// Refits done after the first fit.
    pub iterations: usize,
    /// The last residual threshold `k_sigma * max(rms, rms_floor_m)`, m.
    pub threshold_m: f64,
    /// Why the iteration stopped.
    pub stop: RobustStop,
}

impl RobustPlaneFit {
    /// Points the last fit dropped as outliers.
    pub fn outlier_count(&self) -> usize {
        self.inliers.len() - self.fit.count
    }
}

/// [`fit_plane_robust_with`] with `max_iterations` and `k_sigma`, the rest default (1 mm
/// RMS floor).
pub fn fit_plane_robust(
    points_m: &[Point3<f64>],
    max_iterations: usize,
    k_sigma: f64,
) -> Result<RobustPlaneFit, FitError> {
    let config = RobustFitConfig {
        max_iterations,
        k_sigma,
        ..RobustFitConfig::default()
    };
    fit_plane_robust_with(points_m, &config)
}

/// Fits a plane to `points_m` (map frame, m), then repeatedly drops the points whose
/// residual (against the current plane, over all points, so a dropped point can come back)
/// exceeds `k_sigma * max(rms, rms_floor_m)` and refits the rest.
///
/// Each pass lowers the RMS, so scattered gross outliers (stray returns, mixed pixels
/// anywhere over the face) go within a few passes; the floor keeps round-off from being
/// cut on noise-free data. The limit of starting from the plain fit: structured outliers
/// holding more than about 10 % of the points (a clump, a ghost layer) pull the first fit
/// towards them and stay inside `k_sigma * rms`. In the measurements the region of interest
/// band is the first defence against those.
///
/// Stops when the kept set no longer changes, after `max_iterations` refits, or when a cut
/// would keep too few points (see [`RobustStop`]). Errors are those of the first fit, or of
/// a refit whose kept points are degenerate.
pub fn fit_plane_robust_with(
    points_m: &[Point3<f64>],
    config: &RobustFitConfig,
) -> Result<RobustPlaneFit, FitError> {
    config.validate()?;
    let mut fit = fit_plane_with(points_m, &config.fit)?;
    let mut inliers = vec![true; points_m.len()];
    let mut iterations = 0;
    loop {
        let residuals_m: Vec<f64> = points_m
            .iter()
            .map(|p| fit.plane.distance_m(p).abs())
            .collect();
        let threshold_m = config.k_sigma * fit.rms_m.max(config.rms_floor_m);
        let kept: Vec<bool> = residuals_m.iter().map(|&r| r <= threshold_m).collect();
        let kept_count = kept.iter().filter(|&&k| k).count();
        let stop = if kept == inliers {
            Some(RobustStop::Converged)
        } else if iterations >= config.max_iterations {
            Some(RobustStop::MaxIterations)
        } else if kept_count < config.fit.needed_points() {
            Some(RobustStop::TooFewInliers)
        } else {
            None
        };
        if let Some(stop) = stop {
            return Ok(RobustPlaneFit {
                fit,
                inliers,
                iterations,
                threshold_m,
                stop,
            });
        }
        let subset: Vec<Point3<f64>> = points_m
            .iter()
            .zip(&kept)
            .filter(|&(_, &k)| k)
            .map(|(p, _)| *p)
            .collect();
        fit = fit_plane_with(&subset, &config.fit)?;
        inliers = kept;
        iterations += 1;
    }
}
