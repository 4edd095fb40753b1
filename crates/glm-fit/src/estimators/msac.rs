//! MSAC (SPEC §1.3, thesis §2.8.3, Torr 1998): C = Σ a_i ρ(e_i²) with the truncated
//! quadratic ρ(e²) = e² if e² < t², t² otherwise [eq. 2.32–2.33].
use crate::estimators::tls::unrolled;
use crate::{
    ConsensusCost, Evaluation, FitError, Line, NormalLine, PointSet, SampleConsensus, UniformPairs,
    check_positive,
};

/// MSAC's truncated quadratic cost.
///
/// ```
/// use glm_fit::{ConsensusCost, Line, MsacCost, Point2};
/// let pts = [Point2::new(0.0, 0.01), Point2::new(1.0, 0.0), Point2::new(2.0, 1.0)];
/// let e = MsacCost { threshold: 0.1 }.evaluate(&Line::new(1.5707963267948966, 0.0), &pts, None, &mut ());
/// assert!((e.cost - (0.01f64.powi(2) + 0.1f64.powi(2))).abs() < 1e-15);
/// assert_eq!(e.inliers, 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MsacCost {
    /// Inlier band t, metres. Default 0.06 m (3 σ_r).
    pub threshold: f64,
}

impl Default for MsacCost {
    fn default() -> Self {
        MsacCost { threshold: 0.06 }
    }
}

impl MsacCost {
    /// The cost C = Σ a_j min(e_j², t²) of `line` on any [`PointSet`], summed in the
    /// set's order: for hypothesis loops on a scan's arrays (e.g. a window of
    /// consecutive readings) with the line's normal cached.
    ///
    /// ```
    /// use glm_fit::{MsacCost, NormalLine, SoaPoints};
    /// let (x, y) = ([0.0, 1.0, 2.0], [0.01, 0.0, 5.0]);
    /// let line = NormalLine::through(0.0, 0.0, 1.0, 0.0).unwrap(); // y = 0
    /// let cost = MsacCost { threshold: 0.06 }.cost_of(&line, &SoaPoints::new(&x, &y).unwrap());
    /// assert!((cost - (0.01f64.powi(2) + 0.06f64.powi(2))).abs() < 1e-15);
    /// ```
    pub fn cost_of<P: PointSet + ?Sized>(&self, line: &NormalLine, points: &P) -> f64 {
        let t2 = self.threshold * self.threshold;
        let mut cost = 0.0;
        for j in 0..points.len() {
            let (x, y) = points.xy(j);
            let e = line.signed(x, y);
            cost += points.weight(j) * (e * e).min(t2);
        }
        cost
    }
}

impl ConsensusCost for MsacCost {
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
        let t2 = self.threshold * self.threshold;
        // Four accumulators: the sum is not bound by add latency.
        let mut acc = [0.0f64; 4];
        let mut inliers = 0usize;
        match weights {
            None => unrolled::<4>(points.len(), |i, k| {
                let (px, py) = points.xy(i);
                let e = px * c + py * s - r;
                let e2 = e * e;
                let inl = e2 < t2;
                inliers += inl as usize;
                acc[k] += if inl { e2 } else { t2 };
            }),
            Some(w) => unrolled::<4>(points.len(), |i, k| {
                let ((px, py), a) = (points.xy(i), w[i]);
                let e = px * c + py * s - r;
                let e2 = e * e;
                let inl = e2 < t2;
                inliers += (inl && a > 0.0) as usize;
                acc[k] += a * if inl { e2 } else { t2 };
            }),
        }
        let cost = (acc[0] + acc[1]) + (acc[2] + acc[3]);
        Evaluation {
            cost,
            inliers,
            band: self.threshold,
        }
    }
}

/// MSAC: the sample consensus engine with [`MsacCost`]. Defaults: t = 6 cm, 100
/// fixed trials, uniform pairs, TLS refinement on the inliers.
///
/// For a window of an ordered scan, pass the sub-slice `&points[a..b]` and reuse one
/// state with [`SampleConsensus::search`] / [`SampleConsensus::fit_with`].
///
/// ```
/// use glm_fit::{LineEstimator, Msac, Point2};
/// let mut pts: Vec<_> = (0..20).map(|i| Point2::new(i as f64 * 0.1, 0.5 * i as f64 * 0.1 + 1.0)).collect();
/// pts.push(Point2::new(1.0, -3.0));
/// let fit = Msac::default().fit(&pts, None, &mut glm_fit::rng_from_seed(4)).unwrap();
/// assert_eq!(fit.inliers.unwrap().len(), 20);
/// ```
pub type Msac = SampleConsensus<MsacCost, UniformPairs>;

impl Default for Msac {
    fn default() -> Self {
        SampleConsensus::standard(MsacCost::default(), 100)
    }
}
