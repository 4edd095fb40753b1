//! The Mapper's decision rule (SPEC §5; issue 14): several initial guesses for each
//! scan, each refined by the mapper's matcher, the best kept by one fitness that no
//! matcher optimises, and implausible or unfit alignments rejected.
use crate::correlative::Correlative;
use crate::lines::point_consensus;
use crate::matcher::{assess, pose_change};
use crate::options::{OptionsError, non_negative, positive, unit};
use crate::{
    Alignment, CorrelativeOptions, Keyframe, LineInitOptions, MatchError, ScanMatcher,
    SubmapOptions, line_hypotheses,
};
use glm_fit::Pose2;

/// Where an initial guess of the Mapper came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Hypothesis {
    /// The odometry difference between the two scans.
    Odometry,
    /// The last accepted relative motion, repeated.
    ConstantVelocity,
    /// No motion.
    Identity,
    /// The best line-map hypothesis ([`line_hypotheses`], screened by point consensus).
    Lines,
    /// The correlative search around the prior ([`Correlative`]).
    Correlative,
    /// The prior's rotation with the robot's remembered forward speed (the median
    /// of its last accepted motions that translated): a robot that turned on the
    /// spot, or whose prior reset after a rejection, resumes its speed.
    Cruise,
    /// The prior (else the cruise guess) refined against the local submap
    /// ([`SubmapOptions::hypothesis`]).
    Submap,
}

impl Hypothesis {
    /// A short name (`odometry`, `constant-velocity`, `identity`, `lines`,
    /// `correlative`, `cruise`, `submap`).
    ///
    /// ```
    /// assert_eq!(glm_slam::Hypothesis::Lines.name(), "lines");
    /// ```
    pub fn name(&self) -> &'static str {
        match self {
            Hypothesis::Odometry => "odometry",
            Hypothesis::ConstantVelocity => "constant-velocity",
            Hypothesis::Identity => "identity",
            Hypothesis::Lines => "lines",
            Hypothesis::Correlative => "correlative",
            Hypothesis::Cruise => "cruise",
            Hypothesis::Submap => "submap",
        }
    }
}

/// Options of the Mapper's hypotheses, fitness and rejection.
///
/// ```
/// let o = glm_slam::HypothesisOptions::default();
/// assert_eq!(o.fitness_distance, 0.05);
/// assert!(o.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HypothesisOptions {
    /// Try identity, the line-map guess and the correlative search besides the prior
    /// (odometry or constant velocity); when false only the prior is refined.
    /// Default true.
    pub enabled: bool,
    /// A refined hypothesis at least this fit is taken without trying the rest (the
    /// fast path); 1 or more tries every hypothesis. Default 0.9.
    pub accept_fitness: f64,
    /// Distance defining the fitness: the (range-weighted) share of current points
    /// within it of the reference's surface ([`surface_fitness`]), or of a
    /// reference point when `fitness_radius` is 0 ([`fitness`]) (metres).
    /// Default 0.05 m.
    pub fitness_distance: f64,
    /// Radius of the fitness's surface (metres): a current point also counts when it
    /// is within `fitness_distance` of the line of its nearest reference point
    /// within this radius ([`surface_fitness`]); 0 counts distances to reference
    /// points only ([`fitness`]). Default 0.3 m.
    pub fitness_radius: f64,
    /// Weight of the prior in the fitness: subtracted per metre of distance from the
    /// prior (rotation counted as its arc at 1 m). Default 0.1 per metre.
    pub prior_weight: f64,
    /// The same weight when the prior is odometry (which measures the motion).
    /// Default 0.2 per metre.
    pub odometry_weight: f64,
    /// Alignments whose fitness is below this are rejected; with odometry, whose
    /// fitness minus the prior term is. Default 0.25.
    pub min_fitness: f64,
    /// Largest plausible translation between consecutive scans (metres); larger
    /// alignments are rejected. With odometry, the largest plausible deviation
    /// from it. Default 3.5 m.
    pub max_translation: f64,
    /// Largest plausible rotation between consecutive scans (radians); with
    /// odometry, from it. Default 100°.
    pub max_rotation: f64,
    /// Consecutive rejections after which the constant-velocity prior resets to
    /// none (until then it stays the last accepted motion; a rejected motion is
    /// never one). Default 0: the prior resets at the first rejection.
    pub prior_patience: usize,
    /// Motions translating less than this (metres) are stationary: they do not
    /// update the remembered forward speed, and a stationary prior is followed by the
    /// [`Hypothesis::Cruise`] guess. Default 0.1 m.
    pub still_translation: f64,
    /// Try the [`Hypothesis::Cruise`] guess when the prior is stationary or absent,
    /// and take a degenerate alignment's translation along its weak direction from
    /// the remembered speed in that case. Default true.
    pub cruise: bool,
    /// Also try the [`Hypothesis::Cruise`] guess when the moving prior's translation
    /// differs from the remembered speed by more than this (metres): a prior that
    /// drifted short along a corridor (where each alignment's along-corridor value
    /// is the prior's) is not repeated for ever. `f64::INFINITY`: only after a
    /// stationary or absent prior. Default 0.2 m.
    pub cruise_deviation: f64,
    /// When the cruise guess is tried because the prior drifted from the
    /// remembered speed, the prior term measures the distance from the cruise guess
    /// alone (the remembered speed is the robust prior); false: from the nearer of
    /// the two. Default false.
    pub cruise_prior: bool,
    /// A degenerate alignment takes its translation along the weak direction from
    /// the remembered speed whenever the robot has one (else only when the cruise
    /// guess was tried). Default false.
    pub weak_from_speed: bool,
    /// When the refined correlative pose is not fit enough to stop, the search's
    /// own (unrefined) pose competes too. Default true.
    pub unrefined_correlative: bool,
    /// The correlative search (its window is centred on the prior).
    pub correlative: CorrelativeOptions,
    /// The line-map hypotheses.
    pub lines: LineInitOptions,
    /// The local submap: the reference of the refinement and of the fitness.
    pub submap: SubmapOptions,
}

impl Default for HypothesisOptions {
    fn default() -> Self {
        HypothesisOptions {
            enabled: true,
            accept_fitness: 0.9,
            fitness_distance: 0.05,
            fitness_radius: 0.3,
            prior_weight: 0.1,
            odometry_weight: 0.2,
            min_fitness: 0.25,
            max_translation: 3.5,
            max_rotation: 100f64.to_radians(),
            prior_patience: 0,
            still_translation: 0.1,
            cruise: true,
            cruise_deviation: 0.2,
            cruise_prior: false,
            weak_from_speed: false,
            unrefined_correlative: true,
            correlative: CorrelativeOptions::default(),
            lines: LineInitOptions {
                max_translation: 4.0,
                ..LineInitOptions::default()
            },
            submap: SubmapOptions::default(),
        }
    }
}

impl HypothesisOptions {
    /// Checks every field: `accept_fitness` non-negative, `fitness_distance`,
    /// `max_translation` and `max_rotation` positive, the weights non-negative,
    /// `min_fitness` in [0, 1], and the correlative and line options.
    ///
    /// ```
    /// let o = glm_slam::HypothesisOptions { min_fitness: 2.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "min_fitness");
    /// let inf = glm_slam::HypothesisOptions { cruise_deviation: f64::INFINITY, ..Default::default() };
    /// assert!(inf.validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        non_negative("accept_fitness", self.accept_fitness)?;
        positive("fitness_distance", self.fitness_distance)?;
        non_negative("fitness_radius", self.fitness_radius)?;
        non_negative("prior_weight", self.prior_weight)?;
        non_negative("odometry_weight", self.odometry_weight)?;
        unit("min_fitness", self.min_fitness)?;
        positive("max_translation", self.max_translation)?;
        positive("max_rotation", self.max_rotation)?;
        non_negative("still_translation", self.still_translation)?;
        // +∞ is allowed: the cruise guess only after a stationary or absent prior.
        if self.cruise_deviation.is_nan() || self.cruise_deviation < 0.0 {
            return Err(OptionsError::new(
                "cruise_deviation",
                "must be non-negative (+inf allowed)",
            ));
        }
        self.correlative
            .validate()
            .map_err(|e| e.within("correlative"))?;
        self.lines.validate().map_err(|e| e.within("lines"))?;
        self.submap.validate().map_err(|e| e.within("submap"))
    }
}

/// The share of `current`'s points within `distance` of a reference point when
/// placed at `pose` (`reference_from_current`), in [0, 1]: the likelihood field of
/// the reference thresholded at `distance`, which no matcher optimises directly.
///
/// ```
/// use glm_extract::Scan;
/// use glm_fit::{Point2, Pose2};
/// use glm_slam::{Keyframe, fitness};
/// let pts: Vec<Point2> = (0..20).map(|i| Point2::new(2.0, -1.0 + 0.1 * i as f64)).collect();
/// let kf = Keyframe::from_scan(&Scan::from_points(&pts).unwrap());
/// assert_eq!(fitness(&kf, &kf, &Pose2::identity(), 0.05), 1.0);
/// assert_eq!(fitness(&kf, &kf, &Pose2::new(0.5, 0.0, 0.0), 0.05), 0.0);
/// ```
pub fn fitness(reference: &Keyframe, current: &Keyframe, pose: &Pose2, distance: f64) -> f64 {
    let (s, c) = pose.theta().sin_cos();
    let mut hit = 0usize;
    for (&px, &py) in current.x().iter().zip(current.y()) {
        let (qx, qy) = (c * px - s * py + pose.x(), s * px + c * py + pose.y());
        hit += reference.nearest(qx, qy, distance).is_some() as usize;
    }
    hit as f64 / current.len().max(1) as f64
}

/// Ranges above this (metres) weigh as much as it in [`surface_fitness`].
pub const SURFACE_RANGE_CAP: f64 = 10.0;

/// The share of `current`'s points on the reference's surface when placed at `pose`
/// (`reference_from_current`), in [0, 1], each point weighted by its range (capped at
/// [`SURFACE_RANGE_CAP`]): a point counts when its nearest reference point within
/// `radius` is within `distance` of it, or within `distance` of that point's line
/// (its GLM line, else its local tangent). Unlike [`fitness`] it does not depend on
/// where the two scans' beams happen to sample a wall, nor on how densely: along a
/// corridor, point-to-point distances and the dense near returns both favour no
/// motion (the same beams hit the walls at the same places).
///
/// ```
/// use glm_extract::Scan;
/// use glm_fit::{Point2, Pose2};
/// use glm_slam::{Keyframe, surface_fitness};
/// let pts: Vec<Point2> = (0..20).map(|i| Point2::new(2.0, -1.0 + 0.1 * i as f64)).collect();
/// let kf = Keyframe::from_scan(&Scan::from_points(&pts).unwrap());
/// // Half a sample spacing along the wall: off every point, still on the wall.
/// let along = Pose2::new(0.0, 0.05, 0.0);
/// assert_eq!(surface_fitness(&kf, &kf, &along, 0.02, 0.3), 1.0);
/// assert_eq!(glm_slam::fitness(&kf, &kf, &along, 0.02), 0.0);
/// assert_eq!(surface_fitness(&kf, &kf, &Pose2::new(0.5, 0.0, 0.0), 0.05, 0.3), 0.0);
/// ```
pub fn surface_fitness(
    reference: &Keyframe,
    current: &Keyframe,
    pose: &Pose2,
    distance: f64,
    radius: f64,
) -> f64 {
    let (s, c) = pose.theta().sin_cos();
    let d2 = distance * distance;
    let (line_of, normals) = (reference.line_of(), reference.line_normals());
    let mut hit = 0.0;
    let mut all = 0.0;
    for (&px, &py) in current.x().iter().zip(current.y()) {
        // Beams sample a surface at a spacing proportional to range: weighting by
        // range measures surface length, so the dense returns of nearby walls (which
        // match best with no motion along a corridor) do not dominate.
        let w = (px * px + py * py).sqrt().min(SURFACE_RANGE_CAP);
        all += w;
        let (qx, qy) = (c * px - s * py + pose.x(), s * px + c * py + pose.y());
        let Some((j, e2)) = reference.nearest(qx, qy, radius.max(distance)) else {
            continue;
        };
        let on = e2 <= d2 || {
            let l = line_of[j];
            let n = if l != crate::NO_LINE {
                Some(normals[l as usize])
            } else {
                reference.normal(j)
            };
            n.is_some_and(|[nx, ny]| {
                (nx * (qx - reference.x()[j]) + ny * (qy - reference.y()[j])).abs() <= distance
            })
        };
        hit += if on { w } else { 0.0 };
    }
    if all > 0.0 { hit / all } else { 0.0 }
}

/// Why the Mapper did not use an alignment.
#[derive(Debug, Clone, PartialEq)]
pub enum Rejection {
    /// Every hypothesis failed to align; the last error.
    Failed(MatchError),
    /// The best alignment moves more than the plausible motion.
    Implausible,
    /// The best alignment's fitness (minus the prior term, with odometry) is below
    /// the minimum.
    Unfit,
    /// The matcher's own inlier ratio is below [`crate::MapperOptions::min_inlier_ratio`].
    FewInliers,
}

/// The outcome of the decision rule for one pair.
#[derive(Debug, Clone)]
pub(crate) struct Decision {
    pub alignment: Result<Alignment, MatchError>,
    pub hypothesis: Option<Hypothesis>,
    pub fitness: f64,
    /// `fitness` minus the prior term.
    pub total: f64,
    pub tried: usize,
    /// The correlative search's pose, when it was run.
    pub correlative: Option<Pose2>,
}

/// Within the plausible motion: the motion itself, or with odometry its deviation
/// from the odometry (which measures the motion, however large).
fn plausible(p: &Pose2, prior: Option<(Hypothesis, Pose2)>, o: &HypothesisOptions) -> bool {
    let m = match prior {
        Some((Hypothesis::Odometry, q)) => q.inverse() * *p,
        _ => *p,
    };
    m.x().hypot(m.y()) <= o.max_translation
        && glm_fit::wrap_angle(m.theta()).abs() <= o.max_rotation
}

/// Refines every hypothesis in turn (prior first), keeps the best plausible one by
/// fitness (share within [`HypothesisOptions::fitness_distance`] minus the prior
/// term), stopping early at [`HypothesisOptions::accept_fitness`]. `submap`, when
/// given (in `reference`'s frame), replaces `reference` in the refinement and the
/// fitness (and the correlative search) as [`HypothesisOptions::submap`] says; the
/// line-map hypotheses use `reference`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn decide(
    matcher: &dyn ScanMatcher,
    search: &Correlative,
    reference: &Keyframe,
    submap: Option<&Keyframe>,
    current: &Keyframe,
    prior: Option<(Hypothesis, Pose2)>,
    cruise: Option<(Pose2, bool)>,
    o: &HypothesisOptions,
) -> Decision {
    // The cruise guess, and whether it is tried because the prior drifted.
    let (cruise, drifted) = match cruise {
        Some((c, d)) => (Some(c), d),
        None => (None, false),
    };
    let pick = |on: bool| submap.filter(|_| on).unwrap_or(reference);
    let (target, scored) = (pick(o.submap.refine), pick(o.submap.fitness));
    let score = |p: &Pose2| {
        let share = if o.fitness_radius > 0.0 {
            surface_fitness(scored, current, p, o.fitness_distance, o.fitness_radius)
        } else {
            fitness(scored, current, p, o.fitness_distance)
        };
        // The prior's term; with the cruise guess, the nearer of the two (the
        // robot either repeats its last motion or resumes its speed).
        let term = |q: &Pose2, w: f64| {
            let (dt, dr) = pose_change(p, q);
            w * (dt + dr)
        };
        let penalty = match (prior, cruise) {
            (Some((Hypothesis::Odometry, q)), _) => term(&q, o.odometry_weight),
            (Some(_), Some(c)) if drifted && o.cruise_prior => term(&c, o.prior_weight),
            (Some((_, q)), Some(c)) => term(&q, o.prior_weight).min(term(&c, o.prior_weight)),
            (Some((_, q)), None) => term(&q, o.prior_weight),
            (None, Some(c)) => term(&c, o.prior_weight),
            (None, None) => 0.0,
        };
        (share, share - penalty)
    };
    let mut d = Decision {
        alignment: Err(MatchError::Diverged),
        hypothesis: None,
        fitness: 0.0,
        total: f64::NEG_INFINITY,
        tried: 0,
        correlative: None,
    };
    let mut best_total = f64::NEG_INFINITY;
    let mut last_err = None;
    let centre = prior.map_or(Pose2::identity(), |p| p.1);
    // Keeps `r` when it is the best plausible alignment so far; true when it is fit
    // enough to stop.
    let mut take = |h: Hypothesis, r: Result<Alignment, MatchError>, d: &mut Decision| -> bool {
        match r {
            Ok(a) if plausible(&a.pose, prior, o) => {
                let (share, total) = score(&a.pose);
                if total > best_total {
                    best_total = total;
                    d.alignment = Ok(a);
                    d.hypothesis = Some(h);
                    d.fitness = share;
                    d.total = total;
                }
                share >= o.accept_fitness
            }
            Ok(a) => {
                if d.hypothesis.is_none() && last_err.is_none() {
                    // Kept only to report it when nothing plausible turns up.
                    d.alignment = Ok(a);
                }
                false
            }
            Err(e) => {
                last_err = Some(e);
                false
            }
        }
    };
    let mut consider = |h: Hypothesis, on: &Keyframe, start: Pose2, d: &mut Decision| -> bool {
        d.tried += 1;
        take(h, matcher.align(on, current, start), d)
    };
    if let Some((h, p)) = prior
        && (consider(h, target, p, &mut d) || !o.enabled)
    {
        return d;
    }
    if !o.enabled {
        // No prior and no other hypothesis: no motion.
        consider(Hypothesis::Identity, target, Pose2::identity(), &mut d);
        return d;
    }
    if let Some(sub) = submap.filter(|_| o.submap.hypothesis)
        && let Some(start) = prior.map(|p| p.1).or(cruise)
        && consider(Hypothesis::Submap, sub, start, &mut d)
    {
        return d;
    }
    if let Some(c) = cruise
        && consider(Hypothesis::Cruise, target, c, &mut d)
    {
        return d;
    }
    let moving = prior.is_some_and(|(_, p)| p.x().hypot(p.y()) > 1e-9 || p.theta().abs() > 1e-9);
    if (prior.is_none() || moving)
        && consider(Hypothesis::Identity, target, Pose2::identity(), &mut d)
    {
        return d;
    }
    let lines = line_hypotheses(reference, current, &o.lines);
    let top = lines
        .iter()
        .map(|h| {
            let c = point_consensus(reference, current, &h.pose, o.lines.screen_distance);
            (c, h.pose)
        })
        .max_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((_, p)) = top
        && consider(Hypothesis::Lines, target, p, &mut d)
    {
        return d;
    }
    if let Ok(c) = search.search(pick(o.submap.search), current, centre) {
        d.correlative = Some(c.pose);
        d.tried += 1;
        let refined = matcher.align(target, current, c.pose);
        // The refinement can leave a right search pose for a wrong minimum: when it
        // moves farther than four search steps, the search's own pose competes by the
        // same fitness.
        let left = refined.as_ref().map_or(true, |a| {
            let (dt, dr) = pose_change(&a.pose, &c.pose);
            dt > 4.0 * o.correlative.resolution || dr > 4.0 * c.angular_step
        });
        if !take(Hypothesis::Correlative, refined, &mut d) && left && o.unrefined_correlative {
            let lo = &o.correlative.local;
            let mut a = assess(target, current, c.pose, 0, 0.0, lo);
            a.covariance = c.covariance;
            take(Hypothesis::Correlative, Ok(a), &mut d);
        }
    }
    if d.hypothesis.is_none()
        && let (Some(e), false) = (last_err, d.alignment.is_ok())
    {
        d.alignment = Err(e);
    }
    d
}
