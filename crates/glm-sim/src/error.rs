//! Error types of glm-sim: one small enum per concern.
use thiserror::Error;

/// Why a world could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WorldError {
    /// The world has no walls.
    #[error("the world has no walls")]
    Empty,
    /// A wall endpoint is NaN or infinite.
    #[error("wall {label}: non-finite coordinate")]
    NonFinite {
        /// Label of the offending wall.
        label: u32,
    },
    /// A wall's two endpoints coincide.
    #[error("wall {label}: zero length (both endpoints coincide)")]
    ZeroLength {
        /// Label of the offending wall.
        label: u32,
    },
    /// Two walls share a label.
    #[error("duplicate wall label {label}")]
    DuplicateLabel {
        /// The repeated label.
        label: u32,
    },
    /// The JSON text is malformed or does not have the world shape.
    #[error("bad world JSON: {0}")]
    Json(String),
}

/// Why a laser configuration is invalid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LaserError {
    /// A field is NaN, infinite or outside its valid range.
    #[error("invalid laser field {field}: {reason}")]
    Invalid {
        /// The field name (as in the laser JSON).
        field: &'static str,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The JSON text is malformed or does not have the laser shape.
    #[error("bad laser JSON: {0}")]
    Json(String),
}

/// Why a trajectory is invalid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrajectoryError {
    /// A field is NaN, infinite or outside its valid range.
    #[error("invalid trajectory field {field}: {reason}")]
    Invalid {
        /// The field name (as in the trajectory JSON).
        field: &'static str,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The file gives both or neither of `path` and `macro`.
    #[error("a trajectory needs exactly one of \"path\" and \"macro\"")]
    PlanChoice,
    /// The JSON text is malformed or does not have the trajectory shape (this includes
    /// unknown actions).
    #[error("bad trajectory JSON: {0}")]
    Json(String),
}

/// Why a `.dat` file could not be read or written.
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
    /// The scans to write do not have one angle per range.
    #[error("shot {shot}: {angles} angles for {ranges} ranges")]
    LengthMismatch {
        /// Index of the shot.
        shot: usize,
        /// Number of angles.
        angles: usize,
        /// Number of ranges.
        ranges: usize,
    },
}

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// The world is invalid.
    #[error(transparent)]
    World(#[from] WorldError),
    /// The laser is invalid.
    #[error(transparent)]
    Laser(#[from] LaserError),
    /// The trajectory is invalid.
    #[error(transparent)]
    Trajectory(#[from] TrajectoryError),
}
