//! The scan-matcher trait, its result, and what the local matchers share: options,
//! the association step, the iteration loop and the final assessment (SPEC §5).
use crate::options::{OptionsError, at_least, non_negative, positive, unit};
use crate::{Keyframe, MatchError, PointToLine};
use glm_fit::{Pose2, Vector2};
use nalgebra::Matrix3;

/// The result of aligning a current scan to a reference scan.
///
/// `pose` is `reference_from_current`: `pose * point_in_current` is in the
/// reference's sensor frame.
///
/// ```
/// let a = glm_slam::Alignment::unassessed(glm_fit::Pose2::identity(), 3, 0.01);
/// assert_eq!(a.iterations, 3);
/// assert!(!a.is_degenerate());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alignment {
    /// `reference_from_current`.
    pub pose: Pose2,
    /// Iterations run.
    pub iterations: usize,
    /// RMS of the matcher's own residuals over the pairs used in its last iteration
    /// (metres: point-to-point for `icp`, point-to-line for the others).
    pub residual: f64,
    /// Fraction of the current scan's valid points whose nearest reference point is
    /// within [`LocalOptions::inlier_distance`] at the final pose.
    pub inlier_ratio: f64,
    /// Covariance of (x, y, θ) [m², m·rad; …; rad²] from the point-to-tangent
    /// information of the inliers at the final pose (`σ̂² H⁻¹`); very large along
    /// directions the geometry does not constrain.
    pub covariance: Matrix3<f64>,
    /// `λ_min / λ_max` of the translation information (after marginalising the
    /// rotation), in [0, 1]; near 0 along a featureless corridor.
    pub observability: f64,
    /// The unit direction of translation the scans do not constrain, when
    /// `observability` is below [`LocalOptions::degenerate_ratio`].
    pub weak_direction: Option<Vector2>,
}

impl Alignment {
    /// An alignment with no assessment yet (identity covariance, full observability).
    pub fn unassessed(pose: Pose2, iterations: usize, residual: f64) -> Alignment {
        Alignment {
            pose,
            iterations,
            residual,
            inlier_ratio: 0.0,
            covariance: Matrix3::identity(),
            observability: 1.0,
            weak_direction: None,
        }
    }

    /// True when the geometry leaves a direction of translation unconstrained: the
    /// pose along [`Alignment::weak_direction`] is only the initial guess's.
    pub fn is_degenerate(&self) -> bool {
        self.weak_direction.is_some()
    }
}

/// A scan-matching algorithm: estimates `reference_from_current` starting from
/// `initial`.
///
/// Matchers are configured once and then called on many pairs, possibly from several
/// threads. Empty, tiny or non-overlapping inputs give an error, never a panic.
///
/// ```
/// use glm_extract::Scan;
/// use glm_fit::{Point2, Pose2};
/// use glm_slam::{Keyframe, ScanMatcher, matcher};
/// let empty = Keyframe::from_scan(&Scan::from_points(&[]).unwrap());
/// let icp = matcher("icp").unwrap();
/// assert!(icp.align(&empty, &empty, Pose2::identity()).is_err());
/// ```
pub trait ScanMatcher: Send + Sync {
    /// The registry name (e.g. `"glm"`, `"lines+glm"`).
    fn name(&self) -> &str;

    /// Aligns `current` to `reference` from the guess `initial`
    /// (`reference_from_current`).
    fn align(
        &self,
        reference: &Keyframe,
        current: &Keyframe,
        initial: Pose2,
    ) -> Result<Alignment, MatchError>;
}

/// Options shared by the local (iterative) matchers.
///
/// ```
/// let o = glm_slam::LocalOptions::default();
/// assert_eq!(o.gate, 0.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalOptions {
    /// Maximum iterations. Default 60.
    pub max_iterations: usize,
    /// Pairs farther apart than this are rejected (metres). Default 0.5 m.
    pub gate: f64,
    /// Convergence: translation change below this (metres). Default 1e-5 m.
    pub tolerance_translation: f64,
    /// Convergence: rotation change below this (radians). Default 1e-5 rad.
    pub tolerance_rotation: f64,
    /// Fewer pairs than this is an error. Default 8.
    pub min_correspondences: usize,
    /// Inlier distance of the final assessment (metres). Default 0.1 m.
    pub inlier_distance: f64,
    /// Below this `λ_min/λ_max` of the translation information the alignment is
    /// flagged degenerate. Default 0.02.
    pub degenerate_ratio: f64,
}

impl Default for LocalOptions {
    fn default() -> Self {
        LocalOptions {
            max_iterations: 60,
            gate: 0.5,
            tolerance_translation: 1e-5,
            tolerance_rotation: 1e-5,
            min_correspondences: 8,
            inlier_distance: 0.1,
            degenerate_ratio: 0.02,
        }
    }
}

impl LocalOptions {
    /// Checks every field: at least one iteration; `gate` and `inlier_distance`
    /// positive; tolerances non-negative; `degenerate_ratio` in [0, 1]
    /// (`min_correspondences` takes any value: fewer than 3 count as 3).
    ///
    /// ```
    /// let o = glm_slam::LocalOptions { gate: -1.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "gate");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        at_least("max_iterations", self.max_iterations, 1)?;
        positive("gate", self.gate)?;
        non_negative("tolerance_translation", self.tolerance_translation)?;
        non_negative("tolerance_rotation", self.tolerance_rotation)?;
        positive("inlier_distance", self.inlier_distance)?;
        unit("degenerate_ratio", self.degenerate_ratio)
    }
}

pub(crate) fn check_inputs(
    reference: &Keyframe,
    current: &Keyframe,
    initial: &Pose2,
    opts: &LocalOptions,
) -> Result<(), MatchError> {
    let needed = opts.min_correspondences.max(3);
    for (which, kf) in [("reference", reference), ("current", current)] {
        if kf.len() < needed {
            return Err(MatchError::TooFewPoints {
                which,
                got: kf.len(),
                needed,
            });
        }
    }
    if !initial.is_finite() {
        return Err(MatchError::NonFiniteInitialGuess);
    }
    Ok(())
}

/// The association step of every matcher: each current point `k` whose nearest
/// reference point `j` is within `max_dist` when the current scan is placed at
/// `reference_from_current`, as `(k, j, squared distance)`, in current-scan order.
pub(crate) fn nearest_pairs<'a>(
    reference: &'a Keyframe,
    current: &'a Keyframe,
    reference_from_current: &Pose2,
    max_dist: f64,
) -> impl Iterator<Item = (usize, usize, f64)> + 'a {
    let (s, c) = reference_from_current.theta().sin_cos();
    let (tx, ty) = (reference_from_current.x(), reference_from_current.y());
    current
        .x()
        .iter()
        .zip(current.y())
        .enumerate()
        .filter_map(move |(k, (&px, &py))| {
            let (qx, qy) = (c * px - s * py + tx, s * px + c * py + ty);
            reference
                .nearest(qx, qy, max_dist)
                .map(|(j, d2)| (k, j, d2))
        })
}

/// A point-to-tangent pair: current point `k` against the reference line `n · q = d`
/// through its nearest reference point, and its residual `e` at the pose of the
/// association.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TangentPair {
    pub k: u32,
    pub nx: f64,
    pub ny: f64,
    pub d: f64,
    pub e: f64,
}

/// The association of the point-to-tangent matchers (`tangent`, `pca-lorentz`):
/// `pairs` gets every current point whose nearest reference point `j` at `pose` is
/// within [`LocalOptions::gate`] and has a normal `normal_of(j)`; too few pairs is an
/// error.
pub(crate) fn tangent_pairs(
    reference: &Keyframe,
    current: &Keyframe,
    pose: &Pose2,
    opts: &LocalOptions,
    mut normal_of: impl FnMut(usize) -> Option<[f64; 2]>,
    pairs: &mut Vec<TangentPair>,
) -> Result<(), MatchError> {
    pairs.clear();
    let probe = PointToLine::new(*pose);
    for (k, j, _) in nearest_pairs(reference, current, pose, opts.gate) {
        if let Some([nx, ny]) = normal_of(j) {
            let d = nx * reference.x()[j] + ny * reference.y()[j];
            let e = probe.residual(current.x()[k], current.y()[k], nx, ny, d);
            pairs.push(TangentPair {
                k: k as u32,
                nx,
                ny,
                d,
                e,
            });
        }
    }
    enough_pairs(pairs.len(), opts)
}

/// Fewer than [`LocalOptions::min_correspondences`] pairs is an error.
pub(crate) fn enough_pairs(got: usize, opts: &LocalOptions) -> Result<(), MatchError> {
    if got < opts.min_correspondences {
        return Err(MatchError::TooFewCorrespondences {
            got,
            needed: opts.min_correspondences,
        });
    }
    Ok(())
}

/// One iteration's outcome, for [`iterate`].
pub(crate) struct Step {
    /// The updated pose.
    pub next: Pose2,
    /// RMS of the residuals used ([`Alignment::residual`]).
    pub residual: f64,
    /// Whether converging on this step may end the loop (`glm`: not on a reused
    /// association).
    pub may_stop: bool,
}

impl Step {
    /// The Gauss–Newton step of `sys` and the weighted RMS of its residuals.
    pub fn point_to_line(sys: &PointToLine) -> Result<Step, MatchError> {
        let residual = (sys.cost() / sys.weight().max(1e-300)).sqrt();
        let next = sys.step().ok_or(MatchError::Diverged)?;
        Ok(Step {
            next,
            residual,
            may_stop: true,
        })
    }
}

/// The loop of every local matcher: `step` from the current pose until a step that
/// may stop changes the pose by less than the tolerances, or
/// [`LocalOptions::max_iterations`]; then the uniform [`assess`]ment.
pub(crate) fn iterate(
    reference: &Keyframe,
    current: &Keyframe,
    initial: Pose2,
    opts: &LocalOptions,
    mut step: impl FnMut(Pose2) -> Result<Step, MatchError>,
) -> Result<Alignment, MatchError> {
    let mut pose = initial;
    let mut iterations = 0;
    let mut residual = f64::NAN;
    for it in 1..=opts.max_iterations {
        iterations = it;
        let s = step(pose)?;
        residual = s.residual;
        let done = converged(&pose, &s.next, opts);
        pose = s.next;
        if done && s.may_stop {
            break;
        }
    }
    Ok(assess(reference, current, pose, iterations, residual, opts))
}

/// How far apart two poses are: the distance between their positions (metres) and
/// the absolute wrapped difference of their headings (radians).
pub(crate) fn pose_change(a: &Pose2, b: &Pose2) -> (f64, f64) {
    let dt = ((a.x() - b.x()).powi(2) + (a.y() - b.y()).powi(2)).sqrt();
    let dr = glm_fit::wrap_angle(a.theta() - b.theta()).abs();
    (dt, dr)
}

pub(crate) fn converged(a: &Pose2, b: &Pose2, opts: &LocalOptions) -> bool {
    let (dt, dr) = pose_change(a, b);
    dt < opts.tolerance_translation && dr < opts.tolerance_rotation
}

/// The largest error kept when trimming `errors` to the fraction `trim` of them (at
/// least `min_keep`, at most all); +∞ when nothing is trimmed. `scratch` is reused so
/// the per-iteration trimming allocates nothing once warmed.
pub(crate) fn trim_limit(
    errors: impl Iterator<Item = f64>,
    trim: f64,
    min_keep: usize,
    scratch: &mut Vec<f64>,
) -> f64 {
    scratch.clear();
    scratch.extend(errors);
    let n = scratch.len();
    let keep = ((n as f64 * trim.clamp(0.0, 1.0)).ceil() as usize).clamp(min_keep.min(n), n);
    if keep == 0 || keep >= n {
        return f64::INFINITY;
    }
    let (_, t, _) = scratch.select_nth_unstable_by(keep - 1, |a, b| a.total_cmp(b));
    *t
}

/// The robust scale of the IRLS matchers (`pca-lorentz`, `glm`): σ = max(1.4826 ·
/// MAD, `floor`) of the residuals `errors` (median of |e|), `scratch` reused.
pub(crate) fn robust_scale(
    errors: impl Iterator<Item = f64>,
    floor: f64,
    scratch: &mut Vec<f64>,
) -> f64 {
    scratch.clear();
    scratch.extend(errors);
    (1.4826 * median_abs(scratch)).max(floor)
}

/// Median of absolute values (scratch is reordered).
fn median_abs(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    for e in v.iter_mut() {
        *e = e.abs();
    }
    let m = v.len() / 2;
    let (_, med, _) = v.select_nth_unstable_by(m, |a, b| a.total_cmp(b));
    *med
}

/// The uniform final assessment of every matcher: inlier ratio, covariance and
/// observability from the reference's normals (GLM line, else local tangent) at the
/// final pose.
pub(crate) fn assess(
    reference: &Keyframe,
    current: &Keyframe,
    pose: Pose2,
    iterations: usize,
    residual: f64,
    opts: &LocalOptions,
) -> Alignment {
    let mut sys = PointToLine::new(pose);
    let mut inliers = 0usize;
    for (k, j, _) in nearest_pairs(reference, current, &pose, opts.inlier_distance) {
        inliers += 1;
        // The GLM line's normal when the point supports one (well determined),
        // else the local tangent's.
        let l = reference.line_of()[j];
        let normal = if l != crate::NO_LINE {
            Some(reference.line_normals()[l as usize])
        } else {
            reference.normal(j)
        };
        if let Some([nx, ny]) = normal {
            let d = nx * reference.x()[j] + ny * reference.y()[j];
            sys.add(current.x()[k], current.y()[k], nx, ny, d, 1.0);
        }
    }
    let inlier_ratio = inliers as f64 / current.len().max(1) as f64;
    let h = sys.information();
    let dof = (sys.count() as f64 - 3.0).max(1.0);
    let sigma2 = sys.cost() / dof;
    let mut hd = h;
    let damp = 1e-9 * h.trace().max(1e-300);
    for i in 0..3 {
        hd[(i, i)] += damp;
    }
    let covariance = hd
        .try_inverse()
        .map(|inv| inv * sigma2)
        .unwrap_or_else(|| Matrix3::identity() * f64::INFINITY);
    // Translation information with the rotation marginalised (Schur complement).
    let (a, b, d) = if h[(2, 2)] > 0.0 {
        (
            h[(0, 0)] - h[(0, 2)] * h[(2, 0)] / h[(2, 2)],
            h[(0, 1)] - h[(0, 2)] * h[(2, 1)] / h[(2, 2)],
            h[(1, 1)] - h[(1, 2)] * h[(2, 1)] / h[(2, 2)],
        )
    } else {
        (h[(0, 0)], h[(0, 1)], h[(1, 1)])
    };
    let mean = 0.5 * (a + d);
    let rad = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    let (lmax, lmin) = (mean + rad, (mean - rad).max(0.0));
    let observability = if lmax > 0.0 { lmin / lmax } else { 0.0 };
    let weak_direction = (observability < opts.degenerate_ratio).then(|| {
        // Eigenvector of λ_min of [[a, b], [b, d]].
        let v = if b.abs() > 1e-12 * lmax.max(1e-300) {
            Vector2::new(lmin - d, b)
        } else if a <= d {
            Vector2::new(1.0, 0.0)
        } else {
            Vector2::new(0.0, 1.0)
        };
        let n = v.norm();
        if n > 0.0 {
            v / n
        } else {
            Vector2::new(1.0, 0.0)
        }
    });
    Alignment {
        pose,
        iterations,
        residual,
        inlier_ratio,
        covariance,
        observability,
        weak_direction,
    }
}
