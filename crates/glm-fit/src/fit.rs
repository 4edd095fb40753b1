//! The estimator trait, its result type, and the weighted moment accumulator that
//! every least-squares step of the workspace goes through (SPEC §1.1, app. A).
use crate::{FitError, GlmRng, Line, Matrix2, Point2};
use serde::{Deserialize, Serialize};

/// Residual statistics of a fit over the points it gave positive weight
/// (or, for consensus estimators, over its inliers).
///
/// ```
/// use glm_fit::{LineEstimator, Point2, Tls};
/// let pts = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.1), Point2::new(2.0, 0.0)];
/// let fit = Tls.fit(&pts, None, &mut glm_fit::rng_from_seed(0)).unwrap();
/// assert_eq!(fit.residuals.count, 3);
/// assert!(fit.residuals.max_abs >= fit.residuals.rms && fit.residuals.rms >= fit.residuals.mean_abs);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ResidualStats {
    /// Number of points the statistics cover.
    pub count: usize,
    /// Root mean square orthogonal residual, metres.
    pub rms: f64,
    /// Mean absolute orthogonal residual, metres.
    pub mean_abs: f64,
    /// Largest absolute orthogonal residual, metres.
    pub max_abs: f64,
}

impl ResidualStats {
    /// Statistics of the residuals of `points[i]` for the indices `which` yields.
    ///
    /// ```
    /// use glm_fit::{Line, Point2, ResidualStats};
    /// let pts = [Point2::new(1.0, 0.0), Point2::new(1.5, 1.0)];
    /// let s = ResidualStats::of(&Line::new(0.0, 1.0), &pts, 0..2);
    /// assert_eq!(s.count, 2);
    /// assert_eq!(s.max_abs, 0.5);
    /// ```
    pub fn of(line: &Line, points: &[Point2], which: impl IntoIterator<Item = usize>) -> Self {
        let mut s = ResidualStats::default();
        let mut sq = 0.0;
        let (sn, cs) = line.alpha().sin_cos();
        let r = line.r();
        for i in which {
            let p = &points[i];
            let e = (p.x * cs + p.y * sn - r).abs();
            s.count += 1;
            sq += e * e;
            s.mean_abs += e;
            s.max_abs = s.max_abs.max(e);
        }
        if s.count > 0 {
            s.rms = (sq / s.count as f64).sqrt();
            s.mean_abs /= s.count as f64;
        }
        s
    }
}

/// The result of fitting one line.
///
/// ```
/// use glm_fit::{LineEstimator, Point2, Ransac};
/// let pts: Vec<_> = (0..10).map(|i| Point2::new(i as f64 * 0.1, 1.0)).chain([Point2::new(0.5, 3.0)]).collect();
/// let fit = Ransac::default().fit(&pts, None, &mut glm_fit::rng_from_seed(0)).unwrap();
/// assert_eq!(fit.inliers.as_deref(), Some(&(0..10).collect::<Vec<_>>()[..]));
/// assert_eq!(fit.iterations, 100); // trials
/// assert!(fit.converged && fit.covariance(0.02)[(1, 1)] > 0.0);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LineFit {
    /// The fitted line, normalised.
    pub line: Line,
    /// Covariance of (α, r) [rad², rad·m; rad·m, m²] for isotropic point noise of
    /// σ = 1 m, by first-order propagation (Arras 1997, Pfister 2003); scale it with
    /// [`LineFit::covariance`].
    pub covariance_unit: Matrix2,
    /// Residuals of the points the fit used.
    pub residuals: ResidualStats,
    /// Indices of the inliers, for estimators that classify points.
    pub inliers: Option<Vec<usize>>,
    /// Iterations (IRLS steps, consensus trials…); 1 for closed forms.
    pub iterations: usize,
    /// Whether an iterative estimator met its tolerance (always true for closed forms).
    pub converged: bool,
}

impl LineFit {
    /// Covariance of (α, r) for isotropic point noise of standard deviation `sigma`
    /// metres.
    ///
    /// ```
    /// use glm_fit::{LineEstimator, Point2, Tls};
    /// let pts: Vec<_> = (0..10).map(|i| Point2::new(i as f64 * 0.1, 1.0)).collect();
    /// let fit = Tls.fit(&pts, None, &mut glm_fit::rng_from_seed(0)).unwrap();
    /// let c = fit.covariance(0.02);
    /// // var(α) = σ² / Σ t_i², t_i the along-line offsets from the centroid.
    /// assert!((c[(0, 0)] - 0.02f64.powi(2) / 0.825).abs() < 1e-12);
    /// ```
    pub fn covariance(&self, sigma: f64) -> Matrix2 {
        self.covariance_unit * (sigma * sigma)
    }
}

/// An estimator of one line from a set of points.
///
/// `weights`, when given, has one non-negative weight per point; estimators that do
/// not use weights say so in their docs. Deterministic estimators ignore `rng`.
///
/// ```
/// use glm_fit::{Hough, LineEstimator, Msac, Point2, Tls};
/// let pts: Vec<_> = (0..20).map(|i| Point2::new(i as f64 * 0.05, 2.0)).collect();
/// let estimators: Vec<Box<dyn LineEstimator>> = vec![Box::new(Tls), Box::new(Msac::default()), Box::new(Hough::default())];
/// for e in &estimators {
///     let fit = e.fit(&pts, None, &mut glm_fit::rng_from_seed(1)).unwrap();
///     assert!((fit.line.r() - 2.0).abs() < 1e-9);
/// }
/// ```
pub trait LineEstimator {
    /// Fits one line to `points`.
    fn fit(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        rng: &mut GlmRng,
    ) -> Result<LineFit, FitError>;
}

/// Weighted first and second moments of a point set, for WTLS in one pass and for
/// incremental fits (add and remove points in O(1)).
///
/// Coordinates are accumulated relative to a shift (the first point added), so a
/// line 1 km from the origin is fitted as accurately as one through it. Moments of
/// the squared weights are kept too: they give the covariance of the fit.
///
/// ```
/// use glm_fit::{Moments, Point2};
/// let mut m = Moments::new();
/// for i in 0..5 { m.add(i as f64, 2.0, 1.0); }
/// let line = m.line().unwrap();
/// assert!((line.alpha() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// assert!((line.r() - 2.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Moments {
    shift: Option<(f64, f64)>,
    count: usize,
    // Σa, Σa·u, Σa·v, Σa·u², Σa·v², Σa·u·v with (u, v) = p − shift.
    w: [f64; 6],
    // The same with a² (for the covariance).
    w2: [f64; 6],
}

impl Moments {
    /// An empty accumulator.
    ///
    /// ```
    /// assert_eq!(glm_fit::Moments::new().count(), 0);
    /// ```
    pub fn new() -> Moments {
        Moments::default()
    }

    /// An empty accumulator whose coordinates are taken relative to `(x, y)`; use a
    /// point near the data (e.g. its mean) for the best accuracy.
    ///
    /// ```
    /// let mut m = glm_fit::Moments::with_shift(1000.0, 1000.0);
    /// m.add(1000.0, 1001.0, 1.0);
    /// m.add(1000.0, 1002.0, 1.0);
    /// assert!((m.line().unwrap().r() - 1000.0).abs() < 1e-9);
    /// ```
    pub fn with_shift(x: f64, y: f64) -> Moments {
        Moments {
            shift: Some((x, y)),
            ..Moments::default()
        }
    }

    /// Moments from raw sums (for the unrolled fast paths of the estimators):
    /// `w` = Σa·[1, u, v, u², v², uv] and `w2` the same with a², (u, v) = p − shift.
    pub(crate) fn from_sums(shift: (f64, f64), count: usize, w: [f64; 6], w2: [f64; 6]) -> Self {
        Moments {
            shift: Some(shift),
            count,
            w,
            w2,
        }
    }

    /// These moments with the squared-weight sums of `other` (the same points and
    /// weights, summed by a pass that computed only those).
    pub(crate) fn with_squared_sums_of(self, other: &Moments) -> Self {
        Moments {
            w2: other.w2,
            ..self
        }
    }

    /// These moments with `count` points of positive weight (the same points and
    /// weights, counted by a pass of their own).
    pub(crate) fn with_count(self, count: usize) -> Self {
        Moments { count, ..self }
    }

    /// Forgets every point (and the shift).
    ///
    /// ```
    /// let mut m = glm_fit::Moments::new();
    /// m.add(1.0, 2.0, 1.0);
    /// m.clear();
    /// assert_eq!(m.count(), 0);
    /// ```
    pub fn clear(&mut self) {
        *self = Moments::default();
    }

    /// Number of points added minus removed.
    ///
    /// ```
    /// let mut m = glm_fit::Moments::new();
    /// m.add(1.0, 2.0, 0.5);
    /// assert_eq!(m.count(), 1);
    /// ```
    pub fn count(&self) -> usize {
        self.count
    }

    /// Sum of weights.
    ///
    /// ```
    /// let mut m = glm_fit::Moments::new();
    /// m.add(1.0, 2.0, 0.5);
    /// m.add(3.0, 2.0, 0.25);
    /// assert_eq!(m.weight(), 0.75);
    /// ```
    pub fn weight(&self) -> f64 {
        self.w[0]
    }

    #[inline]
    fn accumulate(&mut self, x: f64, y: f64, a: f64, sign: f64) {
        let (sx, sy) = *self.shift.get_or_insert((x, y));
        let (u, v) = (x - sx, y - sy);
        let terms = [1.0, u, v, u * u, v * v, u * v];
        for ((w, w2), t) in self.w.iter_mut().zip(self.w2.iter_mut()).zip(terms) {
            *w += sign * a * t;
            *w2 += sign * a * a * t;
        }
    }

    /// Adds a point with weight `a ≥ 0`.
    ///
    /// ```
    /// let mut m = glm_fit::Moments::new();
    /// m.add(0.0, 0.0, 1.0);
    /// m.add(1.0, 1.0, 1.0);
    /// assert!((m.line().unwrap().alpha() - 3.0 * std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn add(&mut self, x: f64, y: f64, a: f64) {
        self.count += 1;
        self.accumulate(x, y, a, 1.0);
    }

    /// Removes a point previously added with the same weight.
    ///
    /// ```
    /// let mut m = glm_fit::Moments::new();
    /// for (x, y) in [(0.0, 1.0), (1.0, 1.0), (5.0, 7.0)] { m.add(x, y, 1.0); }
    /// m.remove(5.0, 7.0, 1.0); // drop the outlier again
    /// assert!((m.line().unwrap().r() - 1.0).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn remove(&mut self, x: f64, y: f64, a: f64) {
        self.count = self.count.saturating_sub(1);
        self.accumulate(x, y, a, -1.0);
    }

    /// Weighted centroid, if any weight was added.
    ///
    /// ```
    /// let mut m = glm_fit::Moments::new();
    /// assert!(m.centroid().is_none());
    /// m.add(0.0, 0.0, 1.0);
    /// m.add(2.0, 4.0, 3.0);
    /// assert_eq!(m.centroid().unwrap(), glm_fit::Point2::new(1.5, 3.0));
    /// ```
    pub fn centroid(&self) -> Option<Point2> {
        let (sx, sy) = self.shift?;
        if self.w[0] <= 0.0 {
            return None;
        }
        Some(Point2::new(
            sx + self.w[1] / self.w[0],
            sy + self.w[2] / self.w[0],
        ))
    }

    /// Central second moments (S_xx, S_yy, S_xy) of thesis eq. A.7–A.8.
    fn central(&self) -> (f64, f64, f64) {
        let sw = self.w[0];
        let (mu, mv) = (self.w[1] / sw, self.w[2] / sw);
        let sxx = (self.w[3] - sw * mu * mu).max(0.0);
        let syy = (self.w[4] - sw * mv * mv).max(0.0);
        let sxy = self.w[5] - sw * mu * mv;
        (sxx, syy, sxy)
    }

    /// The WTLS line `α = ½ atan2(−2 S_xy, S_yy − S_xx)`, `r = x̄ cos α + ȳ sin α`
    /// (SPEC §1.1), normalised.
    ///
    /// ```
    /// let mut m = glm_fit::Moments::new();
    /// m.add(1.0, 1.0, 1.0);
    /// assert!(m.line().is_err()); // one point: no line
    /// m.add(1.0, 3.0, 1.0);
    /// assert!(m.line().unwrap().alpha().abs() < 1e-12);
    /// ```
    pub fn line(&self) -> Result<Line, FitError> {
        self.line_and_trig().map(|(line, _)| line)
    }

    /// [`Moments::line`] and, when the normalised line kept the angle it was computed
    /// with (to the bit), that angle's `(sin α, cos α)`: what `line.alpha().sin_cos()`
    /// would give, without computing it again.
    #[inline]
    pub(crate) fn line_and_trig(&self) -> Result<(Line, Option<(f64, f64)>), FitError> {
        if self.count < 2 {
            return Err(FitError::TooFewPoints {
                needed: 2,
                got: self.count,
            });
        }
        let c = self
            .centroid()
            .ok_or(FitError::Degenerate("all weights are zero"))?;
        let (sxx, syy, sxy) = self.central();
        let spread = sxx + syy;
        if !spread.is_finite() {
            return Err(FitError::Degenerate("non-finite moments"));
        }
        // All mass on one point (to rounding): no direction is defined.
        let scale = self.w[3].abs() + self.w[4].abs();
        if spread <= 1e-24 * self.w[0] || spread <= 1e-14 * scale {
            return Err(FitError::Degenerate("all weighted points coincide"));
        }
        let alpha = 0.5 * (-2.0 * sxy).atan2(syy - sxx);
        let (s, co) = alpha.sin_cos();
        let line = Line::new(alpha, c.x * co + c.y * s);
        let trig = (line.alpha().to_bits() == alpha.to_bits()).then_some((s, co));
        Ok((line, trig))
    }

    /// First-order covariance of (α, r) for unit isotropic noise, of the line that
    /// these moments fit (`line` must be [`Moments::line`]'s result; the weights are
    /// treated as fixed).
    ///
    /// ```
    /// let mut m = glm_fit::Moments::new();
    /// for i in 0..5 { m.add(i as f64, 0.0, 1.0); } // t = −2..2 about the centroid
    /// let line = m.line().unwrap();
    /// let c = m.covariance_unit(&line);
    /// assert!((c[(0, 0)] - 1.0 / 10.0).abs() < 1e-12); // var α = 1 / Σ t²
    /// ```
    pub fn covariance_unit(&self, line: &Line) -> Matrix2 {
        let (s, co) = line.alpha().sin_cos();
        self.covariance_along(s, co, along_line(s, co, &self.w2))
    }

    /// The first-order (α, r) covariance per unit isotropic noise of the WTLS line
    /// with normal angle α (`(s, co)` = `(sin α, cos α)`) and fixed weights, from these
    /// moments and `sa2 = [Σa², Σa² τ, Σa² τ²]`, τ the coordinate along the line's
    /// direction about the shift (Arras 1997, Pfister 2003). [`Moments::covariance_unit`]
    /// takes `sa2` from the a² moments; the WTLS fast path, which does not accumulate
    /// them, sums it along the fitted line.
    pub(crate) fn covariance_along(&self, s: f64, co: f64, sa2: [f64; 3]) -> Matrix2 {
        let (sx, sy) = self.shift.unwrap_or((0.0, 0.0));
        let c = self.centroid().unwrap_or(Point2::new(sx, sy));
        let [sw, sat, satt] = along_line(s, co, &self.w);
        let [sw2, sa2t_raw, sa2tt] = sa2;
        let tau_bar = sat / sw;
        let sat2 = satt - sw * tau_bar * tau_bar; // Σ a t², t = τ − τ̄
        let sa2t2 = sa2tt - 2.0 * tau_bar * sa2t_raw + tau_bar * tau_bar * sw2;
        let sa2t = sa2t_raw - tau_bar * sw2;
        let var_a = sa2t2 / (sat2 * sat2);
        let var_d = sw2 / (sw * sw);
        let cov_ad = sa2t / (sat2 * sw);
        let tc = -s * c.x + co * c.y;
        let var_r = tc * tc * var_a + 2.0 * tc * cov_ad + var_d;
        let cov_ar = tc * var_a + cov_ad;
        Matrix2::new(var_a, cov_ar, cov_ar, var_r)
    }
}

/// `[Σm, Σm τ, Σm τ²]` from the raw sums `m` = Σm·[1, u, v, u², v², uv], with
/// τ = d·(u, v) the coordinate along the direction d = (−sin α, cos α).
fn along_line(s: f64, co: f64, m: &[f64; 6]) -> [f64; 3] {
    let tau = -s * m[1] + co * m[2];
    let tau2 = s * s * m[3] - 2.0 * s * co * m[5] + co * co * m[4];
    [m[0], tau, tau2]
}
