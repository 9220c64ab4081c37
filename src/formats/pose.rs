//! A rigid transform as the run files store it.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

/// A rigid transform as it is stored: translation (m) and unit quaternion (x, y, z, w).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StoredPose {
    /// Translation, m.
    pub xyz_m: [f64; 3],
    /// Rotation quaternion, x y z w.
    pub quat_xyzw: [f64; 4],
}

impl StoredPose {
    /// `iso` as stored.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        let t = iso.translation.vector;
        let q = iso.rotation.quaternion().coords;
        Self {
            xyz_m: [t.x, t.y, t.z],
            quat_xyzw: [q.x, q.y, q.z, q.w],
        }
    }

    /// The transform (the quaternion normalised, unless it is a unit quaternion to within
    /// rounding: normalising one again moves its last bits, so a pose read back from a
    /// run file would differ from the pose the run wrote).
    pub fn to_isometry(self) -> Isometry3<f64> {
        let [x, y, z] = self.xyz_m;
        let [qx, qy, qz, qw] = self.quat_xyzw;
        let quaternion = Quaternion::new(qw, qx, qy, qz);
        let rotation = if (quaternion.norm_squared() - 1.0).abs() <= 8.0 * f64::EPSILON {
            UnitQuaternion::new_unchecked(quaternion)
        } else {
            UnitQuaternion::new_normalize(quaternion)
        };
        Isometry3::from_parts(Translation3::new(x, y, z), rotation)
    }
}

impl From<&Isometry3<f64>> for StoredPose {
    fn from(iso: &Isometry3<f64>) -> Self {
        Self::from_isometry(iso)
    }
}
