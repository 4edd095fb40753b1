//! Model-to-model initialisation for large motions (thesis §1.3, §6.2): hypotheses of
//! the rigid transform from pairs of non-parallel line correspondences between two
//! GLMs, scored by line consensus, then refined by a local matcher (`lines+glm`,
//! `lines+icp`, …).
use crate::matcher::pose_change;
use crate::options::{OptionsError, at_least, non_negative, positive};
use crate::{Alignment, Keyframe, MatchError, ScanMatcher};
use glm_fit::{Line, LineSimilarity, Pose2, wrap_angle};
use std::f64::consts::PI;

/// Options of [`line_hypotheses`] and [`LinesThen`].
///
/// ```
/// let o = glm_slam::LineInitOptions::default();
/// assert_eq!(o.candidates, 5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineInitOptions {
    /// The longest current lines used to form hypothesis pairs. Default 16.
    pub max_current_lines: usize,
    /// The longest reference lines used to form hypothesis pairs. Default 24.
    pub max_reference_lines: usize,
    /// Lines shorter than this (metres) form no hypothesis (they still vote).
    /// Default 0.2 m.
    pub min_segment_length: f64,
    /// Minimum angle between the two lines of a pair (radians). Default 20°.
    pub min_pair_angle: f64,
    /// Rotation agreement of the two correspondences of a pair, and Δα of the
    /// consensus test (radians). Default 4°.
    pub angle_tolerance: f64,
    /// Δr of the consensus test (metres). Default 0.1 m.
    pub distance_tolerance: f64,
    /// Hypotheses translating more than this are discarded (metres). Default 3 m.
    pub max_translation: f64,
    /// Hypotheses rotating more than this are discarded (radians). Default 100°.
    pub max_rotation: f64,
    /// Distinct best hypotheses (by line consensus) returned by [`line_hypotheses`]
    /// and screened by [`LinesThen`] with a point consensus. Default 40.
    pub screened: usize,
    /// Point-consensus distance of the screening (metres). Default 0.2 m.
    pub screen_distance: f64,
    /// Best screened hypotheses handed to the local matcher (besides the caller's
    /// initial guess). Default 5.
    pub candidates: usize,
}

impl Default for LineInitOptions {
    fn default() -> Self {
        LineInitOptions {
            max_current_lines: 16,
            max_reference_lines: 24,
            min_segment_length: 0.2,
            min_pair_angle: 20f64.to_radians(),
            angle_tolerance: 4f64.to_radians(),
            distance_tolerance: 0.1,
            max_translation: 3.0,
            max_rotation: 100f64.to_radians(),
            screened: 40,
            screen_distance: 0.2,
            candidates: 5,
        }
    }
}

impl LineInitOptions {
    /// Checks every field: at least 2 current and 2 reference lines (a hypothesis
    /// needs a pair), at least one screened hypothesis and one candidate, angles and
    /// distances finite (tolerances, limits and the screening distance positive,
    /// `min_segment_length` and `min_pair_angle` non-negative).
    ///
    /// ```
    /// let o = glm_slam::LineInitOptions { candidates: 0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "candidates");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        at_least("max_current_lines", self.max_current_lines, 2)?;
        at_least("max_reference_lines", self.max_reference_lines, 2)?;
        non_negative("min_segment_length", self.min_segment_length)?;
        non_negative("min_pair_angle", self.min_pair_angle)?;
        positive("angle_tolerance", self.angle_tolerance)?;
        positive("distance_tolerance", self.distance_tolerance)?;
        positive("max_translation", self.max_translation)?;
        positive("max_rotation", self.max_rotation)?;
        at_least("screened", self.screened, 1)?;
        positive("screen_distance", self.screen_distance)?;
        at_least("candidates", self.candidates, 1)
    }
}

/// A transform hypothesis and its consensus: the total length (metres) of current
/// segments that land on a reference line (within the tolerances) and overlap it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineHypothesis {
    /// `reference_from_current`.
    pub pose: Pose2,
    /// Overlapping length of agreeing segments, metres.
    pub score: f64,
}

/// A reference line with its unit normal and its extent `[t0, t1]` along it, kept
/// for the hypothesis and consensus loops.
struct RefLine {
    line: Line,
    nx: f64,
    ny: f64,
    t0: f64,
    t1: f64,
}

/// The distinct best hypotheses of `reference_from_current` by line consensus, best
/// first (at most `opts.screened`). Empty when either keyframe has fewer than two usable lines.
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::{Point2, Pose2};
/// use glm_slam::{Keyframe, LineInitOptions, line_hypotheses};
/// // A room corner seen from two poses 1 m and 30° apart.
/// let room: Vec<Point2> = (0..60).map(|i| Point2::new(3.0, -2.0 + 0.07 * i as f64))
///     .chain((0..60).map(|i| Point2::new(3.0 - 0.07 * i as f64, 2.0))).collect();
/// let truth = Pose2::new(1.0, 0.2, 0.5);
/// let make = |pts: &[Point2]| {
///     let s = Scan::from_points(pts).unwrap();
///     let mut m = LineMap::new();
///     m.push_fitted(&s, 0..60, 0.01).unwrap();
///     m.push_fitted(&s, 60..120, 0.01).unwrap();
///     Keyframe::new(&s, &m)
/// };
/// let cur: Vec<Point2> = room.iter().map(|p| truth.inverse() * *p).collect();
/// let h = line_hypotheses(&make(&room), &make(&cur), &LineInitOptions::default());
/// assert!((h[0].pose.x() - 1.0).abs() < 1e-6 && (h[0].pose.theta() - 0.5).abs() < 1e-6);
/// ```
pub fn line_hypotheses(
    reference: &Keyframe,
    current: &Keyframe,
    opts: &LineInitOptions,
) -> Vec<LineHypothesis> {
    let longest = |kf: &Keyframe, max: usize| -> Vec<usize> {
        let mut ids: Vec<usize> = (0..kf.lines().len())
            .filter(|&i| kf.segments()[i].length() >= opts.min_segment_length)
            .collect();
        ids.sort_by(|&a, &b| {
            kf.segments()[b]
                .length()
                .total_cmp(&kf.segments()[a].length())
                .then(a.cmp(&b))
        });
        ids.truncate(max);
        ids
    };
    let cur_ids = longest(current, opts.max_current_lines);
    let ref_ids = longest(reference, opts.max_reference_lines);
    if cur_ids.len() < 2 || ref_ids.len() < 2 {
        return Vec::new();
    }
    let refs: Vec<RefLine> = reference
        .segments()
        .iter()
        .map(|s| {
            let l = *s.line();
            let (t0, t1) = (l.coordinate(&s.start()), l.coordinate(&s.end()));
            let n = l.normal();
            RefLine {
                line: l,
                nx: n.x,
                ny: n.y,
                t0: t0.min(t1),
                t1: t0.max(t1),
            }
        })
        .collect();
    let sin_min = opts.min_pair_angle.sin();
    let mut hyps: Vec<LineHypothesis> = Vec::new();
    let cl = current.lines();
    for (a, &i) in cur_ids.iter().enumerate() {
        for &j in &cur_ids[a + 1..] {
            if (cl[j].alpha() - cl[i].alpha()).sin().abs() < sin_min {
                continue;
            }
            for &k in &ref_ids {
                for &l in &ref_ids {
                    if k == l {
                        continue;
                    }
                    let (rk, rl) = (&refs[k], &refs[l]);
                    let det = rk.nx * rl.ny - rk.ny * rl.nx;
                    if det.abs() < sin_min {
                        continue;
                    }
                    for (flip_a, flip_b) in
                        [(false, false), (false, true), (true, false), (true, true)]
                    {
                        let ta = wrap_angle(
                            rk.line.alpha() - cl[i].alpha() + if flip_a { PI } else { 0.0 },
                        );
                        let tb = wrap_angle(
                            rl.line.alpha() - cl[j].alpha() + if flip_b { PI } else { 0.0 },
                        );
                        let dt = wrap_angle(tb - ta);
                        if dt.abs() > opts.angle_tolerance {
                            continue;
                        }
                        let theta = wrap_angle(ta + 0.5 * dt);
                        if theta.abs() > opts.max_rotation {
                            continue;
                        }
                        let ba = if flip_a {
                            rk.line.r() + cl[i].r()
                        } else {
                            rk.line.r() - cl[i].r()
                        };
                        let bb = if flip_b {
                            rl.line.r() + cl[j].r()
                        } else {
                            rl.line.r() - cl[j].r()
                        };
                        // [n_k; n_l] t = [ba; bb]
                        let tx = (ba * rl.ny - bb * rk.ny) / det;
                        let ty = (rk.nx * bb - rl.nx * ba) / det;
                        if (tx * tx + ty * ty).sqrt() > opts.max_translation {
                            continue;
                        }
                        let pose = Pose2::new(tx, ty, theta);
                        let score = consensus(&refs, current, &pose, opts);
                        hyps.push(LineHypothesis { pose, score });
                    }
                }
            }
        }
    }
    hyps.sort_by(|a, b| b.score.total_cmp(&a.score));
    let mut out: Vec<LineHypothesis> = Vec::with_capacity(opts.screened);
    for h in hyps {
        if out.len() >= opts.screened {
            break;
        }
        let distinct = out.iter().all(|o| {
            let (dt, dr) = pose_change(&o.pose, &h.pose);
            dt > 0.3 || dr > 5f64.to_radians()
        });
        if distinct {
            out.push(h);
        }
    }
    out
}

fn consensus(refs: &[RefLine], current: &Keyframe, pose: &Pose2, opts: &LineInitOptions) -> f64 {
    let mut score = 0.0;
    let sim = LineSimilarity::default();
    for seg in current.segments() {
        let s = seg.transformed(pose);
        let (a, b) = (s.start(), s.end());
        let line = *s.line();
        let mut best = 0.0f64;
        for r in refs {
            let d = sim.difference(&line, &r.line);
            if d.d_alpha.abs() > opts.angle_tolerance || d.d_r.abs() > opts.distance_tolerance {
                continue;
            }
            // Overlap of the projections on the reference line.
            let (dx, dy) = (-r.ny, r.nx);
            let (u0, u1) = (dx * a.x + dy * a.y, dx * b.x + dy * b.y);
            let (lo, hi) = (u0.min(u1).max(r.t0), u0.max(u1).min(r.t1));
            best = best.max(hi - lo);
        }
        score += best;
    }
    score
}

/// A local matcher started from the caller's guess, from no motion, and from the
/// best [`line_hypotheses`]: these are screened by point consensus (the fraction of
/// current points within [`LineInitOptions::screen_distance`] of a reference point),
/// the best [`LineInitOptions::candidates`] are refined, and the alignment with the
/// highest inlier ratio (then the smallest residual) wins.
///
/// ```
/// use glm_slam::{GlmMatcher, LineInitOptions, LinesThen, ScanMatcher};
/// let m = LinesThen::new(Box::new(GlmMatcher::default()), LineInitOptions::default()).unwrap();
/// assert_eq!(m.name(), "lines+glm");
/// ```
pub struct LinesThen {
    name: String,
    local: Box<dyn ScanMatcher>,
    /// The initialisation options.
    pub options: LineInitOptions,
}

impl LinesThen {
    /// `lines+<local>`, after [`LineInitOptions::validate`].
    ///
    /// ```
    /// use glm_slam::{Icp, LineInitOptions, LinesThen};
    /// let bad = LineInitOptions { screen_distance: 0.0, ..Default::default() };
    /// assert!(LinesThen::new(Box::new(Icp::default()), bad).is_err());
    /// ```
    pub fn new(
        local: Box<dyn ScanMatcher>,
        options: LineInitOptions,
    ) -> Result<LinesThen, OptionsError> {
        options.validate()?;
        Ok(LinesThen::build(local, options))
    }

    /// [`LinesThen::new`] with options already validated.
    pub(crate) fn build(local: Box<dyn ScanMatcher>, options: LineInitOptions) -> LinesThen {
        LinesThen {
            name: format!("lines+{}", local.name()),
            local,
            options,
        }
    }
}

impl ScanMatcher for LinesThen {
    fn name(&self) -> &str {
        &self.name
    }

    fn align(
        &self,
        reference: &Keyframe,
        current: &Keyframe,
        initial: Pose2,
    ) -> Result<Alignment, MatchError> {
        if !initial.is_finite() {
            return Err(MatchError::NonFiniteInitialGuess);
        }
        let hyps = line_hypotheses(reference, current, &self.options);
        let mut screened: Vec<(f64, Pose2)> = hyps
            .iter()
            .map(|h| {
                (
                    point_consensus(reference, current, &h.pose, self.options.screen_distance),
                    h.pose,
                )
            })
            .collect();
        screened.sort_by(|a, b| b.0.total_cmp(&a.0));
        screened.truncate(self.options.candidates);
        let mut best: Option<Alignment> = None;
        let mut last_err = None;
        // The caller's guess, no motion (when the guess is a motion: a wrong
        // constant-velocity guess after a turn), then the screened hypotheses.
        let still = (initial.x().hypot(initial.y()) > 1e-9 || initial.theta().abs() > 1e-9)
            .then(Pose2::identity);
        for start in std::iter::once(initial)
            .chain(still)
            .chain(screened.iter().map(|h| h.1))
        {
            match self.local.align(reference, current, start) {
                Ok(a) => {
                    let better = match &best {
                        None => true,
                        Some(b) => {
                            a.inlier_ratio > b.inlier_ratio + 1e-9
                                || ((a.inlier_ratio - b.inlier_ratio).abs() <= 1e-9
                                    && a.residual < b.residual)
                        }
                    };
                    if better {
                        best = Some(a);
                    }
                }
                Err(e) => last_err = Some(e),
            }
        }
        best.ok_or_else(|| last_err.unwrap_or(MatchError::Diverged))
    }
}

/// Fraction of (every other) current point within `dist` of a reference point under
/// `pose`.
pub(crate) fn point_consensus(
    reference: &Keyframe,
    current: &Keyframe,
    pose: &Pose2,
    dist: f64,
) -> f64 {
    let (s, c) = pose.theta().sin_cos();
    let (mut hit, mut n) = (0usize, 0usize);
    for k in (0..current.len()).step_by(2) {
        let (px, py) = (current.x()[k], current.y()[k]);
        n += 1;
        if reference
            .nearest(c * px - s * py + pose.x(), s * px + c * py + pose.y(), dist)
            .is_some()
        {
            hit += 1;
        }
    }
    hit as f64 / n.max(1) as f64
}
