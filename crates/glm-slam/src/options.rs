//! Validation of the options structs of the matchers and the mapper (SPEC §5): each
//! `validate()` returns an [`OptionsError`] naming the field (`local.gate`,
//! `keyframe.normal_max_distance`, …).
use glm_fit::{LineSimilarity, RobustLoss};
use thiserror::Error;

/// An option value out of its range.
///
/// ```
/// let e = glm_slam::IcpOptions { trim: 0.0, ..Default::default() }.validate().unwrap_err();
/// assert_eq!(e.field, "trim");
/// assert!(e.to_string().contains("trim"));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("invalid option {field}: {reason}")]
pub struct OptionsError {
    /// The field, with the path of the sub-struct it sits in (`local.gate`).
    pub field: String,
    /// What is wrong with it.
    pub reason: &'static str,
}

impl OptionsError {
    pub(crate) fn new(field: &str, reason: &'static str) -> OptionsError {
        OptionsError {
            field: field.to_string(),
            reason,
        }
    }

    /// The same error for a field of the sub-struct `parent`.
    pub(crate) fn within(mut self, parent: &str) -> OptionsError {
        self.field = format!("{parent}.{}", self.field);
        self
    }
}

/// Finite and > 0.
pub(crate) fn positive(field: &str, v: f64) -> Result<(), OptionsError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(OptionsError::new(field, "must be finite and positive"))
    }
}

/// Finite and ≥ 0.
pub(crate) fn non_negative(field: &str, v: f64) -> Result<(), OptionsError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(OptionsError::new(field, "must be finite and non-negative"))
    }
}

/// In [0, 1].
pub(crate) fn unit(field: &str, v: f64) -> Result<(), OptionsError> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(OptionsError::new(field, "must lie in [0, 1]"))
    }
}

/// In (0, 1].
pub(crate) fn fraction(field: &str, v: f64) -> Result<(), OptionsError> {
    if v > 0.0 && v <= 1.0 {
        Ok(())
    } else {
        Err(OptionsError::new(field, "must lie in (0, 1]"))
    }
}

/// At least `min`.
pub(crate) fn at_least(field: &str, v: usize, min: usize) -> Result<(), OptionsError> {
    if v >= min {
        Ok(())
    } else {
        Err(OptionsError::new(
            field,
            "is below its minimum (see its docs)",
        ))
    }
}

/// The tuning constant of a robust loss is finite and positive.
pub(crate) fn loss(field: &str, l: &RobustLoss) -> Result<(), OptionsError> {
    match l {
        RobustLoss::LeastSquares => Ok(()),
        RobustLoss::Huber { k } | RobustLoss::Tukey { k } | RobustLoss::Cauchy { k } => {
            positive(field, *k).map_err(|_| {
                OptionsError::new(field, "tuning constant k must be finite and positive")
            })
        }
    }
}

/// The similarity's scales are finite and positive and its threshold in [0, 1].
pub(crate) fn similarity(field: &str, s: &LineSimilarity) -> Result<(), OptionsError> {
    positive("c_alpha", s.c_alpha)
        .and_then(|_| positive("c_r", s.c_r))
        .and_then(|_| unit("min_similarity", s.min_similarity))
        .map_err(|e| e.within(field))
}
