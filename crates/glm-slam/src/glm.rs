//! `glm`: the thesis's GLM matcher (SPEC §5): each current point is projected onto
//! the reference GLM line that its nearest reference point supports, and the robust
//! point-to-line distances are minimised.
use crate::keyframe::NO_LINE;
use crate::matcher::{assess, check_inputs, converged, median_abs};
use crate::{Alignment, Keyframe, LocalOptions, MatchError, PointToLine, ScanMatcher};
use glm_fit::{Pose2, RobustLoss};

/// Options of [`GlmMatcher`].
///
/// ```
/// assert_eq!(glm_slam::GlmOptions::default().sigma_floor, 0.01);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlmOptions {
    /// Shared loop options.
    pub local: LocalOptions,
    /// The robust loss on `e / σ`; default Cauchy, k = 2.385.
    pub loss: RobustLoss,
    /// Floor of the robust scale σ (metres); σ = max(1.4826 · MAD, floor). Default
    /// 0.01 m.
    pub sigma_floor: f64,
}

impl Default for GlmOptions {
    fn default() -> Self {
        GlmOptions {
            local: LocalOptions::default(),
            loss: RobustLoss::cauchy(),
            sigma_floor: 0.01,
        }
    }
}

/// The GLM matcher. Needs the reference keyframe's lines ([`crate::Keyframe::new`]
/// with its line map); current points whose nearest reference point belongs to no
/// line are not used. The line's normal form replaces the per-point tangent
/// estimation of `tangent`/`pca-lorentz`, which is where its speed comes from.
///
/// ```
/// use glm_slam::{GlmMatcher, ScanMatcher};
/// assert_eq!(GlmMatcher::default().name(), "glm");
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GlmMatcher {
    /// The options.
    pub options: GlmOptions,
}

impl ScanMatcher for GlmMatcher {
    fn name(&self) -> &str {
        "glm"
    }

    fn align(
        &self,
        reference: &Keyframe,
        current: &Keyframe,
        initial: Pose2,
    ) -> Result<Alignment, MatchError> {
        let o = &self.options.local;
        check_inputs(reference, current, &initial, o)?;
        if reference.lines().is_empty() {
            return Err(MatchError::NoLines);
        }
        let normals: Vec<(f64, f64, f64)> = reference
            .lines()
            .iter()
            .map(|l| {
                let (s, c) = l.alpha().sin_cos();
                (c, s, l.r())
            })
            .collect();
        let line_of = reference.line_of();
        let mut pose = initial;
        let mut pairs: Vec<(u32, u32, f64)> = Vec::with_capacity(current.len());
        let mut scratch: Vec<f64> = Vec::with_capacity(current.len());
        let mut iterations = 0;
        let mut residual = f64::NAN;
        for it in 1..=o.max_iterations {
            iterations = it;
            pairs.clear();
            let probe = PointToLine::new(pose);
            let (s, c) = pose.theta().sin_cos();
            for k in 0..current.len() {
                let (px, py) = (current.x()[k], current.y()[k]);
                let qx = c * px - s * py + pose.x();
                let qy = s * px + c * py + pose.y();
                if let Some((j, _)) = reference.nearest(qx, qy, o.gate) {
                    let l = line_of[j];
                    if l != NO_LINE {
                        let (nx, ny, d) = normals[l as usize];
                        let e = probe.residual(px, py, nx, ny, d);
                        if e.abs() < o.gate {
                            pairs.push((k as u32, l, e));
                        }
                    }
                }
            }
            if pairs.len() < o.min_correspondences {
                return Err(MatchError::TooFewCorrespondences {
                    got: pairs.len(),
                    needed: o.min_correspondences,
                });
            }
            scratch.clear();
            scratch.extend(pairs.iter().map(|p| p.2));
            let sigma = (1.4826 * median_abs(&mut scratch)).max(self.options.sigma_floor);
            let mut sys = PointToLine::new(pose);
            for &(k, l, e) in &pairs {
                let (nx, ny, d) = normals[l as usize];
                let w = self.options.loss.weight(e / sigma);
                let k = k as usize;
                sys.add(current.x()[k], current.y()[k], nx, ny, d, w);
            }
            residual = (sys.cost() / sys.weight().max(1e-300)).sqrt();
            let next = sys.step().ok_or(MatchError::Diverged)?;
            let done = converged(&pose, &next, o);
            pose = next;
            if done {
                break;
            }
        }
        Ok(assess(reference, current, pose, iterations, residual, o))
    }
}
