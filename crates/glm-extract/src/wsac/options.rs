//! Options of WSAC (SPEC §2.5) and the part WSAC-GE (SPEC §2.6) shares with it.
use super::{RefineOptions, SensorModel, check};
use crate::OptionsError;
use crate::Scan;
use crate::SldOptions;
use glm_fit::TUKEY_K;
use serde::{Deserialize, Serialize};

/// The options [`WsacOptions`] and [`WsacGeOptions`](crate::WsacGeOptions) share: the
/// noise model, segment cutting, gather–refine passes, the step test, refinement and
/// the reporting gates. Lengths in metres. `Default` gives WSAC's values;
/// [`WsacGeOptions::default`](crate::WsacGeOptions) changes `passes` (5) and
/// `min_segment_length` (0.10 m).
///
/// ```
/// let c = glm_extract::WsacCommon::default();
/// assert_eq!((c.sigma, c.passes, c.min_segment_length), (0.02, 3, 0.15));
/// assert_eq!((c.step_window, c.step_sigmas), (12, 4.0));
/// assert!(c.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WsacCommon {
    /// σ: sensor noise (m) that scales residuals in the Tukey weights. Default 0.02 m
    /// (SICK LMS209, SPEC vocabulary).
    pub sigma: f64,
    /// k: Beaton–Tukey constant (residuals in units of σ). Default 4.685 (95 %
    /// efficiency, SPEC §1.2).
    pub tukey_k: f64,
    /// SLD parameters for cutting a line's points into segments (SPEC §2.3); WSAC-GE
    /// also uses them in its segment penalty. Default [`SldOptions::default`] (k_d = 2
    /// beams, t_b = 0.25 m).
    pub sld: SldOptions,
    /// λ (rad), the worst incidence the sensor still reads is 90° − λ. Beyond the
    /// thesis, it is used twice: consecutive members of a segment are also cut when
    /// farther apart than a surface at incidence ≤ 90° − λ allows, and a two-point
    /// hypothesis the sensor would see beyond that incidence (a line nearly along the
    /// beams) is not tried (WSAC-GE draws it again). 0 disables both. Default 10°
    /// (SPEC §2.2's λ for ABD).
    pub min_grazing_angle: f64,
    /// Beyond the thesis: lines whose first-order standard deviation of α (rad)
    /// exceeds this are not reported. Default ∞.
    pub max_alpha_std: f64,
    /// Beyond the thesis: lines whose standard deviation of r (m, sensor frame)
    /// exceeds this are not reported; far, short, grazing segments have a long lever
    /// arm. Default 0.03 m.
    pub max_r_std: f64,
    /// Segments with fewer points are dropped (WSAC's gathered set) or not reported
    /// (WSAC-GE with `split_segments`). Default 5.
    pub min_segment_points: usize,
    /// Segments whose first and last points are closer (m) are dropped or not
    /// reported, as `min_segment_points`. Default 0.15 m (WSAC, chosen on a tuning
    /// seed; a 20 cm wall still passes), 0.10 m for WSAC-GE.
    pub min_segment_length: f64,
    /// Gather–prune–refine passes (≥ 1). WSAC: the thesis does one pass (gather with
    /// the local two-point line, prune, refine); further passes gather again with the
    /// refined line, stopping early when the set no longer changes, which recovers
    /// the far end of a wall the noisy local line missed. Default 3. WSAC-GE: the
    /// association–refinement passes of the final stage, see
    /// [`WsacGeOptions`](crate::WsacGeOptions); default 5.
    pub passes: usize,
    /// Beyond the thesis: a segment is also cut between consecutive members that
    /// skip a valid reading lying beyond the line by more than this (m, on the far
    /// side from the sensor): a beam saw through the line there, so there is an
    /// opening (a doorway seen at grazing incidence spans only a few beams, which
    /// SLD's k_d lets through, so one segment would span the collinear walls on both
    /// sides). Readings in front (occlusions) never cut. ∞ disables. Default 0.12 m
    /// (6σ: a wall reading beyond the line by 6σ is practically impossible).
    pub see_through_margin: f64,
    /// Beyond the thesis, with `step_sigmas`: after the final refinement, every run
    /// of this many consecutive members (points, within one segment) whose mean
    /// residual exceeds `step_sigmas · σ / √step_window` in magnitude is taken off the
    /// line — a surface a few cm in front of or behind it, such as a recessed door,
    /// that the band lets in and that would make one segment of three walls. The
    /// points stay unassociated (free for their own line) and the line is cut and
    /// refined again without them. Fewer than 2 disables. Default 12.
    pub step_window: usize,
    /// The z-score of the window mean that marks a run as off the line (see
    /// `step_window`); ∞ disables. Default 4 (about 6·10⁻⁵ of the windows of a
    /// straight wall with Gaussian noise σ; 2.3 cm with σ = 2 cm and 12 points).
    pub step_sigmas: f64,
    /// IRLS refinement options.
    pub refine: RefineOptions,
    /// Beyond the thesis: report each surviving SLD segment of a line as its own map
    /// line — with the parameters and covariance of the whole line, fitted on all its
    /// points — instead of one map line whose segment spans all of them (e.g. both
    /// sides of a doorway). Default true: segments are what SPEC §4 scores.
    pub split_segments: bool,
    /// Beyond the thesis: fit every reported piece on its own points only. Default
    /// false: the pieces of one line whose points all lie within the band of the
    /// refit of their union, and pass the step test against it, share that fit (and
    /// a `line_id`); any other piece gets its own fit. On the tuning seeds own fits
    /// of every piece make the short pieces far less precise (docs/algorithms.md,
    /// "Reported segments").
    pub own_piece_fits: bool,
    /// Beyond the thesis: how σ and the thresholds tied to it follow each scan
    /// ([`SensorModel`]). Default [`SensorModel::Fixed`]: the values above on every
    /// scan.
    #[serde(default)]
    pub sensor: SensorModel,
    /// Beyond the thesis: after reporting, every segment takes the free valid
    /// readings that follow its ends in scan order while they lie within the
    /// association band and SLD joins them, and the entries of its `line_id` are
    /// refitted together, kept only when every point stays within the band and
    /// passes the step test (docs/algorithms.md, "Growing reported segments").
    /// Default false: on the logs' tuning pairs it changes repeatability by −0.01
    /// to +0.002 (`glm-eval repeat`).
    #[serde(default)]
    pub grow_ends: bool,
}

impl Default for WsacCommon {
    fn default() -> Self {
        WsacCommon {
            sigma: 0.02,
            tukey_k: TUKEY_K,
            sld: SldOptions::default(),
            min_grazing_angle: 10f64.to_radians(),
            max_alpha_std: f64::INFINITY,
            max_r_std: 0.03,
            min_segment_points: 5,
            min_segment_length: 0.15,
            passes: 3,
            see_through_margin: 0.12,
            step_window: 12,
            step_sigmas: 4.0,
            refine: RefineOptions::default(),
            split_segments: true,
            own_piece_fits: false,
            sensor: SensorModel::Fixed,
            grow_ends: false,
        }
    }
}

impl WsacCommon {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let mut c = glm_extract::WsacCommon::default();
    /// c.passes = 0;
    /// assert_eq!(c.validate().unwrap_err().field(), "passes");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        check(pos(self.sigma), "sigma", "finite and positive")?;
        check(pos(self.tukey_k), "tukey_k", "finite and positive")?;
        check(
            self.min_segment_length.is_finite() && self.min_segment_length >= 0.0,
            "min_segment_length",
            "finite and non-negative",
        )?;
        check(
            self.min_grazing_angle.is_finite()
                && self.min_grazing_angle < std::f64::consts::FRAC_PI_2,
            "min_grazing_angle",
            "finite and below 90°",
        )?;
        check(
            self.max_alpha_std >= 0.0 && self.max_r_std >= 0.0,
            "max_alpha_std/max_r_std",
            "non-negative",
        )?;
        check(self.passes >= 1, "passes", "at least 1")?;
        check(
            self.see_through_margin > 0.0,
            "see_through_margin",
            "positive (∞ disables)",
        )?;
        check(
            self.step_sigmas > 0.0,
            "step_sigmas",
            "positive (∞ disables)",
        )?;
        self.refine.validate().map_err(|e| e.within("refine"))?;
        self.sensor.validate().map_err(|e| e.within("sensor"))?;
        self.sld.validate().map_err(|e| e.within("sld"))
    }

    /// These options for `scan` under the sensor model: `(options, σ / nominal σ)`,
    /// or `None` when they apply as given. σ, `see_through_margin` and `max_r_std`
    /// scale by the ratio; SLD's t_b is the model's.
    pub(crate) fn for_scan(&self, scan: &Scan) -> Option<(WsacCommon, f64)> {
        let (s, t_b) = self.sensor.resolve(scan, self.sigma, self.sld.max_gap)?;
        let mut c = *self;
        c.sigma *= s;
        c.see_through_margin *= s;
        c.max_r_std *= s;
        c.sld.max_gap = t_b;
        Some((c, s))
    }
}

/// Options of [`Wsac`](crate::Wsac). Defaults follow SPEC §2.5 and the thesis's
/// examples, scaled to the realistic window size; all lengths in metres.
///
/// ```
/// let o = glm_extract::WsacOptions::default();
/// assert_eq!((o.window, o.max_slide), (10, 2));
/// assert_eq!(o.common.sigma, 0.02);
/// assert_eq!((o.common.step_window, o.common.step_sigmas), (12, 4.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WsacOptions {
    /// t_l: points per local window (unassociated valid points). Default 10 (thesis
    /// example 5; "realistic: 10–20").
    pub window: usize,
    /// k_s: largest random slide of the window from the reference point (points).
    /// Default 2 (thesis example).
    pub max_slide: usize,
    /// m: random two-point hypotheses per local search. Default 20.
    pub trials: usize,
    /// c_min: smallest window consensus Σ w_T(e/σ) for a local line (in units of
    /// points, at most `window`). Default 5 (thesis: 4 of a 5-point window; here half
    /// the window, since a quarter of the valid readings are short outliers).
    pub min_consensus: f64,
    /// t: half-width of the band (m) in which the global gathering takes the
    /// unassociated points of a line. Default 0.06 m (3σ).
    pub band: f64,
    /// Beyond the thesis: from the second gathering pass on, a segment whose own TLS
    /// direction differs from the line's by more than this many standard deviations
    /// of that direction (at least 2°) is dropped — a chance alignment of another
    /// surface crossing the band. ∞ disables. Default 2.
    pub max_misalignment: f64,
    /// Beyond the thesis: segments whose members fill less than this fraction of the
    /// beams they span (first to last member) are dropped. A wall seen with the
    /// benchmark noise fills about 0.65; a chance alignment of short readings (case
    /// B) near the sensor, which SLD's fixed distance test cannot split, fills far
    /// less. 0 disables. Default 0.3.
    pub min_segment_density: f64,
    /// The options shared with WSAC-GE (noise, segments, passes, step test,
    /// refinement, reporting gates).
    pub common: WsacCommon,
}

impl Default for WsacOptions {
    fn default() -> Self {
        WsacOptions {
            window: 10,
            max_slide: 2,
            trials: 20,
            min_consensus: 5.0,
            band: 0.06,
            max_misalignment: 2.0,
            min_segment_density: 0.3,
            common: WsacCommon::default(),
        }
    }
}

impl WsacOptions {
    /// These options for `scan` under `common.sensor` (`band` scales with σ), or
    /// `None` when they apply as given.
    pub(crate) fn for_scan(&self, scan: &Scan) -> Option<WsacOptions> {
        let (common, s) = self.common.for_scan(scan)?;
        Some(WsacOptions {
            band: self.band * s,
            common,
            ..*self
        })
    }

    /// Checks every parameter's domain.
    ///
    /// ```
    /// let mut o = glm_extract::WsacOptions::default();
    /// assert!(o.validate().is_ok());
    /// o.window = 1;
    /// assert!(o.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        self.common.validate().map_err(|e| e.within("common"))?;
        check(self.window >= 2, "window", "at least 2 points")?;
        check(self.trials >= 1, "trials", "at least 1")?;
        check(
            self.min_consensus.is_finite() && self.min_consensus > 0.0,
            "min_consensus",
            "finite and positive",
        )?;
        check(
            self.band.is_finite() && self.band > 0.0,
            "band",
            "finite and positive",
        )?;
        check(
            self.min_segment_density.is_finite() && (0.0..=1.0).contains(&self.min_segment_density),
            "min_segment_density",
            "in [0, 1]",
        )?;
        check(
            self.max_misalignment > 0.0,
            "max_misalignment",
            "positive (∞ disables)",
        )
    }
}
