//! Total least squares and weighted total least squares (SPEC §1.1, thesis §2.3.2–2.3.3,
//! app. A): minimise Σ a_i (x_i cos α + y_i sin α − r)², closed form with atan2.
use crate::{FitError, GlmRng, LineEstimator, LineFit, Moments, Point2, PointSet, ResidualStats};

/// Checks points (finite) and weights (one per point, finite, ≥ 0).
pub(crate) fn validate<P: PointSet + ?Sized>(
    points: &P,
    weights: Option<&[f64]>,
) -> Result<(), FitError> {
    if let Some(i) = (0..points.len()).position(|j| {
        let (x, y) = points.xy(j);
        !(x.is_finite() && y.is_finite())
    }) {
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

/// Number of points of positive weight among `n` (all `n` when unweighted).
pub(crate) fn positive_count(n: usize, weights: Option<&[f64]>) -> usize {
    weights.map_or(n, |w| w.iter().filter(|a| **a > 0.0).count())
}

/// Fails unless `used` of the `n` points have positive weight, `used ≥ 2`: all
/// weights zero is degenerate, anything else is too few points.
pub(crate) fn require_two(n: usize, used: usize) -> Result<(), FitError> {
    if used >= 2 {
        return Ok(());
    }
    Err(if n >= 2 && used == 0 {
        FitError::Degenerate("all weights are zero")
    } else {
        FitError::TooFewPoints {
            needed: 2,
            got: used,
        }
    })
}

/// Validates points and weights and returns the number of points of positive
/// weight (at least two).
pub(crate) fn validate_positive<P: PointSet + ?Sized>(
    points: &P,
    weights: Option<&[f64]>,
) -> Result<usize, FitError> {
    validate(points, weights)?;
    let used = positive_count(points.len(), weights);
    require_two(points.len(), used)?;
    Ok(used)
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
    match weights {
        None => wtls_core::<false, _>(points, |_| 1.0, None),
        Some(w) => {
            if w.len() != points.len() {
                return Err(FitError::WeightCountMismatch {
                    points: points.len(),
                    weights: w.len(),
                });
            }
            // Re-slicing to the points' length lets the compiler drop the bounds checks.
            let w = &w[..points.len()];
            wtls_core::<true, _>(points, |i| w[i], Some(w))
        }
    }
}

/// Calls `f(i, i mod L)` for i in 0..n (the tail with lane 0), unrolled by `L` so
/// that the lane is a constant in each call and `L` accumulators per sum can live in
/// registers (the loops are then not bound by floating-point add latency).
#[inline(always)]
pub(crate) fn unrolled<const L: usize>(n: usize, mut f: impl FnMut(usize, usize)) {
    let full = n - n % L;
    let mut i = 0;
    while i < full {
        for k in 0..L {
            f(i + k, k);
        }
        i += L;
    }
    while i < n {
        f(i, 0);
        i += 1;
    }
}

/// Accumulator lanes of the moment passes (5–6 sums each).
pub(crate) const MOMENT_LANES: usize = 2;

/// The unrolled WTLS passes (4 independent accumulators per sum, so that the loops
/// are not bound by floating-point add latency).
#[inline(always)]
fn wtls_core<const W: bool, F: Fn(usize) -> f64>(
    points: &[Point2],
    a: F,
    weights: Option<&[f64]>,
) -> Result<LineFit, FitError> {
    let n = points.len();
    // Pass 1: Σa, Σa x, Σa y, Σa², positive-weight count. Any NaN/∞ coordinate or
    // weight makes a sum non-finite; then `validate` names the culprit.
    let (mut sw, mut sx, mut sy, mut sw2) = ([0.0f64; 4], [0.0f64; 4], [0.0f64; 4], [0.0f64; 4]);
    let mut used = 0usize;
    let mut negative = false;
    unrolled::<4>(n, |i, k| {
        let ai = a(i);
        let p = &points[i];
        sw[k] += ai;
        sx[k] += ai * p.x;
        sy[k] += ai * p.y;
        sw2[k] += ai * ai;
        used += (ai > 0.0) as usize;
        negative |= ai < 0.0;
    });
    let sum4 = |v: [f64; 4]| (v[0] + v[1]) + (v[2] + v[3]);
    let (sw, sx, sy, sw2) = (sum4(sw), sum4(sx), sum4(sy), sum4(sw2));
    // A NaN or ∞ coordinate makes Σa x or Σa y non-finite (0 · ∞ is NaN too, so
    // points of weight 0 are caught as well); then `validate` names the culprit.
    if negative || !(sw.is_finite() && sx.is_finite() && sy.is_finite() && sw2.is_finite()) {
        validate(points, weights)?;
        return Err(FitError::Degenerate("non-finite moments"));
    }
    require_two(n, used)?;
    let (mx, my) = (sx / sw, sy / sw);
    // Pass 2: moments about the weighted mean.
    let mut m1 = [[0.0f64; 4]; 5]; // Σa·[u, v, u², v², uv]
    unrolled::<MOMENT_LANES>(n, |i, k| {
        let ai = a(i);
        let p = &points[i];
        let (u, v) = (p.x - mx, p.y - my);
        let terms = [u, v, u * u, v * v, u * v];
        for t in 0..5 {
            m1[t][k] += ai * terms[t];
        }
    });
    let mut w = [sw, 0.0, 0.0, 0.0, 0.0, 0.0];
    for t in 0..5 {
        w[t + 1] = sum4(m1[t]);
    }
    // The a² sums are only needed for the covariance: with unit weights they equal the
    // a sums; otherwise pass 3 accumulates them along the fitted line.
    let m = Moments::from_sums((mx, my), used, w, w);
    let line = m.line()?;
    // Pass 3: residual statistics over the points of positive weight (and, weighted,
    // Σa² τ and Σa² τ² with τ the coordinate along the line about the mean).
    let (sn, cs) = line.alpha().sin_cos();
    let r = line.r();
    let (mut sq, mut sa, mut mx_abs) = ([0.0f64; 4], [0.0f64; 4], [0.0f64; 4]);
    let (mut s2t, mut s2tt) = ([0.0f64; 4], [0.0f64; 4]);
    let mut body = |i: usize, k: usize| {
        let p = &points[i];
        let e = (p.x * cs + p.y * sn - r).abs();
        let ai = a(i);
        let on = if !W || ai > 0.0 { 1.0 } else { 0.0 };
        sq[k] += on * e * e;
        sa[k] += on * e;
        mx_abs[k] = mx_abs[k].max(on * e);
        if W {
            let tau = -sn * (p.x - mx) + cs * (p.y - my);
            let a2 = ai * ai;
            s2t[k] += a2 * tau;
            s2tt[k] += a2 * tau * tau;
        }
    };
    if W {
        unrolled::<MOMENT_LANES>(n, &mut body);
    } else {
        unrolled::<4>(n, &mut body);
    }
    let covariance_unit = if W {
        m.covariance_along(sn, cs, [sw2, sum4(s2t), sum4(s2tt)])
    } else {
        m.covariance_unit(&line)
    };
    let count = used as f64;
    let residuals = ResidualStats {
        count: used,
        rms: (sum4(sq) / count).sqrt(),
        mean_abs: sum4(sa) / count,
        max_abs: mx_abs[0].max(mx_abs[1]).max(mx_abs[2].max(mx_abs[3])),
    };
    Ok(LineFit {
        line,
        covariance_unit,
        residuals,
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

impl Tls {
    /// TLS. It has no option, so it cannot be invalid: the constructor cannot fail.
    ///
    /// ```
    /// assert_eq!(glm_fit::Tls::new(), glm_fit::Tls);
    /// ```
    pub const fn new() -> Tls {
        Tls
    }
}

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

impl Wtls {
    /// WTLS. It has no option (the weights come with the points), so the constructor
    /// cannot fail.
    ///
    /// ```
    /// assert_eq!(glm_fit::Wtls::new(), glm_fit::Wtls);
    /// ```
    pub const fn new() -> Wtls {
        Wtls
    }
}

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
