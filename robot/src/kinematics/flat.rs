//! Keep-flat: the arm holding the sensor level in the world while the body pitches.

use super::{ArmJoints, ArmModel, IkError, PlanarPose};

impl ArmModel {
    /// The joint angles that put the scan origin at (`x_m`, `z_m`) in base_link with the
    /// sensor level in the world, for a body pitched by `body_pitch_rad` (about its +y,
    /// positive nose down): the laser's pitch in base_link is `-body_pitch_rad`.
    ///
    /// The arm turns only about y, so a body roll is not compensated.
    pub fn solve_flat(
        &self,
        x_m: f64,
        z_m: f64,
        body_pitch_rad: f64,
    ) -> Result<ArmJoints, IkError> {
        self.solve(PlanarPose::new(x_m, z_m, -body_pitch_rad))
    }

    /// As [`ArmModel::solve_flat`], with the scan origin `height_above_top_m` above the
    /// body's upper surface (the `body_top` frame), measured along base_link's z.
    pub fn solve_flat_at_height(
        &self,
        height_above_top_m: f64,
        x_m: f64,
        body_pitch_rad: f64,
    ) -> Result<ArmJoints, IkError> {
        self.solve(self.flat_at_height(height_above_top_m, x_m, body_pitch_rad))
    }

    /// The laser's pose in base_link that [`ArmModel::solve_flat_at_height`] solves for:
    /// the scan origin `height_above_top_m` above the body's upper surface at `x_m`, level
    /// in the world for a body pitched by `body_pitch_rad`.
    pub fn flat_at_height(
        &self,
        height_above_top_m: f64,
        x_m: f64,
        body_pitch_rad: f64,
    ) -> PlanarPose {
        PlanarPose::new(
            x_m,
            self.body_top_height_m() + height_above_top_m,
            -body_pitch_rad,
        )
    }

    /// As [`ArmModel::solve_flat`], with the scan origin `height_m` above the point of the
    /// body's upper surface at `x_m`, measured along the world's vertical for a body rolled
    /// by `body_roll_rad` and pitched by `body_pitch_rad` (so that a vertical sweep of a
    /// tilted robot moves the sensor straight up in the world, as the paper's does). The
    /// arm moves only in base_link's x-z plane: the vertical's sideways part under a roll
    /// (h sin(roll) cos(pitch)) is left, and eq. (1) accounts for it.
    pub fn solve_flat_along_vertical(
        &self,
        height_m: f64,
        x_m: f64,
        body_roll_rad: f64,
        body_pitch_rad: f64,
    ) -> Result<ArmJoints, IkError> {
        // World up in base_link: (R_x(roll) R_y(pitch))^T z.
        let up_x = -body_pitch_rad.sin();
        let up_z = body_roll_rad.cos() * body_pitch_rad.cos();
        self.solve_flat(
            x_m + height_m * up_x,
            self.body_top_height_m() + height_m * up_z,
            body_pitch_rad,
        )
    }
}
