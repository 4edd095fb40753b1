//! `pca-lorentz`: point-to-tangent ICP with a PCA tangent from the k nearest
//! neighbours and a Lorentzian (Cauchy) IRLS, the thesis's predecessor (SPEC §5;
//! Arellano 2005).
use crate::matcher::{Step, TangentPair, check_inputs, iterate, robust_scale, tangent_pairs};
use crate::options::{OptionsError, at_least, loss, positive};
use crate::{Alignment, KdIndex, Keyframe, LocalOptions, MatchError, PointToLine, ScanMatcher};
use glm_fit::{Moments, Pose2, RobustLoss};

/// Options of [`PcaLorentz`].
///
/// ```
/// assert_eq!(glm_slam::PcaLorentzOptions::default().neighbours, 8);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PcaLorentzOptions {
    /// Shared loop options.
    pub local: LocalOptions,
    /// Euclidean nearest neighbours (including the point) of a reference point whose
    /// principal axis is its tangent. Default 8.
    pub neighbours: usize,
    /// The robust loss; default Cauchy (Lorentzian) with k = 2.385.
    pub loss: RobustLoss,
    /// Floor of the robust scale σ (metres); σ = max(1.4826 · MAD, floor). Default
    /// 0.01 m.
    pub sigma_floor: f64,
}

impl Default for PcaLorentzOptions {
    fn default() -> Self {
        PcaLorentzOptions {
            local: LocalOptions::default(),
            neighbours: 8,
            loss: RobustLoss::cauchy(),
            sigma_floor: 0.01,
        }
    }
}

/// PCA-tangent ICP with Lorentzian weights. The tangent at a reference point is the
/// principal axis of its k nearest neighbours (the reference keyframe's kd-tree, or
/// one built for the call when the keyframe uses [`crate::NnKind::Bearing`]; computed
/// on first use within each call, as the method prescribes: no line map needed);
/// residuals are weighted by the Cauchy IRLS weight of `e / σ`, σ from the MAD of the
/// residuals.
///
/// ```
/// use glm_slam::{PcaLorentz, ScanMatcher};
/// assert_eq!(PcaLorentz::default().name(), "pca-lorentz");
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PcaLorentz {
    /// The options.
    pub options: PcaLorentzOptions,
}

impl PcaLorentzOptions {
    /// Checks every field (at least 2 `neighbours`, a loss with a positive k, `sigma_floor` positive); errors name the field.
    ///
    /// ```
    /// let mut o = glm_slam::PcaLorentzOptions::default();
    /// o.local.max_iterations = 0;
    /// assert_eq!(o.validate().unwrap_err().field, "local.max_iterations");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        self.local.validate().map_err(|e| e.within("local"))?;
        at_least("neighbours", self.neighbours, 2)?;
        loss("loss", &self.loss)?;
        positive("sigma_floor", self.sigma_floor)
    }
}

impl PcaLorentz {
    /// A matcher with `options`, after [`PcaLorentzOptions::validate`].
    ///
    /// ```
    /// use glm_slam::{PcaLorentz, PcaLorentzOptions, ScanMatcher};
    /// assert_eq!(PcaLorentz::new(PcaLorentzOptions::default()).unwrap().name(), "pca-lorentz");
    /// ```
    pub fn new(options: PcaLorentzOptions) -> Result<PcaLorentz, OptionsError> {
        options.validate()?;
        Ok(PcaLorentz { options })
    }
}

impl ScanMatcher for PcaLorentz {
    fn name(&self) -> &str {
        "pca-lorentz"
    }

    fn align(
        &self,
        reference: &Keyframe,
        current: &Keyframe,
        initial: Pose2,
    ) -> Result<Alignment, MatchError> {
        let o = &self.options.local;
        check_inputs(reference, current, &initial, o)?;
        // The reference's own kd-tree when it has one (the same tree this would build).
        let built;
        let kd = match reference.kd_index() {
            Some(kd) => kd,
            None => {
                built = KdIndex::new(reference.x(), reference.y());
                &built
            }
        };
        // Per reference point: None until computed, then its normal if it has one.
        let mut normals: Vec<Option<Option<[f64; 2]>>> = vec![None; reference.len()];
        let mut knn = Vec::with_capacity(self.options.neighbours);
        let mut m = Moments::new();
        let mut normal_of = |j: usize| -> Option<[f64; 2]> {
            *normals[j].get_or_insert_with(|| {
                kd.k_nearest(
                    reference.x()[j],
                    reference.y()[j],
                    self.options.neighbours.max(3),
                    &mut knn,
                );
                m.clear();
                for &i in &knn {
                    m.add(
                        reference.x()[i] - reference.x()[j],
                        reference.y()[i] - reference.y()[j],
                        1.0,
                    );
                }
                if knn.len() >= 3
                    && let Ok(l) = m.line()
                {
                    let n = l.normal();
                    Some([n.x, n.y])
                } else {
                    None
                }
            })
        };
        let mut pairs: Vec<TangentPair> = Vec::with_capacity(current.len());
        let mut scratch: Vec<f64> = Vec::with_capacity(current.len());
        iterate(reference, current, initial, o, |pose| {
            tangent_pairs(reference, current, &pose, o, &mut normal_of, &mut pairs)?;
            let sigma = robust_scale(
                pairs.iter().map(|p| p.e),
                self.options.sigma_floor,
                &mut scratch,
            );
            let mut sys = PointToLine::new(pose);
            for p in &pairs {
                let w = self.options.loss.weight(p.e / sigma);
                let k = p.k as usize;
                sys.add(current.x()[k], current.y()[k], p.nx, p.ny, p.d, w);
            }
            Step::point_to_line(&sys)
        })
    }
}
