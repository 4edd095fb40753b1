//! Validation of extractor options: every options struct has `validate()`, every
//! extractor a fallible constructor, and an invalid value is an [`OptionsError`]
//! naming the field (nested fields as `post.sigma`), never an empty result.
use crate::{
    ClusOptions, EmOptions, HoughOptions, IepfOptions, LtOptions, PostOptions, RansacOptions,
    RefineOptions, SldOptions, SmsmOptions,
};
use glm_fit::LineSimilarity;
use thiserror::Error;

/// Why a set of options was refused.
///
/// ```
/// use glm_extract::{OptionsError, Wsac, WsacOptions};
/// let mut o = WsacOptions::default();
/// o.common.sigma = -1.0;
/// let e = Wsac::new(o).unwrap_err();
/// assert_eq!(e.field(), "common.sigma");
/// assert!(matches!(e, OptionsError::Invalid { .. }));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum OptionsError {
    /// A parameter is outside its domain.
    #[error("invalid option {field}: {why}")]
    Invalid {
        /// The field's name, with the path of nested options (`post.sigma`).
        field: String,
        /// What it must satisfy.
        why: &'static str,
    },
}

impl OptionsError {
    /// The name of the offending field.
    ///
    /// ```
    /// let mut o = glm_extract::HoughOptions::default();
    /// o.r_resolution = 0.0;
    /// assert_eq!(o.validate().unwrap_err().field(), "r_resolution");
    /// ```
    pub fn field(&self) -> &str {
        match self {
            OptionsError::Invalid { field, .. } => field,
        }
    }

    /// The same error for a field of the nested options `prefix`.
    pub(crate) fn within(self, prefix: &str) -> OptionsError {
        match self {
            OptionsError::Invalid { field, why } => OptionsError::Invalid {
                field: format!("{prefix}.{field}"),
                why,
            },
        }
    }
}

/// `Ok` when `ok`, else the error for `field`.
pub(crate) fn check(ok: bool, field: &str, why: &'static str) -> Result<(), OptionsError> {
    if ok {
        Ok(())
    } else {
        Err(OptionsError::Invalid {
            field: field.to_string(),
            why,
        })
    }
}

/// Finite and > 0.
pub(crate) fn positive(v: f64, field: &str) -> Result<(), OptionsError> {
    check(v.is_finite() && v > 0.0, field, "finite and positive")
}

/// > 0, ∞ allowed (it disables the test).
pub(crate) fn positive_or_inf(v: f64, field: &str) -> Result<(), OptionsError> {
    check(v > 0.0, field, "positive (∞ disables)")
}

/// Finite and ≥ 0.
pub(crate) fn non_negative(v: f64, field: &str) -> Result<(), OptionsError> {
    check(v.is_finite() && v >= 0.0, field, "finite and non-negative")
}

/// The similarity measure (app. B): finite non-negative weights, a_min in [0, 1].
pub(crate) fn similarity(s: &LineSimilarity, field: &str) -> Result<(), OptionsError> {
    let ok = s.c_alpha.is_finite()
        && s.c_alpha >= 0.0
        && s.c_r.is_finite()
        && s.c_r >= 0.0
        && (0.0..=1.0).contains(&s.min_similarity);
    check(
        ok,
        field,
        "c_alpha and c_r finite and non-negative, min_similarity in [0, 1]",
    )
}

impl SldOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let o = glm_extract::SldOptions { max_gap: f64::NAN, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field(), "max_gap");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        check(self.max_gap >= 0.0, "max_gap", "non-negative (∞ allowed)")
    }
}

impl PostOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let o = glm_extract::PostOptions { sigma: 0.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field(), "sigma");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive(self.sigma, "sigma")?;
        non_negative(self.min_length, "min_length")?;
        check(
            self.max_end_residual >= 0.0,
            "max_end_residual",
            "non-negative (∞ disables)",
        )?;
        check(
            self.max_alpha_std >= 0.0,
            "max_alpha_std",
            "non-negative (∞ disables)",
        )?;
        check(
            self.max_r_std >= 0.0,
            "max_r_std",
            "non-negative (∞ disables)",
        )?;
        check(
            self.min_grazing.is_finite()
                && (0.0..std::f64::consts::FRAC_PI_2).contains(&self.min_grazing),
            "min_grazing",
            "in [0, 90°)",
        )?;
        self.sld.validate().map_err(|e| e.within("sld"))?;
        similarity(&self.seam_similarity, "seam_similarity")
    }
}

impl LtOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let o = glm_extract::LtOptions { seed_points: 1, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field(), "seed_points");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive(self.t, "t")?;
        check(self.seed_points >= 2, "seed_points", "at least 2")?;
        positive_or_inf(self.max_gap, "max_gap")?;
        self.post.validate().map_err(|e| e.within("post"))
    }
}

impl IepfOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let o = glm_extract::IepfOptions { t: f64::NAN, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field(), "t");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive(self.t, "t")?;
        positive_or_inf(self.max_gap, "max_gap")?;
        similarity(&self.similarity, "similarity")?;
        positive_or_inf(self.max_spread, "max_spread")?;
        positive_or_inf(self.max_residual, "max_residual")?;
        self.post.validate().map_err(|e| e.within("post"))
    }
}

impl SmsmOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let o = glm_extract::SmsmOptions { t_m: -1.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field(), "t_m");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        non_negative(self.t_m, "t_m")?;
        positive(self.t, "t")?;
        similarity(&self.similarity, "similarity")?;
        positive_or_inf(self.max_spread, "max_spread")?;
        positive_or_inf(self.max_residual, "max_residual")?;
        self.post.validate().map_err(|e| e.within("post"))
    }
}

impl EmOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let o = glm_extract::EmOptions { outlier_window: 0.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field(), "outlier_window");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive(self.sigma, "sigma")?;
        positive(self.outlier_window, "outlier_window")?;
        non_negative(self.tolerance, "tolerance")?;
        similarity(&self.duplicate, "duplicate")?;
        positive(self.t, "t")?;
        self.post.validate().map_err(|e| e.within("post"))
    }
}

impl ClusOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let o = glm_extract::ClusOptions { sigma: f64::INFINITY, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field(), "sigma");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        similarity(&self.similarity, "similarity")?;
        check(self.max_gap >= 0.0, "max_gap", "non-negative (∞ allowed)")?;
        positive(self.sigma, "sigma")
    }
}

impl RansacOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let o = glm_extract::RansacOptions { probability: 1.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field(), "probability");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive(self.t, "t")?;
        check(
            self.probability > 0.0 && self.probability < 1.0,
            "probability",
            "in (0, 1)",
        )?;
        check(self.max_trials >= 1, "max_trials", "at least 1")?;
        self.post.validate().map_err(|e| e.within("post"))
    }
}

impl HoughOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let o = glm_extract::HoughOptions { alpha_resolution: 0.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field(), "alpha_resolution");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        check(
            self.alpha_resolution.is_finite()
                && self.alpha_resolution > 0.0
                && self.alpha_resolution <= std::f64::consts::TAU,
            "alpha_resolution",
            "in (0, 2π]",
        )?;
        positive(self.r_resolution, "r_resolution")?;
        positive(self.t, "t")?;
        self.post.validate().map_err(|e| e.within("post"))
    }
}

impl RefineOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let o = glm_extract::RefineOptions { tolerance: -1.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field(), "tolerance");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        non_negative(self.tolerance, "tolerance")?;
        positive(self.sensor_sigma, "sensor_sigma")
    }
}
