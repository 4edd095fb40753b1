//! Options of WSAC-GE (SPEC §2.6).
use super::Hypotheses;
use crate::OptionsError;
use crate::wsac::{WsacCommon, check};
use glm_fit::LineSimilarity;
use serde::{Deserialize, Serialize};

/// Options of [`WsacGe`](crate::WsacGe); defaults from SPEC §2.6 where it gives them
/// (t_c = 1, N_min = 5 cm, k_p = 0.5, penalty on, point hypotheses). Lengths in
/// metres.
///
/// The shared options ([`WsacCommon`]) mean for WSAC-GE:
/// - `passes` (default 5, chosen on tuning seeds 12345, 2024 and 99: 3 → 5 lowers the
///   mean |Δr| by about 0.15 mm, 8 adds little): beyond the thesis, the
///   association–refinement passes of the final stage (≥ 1). Pass 1 is the thesis's:
///   each point goes to the line of largest c_ij and each line is refined by IRLS
///   from its two-point hypothesis. Every further pass re-associates each valid point
///   to the *refined* line nearest to it, if within `regather_band`, drops the points
///   of that line's SLD segments that could not be reported (fewer than
///   `min_segment_points`, shorter than `min_segment_length`, sparser than
///   `penalty_min_density`) from its fit, and refines again, as WSAC's
///   gather–prune–refine passes. The hypothesis that won H is a noisy two-point line
///   whose Tukey reach (kσ ≈ 9.4 cm) takes points of neighbouring surfaces and misses
///   the far end of a long wall; the refined line does neither. Stops early when no
///   association changes. 1 is the thesis's literal algorithm.
/// - `min_segment_points`, `min_segment_length` (default 5 points, 0.10 m): with
///   `split_segments`, the smallest reported segment.
/// - `split_segments`: report each SLD segment of a final line as its own map line,
///   with the parameters of the whole line; smaller segments stay unassociated.
/// - `sld`: also the segments of the penalty (algorithm 13).
///
/// ```
/// let o = glm_extract::WsacGeOptions::default();
/// assert_eq!((o.t_c, o.penalty_min_length, o.penalty_factor), (1.0, 0.05, 0.5));
/// assert_eq!((o.common.step_window, o.common.step_sigmas), (12, 4.0));
/// assert_eq!((o.common.passes, o.common.min_segment_length), (5, 0.10));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WsacGeOptions {
    /// t_c: column sums below it are not normalised (eq. 4.2). Default 1.
    pub t_c: f64,
    /// n_t: the loop ends after this many consecutive iterations (one addition and
    /// one removal test each) without an accepted change. Default 50.
    pub max_failures: usize,
    /// Safety bound on the total number of iterations. Default 20 000.
    pub max_iterations: usize,
    /// Hypothesis generator. Default [`Hypotheses::Points`] with σ_k = 8.
    pub hypotheses: Hypotheses,
    /// Segment penalty (algorithm 13) on or off. Default on.
    pub penalty: bool,
    /// n_min: a row segment with fewer points gets c = 0. Default 3. (The thesis's
    /// "n_min = 1 for isolated points" counts with ≤; here n_min = 2 removes isolated
    /// points.)
    pub penalty_min_points: usize,
    /// N_min (m): a row segment whose first and last points are closer has its
    /// weights multiplied by `penalty_factor`. Default 0.05 m.
    pub penalty_min_length: f64,
    /// Beyond the thesis: a row segment whose points fill less than this fraction of
    /// the beams it spans gets c = 0 (see
    /// [`WsacOptions::min_segment_density`](crate::WsacOptions::min_segment_density)).
    /// 0 disables. Default 0.3.
    pub penalty_min_density: f64,
    /// k_p < 1: the penalty factor. Default 0.5.
    pub penalty_factor: f64,
    /// Reject a hypothesis similar (app. B) to a line of the map without evaluating
    /// H. Default on.
    pub reject_similar: bool,
    /// The similarity used by `reject_similar` and `merge_similar`. Default
    /// [`LineSimilarity::default`] (3°, 5 cm, a_min 0.5).
    pub similarity: LineSimilarity,
    /// Lines left with fewer points after the final association are dropped.
    /// Default 2 (SPEC §2.6).
    pub min_points: usize,
    /// Half-width (m) of the band of a refined line in which passes ≥ 2 gather its
    /// points. Default 0.06 m (3σ, as WSAC's `band`).
    pub regather_band: f64,
    /// Beyond the thesis: from the second pass on, a refined line similar (app. B,
    /// `similarity`) to a refined line with more points is dropped before
    /// re-association, so that one wall held by two map rows (hypotheses that
    /// crossed it at a small angle, each taking the part nearer to it) is fitted
    /// once on all its points. Default true.
    pub merge_similar: bool,
    /// The options shared with WSAC (noise, segments, passes, step test,
    /// refinement, reporting gates); see above for their meaning here.
    pub common: WsacCommon,
}

impl Default for WsacGeOptions {
    fn default() -> Self {
        WsacGeOptions {
            t_c: 1.0,
            max_failures: 50,
            max_iterations: 20_000,
            hypotheses: Hypotheses::default(),
            penalty: true,
            penalty_min_points: 3,
            penalty_min_length: 0.05,
            penalty_factor: 0.5,
            penalty_min_density: 0.3,
            reject_similar: true,
            similarity: LineSimilarity::default(),
            min_points: 2,
            regather_band: 0.06,
            merge_similar: true,
            common: WsacCommon {
                passes: 5,
                min_segment_length: 0.10,
                ..WsacCommon::default()
            },
        }
    }
}

impl WsacGeOptions {
    /// These options for `scan` under `common.sensor` (`regather_band` scales with
    /// σ), or `None` when they apply as given.
    pub(crate) fn for_scan(&self, scan: &crate::Scan) -> Option<WsacGeOptions> {
        let (common, s) = self.common.for_scan(scan)?;
        Some(WsacGeOptions {
            regather_band: self.regather_band * s,
            common,
            ..*self
        })
    }

    /// Checks every parameter's domain.
    ///
    /// ```
    /// let mut o = glm_extract::WsacGeOptions::default();
    /// assert!(o.validate().is_ok());
    /// o.penalty_factor = 1.5;
    /// assert!(o.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        self.common.validate().map_err(|e| e.within("common"))?;
        check(
            self.t_c.is_finite() && self.t_c >= 0.0,
            "t_c",
            "finite and non-negative",
        )?;
        check(self.max_failures >= 1, "max_failures", "at least 1")?;
        check(
            self.penalty_min_length.is_finite() && self.penalty_min_length >= 0.0,
            "penalty_min_length",
            "finite and non-negative",
        )?;
        check(
            self.penalty_factor.is_finite() && (0.0..=1.0).contains(&self.penalty_factor),
            "penalty_factor",
            "in [0, 1]",
        )?;
        check(
            self.regather_band.is_finite() && self.regather_band > 0.0,
            "regather_band",
            "finite and positive",
        )?;
        check(
            self.penalty_min_density.is_finite() && (0.0..=1.0).contains(&self.penalty_min_density),
            "penalty_min_density",
            "in [0, 1]",
        )?;
        match self.hypotheses {
            Hypotheses::Points { sigma_k } => {
                check(pos(sigma_k), "hypotheses.sigma_k", "finite and positive")
            }
            Hypotheses::Window {
                window,
                trials,
                threshold,
            } => {
                check(window >= 2, "hypotheses.window", "at least 2")?;
                check(trials >= 1, "hypotheses.trials", "at least 1")?;
                check(
                    pos(threshold),
                    "hypotheses.threshold",
                    "finite and positive",
                )
            }
        }
    }
}
