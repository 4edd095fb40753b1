//! MINIPRAN (MINPRAN, Stewart 1995; SPEC §1.3, thesis §2.8.5): the hypothesis that
//! minimises the probability that its inliers arose by chance wins.
//!
//! Outliers are assumed uniform over a window ν across the line, so a random point
//! falls within abs(e) < t_b with probability p_b = min(1, 2 t_b / ν), and the number
//! of the n − 2 points other than the two that define the hypothesis that do is
//! binomial. The cost of a hypothesis with k_b points in the band t_b (the two sample
//! points included) is `log P(X ≥ k_b − 2)`, X ~ Bin(n − 2, p_b), minimised over the candidate
//! bands t_b = t·b/B, b = 1..B (B = 1 is the thesis's single band t; B > 1 adds
//! MINPRAN's choice of the band). The winner must pass the randomness test
//! `P < significance / (m · B)` (Bonferroni over the m trials and B bands: the winner
//! is the least random of m·B candidates), otherwise the fit fails with
//! [`FitError::NoConsensus`].
use crate::estimators::mlesac::outlier_window;
use crate::estimators::tls::positive_count;
use crate::{
    ConsensusCost, Evaluation, FitError, Line, PointSet, SampleConsensus, UniformPairs,
    check_positive,
};

/// MINIPRAN's cost: the log binomial probability of randomness.
///
/// ```
/// use glm_fit::{ConsensusCost, Line, MinipranCost, Point2};
/// let pts: Vec<_> = (0..10).map(|i| Point2::new(i as f64, if i < 8 { 0.0 } else { 5.0 })).collect();
/// let cost = MinipranCost::default();
/// let mut st = Default::default();
/// cost.prepare(&pts, None, &mut st).unwrap();
/// let e = cost.evaluate(&Line::new(1.5707963267948966, 0.0), &pts, None, &mut st);
/// assert_eq!(e.inliers, 8);
/// assert!(e.cost < 0.01f64.ln()); // 8 of 10 points in a thin band: not random
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinipranCost {
    /// Largest inlier band t, metres. Default 0.06 m (3 σ_r).
    pub threshold: f64,
    /// Number B of candidate bands t·b/B (≥ 1). Default 4.
    pub bands: usize,
    /// Width ν of the uniform outlier window across the line, metres; `None`
    /// (default) uses the diagonal of the points' bounding box.
    pub window: Option<f64>,
    /// The winner is rejected unless its probability of randomness, times the number
    /// of candidates m·B (Bonferroni), is below this. Default 0.01.
    pub significance: f64,
}

impl Default for MinipranCost {
    fn default() -> Self {
        MinipranCost {
            threshold: 0.06,
            bands: 4,
            window: None,
            significance: 0.01,
        }
    }
}

/// Per-fit state of [`MinipranCost`]: the binomial log-tail tables of every band.
///
/// ```
/// let st = glm_fit::MinipranState::default();
/// assert_eq!(st.points(), 0);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MinipranState {
    n: usize,
    // tails[b * (n + 1) + k] = log P(X ≥ k), X ~ Bin(n, p_b).
    tails: Vec<f64>,
    counts: Vec<usize>,
    ln_fact: Vec<f64>,
}

impl MinipranState {
    /// Number of points of positive weight of the current fit, minus the two of the
    /// sample (the trials of the binomial).
    ///
    /// ```
    /// use glm_fit::{ConsensusCost, MinipranCost, MinipranState, Point2};
    /// let pts: Vec<_> = (0..10).map(|i| Point2::new(i as f64, 0.0)).collect();
    /// let mut st = MinipranState::default();
    /// MinipranCost::default().prepare(&pts, None, &mut st).unwrap();
    /// assert_eq!(st.points(), 8);
    /// ```
    pub fn points(&self) -> usize {
        self.n
    }
}

/// `log P(X ≥ k)` for X ~ Bin(n, p), from a log-factorial table.
///
/// ```
/// let l = glm_fit::estimators::minipran::log_binomial_tail(3, 2, 0.5);
/// assert!((l - 0.5f64.ln()).abs() < 1e-12); // P(X ≥ 2) = 4/8
/// ```
pub fn log_binomial_tail(n: usize, k: usize, p: f64) -> f64 {
    let mut ln_fact = Vec::new();
    let mut out = Vec::new();
    tails_into(n, p, &mut ln_fact, &mut out);
    out.get(k).copied().unwrap_or(f64::NEG_INFINITY)
}

fn tails_into(n: usize, p: f64, ln_fact: &mut Vec<f64>, out: &mut Vec<f64>) {
    if ln_fact.len() < n + 1 {
        ln_fact.clear();
        ln_fact.push(0.0);
        for i in 1..=n {
            let prev = ln_fact[i - 1];
            ln_fact.push(prev + (i as f64).ln());
        }
    }
    let start = out.len();
    out.resize(start + n + 1, 0.0);
    if p >= 1.0 {
        return; // every point is in the band by chance: P = 1
    }
    let (lp, lq) = (p.ln(), (-p).ln_1p());
    let mut acc = f64::NEG_INFINITY;
    for k in (0..=n).rev() {
        let lpmf = ln_fact[n] - ln_fact[k] - ln_fact[n - k] + k as f64 * lp + (n - k) as f64 * lq;
        acc = if acc == f64::NEG_INFINITY {
            lpmf
        } else {
            let (hi, lo) = if acc > lpmf { (acc, lpmf) } else { (lpmf, acc) };
            hi + (lo - hi).exp().ln_1p()
        };
        out[start + k] = acc.min(0.0);
    }
}

impl ConsensusCost for MinipranCost {
    type State = MinipranState;

    fn validate(&self) -> Result<(), FitError> {
        check_positive("threshold", self.threshold)?;
        if self.bands == 0 {
            return Err(FitError::InvalidOption {
                name: "bands",
                reason: "must be ≥ 1",
            });
        }
        if !(self.significance > 0.0 && self.significance <= 1.0) {
            return Err(FitError::InvalidOption {
                name: "significance",
                reason: "must be in (0, 1]",
            });
        }
        if let Some(v) = self.window {
            check_positive("window", v)?;
        }
        Ok(())
    }

    fn prepare<P: PointSet + ?Sized>(
        &self,
        points: &P,
        weights: Option<&[f64]>,
        state: &mut MinipranState,
    ) -> Result<(), FitError> {
        self.validate()?;
        let window = outlier_window(self.window, points, weights)?;
        let n = positive_count(points.len(), weights);
        // The two sample points lie on their hypothesis by construction.
        let n = n.saturating_sub(2);
        state.n = n;
        state.tails.clear();
        for b in 1..=self.bands {
            let tb = self.threshold * b as f64 / self.bands as f64;
            let p = (2.0 * tb / window).min(1.0);
            tails_into(n, p, &mut state.ln_fact, &mut state.tails);
        }
        state.counts.clear();
        state.counts.resize(self.bands, 0);
        Ok(())
    }

    fn evaluate<P: PointSet + ?Sized>(
        &self,
        line: &Line,
        points: &P,
        weights: Option<&[f64]>,
        state: &mut MinipranState,
    ) -> Evaluation {
        let (s, c) = line.alpha().sin_cos();
        let r = line.r();
        let nb = self.bands;
        let scale = nb as f64 / self.threshold;
        state.counts.iter_mut().for_each(|k| *k = 0);
        for i in 0..points.len() {
            let (px, py) = points.xy(i);
            if weights.is_some_and(|w| w[i] <= 0.0) {
                continue;
            }
            let q = (px * c + py * s - r).abs() * scale; // band index b − 1 = ⌊q⌋
            if q < nb as f64 {
                state.counts[q as usize] += 1;
            }
        }
        let mut best = (0.0, 0usize, self.threshold);
        let mut k = 0;
        for b in 0..nb {
            k += state.counts[b];
            let cost = state.tails[b * (state.n + 1) + k.saturating_sub(2).min(state.n)];
            if cost < best.0 {
                best = (cost, k, self.threshold * (b + 1) as f64 / nb as f64);
            }
        }
        Evaluation {
            cost: best.0,
            inliers: best.1,
            band: best.2,
        }
    }

    fn accepts(&self, best: &Evaluation, _: &MinipranState, trials: usize) -> bool {
        // Bonferroni: the winner is the least random of trials × bands candidates.
        best.cost < self.significance.ln() - ((trials * self.bands) as f64).ln()
    }
}

/// MINIPRAN: the sample consensus engine with [`MinipranCost`]. Defaults: t = 6 cm,
/// 4 candidate bands, ν = bounding-box diagonal, significance 0.01, 100 fixed trials,
/// uniform pairs, TLS refinement on the inliers of the winning band.
///
/// ```
/// use glm_fit::{FitError, LineEstimator, Minipran, Point2};
/// let mut rng = glm_fit::rng_from_seed(5);
/// let pts: Vec<_> = (0..30).map(|i| Point2::new(i as f64 * 0.1, 1.0)).collect();
/// assert!((Minipran::default().fit(&pts, None, &mut rng).unwrap().line.r() - 1.0).abs() < 1e-12);
/// // Three scattered points are explained by chance: rejected.
/// let random = [Point2::new(0.0, 0.0), Point2::new(1.0, 2.0), Point2::new(3.0, 0.5)];
/// assert!(matches!(Minipran::default().fit(&random, None, &mut rng), Err(FitError::NoConsensus(_))));
/// ```
pub type Minipran = SampleConsensus<MinipranCost, UniformPairs>;

impl Default for Minipran {
    fn default() -> Self {
        SampleConsensus::standard(MinipranCost::default(), 100)
    }
}
