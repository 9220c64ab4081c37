//! Point-to-point (and point-to-plane) ICP: register a source point set onto a target
//! (model) point set from an initial guess.
//!
//! The loop reads like the textbook: build the k-d tree over the target once (and, for
//! [`Metric::PointToPlane`], the target normals); then, until the step is small or the
//! iterations run out, pair every source point (moved by the current estimate) with its
//! nearest target point within the correspondence distance, drop the outliers, check that
//! the pairs still fix the pose (or a prior does), and apply a weighted Gauss-Newton step
//! on the left of the estimate (both metrics, [`Dof::Full6`](super::Dof) or
//! [`Dof::Planar`](super::Dof)), each pair weighted by the sensor's range noise and the
//! robust kernel. A last pass pairs the points at the returned pose for the diagnostics and
//! the information the scene gives about the pose.

use nalgebra::{Isometry3, Point3, SymmetricEigen, Unit, Vector3, Vector6};

use super::correspondences::{Correspondence, find_correspondences, reject_outliers, rms_m};
use super::nearest::NearestPoints;
use super::normals::estimate_normals;
use super::spread::spread_ratio;
use super::step::{Rows, Step, StepInput, StepPrior, gauss_newton_step};
use super::{IcpConfig, IcpContext, IcpError, IcpResult, MAX_COORDINATE_M, Metric, PointSet};

/// Registers `source_m` (source frame, m) onto `target_m` (target frame, m), starting from
/// `target_from_source_guess`, and returns the refined `target_from_source` with its
/// diagnostics. The k-d tree over the target is built once per call.
///
/// In [`Dof::Planar`](super::Dof::Planar) mode only x, y and the yaw about the target's z
/// axis change: the guess's z, roll and pitch are kept. Running out of iterations is not an
/// error (see [`IcpResult::converged`]).
///
/// Errors: an invalid config; non-finite or out-of-range points or guess; fewer points in
/// either set than [`IcpConfig::needed_correspondences`]; a set, or the matched points of
/// an iteration, collinear (see [`IcpConfig::min_spread_ratio`]); for point-to-plane, a
/// direction the matched normals leave unconstrained (see
/// [`IcpConfig::min_constraint_ratio`]); too few correspondences in an iteration or at the
/// final pose (a guess far beyond the correspondence distance); a step without finite
/// answer.
pub fn register_icp(
    source_m: &[Point3<f64>],
    target_m: &[Point3<f64>],
    target_from_source_guess: &Isometry3<f64>,
    config: &IcpConfig,
) -> Result<IcpResult, IcpError> {
    register_icp_in(
        source_m,
        target_m,
        target_from_source_guess,
        &IcpContext::default(),
        config,
    )
}

/// [`register_icp`] with what is known besides the points: where the sensor stood and, as
/// a prior, how sure the guess is ([`IcpContext`]). With a prior, the degeneracy checks
/// (collinear sets, unconstrained directions) no longer fail the registration: the prior
/// holds what the scene cannot fix, and [`IcpResult::information`] says which directions
/// the scene did fix.
///
/// Errors: those of [`register_icp`], and a prior that is not finite, symmetric and
/// positive semi-definite.
pub fn register_icp_in(
    source_m: &[Point3<f64>],
    target_m: &[Point3<f64>],
    target_from_source_guess: &Isometry3<f64>,
    context: &IcpContext,
    config: &IcpConfig,
) -> Result<IcpResult, IcpError> {
    config.validate()?;
    check_guess(target_from_source_guess)?;
    check_context(context)?;
    check_points(source_m, PointSet::Source, config)?;
    check_points(target_m, PointSet::Target, config)?;
    let has_prior = context.prior_information.is_some();
    if !has_prior {
        check_spread(target_m.iter().copied(), PointSet::Target, 0, config)?;
        let source_in_target = source_m.iter().map(|p| target_from_source_guess * p);
        check_spread(source_in_target, PointSet::Source, 0, config)?;
    }
    let model = Model::new(target_m, config, context, target_from_source_guess)?;
    let start_m = config.max_correspondence_distance_m;
    let final_distance_m = config.distance_schedule.final_distance_m(start_m);
    let mut target_from_source = *target_from_source_guess;
    let mut pairs = Vec::with_capacity(source_m.len());
    let (mut iterations, mut converged, mut distance_m) = (0, false, start_m);
    let (mut translation_step_m, mut rotation_step_rad) = (0.0, 0.0);
    while iterations < config.max_iterations && !converged {
        distance_m = config.distance_schedule.distance_m(start_m, iterations);
        iterations += 1;
        model.match_points(
            &mut pairs,
            source_m,
            &target_from_source,
            distance_m,
            iterations,
        )?;
        if !has_prior {
            let matched_source = pairs.iter().map(|p| p.source_in_target_m);
            check_spread(matched_source, PointSet::MatchedSource, iterations, config)?;
            let matched_target = pairs.iter().map(|p| p.target_m);
            check_spread(matched_target, PointSet::MatchedTarget, iterations, config)?;
        }
        let step = model
            .align(&pairs, &target_from_source, distance_m, iterations)?
            .delta;
        target_from_source = step * target_from_source;
        target_from_source.rotation.renormalize();
        translation_step_m = step.translation.vector.norm();
        rotation_step_rad = step.rotation.angle();
        converged = translation_step_m < config.translation_tolerance_m
            && rotation_step_rad < config.rotation_tolerance_rad
            && distance_m <= final_distance_m;
    }
    model.match_points(
        &mut pairs,
        source_m,
        &target_from_source,
        distance_m,
        iterations + 1,
    )?;
    // What the scene alone says at the answer: the rows' information, without the prior.
    let last = model.step(
        &pairs,
        &target_from_source,
        None,
        distance_m,
        iterations + 1,
    )?;
    Ok(IcpResult {
        target_from_source,
        sensor_in_target_m: target_from_source * context.sensor_in_source_m,
        information: last.information,
        constraint_ratio: last.constraint_ratio,
        iterations,
        converged,
        rms_m: model.rms_m(&pairs),
        correspondences: pairs.len(),
        inlier_ratio: pairs.len() as f64 / source_m.len() as f64,
        max_correspondence_distance_m: distance_m,
        last_translation_step_m: translation_step_m,
        last_rotation_step_rad: rotation_step_rad,
    })
}

/// The target as the loop queries it: the points, their k-d tree, their normals (empty for
/// point-to-point) and the settings.
struct Model<'a> {
    target_m: &'a [Point3<f64>],
    tree: NearestPoints,
    normals: Vec<Option<Unit<Vector3<f64>>>>,
    config: &'a IcpConfig,
    context: &'a IcpContext,
    guess: &'a Isometry3<f64>,
}

impl<'a> Model<'a> {
    /// The tree and, for point-to-plane, the normals over `target_m`.
    fn new(
        target_m: &'a [Point3<f64>],
        config: &'a IcpConfig,
        context: &'a IcpContext,
        guess: &'a Isometry3<f64>,
    ) -> Result<Self, IcpError> {
        let tree =
            NearestPoints::new(target_m).ok_or(IcpError::NumericalFailure { iteration: 0 })?;
        let normals = match config.metric {
            Metric::PointToPoint => Vec::new(),
            Metric::PointToPlane { neighbours } => {
                estimate_normals(&tree, target_m, neighbours, config.dof)
            }
        };
        Ok(Self {
            target_m,
            tree,
            normals,
            config,
            context,
            guess,
        })
    }

    /// Fills `pairs` with the correspondences at `target_from_source` within `distance_m`
    /// that survive the outlier rejection (and, for point-to-plane, whose target point has
    /// a normal); an error if fewer than needed remain.
    fn match_points(
        &self,
        pairs: &mut Vec<Correspondence>,
        source_m: &[Point3<f64>],
        target_from_source: &Isometry3<f64>,
        distance_m: f64,
        iteration: usize,
    ) -> Result<(), IcpError> {
        let (target_m, config) = (self.target_m, self.config);
        find_correspondences(
            pairs,
            &self.tree,
            source_m,
            target_m,
            target_from_source,
            distance_m,
        );
        if let Metric::PointToPlane { .. } = config.metric {
            pairs.retain(|pair| {
                self.normals
                    .get(pair.target_index)
                    .is_some_and(Option::is_some)
            });
        }
        reject_outliers(pairs, &config.outlier_rejection);
        let needed = config.needed_correspondences();
        if pairs.len() < needed {
            return Err(IcpError::TooFewCorrespondences {
                iteration,
                found: pairs.len(),
                needed,
                max_distance_m: distance_m,
            });
        }
        Ok(())
    }

    /// RMS of the residual the metric minimises over `pairs`, m: the point distance, or
    /// the distance from the target point's tangent plane.
    fn rms_m(&self, pairs: &[Correspondence]) -> f64 {
        match self.config.metric {
            Metric::PointToPoint => rms_m(pairs, |pair| pair.distance_sq_m2.sqrt()),
            Metric::PointToPlane { .. } => rms_m(pairs, |pair| {
                self.normals
                    .get(pair.target_index)
                    .copied()
                    .flatten()
                    .map_or(0.0, |normal| {
                        normal.dot(&(pair.source_in_target_m - pair.target_m))
                    })
            }),
        }
    }

    /// The step of iteration `iteration` from `pairs` at `target_from_source`, with the
    /// prior when there is one; without one, an error for a direction the rows leave
    /// unconstrained.
    fn align(
        &self,
        pairs: &[Correspondence],
        target_from_source: &Isometry3<f64>,
        distance_m: f64,
        iteration: usize,
    ) -> Result<Step, IcpError> {
        let prior = self.context.prior_information.map(|information| StepPrior {
            information,
            offset: self.prior_offset(target_from_source),
        });
        let step = self.step(pairs, target_from_source, prior, distance_m, iteration)?;
        let min_constraint_ratio = self.config.min_constraint_ratio;
        let constraint_ratio = step.constraint_ratio;
        let constrained = constraint_ratio >= min_constraint_ratio && constraint_ratio > 0.0;
        if prior.is_none() && !constrained {
            return Err(IcpError::Unconstrained {
                iteration,
                constraint_ratio,
                min_constraint_ratio,
            });
        }
        Ok(step)
    }

    /// The step at `target_from_source` with `prior` (`None`: the rows alone), and what the
    /// rows say about the pose; it refuses no direction (see `align`).
    fn step(
        &self,
        pairs: &[Correspondence],
        target_from_source: &Isometry3<f64>,
        prior: Option<StepPrior>,
        distance_m: f64,
        iteration: usize,
    ) -> Result<Step, IcpError> {
        let config = self.config;
        let rows = match config.metric {
            Metric::PointToPoint => Rows::Points,
            Metric::PointToPlane { .. } => Rows::Planes(&self.normals),
        };
        let input = StepInput {
            rows,
            dof: config.dof,
            sensor_m: target_from_source * self.context.sensor_in_source_m,
            noise: &config.range_noise,
            kernel: config.kernel,
            kernel_floor_m: distance_m / 3.0,
            prior,
        };
        gauss_newton_step(pairs, &input).map_err(|_| IcpError::NumericalFailure { iteration })
    }

    /// How far `target_from_source` has moved the sensor from the guess: its translation
    /// and rotation vector, target frame (the prior's mean is the guess).
    fn prior_offset(&self, target_from_source: &Isometry3<f64>) -> Vector6<f64> {
        let sensor = self.context.sensor_in_source_m;
        let moved = target_from_source * sensor - self.guess * sensor;
        let turned = (target_from_source.rotation * self.guess.rotation.inverse()).scaled_axis();
        Vector6::new(moved.x, moved.y, moved.z, turned.x, turned.y, turned.z)
    }
}

/// An error if the sensor is not finite or the prior's information is not finite,
/// symmetric and positive semi-definite.
fn check_context(context: &IcpContext) -> Result<(), IcpError> {
    let invalid = |reason: String| Err(IcpError::InvalidPrior { reason });
    if !context.sensor_in_source_m.iter().all(|c| c.is_finite()) {
        return invalid(format!(
            "the sensor position {:?} is not finite",
            context.sensor_in_source_m
        ));
    }
    let Some(information) = context.prior_information else {
        return Ok(());
    };
    if !information.iter().all(|c| c.is_finite()) {
        return invalid("its information has a non-finite entry".into());
    }
    let asymmetry = (information - information.transpose()).abs().max();
    if asymmetry > 1e-9 * information.abs().max().max(1.0) {
        return invalid(format!(
            "its information is not symmetric (by {asymmetry:e})"
        ));
    }
    let smallest = SymmetricEigen::new(information).eigenvalues.min();
    if smallest < -1e-9 * information.abs().max().max(1.0) {
        return invalid(format!(
            "its information has a negative eigenvalue ({smallest:e})"
        ));
    }
    Ok(())
}

/// An error if the guess is not finite.
fn check_guess(guess: &Isometry3<f64>) -> Result<(), IcpError> {
    let finite = guess.translation.vector.iter().all(|c| c.is_finite())
        && guess.rotation.coords.iter().all(|c| c.is_finite());
    if finite {
        Ok(())
    } else {
        Err(IcpError::NonFiniteGuess {
            guess: format!("{guess:?}"),
        })
    }
}

/// An error if `points_m` are too few or one is not finite or out of range.
fn check_points(
    points_m: &[Point3<f64>],
    set: PointSet,
    config: &IcpConfig,
) -> Result<(), IcpError> {
    if let Some((index, p)) = points_m
        .iter()
        .enumerate()
        .find(|(_, p)| !p.iter().all(|c| c.abs() <= MAX_COORDINATE_M))
    {
        return Err(IcpError::NonFinitePoint {
            set,
            index,
            x: p.x,
            y: p.y,
            z: p.z,
        });
    }
    let needed = config.needed_correspondences();
    if points_m.len() < needed {
        return Err(IcpError::TooFewPoints {
            set,
            count: points_m.len(),
            needed,
        });
    }
    Ok(())
}

/// An error if `points_m` are (nearly) collinear for the configured degrees of freedom.
fn check_spread(
    points_m: impl Iterator<Item = Point3<f64>> + Clone,
    set: PointSet,
    iteration: usize,
    config: &IcpConfig,
) -> Result<(), IcpError> {
    let spread_ratio = spread_ratio(points_m, config.dof);
    if spread_ratio >= config.min_spread_ratio && spread_ratio > 0.0 {
        Ok(())
    } else {
        Err(IcpError::Degenerate {
            set,
            iteration,
            spread_ratio,
            min_spread_ratio: config.min_spread_ratio,
        })
    }
}
