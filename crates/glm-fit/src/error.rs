//! Error types of glm-fit: one small enum per concern.
use thiserror::Error;

/// Why a geometric construction failed.
///
/// ```
/// use glm_fit::{GeometryError, Line, Point2};
/// let p = Point2::new(1.0, 1.0);
/// assert_eq!(Line::through_points(p, p), Err(GeometryError::CoincidentPoints));
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// A coordinate or parameter was NaN or infinite.
    #[error("non-finite value in {what}")]
    NonFinite {
        /// Which input was not finite.
        what: &'static str,
    },
    /// Two points that should define a line coincide.
    #[error("the two points coincide: no line passes through them uniquely")]
    CoincidentPoints,
    /// Two lines are parallel, so they have no single intersection.
    #[error("the lines are parallel")]
    Parallel,
}

/// Why a line could not be fitted.
///
/// ```
/// use glm_fit::{FitError, LineEstimator, Point2, Tls};
/// let err = Tls.fit(&[Point2::new(0.0, 0.0)], None, &mut glm_fit::rng_from_seed(0));
/// assert_eq!(err, Err(FitError::TooFewPoints { needed: 2, got: 1 }));
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FitError {
    /// Fewer usable points than the estimator needs.
    #[error("too few points: need at least {needed}, got {got}")]
    TooFewPoints {
        /// Minimum number of points the estimator needs.
        needed: usize,
        /// Number of usable points given.
        got: usize,
    },
    /// A point had a NaN or infinite coordinate.
    #[error("point {index} has a non-finite coordinate")]
    NonFinitePoint {
        /// Index of the offending point.
        index: usize,
    },
    /// A weight was negative, NaN or infinite.
    #[error("weight {index} is negative or not finite")]
    InvalidWeight {
        /// Index of the offending weight.
        index: usize,
    },
    /// The weight slice does not have one weight per point.
    #[error("{weights} weights given for {points} points")]
    WeightCountMismatch {
        /// Number of points.
        points: usize,
        /// Number of weights.
        weights: usize,
    },
    /// The points do not determine a line (all coincident, or all weight zero).
    #[error("degenerate input: {0}")]
    Degenerate(&'static str),
    /// `y = m x + b` cannot represent a (near-)vertical line.
    #[error("the points are (near-)vertical: y = m x + b is undefined (use TLS)")]
    VerticalLine,
    /// An option is out of its valid range.
    #[error("invalid option {name}: {reason}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// No hypothesis reached the estimator's acceptance criterion.
    #[error("no acceptable line found: {0}")]
    NoConsensus(&'static str),
}

/// The option check shared by every estimator: `value` must be finite and > 0,
/// otherwise [`FitError::InvalidOption`] names the option.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<(), FitError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(FitError::InvalidOption {
            name,
            reason: "must be finite and > 0",
        })
    }
}
