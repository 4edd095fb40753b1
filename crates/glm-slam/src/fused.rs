//! The fused global line map (SPEC §1.1's line covariance, §5's global line map;
//! thesis §6.2): every keyframe's lines are placed in the world with its optimised
//! pose, each is associated with the map line it matches (angle, distance and
//! overlap gates, then the smallest Mahalanobis distance), and matched observations
//! are combined in information form, `Λ = Σ Σᵢ⁻¹`, `η = Σ Σᵢ⁻¹ zᵢ`, `(α, r) = Λ⁻¹η`,
//! from the lines' own covariances; the keyframe poses' error, common to the
//! observations, is added to the fused covariance as the information-weighted mean
//! of the observations' pose-induced covariances rather than averaged out.
//! Each map line keeps its extent (the union of its observations' projections) and
//! its observation count; a line seen by one keyframe only is marked spurious.
use crate::options::{OptionsError, non_negative, positive};
use glm_extract::LineMap;
use glm_fit::{Line, Matrix2, Pose2, Segment, Vector2, wrap_angle};

/// Options of [`FusedLineMap`].
///
/// ```
/// let o = glm_slam::FusedOptions::default();
/// assert_eq!(o.max_gap, 0.5);
/// assert!(o.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FusedOptions {
    /// Largest angle between an observation and the map line it joins (radians).
    /// Default 5°.
    pub max_angle: f64,
    /// Largest distance of the observation's midpoint from the map line (metres).
    /// Default 0.1 m.
    pub max_distance: f64,
    /// Largest gap along the line between the observation and the map line's
    /// extent (metres). Default 0.5 m.
    pub max_gap: f64,
    /// σ of the keyframe poses' translation when [`FusedLineMap::add`] is given no
    /// pose covariance (metres): the optimised poses are not exact, and their
    /// errors, correlated along the trajectory, do not average out over the
    /// observations (see [`FusedLineMap::add_with_pose_covariance`]). Default
    /// 0.01 m.
    pub pose_sigma_translation: f64,
    /// σ of their rotation (radians). Default 0.2°.
    pub pose_sigma_rotation: f64,
    /// Observations with fewer supporting points are ignored. Default 5.
    pub min_points: usize,
}

impl Default for FusedOptions {
    fn default() -> Self {
        FusedOptions {
            max_angle: 5f64.to_radians(),
            max_distance: 0.1,
            max_gap: 0.5,
            pose_sigma_translation: 0.01,
            pose_sigma_rotation: 0.2f64.to_radians(),
            min_points: 5,
        }
    }
}

impl FusedOptions {
    /// Checks the gates positive and the pose σ's non-negative.
    ///
    /// ```
    /// let o = glm_slam::FusedOptions { max_distance: 0.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "max_distance");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive("max_angle", self.max_angle)?;
        positive("max_distance", self.max_distance)?;
        non_negative("max_gap", self.max_gap)?;
        non_negative("pose_sigma_translation", self.pose_sigma_translation)?;
        non_negative("pose_sigma_rotation", self.pose_sigma_rotation)
    }
}

/// A line of the fused map (world frame).
#[derive(Debug, Clone, PartialEq)]
pub struct FusedLine {
    /// The fused line.
    pub line: Line,
    /// Covariance of (α, r) [rad², rad·m; rad·m, m²], `Λ⁻¹`.
    pub covariance: Matrix2,
    /// Its extent: the union of the observations' projections onto the line.
    pub segment: Segment,
    /// Keyframes that observed it.
    pub observations: usize,
    /// Supporting points over all observations.
    pub support: usize,
    /// Seen by one keyframe only.
    pub spurious: bool,
    /// The observations it fused: (the ordinal of the [`FusedLineMap::add`] call,
    /// counting from 0, the entry's index in that call's line map).
    pub members: Vec<(usize, usize)>,
    /// Information `Λ` and vector `η` about `(α − alpha0, r)`.
    info: Matrix2,
    eta: Vector2,
    alpha0: f64,
    /// Extent as coordinates along `line`.
    lo: f64,
    hi: f64,
    /// Information-weighted sum of the observations' pose-induced covariances
    /// (about `(α − alpha0, r)`), and the weights' sum.
    pose_sum: Matrix2,
    pose_weight: f64,
}

/// The fused global line map (see the module docs).
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::{Point2, Pose2};
/// use glm_slam::{FusedLineMap, FusedOptions};
/// let pts: Vec<Point2> = (0..40).map(|i| Point2::new(2.0, -1.0 + 0.05 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut lines = LineMap::new();
/// lines.push_fitted(&scan, 0..40, 0.01).unwrap();
/// let exact = FusedOptions { pose_sigma_translation: 0.0, pose_sigma_rotation: 0.0, ..Default::default() };
/// let mut map = FusedLineMap::new(exact).unwrap();
/// map.add(&Pose2::identity(), &lines);
/// map.add(&Pose2::identity(), &lines);
/// assert_eq!(map.lines().len(), 1);
/// let l = &map.lines()[0];
/// assert_eq!(l.observations, 2);
/// assert!(!l.spurious);
/// // Two equal observations halve the variance.
/// let single = lines.lines()[0].covariance;
/// assert!((l.covariance - single / 2.0).norm() < 1e-9 * single.norm());
/// ```
#[derive(Debug, Clone)]
pub struct FusedLineMap {
    options: FusedOptions,
    lines: Vec<FusedLine>,
    /// Keyframes added so far.
    added: usize,
}

impl FusedLineMap {
    /// An empty map, after [`FusedOptions::validate`].
    pub fn new(options: FusedOptions) -> Result<FusedLineMap, OptionsError> {
        options.validate()?;
        Ok(FusedLineMap {
            options,
            lines: Vec::new(),
            added: 0,
        })
    }

    /// Fuses the lines of one keyframe placed at `world_from_scan`, its pose's
    /// covariance from [`FusedOptions::pose_sigma_translation`] and
    /// [`FusedOptions::pose_sigma_rotation`].
    pub fn add(&mut self, world_from_scan: &Pose2, lines: &LineMap) {
        self.add_observed(world_from_scan, None, lines);
    }

    /// Fuses the lines of one keyframe placed at `world_from_scan` whose
    /// coordinates have covariance `pose_covariance` (e.g.
    /// [`crate::GraphSlam::pose_covariances`]). The pose's error is common to
    /// every line of the keyframe and, the keyframes' errors being correlated
    /// along the trajectory, does not average out: each map line's covariance is
    /// the fused line noise `Λ⁻¹` plus the information-weighted mean of its
    /// observations' pose-induced covariances `J_p P J_pᵀ`.
    pub fn add_with_pose_covariance(
        &mut self,
        world_from_scan: &Pose2,
        pose_covariance: &nalgebra::Matrix3<f64>,
        lines: &LineMap,
    ) {
        self.add_observed(world_from_scan, Some(pose_covariance), lines);
    }

    fn add_observed(
        &mut self,
        world_from_scan: &Pose2,
        pose_covariance: Option<&nalgebra::Matrix3<f64>>,
        lines: &LineMap,
    ) {
        let pose_covariance = pose_covariance.filter(|p| p.iter().all(|v| v.is_finite()));
        let o = self.options;
        let default_pose = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(
            o.pose_sigma_translation.powi(2),
            o.pose_sigma_translation.powi(2),
            o.pose_sigma_rotation.powi(2),
        ));
        let pose_covariance = pose_covariance.unwrap_or(&default_pose);
        let keyframe = self.added;
        self.added += 1;
        for (k, ml) in lines.lines().iter().enumerate() {
            if ml.n_points() < o.min_points || !ml.line.is_finite() {
                continue;
            }
            let seg = ml.segment.transformed(world_from_scan);
            let line = *seg.line();
            if !line.is_finite() || ml.covariance.iter().any(|v| !v.is_finite()) {
                continue;
            }
            // z_w = (α + θ, r + x cos α_w + y sin α_w): Jacobians in (α, r) and the
            // pose (x, y, θ).
            let aw = ml.line.alpha() + world_from_scan.theta();
            let (s, c) = aw.sin_cos();
            let d = -world_from_scan.x() * s + world_from_scan.y() * c;
            let j = Matrix2::new(1.0, 0.0, d, 1.0);
            let mut cov = j * ml.covariance * j.transpose();
            // ∂(α_w, r_w)/∂(x, y, θ) of the pose.
            let jp = nalgebra::Matrix2x3::new(0.0, 0.0, 1.0, c, s, d);
            let mut pose_part = jp * pose_covariance * jp.transpose();
            // `line` may be normalised to (α_w ± π, −r_w): the covariance of the
            // flipped parameters has its off-diagonal negated.
            let raw_r = ml.line.r() + world_from_scan.x() * c + world_from_scan.y() * s;
            if (raw_r < 0.0) != (line.r() < 0.0) && raw_r.abs() > 0.0 {
                cov = flip_cov(&cov);
                pose_part = flip_cov(&pose_part);
            }
            let Some(info) = cov.try_inverse() else {
                continue;
            };
            self.fuse(line, seg, info, pose_part, ml.n_points(), (keyframe, k));
        }
    }

    fn fuse(
        &mut self,
        line: Line,
        seg: Segment,
        info: Matrix2,
        pose_part: Matrix2,
        n: usize,
        member: (usize, usize),
    ) {
        let o = self.options;
        let mid = seg.midpoint();
        let mut best: Option<(usize, f64)> = None;
        for (i, m) in self.lines.iter().enumerate() {
            let (za, zr, flip) = aligned(&line, m.line.alpha());
            let da = wrap_angle(za - m.line.alpha());
            if da.abs() > o.max_angle || m.line.distance(&mid) > o.max_distance {
                continue;
            }
            let (u0, u1) = seg.interval_on(&m.line);
            if (u0 - m.hi).max(m.lo - u1) > o.max_gap {
                continue;
            }
            let e = Vector2::new(da, zr - m.line.r());
            let ci = if flip { flip_cov(&info) } else { info };
            let s = m.covariance + ci.try_inverse().unwrap_or(Matrix2::identity());
            let d2 = s
                .try_inverse()
                .map_or(f64::INFINITY, |si| (e.transpose() * si * e)[(0, 0)]);
            if best.is_none_or(|b| d2 < b.1) {
                best = Some((i, d2));
            }
        }
        match best {
            Some((i, _)) => {
                let m = &mut self.lines[i];
                let (za, zr, flip) = aligned(&line, m.alpha0);
                let (info, pose_part) = if flip {
                    (flip_cov(&info), flip_cov(&pose_part))
                } else {
                    (info, pose_part)
                };
                let z = Vector2::new(za - m.alpha0, zr);
                m.info += info;
                m.eta += info * z;
                let w = info.trace();
                m.pose_sum += pose_part * w;
                m.pose_weight += w;
                if let Some(cov) = m.info.try_inverse() {
                    let x = cov * m.eta;
                    let cov = cov + m.pose_sum / m.pose_weight.max(1e-300);
                    m.line = Line::new(m.alpha0 + x[0], x[1]);
                    m.covariance = if (x[1] < 0.0) == (m.line.r() < 0.0) {
                        cov
                    } else {
                        flip_cov(&cov)
                    };
                }
                // The old extent's ends re-projected onto the moved line, with the
                // new observation's.
                let old = m.segment;
                let ends = [old.start(), old.end(), seg.start(), seg.end()];
                let ts = ends.map(|p| m.line.coordinate(&p));
                m.lo = ts.iter().copied().fold(f64::INFINITY, f64::min);
                m.hi = ts.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                m.segment = Segment::new(m.line, m.line.point_at(m.lo), m.line.point_at(m.hi));
                m.observations += 1;
                m.support += n;
                m.spurious = false;
                m.members.push(member);
            }
            None => {
                let cov = info.try_inverse().unwrap_or(Matrix2::identity()) + pose_part;
                let w = info.trace();
                let (lo, hi) = seg.interval_on(&line);
                self.lines.push(FusedLine {
                    line,
                    covariance: cov,
                    segment: seg,
                    observations: 1,
                    support: n,
                    spurious: true,
                    members: vec![member],
                    info,
                    eta: info * Vector2::new(0.0, line.r()),
                    alpha0: line.alpha(),
                    lo,
                    hi,
                    pose_sum: pose_part * w,
                    pose_weight: w,
                });
            }
        }
    }

    /// Replaces line `i`'s estimate by `(alpha, r)` with `covariance` (of those
    /// parameters; e.g. a joint solution's, [`crate::refine_with_lines`]); its extent
    /// is re-projected onto the new line. Later observations fuse into the new
    /// estimate. An index out of range or a non-finite estimate changes nothing.
    pub fn set_estimate(&mut self, i: usize, alpha: f64, r: f64, covariance: Matrix2) {
        let Some(m) = self.lines.get_mut(i) else {
            return;
        };
        if !(alpha.is_finite() && r.is_finite()) || covariance.iter().any(|v| !v.is_finite()) {
            return;
        }
        let line = Line::new(alpha, r);
        // `Line::new` may normalise to (α ± π, −r): flip the covariance with it.
        let cov = if (r < 0.0) == (line.r() < 0.0) {
            covariance
        } else {
            flip_cov(&covariance)
        };
        let old = m.segment;
        let (lo, hi) = old.interval_on(&line);
        m.line = line;
        m.covariance = cov;
        m.lo = lo.min(hi);
        m.hi = lo.max(hi);
        m.segment = Segment::new(line, line.point_at(m.lo), line.point_at(m.hi));
        // The information form restarts from the new estimate.
        let (za, zr, flip) = aligned(&line, m.alpha0);
        if let Some(info) = cov.try_inverse() {
            let info = if flip { flip_cov(&info) } else { info };
            m.info = info;
            m.eta = info * Vector2::new(za - m.alpha0, zr);
            m.pose_sum = Matrix2::zeros();
            m.pose_weight = 0.0;
        }
    }

    /// Every map line (spurious ones included).
    pub fn lines(&self) -> &[FusedLine] {
        &self.lines
    }

    /// The lines seen by at least two keyframes.
    pub fn confirmed(&self) -> impl Iterator<Item = &FusedLine> {
        self.lines.iter().filter(|l| !l.spurious)
    }
}

/// `line`'s parameters in the representation whose angle is nearest `alpha`:
/// `(α, r)` or `(α ± π, −r)` (flip true), the angle unwrapped next to `alpha`.
fn aligned(line: &Line, alpha: f64) -> (f64, f64, bool) {
    let da = wrap_angle(line.alpha() - alpha);
    if da.abs() <= std::f64::consts::FRAC_PI_2 {
        (alpha + da, line.r(), false)
    } else {
        let (fa, fr) = line.flipped_parameters();
        (alpha + wrap_angle(fa - alpha), fr, true)
    }
}

/// The covariance (or information) of the flipped parameters `(α + π, −r)`.
fn flip_cov(m: &Matrix2) -> Matrix2 {
    Matrix2::new(m[(0, 0)], -m[(0, 1)], -m[(1, 0)], m[(1, 1)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use glm_extract::Scan;
    use glm_fit::Point2;
    use nalgebra::Matrix3;

    /// A wall at x = 2 seen from the origin.
    fn wall() -> LineMap {
        let pts: Vec<Point2> = (0..40)
            .map(|i| Point2::new(2.0, -1.0 + 0.05 * i as f64))
            .collect();
        let scan = Scan::from_points(&pts).unwrap();
        let mut lines = LineMap::new();
        lines.push_fitted(&scan, 0..40, 0.01).unwrap();
        lines
    }

    #[test]
    fn the_pose_error_does_not_average_out() {
        let lines = wall();
        let exact = FusedOptions {
            pose_sigma_translation: 0.0,
            pose_sigma_rotation: 0.0,
            ..Default::default()
        };
        let p = Matrix3::from_diagonal(&nalgebra::Vector3::new(
            0.02f64.powi(2),
            0.03f64.powi(2),
            0.01f64.powi(2),
        ));
        let mut map = FusedLineMap::new(exact).unwrap();
        for _ in 0..4 {
            map.add_with_pose_covariance(&Pose2::identity(), &p, &lines);
        }
        let l = &map.lines()[0];
        assert_eq!(l.observations, 4);
        // The wall's normal is x (α = 0): the pose moves r by δx and α by δθ; the
        // line noise is divided by four, the pose's is not.
        let single = lines.lines()[0].covariance;
        let expected = single / 4.0 + Matrix2::new(p[(2, 2)], 0.0, 0.0, p[(0, 0)]);
        assert!(
            (l.covariance - expected).norm() < 1e-9 * expected.norm(),
            "{} vs {}",
            l.covariance,
            expected
        );
    }
}
