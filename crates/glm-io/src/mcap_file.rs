//! MCAP files holding laser scans: ROS 2 `sensor_msgs/msg/LaserScan` in CDR, or
//! `foxglove.LaserScan` in JSON (as [`crate::FoxgloveMcapWriter`] writes it).
//!
//! Messages are read in file order through `mcap::io::MessageReader`, which pulls
//! bytes incrementally (memory bounded by the largest chunk, at most
//! [`MAX_MCAP_RECORD_BYTES`]). A channel is a laser
//! channel when its schema is named `sensor_msgs/msg/LaserScan` and its message
//! encoding is `cdr`, or its schema is `foxglove.LaserScan` and its encoding `json`.
//! The topic is the one given, else the first laser topic met.
use crate::cdr::LaserScanMsg;
use crate::error::{Location, ReadError, ReadErrorKind};
use crate::foxglove::{FOXGLOVE_LASER_SCAN, laser_scan_from_json};
use crate::log::LogScan;
use crate::rosbag2::LASER_SCAN_TYPE;
use std::collections::BTreeSet;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

/// The first bytes of every MCAP file.
///
/// ```
/// assert_eq!(glm_io::MCAP_MAGIC.len(), 8);
/// ```
pub const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// The longest MCAP record (and decompressed chunk) the reader accepts: 128 MiB. A
/// LaserScan of [`crate::MAX_BEAMS`] beams is 8 MiB of CDR; writers chunk at about
/// 1 MiB. A longer length field is corrupt, and is an error rather than an allocation.
///
/// ```
/// assert_eq!(glm_io::MAX_MCAP_RECORD_BYTES, 128 << 20);
/// ```
pub const MAX_MCAP_RECORD_BYTES: usize = 128 << 20;

/// Streaming reader of the LaserScan messages of an MCAP file.
///
/// ```no_run
/// for scan in glm_io::McapReader::open("run.mcap".as_ref(), Some("/scan"))? {
///     println!("{} beams", scan?.scan.len());
/// }
/// # Ok::<(), glm_io::ReadError>(())
/// ```
pub struct McapReader {
    path: PathBuf,
    messages: mcap::io::MessageReader<BufReader<File>>,
    topic: Option<String>,
    seen_laser_topics: BTreeSet<String>,
    read: u64,
    index: usize,
    done: bool,
}

impl McapReader {
    /// Opens an MCAP file; `topic` selects the LaserScan topic (first one met when
    /// `None`).
    pub fn open(path: &Path, topic: Option<&str>) -> Result<McapReader, ReadError> {
        let file = File::open(path).map_err(|e| ReadError::new(path, Location::File, e.into()))?;
        Ok(McapReader {
            path: path.to_path_buf(),
            messages: mcap::io::MessageReader::new_with_options(
                BufReader::with_capacity(1 << 16, file),
                mcap::sans_io::LinearReaderOptions::default()
                    .with_record_length_limit(MAX_MCAP_RECORD_BYTES),
            ),
            topic: topic.map(str::to_string),
            seen_laser_topics: BTreeSet::new(),
            read: 0,
            index: 0,
            done: false,
        })
    }

    fn fail(&mut self, at: Location, kind: ReadErrorKind) -> Option<Result<LogScan, ReadError>> {
        self.done = true;
        Some(Err(ReadError::new(&self.path, at, kind)))
    }
}

impl Iterator for McapReader {
    type Item = Result<LogScan, ReadError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        loop {
            let Some(msg) = self.messages.next() else {
                self.done = true;
                if self.index == 0 {
                    let available = self
                        .seen_laser_topics
                        .iter()
                        .cloned()
                        .collect::<Vec<_>>()
                        .join(", ");
                    return self.fail(
                        Location::File,
                        ReadErrorKind::MissingTopic {
                            wanted: self.topic.clone().unwrap_or_else(|| "(any)".into()),
                            available,
                        },
                    );
                }
                return None;
            };
            let at = Location::Message(self.read);
            self.read += 1;
            let msg = match msg {
                Ok(m) => m,
                Err(e) => return self.fail(at, ReadErrorKind::Mcap(e.to_string())),
            };
            let ch = &msg.channel;
            let schema = ch.schema.as_ref().map(|s| s.name.as_str());
            let json = match (ch.message_encoding.as_str(), schema) {
                ("cdr", Some(LASER_SCAN_TYPE)) => false,
                ("json", Some(FOXGLOVE_LASER_SCAN)) => true,
                _ => continue,
            };
            if !self.seen_laser_topics.contains(&ch.topic) {
                self.seen_laser_topics.insert(ch.topic.clone());
            }
            match &self.topic {
                Some(t) if *t != ch.topic => continue,
                Some(_) => {}
                None => self.topic = Some(ch.topic.clone()),
            }
            let index = self.index;
            self.index += 1;
            let result = if json {
                laser_scan_from_json(index, &msg.data, msg.log_time)
            } else {
                LaserScanMsg::from_cdr(&msg.data)
                    .map_err(ReadErrorKind::Cdr)
                    .and_then(|m| LogScan::from_laser_scan(index, m, Some(msg.log_time as i64)))
            };
            return match result {
                Ok(s) => Some(Ok(s)),
                Err(k) => self.fail(at, k),
            };
        }
    }
}

/// Writes scans as an MCAP file with one ROS 2 LaserScan channel (CDR, schema
/// `sensor_msgs/msg/LaserScan` in `ros2msg` encoding), atomically.
///
/// Log time of each message is its header stamp in nanoseconds.
///
/// ```
/// use glm_io::{LaserScanMsg, write_mcap_laser_scans, McapReader};
/// let dir = std::env::temp_dir().join(format!("glm-io-doc-mcap-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("two.mcap");
/// let msg = LaserScanMsg { angle_increment: 0.1, range_max: 10.0, ranges: vec![1.0; 4], ..Default::default() };
/// write_mcap_laser_scans(&path, "/scan", [msg.clone(), msg].iter()).unwrap();
/// assert_eq!(McapReader::open(&path, None).unwrap().count(), 2);
/// # std::fs::remove_dir_all(&dir).ok();
/// ```
pub fn write_mcap_laser_scans<'a>(
    path: &Path,
    topic: &str,
    scans: impl Iterator<Item = &'a LaserScanMsg>,
) -> Result<(), crate::WriteError> {
    crate::atomic::write_atomic(path, |w| {
        let buf = std::io::BufWriter::new(w);
        let mut out = mcap::Writer::new(buf).map_err(mcap_io)?;
        let schema = out
            .add_schema(LASER_SCAN_TYPE, "ros2msg", LASER_SCAN_DEFINITION.as_bytes())
            .map_err(mcap_io)?;
        let channel = out
            .add_channel(schema, topic, "cdr", &Default::default())
            .map_err(mcap_io)?;
        for (seq, m) in scans.enumerate() {
            let t = (m.stamp_sec.max(0) as u64) * 1_000_000_000 + m.stamp_nanosec as u64;
            let header = mcap::records::MessageHeader {
                channel_id: channel,
                sequence: seq as u32,
                log_time: t,
                publish_time: t,
            };
            out.write_to_known_channel(&header, &m.to_cdr())
                .map_err(mcap_io)?;
        }
        out.finish().map_err(mcap_io)?;
        let mut buf = out.into_inner();
        std::io::Write::flush(&mut buf)
    })
}

fn mcap_io(e: mcap::McapError) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

/// The `ros2msg` text of `sensor_msgs/msg/LaserScan`, stored as the MCAP schema.
///
/// ```
/// assert!(glm_io::LASER_SCAN_DEFINITION.contains("float32[] ranges"));
/// ```
pub const LASER_SCAN_DEFINITION: &str = "std_msgs/Header header\n\
float32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\nfloat32 time_increment\n\
float32 scan_time\nfloat32 range_min\nfloat32 range_max\nfloat32[] ranges\nfloat32[] intensities\n\
================================================================================\n\
MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n\
================================================================================\n\
MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
