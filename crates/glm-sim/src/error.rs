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

/// Why a `truth.json` could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TruthError {
    /// The JSON text is malformed or does not have the truth shape.
    #[error("bad truth JSON: {0}")]
    Json(String),
    /// Its laser is invalid.
    #[error(transparent)]
    Laser(#[from] LaserError),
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
    /// The run would hold more readings than [`crate::MAX_READINGS`].
    #[error(
        "the run fires {scans} scans of {beams} beams = {readings} readings, more than the limit of {limit} a run holds in memory (use a larger step, fewer fire actions or a coarser laser resolution)",
        readings = *scans as u128 * *beams as u128
    )]
    TooLarge {
        /// Scans the trajectory fires.
        scans: usize,
        /// Beams per scan.
        beams: usize,
        /// [`crate::MAX_READINGS`].
        limit: usize,
    },
}
