//! Point clouds in the robot's map frame and their PLY file format.
//!
//! A [`PointCloud`] is what the mapper produces: every laser return turned into a point in
//! the map frame, tagged with the scan and the mirror step it came from. [`write_ply`] and
//! [`read_ply`] store it as binary little-endian PLY, readable by CloudCompare, MeshLab and
//! Open3D, and read back for tests and replay.

mod cloud_point;
mod ply_format;
mod ply_read;
mod ply_write;
mod point_cloud;

pub use cloud_point::CloudPoint;
pub use ply_read::read_ply;
pub use ply_write::write_ply;
pub use point_cloud::PointCloud;

#[cfg(test)]
mod tests;
