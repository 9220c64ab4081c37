//! An MCAP file in the ROS 2 profile, written as the run goes: one schema per message
//! type (`ros2msg`), one channel per topic (`cdr`, with the QoS a ROS 2 publisher would
//! have offered), messages stamped on the robot's clock. What `ros2 bag`, Foxglove and
//! the `mcap` tools read.

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crawler_robot::time::Timestamp;

use super::msg_types::MsgType;
use crawler_twin::{Error, Result};

/// A topic: its name, its message type, and whether late subscribers get its last
/// message (`transient_local` durability: `/tf_static`, `/robot_description`, maps).
#[derive(Debug, Clone, Copy)]
pub struct Topic<'a> {
    /// The topic's name.
    pub name: &'a str,
    /// Its message type.
    pub msg: &'static MsgType,
    /// Whether it is latched (`transient_local`).
    pub latched: bool,
}

/// The QoS profile a channel was offered with, as rosbag2 stores it (its integer enums:
/// keep-last history, reliable, volatile or transient-local, automatic liveliness).
fn offered_qos_profiles(latched: bool) -> String {
    let (depth, durability) = if latched { (1, 1) } else { (10, 2) };
    format!(
        "- history: 1\n  depth: {depth}\n  reliability: 1\n  durability: {durability}\n  \
         deadline:\n    sec: 0\n    nsec: 0\n  lifespan:\n    sec: 0\n    nsec: 0\n  \
         liveliness: 1\n  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n  \
         avoid_ros_namespace_conventions: false\n"
    )
}

/// A ROS 2 MCAP file being written. A failed write does not stop the run: the first
/// failure is kept and [`RosBag::finish`] reports it.
pub struct RosBag {
    path: PathBuf,
    writer: mcap::Writer<BufWriter<File>>,
    schemas: HashMap<&'static str, u16>,
    channels: HashMap<String, u16>,
    sequence: u32,
    failure: Option<String>,
}

impl std::fmt::Debug for RosBag {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RosBag")
            .field("path", &self.path)
            .field("channels", &self.channels.len())
            .finish_non_exhaustive()
    }
}

impl RosBag {
    /// Creates the file at `path` (and its folder).
    pub fn create(path: &Path) -> Result<Self> {
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|source| Error::Io {
                action: "creating",
                path: parent.to_owned(),
                source,
            })?;
        }
        let file = File::create(path).map_err(|source| Error::Io {
            action: "creating",
            path: path.to_owned(),
            source,
        })?;
        let writer = mcap::WriteOptions::new()
            .profile("ros2")
            .library(concat!("crawler-twin ", env!("CARGO_PKG_VERSION")))
            .compression(Some(mcap::Compression::Lz4))
            .create(BufWriter::new(file))
            .map_err(|err| mcap_error(path, &err))?;
        Ok(Self {
            path: path.to_owned(),
            writer,
            schemas: HashMap::new(),
            channels: HashMap::new(),
            sequence: 0,
            failure: None,
        })
    }

    /// Writes `data` (a CDR message of `topic`'s type) on `topic`, stamped `stamp`.
    pub fn write(&mut self, topic: Topic<'_>, stamp: Timestamp, data: &[u8]) {
        if let Err(err) = self.try_write(topic, stamp, data) {
            self.failure
                .get_or_insert_with(|| format!("writing {}: {err}", topic.name));
        }
    }

    fn try_write(
        &mut self,
        topic: Topic<'_>,
        stamp: Timestamp,
        data: &[u8],
    ) -> std::result::Result<(), mcap::McapError> {
        let channel_id = match self.channels.get(topic.name) {
            Some(&id) => id,
            None => {
                let schema_id = match self.schemas.get(topic.msg.name) {
                    Some(&id) => id,
                    None => {
                        let text = topic.msg.schema_text();
                        let id =
                            self.writer
                                .add_schema(topic.msg.name, "ros2msg", text.as_bytes())?;
                        self.schemas.insert(topic.msg.name, id);
                        id
                    }
                };
                let metadata = BTreeMap::from([(
                    "offered_qos_profiles".to_owned(),
                    offered_qos_profiles(topic.latched),
                )]);
                let id = self
                    .writer
                    .add_channel(schema_id, topic.name, "cdr", &metadata)?;
                self.channels.insert(topic.name.to_owned(), id);
                id
            }
        };
        self.sequence = self.sequence.wrapping_add(1);
        self.writer.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id,
                sequence: self.sequence,
                log_time: stamp.as_nanos(),
                publish_time: stamp.as_nanos(),
            },
            data,
        )
    }

    /// Writes a metadata record `name` of string pairs.
    pub fn metadata(&mut self, name: &str, entries: BTreeMap<String, String>) {
        let record = mcap::records::Metadata {
            name: name.to_owned(),
            metadata: entries,
        };
        if let Err(err) = self.writer.write_metadata(&record) {
            self.failure
                .get_or_insert_with(|| format!("writing the metadata {name}: {err}"));
        }
    }

    /// Ends the file (its summary and index); an error if a write or the end failed.
    pub fn finish(self) -> Result<()> {
        let Self {
            path,
            mut writer,
            failure,
            ..
        } = self;
        let finished = writer.finish().map_err(|err| mcap_error(&path, &err));
        let flushed = writer.into_inner().into_inner().map_err(|err| Error::Io {
            action: "writing",
            path: path.clone(),
            source: err.into_error(),
        });
        if let Some(failure) = failure {
            return Err(Error::Recording(format!(
                "the MCAP file {} is incomplete: {failure}",
                path.display()
            )));
        }
        finished.and(flushed.map(drop))
    }
}

fn mcap_error(path: &Path, err: &mcap::McapError) -> Error {
    Error::Recording(format!("writing the MCAP file {}: {err}", path.display()))
}
