//! Error types of glm-eval.
use thiserror::Error;

/// Why a benchmark dataset or run could not be set up.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EvalError {
    /// A scan's per-beam truth does not have one entry per reading.
    #[error("scan {scan}: {truth} truth entries for {readings} readings")]
    TruthLength {
        /// Index of the scan.
        scan: usize,
        /// Number of per-beam truth entries.
        truth: usize,
        /// Number of readings of the scan.
        readings: usize,
    },
    /// The dataset has a different number of scans and truths.
    #[error("{scans} scans but {truths} truths")]
    ScanCount {
        /// Number of scans.
        scans: usize,
        /// Number of per-scan truths.
        truths: usize,
    },
    /// A wall is degenerate (zero length or non-finite).
    #[error("wall {label}: degenerate segment")]
    BadWall {
        /// Label of the wall.
        label: u32,
    },
    /// A scoring threshold is NaN or negative.
    #[error("invalid option {field}: {reason}")]
    BadOption {
        /// Name of the option field.
        field: &'static str,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The results could not be (de)serialised.
    #[error("results JSON: {0}")]
    Json(String),
    /// A file could not be written (the message names the file).
    #[error("writing {path}: {reason}")]
    Write {
        /// The file (or directory) being written.
        path: std::path::PathBuf,
        /// What the operating system said.
        reason: String,
    },
    /// A scan could not be built (its geometry or readings are invalid).
    #[error(transparent)]
    Scan(#[from] glm_extract::ScanError),
    /// The options of a glm-slam matcher or mapper are invalid.
    #[error(transparent)]
    SlamOptions(#[from] glm_slam::OptionsError),
    /// The matcher name is not registered in glm-slam.
    #[error(transparent)]
    UnknownMatcher(#[from] glm_slam::UnknownMatcher),
    /// The pose graph could not be optimised.
    #[error(transparent)]
    Graph(#[from] glm_slam::GraphError),
}
