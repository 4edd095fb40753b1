//! The common scan record, format detection and [`open_log`], the one entry point that
//! reads any supported log as a stream of [`LogScan`]s.
use crate::carmen::{CarmenOptions, CarmenReader};
use crate::cdr::LaserScanMsg;
use crate::csm::CsmReader;
use crate::dat::{DatOptions, DatReader};
use crate::error::{Location, OptionError, ReadError, ReadErrorKind};
use crate::mcap_file::{MCAP_MAGIC, McapReader};
use crate::rosbag2::Ros2BagReader;
use crate::scan_csv::{CsvOptions, CsvReader};
use crate::scan_json::LaserScanJsonReader;
use crate::source::peek;
use glm_extract::{Scan, ScanGeometry};
use glm_fit::Pose2;
use std::fmt;
use std::path::Path;
use std::str::FromStr;

/// The largest beam count any reader accepts (a larger declared count is an error, not
/// an allocation).
///
/// ```
/// assert_eq!(glm_io::MAX_BEAMS, 1_048_576);
/// ```
pub const MAX_BEAMS: usize = 1 << 20;

/// One scan of a log with what the log says about it.
///
/// Frames: `scan` is in the sensor frame (x forward, y left); `pose` is
/// `world_from_sensor` from the log's reference trajectory (CARMEN corrected poses,
/// CSM `true_pose`, the thesis `.dat` robot pose) when it has one; `odometry` is
/// `odom_from_sensor` from dead reckoning when the log has it.
///
/// ```
/// use glm_extract::{Scan, ScanGeometry};
/// let s = glm_io::LogScan::new(0, Scan::new(ScanGeometry::sick_lms(), vec![1.0; 361]).unwrap());
/// assert_eq!(s.scan.len(), 361);
/// assert!(s.pose.is_none() && s.timestamp.is_none());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LogScan {
    /// 0-based position of the scan among the scans of the log.
    pub index: usize,
    /// The readings (ROS validity rules: NaN, ±inf and ranges outside
    /// `[range_min, range_max)` are not points).
    pub scan: Scan,
    /// Seconds (log or header time), when known.
    pub timestamp: Option<f64>,
    /// `world_from_sensor` of the reference trajectory, when known.
    pub pose: Option<Pose2>,
    /// `odom_from_sensor` from odometry, when known.
    pub odometry: Option<Pose2>,
    /// The sensor frame name (ROS `header.frame_id`), when known.
    pub frame_id: Option<String>,
}

impl LogScan {
    /// A record with only a scan.
    pub fn new(index: usize, scan: Scan) -> LogScan {
        LogScan {
            index,
            scan,
            timestamp: None,
            pose: None,
            odometry: None,
            frame_id: None,
        }
    }

    /// Converts a ROS `LaserScan`; the header stamp is the timestamp, or
    /// `fallback_time_ns` (bag receive time) when the stamp is zero.
    ///
    /// ```
    /// let msg = glm_io::LaserScanMsg { stamp_sec: 3, angle_increment: 0.01, range_min: 0.1,
    ///     range_max: 12.0, ranges: vec![1.0, f32::NAN, f32::INFINITY, 0.05], ..Default::default() };
    /// let s = glm_io::LogScan::from_laser_scan(0, msg, None).unwrap();
    /// assert_eq!(s.scan.valid_indices(), &[0]);
    /// assert_eq!(s.timestamp, Some(3.0));
    /// ```
    pub fn from_laser_scan(
        index: usize,
        msg: LaserScanMsg,
        fallback_time_ns: Option<i64>,
    ) -> Result<LogScan, ReadErrorKind> {
        let geometry = ScanGeometry {
            angle_min: msg.angle_min as f64,
            angle_increment: msg.angle_increment as f64,
            range_min: msg.range_min as f64,
            range_max: msg.range_max as f64,
        };
        let ranges: Vec<f64> = msg.ranges.iter().map(|&r| r as f64).collect();
        let scan = if !msg.intensities.is_empty() && msg.intensities.len() == ranges.len() {
            Scan::with_intensities(
                geometry,
                ranges,
                msg.intensities.iter().map(|&v| v as f64).collect(),
            )?
        } else {
            Scan::new(geometry, ranges)?
        };
        let timestamp = if msg.stamp_sec != 0 || msg.stamp_nanosec != 0 {
            Some(msg.stamp())
        } else {
            fallback_time_ns.map(|t| t as f64 * 1e-9)
        };
        Ok(LogScan {
            index,
            scan,
            timestamp,
            pose: None,
            odometry: None,
            frame_id: (!msg.frame_id.is_empty()).then_some(msg.frame_id),
        })
    }

    /// The record as a ROS `LaserScan` message (f32 fields; `angle_max` is the angle of
    /// the last beam).
    pub fn to_laser_scan(&self) -> LaserScanMsg {
        let g = self.scan.geometry();
        let (sec, nanosec) = self.ros_stamp();
        LaserScanMsg {
            stamp_sec: sec as i32,
            stamp_nanosec: nanosec as u32,
            frame_id: self.frame_id.clone().unwrap_or_default(),
            angle_min: g.angle_min as f32,
            angle_max: self.ros_angle_max() as f32,
            angle_increment: g.angle_increment as f32,
            time_increment: 0.0,
            scan_time: 0.0,
            range_min: g.range_min as f32,
            range_max: g.range_max as f32,
            ranges: self.scan.ranges().iter().map(|&r| r as f32).collect(),
            intensities: self
                .scan
                .intensities()
                .map(|v| v.iter().map(|&x| x as f32).collect())
                .unwrap_or_default(),
        }
    }

    /// The timestamp (0 when unknown) as a ROS header stamp: whole seconds and
    /// nanoseconds (rounded, at most 999 999 999), for the caller to cast.
    pub(crate) fn ros_stamp(&self) -> (f64, f64) {
        let t = self.timestamp.unwrap_or(0.0);
        let sec = t.floor();
        (sec, ((t - sec) * 1e9).round().min(999_999_999.0))
    }

    /// ROS `angle_max`: the angle of the last beam by the scan's geometry.
    pub(crate) fn ros_angle_max(&self) -> f64 {
        let g = self.scan.geometry();
        g.angle_min + g.angle_increment * self.scan.len().saturating_sub(1) as f64
    }
}

/// The end-of-stream rule the streaming scan readers share: scans are numbered from 0
/// in file order, the stream ends after its first error, and a file that ends before
/// its first scan is [`ReadErrorKind::Empty`].
#[derive(Debug, Default)]
pub(crate) struct ScanCounter {
    /// The index the next scan gets.
    pub(crate) index: usize,
    done: bool,
}

impl ScanCounter {
    /// Whether the stream has ended (after its last scan or its first error).
    pub(crate) fn finished(&self) -> bool {
        self.done
    }

    /// What the reader yields for `item`, the next scan of `path` (`None`: the file
    /// has ended): counts a scan, ends the stream on an error, and turns the end of a
    /// file without scans into [`ReadErrorKind::Empty`].
    pub(crate) fn record(
        &mut self,
        path: &Path,
        item: Option<Result<LogScan, ReadError>>,
    ) -> Option<Result<LogScan, ReadError>> {
        match &item {
            None => {
                self.done = true;
                if self.index == 0 {
                    return Some(Err(ReadError::new(
                        path,
                        Location::File,
                        ReadErrorKind::Empty,
                    )));
                }
            }
            Some(Ok(_)) => self.index += 1,
            Some(Err(_)) => self.done = true,
        }
        item
    }
}

/// The log formats glm-io reads.
///
/// ```
/// use glm_io::LogFormat;
/// assert_eq!("carmen".parse::<LogFormat>().unwrap(), LogFormat::Carmen);
/// assert_eq!(LogFormat::Ros2Bag.to_string(), "rosbag2");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LogFormat {
    /// The thesis simulator's `.dat` text (mm, degrees).
    Dat,
    /// CARMEN text log, plain or gzipped.
    Carmen,
    /// ROS 2 bag, sqlite3 storage.
    Ros2Bag,
    /// MCAP with ROS 2 LaserScan messages.
    Mcap,
    /// CSV of one or more scans (angle,range or x,y).
    Csv,
    /// JSON shaped like ROS LaserScan (one object, an array, or one object per line).
    LaserScanJson,
    /// CSM's JSON `laser_data` stream (concatenated objects).
    CsmJson,
}

impl LogFormat {
    /// Every format, in the order detection tries them.
    pub const ALL: [LogFormat; 7] = [
        LogFormat::Mcap,
        LogFormat::Ros2Bag,
        LogFormat::CsmJson,
        LogFormat::LaserScanJson,
        LogFormat::Carmen,
        LogFormat::Csv,
        LogFormat::Dat,
    ];

    /// The short name used on the command line and in `glm info`.
    pub fn name(&self) -> &'static str {
        match self {
            LogFormat::Dat => "dat",
            LogFormat::Carmen => "carmen",
            LogFormat::Ros2Bag => "rosbag2",
            LogFormat::Mcap => "mcap",
            LogFormat::Csv => "csv",
            LogFormat::LaserScanJson => "json",
            LogFormat::CsmJson => "csm",
        }
    }
}

impl fmt::Display for LogFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for LogFormat {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        LogFormat::ALL
            .into_iter()
            .find(|f| f.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                let names: Vec<_> = LogFormat::ALL.iter().map(|f| f.name()).collect();
                format!("unknown format {s:?} (one of {})", names.join(", "))
            })
    }
}

/// Options of [`open_log`]: the format (detected when `None`) and each reader's
/// options.
///
/// ```
/// let o = glm_io::ReadOptions::default();
/// assert!(o.format.is_none() && o.topic.is_none());
/// ```
#[derive(Debug, Clone, Default)]
pub struct ReadOptions {
    /// Force a format instead of detecting it. Default `None`.
    pub format: Option<LogFormat>,
    /// CARMEN reader options.
    pub carmen: CarmenOptions,
    /// Thesis `.dat` reader options.
    pub dat: DatOptions,
    /// CSV reader options.
    pub csv: CsvOptions,
    /// ROS topic of bags and MCAP files. Default `None` (automatic).
    pub topic: Option<String>,
}

impl ReadOptions {
    /// Checks every reader's options ([`CarmenOptions::validate`],
    /// [`DatOptions::validate`], [`CsvOptions::validate`]).
    ///
    /// ```
    /// let mut o = glm_io::ReadOptions::default();
    /// assert!(o.validate().is_ok());
    /// o.csv.range_max = f64::NAN;
    /// assert_eq!(o.validate().unwrap_err().field, "range_max");
    /// ```
    pub fn validate(&self) -> Result<(), OptionError> {
        self.carmen.validate()?;
        self.dat.validate()?;
        self.csv.validate()
    }
}

/// Detects the format of `path` from its content: magic bytes (MCAP, SQLite, gzip —
/// then the decompressed text), a bag directory or `metadata.yaml`, and the first
/// lines of text (JSON keys, CARMEN record names, CSV separators, bare numbers).
///
/// ```no_run
/// let f = glm_io::detect_format("intel.log.gz".as_ref())?;
/// assert_eq!(f, glm_io::LogFormat::Carmen);
/// # Ok::<(), glm_io::ReadError>(())
/// ```
pub fn detect_format(path: &Path) -> Result<LogFormat, ReadError> {
    let unknown = |why: &str| {
        ReadError::new(
            path,
            Location::File,
            ReadErrorKind::UnknownFormat(why.to_string()),
        )
    };
    if path.is_dir() {
        return if path.join("metadata.yaml").is_file() {
            Ok(LogFormat::Ros2Bag)
        } else {
            Err(unknown(
                "a directory without metadata.yaml (not a ROS 2 bag)",
            ))
        };
    }
    let head = peek(path, 1 << 16)?;
    if head.starts_with(MCAP_MAGIC) {
        return Ok(LogFormat::Mcap);
    }
    if head.starts_with(b"SQLite format 3\0") {
        return Ok(LogFormat::Ros2Bag);
    }
    if head.is_empty() {
        return Err(ReadError::new(path, Location::File, ReadErrorKind::Empty));
    }
    if head
        .iter()
        .any(|&b| b < 0x09 || (0x0e..0x20).contains(&b) && b != 0x1b)
    {
        return Err(unknown("binary content that is not MCAP, SQLite or gzip"));
    }
    let text = match std::str::from_utf8(&head) {
        Ok(t) => t,
        // The peek may cut a multi-byte character at its end.
        Err(e) if e.valid_up_to() + 4 >= head.len() => {
            std::str::from_utf8(&head[..e.valid_up_to()]).unwrap_or("")
        }
        Err(_) => return Err(unknown("binary content that is not MCAP, SQLite or gzip")),
    };
    if text.contains("rosbag2_bagfile_information") {
        return Ok(LogFormat::Ros2Bag);
    }
    detect_text(text).ok_or_else(|| unknown("text that is not CARMEN, CSV, JSON, CSM or .dat"))
}

fn detect_text(text: &str) -> Option<LogFormat> {
    let trimmed = text.trim_start();
    if trimmed.starts_with('{') || trimmed.starts_with('[') {
        // CSM laser_data objects have nrays/readings; ROS LaserScan has ranges.
        let csm = ["\"nrays\"", "\"readings\""]
            .iter()
            .filter_map(|k| trimmed.find(k))
            .min();
        let ros = trimmed.find("\"ranges\"");
        return match (csm, ros) {
            (Some(c), Some(r)) => Some(if c < r {
                LogFormat::CsmJson
            } else {
                LogFormat::LaserScanJson
            }),
            (Some(_), None) => Some(LogFormat::CsmJson),
            (None, Some(_)) => Some(LogFormat::LaserScanJson),
            // A huge first object whose keys are beyond the peek: ROS shape is likelier.
            (None, None) => Some(LogFormat::LaserScanJson),
        };
    }
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.clone().find(|l| !l.starts_with('#'))?;
    let first_token = first.split_ascii_whitespace().next()?;
    let is_record_name = first_token.len() >= 3
        && first_token
            .bytes()
            .all(|b| b.is_ascii_uppercase() || b.is_ascii_digit() || b == b'_')
        && first_token.as_bytes()[0].is_ascii_uppercase();
    if is_record_name || text.contains("# message formats defined") {
        return Some(LogFormat::Carmen);
    }
    if let Some(sep) = [',', ';', '\t'].into_iter().find(|&c| first.contains(c)) {
        let fields: Vec<&str> = first.split(sep).map(str::trim).collect();
        let numeric = fields
            .iter()
            .all(|f| f.is_empty() || f.parse::<f64>().is_ok());
        let names: Vec<String> = fields.iter().map(|f| f.to_ascii_lowercase()).collect();
        let base = |n: &str| -> String {
            let w: String = n
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            ["_degrees", "_deg", "_radians", "_rad", "_m"]
                .iter()
                .fold(w, |w, suf| {
                    w.strip_suffix(suf).map(str::to_string).unwrap_or(w)
                })
        };
        let has = |k: &str| names.iter().any(|n| base(n) == k);
        let header = (has("angle") || has("bearing") || has("theta") || has("phi"))
            && (has("range") || has("r") || has("distance"))
            || (has("x") && has("y"));
        return (numeric || header).then_some(LogFormat::Csv);
    }
    let numeric = |l: &str| l.split_ascii_whitespace().all(|t| t.parse::<f64>().is_ok());
    if lines.all(|l| l.starts_with('#') || numeric(l)) {
        return Some(LogFormat::Dat);
    }
    None
}

/// A stream of scans from any supported log (see [`open_log`]).
///
/// ```
/// let p = std::env::temp_dir().join(format!("glm-doc-lr-{}.csv", std::process::id()));
/// std::fs::write(&p, "angle,range\n0,1\n0.1,1\n").unwrap();
/// let r = glm_io::open_log(&p, &Default::default()).unwrap();
/// assert_eq!(r.format(), glm_io::LogFormat::Csv);
/// assert_eq!(r.count(), 1);
/// # std::fs::remove_file(&p).ok();
/// ```
pub struct LogReader {
    format: LogFormat,
    inner: Box<dyn Iterator<Item = Result<LogScan, ReadError>> + Send>,
    failed: bool,
    scans: usize,
    path: std::path::PathBuf,
}

impl LogReader {
    /// The format being read.
    pub fn format(&self) -> LogFormat {
        self.format
    }
}

impl Iterator for LogReader {
    type Item = Result<LogScan, ReadError>;
    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        let item = self.inner.next();
        match item {
            Some(Ok(_)) => self.scans += 1,
            Some(Err(_)) => self.failed = true,
            // A log without a single scan (a CARMEN log of ODOM records only) is an
            // error whatever the format, not an empty result.
            None if self.scans == 0 => {
                self.failed = true;
                return Some(Err(ReadError::new(
                    &self.path,
                    Location::File,
                    ReadErrorKind::Empty,
                )));
            }
            None => {}
        }
        item
    }
}

/// Opens any supported log as a stream of scans, detecting the format by content
/// unless [`ReadOptions::format`] is set. The stream ends after the first error; a log
/// that holds no scan yields one [`ReadErrorKind::Empty`] error.
///
/// ```no_run
/// let mut n = 0;
/// for scan in glm_io::open_log("../shared/data/carmen/csail-corrected.log.gz".as_ref(), &Default::default())? {
///     let scan = scan?;
///     n += 1;
/// }
/// assert_eq!(n, 406);
/// # Ok::<(), glm_io::ReadError>(())
/// ```
pub fn open_log(path: &Path, options: &ReadOptions) -> Result<LogReader, ReadError> {
    options
        .validate()
        .map_err(|e| ReadError::new(path, Location::File, e.into()))?;
    let format = match options.format {
        Some(f) => f,
        None => detect_format(path)?,
    };
    let topic = options.topic.as_deref();
    let inner: Box<dyn Iterator<Item = Result<LogScan, ReadError>> + Send> = match format {
        LogFormat::Dat => Box::new(DatReader::open(path, options.dat)?),
        LogFormat::Carmen => Box::new(CarmenReader::open(path, options.carmen)?.scans()),
        LogFormat::Ros2Bag => {
            let (meta, files) = crate::rosbag2::bag_files(path)?;
            if meta.storage == "mcap" {
                Box::new(crate::rosbag2::McapBagReader::new(files, topic))
            } else {
                Box::new(Ros2BagReader::open(path, topic)?)
            }
        }
        LogFormat::Mcap => Box::new(McapReader::open(path, topic)?),
        LogFormat::Csv => Box::new(CsvReader::open(path, options.csv)?),
        LogFormat::LaserScanJson => Box::new(LaserScanJsonReader::open(path)?),
        LogFormat::CsmJson => Box::new(CsmReader::open(path)?),
    };
    Ok(LogReader {
        format,
        inner,
        failed: false,
        scans: 0,
        path: path.to_path_buf(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_detection() {
        assert_eq!(
            detect_text("FLASER 3 1 1 1 0 0 0 0 0 0 1 h 1\n"),
            Some(LogFormat::Carmen)
        );
        assert_eq!(detect_text("# c\nPARAM a b\n"), Some(LogFormat::Carmen));
        assert_eq!(detect_text("angle,range\n0.1,2\n"), Some(LogFormat::Csv));
        assert_eq!(detect_text("0.1,2\n"), Some(LogFormat::Csv));
        assert_eq!(
            detect_text("1000.0 5000.0 71.6\n-90.0 3161.5\n"),
            Some(LogFormat::Dat)
        );
        assert_eq!(
            detect_text("{ \"nrays\": 3, \"readings\": []}"),
            Some(LogFormat::CsmJson)
        );
        assert_eq!(
            detect_text("{\"header\":{}, \"ranges\": []}"),
            Some(LogFormat::LaserScanJson)
        );
        assert_eq!(detect_text("hello world\n"), None);
        assert_eq!(detect_text("hello, world\n"), None);
        assert_eq!(detect_text("scan;x;y\n0;1;0\n"), Some(LogFormat::Csv));
        assert_eq!(
            detect_text("Angle [deg],Range\n0;1;0\n"),
            Some(LogFormat::Csv)
        );
    }
}
