//! Scan matching and global map building evaluated against reference poses (SPEC §5;
//! thesis §5.2, figs. 5.7–5.8): the rows `glm-eval slam` writes to `results.json`.
//!
//! - [`SlamDataset::prepare`]: scans with their line maps (extracted once per dataset)
//!   and their reference poses, optionally odometry.
//! - [`run_matcher`]: the [`glm_slam::Mapper`] chain with one matcher, from the
//!   odometry guess when the dataset has odometry, else a constant-velocity guess;
//!   RPE of every consecutive pair against the reference, ATE when simulated. A pair
//!   *succeeds* ([`succeeded`]) when its RPE is below 0.10 m and 2°.
//! - [`map_figure`]: the SVG of a map (points grey, lines black, trajectory).
use crate::EvalError;
use glm_extract::{Extractor, LineMap, Scan};
use glm_fit::{Point2, Pose2, rng_from_seed};
use glm_io::SvgFigure;
use glm_slam::{
    Keyframe, Mapper, MapperOptions, MotionModel, PoseError, ate, matcher, mean_std, relative,
    surface_fitness,
};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// One row of `"slam"` in results.json.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SlamRow {
    /// Dataset name (`benchmark`, `intel-corrected`, …; a beam-step variant adds
    /// ` step=180/(n-1)` or ` step=180/n`).
    pub dataset: String,
    /// Matcher registry name.
    pub matcher: String,
    /// Guess of each registration: `odometry` or `constant-velocity`.
    pub guess: String,
    /// Scans registered.
    pub scans: usize,
    /// Mean RPE translation over the successful pairs, metres.
    #[serde(deserialize_with = "nan_if_null")]
    pub rpe_trans_mean_m: f64,
    /// Standard deviation of the same, metres.
    #[serde(deserialize_with = "nan_if_null")]
    pub rpe_trans_std_m: f64,
    /// Mean RPE rotation over the successful pairs, degrees.
    #[serde(deserialize_with = "nan_if_null")]
    pub rpe_rot_mean_deg: f64,
    /// Standard deviation of the same, degrees.
    #[serde(deserialize_with = "nan_if_null")]
    pub rpe_rot_std_deg: f64,
    /// Mean RPE translation over all pairs, metres.
    #[serde(deserialize_with = "nan_if_null")]
    pub rpe_all_trans_mean_m: f64,
    /// Mean RPE rotation over all pairs, degrees.
    #[serde(deserialize_with = "nan_if_null")]
    pub rpe_all_rot_mean_deg: f64,
    /// ATE after the best rigid alignment, metres (simulated data only).
    pub ate_m: Option<f64>,
    /// Mean time per alignment, ms.
    #[serde(deserialize_with = "nan_if_null")]
    pub mean_ms: f64,
    /// Largest time of one alignment, ms.
    pub max_ms: f64,
    /// Mean time of the line extraction per scan, ms (not included in `mean_ms`).
    pub extract_mean_ms: f64,
    /// Pairs whose alignment failed (error or too few inliers: the guess was used).
    pub failures: usize,
    /// Pairs with RPE < 0.10 m and < 2°, over all pairs.
    pub success_rate: f64,
    /// Least-squares slope (through the origin) of estimated against reference
    /// rotation between consecutive scans, over the successful pairs (1 when the
    /// beam step is right; a step wrong by a factor k gives about k). NaN (`null` in
    /// JSON) when no pair succeeded with a rotation.
    #[serde(deserialize_with = "nan_if_null")]
    pub rotation_slope: f64,
    /// The Mapper's decisions over the pairs (absent in rows written before it).
    #[serde(default)]
    pub summary: Option<SlamSummary>,
}

/// How the Mapper decided over a dataset: which hypotheses won, degeneracy,
/// failure stretches and time.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct SlamSummary {
    /// Accepted pairs per winning hypothesis (`constant-velocity`, `identity`,
    /// `lines`, `correlative`, `odometry`).
    pub hypothesis_wins: std::collections::BTreeMap<String, usize>,
    /// Pairs whose chosen alignment was degenerate.
    pub degenerate: usize,
    /// Longest run of consecutive pairs failing the RPE test.
    pub longest_failed_run: usize,
    /// Median time per pair (every hypothesis tried), ms (NaN, `null` in JSON, without such pairs).
    #[serde(deserialize_with = "nan_if_null")]
    pub median_ms: f64,
    /// Median time of the pairs decided by their first hypothesis, ms (NaN, `null` in JSON, without such pairs).
    #[serde(deserialize_with = "nan_if_null")]
    pub median_first_ms: f64,
    /// Mean number of hypotheses refined per pair.
    pub mean_hypotheses: f64,
    /// Success over the tuning pairs ([`tuning_pair`]), the only pairs the Mapper's
    /// defaults were chosen on (0 in rows written before it).
    #[serde(default)]
    pub success_tune: f64,
    /// Success over the reporting pairs (the others).
    #[serde(default)]
    pub success_report: f64,
}

/// Pairs per block of the tuning split ([`tuning_pair`]).
pub const SPLIT_BLOCK: usize = 25;

/// Whether pair `index` (its current scan) is a tuning pair: the pairs fall into
/// blocks of [`SPLIT_BLOCK`] consecutive pairs, even blocks tune and odd blocks
/// report. Blocks rather than alternate pairs because neighbouring pairs share the
/// scene and the robot's motion (an even/odd split would tune on near copies of
/// the reported pairs); blocks rather than halves so that both sides cover every
/// part of a log.
///
/// ```
/// use glm_eval::slam::tuning_pair;
/// assert!(tuning_pair(1) && tuning_pair(24) && !tuning_pair(25) && tuning_pair(50));
/// ```
pub fn tuning_pair(index: usize) -> bool {
    (index / SPLIT_BLOCK).is_multiple_of(2)
}

/// One consecutive pair of a run: the estimated and reference relative poses, the
/// error and the Mapper's decision (a row of `glm-eval slam --pairs`).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SlamPair {
    /// Index of the current scan (the pair is `index − 1 → index`).
    pub index: usize,
    /// Estimated relative pose (x m, y m, θ rad).
    pub estimated: [f64; 3],
    /// Reference relative pose (x m, y m, θ rad).
    pub reference: [f64; 3],
    /// RPE translation, metres.
    pub error_m: f64,
    /// RPE rotation, degrees.
    pub error_deg: f64,
    /// RPE below 0.10 m and 2°.
    pub success: bool,
    /// Whether the Mapper accepted the alignment.
    pub accepted: bool,
    /// The winning hypothesis (`none` when nothing aligned plausibly).
    pub hypothesis: String,
    /// Hypotheses refined.
    pub tried: usize,
    /// Fitness of the chosen alignment.
    pub fitness: f64,
    /// Whether the chosen alignment was degenerate.
    pub degenerate: bool,
    /// Time of the decision, ms.
    pub ms: f64,
    /// [`glm_slam::surface_fitness`] of the reference relative pose: above `fitness` when
    /// the fitness preferred the reference to the chosen alignment.
    pub reference_fitness: f64,
    /// The matcher refined from the reference relative pose: its fitness and its
    /// distance from the reference (metres). A fitness above `fitness` means the
    /// decision missed a better alignment near the truth (no hypothesis reached it).
    pub reference_refined: [f64; 2],
    /// The pair matched the other way (the previous scan onto the current one, from
    /// the inverse estimate): its disagreement with the estimate (metres, degrees),
    /// its fitness and the fitness of the inverse reference pose that way. Both ways
    /// agreeing and fitting better than the reference is evidence against the
    /// reference pose.
    pub reverse: [f64; 4],
}

impl SlamPair {
    /// The CSV header of [`SlamPair::csv`] (after `dataset,matcher,`).
    pub const CSV_HEADER: &'static str = "index,est_x,est_y,est_theta,ref_x,ref_y,ref_theta,error_m,error_deg,success,accepted,hypothesis,tried,fitness,degenerate,ms,ref_fitness,ref_refined_fitness,ref_refined_m,rev_m,rev_deg,rev_fitness,rev_ref_fitness";

    /// The pair as one CSV line (no newline), columns of [`SlamPair::CSV_HEADER`].
    ///
    /// ```
    /// let p = glm_eval::slam::SlamPair { index: 1, estimated: [0.0; 3], reference: [0.0; 3],
    ///     error_m: 0.0, error_deg: 0.0, success: true, accepted: true,
    ///     hypothesis: "identity".into(), tried: 1, fitness: 1.0, degenerate: false, ms: 0.5,
    ///     reference_fitness: 1.0, reference_refined: [1.0, 0.0], reverse: [0.0, 0.0, 1.0, 1.0] };
    /// assert!(p.csv().starts_with("1,0.000000,"));
    /// ```
    pub fn csv(&self) -> String {
        let [ex, ey, et] = self.estimated;
        let [rx, ry, rt] = self.reference;
        format!(
            "{},{ex:.6},{ey:.6},{et:.6},{rx:.6},{ry:.6},{rt:.6},{:.6},{:.4},{},{},{},{},{:.4},{},{:.3},{:.4},{:.4},{:.4},{:.4},{:.3},{:.4},{:.4}",
            self.index,
            self.error_m,
            self.error_deg,
            self.success,
            self.accepted,
            self.hypothesis,
            self.tried,
            self.fitness,
            self.degenerate,
            self.ms,
            self.reference_fitness,
            self.reference_refined[0],
            self.reference_refined[1],
            self.reverse[0],
            self.reverse[1],
            self.reverse[2],
            self.reverse[3]
        )
    }
}

/// JSON writes NaN as `null`: read it back as NaN.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// A dataset ready for mapping: scans with their lines and reference poses.
///
/// ```
/// use glm_eval::slam::SlamDataset;
/// use glm_extract::{Scan, ScanGeometry};
/// use glm_fit::Pose2;
/// let scan = Scan::new(ScanGeometry::sick_lms(), vec![2.0; 361]).unwrap();
/// let ex = glm_extract::extractor("iepf").unwrap();
/// let d = SlamDataset::prepare("one", vec![scan], vec![Pose2::identity()], None, ex.as_ref(), &|| {});
/// assert_eq!(d.scans.len(), 1);
/// ```
#[derive(Debug, Clone)]
pub struct SlamDataset {
    /// Dataset name (`benchmark`, a log name, …).
    pub name: String,
    /// Every scan with its line map.
    pub scans: Vec<(Scan, LineMap)>,
    /// Reference pose of every scan.
    pub truth: Vec<Pose2>,
    /// Odometry of every scan, if the dataset has one usable as a guess.
    pub odometry: Option<Vec<Pose2>>,
    /// Mean time of the line extraction per scan, ms.
    pub extract_mean_ms: f64,
}

impl SlamDataset {
    /// Extracts the lines of every scan with `ex` (scan `i` draws from
    /// `rng_from_seed(i)`), timing each call; `progress` is called once per scan.
    pub fn prepare(
        name: &str,
        scans: Vec<Scan>,
        truth: Vec<Pose2>,
        odometry: Option<Vec<Pose2>>,
        ex: &dyn Extractor,
        progress: &(dyn Fn() + Sync),
    ) -> SlamDataset {
        SlamDataset::prepare_seeded(name, scans, truth, odometry, ex, 0, progress)
    }

    /// [`SlamDataset::prepare`] with the extractor's seeds shifted: scan `i` draws
    /// from `rng_from_seed(i + (seed << 32))` (seed 0 is `prepare`).
    ///
    /// ```
    /// use glm_eval::slam::SlamDataset;
    /// use glm_extract::{Scan, ScanGeometry};
    /// use glm_fit::Pose2;
    /// let scan = Scan::new(ScanGeometry::sick_lms(), vec![2.0; 361]).unwrap();
    /// let ex = glm_extract::extractor("iepf").unwrap();
    /// let d = SlamDataset::prepare_seeded("one", vec![scan], vec![Pose2::identity()], None, ex.as_ref(), 3, &|| {});
    /// assert_eq!(d.scans.len(), 1);
    /// ```
    pub fn prepare_seeded(
        name: &str,
        scans: Vec<Scan>,
        truth: Vec<Pose2>,
        odometry: Option<Vec<Pose2>>,
        ex: &dyn Extractor,
        seed: u64,
        progress: &(dyn Fn() + Sync),
    ) -> SlamDataset {
        let mut out = Vec::with_capacity(scans.len());
        let mut total = 0.0;
        for (i, s) in scans.into_iter().enumerate() {
            let mut rng = rng_from_seed(i as u64 + (seed << 32));
            let t0 = Instant::now();
            let lines = ex.extract(&s, &mut rng);
            total += t0.elapsed().as_secs_f64();
            out.push((s, lines));
            progress();
        }
        let n = out.len().max(1) as f64;
        SlamDataset {
            name: name.to_string(),
            scans: out,
            truth,
            odometry,
            extract_mean_ms: 1e3 * total / n,
        }
    }
}

/// Whether a pair succeeded: its RPE is below 0.10 m and 2°.
///
/// ```
/// let e = glm_slam::PoseError { translation: 0.05, rotation: 0.01 };
/// assert!(glm_eval::slam::succeeded(&e));
/// ```
pub fn succeeded(e: &PoseError) -> bool {
    e.translation < 0.10 && e.rotation < 2f64.to_radians()
}

/// Runs the matcher registered as `matcher_name` over a dataset; returns its row,
/// the mapper (for the figure) and every pair. `progress` is called once per scan.
///
/// ```
/// use glm_eval::slam::{SlamDataset, run_matcher};
/// use glm_extract::{Scan, ScanGeometry};
/// use glm_fit::Pose2;
/// let scan = Scan::new(ScanGeometry::sick_lms(), vec![2.0; 361]).unwrap();
/// let ex = glm_extract::extractor("iepf").unwrap();
/// let d = SlamDataset::prepare("one", vec![scan.clone(), scan], vec![Pose2::identity(); 2], None, ex.as_ref(), &|| {});
/// let (row, _, pairs) = run_matcher(&d, "icp", &|| {}).unwrap();
/// assert_eq!(row.scans, 2);
/// assert_eq!(pairs.len(), 1);
/// assert!(run_matcher(&d, "nope", &|| {}).is_err());
/// ```
pub fn run_matcher(
    d: &SlamDataset,
    matcher_name: &str,
    progress: &(dyn Fn() + Sync),
) -> Result<(SlamRow, Mapper, Vec<SlamPair>), EvalError> {
    let opts = MapperOptions {
        motion_model: MotionModel::ConstantVelocity,
        ..MapperOptions::default()
    };
    run_matcher_with(d, matcher_name, opts, progress)
}

/// [`run_matcher`] with explicit Mapper options (e.g. another
/// [`glm_slam::SubmapOptions::scans`]).
///
/// ```
/// use glm_eval::slam::{SlamDataset, run_matcher_with};
/// use glm_extract::{Scan, ScanGeometry};
/// use glm_fit::Pose2;
/// let scan = Scan::new(ScanGeometry::sick_lms(), vec![2.0; 361]).unwrap();
/// let ex = glm_extract::extractor("iepf").unwrap();
/// let d = SlamDataset::prepare("one", vec![scan.clone(), scan], vec![Pose2::identity(); 2], None, ex.as_ref(), &|| {});
/// let mut o = glm_slam::MapperOptions::default();
/// o.hypotheses.submap.scans = 0;
/// assert!(run_matcher_with(&d, "glm", o, &|| {}).is_err());
/// ```
pub fn run_matcher_with(
    d: &SlamDataset,
    matcher_name: &str,
    opts: MapperOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<(SlamRow, Mapper, Vec<SlamPair>), EvalError> {
    let m = matcher(matcher_name)?;
    let mut mapper = Mapper::new(m, opts)?;
    let mut times = Vec::with_capacity(d.scans.len());
    let mut steps = Vec::with_capacity(d.scans.len());
    for (i, (scan, lines)) in d.scans.iter().enumerate() {
        let odom = d.odometry.as_ref().map(|o| o[i]);
        let step = mapper.add(scan, lines, odom);
        if i > 0 {
            times.push(step.align_seconds * 1e3);
            steps.push(step);
        }
        progress();
    }
    let traj = mapper.trajectory();
    let mut errors = Vec::new();
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for i in 1..traj.len() {
        let est = relative(&traj[i - 1], &traj[i]);
        let tru = relative(&d.truth[i - 1], &d.truth[i]);
        let e = PoseError::between(&est, &tru);
        if succeeded(&e) {
            sxy += est.theta() * tru.theta();
            sxx += tru.theta() * tru.theta();
        }
        errors.push(e);
    }
    let keyframes: Vec<Keyframe> = d.scans.iter().map(|(s, l)| Keyframe::new(s, l)).collect();
    let check = matcher(matcher_name)?;
    let share = |r: &Keyframe, c: &Keyframe, p: &Pose2| {
        surface_fitness(
            r,
            c,
            p,
            opts.hypotheses.fitness_distance,
            opts.hypotheses.fitness_radius,
        )
    };
    let fd = opts.hypotheses.fitness_distance;
    let fr = opts.hypotheses.fitness_radius;
    let pairs: Vec<SlamPair> = steps
        .iter()
        .zip(&errors)
        .map(|(st, e)| {
            let i = st.index;
            let est = relative(&traj[i - 1], &traj[i]);
            let tru = relative(&d.truth[i - 1], &d.truth[i]);
            let (r, c) = (&keyframes[i - 1], &keyframes[i]);
            let reference_refined = match check.align(r, c, tru) {
                Ok(a) => [
                    share(r, c, &a.pose),
                    PoseError::between(&a.pose, &tru).translation,
                ],
                Err(_) => [f64::NAN; 2],
            };
            let reverse = match check.align(c, r, est.inverse()) {
                Ok(a) => {
                    let e = PoseError::between(&a.pose.inverse(), &est);
                    [
                        e.translation,
                        e.rotation.to_degrees(),
                        share(c, r, &a.pose),
                        share(c, r, &tru.inverse()),
                    ]
                }
                Err(_) => [f64::NAN; 4],
            };
            SlamPair {
                index: i,
                estimated: [est.x(), est.y(), est.theta()],
                reference: [tru.x(), tru.y(), tru.theta()],
                error_m: e.translation,
                error_deg: e.rotation.to_degrees(),
                success: succeeded(e),
                accepted: st.accepted,
                hypothesis: st.hypothesis.map_or("none", |h| h.name()).to_string(),
                tried: st.hypotheses_tried,
                fitness: st.fitness,
                degenerate: st.weak_direction.is_some(),
                ms: st.align_seconds * 1e3,
                reference_fitness: surface_fitness(&keyframes[i - 1], &keyframes[i], &tru, fd, fr),
                reference_refined,
                reverse,
            }
        })
        .collect();
    let summary = summarise(&pairs);
    let ok: Vec<&PoseError> = errors.iter().filter(|e| succeeded(e)).collect();
    let (tm, ts) = mean_std(ok.iter().map(|e| e.translation));
    let (rm, rs) = mean_std(ok.iter().map(|e| e.rotation.to_degrees()));
    let (atm, _) = mean_std(errors.iter().map(|e| e.translation));
    let (arm, _) = mean_std(errors.iter().map(|e| e.rotation.to_degrees()));
    let (mean_ms, _) = mean_std(times.iter().copied());
    let row = SlamRow {
        dataset: d.name.clone(),
        matcher: matcher_name.to_string(),
        guess: if d.odometry.is_some() {
            "odometry".into()
        } else {
            "constant-velocity".into()
        },
        scans: traj.len(),
        rpe_trans_mean_m: tm,
        rpe_trans_std_m: ts,
        rpe_rot_mean_deg: rm,
        rpe_rot_std_deg: rs,
        rpe_all_trans_mean_m: atm,
        rpe_all_rot_mean_deg: arm,
        ate_m: if d.odometry.is_some() {
            ate(traj, &d.truth)
        } else {
            None
        },
        mean_ms,
        max_ms: times.iter().copied().fold(0.0, f64::max),
        extract_mean_ms: d.extract_mean_ms,
        failures: mapper.failures(),
        success_rate: ok.len() as f64 / errors.len().max(1) as f64,
        rotation_slope: if sxx > 0.0 { sxy / sxx } else { f64::NAN },
        summary: Some(summary),
    };
    Ok((row, mapper, pairs))
}

/// The [`SlamSummary`] of a run's pairs.
fn summarise(pairs: &[SlamPair]) -> SlamSummary {
    let mut s = SlamSummary::default();
    let mut run = 0;
    for p in pairs {
        if p.accepted {
            *s.hypothesis_wins.entry(p.hypothesis.clone()).or_default() += 1;
        }
        s.degenerate += p.degenerate as usize;
        run = if p.success { 0 } else { run + 1 };
        s.longest_failed_run = s.longest_failed_run.max(run);
    }
    let median = |mut v: Vec<f64>| {
        if v.is_empty() {
            return f64::NAN;
        }
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    s.median_ms = median(pairs.iter().map(|p| p.ms).collect());
    s.median_first_ms = median(
        pairs
            .iter()
            .filter(|p| p.tried == 1)
            .map(|p| p.ms)
            .collect(),
    );
    s.mean_hypotheses =
        pairs.iter().map(|p| p.tried as f64).sum::<f64>() / pairs.len().max(1) as f64;
    let rate = |tune: bool| {
        let side: Vec<&SlamPair> = pairs
            .iter()
            .filter(|p| tuning_pair(p.index) == tune)
            .collect();
        side.iter().filter(|p| p.success).count() as f64 / side.len().max(1) as f64
    };
    s.success_tune = rate(true);
    s.success_report = rate(false);
    s
}

/// The SVG of a map: points grey, lines black, trajectory orange (thesis fig. 5.7/5.8).
pub fn map_figure(mapper: &Mapper, title: &str) -> String {
    let mut fig = SvgFigure::default();
    fig.title(title);
    fig.points(mapper.points().iter().copied(), "#9a9a9a");
    let segs: Vec<(Point2, Point2)> = mapper
        .confirmed_lines()
        .map(|l| (l.segment.start(), l.segment.end()))
        .collect();
    fig.segments(segs, Some("#000000"));
    fig.trajectory(mapper.trajectory(), "#ff7f0e");
    if let Some(p) = mapper.trajectory().last() {
        fig.pose(*p, "#d62728");
    }
    fig.render()
}
