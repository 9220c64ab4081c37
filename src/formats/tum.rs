//! Trajectories in the TUM RGB-D format (`t x y z qx qy qz qw`), which evo, rpg_trajectory
//! _evaluation and most SLAM tools read.

use std::io::Write;

use crawler_robot::time::Timestamp;
use nalgebra::Isometry3;

/// Writes one pose per line: time in seconds, translation in metres, quaternion x y z w.
pub fn write_tum(
    mut writer: impl Write,
    poses: &[(Timestamp, Isometry3<f64>)],
) -> std::io::Result<()> {
    writeln!(
        writer,
        "# t x y z qx qy qz qw (s at each scan's first beam, m; base_link in the map frame)"
    )?;
    for (stamp, pose) in poses {
        let t = pose.translation.vector;
        let q = pose.rotation.quaternion().coords;
        writeln!(
            writer,
            "{:.6} {:.6} {:.6} {:.6} {:.9} {:.9} {:.9} {:.9}",
            stamp.as_secs_f64(),
            t.x,
            t.y,
            t.z,
            q.x,
            q.y,
            q.z,
            q.w
        )?;
    }
    writer.flush()
}
