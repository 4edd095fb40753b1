//! Error types of glm-io: one for reading logs, one for writing files.
//!
//! Every read error names the file and where in it the problem is (a line, a byte
//! offset, a message number), so that a command-line tool can print it on one line.
use std::fmt;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Where in a file a read error happened.
///
/// ```
/// use glm_io::Location;
/// assert_eq!(Location::Line(12).to_string(), "line 12");
/// assert_eq!(Location::Byte(4096).to_string(), "byte 4096");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// The file as a whole (opening it, detecting its format).
    File,
    /// A 1-based line number of a text file (after decompression).
    Line(u64),
    /// A byte offset from the start of the (decompressed) file.
    Byte(u64),
    /// A 0-based message number within a topic of a bag or MCAP file.
    Message(u64),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::File => write!(f, "file"),
            Location::Line(n) => write!(f, "line {n}"),
            Location::Byte(n) => write!(f, "byte {n}"),
            Location::Message(n) => write!(f, "message {n}"),
        }
    }
}

/// What went wrong while reading a log.
///
/// ```
/// let k = glm_io::ReadErrorKind::BeamCount { declared: 361, found: 360 };
/// assert_eq!(k.to_string(), "declares 361 beams but has data for 360");
/// ```
#[derive(Debug, Error)]
pub enum ReadErrorKind {
    /// The operating system could not open or read the file (this includes corrupt or
    /// truncated gzip streams).
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The content could not be recognised as any supported format.
    #[error("unrecognised format: {0}")]
    UnknownFormat(String),
    /// The file holds no scan at all.
    #[error("no scans in file")]
    Empty,
    /// A record is malformed (bad number, missing field, wrong shape).
    #[error("{0}")]
    Syntax(String),
    /// A record declares a number of beams that its data does not have.
    #[error("declares {declared} beams but has data for {found}")]
    BeamCount {
        /// Beams announced by the record.
        declared: usize,
        /// Beams actually present.
        found: usize,
    },
    /// A record declares more beams than any laser has.
    #[error("declares {declared} beams, more than the limit of {limit}")]
    TooManyBeams {
        /// Beams announced by the record.
        declared: u64,
        /// [`crate::MAX_BEAMS`].
        limit: usize,
    },
    /// The scan geometry is invalid (non-finite angles, bad range limits…).
    #[error("invalid scan: {0}")]
    Scan(#[from] glm_extract::ScanError),
    /// A CDR payload is malformed.
    #[error("bad CDR payload: {0}")]
    Cdr(String),
    /// The SQLite database of a ROS 2 bag could not be read.
    #[error("sqlite: {0}")]
    Sqlite(String),
    /// The MCAP container could not be read.
    #[error("mcap: {0}")]
    Mcap(String),
    /// A reader option is invalid.
    #[error(transparent)]
    InvalidOption(#[from] OptionError),
    /// The requested topic is not in the bag or MCAP file.
    #[error("no LaserScan topic {wanted}; LaserScan topics present: [{available}]")]
    MissingTopic {
        /// The topic asked for (or "any").
        wanted: String,
        /// Comma-separated LaserScan topics found.
        available: String,
    },
}

/// A read error: which file, where in it, and what.
///
/// ```
/// use glm_io::{Location, ReadError, ReadErrorKind};
/// let e = ReadError::new("a.log", Location::Line(3), ReadErrorKind::Syntax("bad".into()));
/// assert_eq!(e.to_string(), "a.log: line 3: bad");
/// assert_eq!(e.location(), Location::Line(3));
/// ```
#[derive(Debug, Error)]
#[error("{}: {location}: {kind}", path.display())]
pub struct ReadError {
    path: PathBuf,
    location: Location,
    #[source]
    kind: ReadErrorKind,
}

impl ReadError {
    /// A read error of `path` at `location`.
    pub fn new(path: impl Into<PathBuf>, location: Location, kind: ReadErrorKind) -> ReadError {
        ReadError {
            path: path.into(),
            location,
            kind,
        }
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Where in the file.
    pub fn location(&self) -> Location {
        self.location
    }

    /// What went wrong.
    pub fn kind(&self) -> &ReadErrorKind {
        &self.kind
    }
}

/// Why a file could not be written.
///
/// ```
/// let e = glm_io::WriteError::Invalid("no scans".into());
/// assert_eq!(e.to_string(), "cannot write: no scans");
/// ```
#[derive(Debug, Error)]
pub enum WriteError {
    /// The operating system refused (directory missing, disk full, permissions…).
    #[error("{}: {source}", path.display())]
    Io {
        /// The file being written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The data cannot be represented in the target format.
    #[error("cannot write: {0}")]
    Invalid(String),
    /// A writer option is invalid.
    #[error(transparent)]
    InvalidOption(#[from] OptionError),
}

/// An invalid option: which field of which options struct, and why.
///
/// ```
/// let o = glm_io::CsvOptions { range_min: -1.0, ..Default::default() };
/// let e = o.validate().unwrap_err();
/// assert_eq!((e.field, e.to_string().as_str()), ("range_min", "invalid option range_min: must be finite and >= 0"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
#[error("invalid option {field}: {reason}")]
pub struct OptionError {
    /// The field, as named in its struct.
    pub field: &'static str,
    /// What is wrong with it.
    pub reason: &'static str,
}

/// Checks a range window: `range_min` finite and ≥ 0, `range_max` above it (may be
/// +inf, not NaN).
pub(crate) fn check_ranges(range_min: f64, range_max: f64) -> Result<(), OptionError> {
    if !(range_min.is_finite() && range_min >= 0.0) {
        return Err(OptionError {
            field: "range_min",
            reason: "must be finite and >= 0",
        });
    }
    if range_max.is_nan() || range_max <= range_min {
        return Err(OptionError {
            field: "range_max",
            reason: "must be > range_min",
        });
    }
    Ok(())
}

/// Why a `.dat` shot could not be read or written ([`crate::DatShotReader`],
/// [`crate::write_dat_shot`]). [`crate::DatReader`] reports these as [`ReadError`]s.
#[derive(Debug, Error)]
pub enum DatError {
    /// An I/O error from the underlying reader or writer.
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
    /// A token is not a number.
    #[error("line {line}: {token:?} is not a number")]
    NotANumber {
        /// 1-based line number.
        line: usize,
        /// The offending token.
        token: String,
    },
    /// A number is NaN or infinite, or a range is negative.
    #[error("line {line}: invalid value {token:?} ({reason})")]
    InvalidValue {
        /// 1-based line number.
        line: usize,
        /// The offending token.
        token: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The input ends in the middle of a shot.
    #[error("line {line}: the file ends in the middle of a shot ({got} of {expected} numbers)")]
    Truncated {
        /// 1-based number of the last line read.
        line: usize,
        /// Numbers the shot needs (3 for the pose + 2 per beam).
        expected: usize,
        /// Numbers found.
        got: usize,
    },
    /// The reader was asked for zero beams per shot.
    #[error("beams per shot must be at least 1")]
    ZeroBeams,
    /// The writer's [`crate::DatFormat`] is invalid.
    #[error(transparent)]
    Format(#[from] OptionError),
    /// The scans to write do not have one angle per range.
    #[error("{angles} angles for {ranges} ranges")]
    LengthMismatch {
        /// Number of angles.
        angles: usize,
        /// Number of ranges.
        ranges: usize,
    },
}
