//! A planar rectangular region of interest: one face of a reference object.

use nalgebra::{Point3, Unit, Vector3};

use super::Plane;

/// Largest |cos| between a face's `u_axis` and its normal: they must be perpendicular.
const MAX_AXIS_COS: f64 = 1e-6;

/// A face description that is not a rectangle in a plane.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FaceError {
    /// The centre, the normal or the u axis has a NaN or infinite component.
    #[error("face '{face}': the centre, normal or u axis is not finite")]
    NonFinite {
        /// The face.
        face: String,
    },
    /// The u axis is not in the face plane.
    #[error(
        "face '{face}': u axis is not perpendicular to the normal (cos {cos:.3e}, at most \
         {MAX_AXIS_COS:e} allowed)"
    )]
    AxisNotInPlane {
        /// The face.
        face: String,
        /// Cosine of the angle between the u axis and the normal.
        cos: f64,
    },
    /// A half extent is not a finite positive length.
    #[error(
        "face '{face}': half extents u {half_extent_u_m} m, v {half_extent_v_m} m must be \
         finite and > 0"
    )]
    InvalidExtent {
        /// The face.
        face: String,
        /// Half extent along u, m.
        half_extent_u_m: f64,
        /// Half extent along v, m.
        half_extent_v_m: f64,
    },
}

/// A rectangle in a plane of the map frame: the nominal position of one face of a reference
/// object (a machined block, a stair tread), used to pick the cloud points that measure it.
///
/// The rectangle spans `center_m ± half_extent_u_m * u_axis ± half_extent_v_m * v_axis`,
/// with `v_axis = normal × u_axis`. By convention the normal points out of the solid (up
/// for a tread, towards the approaching robot for a riser); the fitted planes take its
/// orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    name: String,
    center_m: Point3<f64>,
    normal: Unit<Vector3<f64>>,
    u_axis: Unit<Vector3<f64>>,
    half_extent_u_m: f64,
    half_extent_v_m: f64,
}

impl Face {
    /// The face `name` centred at `center_m` (map frame, m) with outward `normal`, in-plane
    /// `u_axis` and half extents along u and v = normal × u, m.
    ///
    /// Errors if a vector is not finite, `u_axis` is not perpendicular to `normal` (|cos| >
    /// 1e-6) or a half extent is not finite and positive.
    pub fn try_new(
        name: impl Into<String>,
        center_m: Point3<f64>,
        normal: Unit<Vector3<f64>>,
        u_axis: Unit<Vector3<f64>>,
        half_extent_u_m: f64,
        half_extent_v_m: f64,
    ) -> Result<Self, FaceError> {
        let face = name.into();
        let finite = center_m
            .iter()
            .chain(normal.iter())
            .chain(u_axis.iter())
            .all(|c| c.is_finite());
        if !finite {
            return Err(FaceError::NonFinite { face });
        }
        let cos = normal.dot(&u_axis);
        if cos.abs() > MAX_AXIS_COS {
            return Err(FaceError::AxisNotInPlane { face, cos });
        }
        let valid = |h: f64| h.is_finite() && h > 0.0;
        if !(valid(half_extent_u_m) && valid(half_extent_v_m)) {
            return Err(FaceError::InvalidExtent {
                face,
                half_extent_u_m,
                half_extent_v_m,
            });
        }
        Ok(Self {
            name: face,
            center_m,
            normal,
            u_axis,
            half_extent_u_m,
            half_extent_v_m,
        })
    }

    /// The face's name, used in diagnostics and errors.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Centre of the rectangle, map frame, m.
    pub fn center_m(&self) -> Point3<f64> {
        self.center_m
    }

    /// Outward unit normal, map frame.
    pub fn normal(&self) -> Unit<Vector3<f64>> {
        self.normal
    }

    /// First in-plane axis, map frame.
    pub fn u_axis(&self) -> Unit<Vector3<f64>> {
        self.u_axis
    }

    /// Second in-plane axis, `normal × u_axis`, map frame.
    pub fn v_axis(&self) -> Unit<Vector3<f64>> {
        Unit::new_normalize(self.normal.cross(&self.u_axis))
    }

    /// Half extent along u, m.
    pub fn half_extent_u_m(&self) -> f64 {
        self.half_extent_u_m
    }

    /// Half extent along v, m.
    pub fn half_extent_v_m(&self) -> f64 {
        self.half_extent_v_m
    }

    /// The nominal plane of the face, oriented by its normal.
    pub fn plane(&self) -> Plane {
        Plane::through(&self.center_m, self.normal)
    }

    /// The points of `cloud_points_m` (map frame, m) that measure this face:
    ///
    /// * within `band_m` of the nominal plane (|distance| <= band);
    /// * inside the rectangle shrunk by `edge_margin_m` on every side, so that points of a
    ///   neighbouring face near a shared edge (and the rounded edge itself) are left out;
    /// * if `around` is `Some((center_m, radius_m))`, within `radius_m` of `center_m`.
    ///
    /// All bounds are inclusive. A margin of half the smaller extent or more leaves an empty
    /// rectangle, and a negative or NaN band or radius selects nothing; the result is then
    /// empty, which the measurements report as an unsupported face.
    pub fn select(
        &self,
        cloud_points_m: &[Point3<f64>],
        band_m: f64,
        edge_margin_m: f64,
        around: Option<(Point3<f64>, f64)>,
    ) -> Vec<Point3<f64>> {
        let v_axis = self.v_axis();
        let limit_u_m = self.half_extent_u_m - edge_margin_m;
        let limit_v_m = self.half_extent_v_m - edge_margin_m;
        cloud_points_m
            .iter()
            .filter(|p| {
                let d = *p - self.center_m;
                let within_around = match around {
                    Some((center_m, radius_m)) => (*p - center_m).norm() <= radius_m,
                    None => true,
                };
                self.normal.dot(&d).abs() <= band_m
                    && self.u_axis.dot(&d).abs() <= limit_u_m
                    && v_axis.dot(&d).abs() <= limit_v_m
                    && within_around
            })
            .copied()
            .collect()
    }
}
