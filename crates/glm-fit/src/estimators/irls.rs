//! M-estimators (Huber, Beaton–Tukey, Cauchy) solved by iteratively reweighted least
//! squares (SPEC §1.2, thesis §2.7, alg. 3).
//!
//! Minimises Σ a_i ρ(e_i / σ) over (α, r): start from Θ⁽⁰⁾, set w_i = a_i · w(e_i/σ),
//! solve WTLS, repeat until Θ changes less than a tolerance or the iteration limit is
//! reached.
use crate::estimators::irls_sums::{SliceView, median, sums};
use crate::estimators::lqs::Lqs;
use crate::estimators::tls::{MOMENT_LANES, require_two};
use crate::{
    FitError, GlmRng, Line, LineDifference, LineEstimator, LineFit, Matrix2, Moments, Point2,
    PointSet, ResidualStats, RobustLoss, check_positive, fit_wtls,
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
    /// The robust scale capped by the sensor: σ = min(`sigma`, 1.4826 · m), m the
    /// upper median of abs(e_i) (element n/2 of the n sorted residuals), re-estimated
    /// about the current line in the first `iterations` iterations and then held,
    /// floored at [`Irls::min_scale`]. Contamination never widens the weights beyond
    /// the sensor's σ; on noise-free data the scale collapses to the floor, so the
    /// few points of a neighbouring surface inside the band get weight 0 and the fit
    /// is exact. The scale WSAC and WSAC-GE refine with (SPEC §2.5–2.6).
    SensorCapped {
        /// The sensor's σ, metres (finite, > 0).
        sigma: f64,
        /// Iterations in which the scale is re-estimated (the first one included).
        iterations: usize,
    },
}

/// The factor of [`Scale::SensorCapped`]: SPEC §1.2's 1.4826.
const SPEC_MAD_FACTOR: f64 = 1.4826;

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
    /// Convergence: stop when neither abs(Δα) (rad) nor abs(Δr) (m) exceeds it.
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
    /// IRLS with `loss` and `scale`, the other options at their defaults, validated
    /// ([`Irls::validate`]).
    ///
    /// ```
    /// use glm_fit::{Irls, RobustLoss, Scale};
    /// assert!(Irls::new(RobustLoss::tukey(), Scale::Mad).is_ok());
    /// assert!(Irls::new(RobustLoss::tukey(), Scale::Known(-1.0)).is_err());
    /// ```
    pub fn new(loss: RobustLoss, scale: Scale) -> Result<Irls, FitError> {
        let irls = Irls {
            loss,
            scale,
            ..Irls::default()
        };
        irls.validate()?;
        Ok(irls)
    }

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

    /// Checks every option; the error names the field.
    ///
    /// ```
    /// use glm_fit::{Irls, Scale};
    /// assert!(Irls::default().validate().is_ok());
    /// assert!(Irls { scale: Scale::Known(0.0), ..Irls::tukey() }.validate().is_err());
    /// assert!(Irls { max_iterations: 0, ..Irls::huber() }.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), FitError> {
        self.check()
    }

    fn check(&self) -> Result<(), FitError> {
        // Least squares has no k; every other loss needs a usable one.
        if self.loss != RobustLoss::LeastSquares {
            check_positive("loss.k", self.loss_k())?;
        }
        if let Scale::Known(s) | Scale::SensorCapped { sigma: s, .. } = self.scale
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

    pub(crate) fn loss_k(&self) -> f64 {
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
        if let Some(w) = weights
            && w.len() != points.len()
        {
            return Err(FitError::WeightCountMismatch {
                points: points.len(),
                weights: w.len(),
            });
        }
        if subset.is_some_and(|s| s.iter().any(|&i| i >= points.len())) {
            return Err(FitError::InvalidOption {
                name: "subset",
                reason: "index out of range",
            });
        }
        let view = SliceView {
            points,
            weights,
            subset,
        };
        self.run::<_, MOMENT_LANES>(&view, initial, scratch)
    }

    /// [`Irls::refine`] on any [`PointSet`], e.g. a scan's x/y arrays restricted to
    /// one line's support ([`SoaPoints`](crate::SoaPoints)), without copying them.
    /// Sums point by point in the set's order (the slice entry point sums in two
    /// interleaved lanes, so the last bits may differ). Errors name positions in the
    /// set.
    ///
    /// ```
    /// use glm_fit::{Irls, Line, Scale, SoaPoints};
    /// let x = [0.0, 9.0, 1.0, 2.0];
    /// let y = [1.0, 9.0, 1.0, 1.0];
    /// let set = SoaPoints::new(&x, &y).unwrap().with_subset(&[0, 2, 3]).unwrap();
    /// let irls = Irls {
    ///     scale: Scale::SensorCapped { sigma: 0.02, iterations: 3 },
    ///     min_scale: 1e-6,
    ///     ..Irls::tukey()
    /// };
    /// let out = irls.refine_points(&set, Line::new(1.6, 1.05), &mut Vec::new()).unwrap();
    /// assert!((out.line.r() - 1.0).abs() < 1e-12);
    /// ```
    pub fn refine_points<P: PointSet + ?Sized>(
        &self,
        points: &P,
        initial: Line,
        scratch: &mut Vec<f64>,
    ) -> Result<IrlsOutcome, FitError> {
        self.run::<P, 1>(points, initial, scratch)
    }

    /// The IRLS loop, summing in `L` interleaved lanes.
    fn run<P: PointSet + ?Sized, const L: usize>(
        &self,
        set: &P,
        initial: Line,
        scratch: &mut Vec<f64>,
    ) -> Result<IrlsOutcome, FitError> {
        self.check()?;
        if !initial.is_finite() {
            return Err(FitError::InvalidOption {
                name: "initial",
                reason: "the start line is not finite",
            });
        }
        if L == 1
            && let Some((xs, ys, subset)) = set.as_soa_subset()
        {
            // Reading indices of SoA points at weight 1 (WSAC, WSAC-GE): the same
            // loop over a contiguous copy, each residual computed once per line.
            return self.run_soa(xs, ys, subset, initial, scratch);
        }
        let n = set.len();
        // Validate once, find the shift (first point of positive weight).
        let mut shift = None;
        let mut used = 0usize;
        for j in 0..n {
            let (x, y) = set.xy(j);
            if !(x.is_finite() && y.is_finite()) {
                return Err(FitError::NonFinitePoint { index: j });
            }
            let a = set.weight(j);
            if !(a.is_finite() && a >= 0.0) {
                return Err(FitError::InvalidWeight { index: j });
            }
            if a > 0.0 {
                used += 1;
                shift.get_or_insert((x, y));
            }
        }
        require_two(n, used)?;
        let shift = shift.unwrap_or((0.0, 0.0));
        let k = self.loss_k();
        let mut line = initial;
        let mut sigma = match self.scale {
            Scale::Known(s) => s,
            _ => self.scale_about(set, &line, scratch),
        };
        let mut iterations = 0;
        let mut converged = false;
        let mut last_weights_from = line;
        let mut last = None;
        while iterations < self.max_iterations {
            let again = match self.scale {
                Scale::Known(_) | Scale::Mad => false,
                Scale::MadEachIteration => iterations > 0,
                Scale::SensorCapped { iterations: re, .. } => iterations > 0 && iterations < re,
            };
            if again {
                sigma = self.scale_about(set, &line, scratch);
            }
            let m = self.solve::<true, false, P, L>(set, &line, 1.0 / sigma, shift);
            iterations += 1;
            let new = match m.line() {
                Ok(l) => l,
                // A later iteration left fewer than two points: keep the last line.
                Err(_) if iterations > 1 => break,
                Err(_) if k.is_finite() => {
                    return Err(FitError::NoConsensus(
                        "fewer than two distinct points keep a positive robust weight",
                    ));
                }
                Err(e) => return Err(e),
            };
            let d = LineDifference::between(&new, &line);
            last_weights_from = line;
            last = Some(m);
            line = new;
            if d.d_alpha.abs() <= self.tolerance && d.d_r.abs() <= self.tolerance {
                converged = true;
                break;
            }
        }
        // The moments of the last solve, completed with the squared-weight sums of the
        // same weights (the covariance): one pass that sums only those.
        let inv_sigma = 1.0 / sigma;
        let moments = match last {
            Some(m) => m.with_squared_sums_of(&self.solve::<false, true, P, L>(
                set,
                &last_weights_from,
                inv_sigma,
                shift,
            )),
            None => self.solve::<true, true, P, L>(set, &last_weights_from, inv_sigma, shift),
        };
        Ok(IrlsOutcome {
            line,
            moments,
            scale: sigma,
            iterations,
            converged,
        })
    }

    fn solve<const W1: bool, const SQ: bool, P: PointSet + ?Sized, const L: usize>(
        &self,
        set: &P,
        line: &Line,
        inv_sigma: f64,
        shift: (f64, f64),
    ) -> Moments {
        let geo = (line, inv_sigma, shift);
        match self.loss {
            RobustLoss::LeastSquares => sums::<W1, SQ, P, L, _>(set, geo, |_| 1.0),
            // Branch-free forms (outliers interleave with inliers in a scan, so a
            // branch per point mispredicts): the same values as `RobustLoss::weight`.
            RobustLoss::Huber { k } => {
                sums::<W1, SQ, P, L, _>(set, geo, move |e: f64| k / e.abs().max(k))
            }
            RobustLoss::Tukey { k } => sums::<W1, SQ, P, L, _>(set, geo, move |e: f64| {
                // e / k as `tukey_weight` computes it, to the last bit.
                let q = e / k;
                let u = (1.0 - q * q).max(0.0);
                u * u
            }),
            RobustLoss::Cauchy { k } => {
                let ik = 1.0 / k;
                sums::<W1, SQ, P, L, _>(set, geo, move |e: f64| {
                    let q = e * ik;
                    1.0 / (1.0 + q * q)
                })
            }
        }
    }

    /// The robust scale about `line` from the residuals of the points of positive
    /// weight: 1.4826 · MAD for [`Scale::Mad`] and [`Scale::MadEachIteration`], the
    /// capped upper-median form for [`Scale::SensorCapped`]; at least `min_scale`.
    fn scale_about<P: PointSet + ?Sized>(
        &self,
        set: &P,
        line: &Line,
        scratch: &mut Vec<f64>,
    ) -> f64 {
        scratch.clear();
        let (s, c) = line.alpha().sin_cos();
        let r = line.r();
        for j in 0..set.len() {
            if set.weight(j) > 0.0 {
                let (x, y) = set.xy(j);
                scratch.push((x * c + y * s - r).abs());
            }
        }
        self.scale_of_abs(scratch)
    }

    /// The robust scale of [`Irls::scale_about`] from the absolute residuals `abs`
    /// (reorders them).
    #[inline]
    pub(crate) fn scale_of_abs(&self, scratch: &mut [f64]) -> f64 {
        match self.scale {
            Scale::SensorCapped { sigma, .. } => {
                let upper = if scratch.is_empty() {
                    0.0
                } else {
                    let mid = scratch.len() / 2;
                    // x ↦ 1.4826 · x rounds monotonically: when at most `mid` residuals
                    // scale below σ, so does not element `mid` of the sorted ones, and
                    // the cap decides without finding it.
                    let below = scratch
                        .iter()
                        .fold(0usize, |k, &e| k + (SPEC_MAD_FACTOR * e < sigma) as usize);
                    if below <= mid {
                        return sigma.max(self.min_scale);
                    }
                    // The residuals are |e| ≥ 0 (sign bit clear), whose bit patterns
                    // order as `f64::total_cmp` does: the same element, cheaper compares.
                    *scratch.select_nth_unstable_by_key(mid, |e| e.to_bits()).1
                };
                (SPEC_MAD_FACTOR * upper).min(sigma).max(self.min_scale)
            }
            _ => (MAD_TO_SIGMA * median(scratch)).max(self.min_scale),
        }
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
