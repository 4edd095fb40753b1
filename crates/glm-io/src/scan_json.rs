//! JSON shaped like ROS `sensor_msgs/msg/LaserScan` (as rosbridge or `ros2 topic echo
//! --json` print it): one object, an array of objects, or objects one after another
//! (JSON Lines, the form glm writes).
//!
//! Fields: `header.stamp.{sec,nanosec}` (also ROS 1 `secs,nsecs`), `header.frame_id`,
//! `angle_min`, `angle_max`, `angle_increment` (radians; the increment is derived from
//! `angle_max` when absent), `range_min`, `range_max` (metres; default 0 and +inf),
//! `ranges` (metres; `null` = NaN, since JSON has no NaN/inf), `intensities`. glm adds
//! optional `timestamp` (seconds, overrides the stamp), `pose` and `odometry`
//! (`[x, y, θ]`, `world_from_sensor` and `odom_from_sensor`; `null` entries are NaN),
//! and `angles` (one per beam, radians) when the beams are not evenly spaced.
use crate::error::{Location, ReadError, ReadErrorKind};
use crate::log::{LogScan, MAX_BEAMS, ScanCounter};
use crate::source::{io_err, open_text};
use glm_extract::{Scan, ScanGeometry};
use glm_fit::Pose2;
use serde::{Deserialize, Serialize};
use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct Stamp {
    #[serde(default, alias = "secs")]
    sec: i64,
    #[serde(default, alias = "nsecs")]
    nanosec: u64,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct Header {
    #[serde(default)]
    stamp: Stamp,
    #[serde(default)]
    frame_id: String,
}

/// The JSON record (ROS field names plus glm's optional extras).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct LaserScanJson {
    #[serde(default)]
    header: Header,
    angle_min: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    angle_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    angle_increment: Option<f64>,
    #[serde(default)]
    time_increment: f64,
    #[serde(default)]
    scan_time: f64,
    #[serde(default)]
    range_min: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    range_max: Option<f64>,
    ranges: Vec<Option<f64>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    intensities: Vec<Option<f64>>,
    // glm extension: one angle per beam, written only when the beams are not evenly
    // spaced (CSV or `.dat` input), so that no angle is lost.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    angles: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    index: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    timestamp: Option<f64>,
    // A non-finite coordinate is `null` (JSON has no NaN) and reads back as NaN.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pose: Option<[Option<f64>; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    odometry: Option<[Option<f64>; 3]>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn pose3(p: Pose2) -> [Option<f64>; 3] {
    [finite(p.x()), finite(p.y()), finite(p.theta())]
}

impl LaserScanJson {
    pub(crate) fn from_log(s: &LogScan) -> LaserScanJson {
        let g = s.scan.geometry();
        let (sec, nanosec) = s.ros_stamp();
        LaserScanJson {
            header: Header {
                stamp: Stamp {
                    sec: sec as i64,
                    nanosec: nanosec as u64,
                },
                frame_id: s.frame_id.clone().unwrap_or_default(),
            },
            angle_min: g.angle_min,
            angle_max: Some(s.ros_angle_max()),
            angle_increment: Some(g.angle_increment),
            time_increment: 0.0,
            scan_time: 0.0,
            range_min: g.range_min,
            range_max: finite(g.range_max),
            ranges: s.scan.ranges().iter().map(|&r| finite(r)).collect(),
            intensities: s
                .scan
                .intensities()
                .map(|v| v.iter().map(|&x| finite(x)).collect())
                .unwrap_or_default(),
            angles: (0..s.scan.len())
                .any(|i| s.scan.angle(i) != g.angle_min + g.angle_increment * i as f64)
                .then(|| s.scan.angles().to_vec()),
            index: Some(s.index),
            timestamp: s.timestamp,
            pose: s.pose.map(pose3),
            odometry: s.odometry.map(pose3),
        }
    }

    fn into_log(self, index: usize) -> Result<LogScan, ReadErrorKind> {
        let n = self.ranges.len();
        if n > MAX_BEAMS {
            return Err(ReadErrorKind::TooManyBeams {
                declared: n as u64,
                limit: MAX_BEAMS,
            });
        }
        let increment = match (self.angle_increment, self.angle_max) {
            (Some(inc), _) => inc,
            (None, Some(max)) if n > 1 => (max - self.angle_min) / (n - 1) as f64,
            (None, _) => {
                return Err(ReadErrorKind::Syntax(
                    "LaserScan JSON needs angle_increment or angle_max".into(),
                ));
            }
        };
        let g = ScanGeometry {
            angle_min: self.angle_min,
            angle_increment: increment,
            range_min: self.range_min,
            range_max: self.range_max.unwrap_or(f64::INFINITY),
        };
        let ranges: Vec<f64> = self.ranges.iter().map(|r| r.unwrap_or(f64::NAN)).collect();
        let scan = if let Some(angles) = self.angles {
            if angles.len() != n {
                return Err(ReadErrorKind::BeamCount {
                    declared: n,
                    found: angles.len(),
                });
            }
            Scan::from_polar(g, angles, ranges)?
        } else if !self.intensities.is_empty() {
            if self.intensities.len() != n {
                return Err(ReadErrorKind::BeamCount {
                    declared: n,
                    found: self.intensities.len(),
                });
            }
            Scan::with_intensities(
                g,
                ranges,
                self.intensities
                    .iter()
                    .map(|v| v.unwrap_or(f64::NAN))
                    .collect(),
            )?
        } else {
            Scan::new(g, ranges)?
        };
        let stamp = &self.header.stamp;
        let mut s = LogScan::new(index, scan);
        s.timestamp = self.timestamp.or_else(|| {
            (stamp.sec != 0 || stamp.nanosec != 0)
                .then_some(stamp.sec as f64 + stamp.nanosec as f64 * 1e-9)
        });
        s.frame_id = (!self.header.frame_id.is_empty()).then_some(self.header.frame_id);
        let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
        s.pose = self
            .pose
            .map(|[x, y, t]| Pose2::new(nan(x), nan(y), nan(t)));
        s.odometry = self
            .odometry
            .map(|[x, y, t]| Pose2::new(nan(x), nan(y), nan(t)));
        Ok(s)
    }
}

/// The largest top-level JSON array of scans read (it is held whole): 256 MiB.
const MAX_JSON_ARRAY_BYTES: u64 = 256 << 20;

type Stream = serde_json::StreamDeserializer<
    'static,
    serde_json::de::IoRead<Box<dyn BufRead + Send>>,
    LaserScanJson,
>;

enum Source {
    Stream(Box<Stream>),
    Array(std::vec::IntoIter<LaserScanJson>),
}

/// Reader of LaserScan-shaped JSON. Objects one after another are streamed; a
/// top-level array is parsed whole (prefer JSON Lines for long logs).
///
/// ```
/// let p = std::env::temp_dir().join(format!("glm-doc-js-{}.json", std::process::id()));
/// std::fs::write(&p, r#"{"angle_min": 0, "angle_increment": 0.1, "range_max": 5, "ranges": [1, null, 2]}"#).unwrap();
/// let s = glm_io::LaserScanJsonReader::open(&p).unwrap().next().unwrap().unwrap();
/// assert_eq!(s.scan.valid_indices(), &[0, 2]);
/// # std::fs::remove_file(&p).ok();
/// ```
pub struct LaserScanJsonReader {
    path: PathBuf,
    source: Source,
    counter: ScanCounter,
}

impl LaserScanJsonReader {
    /// Opens a LaserScan JSON file (plain or gzipped).
    ///
    /// ```no_run
    /// let n = glm_io::LaserScanJsonReader::open("scans.jsonl".as_ref())?.count();
    /// # Ok::<(), glm_io::ReadError>(())
    /// ```
    pub fn open(path: &Path) -> Result<LaserScanJsonReader, ReadError> {
        let mut reader = open_text(path)?;
        let first = loop {
            let buf = reader
                .fill_buf()
                .map_err(|e| io_err(path, Location::Byte(0), e))?;
            match buf.iter().position(|b| !b.is_ascii_whitespace()) {
                Some(i) => {
                    let b = buf[i];
                    reader.consume(i);
                    break Some(b);
                }
                None if buf.is_empty() => break None,
                None => {
                    let n = buf.len();
                    reader.consume(n);
                }
            }
        };
        let source = match first {
            Some(b'[') => {
                // Parsed whole, so bounded: a longer array must be JSON Lines.
                let capped = reader.take(MAX_JSON_ARRAY_BYTES);
                let all: Vec<LaserScanJson> = serde_json::from_reader(capped).map_err(|e| {
                    let why = if e.is_eof() {
                        format!(
                            "{e} (a top-level array is read whole, up to {} MiB; write one object per line instead)",
                            MAX_JSON_ARRAY_BYTES >> 20
                        )
                    } else {
                        e.to_string()
                    };
                    ReadError::new(
                        path,
                        Location::Line(e.line() as u64),
                        ReadErrorKind::Syntax(format!("LaserScan JSON: {why}")),
                    )
                })?;
                Source::Array(all.into_iter())
            }
            _ => Source::Stream(Box::new(
                serde_json::Deserializer::from_reader(reader).into_iter(),
            )),
        };
        Ok(LaserScanJsonReader {
            path: path.to_path_buf(),
            source,
            counter: ScanCounter::default(),
        })
    }
}

impl Iterator for LaserScanJsonReader {
    type Item = Result<LogScan, ReadError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.counter.finished() {
            return None;
        }
        let index = self.counter.index;
        let (item, at) = match &mut self.source {
            Source::Stream(s) => {
                let at = Location::Byte(s.byte_offset() as u64);
                (
                    s.next()
                        .map(|r| r.map_err(|e| (Location::Line(e.line() as u64), e.to_string()))),
                    at,
                )
            }
            Source::Array(it) => (it.next().map(Ok), Location::Message(index as u64)),
        };
        let item = item.map(|r| match r {
            Err((loc, msg)) => Err(ReadError::new(
                &self.path,
                loc,
                ReadErrorKind::Syntax(format!("LaserScan JSON: {msg}")),
            )),
            Ok(j) => j
                .into_log(index)
                .map_err(|k| ReadError::new(&self.path, at, k)),
        });
        self.counter.record(&self.path, item)
    }
}

/// Writes one record as a line of JSON.
pub(crate) fn write_json_record<W: std::io::Write>(
    out: &mut W,
    s: &LogScan,
) -> std::io::Result<()> {
    serde_json::to_writer(&mut *out, &LaserScanJson::from_log(s))?;
    out.write_all(b"\n")
}
