//! ROS 2 bags out (sqlite3 storage): the scans as `sensor_msgs/msg/LaserScan` on
//! `/scan` and each scan's line map as a `visualization_msgs/msg/MarkerArray`
//! `LINE_LIST` on `/lines`, in the scan's frame, both CDR (see `docs/formats.md`,
//! "ROS 2 bag output"). The bag is a directory with `metadata.yaml` and one `.db3`
//! (rosbag2 sqlite3 schema version 3, metadata version 5, which Humble and later
//! read); it is written in a temporary directory beside the target and renamed into
//! place when finished.
use crate::error::WriteError;
use crate::log::LogScan;
use crate::marker::{LineListMarker, MARKER_ARRAY_TYPE};
use crate::rosbag2::LASER_SCAN_TYPE;
use glm_extract::LineMap;
use rusqlite::Connection;
use std::path::{Path, PathBuf};

/// Topic of the scans.
const SCAN_TOPIC: &str = "/scan";
/// Topic of the line markers.
const LINES_TOPIC: &str = "/lines";
/// Log time step of scans without a timestamp, nanoseconds.
const UNTIMED_STEP_NS: i64 = 100_000_000;

/// Streams scans and their line maps into a ROS 2 sqlite3 bag directory.
///
/// ```
/// use glm_extract::{LineMap, Scan, ScanGeometry};
/// use glm_io::{LogScan, Ros2BagReader, Ros2BagWriter};
/// let dir = std::env::temp_dir().join(format!("glm-io-doc-bagw-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let bag = dir.join("lines-bag");
/// let scan = Scan::new(ScanGeometry::sick_lms(), vec![2.0; 361]).unwrap();
/// let mut w = Ros2BagWriter::create(&bag).unwrap();
/// w.write(&LogScan::new(0, scan), Some(&LineMap::new())).unwrap();
/// w.finish().unwrap();
/// assert_eq!(Ros2BagReader::open(&bag, None).unwrap().count(), 1);
/// # std::fs::remove_dir_all(&dir).ok();
/// ```
pub struct Ros2BagWriter {
    target: PathBuf,
    tmp: tempfile::TempDir,
    _live: crate::atomic::Registered,
    db_name: String,
    conn: Connection,
    counts: [u64; 2],
    first_ns: Option<i64>,
    last_ns: i64,
}

fn sql(path: &Path) -> impl Fn(rusqlite::Error) -> WriteError + '_ {
    move |e| WriteError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    }
}

impl Ros2BagWriter {
    /// Starts writing the bag directory `target` (its parent must exist; an existing
    /// bag there, or an empty directory, is replaced when finished).
    pub fn create(target: &Path) -> Result<Ros2BagWriter, WriteError> {
        let io = |source| WriteError::Io {
            path: target.to_path_buf(),
            source,
        };
        let name = target
            .file_name()
            .ok_or_else(|| {
                WriteError::Invalid(format!("{} is not a directory name", target.display()))
            })?
            .to_string_lossy()
            .into_owned();
        if target.exists() && !replaceable(target) {
            return Err(WriteError::Invalid(format!(
                "{} exists and is not a bag (no metadata.yaml) nor empty",
                target.display()
            )));
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .tempdir_in(parent)
            .map_err(io)?;
        let db_name = format!("{name}_0.db3");
        let db = tmp.path().join(&db_name);
        let conn = Connection::open(&db).map_err(sql(target))?;
        conn.execute_batch(
            "PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF;
             CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
             INSERT INTO schema VALUES (3, 'humble');
             CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);
             CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                 serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
             CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,
                 timestamp INTEGER NOT NULL, data BLOB NOT NULL);
             CREATE INDEX timestamp_idx ON messages (timestamp ASC);
             BEGIN;",
        )
        .map_err(sql(target))?;
        for (id, topic, ty) in [
            (1, SCAN_TOPIC, LASER_SCAN_TYPE),
            (2, LINES_TOPIC, MARKER_ARRAY_TYPE),
        ] {
            conn.execute(
                "INSERT INTO topics VALUES (?1, ?2, ?3, 'cdr', '')",
                (id, topic, ty),
            )
            .map_err(sql(target))?;
        }
        Ok(Ros2BagWriter {
            target: target.to_path_buf(),
            _live: crate::atomic::Registered::new(tmp.path()),
            tmp,
            db_name,
            conn,
            counts: [0; 2],
            first_ns: None,
            last_ns: 0,
        })
    }

    /// Writes a scan on `/scan` and, when given, its lines on `/lines` (same stamp and
    /// frame: the scan's, else `laser`). The bag time is the scan's timestamp, else its index × 100 ms.
    pub fn write(&mut self, s: &LogScan, lines: Option<&LineMap>) -> Result<(), WriteError> {
        let mut msg = s.to_laser_scan();
        if msg.frame_id.is_empty() {
            // RViz needs a frame; the marker gets the same one.
            msg.frame_id = crate::DEFAULT_SENSOR_FRAME.to_string();
        }
        let t_ns = match s.timestamp {
            Some(t) if t.is_finite() && t >= 0.0 => {
                msg.stamp_sec as i64 * 1_000_000_000 + msg.stamp_nanosec as i64
            }
            _ => s.index as i64 * UNTIMED_STEP_NS,
        };
        self.insert(1, t_ns, &msg.to_cdr())?;
        if let Some(map) = lines {
            let marker = LineListMarker {
                stamp_sec: msg.stamp_sec,
                stamp_nanosec: msg.stamp_nanosec,
                frame_id: msg.frame_id.clone(),
                ns: "glm_lines".into(),
                id: 0,
                width: 0.03,
                color: [0.0, 0.45, 0.85, 1.0],
                segments: map.segments().collect(),
            };
            self.insert(2, t_ns, &marker.to_cdr())?;
        }
        Ok(())
    }

    fn insert(&mut self, topic: i64, t_ns: i64, data: &[u8]) -> Result<(), WriteError> {
        self.conn
            .prepare_cached("INSERT INTO messages (topic_id, timestamp, data) VALUES (?1, ?2, ?3)")
            .and_then(|mut st| st.execute((topic, t_ns, data)))
            .map_err(sql(&self.target))?;
        self.counts[topic as usize - 1] += 1;
        self.first_ns = Some(self.first_ns.map_or(t_ns, |f| f.min(t_ns)));
        self.last_ns = self.last_ns.max(t_ns);
        Ok(())
    }

    /// Commits the database, writes `metadata.yaml` and renames the bag into place.
    pub fn finish(self) -> Result<(), WriteError> {
        let io = |source| WriteError::Io {
            path: self.target.clone(),
            source,
        };
        self.conn
            .execute_batch("COMMIT;")
            .map_err(sql(&self.target))?;
        self.conn.close().map_err(|(_, e)| sql(&self.target)(e))?;
        let start = self.first_ns.unwrap_or(0);
        let duration = self.last_ns - start;
        let total: u64 = self.counts.iter().sum();
        let topic = |name: &str, ty: &str, n: u64| {
            format!(
                "    - topic_metadata:\n        name: {name}\n        type: {ty}\n        serialization_format: cdr\n        offered_qos_profiles: \"\"\n      message_count: {n}\n"
            )
        };
        let meta = format!(
            "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n  duration:\n    nanoseconds: {duration}\n  starting_time:\n    nanoseconds_since_epoch: {start}\n  message_count: {total}\n  topics_with_message_count:\n{}{}  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n    - {db}\n  files:\n    - path: {db}\n      starting_time:\n        nanoseconds_since_epoch: {start}\n      duration:\n        nanoseconds: {duration}\n      message_count: {total}\n",
            topic(SCAN_TOPIC, LASER_SCAN_TYPE, self.counts[0]),
            topic(LINES_TOPIC, MARKER_ARRAY_TYPE, self.counts[1]),
            db = self.db_name,
        );
        std::fs::write(self.tmp.path().join("metadata.yaml"), meta).map_err(io)?;
        if self.target.exists() {
            std::fs::remove_dir_all(&self.target).map_err(io)?;
        }
        let dir = self.tmp.keep();
        std::fs::rename(&dir, &self.target).map_err(io)
    }
}

/// Whether an existing path may be replaced by a new bag: an empty directory or a bag.
fn replaceable(path: &Path) -> bool {
    path.is_dir()
        && (path.join("metadata.yaml").is_file()
            || std::fs::read_dir(path).is_ok_and(|mut d| d.next().is_none()))
}
