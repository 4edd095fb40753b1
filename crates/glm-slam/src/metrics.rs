//! Trajectory error metrics: relative pose error (RPE) between consecutive poses and
//! absolute trajectory error (ATE) after the best rigid alignment.
use crate::PointToPoint;
use glm_fit::{Pose2, wrap_angle};
use serde::{Deserialize, Serialize};

/// The error of one relative motion: translation (metres) and rotation (radians,
/// absolute).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseError {
    /// Translation error, metres.
    pub translation: f64,
    /// Rotation error, radians, ≥ 0.
    pub rotation: f64,
}

impl PoseError {
    /// The error of `estimate` against `truth` (both `a_from_b` of the same pair):
    /// `truth⁻¹ · estimate`.
    ///
    /// ```
    /// use glm_fit::Pose2;
    /// let e = glm_slam::PoseError::between(&Pose2::new(1.0, 0.0, 0.1), &Pose2::new(1.0, 0.03, 0.1));
    /// assert!((e.translation - 0.03).abs() < 1e-12 && e.rotation < 1e-12);
    /// ```
    pub fn between(estimate: &Pose2, truth: &Pose2) -> PoseError {
        let d = truth.inverse() * *estimate;
        PoseError {
            translation: (d.x() * d.x() + d.y() * d.y()).sqrt(),
            rotation: wrap_angle(d.theta()).abs(),
        }
    }
}

/// The relative motion from pose `a` to pose `b` (`a_from_b = world_from_a⁻¹ · world_from_b`).
///
/// ```
/// use glm_fit::Pose2;
/// let d = glm_slam::relative(&Pose2::new(1.0, 0.0, 0.0), &Pose2::new(2.0, 0.0, 0.0));
/// assert!((d.x() - 1.0).abs() < 1e-12);
/// ```
pub fn relative(world_from_a: &Pose2, world_from_b: &Pose2) -> Pose2 {
    world_from_a.inverse() * *world_from_b
}

/// RPE of every consecutive pair: `estimate[i]⁻¹ estimate[i+1]` against the same of
/// `truth`. Uses the shorter length of the two.
///
/// ```
/// use glm_fit::Pose2;
/// let t = [Pose2::identity(), Pose2::new(1.0, 0.0, 0.0)];
/// let e = [Pose2::identity(), Pose2::new(1.1, 0.0, 0.0)];
/// assert!((glm_slam::rpe(&e, &t)[0].translation - 0.1).abs() < 1e-12);
/// ```
pub fn rpe(estimate: &[Pose2], truth: &[Pose2]) -> Vec<PoseError> {
    let n = estimate.len().min(truth.len());
    (1..n)
        .map(|i| {
            PoseError::between(
                &relative(&estimate[i - 1], &estimate[i]),
                &relative(&truth[i - 1], &truth[i]),
            )
        })
        .collect()
}

/// ATE: the RMS position error (metres) after the rigid transform that best aligns
/// the estimated positions to the true ones (closed form). `None` with fewer than 2
/// poses.
///
/// ```
/// use glm_fit::Pose2;
/// let t: Vec<Pose2> = (0..5).map(|i| Pose2::new(i as f64, 0.0, 0.0)).collect();
/// let shifted: Vec<Pose2> = t.iter().map(|p| Pose2::new(0.5, 2.0, 1.0) * *p).collect();
/// assert!(glm_slam::ate(&shifted, &t).unwrap() < 1e-9);
/// ```
pub fn ate(estimate: &[Pose2], truth: &[Pose2]) -> Option<f64> {
    let n = estimate.len().min(truth.len());
    let truth_from_est = align_se2(estimate, truth)?;
    let sum: f64 = (0..n)
        .map(|i| {
            let (x, y) = truth_from_est.transform_xy(estimate[i].x(), estimate[i].y());
            (x - truth[i].x()).powi(2) + (y - truth[i].y()).powi(2)
        })
        .sum();
    Some((sum / n as f64).sqrt())
}

/// The rigid transform `truth_from_estimate` that best aligns the estimated
/// positions to the true ones (least squares, closed form), over the common prefix;
/// `None` with fewer than two distinct positions.
///
/// ```
/// use glm_fit::Pose2;
/// let t: Vec<Pose2> = (0..5).map(|i| Pose2::new(i as f64, 0.5 * i as f64, 0.0)).collect();
/// let moved = Pose2::new(0.5, 2.0, 1.0);
/// let est: Vec<Pose2> = t.iter().map(|p| moved.inverse() * *p).collect();
/// let a = glm_slam::align_se2(&est, &t).unwrap();
/// assert!((a.x() - 0.5).abs() < 1e-9 && (a.theta() - 1.0).abs() < 1e-9);
/// ```
pub fn align_se2(estimate: &[Pose2], truth: &[Pose2]) -> Option<Pose2> {
    let n = estimate.len().min(truth.len());
    let mut s = PointToPoint::new();
    for i in 0..n {
        s.add(
            estimate[i].x(),
            estimate[i].y(),
            truth[i].x(),
            truth[i].y(),
            1.0,
        );
    }
    s.solve()
}

/// Mean and (population) standard deviation; `(NaN, NaN)` when empty.
///
/// ```
/// let (m, s) = glm_slam::mean_std([1.0, 3.0].into_iter());
/// assert_eq!((m, s), (2.0, 1.0));
/// ```
pub fn mean_std(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut n, mut sum, mut sum2) = (0usize, 0.0, 0.0);
    for v in values {
        n += 1;
        sum += v;
        sum2 += v * v;
    }
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let m = sum / n as f64;
    (m, (sum2 / n as f64 - m * m).max(0.0).sqrt())
}
