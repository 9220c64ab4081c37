//! Which correspondences within the distance an iteration keeps.

use serde::{Deserialize, Serialize};

/// Which of the correspondences within the distance an iteration uses.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum OutlierRejection {
    /// All of them: the distance (and its schedule) is the only gate. The default: ranking
    /// by distance drops first the pairs that are far because the estimate is still off,
    /// and in a corridor those are the few on faces across it that fix the position along
    /// it (measured on the noisy ray-cast corridor of the tests: trimmed 0.9 stalls 6-9 cm
    /// short, this reaches 2-3 mm).
    #[default]
    None,
    /// The closest `keep_fraction` of them (rounded up), in (0, 1]: a trimmed ICP.
    Trimmed {
        /// Fraction kept, in (0, 1].
        keep_fraction: f64,
    },
    /// Those no farther than `factor` times the median correspondence distance.
    MedianMultiple {
        /// Multiple of the median, >= 1.
        factor: f64,
    },
}
