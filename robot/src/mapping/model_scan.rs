//! The paper's interpolated model scan (eq. 8): the "plausible model" of Fig. 9 at the
//! current sensor height, built from two earlier scans that bracket it.
//!
//! Reading of eq. (8): the interpolated sensor pose `T_i = interpolate_pose(T1, T2, r)` is
//! where the sensor would have been at height h_i; `H_i1` re-expresses scan 1's laser-frame
//! points from that pose, `p_i = T_i p1` (the same as `T_i T1⁻¹` applied to scan 1's points
//! in the world). The profile scan 1 measured is thus moved to the current height (and to
//! the interpolated position and heading): for surfaces that are vertical and run along the
//! robot's travel, such as corridor walls, these are the points a scan at h_i would see.
//! Scan 1 is used for r <= 0.5, scan 2 for r > 0.5: the nearer one in height.
//!
//! Note the model also moves horizontally, by the interpolated share of the travel between
//! the two scans: features across the travel direction (a box against the wall) appear
//! shifted in the model by up to half that travel.

use nalgebra::{Isometry3, Point3};

use super::{InterpolationError, interpolate_pose, interpolation_ratio};

/// One earlier level scan as the mapper keeps it: where the sensor was, at what height, and
/// what it saw.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedScan {
    /// The sensor (laser) pose in the world when the scan was taken.
    pub world_from_laser: Isometry3<f64>,
    /// The sensor height the scan was taken at, m (the quantity of eq. 3: the same height
    /// measure for every scan, e.g. the arm's height above the body's upper surface).
    pub height_m: f64,
    /// The measured points in the laser frame, m.
    pub points_in_laser_m: Vec<Point3<f64>>,
}

impl PlacedScan {
    /// The points in the world frame, m: `world_from_laser * p`. The model when no pair of
    /// earlier scans brackets the current height (see
    /// [`Bracket::NoBracket`](super::Bracket::NoBracket)).
    pub fn points_in_world_m(&self) -> Vec<Point3<f64>> {
        self.points_in_laser_m
            .iter()
            .map(|p| self.world_from_laser * p)
            .collect()
    }
}

/// Which earlier scan an interpolated model takes its points from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelSide {
    /// The lower scan (scan 1, height h1): r <= 0.5.
    Lower,
    /// The upper scan (scan 2, height h2): r > 0.5.
    Upper,
}

/// The model of eq. (8) for the current height: the interpolated sensor pose and the
/// chosen scan's points re-expressed from it, in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelScan {
    /// The interpolated sensor pose `T_i` at the current height (eq. 2, 4-7).
    pub world_from_laser: Isometry3<f64>,
    /// The interpolation ratio r of eq. (3), in [0, 1].
    pub r: f64,
    /// Which scan the points come from.
    pub side: ModelSide,
    /// The model points in the world frame, m: `world_from_laser * p` for the chosen
    /// scan's laser-frame points `p`.
    pub points_in_world_m: Vec<Point3<f64>>,
}

impl ModelScan {
    /// The model at `height_m` (h_i) from the `lower` (scan 1, h1) and `upper` (scan 2, h2)
    /// earlier scans.
    ///
    /// Errors: the heights fail [`interpolation_ratio`]; a pose, or a point of the chosen
    /// scan, is not finite.
    pub fn interpolate(
        lower: &PlacedScan,
        upper: &PlacedScan,
        height_m: f64,
    ) -> Result<Self, InterpolationError> {
        let r = interpolation_ratio(height_m, lower.height_m, upper.height_m)?;
        check_pose(&lower.world_from_laser, "lower")?;
        check_pose(&upper.world_from_laser, "upper")?;
        let world_from_laser =
            interpolate_pose(&lower.world_from_laser, &upper.world_from_laser, r);
        let (side, chosen, which) = if r <= 0.5 {
            (ModelSide::Lower, lower, "lower")
        } else {
            (ModelSide::Upper, upper, "upper")
        };
        if let Some((index, p)) = chosen
            .points_in_laser_m
            .iter()
            .enumerate()
            .find(|(_, p)| !p.iter().all(|c| c.is_finite()))
        {
            return Err(InterpolationError::NonFinitePoint {
                which,
                index,
                x: p.x,
                y: p.y,
                z: p.z,
            });
        }
        let points_in_world_m = chosen
            .points_in_laser_m
            .iter()
            .map(|p| world_from_laser * p)
            .collect();
        Ok(Self {
            world_from_laser,
            r,
            side,
            points_in_world_m,
        })
    }
}

/// An error if `pose` is not finite.
fn check_pose(pose: &Isometry3<f64>, which: &'static str) -> Result<(), InterpolationError> {
    let finite = pose.translation.vector.iter().all(|c| c.is_finite())
        && pose.rotation.coords.iter().all(|c| c.is_finite());
    if finite {
        Ok(())
    } else {
        Err(InterpolationError::NonFinitePose {
            which,
            pose: format!("{pose:?}"),
        })
    }
}
