//! A reference feature: a corner or an edge point of a known object, defined by its faces.

use nalgebra::Point3;

use super::Face;

/// A reference point of the scene, measured the way a metrologist measures a machined
/// part: fit a plane to each face that defines it, then intersect the planes.
///
/// Three faces define a corner (the intersection of the three planes); two define an edge,
/// and the point reported is the one on the intersection line nearest `nominal_m`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceFeature {
    /// The reference's name (as in the paper's table: "A", "B", ...).
    pub name: String,
    /// The faces that define the point: 3 for a corner, 2 for an edge.
    pub faces: Vec<Face>,
    /// Where the point is by design, map frame, m: the centre of the region of interest,
    /// and for an edge the point the measured one is nearest to.
    pub nominal_m: Point3<f64>,
}

impl ReferenceFeature {
    /// The corner `name` where the three `faces` meet, nominally at `nominal_m` (map frame).
    pub fn corner(name: impl Into<String>, faces: [Face; 3], nominal_m: Point3<f64>) -> Self {
        Self {
            name: name.into(),
            faces: faces.into(),
            nominal_m,
        }
    }

    /// The point `name` on the edge where the two `faces` meet, nearest `nominal_m` (map
    /// frame).
    pub fn edge(name: impl Into<String>, faces: [Face; 2], nominal_m: Point3<f64>) -> Self {
        Self {
            name: name.into(),
            faces: faces.into(),
            nominal_m,
        }
    }
}
