//! Writing scans (`glm convert`): thesis `.dat`, LaserScan JSON Lines, CSV.
use crate::atomic::AtomicFile;
use crate::dat::{NO_RETURN_COMMENT, write_dat_record};
use crate::error::WriteError;
use crate::log::LogScan;
use crate::scan_csv::{SCAN_CSV_HEADER, write_csv_record};
use crate::scan_json::write_json_record;
use std::fmt;
use std::io::Write;
use std::path::Path;
use std::str::FromStr;

/// Output formats for scans.
///
/// ```
/// assert_eq!("dat".parse::<glm_io::ScanFormat>().unwrap(), glm_io::ScanFormat::Dat);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScanFormat {
    /// Thesis `.dat`: pose `x y θ` (mm, mm, degrees; the origin when the log has no
    /// pose), then `angle range` pairs (degrees, mm). Invalid readings are written as
    /// the scan's `range_max` (or 0 when it is infinite): "no return"; a comment line
    /// `# no-return range R m` before the first shot (and wherever R changes) states it.
    Dat,
    /// One ROS-LaserScan-shaped JSON object per line, plus `index`, `timestamp`,
    /// `pose`, `odometry`; non-finite ranges are `null`.
    Json,
    /// One row per beam: `scan,timestamp,angle_rad,range_m,intensity,range_min,
    /// range_max,pose_x,pose_y,pose_theta,odom_x,odom_y,odom_theta`.
    Csv,
}

impl FromStr for ScanFormat {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "dat" => Ok(ScanFormat::Dat),
            "json" | "jsonl" => Ok(ScanFormat::Json),
            "csv" => Ok(ScanFormat::Csv),
            _ => Err(format!(
                "unknown scan output format {s:?} (dat, json or csv)"
            )),
        }
    }
}

impl fmt::Display for ScanFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ScanFormat::Dat => "dat",
            ScanFormat::Json => "json",
            ScanFormat::Csv => "csv",
        })
    }
}

/// Streams scans into a file, atomically: nothing appears at the path until
/// [`ScanWriter::finish`].
///
/// ```
/// use glm_extract::{Scan, ScanGeometry};
/// use glm_io::{LogScan, ScanFormat, ScanWriter};
/// let dir = std::env::temp_dir().join(format!("glm-io-doc-scanw-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("s.csv");
/// let mut w = ScanWriter::create(&path, ScanFormat::Csv).unwrap();
/// w.write(&LogScan::new(0, Scan::new(ScanGeometry::sick_lms(), vec![1.0; 3]).unwrap())).unwrap();
/// w.finish().unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap().lines().count(), 4);
/// # std::fs::remove_dir_all(&dir).ok();
/// ```
pub struct ScanWriter {
    file: AtomicFile,
    format: ScanFormat,
    count: usize,
    /// The no-return range last stated in a `.dat` file.
    no_return: Option<f64>,
    /// The beam count of a `.dat` file (its first scan's).
    beams: Option<usize>,
}

impl ScanWriter {
    /// Starts writing `path` in `format`.
    pub fn create(path: &Path, format: ScanFormat) -> Result<ScanWriter, WriteError> {
        let mut file = AtomicFile::create(path)?;
        if format == ScanFormat::Csv {
            writeln!(file, "{SCAN_CSV_HEADER}").map_err(|e| file.error(e))?;
        }
        Ok(ScanWriter {
            file,
            format,
            count: 0,
            no_return: None,
            beams: None,
        })
    }

    /// Appends one scan.
    pub fn write(&mut self, s: &LogScan) -> Result<(), WriteError> {
        let r = match self.format {
            ScanFormat::Dat => {
                // A .dat file has one beam count, found from its first shot.
                let beams = s.scan.len();
                match self.beams {
                    Some(b) if b != beams => {
                        return Err(WriteError::Invalid(format!(
                            "scan {} has {beams} beams, the first had {b}: a .dat file holds one beam count",
                            s.index
                        )));
                    }
                    _ => self.beams = Some(beams),
                }
                // The no-return range, stated before the first shot and whenever it
                // changes, so that the file reads back with the same valid readings.
                let r_max = s.scan.geometry().range_max;
                if self
                    .no_return
                    .is_none_or(|v: f64| v.to_bits() != r_max.to_bits())
                {
                    self.no_return = Some(r_max);
                    writeln!(self.file, "# {NO_RETURN_COMMENT} {r_max} m")
                        .map_err(|e| self.file.error(e))?;
                }
                write_dat_record(&mut self.file, s)
            }
            ScanFormat::Json => write_json_record(&mut self.file, s),
            ScanFormat::Csv => write_csv_record(&mut self.file, s),
        };
        self.count += 1;
        r.map_err(|e| self.file.error(e))
    }

    /// Scans written so far.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Moves the file into place.
    pub fn finish(self) -> Result<(), WriteError> {
        self.file.commit()
    }
}
