//! Chain registration and global map building (SPEC §5, thesis alg. 1): the first
//! scan fixes the world frame; each next scan is aligned to the previous one starting
//! from odometry (or a constant-velocity guess), the relative motions are composed,
//! and the scan's points and lines are added to the global maps.
use crate::correlative::Correlative;
use crate::hypotheses::decide;
use crate::options::{OptionsError, non_negative, positive, similarity, unit};
use crate::submap::SubmapHistory;
use crate::{
    Alignment, Hypothesis, HypothesisOptions, Keyframe, KeyframeOptions, MatchError, Rejection,
    ScanMatcher,
};
use glm_extract::{LineMap, Scan};
use glm_fit::{Line, LineSimilarity, Moments, Point2, Pose2, Segment, Vector2};
use std::collections::HashSet;
use std::sync::Arc;
use std::time::Instant;

/// The guess for the next relative motion when the log has no odometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MotionModel {
    /// Repeat the last estimated relative motion (the default).
    #[default]
    ConstantVelocity,
    /// Assume no motion.
    Identity,
}

/// Options of [`Mapper`].
///
/// ```
/// assert_eq!(glm_slam::MapperOptions::default().point_resolution, 0.05);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapperOptions {
    /// Guess without odometry. Default [`MotionModel::ConstantVelocity`].
    pub motion_model: MotionModel,
    /// Cell size of the decimated global point map (metres): one point per cell.
    /// Default 0.05 m.
    pub point_resolution: f64,
    /// Similarity test for merging a scan line into a global line.
    /// Default [`LineSimilarity::default`] (3°, 5 cm, a ≥ 0.5).
    pub line_similarity: LineSimilarity,
    /// Largest gap (metres) along the line between a scan segment and a global
    /// segment that are merged. Default 0.5 m.
    pub max_line_gap: f64,
    /// Alignments with a smaller inlier ratio are failures: the guess is used
    /// instead. Default 0.3.
    pub min_inlier_ratio: f64,
    /// For a degenerate alignment, keep the guess's translation along the weak
    /// direction (rather than the matcher's arbitrary value). Default true.
    pub guess_along_weak_direction: bool,
    /// How keyframes are built.
    pub keyframe: KeyframeOptions,
    /// The initial guesses tried, the fitness that picks one, and the limits that
    /// reject an alignment.
    pub hypotheses: HypothesisOptions,
    /// Build the global point and line maps (false: the trajectory only, as when a
    /// pose graph builds the maps from optimised poses). Default true.
    pub build_maps: bool,
}

impl Default for MapperOptions {
    fn default() -> Self {
        MapperOptions {
            motion_model: MotionModel::ConstantVelocity,
            point_resolution: 0.05,
            line_similarity: LineSimilarity::default(),
            max_line_gap: 0.5,
            min_inlier_ratio: 0.3,
            guess_along_weak_direction: true,
            keyframe: KeyframeOptions::default(),
            hypotheses: HypothesisOptions::default(),
            build_maps: true,
        }
    }
}

impl MapperOptions {
    /// Checks every field: `point_resolution` positive, `line_similarity` (scales
    /// positive, threshold in [0, 1]), `max_line_gap` non-negative,
    /// `min_inlier_ratio` in [0, 1], the keyframe and the hypothesis options.
    ///
    /// ```
    /// let o = glm_slam::MapperOptions { min_inlier_ratio: 1.5, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "min_inlier_ratio");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive("point_resolution", self.point_resolution)?;
        similarity("line_similarity", &self.line_similarity)?;
        non_negative("max_line_gap", self.max_line_gap)?;
        unit("min_inlier_ratio", self.min_inlier_ratio)?;
        self.keyframe.validate().map_err(|e| e.within("keyframe"))?;
        self.hypotheses
            .validate()
            .map_err(|e| e.within("hypotheses"))
    }
}

/// A line of the global map: world frame, fitted to all the points of the scan lines
/// merged into it.
#[derive(Debug, Clone)]
pub struct GlobalLine {
    /// The line, world frame.
    pub line: Line,
    /// Its extent, world frame.
    pub segment: Segment,
    /// Supporting points merged into it.
    pub support: usize,
    /// Number of scan lines merged into it.
    pub scans: usize,
    moments: Moments,
}

/// What [`Mapper::add`] did with one scan.
#[derive(Debug, Clone)]
pub struct MapperStep {
    /// Index of the scan in the sequence.
    pub index: usize,
    /// The scan's estimated pose.
    pub world_from_scan: Pose2,
    /// The prior `previous_from_current` (odometry or constant velocity; identity
    /// once the prior has reset after rejections).
    pub guess: Pose2,
    /// The chosen alignment (`None` for the first scan).
    pub alignment: Option<Result<Alignment, MatchError>>,
    /// Whether the alignment was used (else the prior was).
    pub accepted: bool,
    /// Why it was not, when it was not.
    pub rejection: Option<Rejection>,
    /// The hypothesis whose refinement was chosen.
    pub hypothesis: Option<Hypothesis>,
    /// Hypotheses refined for this scan.
    pub hypotheses_tried: usize,
    /// The fitness of the chosen alignment ([`crate::surface_fitness`] by default).
    pub fitness: f64,
    /// The unconstrained direction of translation of a degenerate alignment; the
    /// translation along it was taken from the prior, else the correlative search.
    pub weak_direction: Option<Vector2>,
    /// Wall time of the whole decision (every hypothesis tried), seconds.
    pub align_seconds: f64,
}

/// Chain registration (thesis alg. 1) producing the trajectory, a decimated global
/// point map and a global line map.
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::{Point2, Pose2};
/// use glm_slam::{Mapper, MapperOptions, matcher};
/// let pts: Vec<Point2> = (0..50).map(|i| Point2::new(2.0, -1.0 + 0.04 * i as f64))
///     .chain((0..50).map(|i| Point2::new(2.0 - 0.04 * i as f64, 1.0))).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut lines = LineMap::new();
/// lines.push_fitted(&scan, 0..50, 0.01).unwrap();
/// lines.push_fitted(&scan, 50..100, 0.01).unwrap();
/// let mut m = Mapper::new(matcher("glm").unwrap(), MapperOptions::default()).unwrap();
/// m.add(&scan, &lines, None);
/// let step = m.add(&scan, &lines, None);
/// assert!(step.accepted);
/// assert_eq!(m.trajectory().len(), 2);
/// assert_eq!(m.lines().len(), 2);
/// ```
pub struct Mapper {
    matcher: Box<dyn ScanMatcher>,
    options: MapperOptions,
    trajectory: Vec<Pose2>,
    previous: Option<Arc<Keyframe>>,
    previous_odometry: Option<Pose2>,
    last_motion: Pose2,
    /// False after a rejection: the last motion is no prior.
    prior_valid: bool,
    rejected_in_a_row: usize,
    /// Signed forward speeds (metres per scan) of the last accepted motions that
    /// were not stationary, a ring of [`SPEEDS`]; `speeds_seen` counts them all.
    speeds: [f64; SPEEDS],
    speeds_seen: usize,
    search: Correlative,
    /// The earlier scans of the local submap.
    history: SubmapHistory,
    points: Vec<Point2>,
    cells: HashSet<(i64, i64)>,
    lines: Vec<GlobalLine>,
    failures: usize,
    /// Scratch: the world-frame support points of one scan line.
    line_points: Vec<Point2>,
}

impl Mapper {
    /// A mapper registering with `matcher`, after [`MapperOptions::validate`].
    ///
    /// ```
    /// use glm_slam::{Mapper, MapperOptions, matcher};
    /// let bad = MapperOptions { point_resolution: 0.0, ..Default::default() };
    /// assert!(Mapper::new(matcher("icp").unwrap(), bad).is_err());
    /// ```
    pub fn new(
        matcher: Box<dyn ScanMatcher>,
        options: MapperOptions,
    ) -> Result<Mapper, OptionsError> {
        options.validate()?;
        Ok(Mapper {
            matcher,
            options,
            trajectory: Vec::new(),
            previous: None,
            previous_odometry: None,
            last_motion: Pose2::identity(),
            prior_valid: true,
            rejected_in_a_row: 0,
            speeds: [0.0; SPEEDS],
            speeds_seen: 0,
            search: Correlative::build(options.hypotheses.correlative),
            history: SubmapHistory::default(),
            points: Vec::new(),
            cells: HashSet::new(),
            lines: Vec::new(),
            failures: 0,
            line_points: Vec::new(),
        })
    }

    /// Registers the next scan with its line map and, when the log has it, its
    /// odometry pose (`odom_from_robot`; only differences between scans are used).
    pub fn add(&mut self, scan: &Scan, lines: &LineMap, odometry: Option<Pose2>) -> MapperStep {
        let kf = Keyframe::build(scan, lines, &self.options.keyframe);
        let index = self.trajectory.len();
        let odometry = odometry.filter(|o| o.is_finite());
        let mut step = MapperStep {
            index,
            world_from_scan: Pose2::identity(),
            guess: Pose2::identity(),
            alignment: None,
            accepted: true,
            rejection: None,
            hypothesis: None,
            hypotheses_tried: 0,
            fitness: 0.0,
            weak_direction: None,
            align_seconds: 0.0,
        };
        if let Some(prev) = &self.previous {
            let prior = match (self.previous_odometry, odometry) {
                (Some(a), Some(b)) => Some((Hypothesis::Odometry, a.inverse() * b)),
                _ if !self.prior_valid => None,
                _ => Some(match self.options.motion_model {
                    MotionModel::ConstantVelocity => {
                        (Hypothesis::ConstantVelocity, self.last_motion)
                    }
                    MotionModel::Identity => (Hypothesis::Identity, Pose2::identity()),
                }),
            };
            let guess = prior.map_or(Pose2::identity(), |p| p.1);
            let ho = &self.options.hypotheses;
            // The remembered speed, when the prior does not move (or is gone) and
            // odometry does not measure the motion.
            let still = prior.is_none_or(|(h, p)| {
                h != Hypothesis::Odometry && p.x().hypot(p.y()) < ho.still_translation
            });
            let speed = self.speed();
            // A moving prior far from the remembered speed (drifted along a
            // corridor, or one wrong step) is also checked against that speed.
            let drifted = |v: f64| {
                prior.is_some_and(|(h, p)| {
                    h != Hypothesis::Odometry
                        && (p.x().hypot(p.y()).copysign(p.x()) - v).abs() > ho.cruise_deviation
                })
            };
            let drift = speed.is_some_and(|v| !still && drifted(v));
            let cruise = match speed {
                Some(v) if ho.cruise && (still || drift) => Some(forward(v, guess.theta())),
                _ => None,
            };
            let t0 = Instant::now();
            let submap = if ho.submap.is_on() {
                let world_from_prev = &self.trajectory[index - 1];
                self.history
                    .build(prev, world_from_prev, &ho.submap, &self.options.keyframe)
            } else {
                None
            };
            let d = decide(
                self.matcher.as_ref(),
                &self.search,
                prev,
                submap.as_ref(),
                &kf,
                prior,
                cruise.map(|c| (c, drift)),
                ho,
            );
            step.align_seconds = t0.elapsed().as_secs_f64();
            step.hypothesis = d.hypothesis;
            step.hypotheses_tried = d.tried;
            step.fitness = d.fitness;
            step.rejection = match &d.alignment {
                Err(e) => Some(Rejection::Failed(e.clone())),
                Ok(_) if d.hypothesis.is_none() => Some(Rejection::Implausible),
                Ok(a) if a.inlier_ratio < self.options.min_inlier_ratio => {
                    Some(Rejection::FewInliers)
                }
                // With odometry the prior term counts (odometry measures the
                // motion); a constant-velocity prior only ranks the hypotheses.
                Ok(_) if d.fitness < self.options.hypotheses.min_fitness => Some(Rejection::Unfit),
                Ok(_)
                    if matches!(prior, Some((Hypothesis::Odometry, _)))
                        && d.total < self.options.hypotheses.min_fitness =>
                {
                    Some(Rejection::Unfit)
                }
                Ok(_) => None,
            };
            let motion = match (&d.alignment, &step.rejection) {
                (Ok(a), None) => {
                    let mut p = a.pose;
                    step.weak_direction = a.weak_direction;
                    // Along the unconstrained direction the matcher's value is
                    // arbitrary: the prior's (the remembered speed's when the
                    // prior is stationary or gone), else the correlative search's.
                    let from_speed = cruise.is_some() || ho.weak_from_speed;
                    let along = match speed {
                        Some(v) if from_speed => Some(forward(v, p.theta())),
                        _ => prior.map(|q| q.1),
                    }
                    .or(d.correlative);
                    if let (Some(u), Some(g), true) = (
                        a.weak_direction,
                        along,
                        self.options.guess_along_weak_direction,
                    ) {
                        let s = u.x * (g.x() - p.x()) + u.y * (g.y() - p.y());
                        p = Pose2::new(p.x() + s * u.x, p.y() + s * u.y, p.theta());
                    }
                    self.prior_valid = true;
                    p
                }
                _ => {
                    self.failures += 1;
                    step.accepted = false;
                    // A rejected motion is never reused as velocity: the last
                    // accepted one stays the prior for `prior_patience` rejections
                    // in a row, then none.
                    self.rejected_in_a_row += 1;
                    self.prior_valid =
                        self.rejected_in_a_row <= self.options.hypotheses.prior_patience;
                    guess
                }
            };
            if step.rejection.is_none() {
                self.rejected_in_a_row = 0;
                self.last_motion = motion;
                let t = motion.x().hypot(motion.y());
                if t >= self.options.hypotheses.still_translation {
                    self.speeds[self.speeds_seen % SPEEDS] = t.copysign(motion.x());
                    self.speeds_seen += 1;
                }
            }
            step.guess = guess;
            step.alignment = Some(d.alignment);
            step.world_from_scan = self.trajectory[index - 1] * motion;
        }
        if let (Some(prev), Some(w)) = (&self.previous, index.checked_sub(1)) {
            let o = &self.options.hypotheses.submap;
            self.history
                .advance(prev, self.trajectory[w], step.accepted, o);
        }
        self.trajectory.push(step.world_from_scan);
        if self.options.build_maps {
            self.add_to_maps(scan, lines, &step.world_from_scan);
        }
        self.previous = Some(Arc::new(kf));
        self.previous_odometry = odometry;
        step
    }

    /// The remembered forward speed: the median of the last [`SPEEDS`] moving
    /// accepted motions (robust to a few wrong ones).
    fn speed(&self) -> Option<f64> {
        let n = self.speeds_seen.min(SPEEDS);
        if n == 0 {
            return None;
        }
        let mut v = self.speeds;
        let v = &mut v[..n];
        v.sort_unstable_by(f64::total_cmp);
        Some(v[n / 2])
    }

    fn add_to_maps(&mut self, scan: &Scan, lines: &LineMap, world_from_scan: &Pose2) {
        let res = self.options.point_resolution;
        for (_, p) in scan.valid_points() {
            let w = world_from_scan * &p;
            if res > 0.0 {
                let cell = ((w.x / res).floor() as i64, (w.y / res).floor() as i64);
                if !self.cells.insert(cell) {
                    continue;
                }
            }
            self.points.push(w);
        }
        let pts = &mut self.line_points;
        for (k, ml) in lines.lines().iter().enumerate() {
            let seg = ml.segment.transformed(world_from_scan);
            let line = *seg.line();
            if !line.is_finite() {
                continue;
            }
            pts.clear();
            pts.extend(
                lines
                    .support(k)
                    .iter()
                    .map(|&i| world_from_scan * &scan.point(i)),
            );
            let best = self
                .lines
                .iter()
                .enumerate()
                .filter(|(_, g)| self.options.line_similarity.are_similar(&g.line, &line))
                .filter(|(_, g)| {
                    let (t0, t1) = interval(&g.line, &g.segment);
                    let (u0, u1) = interval(&g.line, &seg);
                    (u0 - t1).max(t0 - u1) <= self.options.max_line_gap
                })
                .map(|(i, g)| (i, self.options.line_similarity.similarity(&g.line, &line)))
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| i);
            match best {
                Some(i) => {
                    let g = &mut self.lines[i];
                    for p in pts.iter() {
                        g.moments.add(p.x, p.y, 1.0);
                    }
                    if let Ok(nl) = g.moments.line() {
                        let ends = [g.segment.start(), g.segment.end(), seg.start(), seg.end()];
                        let ts = ends.map(|p| nl.coordinate(&p));
                        let lo = ts.iter().cloned().fold(f64::INFINITY, f64::min);
                        let hi = ts.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                        g.line = nl;
                        g.segment = Segment::new(nl, nl.point_at(lo), nl.point_at(hi));
                    }
                    g.support += pts.len();
                    g.scans += 1;
                }
                None => {
                    let Some(first) = pts.first() else { continue };
                    let mut m = Moments::with_shift(first.x, first.y);
                    for p in pts.iter() {
                        m.add(p.x, p.y, 1.0);
                    }
                    self.lines.push(GlobalLine {
                        line,
                        segment: seg,
                        support: pts.len(),
                        scans: 1,
                        moments: m,
                    });
                }
            }
        }
    }

    /// The estimated `world_from_scan` of every scan added.
    pub fn trajectory(&self) -> &[Pose2] {
        &self.trajectory
    }

    /// The decimated global point map (world frame), in insertion order.
    pub fn points(&self) -> &[Point2] {
        &self.points
    }

    /// The global line map (world frame).
    pub fn lines(&self) -> &[GlobalLine] {
        &self.lines
    }

    /// The global lines merged from at least two scans: seen more than once, so not
    /// the artefact of a single scan (the lines the map figures of `glm map` and
    /// `glm-eval slam` draw).
    ///
    /// ```
    /// use glm_extract::{LineMap, Scan};
    /// use glm_fit::Point2;
    /// use glm_slam::{Mapper, MapperOptions, matcher};
    /// let pts: Vec<Point2> = (0..50).map(|i| Point2::new(2.0, -1.0 + 0.04 * i as f64))
    ///     .chain((0..50).map(|i| Point2::new(2.0 - 0.04 * i as f64, 1.0))).collect();
    /// let scan = Scan::from_points(&pts).unwrap();
    /// let mut lines = LineMap::new();
    /// lines.push_fitted(&scan, 0..50, 0.01).unwrap();
    /// lines.push_fitted(&scan, 50..100, 0.01).unwrap();
    /// let mut m = Mapper::new(matcher("glm").unwrap(), MapperOptions::default()).unwrap();
    /// m.add(&scan, &lines, None);
    /// assert_eq!(m.confirmed_lines().count(), 0);
    /// m.add(&scan, &lines, None);
    /// assert_eq!(m.confirmed_lines().count(), 2);
    /// ```
    pub fn confirmed_lines(&self) -> impl Iterator<Item = &GlobalLine> {
        self.lines.iter().filter(|l| l.scans >= 2)
    }

    /// Scans whose alignment failed (the guess was used).
    pub fn failures(&self) -> usize {
        self.failures
    }

    /// The matcher's name.
    pub fn matcher_name(&self) -> &str {
        self.matcher.name()
    }

    /// The matcher.
    pub(crate) fn matcher(&self) -> &dyn ScanMatcher {
        self.matcher.as_ref()
    }

    /// The keyframe of the last scan added.
    pub(crate) fn last_keyframe(&self) -> Option<Arc<Keyframe>> {
        self.previous.clone()
    }
}

/// Moving motions whose median is the remembered forward speed.
const SPEEDS: usize = 9;

/// A motion at signed forward speed `v` turning by `theta`: the chord of the arc,
/// at half the rotation.
fn forward(v: f64, theta: f64) -> Pose2 {
    let (s, c) = (0.5 * theta).sin_cos();
    Pose2::new(v * c, v * s, theta)
}

fn interval(line: &Line, seg: &Segment) -> (f64, f64) {
    let (a, b) = (line.coordinate(&seg.start()), line.coordinate(&seg.end()));
    (a.min(b), a.max(b))
}
