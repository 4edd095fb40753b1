//! Least median of squares (LMS) and least quantile of squares (LQS) (SPEC §1.2,
//! thesis §2.5, Rousseeuw 1984): minimise the q-quantile of the squared orthogonal
//! residuals (q = ½: the median), by random 2-point samples (a configuration of the
//! sample consensus engine).
//!
//! Refinement (Rousseeuw & Leroy 1987): the robust scale of the winner is
//! `s₀ = (1 + 5/(n − 2)) · sqrt(quantile) / Φ⁻¹((1 + q)/2)` (for q = ½ the factor is
//! 1.4826); points with abs(e) < 2.5 s₀ are the inliers, refitted by TLS.
use crate::estimators::tls::positive_count;
use crate::{ConsensusCost, Evaluation, FitError, Line, PointSet, SampleConsensus, UniformPairs};

/// The standard normal quantile Φ⁻¹(p) for p ∈ (0, 1) (Acklam's rational
/// approximation, relative error < 1.2·10⁻⁹).
///
/// ```
/// let z = glm_fit::estimators::lqs::normal_quantile(0.75);
/// assert!((z - 0.674_489_750_196).abs() < 1e-8);
/// ```
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e+01,
        2.209460984245205e+02,
        -2.759285104469687e+02,
        1.383_577_518_672_69e2,
        -3.066479806614716e+01,
        2.506628277459239e+00,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e+01,
        1.615858368580409e+02,
        -1.556989798598866e+02,
        6.680131188771972e+01,
        -1.328068155288572e+01,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-03,
        -3.223964580411365e-01,
        -2.400758277161838e+00,
        -2.549732539343734e+00,
        4.374664141464968e+00,
        2.938163982698783e+00,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-03,
        3.224671290700398e-01,
        2.445134137142996e+00,
        3.754408661907416e+00,
    ];
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let lo = 0.02425;
    if p < lo {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - lo {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -normal_quantile(1.0 - p)
    }
}

/// LQS's cost: the q-quantile of e_i² over the points of positive weight (the
/// weights only select points; LQS is unweighted).
///
/// ```
/// use glm_fit::{ConsensusCost, Line, LqsCost, Point2};
/// let pts = [Point2::new(0.0, 0.1), Point2::new(1.0, -0.2), Point2::new(2.0, 0.3), Point2::new(3.0, 9.0)];
/// let cost = LqsCost::default();
/// let mut st = Default::default();
/// cost.prepare(&pts, None, &mut st).unwrap();
/// let e = cost.evaluate(&Line::new(1.5707963267948966, 0.0), &pts, None, &mut st);
/// assert!((e.cost - 0.04).abs() < 1e-12); // the 2nd smallest of 0.01, 0.04, 0.09, 81
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqsCost {
    /// The quantile q ∈ (0, 1] of the squared residuals; the ⌈q n⌉-th smallest is
    /// taken. Default 0.5 (LMS).
    pub quantile: f64,
    /// Inliers of the winner have abs(e) < `inlier_factor` · s₀. Default 2.5.
    pub inlier_factor: f64,
    /// Lower bound of the inlier band, metres, so that noise-free data keeps its
    /// points. Default 1e-6 m.
    pub min_band: f64,
}

impl Default for LqsCost {
    fn default() -> Self {
        LqsCost {
            quantile: 0.5,
            inlier_factor: 2.5,
            min_band: 1e-6,
        }
    }
}

/// Per-fit state of [`LqsCost`]: a residual buffer and the scale constant.
///
/// ```
/// assert!(glm_fit::LqsState::default().squared_residuals().is_empty());
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LqsState {
    e2: Vec<f64>,
    rank: usize,
    scale: f64,
}

impl LqsState {
    /// The squared residuals of the last hypothesis (partially ordered).
    ///
    /// ```
    /// use glm_fit::{ConsensusCost, Line, LqsCost, LqsState, Point2};
    /// let pts = [Point2::new(0.0, 1.0), Point2::new(1.0, 2.0)];
    /// let mut st = LqsState::default();
    /// LqsCost::default().prepare(&pts, None, &mut st).unwrap();
    /// LqsCost::default().evaluate(&Line::new(1.5707963267948966, 0.0), &pts, None, &mut st);
    /// assert_eq!(st.squared_residuals().len(), 2);
    /// ```
    pub fn squared_residuals(&self) -> &[f64] {
        &self.e2
    }
}

impl ConsensusCost for LqsCost {
    type State = LqsState;

    fn validate(&self) -> Result<(), FitError> {
        if !(self.quantile > 0.0 && self.quantile <= 1.0) {
            return Err(FitError::InvalidOption {
                name: "quantile",
                reason: "must be in (0, 1]",
            });
        }
        if !(self.inlier_factor.is_finite() && self.inlier_factor > 0.0 && self.min_band >= 0.0) {
            return Err(FitError::InvalidOption {
                name: "inlier_factor/min_band",
                reason: "must be finite and > 0 (min_band ≥ 0)",
            });
        }
        Ok(())
    }

    fn prepare<P: PointSet + ?Sized>(
        &self,
        points: &P,
        weights: Option<&[f64]>,
        state: &mut LqsState,
    ) -> Result<(), FitError> {
        self.validate()?;
        let n = positive_count(points.len(), weights);
        state.rank = ((self.quantile * n as f64).ceil() as usize).clamp(1, n) - 1;
        let finite = if n > 2 {
            1.0 + 5.0 / (n - 2) as f64
        } else {
            1.0
        };
        let z = normal_quantile((0.5 * (1.0 + self.quantile)).min(1.0 - 1e-12));
        state.scale = finite / z;
        state.e2.clear();
        state.e2.reserve(n);
        Ok(())
    }

    fn evaluate<P: PointSet + ?Sized>(
        &self,
        line: &Line,
        points: &P,
        weights: Option<&[f64]>,
        state: &mut LqsState,
    ) -> Evaluation {
        let (s, c) = line.alpha().sin_cos();
        let r = line.r();
        state.e2.clear();
        for i in 0..points.len() {
            let (px, py) = points.xy(i);
            if weights.is_none_or(|w| w[i] > 0.0) {
                let e = px * c + py * s - r;
                state.e2.push(e * e);
            }
        }
        let (_, q, _) = state.e2.select_nth_unstable_by(state.rank, f64::total_cmp);
        let cost = *q;
        let band = (self.inlier_factor * state.scale * cost.sqrt()).max(self.min_band);
        let b2 = band * band;
        let inliers = state.e2.iter().filter(|&&e2| e2 < b2).count();
        Evaluation {
            cost,
            inliers,
            band,
        }
    }
}

/// LQS: the sample consensus engine with [`LqsCost`] (LMS for q = ½, the default).
/// Defaults: q = 0.5, 200 fixed trials, uniform pairs, TLS refinement on the
/// points with abs(e) < 2.5 s₀.
///
/// ```
/// use glm_fit::{LineEstimator, Lqs, Point2};
/// let mut pts: Vec<_> = (0..20).map(|i| Point2::new(i as f64 * 0.1, 0.3)).collect();
/// pts.extend((0..8).map(|i| Point2::new(i as f64 * 0.2, 2.0 - i as f64 * 0.3)));
/// let fit = Lqs::default().fit(&pts, None, &mut glm_fit::rng_from_seed(3)).unwrap();
/// assert!((fit.line.r() - 0.3).abs() < 1e-9);
/// ```
pub type Lqs = SampleConsensus<LqsCost, UniformPairs>;

/// LMS, least median of squares: [`Lqs`] with q = ½ (its default).
///
/// ```
/// assert_eq!(glm_fit::Lms::default().cost.quantile, 0.5);
/// ```
pub type Lms = Lqs;

impl Default for Lqs {
    fn default() -> Self {
        SampleConsensus::standard(LqsCost::default(), 200)
    }
}

impl Lqs {
    /// LQS with quantile `q`, other options default.
    ///
    /// ```
    /// assert_eq!(glm_fit::Lqs::with_quantile(0.7).cost.quantile, 0.7);
    /// ```
    pub fn with_quantile(q: f64) -> Lqs {
        let mut l = Lqs::default();
        l.cost.quantile = q;
        l
    }
}
