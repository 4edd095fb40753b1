//! MLESAC (SPEC §1.3, thesis §2.8.4, Torr & Zisserman 2000): inlier residuals are
//! Gaussian N(0, σ²), outliers uniform over a window ν; the mixing proportion γ of
//! each hypothesis is estimated by a few EM steps, and the cost is the negative log
//! likelihood of the mixture [eq. 2.34]:
//! `C = −Σ a_i log(γ N(e_i; 0, σ) + (1 − γ)/ν)`.
use crate::estimators::consensus::positive_bounds;
use crate::{
    ConsensusCost, Evaluation, FitError, Line, PointSet, SampleConsensus, UniformPairs,
    check_positive,
};

/// Residuals with e²/(2σ²) beyond this contribute a Gaussian density below
/// e^−40 ≈ 4·10⁻¹⁸ of its peak, which is treated as 0 (pure outlier).
const FAR: f64 = 40.0;

/// MLESAC's mixture negative log likelihood.
///
/// ```
/// use glm_fit::{ConsensusCost, Line, MlesacCost, Point2};
/// let pts: Vec<_> = (0..8).map(|i| Point2::new(i as f64, if i < 6 { 0.0 } else { 3.0 })).collect();
/// let cost = MlesacCost::default();
/// let mut st = Default::default();
/// cost.prepare(&pts, None, &mut st).unwrap();
/// let good = cost.evaluate(&Line::new(1.5707963267948966, 0.0), &pts, None, &mut st);
/// let bad = cost.evaluate(&Line::new(1.5707963267948966, 1.0), &pts, None, &mut st);
/// assert!(good.cost < bad.cost && good.inliers == 6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MlesacCost {
    /// Standard deviation σ of the inlier residuals, metres. Default 0.02 m (σ_r).
    pub sigma: f64,
    /// Width ν of the uniform outlier window, metres; `None` (default) uses the
    /// diagonal of the bounding box of the points.
    pub window: Option<f64>,
    /// EM steps per hypothesis for γ, starting from γ = 0.5. Default 5.
    pub em_steps: usize,
}

impl Default for MlesacCost {
    fn default() -> Self {
        MlesacCost {
            sigma: 0.02,
            window: None,
            em_steps: 5,
        }
    }
}

/// Per-fit state of [`MlesacCost`]: the window and a scratch buffer.
///
/// ```
/// let st = glm_fit::MlesacState::default();
/// assert_eq!(st.window(), 0.0);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MlesacState {
    window: f64,
    near: Vec<(f64, f64)>,
    gamma: f64,
}

impl MlesacState {
    /// The outlier window ν of the current fit, metres (0 before the first fit).
    ///
    /// ```
    /// use glm_fit::{ConsensusCost, MlesacCost, MlesacState, Point2};
    /// let pts = [Point2::new(0.0, 0.0), Point2::new(3.0, 4.0)];
    /// let mut st = MlesacState::default();
    /// MlesacCost::default().prepare(&pts, None, &mut st).unwrap();
    /// assert_eq!(st.window(), 5.0); // the bounding-box diagonal
    /// ```
    pub fn window(&self) -> f64 {
        self.window
    }

    /// The mixing proportion γ of the last evaluated hypothesis.
    ///
    /// ```
    /// use glm_fit::{ConsensusCost, Line, MlesacCost, MlesacState, Point2};
    /// let pts: Vec<_> = (0..10).map(|i| Point2::new(i as f64, 0.0)).collect();
    /// let mut st = MlesacState::default();
    /// let cost = MlesacCost::default();
    /// cost.prepare(&pts, None, &mut st).unwrap();
    /// cost.evaluate(&Line::new(1.5707963267948966, 0.0), &pts, None, &mut st);
    /// assert!(st.gamma() > 0.99); // every point is an inlier
    /// ```
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
}

/// The width ν of the uniform outlier distribution: `window` when given (finite and
/// positive), else the diagonal of the bounding box of the points of positive weight.
pub(crate) fn outlier_window<P: PointSet + ?Sized>(
    window: Option<f64>,
    points: &P,
    weights: Option<&[f64]>,
) -> Result<f64, FitError> {
    let window = match window {
        Some(v) => {
            check_positive("window", v)?;
            v
        }
        None => bbox_diagonal(points, weights),
    };
    if window.is_nan() || window <= 0.0 {
        return Err(FitError::Degenerate("all weighted points coincide"));
    }
    Ok(window)
}

/// Diagonal of the bounding box of the points of positive weight.
fn bbox_diagonal<P: PointSet + ?Sized>(points: &P, weights: Option<&[f64]>) -> f64 {
    let (x0, y0, x1, y1) = positive_bounds(points, weights);
    if x1 < x0 {
        return 0.0;
    }
    (x1 - x0).hypot(y1 - y0)
}

impl ConsensusCost for MlesacCost {
    type State = MlesacState;

    fn prepare<P: PointSet + ?Sized>(
        &self,
        points: &P,
        weights: Option<&[f64]>,
        state: &mut MlesacState,
    ) -> Result<(), FitError> {
        self.validate()?;
        let window = outlier_window(self.window, points, weights)?;
        state.window = window;
        Ok(())
    }

    fn validate(&self) -> Result<(), FitError> {
        check_positive("sigma", self.sigma)?;
        if let Some(v) = self.window {
            check_positive("window", v)?;
        }
        Ok(())
    }

    fn evaluate<P: PointSet + ?Sized>(
        &self,
        line: &Line,
        points: &P,
        weights: Option<&[f64]>,
        state: &mut MlesacState,
    ) -> Evaluation {
        let (s, c) = line.alpha().sin_cos();
        let r = line.r();
        let inv2s2 = 0.5 / (self.sigma * self.sigma);
        let norm = 1.0 / (self.sigma * (2.0 * std::f64::consts::PI).sqrt());
        let u0 = 1.0 / state.window;
        state.near.clear();
        let (mut total, mut far) = (0.0, 0.0);
        for i in 0..points.len() {
            let (px, py) = points.xy(i);
            let a = weights.map_or(1.0, |w| w[i]);
            if a <= 0.0 {
                continue;
            }
            total += a;
            let e = px * c + py * s - r;
            let q = e * e * inv2s2;
            if q < FAR {
                state.near.push((norm * (-q).exp(), a));
            } else {
                far += a;
            }
        }
        let mut gamma = 0.5;
        for _ in 0..self.em_steps {
            let mut z = 0.0;
            for &(g, a) in &state.near {
                let pin = gamma * g;
                z += a * pin / (pin + (1.0 - gamma) * u0);
            }
            gamma = (z / total).clamp(1e-9, 1.0 - 1e-9);
        }
        let out = (1.0 - gamma) * u0;
        let mut cost = -far * out.ln();
        let mut inliers = 0;
        for &(g, a) in &state.near {
            let pin = gamma * g;
            cost -= a * (pin + out).ln();
            inliers += (pin > out) as usize;
        }
        state.gamma = gamma;
        // Posterior inlier probability > ½  ⇔  e² < 2σ² ln(γ N(0) / ((1 − γ)/ν)).
        let l = (gamma * norm / out).ln();
        let band = if l > 0.0 { (l / inv2s2).sqrt() } else { 0.0 };
        Evaluation {
            cost,
            inliers,
            band,
        }
    }
}

/// MLESAC: the sample consensus engine with [`MlesacCost`]. Defaults: σ = 2 cm,
/// ν = bounding-box diagonal, 5 EM steps, 100 fixed trials, uniform pairs, TLS
/// refinement on the inliers (posterior inlier probability > ½).
///
/// ```
/// use glm_fit::{LineEstimator, Mlesac, Point2};
/// let mut pts: Vec<_> = (0..30).map(|i| Point2::new(-1.0, i as f64 * 0.1)).collect();
/// pts.extend([Point2::new(1.0, 0.0), Point2::new(2.0, 2.5)]);
/// let fit = Mlesac::default().fit(&pts, None, &mut glm_fit::rng_from_seed(2)).unwrap();
/// assert!((fit.line.r() - 1.0).abs() < 1e-12 && fit.inliers.unwrap().len() == 30);
/// ```
pub type Mlesac = SampleConsensus<MlesacCost, UniformPairs>;

impl Default for Mlesac {
    fn default() -> Self {
        SampleConsensus::standard(MlesacCost::default(), 100)
    }
}
