//! RANSAC (SPEC §1.3, thesis §2.8.1, alg. 4–5): maximise the number of inliers,
//! i.e. minimise C = Σ a_i [abs(e_i) ≥ t] [eq. 2.30–2.31], with fixed or adaptive
//! trials.
use crate::{
    ConsensusCost, Evaluation, FitError, Line, PointSet, SampleConsensus, Trials, UniformPairs,
    check_positive,
};

/// RANSAC's cost: the (weighted) number of outliers, points with abs(e) ≥ t.
///
/// ```
/// use glm_fit::{ConsensusCost, Line, Point2, RansacCost};
/// let pts = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.05), Point2::new(2.0, 1.0)];
/// let e = RansacCost { threshold: 0.06 }.evaluate(&Line::new(1.5707963267948966, 0.0), &pts, None, &mut ());
/// assert_eq!((e.cost, e.inliers, e.band), (1.0, 2, 0.06));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RansacCost {
    /// Inlier band t, metres: inliers have abs(e) < t. Default 0.06 m (3 σ_r of the
    /// default sensor, σ_r = 2 cm).
    pub threshold: f64,
}

impl Default for RansacCost {
    fn default() -> Self {
        RansacCost { threshold: 0.06 }
    }
}

impl ConsensusCost for RansacCost {
    type State = ();

    fn validate(&self) -> Result<(), FitError> {
        check_positive("threshold", self.threshold)
    }

    fn prepare<P: PointSet + ?Sized>(
        &self,
        _: &P,
        _: Option<&[f64]>,
        _: &mut (),
    ) -> Result<(), FitError> {
        self.validate()
    }

    #[inline]
    fn evaluate<P: PointSet + ?Sized>(
        &self,
        line: &Line,
        points: &P,
        weights: Option<&[f64]>,
        _: &mut (),
    ) -> Evaluation {
        let (s, c) = line.alpha().sin_cos();
        let r = line.r();
        let t = self.threshold;
        let (cost, inliers) = match weights {
            None => {
                let mut inl = 0usize;
                for j in 0..points.len() {
                    let (px, py) = points.xy(j);
                    inl += ((px * c + py * s - r).abs() < t) as usize;
                }
                ((points.len() - inl) as f64, inl)
            }
            Some(w) => {
                let (mut cost, mut inl) = (0.0, 0usize);
                for (j, &a) in w.iter().enumerate() {
                    let (px, py) = points.xy(j);
                    if (px * c + py * s - r).abs() < t {
                        inl += (a > 0.0) as usize;
                    } else {
                        cost += a;
                    }
                }
                (cost, inl)
            }
        };
        Evaluation {
            cost,
            inliers,
            band: t,
        }
    }
}

/// RANSAC [alg. 4]: the sample consensus engine with [`RansacCost`].
///
/// Defaults: t = 6 cm, 100 fixed trials, uniform pairs, TLS refinement on the
/// inliers. [`Ransac::adaptive`] gives alg. 5's adaptive trial count (eq. 2.29).
///
/// ```
/// use glm_fit::{LineEstimator, Point2, Ransac};
/// let mut pts: Vec<_> = (0..40).map(|i| Point2::new(3.0, i as f64 * 0.05)).collect();
/// pts.push(Point2::new(0.0, 0.0));
/// let fit = Ransac::adaptive().fit(&pts, None, &mut glm_fit::rng_from_seed(9)).unwrap();
/// assert!(fit.line.alpha().abs() < 1e-12 && (fit.line.r() - 3.0).abs() < 1e-12);
/// assert!(fit.converged && fit.iterations < 100);
/// ```
pub type Ransac = SampleConsensus<RansacCost, UniformPairs>;

impl Default for Ransac {
    fn default() -> Self {
        SampleConsensus::standard(RansacCost::default(), 100)
    }
}

impl Ransac {
    /// RANSAC with adaptive trials (p = 0.99, s = 2, at most 10 000) [alg. 5].
    ///
    /// ```
    /// assert_eq!(glm_fit::Ransac::adaptive().trials, glm_fit::Trials::adaptive());
    /// ```
    pub fn adaptive() -> Ransac {
        Ransac {
            trials: Trials::adaptive(),
            ..Ransac::default()
        }
    }
}
