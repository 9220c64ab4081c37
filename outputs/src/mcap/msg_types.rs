//! The ROS 2 message types a recording carries, as `ros2msg` schemas: each type's fields
//! (those of the ROS 2 distributions' `common_interfaces`), followed by every type it uses,
//! each once, after a `MSG:` separator, so a reader needs no ROS installation to decode.

/// A ROS 2 message type: its full name and its fields, and the types those use.
#[derive(Debug)]
pub struct MsgType {
    /// `package/msg/Name`.
    pub name: &'static str,
    /// The `.msg` fields, types fully qualified.
    pub fields: &'static str,
    /// The message types the fields use directly.
    pub uses: &'static [&'static MsgType],
}

impl MsgType {
    /// The schema text: the fields, then each used type (depth first, once each).
    pub fn schema_text(&self) -> String {
        let mut used = Vec::new();
        collect_uses(self, &mut used);
        let mut text = self.fields.to_owned();
        for msg in used {
            text.push_str(&"=".repeat(80));
            text.push('\n');
            text.push_str("MSG: ");
            text.push_str(&msg.name.replace("/msg/", "/"));
            text.push('\n');
            text.push_str(msg.fields);
        }
        text
    }
}

fn collect_uses(msg: &MsgType, out: &mut Vec<&'static MsgType>) {
    for &used in msg.uses {
        if !out.iter().any(|known| known.name == used.name) {
            out.push(used);
            collect_uses(used, out);
        }
    }
}

/// `builtin_interfaces/msg/Time`.
pub static TIME: MsgType = MsgType {
    name: "builtin_interfaces/msg/Time",
    fields: "int32 sec\nuint32 nanosec\n",
    uses: &[],
};

/// `std_msgs/msg/Header`.
pub static HEADER: MsgType = MsgType {
    name: "std_msgs/msg/Header",
    fields: "builtin_interfaces/Time stamp\nstring frame_id\n",
    uses: &[&TIME],
};

/// `std_msgs/msg/String`.
pub static STRING: MsgType = MsgType {
    name: "std_msgs/msg/String",
    fields: "string data\n",
    uses: &[],
};

/// `rosgraph_msgs/msg/Clock`.
pub static CLOCK: MsgType = MsgType {
    name: "rosgraph_msgs/msg/Clock",
    fields: "builtin_interfaces/Time clock\n",
    uses: &[&TIME],
};

/// `geometry_msgs/msg/Vector3`.
pub static VECTOR3: MsgType = MsgType {
    name: "geometry_msgs/msg/Vector3",
    fields: "float64 x\nfloat64 y\nfloat64 z\n",
    uses: &[],
};

/// `geometry_msgs/msg/Point`.
pub static POINT: MsgType = MsgType {
    name: "geometry_msgs/msg/Point",
    fields: "float64 x\nfloat64 y\nfloat64 z\n",
    uses: &[],
};

/// `geometry_msgs/msg/Quaternion`.
pub static QUATERNION: MsgType = MsgType {
    name: "geometry_msgs/msg/Quaternion",
    fields: "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
    uses: &[],
};

/// `geometry_msgs/msg/Pose`.
pub static POSE: MsgType = MsgType {
    name: "geometry_msgs/msg/Pose",
    fields: "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
    uses: &[&POINT, &QUATERNION],
};

/// `geometry_msgs/msg/PoseWithCovariance`.
pub static POSE_WITH_COVARIANCE: MsgType = MsgType {
    name: "geometry_msgs/msg/PoseWithCovariance",
    fields: "geometry_msgs/Pose pose\nfloat64[36] covariance\n",
    uses: &[&POSE],
};

/// `geometry_msgs/msg/Twist`.
pub static TWIST: MsgType = MsgType {
    name: "geometry_msgs/msg/Twist",
    fields: "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n",
    uses: &[&VECTOR3],
};

/// `geometry_msgs/msg/TwistWithCovariance`.
pub static TWIST_WITH_COVARIANCE: MsgType = MsgType {
    name: "geometry_msgs/msg/TwistWithCovariance",
    fields: "geometry_msgs/Twist twist\nfloat64[36] covariance\n",
    uses: &[&TWIST],
};

/// `geometry_msgs/msg/Transform`.
pub static TRANSFORM: MsgType = MsgType {
    name: "geometry_msgs/msg/Transform",
    fields: "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
    uses: &[&VECTOR3, &QUATERNION],
};

/// `geometry_msgs/msg/TransformStamped`.
pub static TRANSFORM_STAMPED: MsgType = MsgType {
    name: "geometry_msgs/msg/TransformStamped",
    fields: "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
    uses: &[&HEADER, &TRANSFORM],
};

/// `tf2_msgs/msg/TFMessage`.
pub static TF_MESSAGE: MsgType = MsgType {
    name: "tf2_msgs/msg/TFMessage",
    fields: "geometry_msgs/TransformStamped[] transforms\n",
    uses: &[&TRANSFORM_STAMPED],
};

/// `sensor_msgs/msg/LaserScan`.
pub static LASER_SCAN: MsgType = MsgType {
    name: "sensor_msgs/msg/LaserScan",
    fields: "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\n\
             float32 angle_increment\nfloat32 time_increment\nfloat32 scan_time\n\
             float32 range_min\nfloat32 range_max\nfloat32[] ranges\nfloat32[] intensities\n",
    uses: &[&HEADER],
};

/// `sensor_msgs/msg/PointField`.
pub static POINT_FIELD: MsgType = MsgType {
    name: "sensor_msgs/msg/PointField",
    fields: "uint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\nuint8 INT32=5\n\
             uint8 UINT32=6\nuint8 FLOAT32=7\nuint8 FLOAT64=8\n\
             string name\nuint32 offset\nuint8 datatype\nuint32 count\n",
    uses: &[],
};

/// `sensor_msgs/msg/PointCloud2`.
pub static POINT_CLOUD2: MsgType = MsgType {
    name: "sensor_msgs/msg/PointCloud2",
    fields: "std_msgs/Header header\nuint32 height\nuint32 width\n\
             sensor_msgs/PointField[] fields\nbool is_bigendian\nuint32 point_step\n\
             uint32 row_step\nuint8[] data\nbool is_dense\n",
    uses: &[&HEADER, &POINT_FIELD],
};

/// `sensor_msgs/msg/JointState`.
pub static JOINT_STATE: MsgType = MsgType {
    name: "sensor_msgs/msg/JointState",
    fields: "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n\
             float64[] effort\n",
    uses: &[&HEADER],
};

/// `sensor_msgs/msg/Imu`.
pub static IMU: MsgType = MsgType {
    name: "sensor_msgs/msg/Imu",
    fields: "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\n\
             float64[9] orientation_covariance\ngeometry_msgs/Vector3 angular_velocity\n\
             float64[9] angular_velocity_covariance\ngeometry_msgs/Vector3 linear_acceleration\n\
             float64[9] linear_acceleration_covariance\n",
    uses: &[&HEADER, &QUATERNION, &VECTOR3],
};

/// `nav_msgs/msg/Odometry`.
pub static ODOMETRY: MsgType = MsgType {
    name: "nav_msgs/msg/Odometry",
    fields: "std_msgs/Header header\nstring child_frame_id\n\
             geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n",
    uses: &[&HEADER, &POSE_WITH_COVARIANCE, &TWIST_WITH_COVARIANCE],
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_schema_lists_every_used_type_once_after_its_fields() {
        let text = ODOMETRY.schema_text();
        assert!(text.starts_with("std_msgs/Header header\n"), "{text}");
        for name in [
            "std_msgs/Header",
            "builtin_interfaces/Time",
            "geometry_msgs/PoseWithCovariance",
            "geometry_msgs/Pose",
            "geometry_msgs/Point",
            "geometry_msgs/Quaternion",
            "geometry_msgs/TwistWithCovariance",
            "geometry_msgs/Twist",
            "geometry_msgs/Vector3",
        ] {
            let header = format!("MSG: {name}\n");
            assert_eq!(text.matches(&header).count(), 1, "{name} in\n{text}");
        }
    }
}
