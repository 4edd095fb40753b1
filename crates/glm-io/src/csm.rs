//! CSM's JSON `laser_data` stream: JSON objects concatenated in one file, one per scan
//! (the format of the CSM scan-matching library's `*.log`/`*.json` files).
//!
//! Fields used: `nrays`; `theta` (one angle per ray, radians) or else `min_theta` …
//! `max_theta` evenly; `readings` (metres, `null` = no reading); `valid` (0/1 per ray);
//! `min_reading`/`max_reading` when present; `odometry` and `true_pose` `[x, y, θ]`
//! (`null` entries = unknown); `timestamp` `[sec, usec]`. `estimate` is ignored.
use crate::error::{Location, ReadError, ReadErrorKind};
use crate::log::{LogScan, MAX_BEAMS, ScanCounter};
use crate::source::open_text;
use glm_extract::{Scan, ScanGeometry};
use glm_fit::Pose2;
use serde::Deserialize;
use std::io::BufRead;
use std::path::{Path, PathBuf};

/// One CSM `laser_data` object (the fields glm reads).
#[derive(Debug, Clone, Deserialize)]
struct CsmLaserData {
    nrays: u64,
    min_theta: Option<f64>,
    max_theta: Option<f64>,
    theta: Option<Vec<Option<f64>>>,
    readings: Vec<Option<f64>>,
    valid: Option<Vec<Option<i64>>>,
    min_reading: Option<f64>,
    max_reading: Option<f64>,
    odometry: Option<Vec<Option<f64>>>,
    true_pose: Option<Vec<Option<f64>>>,
    timestamp: Option<Vec<f64>>,
}

type Stream = serde_json::StreamDeserializer<
    'static,
    serde_json::de::IoRead<Box<dyn BufRead + Send>>,
    CsmLaserData,
>;

/// Streaming reader of a CSM `laser_data` stream.
///
/// ```no_run
/// let scans: Vec<_> = glm_io::CsmReader::open("stallo2.log".as_ref())?.collect::<Result<_, _>>()?;
/// assert_eq!(scans[0].scan.len(), 1024);
/// # Ok::<(), glm_io::ReadError>(())
/// ```
pub struct CsmReader {
    path: PathBuf,
    stream: Stream,
    counter: ScanCounter,
}

impl CsmReader {
    /// Opens a CSM stream (plain or gzipped).
    pub fn open(path: &Path) -> Result<CsmReader, ReadError> {
        let stream = serde_json::Deserializer::from_reader(open_text(path)?).into_iter();
        Ok(CsmReader {
            path: path.to_path_buf(),
            stream,
            counter: ScanCounter::default(),
        })
    }
}

fn pose3(v: &Option<Vec<Option<f64>>>) -> Option<Pose2> {
    match v.as_deref() {
        Some([Some(x), Some(y), Some(t)]) if x.is_finite() && y.is_finite() && t.is_finite() => {
            Some(Pose2::new(*x, *y, *t))
        }
        _ => None,
    }
}

fn convert(index: usize, d: CsmLaserData) -> Result<LogScan, ReadErrorKind> {
    if d.nrays > MAX_BEAMS as u64 {
        return Err(ReadErrorKind::TooManyBeams {
            declared: d.nrays,
            limit: MAX_BEAMS,
        });
    }
    let n = d.nrays as usize;
    if d.readings.len() != n {
        return Err(ReadErrorKind::BeamCount {
            declared: n,
            found: d.readings.len(),
        });
    }
    let angles: Vec<f64> = match &d.theta {
        Some(t) if t.len() == n && t.iter().all(|a| a.is_some()) => {
            t.iter().map(|a| a.unwrap_or(0.0)).collect()
        }
        Some(t) if t.len() != n => {
            return Err(ReadErrorKind::BeamCount {
                declared: n,
                found: t.len(),
            });
        }
        _ => {
            let (Some(lo), Some(hi)) = (d.min_theta, d.max_theta) else {
                return Err(ReadErrorKind::Syntax(
                    "laser_data without theta nor min_theta/max_theta".into(),
                ));
            };
            let step = if n > 1 {
                (hi - lo) / (n - 1) as f64
            } else {
                0.0
            };
            (0..n).map(|i| lo + i as f64 * step).collect()
        }
    };
    if let Some(v) = &d.valid
        && v.len() != n
    {
        return Err(ReadErrorKind::BeamCount {
            declared: n,
            found: v.len(),
        });
    }
    let ranges: Vec<f64> = (0..n)
        .map(|i| {
            let valid = d.valid.as_ref().is_none_or(|v| v[i].unwrap_or(0) != 0);
            match d.readings[i] {
                Some(r) if valid => r,
                _ => f64::NAN,
            }
        })
        .collect();
    let g = ScanGeometry {
        angle_min: 0.0,
        angle_increment: 1.0,
        range_min: d
            .min_reading
            .filter(|r| r.is_finite() && *r >= 0.0)
            .unwrap_or(0.0),
        range_max: d.max_reading.filter(|r| *r > 0.0).unwrap_or(f64::INFINITY),
    };
    let scan = Scan::from_polar(g, angles, ranges)?;
    let mut s = LogScan::new(index, scan);
    s.pose = pose3(&d.true_pose);
    s.odometry = pose3(&d.odometry);
    s.timestamp = match d.timestamp.as_deref() {
        Some([sec, usec]) => Some(sec + usec * 1e-6),
        _ => None,
    };
    Ok(s)
}

impl Iterator for CsmReader {
    type Item = Result<LogScan, ReadError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.counter.finished() {
            return None;
        }
        let offset = self.stream.byte_offset() as u64;
        let item = self.stream.next().map(|r| match r {
            Err(e) => Err(ReadError::new(
                &self.path,
                Location::Line(e.line() as u64),
                ReadErrorKind::Syntax(format!("CSM laser_data: {e}")),
            )),
            Ok(d) => convert(self.counter.index, d)
                .map_err(|k| ReadError::new(&self.path, Location::Byte(offset), k)),
        });
        self.counter.record(&self.path, item)
    }
}
