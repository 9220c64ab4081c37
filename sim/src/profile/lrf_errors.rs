//! One URG-04LX unit's systematic range errors, as drawn: what the emulator adds to the
//! true range of each reading besides its repeatability noise, and where the measured
//! table loses a return.

use serde::{Deserialize, Serialize};

use super::measured_04lx::{
    LAST_ANGLE_DEG, LOSS_RANGE_AT_80_DEG_M, distance_bias_m, incidence_bias_m,
};

/// Below this incidence the measured table lost no return at any of its distances, deg:
/// its 60 deg column returned the target to 1.75 m.
const LOSS_FREE_BELOW_DEG: f64 = 60.0;

/// One unit's range errors. All zero (and off) for the ideal twin.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LrfErrors {
    /// This unit's constant range offset, m.
    pub unit_offset_m: f64,
    /// The warm-up drift's offset at power-on, m; it settles towards zero.
    pub warmup_offset_at_power_on_m: f64,
    /// The settling's time constant, s (0: no drift).
    pub warmup_time_constant_s: f64,
    /// Time from power-on to the run's start, s.
    pub warmup_elapsed_at_start_s: f64,
    /// Whether the head-on error changes with distance (the measured slope).
    pub distance_bias: bool,
    /// Whether readings change with incidence as measured, and are lost where the table
    /// lost them.
    pub incidence_bias: bool,
}

impl LrfErrors {
    /// The warm-up drift `since_start_s` into the run, m.
    pub fn warmup_offset_m(&self, since_start_s: f64) -> f64 {
        if self.warmup_time_constant_s <= 0.0 {
            return 0.0;
        }
        let since_power_on_s = self.warmup_elapsed_at_start_s + since_start_s.max(0.0);
        self.warmup_offset_at_power_on_m * (-since_power_on_s / self.warmup_time_constant_s).exp()
    }

    /// What this unit adds to a true range `range_m` met at `incidence_deg`,
    /// `since_start_s` into the run, m.
    pub fn offset_m(&self, range_m: f64, incidence_deg: f64, since_start_s: f64) -> f64 {
        let mut offset_m = self.unit_offset_m + self.warmup_offset_m(since_start_s);
        if self.distance_bias {
            offset_m += distance_bias_m(range_m);
        }
        if self.incidence_bias {
            offset_m += incidence_bias_m(range_m, incidence_deg);
        }
        offset_m
    }

    /// The offset every reading shares at the run's start, m: the unit's and the warm-up's.
    pub fn constant_offset_m(&self) -> f64 {
        self.unit_offset_m + self.warmup_offset_m(0.0)
    }

    /// Whether the measured table would lose this return: above 60 deg (where the table lost
    /// none), past the range at which a diffuse surface returns as little power as the
    /// table's target did where the 80 deg column lost it, `cos(i) / r^2 = cos(80 deg) /
    /// (1.42 m)^2` (at 60 deg that is 2.41 m, beyond the table's 1.75 m).
    pub fn loses_return(&self, range_m: f64, incidence_deg: f64) -> bool {
        if !self.incidence_bias || incidence_deg <= LOSS_FREE_BELOW_DEG {
            return false;
        }
        let cos = incidence_deg.to_radians().cos().max(0.0);
        let max_range_m = LOSS_RANGE_AT_80_DEG_M * (cos / LAST_ANGLE_DEG.to_radians().cos()).sqrt();
        range_m > max_range_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_drift_settles_exponentially_from_power_on() {
        let errors = LrfErrors {
            warmup_offset_at_power_on_m: 0.006,
            warmup_time_constant_s: 1400.0,
            warmup_elapsed_at_start_s: 300.0,
            ..LrfErrors::default()
        };
        let at_start = errors.warmup_offset_m(0.0);
        assert!((at_start - 0.006 * (-300.0_f64 / 1400.0).exp()).abs() < 1e-15);
        let settled = errors.warmup_offset_m(3.0 * 1400.0 - 300.0);
        assert!(
            (settled / 0.006 - (-3.0_f64).exp()).abs() < 1e-12,
            "{settled}"
        );
        assert_eq!(LrfErrors::default().warmup_offset_m(10.0), 0.0);
    }

    #[test]
    fn returns_are_lost_only_at_high_incidence_and_range() {
        let errors = LrfErrors {
            incidence_bias: true,
            ..LrfErrors::default()
        };
        assert!(!errors.loses_return(1.40, 80.0));
        assert!(errors.loses_return(1.45, 80.0));
        assert!(!errors.loses_return(2.3, 61.0));
        assert!(errors.loses_return(2.3, 70.0), "70 deg: 1.99 m");
        assert!(!errors.loses_return(5.0, 60.0), "none lost at 60 deg");
        assert!(!LrfErrors::default().loses_return(3.0, 79.0), "off");
    }
}
