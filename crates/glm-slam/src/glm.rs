//! `glm`: the thesis's GLM matcher (SPEC §5): each current point is projected onto
//! the reference GLM line that its nearest reference point supports, and the robust
//! point-to-line distances are minimised.
use crate::keyframe::NO_LINE;
use crate::matcher::{
    Step, check_inputs, converged, enough_pairs, iterate, nearest_pairs, pose_change, robust_scale,
};
use crate::options::{OptionsError, loss, non_negative, positive};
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
    /// The point-to-line association (nearest reference point → its line) is reused
    /// while the pose stays within this distance of where it was made (metres), and
    /// always redone at the converged pose. Default 0.01 m.
    pub reassociate_translation: f64,
    /// Same, rotation (radians). Default 0.25°.
    pub reassociate_rotation: f64,
    /// Use the GPLM's unassociated points too (SPEC vocabulary: a GLM plus the points
    /// that belong to no line): a current point whose nearest reference point
    /// supports no line is matched to that point's local tangent. Default true;
    /// false uses the lines only.
    pub use_unassociated: bool,
    /// Levenberg damping of each step's translation, as a fraction of the summed
    /// robust weights: along a direction the lines barely constrain (a corridor)
    /// the pose no longer slides metres per iteration on a slight gradient, while
    /// the converged pose is unchanged (the damping acts on the step, not on the
    /// distance from the guess). Default 0 (plain Gauss–Newton): on the real logs
    /// the damped matcher no longer jumps metres along corridors, but the success
    /// rate does not rise (its value stays the prior's either way).
    pub damping: f64,
}

impl Default for GlmOptions {
    fn default() -> Self {
        GlmOptions {
            local: LocalOptions::default(),
            loss: RobustLoss::cauchy(),
            sigma_floor: 0.01,
            reassociate_translation: 0.01,
            reassociate_rotation: 0.25f64.to_radians(),
            use_unassociated: true,
            damping: 0.0,
        }
    }
}

/// The GLM matcher. Needs the reference keyframe's lines ([`crate::Keyframe::new`]
/// with its line map); current points whose nearest reference point belongs to no
/// line use that point's local tangent ([`GlmOptions::use_unassociated`]) or are
/// dropped. The line's normal form replaces the per-point tangent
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

impl GlmOptions {
    /// Checks every field (a loss with a positive k, `sigma_floor` positive, the re-association distances non-negative); errors name the field.
    ///
    /// ```
    /// let mut o = glm_slam::GlmOptions::default();
    /// o.local.max_iterations = 0;
    /// assert_eq!(o.validate().unwrap_err().field, "local.max_iterations");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        self.local.validate().map_err(|e| e.within("local"))?;
        loss("loss", &self.loss)?;
        positive("sigma_floor", self.sigma_floor)?;
        non_negative("reassociate_translation", self.reassociate_translation)?;
        non_negative("reassociate_rotation", self.reassociate_rotation)?;
        non_negative("damping", self.damping)
    }
}

impl GlmMatcher {
    /// A matcher with `options`, after [`GlmOptions::validate`].
    ///
    /// ```
    /// use glm_slam::{GlmMatcher, GlmOptions, ScanMatcher};
    /// assert_eq!(GlmMatcher::new(GlmOptions::default()).unwrap().name(), "glm");
    /// ```
    pub fn new(options: GlmOptions) -> Result<GlmMatcher, OptionsError> {
        options.validate()?;
        Ok(GlmMatcher { options })
    }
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
        let mut normals: Vec<(f64, f64, f64)> = reference
            .lines()
            .iter()
            .zip(reference.line_normals())
            .map(|(l, &[nx, ny])| (nx, ny, l.r()))
            .collect();
        let n_lines = normals.len();
        let line_of = reference.line_of();
        let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(current.len());
        let mut errs: Vec<f64> = Vec::with_capacity(current.len());
        let mut scratch: Vec<f64> = Vec::with_capacity(current.len());
        let mut associated_at: Option<Pose2> = None;
        iterate(reference, current, initial, o, |pose| {
            let probe = PointToLine::new(pose);
            let fresh = associated_at.is_none_or(|a| {
                let (dt, dr) = pose_change(&a, &pose);
                dt > self.options.reassociate_translation || dr > self.options.reassociate_rotation
            });
            if fresh {
                pairs.clear();
                normals.truncate(n_lines);
                for (k, j, _) in nearest_pairs(reference, current, &pose, o.gate) {
                    let l = line_of[j];
                    let id = if l != NO_LINE {
                        Some(l)
                    } else if self.options.use_unassociated
                        && let Some([nx, ny]) = reference.normal(j)
                    {
                        normals.push((nx, ny, nx * reference.x()[j] + ny * reference.y()[j]));
                        Some((normals.len() - 1) as u32)
                    } else {
                        None
                    };
                    if let Some(l) = id {
                        let (nx, ny, d) = normals[l as usize];
                        let (px, py) = (current.x()[k], current.y()[k]);
                        if probe.residual(px, py, nx, ny, d).abs() < o.gate {
                            pairs.push((k as u32, l));
                        }
                    }
                }
                associated_at = Some(pose);
            }
            enough_pairs(pairs.len(), o)?;
            errs.clear();
            errs.extend(pairs.iter().map(|&(k, l)| {
                let (nx, ny, d) = normals[l as usize];
                let k = k as usize;
                probe.residual(current.x()[k], current.y()[k], nx, ny, d)
            }));
            let sigma = robust_scale(errs.iter().copied(), self.options.sigma_floor, &mut scratch);
            let mut sys = PointToLine::new(pose);
            for (&(k, l), &e) in pairs.iter().zip(&errs) {
                let (nx, ny, d) = normals[l as usize];
                let w = self.options.loss.weight(e / sigma);
                let k = k as usize;
                sys.add(current.x()[k], current.y()[k], nx, ny, d, w);
            }
            let residual = (sys.cost() / sys.weight().max(1e-300)).sqrt();
            let lambda = self.options.damping * sys.weight();
            if lambda > 0.0 {
                // Zero-residual terms on x and on y at the current pose: λ on the
                // translation diagonal of the normal equations.
                sys.add(0.0, 0.0, 1.0, 0.0, pose.x(), lambda);
                sys.add(0.0, 0.0, 0.0, 1.0, pose.y(), lambda);
            }
            let step = Step {
                residual,
                ..Step::point_to_line(&sys)?
            };
            if !fresh && converged(&pose, &step.next, o) {
                // Converged on a reused association: associate once more at the
                // converged pose before stopping.
                associated_at = None;
            }
            Ok(Step {
                may_stop: fresh,
                ..step
            })
        })
    }
}
