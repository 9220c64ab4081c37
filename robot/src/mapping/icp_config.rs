//! Settings of the ICP: metric and degrees of freedom, iterations, correspondence distance
//! and its schedule, outlier rejection, convergence, and the degeneracy limits.

use serde::{Deserialize, Serialize};

use super::{DistanceSchedule, Dof, IcpError, Metric, OutlierRejection, RangeNoise, RobustKernel};

/// Settings of [`register_icp`](super::register_icp). Every field has a default, stated
/// on the field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IcpConfig {
    /// Degrees of freedom estimated. Default [`Dof::Planar`].
    pub dof: Dof,
    /// What is minimised. Default [`Metric::PointToPlane`] with 8 neighbours.
    pub metric: Metric,
    /// Most iterations; the result says `converged: false` if they run out. At least 1.
    /// Default 30.
    pub max_iterations: usize,
    /// Farthest a source point may be from its nearest target point to be paired with it
    /// (in the first iteration, see `distance_schedule`), m. Finite and > 0. Default 0.3:
    /// a few times the odometry error between two scans 40 cm apart.
    pub max_correspondence_distance_m: f64,
    /// How the correspondence distance changes over the iterations. Default
    /// [`DistanceSchedule::Geometric`], factor 0.7 down to 0.05 m.
    pub distance_schedule: DistanceSchedule,
    /// Which correspondences within the distance are used. Default
    /// [`OutlierRejection::None`] (the shrinking distance gates the outliers).
    pub outlier_rejection: OutlierRejection,
    /// How much a correspondence counts as its residual grows past the sensor's noise.
    /// Default [`RobustKernel::Cauchy`] at 2.385 standard deviations (its 95 % efficiency
    /// constant): a pair on a surface the other scan saw from elsewhere, or through a mixed
    /// pixel, fades instead of pulling.
    pub kernel: RobustKernel,
    /// The expected noise of a reading: its repeatability and the bias a surface's readings
    /// share set each pair's weight (see [`RangeNoise`]); the kernel's scale is in units of
    /// their sum. Default the URG-04LX's ([`RangeNoise::default`]).
    pub range_noise: RangeNoise,
    /// Fewest correspondences (after rejection) an iteration needs; below it the
    /// registration fails. Values below [`Dof::minimal_correspondences`] act as that.
    /// Default 20.
    pub min_correspondences: usize,
    /// Converged when an iteration moves the estimate by less than this, m, ... Finite, not
    /// negative. Default 1e-4: a tenth of a millimetre, far below the range noise. At 1e-5
    /// noisy scans kept swapping a few correspondences near the gate, the steps hovered
    /// above the tolerance, and the corridor's mapper rejected 2 more of 17 scans as not
    /// converged (ICP nearest ATE 34 mm instead of 10 mm).
    pub translation_tolerance_m: f64,
    /// ... and rotates it by less than this, rad (1e-4 rad is 0.006 deg). Finite and >= 0.
    /// Default 1e-4.
    pub rotation_tolerance_rad: f64,
    /// Smallest accepted ratio of the narrow to the wide spread of a point set (variance
    /// eigenvalues: in the x-y plane for [`Dof::Planar`], the middle over the largest in
    /// 3-d for [`Dof::Full6`]); below it the points count as collinear, the translation
    /// along their line is unobservable and the registration fails as degenerate. In
    /// [0, 1). Default 1e-3: the narrow standard deviation must be at least 3.2 % of the
    /// wide one.
    pub min_spread_ratio: f64,
    /// [`Metric::PointToPlane`] only: smallest accepted ratio of the weakest to the
    /// strongest eigenvalue of an iteration's normal equations (rotations scaled to metres
    /// by the matched points' RMS radius); below it a direction is unconstrained (parallel
    /// walls with nothing across them leave the position along them free) and the
    /// registration fails, unless a prior holds that direction
    /// ([`IcpContext`](super::IcpContext)). In [0, 1). Default 5e-3, between the measured
    /// ratios of two bare parallel walls (0 noise-free, 1.7e-4..2.1e-4 with 3 mm and
    /// 2.0e-3..2.5e-3 with 1 cm range noise over seeds 1-3: noisy normals lift it) and of
    /// the test corridor with three boxes (0.12).
    pub min_constraint_ratio: f64,
}

impl Default for IcpConfig {
    fn default() -> Self {
        Self {
            dof: Dof::Planar,
            metric: Metric::default(),
            max_iterations: 30,
            max_correspondence_distance_m: 0.3,
            distance_schedule: DistanceSchedule::default(),
            outlier_rejection: OutlierRejection::None,
            kernel: RobustKernel::default(),
            range_noise: RangeNoise::default(),
            min_correspondences: 20,
            translation_tolerance_m: 1e-4,
            rotation_tolerance_rad: 1e-4,
            min_spread_ratio: 1e-3,
            min_constraint_ratio: 5e-3,
        }
    }
}

impl IcpConfig {
    /// The correspondences an iteration needs with this configuration.
    pub fn needed_correspondences(&self) -> usize {
        self.min_correspondences
            .max(self.dof.minimal_correspondences())
    }

    /// An error naming the first field that is out of range.
    pub fn validate(&self) -> Result<(), IcpError> {
        let invalid = |field: &'static str, value: f64, expected: &'static str| {
            Err(IcpError::InvalidConfig {
                field: field.into(),
                value,
                expected: expected.into(),
            })
        };
        if self.max_iterations == 0 {
            return invalid("max_iterations", 0.0, "at least 1");
        }
        let start_m = self.max_correspondence_distance_m;
        if !(start_m.is_finite() && start_m > 0.0) {
            return invalid("max_correspondence_distance_m", start_m, "finite and > 0 m");
        }
        if let DistanceSchedule::Geometric { factor, floor_m } = self.distance_schedule {
            if !(factor > 0.0 && factor <= 1.0) {
                return invalid("distance_schedule.factor", factor, "in (0, 1]");
            }
            if !(floor_m > 0.0 && floor_m <= start_m) {
                return invalid(
                    "distance_schedule.floor_m",
                    floor_m,
                    "in (0, max_correspondence_distance_m] m",
                );
            }
        }
        match self.outlier_rejection {
            OutlierRejection::None => {}
            OutlierRejection::Trimmed { keep_fraction } => {
                if !(keep_fraction > 0.0 && keep_fraction <= 1.0) {
                    return invalid(
                        "outlier_rejection.keep_fraction",
                        keep_fraction,
                        "in (0, 1]",
                    );
                }
            }
            OutlierRejection::MedianMultiple { factor } => {
                if !(factor.is_finite() && factor >= 1.0) {
                    return invalid("outlier_rejection.factor", factor, "finite and >= 1");
                }
            }
        }
        if let Some(scale) = self.kernel.scale()
            && !(scale.is_finite() && scale > 0.0)
        {
            return invalid(
                "kernel.scale",
                scale,
                "finite and > 0 (standard deviations)",
            );
        }
        let floor_m = self.range_noise.floor_m;
        if !(floor_m.is_finite() && floor_m > 0.0) {
            return invalid("range_noise.floor_m", floor_m, "finite and > 0 m");
        }
        let repeatability_m = self.range_noise.repeatability_m;
        if !(repeatability_m.is_finite() && repeatability_m >= 0.0) {
            return invalid(
                "range_noise.repeatability_m",
                repeatability_m,
                "finite and >= 0 m",
            );
        }
        let fraction = self.range_noise.fraction;
        if !(fraction.is_finite() && fraction >= 0.0) {
            return invalid("range_noise.fraction", fraction, "finite and >= 0");
        }
        let tolerances = [
            ("translation_tolerance_m", self.translation_tolerance_m),
            ("rotation_tolerance_rad", self.rotation_tolerance_rad),
        ];
        for (field, value) in tolerances {
            if !(value.is_finite() && value >= 0.0) {
                return invalid(field, value, "finite and >= 0");
            }
        }
        for (field, value) in [
            ("min_spread_ratio", self.min_spread_ratio),
            ("min_constraint_ratio", self.min_constraint_ratio),
        ] {
            if !(0.0..1.0).contains(&value) {
                return invalid(field, value, "in [0, 1)");
            }
        }
        if let Metric::PointToPlane { neighbours } = self.metric
            && neighbours < 3
        {
            return invalid("metric.neighbours", neighbours as f64, "at least 3");
        }
        Ok(())
    }
}
