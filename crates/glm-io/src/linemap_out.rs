//! Line maps out: JSON and CSV with the field names of the ROS `LineSegment` message
//! (`radius`, `angle`, `covariance` as 4 numbers row-major in (r, α) order, `start`,
//! `end`), plus `n_points`. Lines and endpoints are in the sensor frame; the scan's
//! `pose` (`world_from_sensor`, when known) places them in the world.
//!
//! Note the reordering: [`glm_extract::MapLine::covariance`] is in (α, r) order, the
//! files are in (r, α) order: `[σ_rr, σ_rα, σ_αr, σ_αα]`.
use crate::atomic::AtomicFile;
use crate::error::WriteError;
use crate::scan_csv::{csv_opt, csv_pose};
use glm_extract::LineMap;
use glm_fit::Pose2;
use serde::Serialize;
use std::fmt;
use std::io::Write;
use std::path::Path;
use std::str::FromStr;

/// Output formats for line maps.
///
/// ```
/// assert_eq!("csv".parse::<glm_io::LineMapFormat>().unwrap(), glm_io::LineMapFormat::Csv);
/// assert_eq!(glm_io::LineMapFormat::from_path("a/lines.json".as_ref()), Some(glm_io::LineMapFormat::Json));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineMapFormat {
    /// One JSON document: `{"format": "glm-lines", "version": 1, "method", "source",
    /// "frame": "sensor", "scans": [...]}`.
    Json,
    /// One row per line: `scan,timestamp,pose_x,pose_y,pose_theta,line,radius,angle,
    /// cov_rr,cov_ra,cov_ar,cov_aa,start_x,start_y,end_x,end_y,n_points`.
    Csv,
}

impl LineMapFormat {
    /// The format named by a path's extension (`.json` or `.csv`).
    pub fn from_path(path: &Path) -> Option<LineMapFormat> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "json" => Some(LineMapFormat::Json),
            "csv" => Some(LineMapFormat::Csv),
            _ => None,
        }
    }
}

impl FromStr for LineMapFormat {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "json" => Ok(LineMapFormat::Json),
            "csv" => Ok(LineMapFormat::Csv),
            _ => Err(format!("unknown line map format {s:?} (json or csv)")),
        }
    }
}

impl fmt::Display for LineMapFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LineMapFormat::Json => "json",
            LineMapFormat::Csv => "csv",
        })
    }
}

/// The line map of one scan with what is known about the scan.
///
/// ```
/// let map = glm_extract::LineMap::new();
/// let s = glm_io::ScanLines { index: 3, timestamp: Some(1.5), pose: None, n_valid: 0, map: &map };
/// assert_eq!(s.map.len(), 0);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct ScanLines<'a> {
    /// Index of the scan in its log.
    pub index: usize,
    /// Seconds, when known.
    pub timestamp: Option<f64>,
    /// `world_from_sensor`, when known.
    pub pose: Option<Pose2>,
    /// Valid readings of the scan.
    pub n_valid: usize,
    /// The extracted lines (sensor frame).
    pub map: &'a LineMap,
}

#[derive(Serialize)]
struct JsonPose {
    x: f64,
    y: f64,
    theta: f64,
}

#[derive(Serialize)]
struct JsonLine {
    radius: f64,
    angle: f64,
    covariance: [f64; 4],
    start: [f64; 2],
    end: [f64; 2],
    n_points: usize,
}

#[derive(Serialize)]
struct JsonScan {
    index: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    timestamp: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pose: Option<JsonPose>,
    n_valid: usize,
    n_unassociated: usize,
    lines: Vec<JsonLine>,
}

fn json_lines(map: &LineMap) -> Vec<JsonLine> {
    map.lines()
        .iter()
        .map(|l| {
            let c = &l.covariance; // (α, r) order
            let (s, e) = (l.segment.start(), l.segment.end());
            JsonLine {
                radius: l.line.r(),
                angle: l.line.alpha(),
                covariance: [c[(1, 1)], c[(1, 0)], c[(0, 1)], c[(0, 0)]],
                start: [s.x, s.y],
                end: [e.x, e.y],
                n_points: l.n_points(),
            }
        })
        .collect()
}

/// Streams line maps, one scan at a time, into a JSON or CSV file, atomically.
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::Point2;
/// use glm_io::{LineMapFormat, LineMapWriter, ScanLines};
/// let pts: Vec<_> = (0..10).map(|i| Point2::new(2.0, -0.5 + 0.1 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut map = LineMap::new();
/// map.push_fitted(&scan, 0..10, 0.01).unwrap();
/// map.finish(&scan);
/// let dir = std::env::temp_dir().join(format!("glm-io-doc-lm-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("lines.json");
/// let mut w = LineMapWriter::create(&path, LineMapFormat::Json, "demo", "points").unwrap();
/// w.write(&ScanLines { index: 0, timestamp: None, pose: None, n_valid: 10, map: &map }).unwrap();
/// w.finish().unwrap();
/// let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
/// let line = &v["scans"][0]["lines"][0];
/// assert!((line["radius"].as_f64().unwrap() - 2.0).abs() < 1e-9);
/// assert_eq!(line["n_points"], 10);
/// # std::fs::remove_dir_all(&dir).ok();
/// ```
pub struct LineMapWriter {
    file: AtomicFile,
    format: LineMapFormat,
    scans: usize,
}

impl LineMapWriter {
    /// Starts a file; `method` names the extractor, `source` the input log.
    pub fn create(
        path: &Path,
        format: LineMapFormat,
        method: &str,
        source: &str,
    ) -> Result<LineMapWriter, WriteError> {
        let mut file = AtomicFile::create(path)?;
        // JSON string literals (quoted and escaped) of the two names.
        let quote = |v: &str| serde_json::to_string(v).unwrap_or_else(|_| "\"\"".into());
        let r = match format {
            LineMapFormat::Json => write!(
                file,
                "{{\"format\":\"glm-lines\",\"version\":1,\"method\":{},\"source\":{},\"frame\":\"sensor\",\"scans\":[",
                quote(method),
                quote(source)
            ),
            LineMapFormat::Csv => writeln!(
                file,
                "scan,timestamp,pose_x,pose_y,pose_theta,line,radius,angle,cov_rr,cov_ra,cov_ar,cov_aa,start_x,start_y,end_x,end_y,n_points"
            ),
        };
        r.map_err(|e| file.error(e))?;
        Ok(LineMapWriter {
            file,
            format,
            scans: 0,
        })
    }

    /// Appends the lines of one scan.
    pub fn write(&mut self, s: &ScanLines<'_>) -> Result<(), WriteError> {
        let r = match self.format {
            LineMapFormat::Json => self.write_json(s),
            LineMapFormat::Csv => self.write_csv(s),
        };
        self.scans += 1;
        r.map_err(|e| self.file.error(e))
    }

    fn write_json(&mut self, s: &ScanLines<'_>) -> std::io::Result<()> {
        if self.scans > 0 {
            self.file.write_all(b",")?;
        }
        self.file.write_all(b"\n")?;
        let rec = JsonScan {
            index: s.index,
            timestamp: s.timestamp,
            pose: s.pose.map(|p| JsonPose {
                x: p.x(),
                y: p.y(),
                theta: p.theta(),
            }),
            n_valid: s.n_valid,
            n_unassociated: s.map.unassociated().len(),
            lines: json_lines(s.map),
        };
        serde_json::to_writer(&mut self.file, &rec)?;
        Ok(())
    }

    fn write_csv(&mut self, s: &ScanLines<'_>) -> std::io::Result<()> {
        let (timestamp, pose) = (csv_opt(s.timestamp), csv_pose(s.pose));
        for (k, l) in json_lines(s.map).iter().enumerate() {
            let c = l.covariance;
            writeln!(
                self.file,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                s.index,
                timestamp,
                pose,
                k,
                l.radius,
                l.angle,
                c[0],
                c[1],
                c[2],
                c[3],
                l.start[0],
                l.start[1],
                l.end[0],
                l.end[1],
                l.n_points
            )?;
        }
        Ok(())
    }

    /// Scans written so far.
    pub fn scans(&self) -> usize {
        self.scans
    }

    /// Closes the document and moves the file into place.
    pub fn finish(mut self) -> Result<(), WriteError> {
        if self.format == LineMapFormat::Json {
            self.file
                .write_all(b"\n]}\n")
                .map_err(|e| self.file.error(e))?;
        }
        self.file.commit()
    }
}
