//! `icp`: point-to-point ICP with a distance gate and trimming (SPEC §5, thesis alg. 2;
//! Besl & McKay 1992, Zhang 1994).
use crate::matcher::{Step, check_inputs, enough_pairs, iterate, nearest_pairs, trim_limit};
use crate::options::{OptionsError, fraction};
use crate::{Alignment, Keyframe, LocalOptions, MatchError, PointToPoint, ScanMatcher};
use glm_fit::Pose2;

/// Options of [`Icp`].
///
/// ```
/// assert_eq!(glm_slam::IcpOptions::default().trim, 0.95);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IcpOptions {
    /// Shared loop options.
    pub local: LocalOptions,
    /// Fraction of the gated pairs kept each iteration, the closest ones (trimmed
    /// ICP). Default 0.95 (0.9 and below create false minima on
    /// identically sampled scans: measured in the tests).
    pub trim: f64,
}

impl Default for IcpOptions {
    fn default() -> Self {
        IcpOptions {
            local: LocalOptions {
                max_iterations: 100,
                ..LocalOptions::default()
            },
            trim: 0.95,
        }
    }
}

/// Point-to-point ICP: each current point is paired with its nearest reference point,
/// pairs beyond the gate are dropped, the worst `1 − trim` are trimmed, and the rigid
/// transform is solved in closed form, until convergence.
///
/// ```
/// use glm_extract::Scan;
/// use glm_fit::{Point2, Pose2};
/// use glm_slam::{Icp, Keyframe, ScanMatcher};
/// // An L-shaped corner, the current scan shifted by 1 cm.
/// let mut pts: Vec<Point2> = (0..40).map(|i| Point2::new(2.0, -1.0 + 0.05 * i as f64)).collect();
/// pts.extend((0..40).map(|i| Point2::new(2.0 - 0.05 * i as f64, 1.0)));
/// let truth = Pose2::new(0.01, 0.0, 0.0);
/// let cur: Vec<Point2> = pts.iter().map(|p| truth.inverse() * *p).collect();
/// let r = Keyframe::from_scan(&Scan::from_points(&pts).unwrap());
/// let c = Keyframe::from_scan(&Scan::from_points(&cur).unwrap());
/// let a = Icp::default().align(&r, &c, Pose2::identity()).unwrap();
/// assert!((a.pose.x() - 0.01).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Icp {
    /// The options.
    pub options: IcpOptions,
}

impl IcpOptions {
    /// Checks every field (`trim` in (0, 1]); errors name the field.
    ///
    /// ```
    /// let mut o = glm_slam::IcpOptions::default();
    /// o.local.max_iterations = 0;
    /// assert_eq!(o.validate().unwrap_err().field, "local.max_iterations");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        self.local.validate().map_err(|e| e.within("local"))?;
        fraction("trim", self.trim)
    }
}

impl Icp {
    /// A matcher with `options`, after [`IcpOptions::validate`].
    ///
    /// ```
    /// use glm_slam::{Icp, IcpOptions, ScanMatcher};
    /// assert_eq!(Icp::new(IcpOptions::default()).unwrap().name(), "icp");
    /// ```
    pub fn new(options: IcpOptions) -> Result<Icp, OptionsError> {
        options.validate()?;
        Ok(Icp { options })
    }
}

impl ScanMatcher for Icp {
    fn name(&self) -> &str {
        "icp"
    }

    fn align(
        &self,
        reference: &Keyframe,
        current: &Keyframe,
        initial: Pose2,
    ) -> Result<Alignment, MatchError> {
        let o = &self.options.local;
        check_inputs(reference, current, &initial, o)?;
        let mut pairs: Vec<(u32, u32, f64)> = Vec::with_capacity(current.len());
        let mut d2s: Vec<f64> = Vec::with_capacity(current.len());
        iterate(reference, current, initial, o, |pose| {
            pairs.clear();
            pairs.extend(
                nearest_pairs(reference, current, &pose, o.gate)
                    .map(|(k, j, d2)| (k as u32, j as u32, d2)),
            );
            enough_pairs(pairs.len(), o)?;
            let limit = trim_limit(
                pairs.iter().map(|p| p.2),
                self.options.trim,
                o.min_correspondences,
                &mut d2s,
            );
            let mut sys = PointToPoint::new();
            let mut sum = 0.0;
            for &(k, j, d2) in &pairs {
                if d2 <= limit {
                    let (k, j) = (k as usize, j as usize);
                    sys.add(
                        current.x()[k],
                        current.y()[k],
                        reference.x()[j],
                        reference.y()[j],
                        1.0,
                    );
                    sum += d2;
                }
            }
            Ok(Step {
                residual: (sum / sys.count().max(1) as f64).sqrt(),
                next: sys.solve().ok_or(MatchError::Diverged)?,
                may_stop: true,
            })
        })
    }
}
