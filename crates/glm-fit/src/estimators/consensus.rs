//! The generic random sample consensus engine (SPEC §1.3, thesis §2.8.2, alg. 6).
//!
//! Four pluggable parts: the minimal-sample selection ([`SampleSelector`], |S| = 2
//! for a line), the cost C(Θ) of a hypothesis ([`ConsensusCost`]), the number of
//! trials m ([`Trials`]: fixed, or adaptive by eq. 2.29 [alg. 5]) and the refinement of
//! the winner on its inliers ([`Refinement`]). RANSAC, MSAC, MLESAC, MINIPRAN and
//! LMS/LQS are configurations of [`SampleConsensus`] (see their type aliases).
use crate::estimators::tls::validate_positive;
use crate::{FitError, GlmRng, Irls, Line, LineEstimator, LineFit, Point2, PointSet};
use rand::RngExt;

pub(crate) use crate::estimators::consensus_refine::{
    classify, fit_subset, positive_bounds, refine,
};

/// Size of a minimal sample for a line.
///
/// ```
/// assert_eq!(glm_fit::LINE_SAMPLE_SIZE, 2);
/// ```
pub const LINE_SAMPLE_SIZE: u32 = 2;

/// The number of trials of eq. 2.29, `m = log(1 − p) / log(1 − (1 − ε)^s)`: enough
/// that with probability `p` at least one minimal sample of size `s` is outlier-free
/// when a fraction `ε` of the points are outliers. Not rounded; `+∞` when ε = 1, 0
/// when ε = 0. NaN-free for p ∈ (0, 1), ε ∈ [0, 1].
///
/// ```
/// use glm_fit::adaptive_trial_count;
/// let m = adaptive_trial_count(0.99, 0.3, 2);
/// assert!((m - 0.01f64.ln() / (1.0f64 - 0.49).ln()).abs() < 1e-12); // ≈ 6.84 → 7 trials
/// assert_eq!(adaptive_trial_count(0.99, 0.0, 2), 0.0);
/// assert_eq!(adaptive_trial_count(0.99, 1.0, 2), f64::INFINITY);
/// ```
pub fn adaptive_trial_count(probability: f64, outlier_ratio: f64, sample_size: u32) -> f64 {
    let w = (1.0 - outlier_ratio.clamp(0.0, 1.0)).powi(sample_size as i32);
    if w >= 1.0 {
        return 0.0;
    }
    if w <= 0.0 {
        return f64::INFINITY;
    }
    let m = (1.0 - probability).ln() / (-w).ln_1p();
    if m.is_nan() {
        f64::INFINITY
    } else {
        m.max(0.0)
    }
}

/// How many hypotheses the engine tries.
///
/// ```
/// use glm_fit::Trials;
/// let t = Trials::adaptive();
/// assert!(matches!(t, Trials::Adaptive { probability, .. } if probability == 0.99));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Trials {
    /// Exactly this many trials (RANSAC [alg. 4]).
    Fixed(usize),
    /// Adaptive trials [alg. 5]: after each trial, ε = 1 − c/n from the best consensus c
    /// so far and `m` = ⌈[`adaptive_trial_count`]`(probability, ε, 2)`⌉; stop once
    /// `j ≥ max(m, min_trials)` or `j = max_trials`.
    Adaptive {
        /// Probability p that one sample is outlier-free. SPEC default 0.99.
        probability: f64,
        /// Lower bound of trials. Default 1.
        min_trials: usize,
        /// Upper bound of trials. Default 10 000.
        max_trials: usize,
    },
}

impl Trials {
    /// Adaptive trials with p = 0.99 and bounds 1..=10 000.
    ///
    /// ```
    /// use glm_fit::Trials;
    /// let t = Trials::Adaptive { probability: 0.99, min_trials: 1, max_trials: 10_000 };
    /// assert_eq!(Trials::adaptive(), t);
    /// ```
    pub fn adaptive() -> Trials {
        Trials::Adaptive {
            probability: 0.99,
            min_trials: 1,
            max_trials: 10_000,
        }
    }

    /// Checks the trial options; the error names the field.
    ///
    /// ```
    /// use glm_fit::Trials;
    /// assert!(Trials::Fixed(0).validate().is_err());
    /// assert!(Trials::Adaptive { probability: 1.0, min_trials: 1, max_trials: 10 }.validate().is_err());
    /// assert!(Trials::adaptive().validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<(), FitError> {
        self.check().map(|_| ())
    }

    fn check(&self) -> Result<usize, FitError> {
        match *self {
            Trials::Fixed(m) if m >= 1 => Ok(m),
            Trials::Fixed(_) => Err(FitError::InvalidOption {
                name: "trials",
                reason: "must be ≥ 1",
            }),
            Trials::Adaptive {
                probability,
                max_trials,
                ..
            } => {
                if !(probability > 0.0 && probability < 1.0) {
                    return Err(FitError::InvalidOption {
                        name: "trials.probability",
                        reason: "must be in (0, 1)",
                    });
                }
                if max_trials == 0 {
                    return Err(FitError::InvalidOption {
                        name: "trials.max_trials",
                        reason: "must be ≥ 1",
                    });
                }
                Ok(max_trials)
            }
        }
    }
}

/// Draws the minimal sample: two distinct point indices.
///
/// ```
/// use glm_fit::{SampleSelector, UniformPairs};
/// let (i, j) = UniformPairs.select(10, &mut glm_fit::rng_from_seed(3));
/// assert!(i != j && i < 10 && j < 10);
/// ```
pub trait SampleSelector {
    /// Two distinct indices in `0..n` (`n ≥ 2`).
    fn select(&self, n: usize, rng: &mut GlmRng) -> (usize, usize);
}

/// Two distinct points drawn uniformly (the classic choice).
///
/// ```
/// use glm_fit::{SampleSelector, UniformPairs};
/// let mut rng = glm_fit::rng_from_seed(0);
/// assert!((0..100).all(|_| { let (i, j) = UniformPairs.select(2, &mut rng); i != j }));
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct UniformPairs;

impl SampleSelector for UniformPairs {
    #[inline]
    fn select(&self, n: usize, rng: &mut GlmRng) -> (usize, usize) {
        let i = rng.random_range(0..n);
        (i, other_index(i, 0, n - 1, rng))
    }
}

/// An index drawn uniformly from `lo..=hi` without `i` (`lo ≤ i ≤ hi`, `lo < hi`):
/// uniform in `lo..hi`, shifted up by one from `i` on.
#[inline]
fn other_index(i: usize, lo: usize, hi: usize, rng: &mut GlmRng) -> usize {
    let j = rng.random_range(lo..hi);
    if j >= i { j + 1 } else { j }
}

/// The first point uniform, the second at most `max_offset` positions away in scan
/// order (uniform among those), for ordered scans where nearby points are likely
/// on the same line (cf. thesis alg. 12).
///
/// ```
/// use glm_fit::{NearbyPairs, SampleSelector};
/// let sel = NearbyPairs { max_offset: 3 };
/// let (i, j) = sel.select(50, &mut glm_fit::rng_from_seed(1));
/// assert!(i != j && i.abs_diff(j) <= 3);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearbyPairs {
    /// Largest index offset between the two sample points (≥ 1). Default 10.
    pub max_offset: usize,
}

impl Default for NearbyPairs {
    fn default() -> Self {
        NearbyPairs { max_offset: 10 }
    }
}

impl SampleSelector for NearbyPairs {
    fn select(&self, n: usize, rng: &mut GlmRng) -> (usize, usize) {
        let i = rng.random_range(0..n);
        let d = self.max_offset.max(1);
        let (lo, hi) = (i.saturating_sub(d), (i + d).min(n - 1));
        (i, other_index(i, lo, hi, rng))
    }
}

/// The evaluation of one hypothesis.
///
/// ```
/// use glm_fit::{ConsensusCost, Line, MsacCost, Point2};
/// let pts = [Point2::new(0.0, 0.01), Point2::new(1.0, 0.0), Point2::new(2.0, 1.0)];
/// let x_axis = Line::new(std::f64::consts::FRAC_PI_2, 0.0);
/// let e = MsacCost { threshold: 0.06 }.evaluate(&x_axis, &pts, None, &mut ());
/// assert_eq!((e.inliers, e.band), (2, 0.06)); // the point 1 m off is not an inlier
/// assert!((e.cost - (0.01f64.powi(2) + 0.06f64.powi(2))).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// The cost C(Θ); lower is better.
    pub cost: f64,
    /// Number of inliers (points of positive weight with abs(e) < `band`); feeds the
    /// adaptive trial count.
    pub inliers: usize,
    /// The inlier band of this hypothesis, metres: inliers have abs(e) < band.
    pub band: f64,
}

/// The cost C(Θ) of the engine (alg. 6, step 2); one implementation per variant.
///
/// `State` holds per-fit constants and scratch buffers: it is prepared once per fit
/// and reused by every trial, so trials do not allocate.
///
/// ```
/// use glm_fit::{ConsensusCost, Line, Point2, RansacCost};
/// let pts = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(0.5, 3.0)];
/// let cost = RansacCost { threshold: 0.1 };
/// let mut state = ();
/// cost.prepare(&pts, None, &mut state).unwrap();
/// let e = cost.evaluate(&Line::new(std::f64::consts::FRAC_PI_2, 0.0), &pts, None, &mut state);
/// assert_eq!((e.cost, e.inliers), (1.0, 2));
/// ```
pub trait ConsensusCost {
    /// Per-fit constants and scratch buffers.
    type State: Default;

    /// Checks the cost's parameters (before any data is seen); `Ok` by default.
    fn validate(&self) -> Result<(), FitError> {
        Ok(())
    }

    /// Computes the per-fit constants (called once per fit, after validation).
    fn prepare<P: PointSet + ?Sized>(
        &self,
        points: &P,
        weights: Option<&[f64]>,
        state: &mut Self::State,
    ) -> Result<(), FitError>;

    /// Evaluates the hypothesis `line` on all points.
    fn evaluate<P: PointSet + ?Sized>(
        &self,
        line: &Line,
        points: &P,
        weights: Option<&[f64]>,
        state: &mut Self::State,
    ) -> Evaluation;

    /// Whether the winner of `trials` hypotheses is acceptable at all (MINIPRAN's
    /// randomness test); `true` by default.
    fn accepts(&self, _best: &Evaluation, _state: &Self::State, _trials: usize) -> bool {
        true
    }
}

/// How the winning hypothesis is refined (alg. 6, step 5).
///
/// ```
/// use glm_fit::{LineEstimator, Point2, Ransac, Refinement};
/// assert_eq!(Refinement::default(), Refinement::Tls { max_rounds: 3 });
/// // Unrefined, the fit is the line through the two points of the winning sample.
/// let pts = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.01), Point2::new(2.0, 0.0)];
/// let raw = Ransac { refinement: Refinement::None, ..Ransac::default() };
/// let fit = raw.fit(&pts, None, &mut glm_fit::rng_from_seed(0)).unwrap();
/// assert_eq!(pts.iter().filter(|p| fit.line.distance(p) < 1e-12).count(), 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Refinement {
    /// Keep the line through the two sample points.
    None,
    /// WTLS on the inliers (abs(e) < band); re-classify with the same band about the
    /// new line and refit, until the inlier set stops changing or after `max_rounds`
    /// fits.
    Tls {
        /// Maximum number of WTLS refits (≥ 1). Default 3.
        max_rounds: usize,
    },
    /// IRLS from the winner on all points (the given weights multiply the robust
    /// weights); inliers as [`Irls`] reports them.
    Irls(Irls),
}

impl Default for Refinement {
    fn default() -> Self {
        Refinement::Tls { max_rounds: 3 }
    }
}

/// The best hypothesis of a search, before refinement.
///
/// ```
/// use glm_fit::{Point2, Ransac};
/// let pts: Vec<_> = (0..10).map(|i| Point2::new(i as f64 * 0.1, 1.0)).collect();
/// let o = Ransac::default().search(&pts, None, &mut glm_fit::rng_from_seed(0), &mut ()).unwrap();
/// assert_eq!((o.trials, o.evaluation.inliers), (100, 10));
/// // Every sample gives the same cost: ties keep the earliest hypothesis.
/// assert!(o.best_trial == 1 && o.finished);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsensusOutcome {
    /// The winning hypothesis (the line through its two sample points).
    pub line: Line,
    /// Its evaluation.
    pub evaluation: Evaluation,
    /// Number of trials performed.
    pub trials: usize,
    /// The (1-based) trial that produced the winner.
    pub best_trial: usize,
    /// For adaptive trials: whether the stopping rule was met before `max_trials`;
    /// always true for fixed trials.
    pub finished: bool,
}

/// The generic sample consensus estimator (thesis alg. 6) with cost `C` and sample
/// selection `S`.
///
/// The weights given to [`LineEstimator::fit`] multiply each point's cost
/// contribution (see each cost), points of weight 0 are never inliers, and the
/// refinement uses them. `LineFit::iterations` is the number of trials; `converged`
/// is [`ConsensusOutcome::finished`].
///
/// ```
/// use glm_fit::{LineEstimator, Point2, Ransac};
/// let mut pts: Vec<_> = (0..30).map(|i| Point2::new(i as f64 * 0.1, 2.0)).collect();
/// pts.extend([Point2::new(0.5, 0.0), Point2::new(2.0, 4.0), Point2::new(1.0, 3.0)]);
/// let fit = Ransac::default().fit(&pts, None, &mut glm_fit::rng_from_seed(1)).unwrap();
/// assert!((fit.line.r() - 2.0).abs() < 1e-12);
/// assert_eq!(fit.inliers.unwrap(), (0..30).collect::<Vec<_>>());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleConsensus<C, S = UniformPairs> {
    /// The cost C(Θ) and its parameters.
    pub cost: C,
    /// The minimal-sample selection.
    pub selector: S,
    /// The number of trials m.
    pub trials: Trials,
    /// The refinement of the winner.
    pub refinement: Refinement,
}

impl<C> SampleConsensus<C, UniformPairs> {
    /// `cost` with uniform pairs, `trials` fixed trials and the default refinement:
    /// the defaults of every named configuration, which differ only in these two.
    pub(crate) fn standard(cost: C, trials: usize) -> Self {
        SampleConsensus {
            cost,
            selector: UniformPairs,
            trials: Trials::Fixed(trials),
            refinement: Refinement::default(),
        }
    }
}

impl<C: ConsensusCost, S: SampleSelector> SampleConsensus<C, S> {
    /// The engine with these parts, validated ([`SampleConsensus::validate`]); also
    /// the constructor of every named configuration ([`crate::Ransac`],
    /// [`crate::Msac`], [`crate::Mlesac`], [`crate::Minipran`], [`crate::Lqs`]).
    ///
    /// ```
    /// use glm_fit::{Msac, MsacCost, Refinement, Trials, UniformPairs};
    /// let m = Msac::new(MsacCost { threshold: 0.05 }, UniformPairs, Trials::Fixed(50), Refinement::default());
    /// assert_eq!(m.unwrap().cost.threshold, 0.05);
    /// assert!(Msac::new(MsacCost { threshold: 0.05 }, UniformPairs, Trials::Fixed(0), Refinement::default()).is_err());
    /// ```
    pub fn new(
        cost: C,
        selector: S,
        trials: Trials,
        refinement: Refinement,
    ) -> Result<Self, FitError> {
        let sc = SampleConsensus {
            cost,
            selector,
            trials,
            refinement,
        };
        sc.validate()?;
        Ok(sc)
    }

    /// Checks every option: the trials, the cost's parameters and the refinement;
    /// the error names the field.
    ///
    /// ```
    /// use glm_fit::{Msac, Trials};
    /// assert!(Msac::default().validate().is_ok());
    /// let mut m = Msac::default();
    /// m.cost.threshold = -1.0;
    /// assert!(m.validate().is_err());
    /// m = Msac { trials: Trials::Fixed(0), ..Msac::default() };
    /// assert!(m.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), FitError> {
        self.trials.validate()?;
        self.cost.validate()?;
        match self.refinement {
            Refinement::Irls(irls) => irls.validate(),
            Refinement::Tls { max_rounds: 0 } => Err(FitError::InvalidOption {
                name: "refinement.max_rounds",
                reason: "must be ≥ 1",
            }),
            _ => Ok(()),
        }
    }

    /// Runs the trials and returns the best hypothesis, without refinement.
    ///
    /// Allocation-free once `state` has been warmed up by a previous call (reuse it
    /// across windows / scans). Points and weights are validated.
    ///
    /// ```
    /// use glm_fit::{Msac, Point2};
    /// let pts: Vec<_> = (0..10).map(|i| Point2::new(1.0, i as f64 * 0.1)).collect();
    /// let msac = Msac::default();
    /// let mut state = Default::default();
    /// let best = msac.search(&pts, None, &mut glm_fit::rng_from_seed(0), &mut state).unwrap();
    /// assert!((best.line.r() - 1.0).abs() < 1e-12 && best.evaluation.inliers == 10);
    /// ```
    pub fn search<P: PointSet + ?Sized>(
        &self,
        points: &P,
        weights: Option<&[f64]>,
        rng: &mut GlmRng,
        state: &mut C::State,
    ) -> Result<ConsensusOutcome, FitError> {
        let max_trials = self.trials.check()?;
        let used = validate_positive(points, weights)?;
        self.cost.prepare(points, weights, state)?;
        let n = points.len();
        let mut best: Option<(Line, Evaluation, usize)> = None;
        let mut trials = 0;
        let mut finished = matches!(self.trials, Trials::Fixed(_));
        // The adaptive trial count m depends only on the best consensus so far: it is
        // recomputed when the best hypothesis changes, not at every trial.
        let mut needed = f64::INFINITY;
        while trials < max_trials {
            trials += 1;
            let (i, j) = self.selector.select(n, rng);
            let (pi, pj) = (points.xy(i), points.xy(j));
            let Ok(line) = Line::through_points(Point2::new(pi.0, pi.1), Point2::new(pj.0, pj.1))
            else {
                continue; // coincident sample: no hypothesis
            };
            let ev = self.cost.evaluate(&line, points, weights, state);
            if best.is_none_or(|(_, b, _)| ev.cost < b.cost) {
                best = Some((line, ev, trials));
                if let Trials::Adaptive { probability, .. } = self.trials {
                    let eps = 1.0 - ev.inliers as f64 / used as f64;
                    needed = adaptive_trial_count(probability, eps, LINE_SAMPLE_SIZE).ceil();
                }
            }
            if let Trials::Adaptive { min_trials, .. } = self.trials
                && trials >= min_trials
                && (trials as f64) >= needed
            {
                finished = true;
                break;
            }
        }
        let (line, evaluation, best_trial) =
            best.ok_or(FitError::Degenerate("every sample had coincident points"))?;
        if !self.cost.accepts(&evaluation, state, trials) {
            return Err(FitError::NoConsensus(
                "the best hypothesis fails the cost's acceptance test",
            ));
        }
        Ok(ConsensusOutcome {
            line,
            evaluation,
            trials,
            best_trial,
            finished,
        })
    }

    /// [`SampleConsensus::search`] followed by the refinement, reusing `state`.
    ///
    /// ```
    /// use glm_fit::{Mlesac, Point2};
    /// let pts: Vec<_> = (0..10).map(|i| Point2::new(i as f64 * 0.1, -1.0)).collect();
    /// let mut state = Default::default();
    /// let fit = Mlesac::default().fit_with(&pts, None, &mut glm_fit::rng_from_seed(0), &mut state).unwrap();
    /// assert!((fit.line.r() - 1.0).abs() < 1e-12);
    /// ```
    pub fn fit_with(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        rng: &mut GlmRng,
        state: &mut C::State,
    ) -> Result<LineFit, FitError> {
        let best = self.search(points, weights, rng, state)?;
        let mut fit = refine(&self.refinement, points, weights, &best)?;
        fit.iterations = best.trials;
        fit.converged = best.finished;
        Ok(fit)
    }
}

impl<C, S> LineEstimator for SampleConsensus<C, S>
where
    C: ConsensusCost,
    S: SampleSelector,
{
    fn fit(
        &self,
        points: &[Point2],
        weights: Option<&[f64]>,
        rng: &mut GlmRng,
    ) -> Result<LineFit, FitError> {
        let mut state = C::State::default();
        self.fit_with(points, weights, rng, &mut state)
    }
}
