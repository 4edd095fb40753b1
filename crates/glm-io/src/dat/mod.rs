//! The thesis simulator's `.dat` range images (SPEC §3): the shot-level format
//! ([`DatShotReader`], [`write_dat_shot`]) and the file reader of [`LogScan`]s
//! ([`DatReader`]).
//!
//! Each shot: the robot pose `x y θ` (mm, mm, degrees), then n pairs `angle range`
//! (degrees relative to the heading, mm), wrapped at any width. The beam count n is
//! [`DatOptions::beams`] or, when `None`, detected from the first shot's regular angle
//! sequence. Ranges at or above the no-return range are "no return": the file's own
//! `# no-return range R m` comment line (glm writes one before its first shot), else
//! [`DatOptions::DEFAULT_RANGE_MAX`] (32 m, the thesis laser); [`DatOptions::range_max`]
//! overrides both.
mod shot;

pub(crate) use shot::NO_RETURN_COMMENT;
pub use shot::{DatFormat, DatShot, DatShotReader, detect_beams_per_shot, write_dat_shot};

use crate::error::{DatError, Location, OptionError, ReadError, ReadErrorKind, check_ranges};
use crate::log::LogScan;
use crate::source::open_text;
use glm_extract::{Scan, ScanGeometry};
use std::io::BufRead;
use std::path::{Path, PathBuf};

/// Options of the `.dat` reader.
///
/// ```
/// let o = glm_io::DatOptions::default();
/// assert_eq!((o.beams, o.range_max), (None, None));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DatOptions {
    /// Beams per shot; `None` detects it from the first shot. Default `None`.
    pub beams: Option<usize>,
    /// Smallest valid range, metres. Default 0.
    pub range_min: f64,
    /// No-return range, metres. Default `None`: the file's `# no-return range R m`
    /// comment, else [`DatOptions::DEFAULT_RANGE_MAX`].
    pub range_max: Option<f64>,
}

impl DatOptions {
    /// Checks the options: `beams` not 0, `range_min` finite and ≥ 0, `range_max`
    /// above it.
    ///
    /// ```
    /// let o = glm_io::DatOptions { beams: Some(0), ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "beams");
    /// ```
    pub fn validate(&self) -> Result<(), OptionError> {
        if self.beams == Some(0) {
            return Err(OptionError {
                field: "beams",
                reason: "must be at least 1",
            });
        }
        check_ranges(self.range_min, self.range_max.unwrap_or(f64::INFINITY))
    }

    /// The no-return range of a file that does not state one: 32 m, the SICK
    /// LMS209-S02 of the thesis.
    ///
    /// ```
    /// assert_eq!(glm_io::DatOptions::DEFAULT_RANGE_MAX, 32.0);
    /// ```
    pub const DEFAULT_RANGE_MAX: f64 = 32.0;
}

impl Default for DatOptions {
    fn default() -> Self {
        DatOptions {
            beams: None,
            range_min: 0.0,
            range_max: None,
        }
    }
}

/// Streaming reader of `.dat` files as [`LogScan`]s (`pose` = the shot's robot pose,
/// `world_from_sensor`; no timestamps).
///
/// ```
/// let p = std::env::temp_dir().join(format!("glm-doc-dat-{}.dat", std::process::id()));
/// std::fs::write(&p, "1000 2000 90\n-90 1500 0 2500\n0 0 0\n-90 1000 0 32000\n").unwrap();
/// let shots: Vec<_> = glm_io::DatReader::open(&p, Default::default()).unwrap().collect::<Result<_, _>>().unwrap();
/// assert_eq!(shots.len(), 2);
/// assert_eq!(shots[0].pose.unwrap().x(), 1.0);
/// assert_eq!(shots[1].scan.valid_indices(), &[0]); // 32 m is no return
/// # std::fs::remove_file(&p).ok();
/// ```
pub struct DatReader {
    path: PathBuf,
    inner: DatShotReader<Box<dyn BufRead + Send>>,
    options: DatOptions,
    index: usize,
}

impl DatReader {
    /// Opens a `.dat` file (plain or gzipped).
    ///
    /// ```no_run
    /// let r = glm_io::DatReader::open("run.dat".as_ref(), Default::default())?;
    /// println!("{} beams per shot", r.beams_per_shot());
    /// # Ok::<(), glm_io::ReadError>(())
    /// ```
    pub fn open(path: &Path, options: DatOptions) -> Result<DatReader, ReadError> {
        options
            .validate()
            .map_err(|e| ReadError::new(path, Location::File, e.into()))?;
        let beams = match options.beams {
            Some(n) => n,
            None => detect_beams_per_shot(open_text(path)?).ok_or_else(|| {
                ReadError::new(
                    path,
                    Location::Line(1),
                    ReadErrorKind::Syntax(
                        "cannot find the beam count of the first .dat shot (no regular angle sequence); give it explicitly"
                            .into(),
                    ),
                )
            })?,
        };
        if beams > crate::MAX_BEAMS {
            return Err(ReadError::new(
                path,
                Location::File,
                ReadErrorKind::TooManyBeams {
                    declared: beams as u64,
                    limit: crate::MAX_BEAMS,
                },
            ));
        }
        let inner =
            DatShotReader::new(open_text(path)?, beams).map_err(|e| convert_error(path, e))?;
        Ok(DatReader {
            path: path.to_path_buf(),
            inner,
            options,
            index: 0,
        })
    }

    /// Beams per shot (given or detected).
    pub fn beams_per_shot(&self) -> usize {
        self.inner.beams_per_shot()
    }

    fn convert(&mut self, shot: DatShot) -> Result<LogScan, ReadError> {
        let g = ScanGeometry {
            angle_min: 0.0,
            angle_increment: 1.0,
            range_min: self.options.range_min,
            range_max: self
                .options
                .range_max
                .or(self.inner.no_return_range())
                .unwrap_or(DatOptions::DEFAULT_RANGE_MAX),
        };
        let scan = Scan::from_polar(g, shot.angles, shot.ranges).map_err(|e| {
            ReadError::new(&self.path, Location::Message(self.index as u64), e.into())
        })?;
        let mut s = LogScan::new(self.index, scan);
        s.pose = Some(shot.pose);
        self.index += 1;
        Ok(s)
    }
}

fn convert_error(path: &Path, e: DatError) -> ReadError {
    let (at, kind) = match e {
        DatError::Io(e) => (Location::File, ReadErrorKind::Io(e)),
        DatError::NotANumber { line, token } => (
            Location::Line(line as u64),
            ReadErrorKind::Syntax(format!("{token:?} is not a number")),
        ),
        DatError::InvalidValue {
            line,
            token,
            reason,
        } => (
            Location::Line(line as u64),
            ReadErrorKind::Syntax(format!("invalid value {token:?} ({reason})")),
        ),
        DatError::Truncated {
            line,
            expected,
            got,
        } => (
            Location::Line(line as u64),
            ReadErrorKind::Syntax(format!(
                "the file ends in the middle of a shot ({got} of {expected} numbers)"
            )),
        ),
        other => (Location::File, ReadErrorKind::Syntax(other.to_string())),
    };
    ReadError::new(path, at, kind)
}

impl Iterator for DatReader {
    type Item = Result<LogScan, ReadError>;
    fn next(&mut self) -> Option<Self::Item> {
        match self.inner.next()? {
            Ok(shot) => Some(self.convert(shot)),
            Err(e) => Some(Err(convert_error(&self.path, e))),
        }
    }
}

/// Writes one record as a `.dat` shot (pose or the origin; invalid readings as the
/// scan's `range_max` when finite, else 0, both "no return" to a reader; angles with
/// 6 decimals of a degree, lengths with 0.1 mm).
pub(crate) fn write_dat_record<W: std::io::Write>(out: &mut W, s: &LogScan) -> std::io::Result<()> {
    let g = s.scan.geometry();
    let no_return = if g.range_max.is_finite() {
        g.range_max
    } else {
        0.0
    };
    let ranges: Vec<f64> = (0..s.scan.len())
        .map(|i| {
            if s.scan.is_valid(i) {
                s.scan.range(i)
            } else {
                no_return
            }
        })
        .collect();
    let pose = s.pose.unwrap_or_default();
    if !pose.is_finite() {
        // A .dat shot has no way to say "unknown"; writing a number would invent one.
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!(
                "scan {}: its pose is not finite, which a .dat shot cannot hold",
                s.index
            ),
        ));
    }
    write_dat_shot(
        out,
        &pose,
        s.scan.angles(),
        &ranges,
        &DatFormat {
            length_decimals: 1,
            // Enough for any beam step to survive (CSM's 0.3516°, thesis 0.5°).
            angle_decimals: 6,
            pairs_per_line: 5,
        },
    )
    .map_err(|e| match e {
        DatError::Io(e) => e,
        other => std::io::Error::other(other.to_string()),
    })
}
