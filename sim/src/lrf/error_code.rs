//! The URG-04LX error codes the emulator reports, and why each was chosen.
//!
//! The device reports a value below DMIN (20) instead of a distance when a step could not
//! be measured. SCIP 2.0 (C-42-03320B, table 3) lists for the URG-04LX: 0 = detected object
//! possibly at 22 m; 1, 2 = reflected light has low intensity; 6, 10..17 = others; 7 =
//! neighbouring steps have errors; 8 = intensity difference of the two waves; 9 = same step
//! failed in the last two scans; 18 = strong reflective object; 19 = non-measurable step.
//! The emulator models four situations and gives each the code whose meaning fits it:

/// Why a beam gave no distance, and the raw value the device reports for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LrfErrorCode {
    /// Nothing within the reporting range: no surface along the beam, or one beyond DMAX
    /// (5600 mm). Code 0, "detected object possibly at 22 m": the phase-difference ranging
    /// of the URG-04LX is unambiguous only within its range, and 0 is the code it gives
    /// when the return does not place an object inside it; clients (urg_library, ROS
    /// urg_node) read it as "nothing in range".
    NoReturn,
    /// A surface is there, but its echo is too weak to measure: a grazing incidence past
    /// `sensors.lrf.grazing_limit_deg`, a surface marked `dark` farther than
    /// `sensors.lrf.dark_max_range_m` allows at its incidence, or a return the measured
    /// incidence table lost (the `incidence_bias` error source). Code 1, "reflected light has low intensity" (code 2
    /// has the same meaning in the specification; the emulator uses 1 for every weak echo).
    WeakReflection,
    /// A shiny surface seen nearly head-on: its mirror reflection goes straight back into the
    /// receiver and saturates it. Code 18, "strong reflective object".
    StrongReflection,
    /// A surface closer than DMIN (20 mm): the device measures it, but cannot report it as
    /// a distance. Code 19, "non-measurable step": the specification has no code for "too
    /// near" on the URG-04LX, and 19 is the generic "this step could not be measured".
    TooClose,
}

impl LrfErrorCode {
    /// The raw value the device reports in place of a distance.
    pub const fn code(self) -> u16 {
        match self {
            Self::NoReturn => 0,
            Self::WeakReflection => 1,
            Self::StrongReflection => 18,
            Self::TooClose => 19,
        }
    }

    /// The emulator's error for a raw value, if the value is one of the codes it reports.
    pub const fn from_code(code: u16) -> Option<Self> {
        match code {
            0 => Some(Self::NoReturn),
            1 => Some(Self::WeakReflection),
            18 => Some(Self::StrongReflection),
            19 => Some(Self::TooClose),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_code_is_below_dmin_and_round_trips() {
        for error in [
            LrfErrorCode::NoReturn,
            LrfErrorCode::WeakReflection,
            LrfErrorCode::StrongReflection,
            LrfErrorCode::TooClose,
        ] {
            assert!(error.code() < 20, "{error:?} -> {}", error.code());
            assert_eq!(LrfErrorCode::from_code(error.code()), Some(error));
        }
        assert_eq!(LrfErrorCode::from_code(7), None);
    }
}
