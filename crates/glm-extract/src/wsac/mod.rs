//! WSAC, window sample consensus (SPEC §2.5, thesis §4.1, algorithms 9–10), and
//! WSAC-GE, window sample consensus with global evaluation (SPEC §2.6, thesis
//! §4.2–4.6, algorithms 11–13): the thesis's own extractors.
//!
//! Both keep their per-scan buffers in a thread-local scratch, so that once warmed up
//! an extraction allocates nothing (the output [`LineMap`] is reused by the caller).
mod ge;
mod refine;

pub use ge::{GeTestKind, GeTestRecord, Hypotheses, WsacGe, WsacGeOptions};
pub use refine::{RefineOptions, RefineScale};

use crate::post::{Nf, dist};
use crate::{AbdBorges, Extractor, LineMap, Scan, SldOptions, split_segments};
use glm_fit::{GlmRng, TUKEY_K};
use rand::RngExt;
use refine::refine_tukey;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::ops::Range;
use thiserror::Error;

/// Why a set of WSAC or WSAC-GE options was refused.
///
/// ```
/// use glm_extract::{Wsac, WsacOptions, WsacOptionsError};
/// let e = Wsac::new(WsacOptions { sigma: -1.0, ..Default::default() }).unwrap_err();
/// assert!(matches!(e, WsacOptionsError::Invalid { name: "sigma", .. }));
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WsacOptionsError {
    /// A parameter is outside its domain.
    #[error("invalid option {name}: {why}")]
    Invalid {
        /// The option's field name.
        name: &'static str,
        /// What it must satisfy.
        why: &'static str,
    },
}

pub(crate) fn check(
    ok: bool,
    name: &'static str,
    why: &'static str,
) -> Result<(), WsacOptionsError> {
    if ok {
        Ok(())
    } else {
        Err(WsacOptionsError::Invalid { name, why })
    }
}

/// The domain checks of the options [`WsacOptions`] and [`WsacGeOptions`] share by
/// the same field names; expands to a `Result<(), WsacOptionsError>`.
macro_rules! check_shared_options {
    ($o:expr) => {{
        let o = $o;
        let pos = |v: f64| v.is_finite() && v > 0.0;
        check(pos(o.sigma), "sigma", "finite and positive")
            .and(check(pos(o.tukey_k), "tukey_k", "finite and positive"))
            .and(check(
                o.min_segment_length.is_finite() && o.min_segment_length >= 0.0,
                "min_segment_length",
                "finite and non-negative",
            ))
            .and(check(
                o.min_grazing_angle.is_finite()
                    && o.min_grazing_angle < std::f64::consts::FRAC_PI_2,
                "min_grazing_angle",
                "finite and below 90°",
            ))
            .and(check(
                o.max_alpha_std >= 0.0 && o.max_r_std >= 0.0,
                "max_alpha_std/max_r_std",
                "non-negative",
            ))
            .and(check(o.passes >= 1, "passes", "at least 1"))
            .and(check(
                o.see_through_margin > 0.0,
                "see_through_margin",
                "positive (∞ disables)",
            ))
            .and(check(
                o.step_sigmas > 0.0,
                "step_sigmas",
                "positive (∞ disables)",
            ))
            .and(check(
                o.refine.tolerance.is_finite() && o.refine.tolerance >= 0.0,
                "refine.tolerance",
                "finite and non-negative",
            ))
            .and(check(!o.sld.max_gap.is_nan(), "sld.max_gap", "not NaN"))
    }};
}
pub(crate) use check_shared_options;

/// SLD (SPEC §2.3) on `members`, then a further cut between consecutive members
/// farther apart than a surface seen at incidence ≤ 90° − λ can put them (Borges &
/// Aldon's bound, SPEC §2.2: `d > r_min · sin Δφ / sin(λ − Δφ) + 3σ`). SLD alone never
/// cuts members at most k_d beams apart, so a line crossing a near object and a far
/// wall in adjacent beams would otherwise make one segment. `lambda ≤ 0` disables the
/// bound.
#[allow(clippy::too_many_arguments)]
pub(crate) fn cut_segments(
    scan: &Scan,
    members: &[usize],
    sld: &SldOptions,
    lambda: f64,
    sigma: f64,
    segs: &mut Vec<Range<usize>>,
    tmp: &mut Vec<Range<usize>>,
) {
    segs.clear();
    if lambda <= 0.0 {
        split_segments(scan, members, sld, segs);
        return;
    }
    tmp.clear();
    split_segments(scan, members, sld, tmp);
    let (x, y) = (scan.x(), scan.y());
    let (angles, ranges) = (scan.angles(), scan.ranges());
    let inv_sin_lambda = 1.0 / lambda.sin();
    let borges = AbdBorges {
        lambda,
        sigma_r: sigma,
    };
    for seg in tmp.drain(..) {
        let mut start = seg.start;
        for k in seg.start + 1..seg.end {
            let (i, j) = (members[k - 1], members[k]);
            let dphi = (angles[j] - angles[i]).abs();
            if dphi < lambda {
                let r_min = ranges[i].min(ranges[j]);
                let (dx, dy) = (x[j] - x[i], y[j] - y[i]);
                let d2 = dx * dx + dy * dy;
                // Cheap lower bound of the bound first (sin(λ − Δφ) ≤ sin λ,
                // sin Δφ ≥ Δφ (1 − Δφ²/6)): most pairs pass it.
                let low = r_min * dphi * (1.0 - dphi * dphi / 6.0) * inv_sin_lambda + 3.0 * sigma;
                if d2 <= low * low {
                    continue;
                }
                let bound = borges.d_max(r_min, dphi);
                if d2 > bound * bound {
                    segs.push(start..k);
                    start = k;
                }
            }
        }
        segs.push(start..seg.end);
    }
}

/// Beyond the thesis: cuts the segments `segs` of `members` (scan order) of `line`
/// between consecutive members that skip a valid reading lying beyond the line — on
/// the far side from the sensor by more than `margin` (m): that beam passed through
/// where the line would be, so there is an opening there (a doorway seen at grazing
/// incidence, whose few beams SLD's k_d lets through). Readings in front of the line
/// (occlusions) never cut. Lines passing within `margin` of the sensor and
/// `margin = ∞` are left alone.
fn cut_see_through(
    scan: &Scan,
    members: &[usize],
    line: &Nf,
    margin: f64,
    segs: &mut Vec<Range<usize>>,
    tmp: &mut Vec<Range<usize>>,
) {
    if !margin.is_finite() || line.r().abs() <= margin {
        return;
    }
    let sign = line.r().signum();
    let (x, y, valid) = (scan.x(), scan.y(), scan.validity());
    tmp.clear();
    tmp.append(segs);
    for seg in tmp.drain(..) {
        let mut start = seg.start;
        // A piece crossing the seam of a 360° scan has its outside between two of its
        // members: that gap is not an opening.
        let (outside, _, _) = piece_ends(scan, &members[seg.clone()]);
        for k in seg.start + 1..seg.end {
            let (i, j) = (members[k - 1], members[k]);
            if k - seg.start != outside
                && j > i + 1
                && (i + 1..j).any(|b| valid[b] && sign * line.signed(x[b], y[b]) > margin)
            {
                segs.push(start..k);
                start = k;
            }
        }
        segs.push(start..seg.end);
    }
}

/// Pushes each segment `segs[k]` of `members` (scan order) that passes `keep` as its
/// own map line carrying `line` and `cov`. On a 360° scan the last kept segment and
/// the first one are one piece of wall when SLD (SPEC §2.3) would not break between
/// them across the seam (at most k_d readings skipped, or closer than t_b): they are
/// pushed as one line whose segment runs from the later piece's first point to the
/// earlier piece's last.
#[allow(clippy::too_many_arguments)]
pub(crate) fn push_pieces(
    scan: &Scan,
    out: &mut LineMap,
    line: glm_fit::Line,
    cov: glm_fit::Matrix2,
    members: &[usize],
    segs: &[Range<usize>],
    sld: &SldOptions,
    keep: impl Fn(&Range<usize>) -> bool,
) {
    let first = segs.iter().position(&keep);
    let last = segs.iter().rposition(&keep);
    let seam = match (first, last) {
        (Some(f), Some(l)) if f != l && scan.wraps_around() => {
            let (i, j) = (members[segs[l].end - 1], members[segs[f].start]);
            crate::sld::joined(scan, i, j, (scan.len() - 1 - i) + j, sld).then_some((f, l))
        }
        _ => None,
    };
    for (k, seg) in segs.iter().enumerate() {
        if !keep(seg) || seam.is_some_and(|(f, l)| k == f || k == l) {
            continue;
        }
        push_piece(scan, out, line, cov, &members[seg.clone()]);
    }
    if let Some((f, l)) = seam {
        let (later, earlier) = (&members[segs[l].clone()], &members[segs[f].clone()]);
        let segment = glm_fit::Segment::new(
            line,
            scan.point(later[0]),
            scan.point(earlier[earlier.len() - 1]),
        );
        let pts = later.iter().chain(earlier).copied();
        let _ = out.push_with_segment(scan, line, cov, pts, segment);
    }
}

/// The ends of a piece of a line — positions (ka, kb) in `piece`, scan indices in
/// scan order, at least one — and the beams it spans. On a 360° scan a piece that
/// holds both the first and the last readings crosses the seam (SLD, SPEC §2.3, keeps
/// the two sides together when they are within t_b): its ends are then the members on
/// either side of the widest gap between consecutive members, seam included — a
/// straight wall subtends less than 180°, so that gap is its outside.
#[inline]
pub(crate) fn piece_ends(scan: &Scan, piece: &[usize]) -> (usize, usize, usize) {
    let m = piece.len();
    let (first, last) = (piece[0], piece[m - 1]);
    if !scan.wraps_around() || m < 2 {
        return (0, m - 1, last - first + 1);
    }
    let mut widest = scan.len() - 1 - last + first;
    let (mut ka, mut kb) = (0, m - 1);
    for k in 1..m {
        let gap = piece[k] - piece[k - 1] - 1;
        if gap > widest {
            (widest, ka, kb) = (gap, k, k - 1);
        }
    }
    (ka, kb, scan.len() - widest)
}

/// Pushes `members` (scan order, ≥ 2 of them) as one map line carrying `line` and
/// `cov`, its segment between the piece's ends ([`piece_ends`]: across the seam of a
/// 360° scan when the piece crosses it).
pub(crate) fn push_piece(
    scan: &Scan,
    out: &mut LineMap,
    line: glm_fit::Line,
    cov: glm_fit::Matrix2,
    members: &[usize],
) {
    if members.is_empty() {
        return;
    }
    let (ka, kb, _) = piece_ends(scan, members);
    let segment = glm_fit::Segment::new(line, scan.point(members[ka]), scan.point(members[kb]));
    let _ = out.push_with_segment(scan, line, cov, members.iter().copied(), segment);
}

/// The step test (beyond the thesis): marks in `flags` (one per point of `pts`, 1 =
/// off the line) every run of `window` consecutive points of one segment `segs[k]`
/// whose mean residual to `line` exceeds `z_sigma / √window` in magnitude — a
/// surface a few cm in front of or behind the line (a recessed door) that the
/// gathering band lets in. Returns how many points are marked.
pub(crate) fn flag_steps(
    scan: &Scan,
    pts: &[usize],
    segs: &[Range<usize>],
    line: &Nf,
    window: usize,
    z_sigma: f64,
    flags: &mut Vec<usize>,
) -> usize {
    flags.clear();
    flags.resize(pts.len(), 0);
    if window < 2 || !z_sigma.is_finite() {
        return 0;
    }
    let (x, y) = (scan.x(), scan.y());
    let limit = z_sigma * (window as f64).sqrt();
    let e = |k: usize| line.signed(x[pts[k]], y[pts[k]]);
    let mut off = 0;
    for seg in segs.iter().filter(|seg| seg.len() >= window) {
        let mut sum: f64 = (seg.start..seg.start + window).map(e).sum();
        for k in seg.start..=seg.end - window {
            if k > seg.start {
                sum += e(k + window - 1) - e(k - 1);
            }
            // |Σ e| > z σ √w  ⇔  |mean e| > z σ / √w.
            if sum.abs() > limit {
                for f in &mut flags[k..k + window] {
                    off += (*f == 0) as usize;
                    *f = 1;
                }
            }
        }
    }
    off
}

/// Whether the points of one segment run along `line`: the angle between their own
/// TLS line and `line` is at most `sigmas` standard deviations of that fit's angle
/// (σ_α from first-order propagation with noise `sigma`), and never less than 2°.
/// A cluster of another surface that crosses the band at an angle fails; a piece of
/// the same wall passes. `sigmas = ∞` disables the test.
pub(crate) fn aligned(
    x: &[f64],
    y: &[f64],
    pts: &[usize],
    line: &glm_fit::Line,
    sigma: f64,
    sigmas: f64,
) -> bool {
    if !sigmas.is_finite() || pts.len() < 3 {
        return true;
    }
    let mut m = glm_fit::Moments::with_shift(x[pts[0]], y[pts[0]]);
    for &i in pts {
        m.add(x[i], y[i], 1.0);
    }
    let Ok(own) = m.line() else {
        return true;
    };
    let std = m.covariance_unit(&own)[(0, 0)].sqrt() * sigma;
    // Directions are compared modulo π.
    let d = glm_fit::wrap_angle(2.0 * (own.alpha() - line.alpha())).abs() / 2.0;
    d <= (sigmas * std).max(2f64.to_radians())
}

/// The Tukey weight of a residual already divided by kσ: `(1 − u²)²` for |u| < 1.
#[inline]
pub(crate) fn tukey_unit(u: f64) -> f64 {
    let u2 = u * u;
    if u2 < 1.0 {
        let v = 1.0 - u2;
        v * v
    } else {
        0.0
    }
}

/// Whether a line's standard deviations are within the reporting limits.
pub(crate) fn precise(cov: &glm_fit::Matrix2, max_alpha_std: f64, max_r_std: f64) -> bool {
    cov[(0, 0)].sqrt() <= max_alpha_std && cov[(1, 1)].sqrt() <= max_r_std
}

/// Options of [`Wsac`]. Defaults follow SPEC §2.5 and the thesis's examples, scaled to
/// the realistic window size; all lengths in metres.
///
/// ```
/// let o = glm_extract::WsacOptions::default();
/// assert_eq!((o.window, o.max_slide), (10, 2));
/// assert_eq!(o.sigma, 0.02);
/// assert_eq!((o.step_window, o.step_sigmas), (12, 4.0));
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
    /// σ: sensor noise (m) that scales residuals in the Tukey weights. Default 0.02 m
    /// (SICK LMS209, SPEC vocabulary).
    pub sigma: f64,
    /// k: Beaton–Tukey constant (residuals in units of σ). Default 4.685 (95 %
    /// efficiency, SPEC §1.2).
    pub tukey_k: f64,
    /// t: half-width of the band (m) in which the global gathering takes the
    /// unassociated points of a line. Default 0.06 m (3σ).
    pub band: f64,
    /// SLD parameters for cutting the gathered points into segments (SPEC §2.3).
    /// Default [`SldOptions::default`] (k_d = 2 beams, t_b = 0.25 m).
    pub sld: SldOptions,
    /// λ (rad), the worst incidence the sensor still reads is 90° − λ. Beyond the
    /// thesis, it is used twice: consecutive members of a segment are also cut when
    /// farther apart than a surface at incidence ≤ 90° − λ allows (see
    /// `cut_segments`), and a two-point local hypothesis the sensor would see beyond
    /// that incidence (a line nearly along the beams) is not tried. 0 disables both.
    /// Default 10° (SPEC §2.2's λ for ABD).
    pub min_grazing_angle: f64,
    /// Beyond the thesis: lines whose first-order standard deviation of α (rad)
    /// exceeds this are not reported (their points stay associated). Default ∞.
    pub max_alpha_std: f64,
    /// Beyond the thesis: lines whose standard deviation of r (m, sensor frame)
    /// exceeds this are not reported; far, short, grazing segments have a long lever
    /// arm. Default 0.03 m.
    pub max_r_std: f64,
    /// Beyond the thesis: from the second gathering pass on, a segment whose own TLS
    /// direction differs from the line's by more than this many standard deviations
    /// of that direction (at least 2°) is dropped — a chance alignment of another
    /// surface crossing the band. ∞ disables. Default 2.
    pub max_misalignment: f64,
    /// Segments with fewer points are dropped from the gathered set. Default 5.
    pub min_segment_points: usize,
    /// Segments whose first and last points are closer (m) are dropped. Default
    /// 0.15 m (chosen on a tuning seed; a 20 cm wall still passes).
    pub min_segment_length: f64,
    /// Beyond the thesis: segments whose members fill less than this fraction of the
    /// beams they span (first to last member) are dropped. A wall seen with the
    /// benchmark noise fills about 0.65; a chance alignment of short readings (case
    /// B) near the sensor, which SLD's fixed distance test cannot split, fills far
    /// less. 0 disables. Default 0.3.
    pub min_segment_density: f64,
    /// Gather–prune–refine passes (≥ 1). The thesis does one pass: gather with the
    /// local two-point line, prune, refine. Further passes gather again with the
    /// refined line (stopping early when the set no longer changes), which recovers
    /// the far end of a wall the noisy local line missed. Default 3.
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
    /// that the band t lets in and that would make one segment of three walls. The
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
}

impl Default for WsacOptions {
    fn default() -> Self {
        WsacOptions {
            window: 10,
            max_slide: 2,
            trials: 20,
            min_consensus: 5.0,
            sigma: 0.02,
            tukey_k: TUKEY_K,
            band: 0.06,
            sld: SldOptions::default(),
            min_grazing_angle: 10f64.to_radians(),
            max_alpha_std: f64::INFINITY,
            max_r_std: 0.03,
            max_misalignment: 2.0,
            min_segment_points: 5,
            min_segment_length: 0.15,
            min_segment_density: 0.3,
            passes: 3,
            see_through_margin: 0.12,
            step_window: 12,
            step_sigmas: 4.0,
            refine: RefineOptions::default(),
            split_segments: true,
        }
    }
}

impl WsacOptions {
    /// Checks every parameter's domain.
    ///
    /// ```
    /// let mut o = glm_extract::WsacOptions::default();
    /// assert!(o.validate().is_ok());
    /// o.window = 1;
    /// assert!(o.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), WsacOptionsError> {
        check_shared_options!(self)?;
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

/// WSAC, window sample consensus (SPEC §2.5, thesis algorithms 9–10).
///
/// A window of `window` unassociated points slides (randomly, by up to `max_slide`)
/// from a reference point; the two-point line with the largest Tukey consensus in it
/// is accepted when that consensus reaches `min_consensus`; then all unassociated
/// points of the scan within `band` are gathered, small SLD segments dropped, the line
/// refined by IRLS (Tukey) and its points associated irrevocably.
///
/// ```
/// use glm_extract::{Extractor, Scan, Wsac};
/// use glm_fit::{Point2, rng_from_seed};
/// // A wall 1 m ahead, seen as 60 points.
/// let pts: Vec<_> = (0..60).map(|i| Point2::new(1.0, -0.6 + 0.02 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let map = Wsac::default().extract(&scan, &mut rng_from_seed(1));
/// assert_eq!(map.len(), 1);
/// assert!((map.lines()[0].line.r() - 1.0).abs() < 1e-9);
/// assert!(map.unassociated().is_empty());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Wsac {
    options: WsacOptions,
    name: String,
}

impl Default for Wsac {
    fn default() -> Self {
        Wsac {
            options: WsacOptions::default(),
            name: "wsac".to_string(),
        }
    }
}

#[derive(Default)]
struct WsacScratch {
    free: Vec<usize>,
    assoc: Vec<bool>,
    members: Vec<usize>,
    kept: Vec<usize>,
    prev: Vec<usize>,
    segs: Vec<Range<usize>>,
    kept_segs: Vec<Range<usize>>,
    tmp: Vec<Range<usize>>,
    resid: Vec<f64>,
}

thread_local! {
    static WSAC_SCRATCH: RefCell<WsacScratch> = RefCell::new(WsacScratch::default());
}

impl Wsac {
    /// WSAC with the given options, named `"wsac"`.
    ///
    /// ```
    /// let w = glm_extract::Wsac::new(glm_extract::WsacOptions::default()).unwrap();
    /// assert_eq!(w.options().window, 10);
    /// ```
    pub fn new(options: WsacOptions) -> Result<Wsac, WsacOptionsError> {
        Wsac::named("wsac", options)
    }

    /// WSAC with the given options and registry name.
    ///
    /// ```
    /// use glm_extract::{Extractor, Wsac, WsacOptions};
    /// let w = Wsac::named("wsac/t20", WsacOptions { window: 20, ..Default::default() }).unwrap();
    /// assert_eq!(w.name(), "wsac/t20");
    /// ```
    pub fn named(name: &str, options: WsacOptions) -> Result<Wsac, WsacOptionsError> {
        options.validate()?;
        Ok(Wsac {
            options,
            name: name.to_string(),
        })
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::Wsac::default().options().max_slide, 2);
    /// ```
    pub fn options(&self) -> &WsacOptions {
        &self.options
    }

    /// Algorithm 9: the best two-point line of the sliding window from position `l`
    /// of the free list, and its consensus.
    fn local_search(
        &self,
        scan: &Scan,
        free: &[usize],
        l: usize,
        rng: &mut GlmRng,
    ) -> Option<(Nf, f64)> {
        let o = &self.options;
        let (x, y) = (scan.x(), scan.y());
        let nf = free.len();
        let inv_reach = 1.0 / (o.sigma * o.tukey_k);
        let sin2_lambda = o.min_grazing_angle.max(0.0).sin().powi(2);
        let mut best: Option<(Nf, f64)> = None;
        for _ in 0..o.trials {
            let k = rng.random_range(0..=o.max_slide);
            let start = (l + k).min(nf - 2);
            let end = (start + o.window).min(nf);
            let win = &free[start..end];
            let w = win.len();
            let a = rng.random_range(0..w);
            let mut b = rng.random_range(0..w - 1);
            if b >= a {
                b += 1;
            }
            let (ia, ib) = (win[a], win[b]);
            let Some(h) = Nf::through(x[ia], y[ia], x[ib], y[ib]) else {
                continue;
            };
            if h.grazing(0.5 * (x[ia] + x[ib]), 0.5 * (y[ia] + y[ib]), sin2_lambda) {
                continue;
            }
            let consensus: f64 = win
                .iter()
                .map(|&i| tukey_unit(h.signed(x[i], y[i]) * inv_reach))
                .sum();
            if consensus > best.map_or(0.0, |b| b.1) {
                best = Some((h, consensus));
            }
        }
        best
    }

    /// Cuts `members` (scan order, near `h`) into segments and keeps in `kept` (with
    /// their ranges in `kept_segs`) those large and dense enough and, when
    /// `check_aligned`, running along `line`.
    #[allow(clippy::too_many_arguments)]
    fn select(
        &self,
        scan: &Scan,
        members: &[usize],
        h: &Nf,
        line: &glm_fit::Line,
        check_aligned: bool,
        segs: &mut Vec<Range<usize>>,
        tmp: &mut Vec<Range<usize>>,
        kept: &mut Vec<usize>,
        kept_segs: &mut Vec<Range<usize>>,
    ) {
        let o = &self.options;
        let (x, y) = (scan.x(), scan.y());
        cut_segments(
            scan,
            members,
            &o.sld,
            o.min_grazing_angle,
            o.sigma,
            segs,
            tmp,
        );
        cut_see_through(scan, members, h, o.see_through_margin, segs, tmp);
        kept.clear();
        kept_segs.clear();
        for seg in segs.iter() {
            let piece = &members[seg.clone()];
            let (ka, kb, beams) = piece_ends(scan, piece);
            let (first, last) = (piece[ka], piece[kb]);
            let len = dist(x[last] - x[first], y[last] - y[first]);
            let density = seg.len() as f64 / beams as f64;
            if seg.len() >= o.min_segment_points.max(2)
                && len >= o.min_segment_length
                && density >= o.min_segment_density
                && (!check_aligned || aligned(x, y, piece, line, o.sigma, o.max_misalignment))
            {
                let st = kept.len();
                kept.extend_from_slice(piece);
                kept_segs.push(st..kept.len());
            }
        }
    }

    /// Algorithm 10 step 3: gather, prune, refine (repeated `passes` times), then
    /// associate and add to the map. False when fewer than two points survive.
    fn global(&self, scan: &Scan, hyp: Nf, sc: &mut WsacScratch, out: &mut LineMap) -> bool {
        let o = &self.options;
        let (x, y) = (scan.x(), scan.y());
        let WsacScratch {
            free,
            assoc,
            members,
            kept,
            prev,
            segs,
            kept_segs,
            tmp,
            resid,
        } = sc;
        let mut line = hyp.line();
        let mut h = hyp;
        let mut refined = false;
        // Passes only need the line roughly: two IRLS iterations at the sensor scale.
        let quick = RefineOptions {
            max_iterations: o.refine.max_iterations.min(2),
            scale: RefineScale::Sensor,
            ..o.refine
        };
        prev.clear();
        for pass in 0..o.passes {
            members.clear();
            members.extend(
                free.iter()
                    .copied()
                    .filter(|&i| h.signed(x[i], y[i]).abs() < o.band),
            );
            self.select(
                scan,
                members,
                &h,
                &line,
                pass > 0,
                segs,
                tmp,
                kept,
                kept_segs,
            );
            if kept.len() < 2 {
                return false;
            }
            let Some(r) = refine_tukey(x, y, kept, line, o.sigma, o.tukey_k, &quick, resid) else {
                return false;
            };
            refined = true;
            line = r.line;
            h = Nf::of(&line);
            if kept == prev {
                break;
            }
            prev.clear();
            prev.extend_from_slice(kept);
        }
        if !refined {
            return false;
        }
        // The support is settled: refine to convergence.
        let Some(mut r) = refine_tukey(x, y, kept, line, o.sigma, o.tukey_k, &o.refine, resid)
        else {
            return false;
        };
        if o.step_window >= 2 && o.step_sigmas.is_finite() {
            // Beyond the thesis: drop the runs of points that sit off the refined line
            // as a group (a door recessed a few cm in its wall, SPEC §3): they stay
            // unassociated, free to make their own line, and the line is refined on
            // the rest.
            let hr = Nf::of(&r.line);
            let off = flag_steps(
                scan,
                kept,
                kept_segs,
                &hr,
                o.step_window,
                o.step_sigmas * o.sigma,
                prev,
            );
            if off > 0 {
                members.clear();
                members.extend(
                    kept.iter()
                        .zip(prev.iter())
                        .filter(|p| *p.1 == 0)
                        .map(|p| *p.0),
                );
                let line0 = r.line;
                self.select(scan, members, &hr, &line0, true, segs, tmp, kept, kept_segs);
                if kept.len() < 2 {
                    return false;
                }
                let Some(again) =
                    refine_tukey(x, y, kept, line0, o.sigma, o.tukey_k, &o.refine, resid)
                else {
                    return false;
                };
                r = again;
            }
        }
        for &i in kept.iter() {
            assoc[i] = true;
        }
        if !precise(&r.covariance, o.max_alpha_std, o.max_r_std) {
            return true;
        }
        if o.split_segments && kept_segs.len() > 1 {
            // Every segment carries the parameters of the whole line.
            push_pieces(
                scan,
                out,
                r.line,
                r.covariance,
                kept,
                kept_segs,
                &o.sld,
                |_| true,
            );
        } else {
            push_piece(scan, out, r.line, r.covariance, kept);
        }
        true
    }

    fn run(&self, scan: &Scan, rng: &mut GlmRng, out: &mut LineMap, sc: &mut WsacScratch) {
        let o = &self.options;
        sc.free.clear();
        sc.free.extend_from_slice(scan.valid_indices());
        sc.assoc.clear();
        sc.assoc.resize(scan.len(), false);
        let step = o.max_slide + 1;
        let mut l = 0usize;
        loop {
            let nf = sc.free.len();
            // No window from l can reach c_min (consensus ≤ points in the window).
            if nf < 2 || l + 2 > nf || ((nf - l) as f64) < o.min_consensus {
                break;
            }
            let mut success = false;
            if let Some((h, c)) = self.local_search(scan, &sc.free, l, rng)
                && c >= o.min_consensus
            {
                success = self.global(scan, h, sc, out);
            }
            if success {
                // Next reference: the first unassociated point from the old one on.
                let reference = sc.free[l];
                let assoc = &sc.assoc;
                sc.free.retain(|&i| !assoc[i]);
                l = sc.free.partition_point(|&i| i < reference);
            } else {
                // The (k_s + 2)-th point of the previous window.
                l += step;
            }
        }
    }
}

impl Extractor for Wsac {
    fn name(&self) -> &str {
        &self.name
    }

    fn extract_into(&self, scan: &Scan, rng: &mut GlmRng, out: &mut LineMap) {
        out.clear();
        WSAC_SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut sc) => self.run(scan, rng, out, &mut sc),
            Err(_) => self.run(scan, rng, out, &mut WsacScratch::default()),
        });
        out.finish(scan);
    }
}
