//! CSV scans: one row per beam, columns `angle,range` (polar) or `x,y` (Cartesian,
//! metres, sensor frame).
//!
//! A first row with a non-numeric field is a header. Header names are matched
//! case-insensitively: `angle`/`bearing`/`theta`/`phi`, `range`/`r`/`distance`, `x`,
//! `y`, and optional `scan` (rows with the same consecutive value form one scan; without
//! it the whole file is one scan), `timestamp`/`stamp`/`time`, `intensity` (written, ignored on reading),
//! `range_min`, `range_max`, `pose_x`/`pose_y`/`pose_theta`, `odom_x`/`odom_y`/`odom_theta`.
//! A unit in the angle column's name (`angle_deg`, `angle[deg]`, `angle (rad)`) wins over
//! [`CsvOptions::angle_unit`]; lengths are metres (`range_m` is accepted). Without a
//! header, two columns are [`CsvOptions::columns`] and three are `scan` plus those two.
//! The separator is `,`, `;` or tab (from the first line). Empty fields and `nan` are
//! NaN; `inf`/`-inf` are out of range/too close.
use crate::error::{Location, OptionError, ReadError, ReadErrorKind, check_ranges};
use crate::log::{LogScan, MAX_BEAMS, ScanCounter};
use crate::source::open_text;
use glm_extract::{Scan, ScanGeometry};
use glm_fit::{Point2, Pose2};
use std::io::BufRead;
use std::path::{Path, PathBuf};

/// Unit of CSV angles when the header does not say.
///
/// ```
/// assert_eq!(glm_io::AngleUnit::default(), glm_io::AngleUnit::Radians);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AngleUnit {
    /// Radians (the default).
    #[default]
    Radians,
    /// Degrees.
    Degrees,
}

/// Meaning of a header-less CSV's two data columns.
///
/// ```
/// assert_eq!(glm_io::CsvColumns::default(), glm_io::CsvColumns::AngleRange);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CsvColumns {
    /// `angle, range` (the default).
    #[default]
    AngleRange,
    /// `x, y`.
    Xy,
}

/// Options of the CSV reader.
///
/// ```
/// let o = glm_io::CsvOptions::default();
/// assert_eq!(o.angle_unit, glm_io::AngleUnit::Radians);
/// assert_eq!(o.range_max, f64::INFINITY);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CsvOptions {
    /// Angle unit when the header does not name one. Default radians.
    pub angle_unit: AngleUnit,
    /// Columns of a header-less file. Default `angle, range`.
    pub columns: CsvColumns,
    /// Smallest valid range, metres, unless a `range_min` column says. Default 0.
    pub range_min: f64,
    /// No-return range, metres, unless a `range_max` column says. Default +inf.
    pub range_max: f64,
}

impl CsvOptions {
    /// Checks the range window (`range_min` finite and ≥ 0, `range_max` above it).
    pub fn validate(&self) -> Result<(), OptionError> {
        check_ranges(self.range_min, self.range_max)
    }
}

impl Default for CsvOptions {
    fn default() -> Self {
        CsvOptions {
            angle_unit: AngleUnit::Radians,
            columns: CsvColumns::AngleRange,
            range_min: 0.0,
            range_max: f64::INFINITY,
        }
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Columns {
    scan: Option<usize>,
    timestamp: Option<usize>,
    angle: Option<usize>,
    range: Option<usize>,
    x: Option<usize>,
    y: Option<usize>,
    intensity: Option<usize>,
    range_min: Option<usize>,
    range_max: Option<usize>,
    pose: [Option<usize>; 3],
    odom: [Option<usize>; 3],
    degrees: Option<bool>,
}

impl Columns {
    fn from_header(names: &csv::StringRecord) -> Result<Columns, String> {
        let mut c = Columns::default();
        for (i, raw) in names.iter().enumerate() {
            let lower = raw.trim().to_ascii_lowercase();
            let unit_deg = lower.contains("deg");
            let unit_rad = lower.contains("rad");
            let base: String = lower
                .split(['[', '(', ' '])
                .next()
                .unwrap_or("")
                .trim_end_matches("_degrees")
                .trim_end_matches("_deg")
                .trim_end_matches("_radians")
                .trim_end_matches("_rad")
                .trim_end_matches("_m")
                .to_string();
            let slot = match base.as_str() {
                "scan" | "scan_index" | "scan_id" => &mut c.scan,
                "timestamp" | "stamp" | "time" => &mut c.timestamp,
                "angle" | "bearing" | "theta" | "phi" => {
                    if unit_deg || unit_rad {
                        c.degrees = Some(unit_deg);
                    }
                    &mut c.angle
                }
                "range" | "r" | "distance" | "dist" => &mut c.range,
                "x" => &mut c.x,
                "y" => &mut c.y,
                "intensity" | "intensities" | "remission" => &mut c.intensity,
                "range_min" => &mut c.range_min,
                "range_max" => &mut c.range_max,
                "pose_x" => &mut c.pose[0],
                "pose_y" => &mut c.pose[1],
                "pose_theta" => &mut c.pose[2],
                "odom_x" => &mut c.odom[0],
                "odom_y" => &mut c.odom[1],
                "odom_theta" => &mut c.odom[2],
                _ => continue,
            };
            *slot = Some(i);
        }
        if (c.angle.is_some() && c.range.is_some()) || (c.x.is_some() && c.y.is_some()) {
            Ok(c)
        } else {
            Err(format!(
                "CSV header {:?} names neither angle,range nor x,y columns",
                names.iter().collect::<Vec<_>>().join(",")
            ))
        }
    }

    fn headerless(n: usize, kind: CsvColumns) -> Result<Columns, String> {
        let mut c = Columns::default();
        let first = match n {
            2 => 0,
            3 => {
                c.scan = Some(0);
                1
            }
            _ => {
                return Err(format!(
                    "{n} columns without a header (expected 2, or 3 with a scan index)"
                ));
            }
        };
        match kind {
            CsvColumns::AngleRange => (c.angle, c.range) = (Some(first), Some(first + 1)),
            CsvColumns::Xy => (c.x, c.y) = (Some(first), Some(first + 1)),
        }
        Ok(c)
    }
}

/// Streaming reader of CSV scans.
///
/// ```no_run
/// let mut o = glm_io::CsvOptions::default();
/// o.angle_unit = glm_io::AngleUnit::Degrees;
/// let scan = glm_io::CsvReader::open("scan.csv".as_ref(), o)?.next().unwrap()?;
/// # Ok::<(), glm_io::ReadError>(())
/// ```
pub struct CsvReader {
    path: PathBuf,
    reader: csv::Reader<Box<dyn BufRead + Send>>,
    columns: Columns,
    options: CsvOptions,
    /// The row last read; one buffer for every row of the file.
    row: csv::StringRecord,
    /// The line of a row left in `row` for the next scan (a header-less first row, or
    /// the row that started the next scan).
    pending: Option<u64>,
    counter: ScanCounter,
}

/// A field without one pair of enclosing double quotes: in a file read without
/// quoting (its first line has none), a later `"1.5"` is still the number 1.5.
fn unquoted(s: &str) -> &str {
    s.strip_prefix('"')
        .and_then(|t| t.strip_suffix('"'))
        .map_or(s, str::trim)
}

fn field(rec: &csv::StringRecord, col: Option<usize>, what: &str) -> Result<Option<f64>, String> {
    let Some(c) = col else { return Ok(None) };
    let s = unquoted(rec.get(c).unwrap_or("").trim());
    if s.is_empty() {
        return Ok(Some(f64::NAN));
    }
    s.parse::<f64>()
        .map(Some)
        .map_err(|_| format!("{what} {s:?} is not a number"))
}

impl CsvReader {
    /// Opens a CSV file (plain or gzipped).
    pub fn open(path: &Path, options: CsvOptions) -> Result<CsvReader, ReadError> {
        options
            .validate()
            .map_err(|e| ReadError::new(path, Location::File, e.into()))?;
        let mut text = open_text(path)?;
        let head = text
            .fill_buf()
            .map_err(|e| crate::source::io_err(path, Location::Byte(0), e))?;
        let first_line = head.split(|&b| b == b'\n').next().unwrap_or(&[]);
        let delimiter = [b',', b';', b'\t']
            .into_iter()
            .find(|d| first_line.contains(d))
            .unwrap_or(b',');
        // Quoted fields may span lines, past the line cap: honour quotes only in a file
        // whose first line uses them (a quoted header). Elsewhere a quoted number
        // still reads (`unquoted`); a quoted field holding a delimiter does not.
        let quoting = first_line.contains(&b'"');
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .quoting(quoting)
            .flexible(true)
            .delimiter(delimiter)
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text);
        let err = |line: u64, msg: String| {
            ReadError::new(path, Location::Line(line), ReadErrorKind::Syntax(msg))
        };
        let mut first = csv::StringRecord::new();
        let got = reader
            .read_record(&mut first)
            .map_err(|e| csv_error(path, e))?;
        if !got {
            return Err(ReadError::new(path, Location::File, ReadErrorKind::Empty));
        }
        let line = first.position().map(|p| p.line()).unwrap_or(1);
        let is_header = first
            .iter()
            .any(|f| !f.is_empty() && f.parse::<f64>().is_err());
        let (columns, pending) = if is_header {
            (
                Columns::from_header(&first).map_err(|m| err(line, m))?,
                None,
            )
        } else {
            (
                Columns::headerless(first.len(), options.columns).map_err(|m| err(line, m))?,
                Some(line),
            )
        };
        Ok(CsvReader {
            path: path.to_path_buf(),
            reader,
            columns,
            options,
            row: first,
            pending,
            counter: ScanCounter::default(),
        })
    }

    /// Reads the next row into `self.row` (or keeps the pending one there); its line,
    /// `None` at the end of the file.
    fn next_row(&mut self) -> Result<Option<u64>, ReadError> {
        if let Some(line) = self.pending.take() {
            return Ok(Some(line));
        }
        if self
            .reader
            .read_record(&mut self.row)
            .map_err(|e| csv_error(&self.path, e))?
        {
            Ok(Some(self.row.position().map(|p| p.line()).unwrap_or(0)))
        } else {
            Ok(None)
        }
    }

    fn read_scan(&mut self) -> Result<Option<LogScan>, ReadError> {
        let c = self.columns;
        let mut a = Vec::new();
        let mut b = Vec::new();
        let mut key: Option<f64> = None;
        let mut first_line = 0;
        let mut meta: Option<csv::StringRecord> = None;
        let polar = c.angle.is_some() && c.range.is_some();
        let (ca, cb, names) = if polar {
            (c.angle, c.range, ("angle", "range"))
        } else {
            (c.x, c.y, ("x", "y"))
        };
        while let Some(line) = self.next_row()? {
            let rec = &self.row;
            let err = |m: String| {
                ReadError::new(&self.path, Location::Line(line), ReadErrorKind::Syntax(m))
            };
            if rec.iter().all(|f| f.is_empty()) {
                continue;
            }
            let k = field(rec, c.scan, "scan").map_err(err)?;
            if let (Some(prev), Some(k)) = (key, k)
                && prev != k
            {
                self.pending = Some(line);
                break;
            }
            if key.is_none() {
                key = k.or(Some(0.0));
                first_line = line;
                meta = Some(rec.clone());
            }
            if a.len() >= MAX_BEAMS {
                return Err(ReadError::new(
                    &self.path,
                    Location::Line(line),
                    ReadErrorKind::TooManyBeams {
                        declared: a.len() as u64 + 1,
                        limit: MAX_BEAMS,
                    },
                ));
            }
            a.push(field(rec, ca, names.0).map_err(err)?.unwrap_or(f64::NAN));
            b.push(field(rec, cb, names.1).map_err(err)?.unwrap_or(f64::NAN));
        }
        let Some(meta) = meta else { return Ok(None) };
        let at = Location::Line(first_line);
        let err = |m: String| ReadError::new(&self.path, at, ReadErrorKind::Syntax(m));
        let get = |col: Option<usize>, what: &str| -> Result<Option<f64>, ReadError> {
            Ok(field(&meta, col, what)
                .map_err(err)?
                .filter(|v| !v.is_nan()))
        };
        let range_min = get(c.range_min, "range_min")?.unwrap_or(self.options.range_min);
        let range_max = get(c.range_max, "range_max")?.unwrap_or(self.options.range_max);
        let scan = if polar {
            let degrees = c.degrees.unwrap_or(self.options.angle_unit == AngleUnit::Degrees);
            if !degrees
                && c.degrees.is_none()
                && let Some(big) = a.iter().copied().filter(|v| v.is_finite()).find(|v| v.abs() > 4.0 * std::f64::consts::PI)
            {
                return Err(err(format!(
                    "angle {big} is too large for radians; name the column angle_deg or read it as degrees"
                )));
            }
            if degrees {
                a.iter_mut().for_each(|v| *v = v.to_radians());
            }
            let g = ScanGeometry { angle_min: 0.0, angle_increment: 1.0, range_min, range_max };
            Scan::from_polar(g, a, b)
        } else {
            let pts: Vec<Point2> = a.iter().zip(&b).map(|(&x, &y)| Point2::new(x, y)).collect();
            Scan::from_points(&pts)
        }
        .map_err(|e| ReadError::new(&self.path, at, e.into()))?;
        // A pose is known when its three cells are filled; "NaN" cells (glm writes a
        // NaN pose so) read back as NaN, empty ones mean no pose.
        let filled = |col: Option<usize>| {
            col.and_then(|c| meta.get(c))
                .is_some_and(|s| !s.trim().is_empty())
        };
        let pose_of = |cols: [Option<usize>; 3]| -> Result<Option<Pose2>, ReadError> {
            if !cols.iter().all(|&c| filled(c)) {
                return Ok(None);
            }
            let v = [
                field(&meta, cols[0], "x").map_err(err)?,
                field(&meta, cols[1], "y").map_err(err)?,
                field(&meta, cols[2], "theta").map_err(err)?,
            ];
            Ok(match v {
                [Some(x), Some(y), Some(t)] => Some(Pose2::new(x, y, t)),
                _ => None,
            })
        };
        let mut s = LogScan::new(self.counter.index, scan);
        s.timestamp = get(c.timestamp, "timestamp")?;
        s.pose = pose_of(c.pose)?;
        s.odometry = pose_of(c.odom)?;
        Ok(Some(s))
    }
}

fn csv_error(path: &Path, e: csv::Error) -> ReadError {
    let line = e.position().map(|p| p.line()).unwrap_or(0);
    match e.into_kind() {
        csv::ErrorKind::Io(io) => ReadError::new(path, Location::Line(line), ReadErrorKind::Io(io)),
        other => ReadError::new(
            path,
            Location::Line(line),
            ReadErrorKind::Syntax(format!("CSV: {other:?}")),
        ),
    }
}

impl Iterator for CsvReader {
    type Item = Result<LogScan, ReadError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.counter.finished() {
            return None;
        }
        let item = self.read_scan().transpose();
        self.counter.record(&self.path, item)
    }
}

/// The header of the CSV glm writes for scans.
pub(crate) const SCAN_CSV_HEADER: &str = "scan,timestamp,angle_rad,range_m,intensity,range_min,range_max,pose_x,pose_y,pose_theta,odom_x,odom_y,odom_theta";

/// An optional number as a CSV field (empty when unknown).
pub(crate) fn csv_opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// An optional pose as the three CSV fields `x,y,theta` (empty when unknown).
pub(crate) fn csv_pose(p: Option<Pose2>) -> String {
    match p {
        Some(p) => format!("{},{},{}", p.x(), p.y(), p.theta()),
        None => ",,".to_string(),
    }
}

/// Writes one record's rows.
pub(crate) fn write_csv_record<W: std::io::Write>(out: &mut W, s: &LogScan) -> std::io::Result<()> {
    let g = s.scan.geometry();
    let (pose, odom) = (csv_pose(s.pose), csv_pose(s.odometry));
    let ts = csv_opt(s.timestamp);
    for i in 0..s.scan.len() {
        let intensity = s
            .scan
            .intensities()
            .map(|v| v[i].to_string())
            .unwrap_or_default();
        writeln!(
            out,
            "{},{},{},{},{},{},{},{},{}",
            s.index,
            ts,
            s.scan.angle(i),
            s.scan.range(i),
            intensity,
            g.range_min,
            g.range_max,
            pose,
            odom
        )?;
    }
    Ok(())
}
