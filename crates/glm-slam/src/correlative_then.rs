//! A local matcher refining the correlative search's pose (`correlative+glm`,
//! `correlative+pca-lorentz`, …; SPEC §5): the exhaustive search finds the basin,
//! the local matcher the sub-cell pose.
use crate::options::OptionsError;
use crate::{Alignment, Correlative, CorrelativeOptions, Keyframe, MatchError, ScanMatcher};
use glm_fit::Pose2;

/// [`Correlative`] then a local matcher from its pose. The refined alignment is
/// returned unless the local matcher fails or keeps fewer inliers than the search's
/// pose; then the search's own alignment is. Along a direction the refined
/// alignment reports as unconstrained, the search's translation is kept (the local
/// matcher's value there only reflects where it started).
///
/// ```
/// use glm_slam::{CorrelativeOptions, CorrelativeThen, GlmMatcher, ScanMatcher};
/// let m = CorrelativeThen::new(Box::new(GlmMatcher::default()), CorrelativeOptions::default())
///     .unwrap();
/// assert_eq!(m.name(), "correlative+glm");
/// ```
pub struct CorrelativeThen {
    name: String,
    search: Correlative,
    local: Box<dyn ScanMatcher>,
}

impl CorrelativeThen {
    /// `correlative+<local>`, after [`CorrelativeOptions::validate`].
    ///
    /// ```
    /// use glm_slam::{CorrelativeOptions, CorrelativeThen, Icp};
    /// let bad = CorrelativeOptions { depth: 0, ..Default::default() };
    /// assert!(CorrelativeThen::new(Box::new(Icp::default()), bad).is_err());
    /// ```
    pub fn new(
        local: Box<dyn ScanMatcher>,
        options: CorrelativeOptions,
    ) -> Result<CorrelativeThen, OptionsError> {
        options.validate()?;
        Ok(CorrelativeThen::build(local, options))
    }

    pub(crate) fn build(
        local: Box<dyn ScanMatcher>,
        options: CorrelativeOptions,
    ) -> CorrelativeThen {
        CorrelativeThen {
            name: format!("correlative+{}", local.name()),
            search: Correlative::build(options),
            local,
        }
    }

    /// The correlative search of this composition.
    pub fn search(&self) -> &Correlative {
        &self.search
    }
}

impl ScanMatcher for CorrelativeThen {
    fn name(&self) -> &str {
        &self.name
    }

    fn align(
        &self,
        reference: &Keyframe,
        current: &Keyframe,
        initial: Pose2,
    ) -> Result<Alignment, MatchError> {
        let coarse = self.search.align(reference, current, initial)?;
        match self.local.align(reference, current, coarse.pose) {
            Ok(mut a) if a.inlier_ratio + 1e-9 >= coarse.inlier_ratio => {
                if let Some(u) = a.weak_direction {
                    let p = &a.pose;
                    let s = u.x * (coarse.pose.x() - p.x()) + u.y * (coarse.pose.y() - p.y());
                    a.pose = Pose2::new(p.x() + s * u.x, p.y() + s * u.y, p.theta());
                }
                Ok(a)
            }
            _ => Ok(coarse),
        }
    }
}
