//! Errors of the scan matchers and the mapper.
use thiserror::Error;

/// Why an alignment could not be computed.
///
/// ```
/// let e = glm_slam::MatchError::TooFewPoints { which: "reference", got: 1, needed: 3 };
/// assert!(e.to_string().contains("reference"));
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MatchError {
    /// One of the two scans has too few valid points.
    #[error("{which} scan has {got} valid points, at least {needed} needed")]
    TooFewPoints {
        /// `"reference"` or `"current"`.
        which: &'static str,
        /// Valid points found.
        got: usize,
        /// Minimum required.
        needed: usize,
    },
    /// Too few point pairs passed the distance gate (the initial guess is too far off
    /// or the scans do not overlap).
    #[error("{got} correspondences passed the gate, at least {needed} needed")]
    TooFewCorrespondences {
        /// Correspondences found.
        got: usize,
        /// Minimum required.
        needed: usize,
    },
    /// The matcher needs the reference's line map, and it has no line.
    #[error("the reference keyframe has no lines")]
    NoLines,
    /// The initial guess is not finite.
    #[error("the initial pose is not finite")]
    NonFiniteInitialGuess,
    /// No pose of the correlative search window scores at least the minimum.
    #[error("no pose in the search window scores at least {min_score}")]
    NoMatch {
        /// The minimum score (mean likelihood-field value, in [0, 1]).
        min_score: f64,
    },
    /// The linear system of an iteration is singular or the estimate left the finite
    /// numbers.
    #[error("the estimate diverged (singular or non-finite system)")]
    Diverged,
}
