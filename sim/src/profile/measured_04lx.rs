//! What a 04LX-family sensor was measured to read against the incidence angle and the
//! distance of a target, interpolated: the systematic offset (`incidence_bias_m`) and the
//! repeatability (`repeatability_sigma_m`).
//!
//! Source: the public repository `MontielAbello/ObserverProject` (commit 4739f25e, 2016),
//! file `ObserverSimulation/noise/noiserange.mat`: a UBG-04LX-F01 (the URG-04LX's sibling,
//! with the same optics, ranging method and error codes) facing a flat target at 31
//! distances 0.25..1.75 m in 50 mm steps and 5 incidence angles 0, 20, 40, 60 and 80 deg,
//! 1200 scans each, the beam facing the target. The set-up is undocumented (the target's
//! material is not stated, and an offset between the target's pivot and the spot would
//! give part of a sine-like trend): the best indication available, kept a switchable error
//! source of its own. Derived here (NaN-aware means and standard deviations over the 1200
//! scans): each cell's mean minus the same distance's mean at 0 deg (the rig's absolute
//! zero is unknown, so only the variation with angle means anything), and each cell's
//! standard deviation of single readings. At 80 deg from 1.20 m the sensor returned the
//! background (about 4.46 m) more and more often, and from 1.50 m always; the cells there
//! are the means of the returns from the target, and beyond 1.45 m, where none came, the
//! last one held.
//!
//! Between grid points both are interpolated bilinearly in (distance, angle); outside the
//! grid the nearest edge holds: nearer than 0.25 m the 0.25 m row, farther than 1.75 m the
//! 1.75 m row for the offset, and past 80 deg (reached only if `grazing_limit_deg` is
//! raised) the 80 deg column. The repeatability beyond 1.75 m grows in proportion to the
//! distance from its 1.75 m value (at 0 deg it grows from 1.5 to 3.6 mm over the table,
//! nearly in proportion); that is an extrapolation, not a measurement.

/// The grid's first distance, m.
const FIRST_RANGE_M: f64 = 0.25;
/// The grid's distance step, m.
const RANGE_STEP_M: f64 = 0.05;
/// The grid's incidence step, deg (0, 20, 40, 60, 80).
const ANGLE_STEP_DEG: f64 = 20.0;

/// The incidence of the table's last column, deg.
pub const LAST_ANGLE_DEG: f64 = 80.0;

/// The farthest distance of the table, m.
pub const LAST_RANGE_M: f64 = 1.75;

/// Where the 80 deg column's target was lost for good, m: 25 % of the readings were of the
/// background at 1.40 m, 97.5 % at 1.45 m, all from 1.50 m; half of them at about 1.42 m.
pub const LOSS_RANGE_AT_80_DEG_M: f64 = 1.42;

/// Mean reading at the angle minus the mean reading at 0 deg, mm; rows 0.25..=1.75 m,
/// columns 0, 20, 40, 60, 80 deg.
const BIAS_MM: [[f64; 5]; 31] = [
    [0.0, -17.4, -22.4, -32.3, -56.5], // 0.25 m
    [0.0, -11.8, -16.4, -27.7, -41.4], // 0.30 m
    [0.0, -10.3, -19.1, -25.8, -46.0], // 0.35 m
    [0.0, -14.3, -17.0, -28.8, -43.4], // 0.40 m
    [0.0, -18.6, -24.9, -31.1, -50.5], // 0.45 m
    [0.0, -14.8, -18.1, -29.1, -40.5], // 0.50 m
    [0.0, -6.1, -9.5, -13.9, -39.5],   // 0.55 m
    [0.0, -9.5, -13.5, -17.9, -31.1],  // 0.60 m
    [0.0, -12.3, -13.7, -17.8, -36.6], // 0.65 m
    [0.0, -7.3, -11.3, -15.6, -29.1],  // 0.70 m
    [0.0, -4.4, -9.7, -17.7, -26.5],   // 0.75 m
    [0.0, -8.4, -13.0, -21.1, -25.6],  // 0.80 m
    [0.0, -13.3, -15.6, -23.9, -14.0], // 0.85 m
    [0.0, -5.4, -5.6, -14.3, -9.9],    // 0.90 m
    [0.0, -4.4, -6.8, -15.1, -8.5],    // 0.95 m
    [0.0, -3.4, -7.7, -13.9, -0.2],    // 1.00 m
    [0.0, -10.5, -12.2, -20.8, 23.4],  // 1.05 m
    [0.0, -12.7, -14.6, -18.2, 38.7],  // 1.10 m
    [0.0, -7.0, -8.7, -7.8, 38.6],     // 1.15 m
    [0.0, -4.6, -8.1, -15.6, 28.2],    // 1.20 m
    [0.0, -11.8, -14.0, -15.1, 60.0],  // 1.25 m
    [0.0, -10.3, -13.6, -15.4, 67.0],  // 1.30 m
    [0.0, -4.5, -10.1, -12.7, 68.3],   // 1.35 m
    [0.0, -6.4, -8.4, -10.8, 27.2],    // 1.40 m
    [0.0, -5.5, -8.0, -11.0, 22.5],    // 1.45 m
    [0.0, -5.8, -4.4, -6.8, 22.5],     // 1.50 m
    [0.0, -5.3, -6.7, -3.9, 22.5],     // 1.55 m
    [0.0, -7.9, -7.1, -3.5, 22.5],     // 1.60 m
    [0.0, -4.5, -7.0, 1.9, 22.5],      // 1.65 m
    [0.0, -8.9, -7.4, 1.5, 22.5],      // 1.70 m
    [0.0, -11.4, -11.0, 3.3, 22.5],    // 1.75 m
];
/// Standard deviation of single readings, mm; rows and columns as [`BIAS_MM`].
const SIGMA_MM: [[f64; 5]; 31] = [
    [1.5, 1.9, 1.9, 2.1, 3.2], // 0.25 m
    [1.7, 1.8, 2.0, 2.5, 3.9], // 0.30 m
    [2.2, 2.3, 2.4, 2.8, 4.1], // 0.35 m
    [2.0, 2.2, 2.5, 2.9, 4.3], // 0.40 m
    [2.3, 2.5, 2.1, 3.2, 4.5], // 0.45 m
    [2.5, 2.6, 3.0, 3.6, 4.6], // 0.50 m
    [2.3, 2.7, 2.8, 3.6, 4.5], // 0.55 m
    [2.2, 2.8, 3.1, 3.9, 4.6], // 0.60 m
    [2.3, 2.8, 3.1, 3.9, 4.2], // 0.65 m
    [2.6, 2.3, 3.0, 3.9, 4.4], // 0.70 m
    [2.7, 2.7, 3.3, 4.4, 3.8], // 0.75 m
    [2.3, 3.2, 3.7, 4.3, 4.0], // 0.80 m
    [2.3, 2.8, 4.1, 4.7, 4.5], // 0.85 m
    [2.6, 2.9, 3.6, 4.7, 4.5], // 0.90 m
    [2.4, 3.1, 3.9, 5.1, 4.3], // 0.95 m
    [2.5, 2.9, 3.8, 4.6, 4.3], // 1.00 m
    [2.5, 3.0, 3.8, 4.1, 4.2], // 1.05 m
    [2.5, 2.9, 4.1, 4.6, 4.5], // 1.10 m
    [2.8, 3.4, 4.4, 4.5, 4.7], // 1.15 m
    [2.9, 3.9, 4.1, 4.9, 5.1], // 1.20 m
    [3.3, 3.7, 4.4, 4.4, 4.3], // 1.25 m
    [2.7, 4.0, 4.6, 4.2, 4.4], // 1.30 m
    [2.9, 4.1, 4.5, 4.1, 4.5], // 1.35 m
    [3.1, 3.8, 4.8, 3.9, 4.6], // 1.40 m
    [2.9, 3.8, 4.4, 3.7, 4.0], // 1.45 m
    [2.9, 3.6, 4.5, 4.0, 4.0], // 1.50 m
    [3.1, 3.5, 4.2, 3.7, 4.0], // 1.55 m
    [3.1, 3.4, 4.2, 3.8, 4.0], // 1.60 m
    [3.2, 3.4, 4.0, 3.9, 4.0], // 1.65 m
    [3.4, 3.8, 4.1, 3.9, 4.0], // 1.70 m
    [3.6, 3.3, 4.0, 4.0, 4.0], // 1.75 m
];

/// How the head-on reading's error changes with distance, mm per m: the least-squares line
/// of (mean reading at 0 deg - true distance) over the table's 31 distances is -9.10 mm/m x
/// d + 24.0 mm (residual RMS 4.3 mm). Only the slope is kept: the rig's zero is unknown, and
/// a unit's constant offset is an error source of its own.
pub const DISTANCE_SLOPE_MM_PER_M: f64 = -9.10;

/// The distance at which the distance term is zero, m: the table's middle, so the term
/// spans +-6.8 mm over the table and adds no constant of its own.
const DISTANCE_TERM_ZERO_M: f64 = 1.0;

/// The head-on reading's error at `range_m` against its value at 1 m, m: the measured
/// slope, within the table's distances (the ends hold outside it).
pub fn distance_bias_m(range_m: f64) -> f64 {
    if !range_m.is_finite() {
        return 0.0;
    }
    let within_m = range_m.clamp(FIRST_RANGE_M, LAST_RANGE_M);
    DISTANCE_SLOPE_MM_PER_M * (within_m - DISTANCE_TERM_ZERO_M) * 1e-3
}

/// The largest distance term over `low_m..=high_m`, m (it is linear, so at an end).
pub fn max_distance_bias_m(low_m: f64, high_m: f64) -> f64 {
    distance_bias_m(low_m)
        .abs()
        .max(distance_bias_m(high_m).abs())
}

/// The cell coordinates of `range_m` and `incidence_deg`: lower row and column and the
/// fractions towards the next, clamped to the grid.
fn cell(range_m: f64, incidence_deg: f64) -> (usize, f64, usize, f64) {
    let rows = BIAS_MM.len();
    let row_at = ((range_m - FIRST_RANGE_M) / RANGE_STEP_M).clamp(0.0, (rows - 1) as f64);
    let column_at = (incidence_deg / ANGLE_STEP_DEG).clamp(0.0, 4.0);
    let (row, column) = (
        (row_at.floor() as usize).min(rows - 2),
        (column_at.floor() as usize).min(3),
    );
    (row, row_at - row as f64, column, column_at - column as f64)
}

fn bilinear(table: &[[f64; 5]; 31], range_m: f64, incidence_deg: f64) -> f64 {
    let (row, fr, column, fc) = cell(range_m, incidence_deg);
    let at = |r: usize, c: usize| table[r][c];
    let near = at(row, column) * (1.0 - fc) + at(row, column + 1) * fc;
    let far = at(row + 1, column) * (1.0 - fc) + at(row + 1, column + 1) * fc;
    near * (1.0 - fr) + far * fr
}

/// How much longer (positive) or shorter the sensor reads a surface at `range_m` seen at
/// `incidence_deg` than one seen head-on, m.
pub fn incidence_bias_m(range_m: f64, incidence_deg: f64) -> f64 {
    if !(range_m.is_finite() && incidence_deg.is_finite()) {
        return 0.0;
    }
    bilinear(&BIAS_MM, range_m, incidence_deg) * 1e-3
}

/// Standard deviation of a single reading of a surface at `range_m` seen at
/// `incidence_deg`, m.
pub fn repeatability_sigma_m(range_m: f64, incidence_deg: f64) -> f64 {
    if !(range_m.is_finite() && incidence_deg.is_finite()) {
        return 0.0;
    }
    let within_mm = bilinear(&SIGMA_MM, range_m, incidence_deg);
    let growth = (range_m / LAST_RANGE_M).max(1.0);
    within_mm * growth * 1e-3
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_points_read_the_table_and_between_them_the_mean() {
        assert!((incidence_bias_m(0.25, 80.0) * 1e3 + 56.5).abs() < 1e-9);
        assert!((incidence_bias_m(0.60, 60.0) * 1e3 + 17.9).abs() < 1e-9);
        assert_eq!(incidence_bias_m(1.0, 0.0), 0.0, "head-on is the reference");
        // Halfway between 0.60 and 0.65 m and between 60 and 80 deg: the four cells' mean.
        let expected_mm = (-17.9 - 31.1 - 17.8 - 36.6) / 4.0;
        let read_mm = incidence_bias_m(0.625, 70.0) * 1e3;
        assert!(
            (read_mm - expected_mm).abs() < 1e-9,
            "{read_mm} vs {expected_mm}"
        );
        assert!((repeatability_sigma_m(0.25, 0.0) * 1e3 - 1.5).abs() < 1e-9);
    }

    #[test]
    fn outside_the_grid_the_edges_hold_and_the_noise_grows_with_range() {
        assert_eq!(incidence_bias_m(0.1, 40.0), incidence_bias_m(0.25, 40.0));
        assert_eq!(incidence_bias_m(4.0, 60.0), incidence_bias_m(1.75, 60.0));
        assert_eq!(incidence_bias_m(0.5, 85.0), incidence_bias_m(0.5, 80.0));
        let at_end = repeatability_sigma_m(1.75, 0.0);
        assert!((repeatability_sigma_m(3.5, 0.0) - 2.0 * at_end).abs() < 1e-12);
        assert_eq!(incidence_bias_m(f64::NAN, 10.0), 0.0);
    }

    #[test]
    fn the_distance_term_follows_the_measured_slope_about_1_m() {
        assert_eq!(distance_bias_m(1.0), 0.0);
        assert!((distance_bias_m(0.25) * 1e3 - 6.825).abs() < 1e-9);
        assert!((distance_bias_m(1.75) * 1e3 + 6.825).abs() < 1e-9);
        assert_eq!(distance_bias_m(5.0), distance_bias_m(1.75));
        assert!((max_distance_bias_m(0.06, 1.0) * 1e3 - 6.825).abs() < 1e-9);
    }
}
