//! ROS 2 recordings of runs: an MCAP file in the ROS 2 profile (CDR messages, `ros2msg`
//! schemas, QoS on each channel) that `ros2 bag`, Foxglove, RViz (through `ros2 bag
//! play`) and the `mcap` tools read: the scans, their clouds, the robot's frames and
//! joints, the accelerometer, each mapping method's poses and the truth, on the robot's
//! clock. Written as the run goes, like the rerun recording; knows no ROS installation.

mod bag;
mod cdr;
mod msg_types;
mod ros_msgs;
mod sink;

pub use ros_msgs::ros_range_m;
pub use sink::{McapSink, frames, topics};
