//! M-estimators (Huber, Beaton–Tukey, Cauchy) solved by iteratively reweighted least
//! squares (SPEC §1.2, thesis §2.7, alg. 3).
//!
//! Minimises Σ a_i ρ(e_i / σ) over (α, r): start from Θ⁽⁰⁾, set w_i = a_i · w(e_i/σ),
//! solve WTLS, repeat until Θ changes less than a tolerance or the iteration limit is
//! reached.
use crate::estimators::lqs::Lqs;
use crate::estimators::tls::{MOMENT_LANES, require_two, unrolled};
use crate::{
    FitError, GlmRng, Line, LineDifference, LineEstimator, LineFit, Matrix2, Moments, Point2,
    ResidualStats, RobustLoss, check_positive, fit_wtls,
};

/// Consistency factor of the MAD for Gaussian noise: σ ≈ 1.4826 · median(abs(e)).
///
/// ```
/// // 1 / Φ⁻¹(3/4)
/// assert!((glm_fit::MAD_TO_SIGMA * 0.674_489_750_196_08 - 1.0).abs() < 1e-12);
/// ```
pub const MAD_TO_SIGMA: f64 = 1.482_602_218_505_602;

/// How IRLS scales the residuals before the loss: e/σ.
///
/// ```
/// use glm_fit::{Irls, Line, Point2, Scale};
/// assert_eq!(Irls::default().scale, Scale::Mad);
/// let known = Irls { scale: Scale::Known(0.02), ..Irls::tukey() }; // the sensor's σ, metres
/// let pts: Vec<_> = (0..10).map(|i| Point2::new(i as f64 * 0.1, 0.0)).collect();
/// let start = Line::new(std::f64::consts::FRAC_PI_2, 0.01);
/// assert_eq!(known.refine(&pts, None, None, start, &mut Vec::new()).unwrap().scale, 0.02);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// A known noise standard deviation σ, metres (e.g. the sensor's σ_r).
    Known(f64),
    /// σ = 1.4826 · median(abs(e_i)) of the residuals about the start line, then held
    /// fixed (residuals about a line are centred, so this is the MAD).
    Mad,
    /// σ = 1.4826 · MAD re-estimated about the current line at every iteration.
    MadEachIteration,
}

/// Where IRLS starts.
///
/// ```
/// use glm_fit::{Irls, IrlsStart};
/// assert_eq!(Irls::default().start, IrlsStart::Tls);
/// let robust = Irls { start: IrlsStart::lms(), ..Irls::tukey() }; // survives gross outliers
/// assert_eq!(robust.start, IrlsStart::Lqs { quantile: 0.5, trials: 200 });
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IrlsStart {
    /// Total least squares on all points (cheap; fine with few outliers).
    Tls,
    /// A robust start: the refined [`Lqs`] line with this quantile and number of
    /// trials (other options default), using the RNG.
    Lqs {
        /// Quantile q of the squared residuals (0.5 = LMS).
        quantile: f64,
        /// Number of random 2-point trials.
        trials: usize,
    },
}

impl IrlsStart {
    /// An LMS start: q = 0.5 and 200 trials (the [`Lqs`] defaults).
    ///
    /// ```
    /// assert!(matches!(glm_fit::IrlsStart::lms(), glm_fit::IrlsStart::Lqs { trials: 200, .. }));
    /// ```
    pub fn lms() -> IrlsStart {
        IrlsStart::Lqs {
            quantile: 0.5,
            trials: 200,
        }
    }
}

/// M-estimator by IRLS (SPEC §1.2): minimises Σ a_i ρ(e_i/σ) with the robust
/// [`RobustLoss`] ρ. The weights given to [`LineEstimator::fit`] multiply the robust
/// weights.
///
/// Inliers are the points with `abs(e)/σ ≤ k` (the non-zero weights for Tukey).
/// `iterations` counts WTLS solves; `converged` says whether Θ moved less than
/// `tolerance` before `max_iterations`.
///
/// ```
/// use glm_fit::{Irls, LineEstimator, Point2};
/// let mut pts: Vec<_> = (0..20).map(|i| Point2::new(i as f64 * 0.1, 1.0 + 0.001 * (i % 3) as f64)).collect();
/// pts.push(Point2::new(1.0, 3.0)); // a gross outlier
/// let fit = Irls::tukey().fit(&pts, None, &mut glm_fit::rng_from_seed(1)).unwrap();
/// assert!((fit.line.r() - 1.001).abs() < 1e-3);
/// assert!(fit.converged && !fit.inliers.unwrap().contains(&20));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Irls {
    /// The loss ρ and its tuning constant k. Default Beaton–Tukey, k = 4.685.
    pub loss: RobustLoss,
    /// Residual scale σ. Default [`Scale::Mad`].
    pub scale: Scale,
    /// Start line. Default [`IrlsStart::Tls`].
    pub start: IrlsStart,
    /// Maximum number of WTLS solves. Default 50.
    pub max_iterations: usize,
    /// Convergence: stop when both abs(Δα) (rad) and abs(Δr) (m) fall below it.
    /// Default 1e-6 (1 µrad, 1 µm: ~10⁻⁴ of the sensor's σ_r; IRLS converges linearly,
    /// so the remaining error is of the same order). Lower it for exact fixed points.
    pub tolerance: f64,
    /// Lower bound of σ, metres, so that noise-free data does not divide by zero.
    /// Default 1e-9 m.
    pub min_scale: f64,
}

impl Default for Irls {
    fn default() -> Self {
        Irls {
            loss: RobustLoss::tukey(),
            scale: Scale::Mad,
            start: IrlsStart::Tls,
            max_iterations: 50,
            tolerance: 1e-6,
            min_scale: 1e-9,
        }
    }
}

/// The outcome of [`Irls::refine`]: the line, without allocating anything.
///
/// ```
/// use glm_fit::{Irls, Line, Point2};
/// let pts: Vec<_> = (0..10).map(|i| Point2::new(2.0, i as f64 * 0.1)).collect();
/// let out = Irls::tukey().refine(&pts, None, None, Line::new(0.01, 1.9), &mut Vec::new()).unwrap();
/// assert!((out.line.r() - 2.0).abs() < 1e-9);
/// let cov = out.covariance_unit(); // (α, r) covariance per unit σ
/// assert!(cov[(1, 1)] > 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrlsOutcome {
    /// The final line.
    pub line: Line,
    /// The weighted moments of the last WTLS solve (final weights `a_i · w(e_i/σ)`).
    pub moments: Moments,
    /// The scale σ used in the last iteration, metres.
    pub scale: f64,
    /// Number of WTLS solves.
    pub iterations: usize,
    /// Whether Θ moved less than the tolerance before the iteration limit.
    pub converged: bool,
}

impl IrlsOutcome {
    /// First-order (α, r) covariance per unit isotropic noise, with the final weights
    /// held fixed.
    ///
    /// ```
    /// use glm_fit::{Irls, Line, Point2};
    /// let pts: Vec<_> = (0..10).map(|i| Point2::new(i as f64, 0.5)).collect();
    /// let out = Irls::huber().refine(&pts, None, None, Line::new(1.5, 0.5), &mut Vec::new()).unwrap();
    /// assert!(out.covariance_unit()[(0, 0)] > 0.0);
    /// ```
    pub fn covariance_unit(&self) -> Matrix2 {
        self.moments.covariance_unit(&self.line)
    }
}

impl Irls {
    /// Huber loss (k = 1.345), other options default.
    ///
    /// ```
    /// assert_eq!(glm_fit::Irls::huber().loss, glm_fit::RobustLoss::huber());
    /// ```
    pub fn huber() -> Irls {
        Irls {
            loss: RobustLoss::huber(),
            ..Irls::default()
        }
    }

    /// Beaton–Tukey loss (k = 4.685), other options default.
    ///
    /// ```
    /// assert_eq!(glm_fit::Irls::tukey().loss, glm_fit::RobustLoss::tukey());
    /// ```
    pub fn tukey() -> Irls {
        Irls::default()
    }

    /// Cauchy loss (k = 2.385), other options default.
    ///
    /// ```
    /// assert_eq!(glm_fit::Irls::cauchy().loss, glm_fit::RobustLoss::cauchy());
    /// ```
    pub fn cauchy() -> Irls {
        Irls {
            loss: RobustLoss::cauchy(),
            ..Irls::default()
        }
    }

    fn check(&self) -> Result<(), FitError> {
        // Least squares has no k; every other loss needs a usable one.
        if self.loss != RobustLoss::LeastSquares {
            check_positive("loss.k", self.loss_k())?;
        }
        if let Scale::Known(s) = self.scale
            && !(s.is_finite() && s > 0.0)
        {
            return Err(FitError::InvalidOption {
                name: "scale",
                reason: "a known σ must be finite and > 0",
            });
        }
        if self.max_iterations == 0 {
            return Err(FitError::InvalidOption {
                name: "max_iterations",
                reason: "must be ≥ 1",
            });
        }
        if !(self.tolerance >= 0.0 && self.min_scale >= 0.0 && self.min_scale.is_finite()) {
            return Err(FitError::InvalidOption {
                name: "tolerance/min_scale",
                reason: "must be finite and ≥ 0",
            });
        }
        Ok(())
    }

    fn loss_k(&self) -> f64 {
        match self.loss {
            RobustLoss::LeastSquares => f64::INFINITY,
            RobustLoss::Huber { k } | RobustLoss::Tukey { k } | RobustLoss::Cauchy { k } => k,
        }
    }

    /// Runs IRLS from `initial` on `points` (or only on `points[j]` for `j` in
    /// `subset`), with optional per-point weights `a_i` indexed like `points`.
    ///
    /// This is the cheap entry point for extractors (WSAC, WSAC-GE, consensus
    /// refinement): it allocates nothing when the scale is [`Scale::Known`], and
    /// otherwise only grows `scratch` (reuse it across calls). The `start` option is
    /// ignored: `initial` is the start.
    ///
    /// ```
    /// use glm_fit::{Irls, Line, Point2, Scale};
    /// let pts = [Point2::new(0.0, 1.0), Point2::new(9.0, 9.0), Point2::new(1.0, 1.0), Point2::new(2.0, 1.0)];
    /// let irls = Irls { scale: Scale::Known(0.02), ..Irls::tukey() };
    /// // Only the points 0, 2 and 3 take part.
    /// let out = irls.refine(&pts, None, Some(&[0, 2, 3]), Line::new(1.6, 1.05), &mut Vec::new()).unwrap();
    /// assert!((out.line.r() - 1.0).abs() < 1e-12 && out.converged);
    /// ```
    pub fn refine(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        subset: Option<&[usize]>,
        initial: Line,
        scratch: &mut Vec<f64>,
    ) -> Result<IrlsOutcome, FitError> {
        self.check()?;
        if let Some(w) = weights
            && w.len() != points.len()
        {
            return Err(FitError::WeightCountMismatch {
                points: points.len(),
                weights: w.len(),
            });
        }
        if !initial.is_finite() {
            return Err(FitError::InvalidOption {
                name: "initial",
                reason: "the start line is not finite",
            });
        }
        let n = subset.map_or(points.len(), |s| s.len());
        let index = |j: usize| subset.map_or(j, |s| s[j]);
        // Validate once, find the shift (first point of positive weight).
        let mut shift = None;
        let mut used = 0usize;
        for j in 0..n {
            let i = index(j);
            let p = points.get(i).ok_or(FitError::InvalidOption {
                name: "subset",
                reason: "index out of range",
            })?;
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(FitError::NonFinitePoint { index: i });
            }
            let a = weights.map_or(1.0, |w| w[i]);
            if !(a.is_finite() && a >= 0.0) {
                return Err(FitError::InvalidWeight { index: i });
            }
            if a > 0.0 {
                used += 1;
                shift.get_or_insert((p.x, p.y));
            }
        }
        require_two(n, used)?;
        let shift = shift.unwrap_or((0.0, 0.0));
        let k = self.loss_k();
        let mut line = initial;
        let mut sigma = match self.scale {
            Scale::Known(s) => s,
            Scale::Mad | Scale::MadEachIteration => {
                self.mad(points, weights, subset, n, &line, scratch)
            }
        };
        let mut iterations = 0;
        let mut converged = false;
        let mut last_weights_from = line;
        while iterations < self.max_iterations {
            if iterations > 0 && self.scale == Scale::MadEachIteration {
                sigma = self.mad(points, weights, subset, n, &line, scratch);
            }
            let m = self.solve::<false>(points, weights, subset, n, &line, 1.0 / sigma, shift);
            iterations += 1;
            let new = match m.line() {
                Ok(l) => l,
                Err(_) if k.is_finite() => {
                    return Err(FitError::NoConsensus(
                        "fewer than two distinct points keep a positive robust weight",
                    ));
                }
                Err(e) => return Err(e),
            };
            let d = LineDifference::between(&new, &line);
            last_weights_from = line;
            line = new;
            if d.d_alpha.abs() < self.tolerance && d.d_r.abs() < self.tolerance {
                converged = true;
                break;
            }
        }
        // The moments of the last solve, now with the squared weights (covariance).
        let moments = self.solve::<true>(
            points,
            weights,
            subset,
            n,
            &last_weights_from,
            1.0 / sigma,
            shift,
        );
        Ok(IrlsOutcome {
            line,
            moments,
            scale: sigma,
            iterations,
            converged,
        })
    }

    /// One reweighting: the moments of the points with weights a_i·w(e_i/σ) about
    /// `line` (with the squared weights too when `SQ`), monomorphised for the
    /// weights / subset / loss combination.
    #[allow(clippy::too_many_arguments)]
    fn solve<const SQ: bool>(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        subset: Option<&[usize]>,
        n: usize,
        line: &Line,
        inv_sigma: f64,
        shift: (f64, f64),
    ) -> Moments {
        let geo = (points, n, line, inv_sigma, shift);
        match (weights, subset) {
            (None, None) => self.with_loss::<SQ, _, _>(geo, |_| 1.0, |j| j),
            (Some(w), None) => self.with_loss::<SQ, _, _>(geo, |i| w[i], |j| j),
            (None, Some(s)) => self.with_loss::<SQ, _, _>(geo, |_| 1.0, |j| s[j]),
            (Some(w), Some(s)) => self.with_loss::<SQ, _, _>(geo, |i| w[i], |j| s[j]),
        }
    }

    #[inline(always)]
    fn with_loss<const SQ: bool, A: Fn(usize) -> f64, I: Fn(usize) -> usize>(
        &self,
        geo: SumArgs<'_>,
        a: A,
        index: I,
    ) -> Moments {
        match self.loss {
            RobustLoss::LeastSquares => sums::<SQ, _, _, _>(geo, a, index, |_| 1.0),
            // Branch-free forms (outliers interleave with inliers in a scan, so a
            // branch per point mispredicts): the same values as `RobustLoss::weight`.
            RobustLoss::Huber { k } => {
                sums::<SQ, _, _, _>(geo, a, index, move |e: f64| k / e.abs().max(k))
            }
            RobustLoss::Tukey { k } => {
                let ik = 1.0 / k;
                sums::<SQ, _, _, _>(geo, a, index, move |e: f64| {
                    let q = e * ik;
                    let u = (1.0 - q * q).max(0.0);
                    u * u
                })
            }
            RobustLoss::Cauchy { k } => {
                let ik = 1.0 / k;
                sums::<SQ, _, _, _>(geo, a, index, move |e: f64| {
                    let q = e * ik;
                    1.0 / (1.0 + q * q)
                })
            }
        }
    }

    /// 1.4826 · median(abs(e_i)) over the points of positive weight, at least
    /// `min_scale`.
    fn mad(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        subset: Option<&[usize]>,
        n: usize,
        line: &Line,
        scratch: &mut Vec<f64>,
    ) -> f64 {
        scratch.clear();
        let (s, c) = line.alpha().sin_cos();
        let r = line.r();
        for j in 0..n {
            let i = subset.map_or(j, |sub| sub[j]);
            if weights.is_none_or(|w| w[i] > 0.0) {
                let p = &points[i];
                scratch.push((p.x * c + p.y * s - r).abs());
            }
        }
        let med = median(scratch);
        (MAD_TO_SIGMA * med).max(self.min_scale)
    }

    /// IRLS from `initial` on all points, returning a full [`LineFit`] (with the
    /// inlier list `abs(e)/σ ≤ k`).
    ///
    /// ```
    /// use glm_fit::{Irls, Line, Point2};
    /// let pts: Vec<_> = (0..10).map(|i| Point2::new(i as f64 * 0.1, -1.0)).collect();
    /// let fit = Irls::cauchy().fit_from(&pts, None, Line::new(-1.5, 1.1)).unwrap();
    /// assert!((fit.line.r() - 1.0).abs() < 1e-9);
    /// assert_eq!(fit.inliers.unwrap().len(), 10);
    /// ```
    pub fn fit_from(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        initial: Line,
    ) -> Result<LineFit, FitError> {
        let mut scratch = Vec::new();
        let out = self.refine(points, weights, None, initial, &mut scratch)?;
        let band = self.loss_k() * out.scale;
        let (sn, cs) = out.line.alpha().sin_cos();
        let r = out.line.r();
        let inliers: Vec<usize> = (0..points.len())
            .filter(|&i| {
                let p = &points[i];
                weights.is_none_or(|w| w[i] > 0.0) && (p.x * cs + p.y * sn - r).abs() <= band
            })
            .collect();
        Ok(LineFit {
            line: out.line,
            covariance_unit: out.covariance_unit(),
            residuals: ResidualStats::of(&out.line, points, inliers.iter().copied()),
            inliers: Some(inliers),
            iterations: out.iterations,
            converged: out.converged,
        })
    }
}

type SumArgs<'a> = (&'a [Point2], usize, &'a Line, f64, (f64, f64));

/// The weighted moment sums of one IRLS step, unrolled (see
/// [`crate::estimators::tls`]); points of weight 0 add exact zeros.
#[inline(always)]
fn sums<const SQ: bool, A, I, W>(geo: SumArgs<'_>, a: A, index: I, wf: W) -> Moments
where
    A: Fn(usize) -> f64,
    I: Fn(usize) -> usize,
    W: Fn(f64) -> f64,
{
    let (points, n, line, inv, shift) = geo;
    let (s, c) = line.alpha().sin_cos();
    let r = line.r();
    let (sx, sy) = shift;
    const L: usize = MOMENT_LANES;
    let mut acc = [[0.0f64; L]; 6];
    let mut acc2 = [[0.0f64; L]; 6];
    let mut count = 0usize;
    unrolled::<L>(n, |j, k| {
        let i = index(j);
        let p = &points[i];
        let e = (p.x * c + p.y * s - r) * inv;
        let w = a(i) * wf(e);
        let (u, v) = (p.x - sx, p.y - sy);
        let t = [1.0, u, v, u * u, v * v, u * v];
        for q in 0..6 {
            acc[q][k] += w * t[q];
            if SQ {
                acc2[q][k] += w * w * t[q];
            }
        }
        count += (w > 0.0) as usize;
    });
    let mut w = [0.0; 6];
    let mut w2 = [0.0; 6];
    for q in 0..6 {
        w[q] = acc[q].iter().sum();
        w2[q] = acc2[q].iter().sum();
    }
    Moments::from_sums(shift, count, w, w2)
}

/// Median of `v` (reorders it); 0 for an empty slice.
pub(crate) fn median(v: &mut [f64]) -> f64 {
    let n = v.len();
    if n == 0 {
        return 0.0;
    }
    let mid = n / 2;
    let (lo, m, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
    let m = *m;
    if n % 2 == 1 {
        m
    } else {
        let below = lo.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        0.5 * (below + m)
    }
}

impl LineEstimator for Irls {
    fn fit(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        rng: &mut GlmRng,
    ) -> Result<LineFit, FitError> {
        self.check()?;
        let start = match self.start {
            IrlsStart::Tls => fit_wtls(points, weights)?.line,
            IrlsStart::Lqs { quantile, trials } => {
                let mut lqs = Lqs::with_quantile(quantile);
                lqs.trials = crate::Trials::Fixed(trials);
                lqs.fit(points, weights, rng)?.line
            }
        };
        self.fit_from(points, weights, start)
    }
}
