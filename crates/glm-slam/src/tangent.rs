//! `tangent`: point-to-tangent ICP (SPEC §5; Chen & Medioni 1991).
use crate::matcher::{Step, TangentPair, check_inputs, iterate, tangent_pairs, trim_limit};
use crate::options::{OptionsError, fraction};
use crate::{Alignment, Keyframe, LocalOptions, MatchError, PointToLine, ScanMatcher};
use glm_fit::Pose2;

/// Options of [`Tangent`].
///
/// ```
/// assert_eq!(glm_slam::TangentOptions::default().trim, 0.9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentOptions {
    /// Shared loop options.
    pub local: LocalOptions,
    /// Fraction of the gated pairs kept each iteration (smallest point-to-tangent
    /// distances). Default 0.9.
    pub trim: f64,
}

impl Default for TangentOptions {
    fn default() -> Self {
        TangentOptions {
            local: LocalOptions::default(),
            trim: 0.9,
        }
    }
}

/// Point-to-tangent ICP: each current point is paired with its nearest reference
/// point, and the distance to the tangent there (fitted to the point's scan-order
/// neighbours, [`crate::KeyframeOptions::normal_half_window`] each side) is minimised
/// by Gauss–Newton over the trimmed, gated pairs.
///
/// ```
/// use glm_slam::{ScanMatcher, Tangent};
/// assert_eq!(Tangent::default().name(), "tangent");
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tangent {
    /// The options.
    pub options: TangentOptions,
}

impl TangentOptions {
    /// Checks every field (`trim` in (0, 1]); errors name the field.
    ///
    /// ```
    /// let mut o = glm_slam::TangentOptions::default();
    /// o.local.max_iterations = 0;
    /// assert_eq!(o.validate().unwrap_err().field, "local.max_iterations");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        self.local.validate().map_err(|e| e.within("local"))?;
        fraction("trim", self.trim)
    }
}

impl Tangent {
    /// A matcher with `options`, after [`TangentOptions::validate`].
    ///
    /// ```
    /// use glm_slam::{Tangent, TangentOptions, ScanMatcher};
    /// assert_eq!(Tangent::new(TangentOptions::default()).unwrap().name(), "tangent");
    /// ```
    pub fn new(options: TangentOptions) -> Result<Tangent, OptionsError> {
        options.validate()?;
        Ok(Tangent { options })
    }
}

impl ScanMatcher for Tangent {
    fn name(&self) -> &str {
        "tangent"
    }

    fn align(
        &self,
        reference: &Keyframe,
        current: &Keyframe,
        initial: Pose2,
    ) -> Result<Alignment, MatchError> {
        let o = &self.options.local;
        check_inputs(reference, current, &initial, o)?;
        let mut pairs: Vec<TangentPair> = Vec::with_capacity(current.len());
        let mut abs_e: Vec<f64> = Vec::with_capacity(current.len());
        iterate(reference, current, initial, o, |pose| {
            tangent_pairs(
                reference,
                current,
                &pose,
                o,
                |j| reference.normal(j),
                &mut pairs,
            )?;
            let limit = trim_limit(
                pairs.iter().map(|p| p.e.abs()),
                self.options.trim,
                o.min_correspondences,
                &mut abs_e,
            );
            let mut sys = PointToLine::new(pose);
            for p in pairs.iter().filter(|p| p.e.abs() <= limit) {
                let k = p.k as usize;
                sys.add(current.x()[k], current.y()[k], p.nx, p.ny, p.d, 1.0);
            }
            Step::point_to_line(&sys)
        })
    }
}
