//! WSAC-GE, window sample consensus with global evaluation (SPEC §2.6, thesis
//! §4.2–4.6, algorithms 11–13).
//!
//! # Incremental map score
//! The map is the Tukey weight matrix `W_ij = w_T(e(p_i, Θ_j)/σ)` (a row per line;
//! the segment penalty is applied to a row before it enters). With column sums
//! `s_i = Σ_j W_ij` and `d(s) = s` when `s ≥ t_c`, `d(s) = 1` when `0 < s < t_c`, the
//! normalised correspondences are `c_ij = W_ij / d(s_i)`, the consensus
//! `h_j = Σ_i c_ij` and the score `H = Σ_j h_j²`.
//!
//! Adding a row q changes `s_i` only where `q_i > 0`; writing
//! `δ_i = 1/d(s_i + q_i) − 1/d(s_i)`, every existing line changes by
//! `Δh_j = Σ_{i: q_i > 0} W_ij δ_i`, and the new line has `h = Σ_i q_i / d(s_i + q_i)`,
//! so `H' = H + h² + Σ_j ((h_j + Δh_j)² − h_j²)`. Only the lines that have weight at
//! the points the row touches appear in that sum: a per-point bit mask lists them, so
//! a test costs O(n) to compute the row plus O(Σ_{i: q_i>0} l_i), `l_i` the lines
//! with weight at point i (one or two in practice; at worst O(n·l)). Removal is the
//! same with `s_i − W_ij`. Column sums are recomputed from their (few) terms on every
//! change, so they do not drift; `h_j` are updated by the exact increments.
use super::refine::{Refined, refine_tukey};
use super::{
    RefineOptions, WsacOptionsError, check, check_shared_options, cut_see_through, cut_segments,
    dist, flag_steps, piece_ends, precise, push_piece, push_pieces, tukey_unit,
};
use crate::post::Nf;
use crate::{Extractor, LineMap, Scan, SldOptions};
use glm_fit::{GlmRng, Line, LineSimilarity, TUKEY_K};
use rand::RngExt;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::ops::Range;

/// Most lines a WSAC-GE map holds at once (one bit per line in a `u64`); an addition
/// test is skipped while the map is full. Scans of 361 beams have far fewer lines.
pub const MAX_LINES: usize = 64;

/// How WSAC-GE proposes a new line for the addition test (SPEC §2.6, thesis §4.5).
///
/// ```
/// use glm_extract::Hypotheses;
/// assert!(matches!(Hypotheses::default(), Hypotheses::Points { .. }));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Hypotheses {
    /// Algorithm 12: k₁ uniform over the valid points, k₂ = round(N(k₁, σ_k))
    /// clamped to the valid points, k₂ ≠ k₁; the line through p_k₁ and p_k₂.
    Points {
        /// σ_k, in valid points (beams that returned). Default 8.
        sigma_k: f64,
    },
    /// Thesis §4.5.2: a random start, `window` consecutive valid points, and the best
    /// MSAC line of `trials` random pairs in that window.
    Window {
        /// t_l, points in the window. Default 10.
        window: usize,
        /// Random pairs tried in the window. Default 20.
        trials: usize,
        /// MSAC threshold t (m): cost Σ min(e², t²). Default 0.06 m (3σ).
        threshold: f64,
    },
}

impl Default for Hypotheses {
    fn default() -> Self {
        Hypotheses::Points { sigma_k: 8.0 }
    }
}

impl Hypotheses {
    /// The static-window generator with its defaults.
    ///
    /// ```
    /// assert!(matches!(glm_extract::Hypotheses::window(), glm_extract::Hypotheses::Window { window: 10, .. }));
    /// ```
    pub fn window() -> Hypotheses {
        Hypotheses::Window {
            window: 10,
            trials: 20,
            threshold: 0.06,
        }
    }
}

/// Options of [`WsacGe`]; defaults from SPEC §2.6 where it gives them (t_c = 1,
/// N_min = 5 cm, k_p = 0.5, penalty on, point hypotheses). Lengths in metres.
///
/// ```
/// let o = glm_extract::WsacGeOptions::default();
/// assert_eq!((o.t_c, o.penalty_min_length, o.penalty_factor), (1.0, 0.05, 0.5));
/// assert_eq!((o.step_window, o.step_sigmas), (12, 4.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WsacGeOptions {
    /// σ: sensor noise (m) scaling residuals in the Tukey weights. Default 0.02 m.
    pub sigma: f64,
    /// k: Beaton–Tukey constant (in units of σ). Default 4.685.
    pub tukey_k: f64,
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
    /// SLD parameters of the segment penalty and of `split_segments`.
    /// Default [`SldOptions::default`].
    pub sld: SldOptions,
    /// λ (rad), the worst incidence the sensor still reads is 90° − λ: consecutive
    /// members of a row segment are also cut when farther apart than a surface at
    /// incidence ≤ 90° − λ allows, and two-point hypotheses the sensor would see
    /// beyond that incidence are drawn again (as
    /// [`WsacOptions::min_grazing_angle`](crate::WsacOptions::min_grazing_angle)). 0
    /// disables both. Default 10° (SPEC §2.2's λ for ABD).
    pub min_grazing_angle: f64,
    /// Beyond the thesis, as
    /// [`WsacOptions::step_window`](crate::WsacOptions::step_window): runs of this many
    /// consecutive points of a final line whose mean residual is off by more than
    /// `step_sigmas · σ / √step_window` leave the line (unassociated) before it is
    /// refined and reported. Fewer than 2 disables. Default 12.
    pub step_window: usize,
    /// z-score of the step test; ∞ disables. Default 4.
    pub step_sigmas: f64,
    /// Beyond the thesis: final lines with a larger α standard deviation (rad) are
    /// not reported. Default ∞.
    pub max_alpha_std: f64,
    /// Beyond the thesis: final lines with a larger r standard deviation (m) are not
    /// reported. Default 0.03 m.
    pub max_r_std: f64,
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
    /// The similarity used by `reject_similar`. Default [`LineSimilarity::default`]
    /// (3°, 5 cm, a_min 0.5).
    pub similarity: LineSimilarity,
    /// IRLS refinement of the final lines.
    pub refine: RefineOptions,
    /// With `split_segments`: smallest reported segment, in points. Default 5.
    pub min_segment_points: usize,
    /// With `split_segments`: shortest reported segment (m, first to last point).
    /// Default 0.10 m.
    pub min_segment_length: f64,
    /// Lines left with fewer points after the final association are dropped.
    /// Default 2 (SPEC §2.6).
    pub min_points: usize,
    /// Beyond the thesis: report each SLD segment of a final line as its own map
    /// line, with the parameters of the whole line; segments with fewer than
    /// `min_segment_points` points or shorter than `min_segment_length` are left
    /// unassociated. Default true.
    pub split_segments: bool,
    /// Beyond the thesis: association–refinement passes of the final stage (≥ 1).
    /// Pass 1 is the thesis's: each point goes to the line of largest c_ij and each
    /// line is refined by IRLS from its two-point hypothesis. Every further pass
    /// re-associates each valid point to the *refined* line nearest to it, if within
    /// `regather_band`, drops the points of that line's SLD segments that could not be
    /// reported (fewer than `min_segment_points`, shorter than `min_segment_length`,
    /// sparser than `penalty_min_density`) from its fit, and refines again — WSAC's
    /// gather–prune–refine passes (see [`WsacOptions::passes`](crate::WsacOptions::passes)).
    /// The hypothesis that won H is a noisy two-point line whose Tukey reach (kσ ≈
    /// 9.4 cm) takes points of neighbouring surfaces and misses the far end of a
    /// long wall; the refined line does neither. Stops early when no association
    /// changes. 1 is the thesis's literal algorithm. Default 5 (chosen on tuning seeds
    /// 12345, 2024 and 99: 3 → 5 lowers the mean |Δr| by about 0.15 mm, 8 adds little).
    pub passes: usize,
    /// Half-width (m) of the band of a refined line in which passes ≥ 2 gather its
    /// points. Default 0.06 m (3σ, as WSAC's `band`).
    pub regather_band: f64,
    /// Beyond the thesis: from the second pass on, a refined line similar (app. B,
    /// `similarity`) to a refined line with more points is dropped before
    /// re-association, so that one wall held by two map rows (hypotheses that
    /// crossed it at a small angle, each taking the part nearer to it) is fitted
    /// once on all its points. Default true.
    pub merge_similar: bool,
    /// Beyond the thesis: the segments of a refined line are also cut between
    /// consecutive points that skip a valid reading lying beyond the line by more
    /// than this (m): a beam saw through the line there (see
    /// [`WsacOptions::see_through_margin`](crate::WsacOptions::see_through_margin)).
    /// ∞ disables. Default 0.12 m (6σ).
    pub see_through_margin: f64,
}

impl Default for WsacGeOptions {
    fn default() -> Self {
        WsacGeOptions {
            sigma: 0.02,
            tukey_k: TUKEY_K,
            t_c: 1.0,
            max_failures: 50,
            max_iterations: 20_000,
            hypotheses: Hypotheses::default(),
            penalty: true,
            sld: SldOptions::default(),
            min_grazing_angle: 10f64.to_radians(),
            max_alpha_std: f64::INFINITY,
            max_r_std: 0.03,
            penalty_min_points: 3,
            penalty_min_length: 0.05,
            penalty_factor: 0.5,
            penalty_min_density: 0.3,
            reject_similar: true,
            similarity: LineSimilarity::default(),
            refine: RefineOptions::default(),
            min_points: 2,
            min_segment_points: 5,
            min_segment_length: 0.10,
            split_segments: true,
            passes: 5,
            regather_band: 0.06,
            merge_similar: true,
            see_through_margin: 0.12,
            step_window: 12,
            step_sigmas: 4.0,
        }
    }
}

impl WsacGeOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let mut o = glm_extract::WsacGeOptions::default();
    /// assert!(o.validate().is_ok());
    /// o.penalty_factor = 1.5;
    /// assert!(o.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), WsacOptionsError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        check_shared_options!(self)?;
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

/// Which test of algorithm 11 a [`GeTestRecord`] describes.
///
/// ```
/// assert_ne!(glm_extract::GeTestKind::Addition, glm_extract::GeTestKind::Removal);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum GeTestKind {
    /// M' = M ∪ {Θ}.
    Addition,
    /// M' = M − {Θ_j}.
    Removal,
}

/// One evaluated test of a WSAC-GE run, as reported by
/// [`WsacGe::extract_observed`] (hypotheses rejected as similar are not evaluated
/// and not reported).
///
/// ```
/// use glm_extract::{Scan, WsacGe, LineMap};
/// use glm_fit::{Point2, rng_from_seed};
/// let pts: Vec<_> = (0..40).map(|i| Point2::new(2.0, -0.4 + 0.02 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut h = Vec::new();
/// WsacGe::default().extract_observed(&scan, &mut rng_from_seed(3), &mut LineMap::new(), &mut |t| h.push(t.h_after));
/// assert!(h.windows(2).all(|w| w[1] >= w[0]));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GeTestRecord {
    /// Addition or removal.
    pub kind: GeTestKind,
    /// The hypothesis (addition) or the line tested for removal, as it sits in the
    /// map (before the final refinement).
    pub line: Line,
    /// Whether M' replaced M.
    pub accepted: bool,
    /// H(M) before the test (incrementally maintained).
    pub h_before: f64,
    /// H(M'), computed incrementally.
    pub h_candidate: f64,
    /// H of the map after the test.
    pub h_after: f64,
}

/// WSAC-GE (SPEC §2.6, thesis algorithms 11–13): random addition and removal tests
/// of lines that maximise the map score H = Σ_j h_j², then association of each point
/// to its line of largest correspondence and IRLS (Tukey) refinement.
///
/// ```
/// use glm_extract::{Extractor, Scan, WsacGe};
/// use glm_fit::{Point2, rng_from_seed};
/// // Two walls of a corner.
/// let mut pts: Vec<_> = (0..50).map(|i| Point2::new(2.0, -1.0 + 0.04 * i as f64)).collect();
/// pts.extend((1..50).map(|i| Point2::new(2.0 - 0.04 * i as f64, 1.0)));
/// let scan = Scan::from_points(&pts).unwrap();
/// let map = WsacGe::default().extract(&scan, &mut rng_from_seed(5));
/// assert_eq!(map.len(), 2);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WsacGe {
    options: WsacGeOptions,
    name: String,
}

impl Default for WsacGe {
    fn default() -> Self {
        WsacGe {
            options: WsacGeOptions::default(),
            name: "wsac-ge".to_string(),
        }
    }
}

#[derive(Default)]
struct GeScratch {
    // Compact valid points.
    px: Vec<f64>,
    py: Vec<f64>,
    sidx: Vec<usize>,
    // The scan is a full turn (its last reading neighbours its first).
    wraps: bool,
    // W, point-major: wd[i * MAX_LINES + j].
    wd: Vec<f64>,
    mask: Vec<u64>,
    s: Vec<f64>,
    rows: Vec<Vec<u32>>,
    hyps: Vec<Nf>,
    lines: Vec<Line>,
    h: Vec<f64>,
    active: u64,
    score: f64,
    // Candidate row.
    q_idx: Vec<u32>,
    q_w: Vec<f64>,
    members: Vec<usize>,
    segs: Vec<Range<usize>>,
    tmp: Vec<Range<usize>>,
    // Final association.
    assign: Vec<u8>,
    bucket: Vec<usize>,
    kept: Vec<usize>,
    flags: Vec<usize>,
    resid: Vec<f64>,
    // Refined line of each map row (final stage), as (cos α, sin α, r) too.
    fits: Vec<Option<Refined>>,
    fit_h: Vec<Nf>,
}

thread_local! {
    static GE_SCRATCH: RefCell<GeScratch> = RefCell::new(GeScratch::default());
}

/// The normaliser 1/d(s) of eq. 4.2 (0 where s = 0: no line has weight there).
#[inline]
fn inv_d(s: f64, t_c: f64) -> f64 {
    if s <= 0.0 {
        0.0
    } else if s >= t_c {
        1.0 / s
    } else {
        1.0
    }
}

/// The result of evaluating a test incrementally.
struct Delta {
    h_new: f64,
    score: f64,
    touched: u64,
    dh: [f64; MAX_LINES],
}

impl GeScratch {
    fn reset(&mut self, scan: &Scan) {
        // Zero what the previous run left in W (its active rows).
        self.clear_rows();
        self.px.clear();
        self.py.clear();
        self.sidx.clear();
        self.wraps = scan.wraps_around();
        for &i in scan.valid_indices() {
            self.px.push(scan.x()[i]);
            self.py.push(scan.y()[i]);
            self.sidx.push(i);
        }
        let n = self.sidx.len();
        // W is all zeros here (rows are cleared on removal and by `clear_rows`
        // above), so it only has to grow.
        if self.wd.len() < n * MAX_LINES {
            self.wd.resize(n * MAX_LINES, 0.0);
        }
        self.mask.clear();
        self.mask.resize(n, 0);
        self.s.clear();
        self.s.resize(n, 0.0);
        if self.rows.len() < MAX_LINES {
            self.rows.resize_with(MAX_LINES, Vec::new);
        }
        self.hyps.clear();
        self.hyps.resize(MAX_LINES, Nf::of(&Line::new(0.0, 0.0)));
        self.lines.clear();
        self.lines.resize(MAX_LINES, Line::new(0.0, 0.0));
        self.h.clear();
        self.h.resize(MAX_LINES, 0.0);
        self.active = 0;
        self.score = 0.0;
    }

    /// Zeroes the rows still in W (keeps W all zeros between runs).
    fn clear_rows(&mut self) {
        let mut m = self.active;
        while m != 0 {
            let j = m.trailing_zeros() as usize;
            m &= m - 1;
            for &i in &self.rows[j] {
                self.wd[i as usize * MAX_LINES + j] = 0.0;
            }
        }
        self.active = 0;
    }

    /// Column sum of point i from its terms (no drift).
    #[inline]
    fn column_sum(&self, i: usize, mask: u64) -> f64 {
        let col = &self.wd[i * MAX_LINES..(i + 1) * MAX_LINES];
        let mut m = mask;
        let mut s = 0.0;
        while m != 0 {
            let b = m.trailing_zeros() as usize;
            m &= m - 1;
            s += col[b];
        }
        s
    }

    /// ΔH of adding the candidate row (q_idx, q_w).
    fn eval_add(&self, t_c: f64) -> Delta {
        let mut d = Delta {
            h_new: 0.0,
            score: 0.0,
            touched: 0,
            dh: [0.0; MAX_LINES],
        };
        for (&i, &q) in self.q_idx.iter().zip(&self.q_w) {
            let i = i as usize;
            let s = self.s[i];
            let inv_new = inv_d(s + q, t_c);
            d.h_new += q * inv_new;
            let m = self.mask[i];
            if m != 0 {
                self.spread(&mut d, i, m, inv_new - inv_d(s, t_c));
            }
        }
        d.score = self.score + d.h_new * d.h_new + self.score_change(&d);
        d
    }

    /// ΔH of removing line j.
    fn eval_remove(&self, j: usize, t_c: f64) -> Delta {
        let mut d = Delta {
            h_new: 0.0,
            score: 0.0,
            touched: 0,
            dh: [0.0; MAX_LINES],
        };
        let bit = 1u64 << j;
        for &i in &self.rows[j] {
            let i = i as usize;
            let m = self.mask[i] & !bit;
            if m != 0 {
                let s_new = self.column_sum(i, m);
                self.spread(&mut d, i, m, inv_d(s_new, t_c) - inv_d(self.s[i], t_c));
            }
        }
        d.score = self.score - self.h[j] * self.h[j] + self.score_change(&d);
        d
    }

    /// Adds `W_ij · delta` to Δh_j of every line j with weight at point i (mask `m`):
    /// the change of 1/d(s_i) reaches each of them.
    #[inline]
    fn spread(&self, d: &mut Delta, i: usize, m: u64, delta: f64) {
        let col = &self.wd[i * MAX_LINES..(i + 1) * MAX_LINES];
        let mut mm = m;
        while mm != 0 {
            let b = mm.trailing_zeros() as usize;
            mm &= mm - 1;
            d.dh[b] += col[b] * delta;
        }
        d.touched |= m;
    }

    fn score_change(&self, d: &Delta) -> f64 {
        let mut m = d.touched;
        let mut change = 0.0;
        while m != 0 {
            let b = m.trailing_zeros() as usize;
            m &= m - 1;
            change += d.dh[b] * (2.0 * self.h[b] + d.dh[b]);
        }
        change
    }

    fn apply_dh(&mut self, d: &Delta) {
        let mut m = d.touched;
        while m != 0 {
            let b = m.trailing_zeros() as usize;
            m &= m - 1;
            self.h[b] += d.dh[b];
        }
    }

    fn recompute_score(&mut self) {
        let mut m = self.active;
        let mut h2 = 0.0;
        while m != 0 {
            let b = m.trailing_zeros() as usize;
            m &= m - 1;
            h2 += self.h[b] * self.h[b];
        }
        self.score = h2;
    }

    fn commit_add(&mut self, j: usize, hyp: Nf, line: Line, d: &Delta) {
        let bit = 1u64 << j;
        for k in 0..self.q_idx.len() {
            let i = self.q_idx[k] as usize;
            self.wd[i * MAX_LINES + j] = self.q_w[k];
            self.mask[i] |= bit;
            self.s[i] = self.column_sum(i, self.mask[i]);
        }
        self.apply_dh(d);
        let mut row = std::mem::take(&mut self.rows[j]);
        row.clear();
        row.extend_from_slice(&self.q_idx);
        self.rows[j] = row;
        self.h[j] = d.h_new;
        self.hyps[j] = hyp;
        self.lines[j] = line;
        self.active |= bit;
        self.recompute_score();
    }

    fn commit_remove(&mut self, j: usize, d: &Delta) {
        let bit = 1u64 << j;
        let row = std::mem::take(&mut self.rows[j]);
        for &i in &row {
            let i = i as usize;
            self.wd[i * MAX_LINES + j] = 0.0;
            self.mask[i] &= !bit;
            self.s[i] = self.column_sum(i, self.mask[i]);
        }
        self.rows[j] = row;
        self.active &= !bit;
        self.h[j] = 0.0;
        self.apply_dh(d);
        self.recompute_score();
    }
}

impl WsacGe {
    /// WSAC-GE with the given options, named `"wsac-ge"`.
    ///
    /// ```
    /// let g = glm_extract::WsacGe::new(glm_extract::WsacGeOptions::default()).unwrap();
    /// assert!(g.options().penalty);
    /// ```
    pub fn new(options: WsacGeOptions) -> Result<WsacGe, WsacOptionsError> {
        WsacGe::named("wsac-ge", options)
    }

    /// WSAC-GE with the given options and registry name.
    ///
    /// ```
    /// use glm_extract::{Extractor, WsacGe, WsacGeOptions};
    /// let g = WsacGe::named("wsac-ge/no-penalty", WsacGeOptions { penalty: false, ..Default::default() }).unwrap();
    /// assert_eq!(g.name(), "wsac-ge/no-penalty");
    /// ```
    pub fn named(name: &str, options: WsacGeOptions) -> Result<WsacGe, WsacOptionsError> {
        options.validate()?;
        Ok(WsacGe {
            options,
            name: name.to_string(),
        })
    }

    /// The ablation `wsac-ge/window`: static-window hypotheses
    /// ([`Hypotheses::window`]), everything else default.
    ///
    /// ```
    /// use glm_extract::{Extractor, WsacGe};
    /// assert_eq!(WsacGe::window_ablation().name(), "wsac-ge/window");
    /// ```
    pub fn window_ablation() -> WsacGe {
        WsacGe {
            options: WsacGeOptions {
                hypotheses: Hypotheses::window(),
                ..WsacGeOptions::default()
            },
            name: "wsac-ge/window".to_string(),
        }
    }

    /// The ablation `wsac-ge/no-penalty`: no segment penalty.
    ///
    /// ```
    /// assert!(!glm_extract::WsacGe::no_penalty_ablation().options().penalty);
    /// ```
    pub fn no_penalty_ablation() -> WsacGe {
        WsacGe {
            options: WsacGeOptions {
                penalty: false,
                ..WsacGeOptions::default()
            },
            name: "wsac-ge/no-penalty".to_string(),
        }
    }

    /// The ablation `wsac-ge/no-similar`: hypotheses similar to a map line are
    /// evaluated like any other.
    ///
    /// ```
    /// assert!(!glm_extract::WsacGe::no_similar_ablation().options().reject_similar);
    /// ```
    pub fn no_similar_ablation() -> WsacGe {
        WsacGe {
            options: WsacGeOptions {
                reject_similar: false,
                ..WsacGeOptions::default()
            },
            name: "wsac-ge/no-similar".to_string(),
        }
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::WsacGe::default().options().t_c, 1.0);
    /// ```
    pub fn options(&self) -> &WsacGeOptions {
        &self.options
    }

    /// Like [`Extractor::extract_into`], calling `observer` after every evaluated
    /// addition or removal test (for replaying a run, e.g. to check the incremental
    /// score). Same seed, same map as `extract_into`.
    ///
    /// ```
    /// use glm_extract::{GeTestKind, LineMap, Scan, WsacGe};
    /// use glm_fit::{Point2, rng_from_seed};
    /// let pts: Vec<_> = (0..40).map(|i| Point2::new(2.0, -0.4 + 0.02 * i as f64)).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut added = 0;
    /// WsacGe::default().extract_observed(&scan, &mut rng_from_seed(3), &mut LineMap::new(),
    ///     &mut |t| if t.accepted && t.kind == GeTestKind::Addition { added += 1 });
    /// assert!(added >= 1);
    /// ```
    pub fn extract_observed(
        &self,
        scan: &Scan,
        rng: &mut GlmRng,
        out: &mut LineMap,
        observer: &mut dyn FnMut(&GeTestRecord),
    ) {
        self.extract_with(scan, rng, out, Some(observer));
    }

    fn extract_with(
        &self,
        scan: &Scan,
        rng: &mut GlmRng,
        out: &mut LineMap,
        observer: Option<&mut dyn FnMut(&GeTestRecord)>,
    ) {
        out.clear();
        GE_SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut sc) => self.run(scan, rng, out, &mut sc, observer),
            Err(_) => self.run(scan, rng, out, &mut GeScratch::default(), observer),
        });
        out.finish(scan);
    }

    /// Cuts `sc.bucket` (the points of line `j`, scan order) into `sc.segs`: SLD
    /// with the incidence bound, then the see-through cut against the refined line.
    fn cut_bucket(&self, scan: &Scan, sc: &mut GeScratch, j: usize) {
        let o = &self.options;
        cut_segments(
            scan,
            &sc.bucket,
            &o.sld,
            o.min_grazing_angle,
            o.sigma,
            &mut sc.segs,
            &mut sc.tmp,
        );
        cut_see_through(
            scan,
            &sc.bucket,
            &sc.fit_h[j],
            o.see_through_margin,
            &mut sc.segs,
            &mut sc.tmp,
        );
    }

    /// Whether a piece of a line (scan indices, scan order) is large enough to
    /// report: `min_points` and `min_segment_points` points, `min_segment_length`
    /// long and, with `dense`, filling `penalty_min_density` of the beams it spans.
    fn reportable(&self, scan: &Scan, piece: &[usize], dense: bool) -> bool {
        let o = &self.options;
        if piece.len() < o.min_points.max(o.min_segment_points).max(2) {
            return false;
        }
        let (ka, kb, beams) = piece_ends(scan, piece);
        let (a, b) = (piece[ka], piece[kb]);
        let (x, y) = (scan.x(), scan.y());
        dist(x[b] - x[a], y[b] - y[a]) >= o.min_segment_length
            && (!dense || piece.len() as f64 / beams as f64 >= o.penalty_min_density)
    }

    /// A hypothesis (algorithm 12 or the static window).
    fn hypothesis(&self, sc: &GeScratch, rng: &mut GlmRng) -> Option<Nf> {
        let n = sc.px.len();
        let (px, py) = (&sc.px, &sc.py);
        let sin2_lambda = self.options.min_grazing_angle.max(0.0).sin().powi(2);
        let grazing = |h: &Nf, a: usize, b: usize| {
            h.grazing(0.5 * (px[a] + px[b]), 0.5 * (py[a] + py[b]), sin2_lambda)
        };
        match self.options.hypotheses {
            Hypotheses::Points { sigma_k } => {
                // A pair the sensor would see at grazing incidence is drawn again
                // (a few times): it is not a hypothesis of a readable surface.
                for _ in 0..4 {
                    let k1 = rng.random_range(0..n);
                    let mut k2 = k1;
                    for _ in 0..8 {
                        let z: f64 = rng.sample(StandardNormal);
                        let k = (k1 as f64 + sigma_k * z).round();
                        // On a 360° scan the first readings' neighbours include the
                        // last ones: k₂ wraps around instead of being clamped.
                        k2 = if sc.wraps {
                            k.rem_euclid(n as f64) as usize
                        } else {
                            k.clamp(0.0, (n - 1) as f64) as usize
                        };
                        if k2 != k1 {
                            break;
                        }
                    }
                    if k2 == k1 {
                        k2 = if k1 + 1 < n { k1 + 1 } else { k1 - 1 };
                    }
                    let h = Nf::through(px[k1], py[k1], px[k2], py[k2])?;
                    if !grazing(&h, k1, k2) {
                        return Some(h);
                    }
                }
                None
            }
            Hypotheses::Window {
                window,
                trials,
                threshold,
            } => {
                let w = window.min(n);
                let start = rng.random_range(0..=n - w);
                let t2 = threshold * threshold;
                let mut best: Option<(Nf, f64)> = None;
                for _ in 0..trials {
                    let a = rng.random_range(0..w);
                    let mut b = rng.random_range(0..w - 1);
                    if b >= a {
                        b += 1;
                    }
                    let (a, b) = (start + a, start + b);
                    let Some(h) = Nf::through(px[a], py[a], px[b], py[b]) else {
                        continue;
                    };
                    if grazing(&h, a, b) {
                        continue;
                    }
                    let cost: f64 = (start..start + w)
                        .map(|i| h.signed(px[i], py[i]).powi(2).min(t2))
                        .sum();
                    if best.is_none_or(|(_, c)| cost < c) {
                        best = Some((h, cost));
                    }
                }
                best.map(|b| b.0)
            }
        }
    }

    /// The row of `hyp` (Tukey weights, then algorithm 13's penalty) into q_idx/q_w.
    fn build_row(&self, scan: &Scan, hyp: &Nf, sc: &mut GeScratch) {
        let o = &self.options;
        let inv_reach = 1.0 / (o.tukey_k * o.sigma);
        sc.q_idx.clear();
        sc.q_w.clear();
        for (i, (&x, &y)) in sc.px.iter().zip(&sc.py).enumerate() {
            let u = hyp.signed(x, y) * inv_reach;
            if u * u < 1.0 {
                let w = tukey_unit(u);
                if w > 0.0 {
                    sc.q_idx.push(i as u32);
                    sc.q_w.push(w);
                }
            }
        }
        if !o.penalty || sc.q_idx.is_empty() {
            return;
        }
        sc.members.clear();
        sc.members
            .extend(sc.q_idx.iter().map(|&i| sc.sidx[i as usize]));
        cut_segments(
            scan,
            &sc.members,
            &o.sld,
            o.min_grazing_angle,
            o.sigma,
            &mut sc.segs,
            &mut sc.tmp,
        );
        for seg in &sc.segs {
            let (ka, kb, beams) = piece_ends(scan, &sc.members[seg.clone()]);
            let (a, b) = (
                sc.q_idx[seg.start + ka] as usize,
                sc.q_idx[seg.start + kb] as usize,
            );
            let beams = beams as f64;
            let factor = if seg.len() < o.penalty_min_points
                || (seg.len() as f64) < o.penalty_min_density * beams
            {
                0.0
            } else {
                let len = dist(sc.px[b] - sc.px[a], sc.py[b] - sc.py[a]);
                if len < o.penalty_min_length {
                    o.penalty_factor
                } else {
                    continue;
                }
            };
            for w in &mut sc.q_w[seg.clone()] {
                *w *= factor;
            }
        }
        // Keep the row sparse: drop the zeroed points.
        let mut k = 0;
        for t in 0..sc.q_idx.len() {
            if sc.q_w[t] > 0.0 {
                sc.q_idx[k] = sc.q_idx[t];
                sc.q_w[k] = sc.q_w[t];
                k += 1;
            }
        }
        sc.q_idx.truncate(k);
        sc.q_w.truncate(k);
    }

    fn run(
        &self,
        scan: &Scan,
        rng: &mut GlmRng,
        out: &mut LineMap,
        sc: &mut GeScratch,
        mut observer: Option<&mut dyn FnMut(&GeTestRecord)>,
    ) {
        let o = &self.options;
        sc.reset(scan);
        let n = sc.px.len();
        if n < 2 {
            return;
        }
        // Accept only a real improvement, not rounding noise.
        let better = |new: f64, old: f64| new > old + 1e-12 * old.max(1.0);
        let mut failures = 0;
        let mut iterations = 0;
        while failures < o.max_failures && iterations < o.max_iterations {
            iterations += 1;
            // (a) Addition test.
            if sc.active != u64::MAX
                && let Some(hyp) = self.hypothesis(sc, rng)
            {
                let line = hyp.line();
                let similar = o.reject_similar && {
                    // a ≥ a_min ⇔ (c_α Δα)² + (c_r Δr)² ≤ 1/a_min − 1: lines whose r
                    // differ too much in both representations are rejected cheaply.
                    let sim = &o.similarity;
                    let max_cost = 1.0 / sim.min_similarity - 1.0;
                    let mut m = sc.active;
                    let mut found = false;
                    while m != 0 && !found {
                        let b = m.trailing_zeros() as usize;
                        m &= m - 1;
                        let other = &sc.lines[b];
                        let direct = sim.c_r * (line.r() - other.r());
                        let flipped = sim.c_r * (line.r() + other.r());
                        if sim.min_similarity > 0.0
                            && direct * direct > max_cost
                            && flipped * flipped > max_cost
                        {
                            continue;
                        }
                        found = sim.are_similar(&line, other);
                    }
                    found
                };
                if !similar {
                    self.build_row(scan, &hyp, sc);
                    if !sc.q_idx.is_empty() {
                        let d = sc.eval_add(o.t_c);
                        let before = sc.score;
                        let accepted = better(d.score, before);
                        if accepted {
                            let j = (!sc.active).trailing_zeros() as usize;
                            sc.commit_add(j, hyp, line, &d);
                            failures = 0;
                        }
                        if let Some(f) = observer.as_mut() {
                            f(&GeTestRecord {
                                kind: GeTestKind::Addition,
                                line,
                                accepted,
                                h_before: before,
                                h_candidate: d.score,
                                h_after: sc.score,
                            });
                        }
                    }
                }
            }
            // (b) Removal test.
            let count = sc.active.count_ones();
            if count > 0 {
                let pick = rng.random_range(0..count);
                let mut m = sc.active;
                for _ in 0..pick {
                    m &= m - 1;
                }
                let j = m.trailing_zeros() as usize;
                let d = sc.eval_remove(j, o.t_c);
                let before = sc.score;
                let accepted = better(d.score, before);
                let line = sc.lines[j];
                if accepted {
                    sc.commit_remove(j, &d);
                    failures = 0;
                }
                if let Some(f) = observer.as_mut() {
                    f(&GeTestRecord {
                        kind: GeTestKind::Removal,
                        line,
                        accepted,
                        h_before: before,
                        h_candidate: d.score,
                        h_after: sc.score,
                    });
                }
            }
            // (c)
            failures += 1;
        }
        self.finish(scan, sc, out);
    }

    /// Steps 3–4: association by the largest c_ij (= largest W_ij, the normaliser is
    /// per point), IRLS refinement, lines with fewer than `min_points` dropped; then
    /// (passes ≥ 2) re-association to the nearest refined line within
    /// `regather_band`, pruning of unreportable segments and refinement again.
    fn finish(&self, scan: &Scan, sc: &mut GeScratch, out: &mut LineMap) {
        let o = &self.options;
        let n = sc.px.len();
        const NONE: u8 = u8::MAX;
        sc.assign.clear();
        sc.assign.resize(n, NONE);
        for i in 0..n {
            let mut m = sc.mask[i];
            let col = &sc.wd[i * MAX_LINES..(i + 1) * MAX_LINES];
            let mut best = (NONE, 0.0);
            while m != 0 {
                let b = m.trailing_zeros() as usize;
                m &= m - 1;
                if col[b] > best.1 {
                    best = (b as u8, col[b]);
                }
            }
            sc.assign[i] = best.0;
        }
        let (x, y) = (scan.x(), scan.y());
        sc.fits.clear();
        sc.fits.resize(MAX_LINES, None);
        sc.fit_h.clear();
        sc.fit_h.resize(MAX_LINES, Nf::of(&Line::new(0.0, 0.0)));
        let min_points = o.min_points.max(2);
        let mut fitted = 0u64;
        let mut count = [0usize; MAX_LINES];
        for pass in 0..o.passes {
            if pass > 0 && o.merge_similar {
                // Refined lines similar (app. B) to one with more points are dropped:
                // their points go to it on re-association.
                let mut m = fitted;
                while m != 0 {
                    let j = m.trailing_zeros() as usize;
                    m &= m - 1;
                    let Some(a) = sc.fits[j] else { continue };
                    let mut rest = m;
                    while rest != 0 {
                        let k = rest.trailing_zeros() as usize;
                        rest &= rest - 1;
                        let Some(b) = sc.fits[k] else { continue };
                        if o.similarity.are_similar(&a.line, &b.line) {
                            if count[k] <= count[j] {
                                fitted &= !(1 << k);
                                m &= !(1 << k);
                            } else {
                                fitted &= !(1 << j);
                                break;
                            }
                        }
                    }
                }
            }
            if pass > 0 {
                // Re-associate every valid point to the nearest refined line.
                let mut moved = false;
                for i in 0..n {
                    let mut best = (NONE, o.regather_band);
                    let mut m = fitted;
                    while m != 0 {
                        let j = m.trailing_zeros() as usize;
                        m &= m - 1;
                        let e = sc.fit_h[j].signed(sc.px[i], sc.py[i]).abs();
                        if e < best.1 {
                            best = (j as u8, e);
                        }
                    }
                    moved |= sc.assign[i] != best.0;
                    sc.assign[i] = best.0;
                }
                if !moved {
                    break;
                }
            }
            let lines = if pass == 0 { sc.active } else { fitted };
            fitted = 0;
            let mut m = lines;
            while m != 0 {
                let j = m.trailing_zeros() as usize;
                m &= m - 1;
                sc.bucket.clear();
                for i in 0..n {
                    if sc.assign[i] as usize == j {
                        sc.bucket.push(sc.sidx[i]);
                    }
                }
                let previous = sc.fits[j].map(|r| r.line);
                sc.fits[j] = None;
                if sc.bucket.len() < min_points {
                    continue;
                }
                let start = if pass == 0 {
                    sc.lines[j]
                } else {
                    // Fit only the points of segments that can be reported.
                    self.cut_bucket(scan, sc, j);
                    sc.kept.clear();
                    for seg in &sc.segs {
                        let piece = &sc.bucket[seg.clone()];
                        if self.reportable(scan, piece, true) {
                            sc.kept.extend_from_slice(piece);
                        }
                    }
                    if sc.kept.len() < min_points {
                        continue;
                    }
                    std::mem::swap(&mut sc.bucket, &mut sc.kept);
                    match previous {
                        Some(l) => l,
                        None => continue,
                    }
                };
                let Some(r) = refine_tukey(
                    x,
                    y,
                    &sc.bucket,
                    start,
                    o.sigma,
                    o.tukey_k,
                    &o.refine,
                    &mut sc.resid,
                ) else {
                    continue;
                };
                sc.fit_h[j] = Nf::of(&r.line);
                sc.fits[j] = Some(r);
                count[j] = sc.bucket.len();
                fitted |= 1 << j;
            }
        }
        let mut m = fitted;
        while m != 0 {
            let j = m.trailing_zeros() as usize;
            m &= m - 1;
            let Some(r) = sc.fits[j] else {
                continue;
            };
            sc.bucket.clear();
            for i in 0..n {
                if sc.assign[i] as usize == j {
                    sc.bucket.push(sc.sidx[i]);
                }
            }
            if sc.bucket.len() < min_points {
                continue;
            }
            if !precise(&r.covariance, o.max_alpha_std, o.max_r_std) {
                continue;
            }
            let mut r = r;
            if o.step_window >= 2 && o.step_sigmas.is_finite() {
                // Beyond the thesis, as WSAC: runs of points off the refined line as a
                // group (a recessed door) leave it; the line is refined without them.
                self.cut_bucket(scan, sc, j);
                let off = flag_steps(
                    scan,
                    &sc.bucket,
                    &sc.segs,
                    &sc.fit_h[j],
                    o.step_window,
                    o.step_sigmas * o.sigma,
                    &mut sc.flags,
                );
                if off > 0 {
                    sc.kept.clear();
                    sc.kept.extend(
                        sc.bucket
                            .iter()
                            .zip(&sc.flags)
                            .filter(|p| *p.1 == 0)
                            .map(|p| *p.0),
                    );
                    std::mem::swap(&mut sc.bucket, &mut sc.kept);
                    if sc.bucket.len() < min_points {
                        continue;
                    }
                    let Some(again) = refine_tukey(
                        x,
                        y,
                        &sc.bucket,
                        r.line,
                        o.sigma,
                        o.tukey_k,
                        &o.refine,
                        &mut sc.resid,
                    ) else {
                        continue;
                    };
                    if !precise(&again.covariance, o.max_alpha_std, o.max_r_std) {
                        continue;
                    }
                    r = again;
                    sc.fit_h[j] = Nf::of(&r.line);
                }
            }
            if o.split_segments {
                self.cut_bucket(scan, sc, j);
                if sc.segs.len() > 1 {
                    // Every segment carries the parameters of the whole line; stray
                    // pieces smaller than a penalty segment are left unassociated.
                    let bucket = &sc.bucket;
                    push_pieces(
                        scan,
                        out,
                        r.line,
                        r.covariance,
                        bucket,
                        &sc.segs,
                        &o.sld,
                        |seg| self.reportable(scan, &bucket[seg.clone()], false),
                    );
                    continue;
                }
            }
            push_piece(scan, out, r.line, r.covariance, &sc.bucket);
        }
    }
}

impl Extractor for WsacGe {
    fn name(&self) -> &str {
        &self.name
    }

    fn extract_into(&self, scan: &Scan, rng: &mut GlmRng, out: &mut LineMap) {
        self.extract_with(scan, rng, out, None);
    }
}
