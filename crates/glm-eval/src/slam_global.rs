//! Global metrics of pose-graph SLAM (SPEC §5; thesis §6.2): glm-slam's
//! [`GraphSlam`] over a dataset without odometry, with and without loop closure;
//! ATE after the best SE(2) alignment against the reference poses; the fused line
//! map's size beside the chain's; on simulated data the fused lines against the true
//! walls (|Δr| at each line's midpoint, |Δα|) with their predicted σ; and the
//! joint refinement of the poses and the map lines ([`glm_slam::refine_with_lines`])
//! with its ATE and, on simulated data, its lines against the walls, both after the
//! trajectory's SE(2) alignment and in the first keyframe's frame (the frame of the
//! covariances, where the predicted σ are checked).
use crate::slam::SlamDataset;
use crate::{EvalError, LabelledWall};
use glm_fit::{Point2, Pose2, wrap_angle};
use glm_io::SvgFigure;
use glm_slam::{
    FusedLineMap, FusedOptions, GraphSlam, LandmarkOptions, SlamOptions, align_se2, ate, matcher,
    refine_with_lines,
};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The fused map's lines against the true walls.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct LineAccuracy {
    /// Confirmed map lines with a corresponding wall (|Δα| ≤ 5°, distance ≤ 10 cm,
    /// overlap ≥ 50 %).
    pub matched: usize,
    /// Confirmed map lines.
    pub confirmed: usize,
    /// Mean |Δr| over the matched lines: the distance of the line from the wall at
    /// the line's midpoint, millimetres.
    pub mean_abs_dr_mm: f64,
    /// Mean |Δα|, degrees.
    pub mean_abs_da_deg: f64,
    /// RMS of the observed Δr, millimetres.
    pub rms_dr_mm: f64,
    /// RMS of the predicted σ of Δr (from each line's covariance), millimetres.
    pub rms_predicted_dr_mm: f64,
    /// RMS of the observed Δα, degrees.
    pub rms_da_deg: f64,
    /// RMS of the predicted σ of Δα, degrees.
    pub rms_predicted_da_deg: f64,
    /// RMS of Δr / σ̂(Δr) over the matched lines: 1 when the predicted σ describe
    /// the errors (a line-by-line check, unlike the ratio of the two RMS above).
    #[serde(default)]
    pub rms_normalised_dr: f64,
    /// RMS of Δα / σ̂(Δα).
    #[serde(default)]
    pub rms_normalised_da: f64,
}

/// One dataset's global SLAM figures (`slam-global.json` of `glm-eval slam`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GlobalRow {
    /// Dataset name.
    pub dataset: String,
    /// Matcher registry name.
    pub matcher: String,
    /// Scans registered.
    pub scans: usize,
    /// Keyframes (graph nodes).
    pub keyframes: usize,
    /// ATE of the registration chain, metres.
    pub ate_chain_m: Option<f64>,
    /// ATE with loop closure, metres.
    pub ate_loops_m: Option<f64>,
    /// Loop candidates verified.
    pub loops_tried: usize,
    /// Loops accepted.
    pub loops_accepted: usize,
    /// Loops refused by verification.
    pub loops_rejected: usize,
    /// Accepted loops the robust kernel switched off.
    pub loops_down_weighted: usize,
    /// Accepted loops farther than 0.2 m or 2° from the reference relative pose.
    pub loops_wrong: usize,
    /// Dense constraints between nearby keyframes added once the loops were closed
    /// ([`glm_slam::DenseOptions`]).
    #[serde(default)]
    pub dense_edges: usize,
    /// Refused loops per reason (`NoMatch`, `Unstable`, `Unfit`, `Degenerate`,
    /// `Inconsistent`).
    pub rejections: std::collections::BTreeMap<String, usize>,
    /// Lines of the fused map on the optimised poses (spurious included).
    pub map_lines: usize,
    /// Of which seen by at least two keyframes.
    pub map_lines_confirmed: usize,
    /// Lines of the fused map on the chain's poses.
    pub chain_map_lines: usize,
    /// Of which confirmed.
    pub chain_map_lines_confirmed: usize,
    /// Wall time of registration, loop closure, optimisation and fusion, seconds
    /// (line extraction excluded: `extract_seconds`).
    pub seconds: f64,
    /// Wall time of the line extraction of every scan, seconds.
    pub extract_seconds: f64,
    /// The fused lines against the true walls (simulated data).
    pub lines: Option<LineAccuracy>,
    /// ATE after the joint refinement of poses and map lines
    /// ([`glm_slam::refine_with_lines`]), metres.
    #[serde(default)]
    pub ate_joint_m: Option<f64>,
    /// Landmarks (map lines seen by two keyframes or more) of the joint refinement.
    #[serde(default)]
    pub joint_landmarks: usize,
    /// Its observations, and of which the kernel down-weighted.
    #[serde(default)]
    pub joint_observations: (usize, usize),
    /// Wall time of the joint refinement, seconds.
    #[serde(default)]
    pub joint_seconds: f64,
    /// The jointly refined lines against the true walls (simulated data), after the
    /// trajectory's SE(2) alignment.
    #[serde(default)]
    pub lines_joint: Option<LineAccuracy>,
    /// The same with the first keyframe on its true pose, the frame of the lines'
    /// covariances (the check of their predicted σ).
    #[serde(default)]
    pub lines_joint_first: Option<LineAccuracy>,
}

/// What [`run_global`] returns besides the row.
pub struct GlobalRun {
    /// The run with loop closure.
    pub slam: GraphSlam,
    /// Its fused map.
    pub fused: FusedLineMap,
}

fn fuse(slam: &GraphSlam, poses: &[Pose2]) -> Result<FusedLineMap, EvalError> {
    let mut m = FusedLineMap::new(FusedOptions::default())?;
    for (i, _, _, lines) in slam.keyframes() {
        m.add(&poses[i], lines);
    }
    Ok(m)
}

/// Runs [`GraphSlam`] with `matcher_name` over `d` (with the dataset's odometry
/// when it has one: the simulator; the logs' odometry slot is never used) with loop
/// closure and without; `walls` (world frame, simulated data) scores the fused lines.
pub fn run_global(
    d: &SlamDataset,
    matcher_name: &str,
    walls: Option<&[LabelledWall]>,
    progress: &(dyn Fn() + Sync),
) -> Result<(GlobalRow, GlobalRun), EvalError> {
    let t0 = Instant::now();
    let mut slam = GraphSlam::new(matcher(matcher_name)?, SlamOptions::default())?;
    let mut attempts = Vec::new();
    for (i, (scan, lines)) in d.scans.iter().enumerate() {
        let step = slam.add(scan, lines, d.odometry.as_ref().map(|o| o[i]));
        attempts.extend(step.loops);
        progress();
    }
    slam.finish()?;
    let node_scan: Vec<usize> = slam.keyframes().map(|(i, _, _, _)| i).collect();
    let mut rejections = std::collections::BTreeMap::new();
    let mut loops_wrong = 0;
    for a in &attempts {
        match a.outcome {
            Ok(z) => {
                let (i, j) = (node_scan[a.reference], node_scan[a.current]);
                let truth = d.truth[i].inverse() * d.truth[j];
                let e = glm_slam::PoseError::between(&z, &truth);
                if e.translation > 0.2 || e.rotation > 2f64.to_radians() {
                    loops_wrong += 1;
                }
            }
            Err(r) => *rejections.entry(format!("{r:?}")).or_insert(0) += 1,
        }
    }
    let traj = slam.trajectory();
    let fused = fuse(&slam, &traj)?;
    let seconds = t0.elapsed().as_secs_f64();
    let chain = slam.chain_trajectory().to_vec();
    let chain_map = fuse(&slam, &chain)?;
    let s = slam.summary();
    let lines = walls.and_then(|w| line_accuracy(&fused, &traj, &d.truth, w, Frame::Aligned));
    let t1 = Instant::now();
    let kf_lines: Vec<&glm_extract::LineMap> = slam.keyframes().map(|(_, _, _, l)| l).collect();
    let joint = refine_with_lines(slam.graph(), &kf_lines, &LandmarkOptions::default()).ok();
    let joint_seconds = t1.elapsed().as_secs_f64();
    let joint_traj = joint.as_ref().map(|j| slam.trajectory_on(&j.poses));
    let joint_accuracy = |frame| match (&joint, &joint_traj, walls) {
        (Some(j), Some(t), Some(w)) => line_accuracy(&j.map, t, &d.truth, w, frame),
        _ => None,
    };
    let lines_joint = joint_accuracy(Frame::Aligned);
    let lines_joint_first = joint_accuracy(Frame::FirstKeyframe);
    let row = GlobalRow {
        dataset: d.name.clone(),
        matcher: matcher_name.to_string(),
        scans: traj.len(),
        keyframes: s.keyframes,
        ate_chain_m: ate(&chain, &d.truth),
        ate_loops_m: ate(&traj, &d.truth),
        loops_tried: s.loops_tried,
        loops_accepted: s.loops_accepted,
        dense_edges: s.dense_accepted,
        loops_rejected: s.loops_rejected,
        loops_down_weighted: s.loops_down_weighted,
        loops_wrong,
        rejections,
        map_lines: fused.lines().len(),
        map_lines_confirmed: fused.confirmed().count(),
        chain_map_lines: chain_map.lines().len(),
        chain_map_lines_confirmed: chain_map.confirmed().count(),
        seconds,
        extract_seconds: d.extract_mean_ms * d.scans.len() as f64 / 1e3,
        lines,
        ate_joint_m: joint_traj.as_ref().and_then(|t| ate(t, &d.truth)),
        joint_landmarks: joint.as_ref().map_or(0, |j| j.landmarks),
        joint_observations: joint
            .as_ref()
            .map_or((0, 0), |j| (j.observations, j.observations_down_weighted)),
        joint_seconds,
        lines_joint,
        lines_joint_first,
    };
    Ok((row, GlobalRun { slam, fused }))
}

/// How the estimate is put in the truth's frame before its lines are compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Frame {
    /// The trajectory's best SE(2) alignment (as the ATE).
    Aligned,
    /// The first pose on the true first pose: the frame of the covariances (the
    /// solvers hold the first keyframe fixed), so the predicted σ describe errors
    /// measured there.
    FirstKeyframe,
}

/// The confirmed fused lines (moved into the truth's frame, see [`Frame`]) against
/// the walls.
fn line_accuracy(
    fused: &FusedLineMap,
    traj: &[Pose2],
    truth: &[Pose2],
    walls: &[LabelledWall],
    frame: Frame,
) -> Option<LineAccuracy> {
    let truth_from_est = match frame {
        Frame::Aligned => align_se2(traj, truth)?,
        Frame::FirstKeyframe => *truth.first()? * traj.first()?.inverse(),
    };
    let (mut n, mut confirmed) = (0usize, 0usize);
    let (mut sdr, mut sda, mut sdr2, mut sda2, mut pdr2, mut pda2) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut zdr2, mut zda2) = (0.0, 0.0);
    for l in fused.confirmed() {
        confirmed += 1;
        let seg = l.segment.transformed(&truth_from_est);
        let line = *seg.line();
        let mid = seg.midpoint();
        let best = walls
            .iter()
            .filter_map(|w| {
                let wl = w.segment().line();
                let da = wrap_angle(line.alpha() - wl.alpha());
                let da = if da.abs() > std::f64::consts::FRAC_PI_2 {
                    wrap_angle(da + std::f64::consts::PI)
                } else {
                    da
                };
                let dr = wl.signed_distance(&mid);
                let overlap = seg.overlap_on(w.segment()) / seg.length().max(1e-12);
                (da.abs() <= 5f64.to_radians() && dr.abs() <= 0.10 && overlap >= 0.5)
                    .then_some((da, dr))
            })
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
        let Some((da, dr)) = best else { continue };
        n += 1;
        sdr += dr.abs();
        sda += da.abs();
        sdr2 += dr * dr;
        sda2 += da * da;
        // σ of the distance at the midpoint: d = x cos α + y sin α − r, so
        // δd = t δα − δr with t the midpoint's coordinate along the line (in the
        // frame the covariance is expressed in: the estimate's).
        let m_est = l.segment.midpoint();
        let t = -m_est.x * l.line.alpha().sin() + m_est.y * l.line.alpha().cos();
        let c = l.covariance;
        let var_dr = t * t * c[(0, 0)] - 2.0 * t * c[(0, 1)] + c[(1, 1)];
        pdr2 += var_dr;
        pda2 += c[(0, 0)];
        zdr2 += dr * dr / var_dr.max(1e-300);
        zda2 += da * da / c[(0, 0)].max(1e-300);
    }
    if n == 0 {
        return None;
    }
    let k = n as f64;
    Some(LineAccuracy {
        matched: n,
        confirmed,
        mean_abs_dr_mm: 1e3 * sdr / k,
        mean_abs_da_deg: (sda / k).to_degrees(),
        rms_dr_mm: 1e3 * (sdr2 / k).sqrt(),
        rms_predicted_dr_mm: 1e3 * (pdr2 / k).sqrt(),
        rms_da_deg: (sda2 / k).sqrt().to_degrees(),
        rms_predicted_da_deg: (pda2 / k).sqrt().to_degrees(),
        rms_normalised_dr: (zdr2 / k).sqrt(),
        rms_normalised_da: (zda2 / k).sqrt(),
    })
}

/// The SVG of a global map: fused lines (confirmed black, spurious light grey), the
/// chain's trajectory light blue, the optimised one orange.
pub fn global_figure(run: &GlobalRun, title: &str) -> String {
    let mut fig = SvgFigure::default();
    fig.title(title);
    let seg = |l: &glm_slam::FusedLine| (l.segment.start(), l.segment.end());
    let spurious: Vec<(Point2, Point2)> = run
        .fused
        .lines()
        .iter()
        .filter(|l| l.spurious)
        .map(seg)
        .collect();
    fig.segments(spurious, Some("#c8c8c8"));
    fig.segments(
        run.fused.confirmed().map(seg).collect::<Vec<_>>(),
        Some("#000000"),
    );
    fig.trajectory(run.slam.chain_trajectory(), "#9ecae1");
    let traj = run.slam.trajectory();
    fig.trajectory(&traj, "#ff7f0e");
    if let Some(p) = traj.last() {
        fig.pose(*p, "#d62728");
    }
    fig.render()
}
