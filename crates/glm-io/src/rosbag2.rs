//! ROS 2 bags with sqlite3 storage: a directory with `metadata.yaml` and one or more
//! `.db3` files whose `messages` table holds CDR payloads (see [`crate::LaserScanMsg`]).
//!
//! Messages of the chosen `sensor_msgs/msg/LaserScan` topic are read in bag time order,
//! a page at a time, so a long bag never sits in memory. The topic is the one given,
//! else the only LaserScan topic, else `/scan`.
use crate::cdr::LaserScanMsg;
use crate::error::{Location, ReadError, ReadErrorKind};
use crate::log::LogScan;
use rusqlite::{Connection, OpenFlags};
use serde::Deserialize;
use std::collections::VecDeque;
use std::path::{Path, PathBuf};

/// The ROS 2 type name of laser scans.
///
/// ```
/// assert_eq!(glm_io::LASER_SCAN_TYPE, "sensor_msgs/msg/LaserScan");
/// ```
pub const LASER_SCAN_TYPE: &str = "sensor_msgs/msg/LaserScan";

const PAGE: i64 = 128;

/// What a bag's `metadata.yaml` says about its storage, files and topics.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BagMetadata {
    /// `storage_identifier` (`sqlite3` or `mcap`).
    pub storage: String,
    /// `relative_file_paths`, relative to the bag directory.
    pub files: Vec<String>,
    /// `compression_format` (empty when the bag is not compressed).
    pub compression: String,
    /// `topics_with_message_count`: name, type and message count of each topic.
    pub topics: Vec<BagTopic>,
}

/// The `metadata.yaml` document (rosbag2 `BagMetadata`, any version); unknown keys
/// (QoS profiles, durations, per-file entries) are ignored.
#[derive(Deserialize)]
struct MetadataFile {
    rosbag2_bagfile_information: BagInformation,
}

#[derive(Deserialize)]
struct BagInformation {
    storage_identifier: String,
    #[serde(default)]
    relative_file_paths: Vec<String>,
    #[serde(default)]
    compression_format: Option<String>,
    #[serde(default)]
    topics_with_message_count: Vec<TopicWithCount>,
}

#[derive(Deserialize)]
struct TopicWithCount {
    topic_metadata: TopicMetadata,
    #[serde(default)]
    message_count: u64,
}

#[derive(Deserialize)]
struct TopicMetadata {
    name: String,
    #[serde(rename = "type")]
    type_name: String,
}

impl BagMetadata {
    /// Parses the text of `metadata.yaml` (YAML, block or flow style); an error
    /// ([`ReadErrorKind::Syntax`], one line) says what is malformed or missing and where.
    ///
    /// ```
    /// let m = glm_io::BagMetadata::parse("rosbag2_bagfile_information:\n  storage_identifier: sqlite3\n  relative_file_paths:\n    - b_0.db3\n  files: []\n").unwrap();
    /// assert_eq!(m.storage, "sqlite3");
    /// assert_eq!(m.files, vec!["b_0.db3"]);
    /// assert!(glm_io::BagMetadata::parse("relative_file_paths: [a.db3]").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<BagMetadata, ReadErrorKind> {
        // The error's first line says what and where; the rest is a source snippet.
        let doc: MetadataFile = serde_saphyr::from_str(text).map_err(|e| {
            let msg = e.to_string();
            let first = msg.lines().next().unwrap_or_default();
            let first = first.strip_prefix("error: ").unwrap_or(first);
            ReadErrorKind::Syntax(format!("bag metadata: {first}"))
        })?;
        let info = doc.rosbag2_bagfile_information;
        Ok(BagMetadata {
            storage: info.storage_identifier,
            files: info.relative_file_paths,
            compression: info.compression_format.unwrap_or_default(),
            topics: info
                .topics_with_message_count
                .into_iter()
                .map(|t| BagTopic {
                    name: t.topic_metadata.name,
                    type_name: t.topic_metadata.type_name,
                    count: t.message_count,
                })
                .collect(),
        })
    }
}

/// Resolves what the user named (a bag directory, its `metadata.yaml`, or one `.db3`)
/// into the bag's metadata and its database files.
/// The largest `metadata.yaml` read (it is read whole).
const MAX_METADATA_BYTES: u64 = 16 << 20;

pub(crate) fn bag_files(path: &Path) -> Result<(BagMetadata, Vec<PathBuf>), ReadError> {
    let meta_path = if path.is_dir() {
        Some(path.join("metadata.yaml"))
    } else if path.file_name().is_some_and(|n| n == "metadata.yaml") {
        Some(path.to_path_buf())
    } else {
        None
    };
    match meta_path {
        Some(mp) => {
            // metadata.yaml is read whole: a few KiB in any real bag.
            if std::fs::metadata(&mp).is_ok_and(|m| m.len() > MAX_METADATA_BYTES) {
                return Err(ReadError::new(
                    &mp,
                    Location::File,
                    ReadErrorKind::Syntax(format!(
                        "larger than {} MiB: not a bag's metadata.yaml",
                        MAX_METADATA_BYTES >> 20
                    )),
                ));
            }
            let text = std::fs::read_to_string(&mp)
                .map_err(|e| ReadError::new(&mp, Location::File, ReadErrorKind::Io(e)))?;
            let meta =
                BagMetadata::parse(&text).map_err(|k| ReadError::new(&mp, Location::File, k))?;
            if !meta.compression.is_empty() {
                return Err(ReadError::new(
                    &mp,
                    Location::File,
                    ReadErrorKind::UnknownFormat(format!(
                        "compressed bag ({}); decompress it first (ros2 bag convert)",
                        meta.compression
                    )),
                ));
            }
            if meta.files.is_empty() {
                return Err(ReadError::new(
                    &mp,
                    Location::File,
                    ReadErrorKind::Syntax("no relative_file_paths in bag metadata".into()),
                ));
            }
            let dir = mp.parent().unwrap_or(Path::new(".")).to_path_buf();
            let files = meta.files.iter().map(|f| dir.join(f)).collect();
            Ok((meta, files))
        }
        None => Ok((
            BagMetadata {
                storage: "sqlite3".into(),
                files: vec![path.display().to_string()],
                compression: String::new(),
                topics: Vec::new(),
            },
            vec![path.to_path_buf()],
        )),
    }
}

/// A topic of a bag database.
///
/// ```
/// let t = glm_io::BagTopic { name: "/scan".into(), type_name: glm_io::LASER_SCAN_TYPE.into(), count: 508 };
/// assert_eq!(t.count, 508);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BagTopic {
    /// Topic name, e.g. `/scan`.
    pub name: String,
    /// ROS type, e.g. `sensor_msgs/msg/LaserScan`.
    pub type_name: String,
    /// Messages on the topic in this database.
    pub count: u64,
}

/// Streaming reader of the LaserScan messages of a ROS 2 sqlite3 bag.
///
/// ```no_run
/// let reader = glm_io::Ros2BagReader::open("bags/run1".as_ref(), None)?;
/// println!("topic {}", reader.topic());
/// for scan in reader {
///     let scan = scan?;
///     println!("{:?}: {} beams", scan.timestamp, scan.scan.len());
/// }
/// # Ok::<(), glm_io::ReadError>(())
/// ```
pub struct Ros2BagReader {
    files: VecDeque<PathBuf>,
    topic: String,
    current: Option<(PathBuf, Connection, i64)>,
    cursor: (i64, i64),
    page: VecDeque<(i64, Vec<u8>)>,
    index: usize,
    failed: bool,
}

fn sql_err(path: &Path, e: rusqlite::Error) -> ReadError {
    ReadError::new(path, Location::File, ReadErrorKind::Sqlite(e.to_string()))
}

/// The topics of one bag database.
///
/// ```no_run
/// # fn main() -> Result<(), glm_io::ReadError> {
/// for t in glm_io::bag_topics("bag/bag_0.db3".as_ref())? {
///     println!("{} {} {}", t.name, t.type_name, t.count);
/// }
/// # Ok(()) }
/// ```
pub fn bag_topics(db: &Path) -> Result<Vec<BagTopic>, ReadError> {
    let conn = open_db(db)?;
    topics_of(db, &conn)
}

fn open_db(db: &Path) -> Result<Connection, ReadError> {
    if !db.is_file() {
        return Err(ReadError::new(
            db,
            Location::File,
            ReadErrorKind::Io(std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "bag database not found",
            )),
        ));
    }
    Connection::open_with_flags(
        db,
        OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
    )
    .map_err(|e| sql_err(db, e))
}

fn topics_of(db: &Path, conn: &Connection) -> Result<Vec<BagTopic>, ReadError> {
    let mut stmt = conn
        .prepare(
            "SELECT t.name, t.type, (SELECT COUNT(*) FROM messages m WHERE m.topic_id = t.id) \
             FROM topics t ORDER BY t.id",
        )
        .map_err(|e| sql_err(db, e))?;
    let rows = stmt
        .query_map([], |r| {
            Ok(BagTopic {
                name: r.get(0)?,
                type_name: r.get(1)?,
                count: r.get::<_, i64>(2)? as u64,
            })
        })
        .map_err(|e| sql_err(db, e))?;
    rows.collect::<Result<Vec<_>, _>>()
        .map_err(|e| sql_err(db, e))
}

/// Picks the LaserScan topic: `wanted` if given, else the only one, else `/scan`.
fn choose_topic<'a>(
    laser_topics: impl Iterator<Item = &'a str>,
    wanted: Option<&str>,
) -> Result<String, ReadErrorKind> {
    let all: Vec<&str> = laser_topics.collect();
    let missing = |w: &str| ReadErrorKind::MissingTopic {
        wanted: w.to_string(),
        available: all.join(", "),
    };
    match wanted {
        Some(w) => all
            .iter()
            .find(|t| **t == w)
            .map(|t| t.to_string())
            .ok_or_else(|| missing(w)),
        None => match all.as_slice() {
            [one] => Ok(one.to_string()),
            _ => all
                .iter()
                .find(|t| **t == "/scan")
                .map(|t| t.to_string())
                .ok_or_else(|| missing("(any; give one with --topic)")),
        },
    }
}

impl Ros2BagReader {
    /// Opens a bag (its directory, its `metadata.yaml`, or a single `.db3`) and selects
    /// the LaserScan topic (`topic`, or automatic when `None`). Fails when the topic is
    /// absent or the storage is not sqlite3 ([`crate::open_log`] reads bags with mcap
    /// storage through [`crate::McapReader`]).
    pub fn open(path: &Path, topic: Option<&str>) -> Result<Ros2BagReader, ReadError> {
        let (meta, files) = bag_files(path)?;
        if meta.storage != "sqlite3" {
            return Err(ReadError::new(
                path,
                Location::File,
                ReadErrorKind::UnknownFormat(format!(
                    "bag storage {:?} (this reader handles sqlite3; read an mcap bag's .mcap file directly)",
                    meta.storage
                )),
            ));
        }
        let first = files.first().cloned().unwrap_or_else(|| path.to_path_buf());
        let conn = open_db(&first)?;
        let topics = topics_of(&first, &conn)?;
        let lasers = topics
            .iter()
            .filter(|t| t.type_name == LASER_SCAN_TYPE)
            .map(|t| t.name.as_str());
        let topic =
            choose_topic(lasers, topic).map_err(|k| ReadError::new(&first, Location::File, k))?;
        Ok(Ros2BagReader {
            files: files.into(),
            topic,
            current: None,
            cursor: (i64::MIN, i64::MIN),
            page: VecDeque::new(),
            index: 0,
            failed: false,
        })
    }

    /// The topic being read.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    fn next_file(&mut self) -> Result<bool, ReadError> {
        let Some(db) = self.files.pop_front() else {
            return Ok(false);
        };
        let conn = open_db(&db)?;
        let id: Option<i64> = conn
            .query_row(
                "SELECT id FROM topics WHERE name = ?1 AND type = ?2",
                (self.topic.as_str(), LASER_SCAN_TYPE),
                |r| r.get(0),
            )
            .map(Some)
            .or_else(|e| match e {
                rusqlite::Error::QueryReturnedNoRows => Ok(None),
                e => Err(sql_err(&db, e)),
            })?;
        // A split bag may lack the topic in some files: then that file holds no scans.
        self.current = Some((db, conn, id.unwrap_or(i64::MIN)));
        self.cursor = (i64::MIN, i64::MIN);
        Ok(true)
    }

    fn fill_page(&mut self) -> Result<(), ReadError> {
        loop {
            if self.current.is_none() && !self.next_file()? {
                return Ok(());
            }
            {
                let Some((db, conn, topic_id)) = &self.current else {
                    return Ok(());
                };
                let mut stmt = conn
                    .prepare_cached(
                        "SELECT id, timestamp, data FROM messages WHERE topic_id = ?1 \
                         AND (timestamp > ?2 OR (timestamp = ?2 AND id > ?3)) \
                         ORDER BY timestamp, id LIMIT ?4",
                    )
                    .map_err(|e| sql_err(db, e))?;
                let rows = stmt
                    .query_map((topic_id, self.cursor.0, self.cursor.1, PAGE), |r| {
                        Ok((
                            r.get::<_, i64>(0)?,
                            r.get::<_, i64>(1)?,
                            r.get::<_, Vec<u8>>(2)?,
                        ))
                    })
                    .map_err(|e| sql_err(db, e))?;
                for row in rows {
                    let (id, ts, data) = row.map_err(|e| sql_err(db, e))?;
                    self.cursor = (ts, id);
                    self.page.push_back((ts, data));
                }
            }
            if !self.page.is_empty() {
                return Ok(());
            }
            self.current = None;
        }
    }

    fn current_path(&self) -> PathBuf {
        self.current
            .as_ref()
            .map(|c| c.0.clone())
            .unwrap_or_default()
    }
}

impl Iterator for Ros2BagReader {
    type Item = Result<LogScan, ReadError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        if self.page.is_empty()
            && let Err(e) = self.fill_page()
        {
            self.failed = true;
            return Some(Err(e));
        }
        let (bag_time, data) = self.page.pop_front()?;
        let index = self.index;
        self.index += 1;
        let result = LaserScanMsg::from_cdr(&data)
            .map_err(ReadErrorKind::Cdr)
            .and_then(|msg| LogScan::from_laser_scan(index, msg, Some(bag_time)))
            .map_err(|k| ReadError::new(self.current_path(), Location::Message(index as u64), k));
        if result.is_err() {
            self.failed = true;
        }
        Some(result)
    }
}

/// The scans of a bag with mcap storage: its `.mcap` files one after another, indexed
/// continuously.
pub(crate) struct McapBagReader {
    files: VecDeque<PathBuf>,
    topic: Option<String>,
    current: Option<crate::McapReader>,
    index: usize,
    failed: bool,
}

impl McapBagReader {
    pub(crate) fn new(files: Vec<PathBuf>, topic: Option<&str>) -> McapBagReader {
        McapBagReader {
            files: files.into(),
            topic: topic.map(str::to_string),
            current: None,
            index: 0,
            failed: false,
        }
    }
}

impl Iterator for McapBagReader {
    type Item = Result<LogScan, ReadError>;

    fn next(&mut self) -> Option<Self::Item> {
        while !self.failed {
            if self.current.is_none() {
                let f = self.files.pop_front()?;
                match crate::McapReader::open(&f, self.topic.as_deref()) {
                    Ok(r) => self.current = Some(r),
                    Err(e) => {
                        self.failed = true;
                        return Some(Err(e));
                    }
                }
            }
            match self.current.as_mut().and_then(Iterator::next) {
                Some(Ok(mut s)) => {
                    s.index = self.index;
                    self.index += 1;
                    return Some(Ok(s));
                }
                // A split bag's later file may lack the topic: skip it, unless no
                // file had any scan.
                Some(Err(e))
                    if matches!(e.kind(), ReadErrorKind::MissingTopic { .. })
                        && (self.index > 0 || !self.files.is_empty()) =>
                {
                    self.current = None;
                }
                Some(Err(e)) => {
                    self.failed = true;
                    return Some(Err(e));
                }
                None => self.current = None,
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A metadata file in flow style: flow lists and maps, a QoS flow string.
    const FLOW: &str = r#"rosbag2_bagfile_information: {version: 9, storage_identifier: "sqlite3",
  duration: {nanoseconds: 70704918739}, message_count: 7,
  topics_with_message_count: [{topic_metadata: {name: /scan, type: sensor_msgs/msg/LaserScan,
      serialization_format: cdr, offered_qos_profiles: "- history: 3\n  depth: 0\n  reliability: 1",
      type_description_hash: RIHS01_abc}, message_count: 5},
    {topic_metadata: {name: /odom, type: nav_msgs/msg/Odometry, serialization_format: cdr,
      offered_qos_profiles: ""}, message_count: 2}],
  compression_format: '', compression_mode: '',
  relative_file_paths: [run_0.db3, 'run_1.db3'],
  files: [{path: run_0.db3, message_count: 7}], custom_data: {}, ros_distro: jazzy}
"#;

    #[test]
    fn reads_flow_style_metadata() {
        let m = BagMetadata::parse(FLOW).unwrap();
        assert_eq!(m.storage, "sqlite3");
        assert_eq!(m.files, vec!["run_0.db3", "run_1.db3"]);
        assert_eq!(m.compression, "");
        assert_eq!(
            m.topics,
            vec![
                BagTopic {
                    name: "/scan".into(),
                    type_name: LASER_SCAN_TYPE.into(),
                    count: 5
                },
                BagTopic {
                    name: "/odom".into(),
                    type_name: "nav_msgs/msg/Odometry".into(),
                    count: 2
                },
            ]
        );
    }

    #[test]
    fn block_and_flow_style_agree() {
        let block = "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n  topics_with_message_count:\n    - topic_metadata:\n        name: /scan\n        type: sensor_msgs/msg/LaserScan\n        serialization_format: cdr\n        offered_qos_profiles: \"- history: 3\\n  depth: 0\\n  reliability: 1\"\n        type_description_hash: RIHS01_abc\n      message_count: 5\n    - topic_metadata:\n        name: /odom\n        type: nav_msgs/msg/Odometry\n        serialization_format: cdr\n        offered_qos_profiles: \"\"\n      message_count: 2\n  compression_format: \"\"\n  relative_file_paths:\n    - run_0.db3\n    - run_1.db3\n";
        assert_eq!(
            BagMetadata::parse(block).unwrap(),
            BagMetadata::parse(FLOW).unwrap()
        );
    }

    #[test]
    fn malformed_metadata_is_an_error() {
        for text in [
            "",
            "rosbag2_bagfile_information: [",
            "rosbag2_bagfile_information: {relative_file_paths: [a.db3]}",
            "rosbag2_bagfile_information: {storage_identifier: sqlite3, relative_file_paths: a.db3}",
        ] {
            let e = BagMetadata::parse(text).unwrap_err().to_string();
            assert!(e.starts_with("bag metadata: ") && !e.contains('\n'), "{e}");
        }
    }

    #[test]
    fn a_flow_metadata_bag_directory_resolves_its_files() {
        let dir = std::env::temp_dir().join(format!("glm-io-bagmeta-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("metadata.yaml"), FLOW).unwrap();
        let (meta, files) = bag_files(&dir).unwrap();
        assert_eq!(meta.topics.len(), 2);
        assert_eq!(files, vec![dir.join("run_0.db3"), dir.join("run_1.db3")]);
        std::fs::write(
            dir.join("metadata.yaml"),
            "rosbag2_bagfile_information: {storage_identifier: sqlite3, relative_file_paths: [",
        )
        .unwrap();
        let e = bag_files(&dir).unwrap_err();
        assert!(e.to_string().contains("metadata.yaml"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
