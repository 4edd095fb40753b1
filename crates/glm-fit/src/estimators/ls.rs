//! Ordinary least squares `y = m x + b` with vertical errors (SPEC §1.1, thesis §2.3.1).
//!
//! Minimises Σ a_i (y_i − m x_i − b)²: `m = S_xy / S_xx`, `b = ȳ − m x̄`. The model
//! cannot represent vertical lines, so (near-)vertical data is an error
//! ([`FitError::VerticalLine`]), never a NaN.
use crate::estimators::tls::validate_positive;
use crate::{FitError, GlmRng, Line, LineEstimator, LineFit, Matrix2, Point2, ResidualStats};

/// Ordinary least squares regression of y on x (vertical errors).
///
/// Uses the weights given to [`LineEstimator::fit`] (weighted regression; all 1 when
/// `None`). Fails with [`FitError::VerticalLine`] when the weighted spread in x is
/// below `vertical_tolerance` times the spread in y (then the slope is meaningless).
///
/// ```
/// use glm_fit::{FitError, LineEstimator, Ls, Point2};
/// let mut rng = glm_fit::rng_from_seed(0);
/// let pts = [Point2::new(0.0, 1.0), Point2::new(1.0, 2.0), Point2::new(2.0, 3.0)];
/// let fit = Ls::default().fit(&pts, None, &mut rng).unwrap();
/// // y = x + 1  ⇔  normal (−1, 1)/√2, r = 1/√2.
/// assert!((fit.line.alpha() - 3.0 * std::f64::consts::FRAC_PI_4).abs() < 1e-12);
/// assert!((fit.line.r() - 0.5f64.sqrt()).abs() < 1e-12);
/// let vertical = [Point2::new(1.0, 0.0), Point2::new(1.0, 1.0)];
/// assert_eq!(Ls::default().fit(&vertical, None, &mut rng), Err(FitError::VerticalLine));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ls {
    /// Relative tolerance: the data counts as vertical when `S_xx ≤ vertical_tolerance
    /// · S_yy` (dimensionless). Default 1e-12.
    pub vertical_tolerance: f64,
}

impl Default for Ls {
    fn default() -> Self {
        Ls {
            vertical_tolerance: 1e-12,
        }
    }
}

impl Ls {
    /// Ls with `vertical_tolerance`, validated ([`Ls::validate`]).
    ///
    /// ```
    /// use glm_fit::Ls;
    /// assert_eq!(Ls::new(1e-9).unwrap().vertical_tolerance, 1e-9);
    /// assert!(Ls::new(f64::NAN).is_err());
    /// ```
    pub fn new(vertical_tolerance: f64) -> Result<Ls, FitError> {
        let ls = Ls { vertical_tolerance };
        ls.validate()?;
        Ok(ls)
    }

    /// Checks the option; the error names the field.
    ///
    /// ```
    /// use glm_fit::Ls;
    /// assert!(Ls::default().validate().is_ok());
    /// assert!(Ls { vertical_tolerance: -1.0 }.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), FitError> {
        if self.vertical_tolerance.is_finite() && self.vertical_tolerance >= 0.0 {
            Ok(())
        } else {
            Err(FitError::InvalidOption {
                name: "vertical_tolerance",
                reason: "must be finite and ≥ 0",
            })
        }
    }
}

impl LineEstimator for Ls {
    fn fit(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        _rng: &mut GlmRng,
    ) -> Result<LineFit, FitError> {
        self.validate()?;
        validate_positive(points, weights)?;
        let weight = |i: usize| weights.map_or(1.0, |w| w[i]);
        // Two passes: weighted means, then central moments.
        let (mut sw, mut sx, mut sy, mut sw2) = (0.0, 0.0, 0.0, 0.0);
        for (i, p) in points.iter().enumerate() {
            let a = weight(i);
            sw += a;
            sw2 += a * a;
            sx += a * p.x;
            sy += a * p.y;
        }
        let (mx, my) = (sx / sw, sy / sw);
        let (mut sxx, mut syy, mut sxy, mut s2xx, mut s2x) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (i, p) in points.iter().enumerate() {
            let a = weight(i);
            let (u, v) = (p.x - mx, p.y - my);
            sxx += a * u * u;
            syy += a * v * v;
            sxy += a * u * v;
            s2xx += a * a * u * u;
            s2x += a * a * u;
        }
        if !(sxx + syy).is_finite() {
            return Err(FitError::Degenerate("non-finite moments"));
        }
        if sxx + syy <= 1e-24 * sw {
            return Err(FitError::Degenerate("all weighted points coincide"));
        }
        if sxx <= self.vertical_tolerance * syy {
            return Err(FitError::VerticalLine);
        }
        let m = sxy / sxx;
        let b = my - m * mx;
        if !(m.is_finite() && b.is_finite()) {
            return Err(FitError::VerticalLine);
        }
        // −m x + y = b  ⇔  normal (−m, 1)/√(1+m²), r = b/√(1+m²).
        let h = (1.0 + m * m).sqrt();
        let raw_alpha = 1.0f64.atan2(-m);
        let line = Line::new(raw_alpha, b / h);
        // First-order covariance under isotropic unit noise: the vertical error of a
        // point has variance 1 + m²; propagate (m, b) → (α, r).
        let sv2 = 1.0 + m * m;
        let var_m = sv2 * s2xx / (sxx * sxx);
        let var_ybar = sv2 * sw2 / (sw * sw);
        let cov_m_ybar = sv2 * s2x / (sxx * sw);
        let var_b = var_ybar + mx * mx * var_m - 2.0 * mx * cov_m_ybar;
        let cov_mb = cov_m_ybar - mx * var_m;
        // α = atan2(1, −m): dα/dm = 1/(1+m²); r = b/h: dr/dm = −b m / h³, dr/db = 1/h.
        // Normalisation flipped r's sign when b < 0.
        let sign = if b < 0.0 { -1.0 } else { 1.0 };
        let j = nalgebra::Matrix2::new(1.0 / sv2, 0.0, sign * (-b * m / (h * h * h)), sign / h);
        let c = Matrix2::new(var_m, cov_mb, cov_mb, var_b);
        let covariance_unit = j * c * j.transpose();
        Ok(LineFit {
            line,
            covariance_unit,
            residuals: ResidualStats::of(
                &line,
                points,
                (0..points.len()).filter(|&i| weight(i) > 0.0),
            ),
            inliers: None,
            iterations: 1,
            converged: true,
        })
    }
}
