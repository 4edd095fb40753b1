//! Total least squares and weighted total least squares (SPEC §1.1, thesis §2.3.2–2.3.3,
//! app. A): minimise Σ a_i (x_i cos α + y_i sin α − r)², closed form with atan2.
use crate::{FitError, GlmRng, LineEstimator, LineFit, Moments, Point2, ResidualStats};

/// Checks points (finite) and weights (one per point, finite, ≥ 0).
pub(crate) fn validate(points: &[Point2], weights: Option<&[f64]>) -> Result<(), FitError> {
    if let Some(i) = points
        .iter()
        .position(|p| !(p.x.is_finite() && p.y.is_finite()))
    {
        return Err(FitError::NonFinitePoint { index: i });
    }
    if let Some(w) = weights {
        if w.len() != points.len() {
            return Err(FitError::WeightCountMismatch {
                points: points.len(),
                weights: w.len(),
            });
        }
        if let Some(i) = w.iter().position(|a| !(a.is_finite() && *a >= 0.0)) {
            return Err(FitError::InvalidWeight { index: i });
        }
    }
    Ok(())
}

/// Weighted total least squares of `points` with optional weights `a_i ≥ 0`
/// (all 1 when `None`). Two passes: the weighted mean first, then the moments about
/// it, so that far-away lines keep full precision.
///
/// ```
/// use glm_fit::{fit_wtls, Point2};
/// let pts = [Point2::new(0.0, 1.0), Point2::new(1.0, 1.0), Point2::new(2.0, 1.0), Point2::new(1.0, 9.0)];
/// let fit = fit_wtls(&pts, Some(&[1.0, 1.0, 1.0, 0.0])).unwrap(); // the outlier has weight 0
/// assert!((fit.line.r() - 1.0).abs() < 1e-12);
/// ```
pub fn fit_wtls(points: &[Point2], weights: Option<&[f64]>) -> Result<LineFit, FitError> {
    validate(points, weights)?;
    let weight = |i: usize| weights.map_or(1.0, |w| w[i]);
    let used = (0..points.len()).filter(|&i| weight(i) > 0.0).count();
    if used < 2 {
        return Err(if points.len() >= 2 && used == 0 {
            FitError::Degenerate("all weights are zero")
        } else {
            FitError::TooFewPoints {
                needed: 2,
                got: used,
            }
        });
    }
    let (mut sw, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for (i, p) in points.iter().enumerate() {
        let a = weight(i);
        sw += a;
        sx += a * p.x;
        sy += a * p.y;
    }
    let mut m = Moments::with_shift(sx / sw, sy / sw);
    for (i, p) in points.iter().enumerate() {
        let a = weight(i);
        if a > 0.0 {
            m.add(p.x, p.y, a);
        }
    }
    let line = m.line()?;
    Ok(LineFit {
        line,
        covariance_unit: m.covariance_unit(&line),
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

/// Total least squares (orthogonal regression): WTLS with every a_i = 1.
/// Any weights passed to [`LineEstimator::fit`] are ignored.
///
/// ```
/// use glm_fit::{LineEstimator, Point2, Tls};
/// let pts = [Point2::new(2.0, -1.0), Point2::new(2.0, 0.0), Point2::new(2.0, 3.0)];
/// let fit = Tls.fit(&pts, None, &mut glm_fit::rng_from_seed(0)).unwrap();
/// assert!(fit.line.alpha().abs() < 1e-12 && (fit.line.r() - 2.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tls;

impl LineEstimator for Tls {
    fn fit(
        &self,
        points: &[Point2],
        _weights: Option<&[f64]>,
        _rng: &mut GlmRng,
    ) -> Result<LineFit, FitError> {
        fit_wtls(points, None)
    }
}

/// Weighted total least squares (thesis app. A): uses the weights given to
/// [`LineEstimator::fit`] (all 1 when `None`).
///
/// ```
/// use glm_fit::{LineEstimator, Point2, Wtls};
/// let pts = [Point2::new(0.0, 0.0), Point2::new(1.0, 1.0), Point2::new(5.0, 0.0)];
/// let fit = Wtls.fit(&pts, Some(&[1.0, 1.0, 0.0]), &mut glm_fit::rng_from_seed(0)).unwrap();
/// assert!((fit.line.alpha() - 3.0 * std::f64::consts::FRAC_PI_4).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Wtls;

impl LineEstimator for Wtls {
    fn fit(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        _rng: &mut GlmRng,
    ) -> Result<LineFit, FitError> {
        fit_wtls(points, weights)
    }
}
