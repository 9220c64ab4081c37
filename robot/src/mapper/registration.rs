//! One registration of a scan onto its model, combined with the scan's prior, and the
//! mapper's bounds that accept it.

use nalgebra::{Isometry3, Matrix6, Point3, Vector3, Vector6};

use super::{MapperConfig, ModelUsed, Registration, Rejection, SceneShare};
use crate::mapping::pose_block::{inverse, pseudo_inverse};
use crate::mapping::{Dof, IcpContext, register_icp_in};

/// What the mapper knows of a scan's pose before registering it: where its sensor stands
/// at the prior (map frame) and, when there is one, the prior's covariance about it
/// (`[x, y, z, rotation]`, map axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ScanPrior {
    /// The sensor at the prior, map frame, m.
    pub(super) sensor_m: Point3<f64>,
    /// The robot's heading at the prior (unit, map x-y plane): the axes the outcome reports
    /// its shares in.
    pub(super) heading: Vector3<f64>,
    /// The prior's covariance; `None` (or a singular one): no prior, the scene alone
    /// decides.
    pub(super) covariance: Option<Matrix6<f64>>,
}

/// An accepted registration: the record, the correction to apply to the prior, the
/// covariance of the corrected pose (prior and scene combined), and what the scene alone
/// said.
#[derive(Debug)]
pub(super) struct Accepted {
    pub(super) registration: Registration,
    pub(super) correction: Isometry3<f64>,
    pub(super) covariance: Option<Matrix6<f64>>,
    pub(super) scene: SceneMeasurement,
}

/// The registration's answer without the prior, in the directions the scene constrains:
/// how it would have moved the prior's sensor (`[x, y, z, rotation]`, map axes) and its
/// information (zero in the directions left out). A tie in the mapper's pose graph, where
/// the odometry enters once, as its own tie.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SceneMeasurement {
    pub(super) moved: Vector6<f64>,
    pub(super) information: Matrix6<f64>,
}

/// Registers `source` (the scan at its prior, map frame) onto `model` from `prior`: the
/// registration and the correction to apply to the prior, or why it is rejected.
pub(super) fn register(
    source: &[Point3<f64>],
    model: &[Point3<f64>],
    model_used: ModelUsed,
    prior: &ScanPrior,
    config: &MapperConfig,
) -> Result<Accepted, Rejection> {
    let dof = config.icp.dof;
    // A levelled planar registration (x, y, yaw) matches the scans as 2-d shapes: a model
    // taken at another height pairs with the scan by its outline, not by the height gap.
    let levelled = dof == Dof::Planar && config.level_scans;
    let (source, model) = if levelled {
        (level(source), level(model))
    } else {
        (source.to_vec(), model.to_vec())
    };
    let prior_information = prior.covariance.and_then(|c| inverse(&c, dof));
    let sensor_m = if levelled {
        Point3::new(prior.sensor_m.x, prior.sensor_m.y, 0.0)
    } else {
        prior.sensor_m
    };
    let context = IcpContext {
        sensor_in_source_m: sensor_m,
        prior_information,
    };
    let result = register_icp_in(
        &source,
        &model,
        &Isometry3::identity(),
        &context,
        &config.icp,
    )
    .map_err(|error| Rejection::RegistrationFailed { error })?;
    let correction = result.target_from_source;
    let correction_m = correction.translation.vector.norm();
    let correction_deg = correction.rotation.angle().to_degrees();
    if !result.converged {
        return Err(Rejection::NotConverged {
            iterations: result.iterations,
        });
    }
    if result.inlier_ratio < config.min_inlier_ratio {
        return Err(Rejection::TooFewInliers {
            inlier_ratio: result.inlier_ratio,
            min_inlier_ratio: config.min_inlier_ratio,
        });
    }
    if result.rms_m > config.max_rms_m {
        return Err(Rejection::RmsTooHigh {
            rms_m: result.rms_m,
            max_rms_m: config.max_rms_m,
        });
    }
    if correction_m > config.max_jump_m || correction_deg > config.max_jump_deg {
        return Err(Rejection::JumpTooLarge {
            correction_m,
            correction_deg,
            max_jump_m: config.max_jump_m,
            max_jump_deg: config.max_jump_deg,
        });
    }
    let scene = scene_measurement(
        &correction,
        sensor_m,
        &result.information,
        prior_information.as_ref(),
        dof,
        config.icp.min_constraint_ratio,
    );
    let (prior_chi2, share, covariance) = match prior_information {
        Some(information) => {
            let chi2 = innovation_chi2(
                &correction,
                sensor_m,
                &result.information,
                &information,
                dof,
            );
            if chi2.is_nan() || chi2 > config.max_prior_chi2 {
                return Err(Rejection::InconsistentWithPrior {
                    chi2,
                    max_chi2: config.max_prior_chi2,
                    correction_m,
                    correction_deg,
                });
            }
            let posterior = inverse(&(information + result.information), dof);
            let share = SceneShare::of(&result.information, &information, &prior.heading);
            (Some(chi2), Some(share), posterior)
        }
        None => (None, None, None),
    };
    Ok(Accepted {
        registration: Registration {
            model: model_used,
            iterations: result.iterations,
            rms_m: result.rms_m,
            inlier_ratio: result.inlier_ratio,
            correction_m,
            correction_deg,
            prior_chi2,
            scene_share: share,
            travel_angle_deg: None,
        },
        correction,
        covariance,
        scene,
    })
}

/// The scene's own answer behind `correction` (the combined answer, about `sensor_m`): to
/// first order `x_s = H⁺ (H + Λ) x` (H the scene's information, Λ the prior's), over the
/// directions whose scene information is at least `floor` times the strongest (in weaker
/// ones the prior decided and `x_s` would only magnify the ICP's stopping tolerance).
fn scene_measurement(
    correction: &Isometry3<f64>,
    sensor_m: Point3<f64>,
    scene: &Matrix6<f64>,
    prior: Option<&Matrix6<f64>>,
    dof: Dof,
    floor: f64,
) -> SceneMeasurement {
    let fused = correction_vector(correction, sensor_m);
    let scene_inverse = pseudo_inverse(scene, dof, floor).unwrap_or_else(Matrix6::zeros);
    let combined = prior.map_or(*scene, |prior| scene + prior);
    SceneMeasurement {
        moved: scene_inverse * (combined * fused),
        information: scene * scene_inverse * scene,
    }
}

/// `correction` as the motion of `sensor_m` and the rotation vector, `[x, y, z, rotation]`.
fn correction_vector(correction: &Isometry3<f64>, sensor_m: Point3<f64>) -> Vector6<f64> {
    let moved = correction * sensor_m - sensor_m;
    let turned = correction.rotation.scaled_axis();
    Vector6::new(moved.x, moved.y, moved.z, turned.x, turned.y, turned.z)
}

/// How far the scene's own answer lies from the prior, in their combined uncertainty: the
/// squared Mahalanobis distance of the innovation. `correction` is the combined answer
/// (about `sensor_m`); to first order the scene alone would have moved the pose by
/// `x_s = H⁺ (H + Λ) x` (H the scene's information, Λ the prior's), with covariance
/// `H⁺`, so the innovation's covariance is `Λ⁻¹ + H⁺`. Directions the scene leaves
/// unconstrained contribute nothing.
fn innovation_chi2(
    correction: &Isometry3<f64>,
    sensor_m: Point3<f64>,
    scene: &Matrix6<f64>,
    prior: &Matrix6<f64>,
    dof: Dof,
) -> f64 {
    let fused = correction_vector(correction, sensor_m);
    let scene_inverse = pseudo_inverse(scene, dof, 1e-9).unwrap_or_else(Matrix6::zeros);
    let scene_only = scene_inverse * ((scene + prior) * fused);
    let Some(prior_covariance) = inverse(prior, dof) else {
        return f64::INFINITY;
    };
    match inverse(&(prior_covariance + scene_inverse), dof) {
        Some(inverse) => (scene_only.transpose() * inverse * scene_only)[(0, 0)],
        None => f64::INFINITY,
    }
}

/// `points` moved onto the plane z = 0.
fn level(points: &[Point3<f64>]) -> Vec<Point3<f64>> {
    points.iter().map(|p| Point3::new(p.x, p.y, 0.0)).collect()
}
