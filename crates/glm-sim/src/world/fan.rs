//! Beam fans: the directions of a laser's beams, with their unit vectors precomputed
//! (SPEC §3, the laser's angle min/max and resolution).
use crate::LaserError;

/// A fan of beams: beam k points at `angle_min + k·resolution` radians relative to
/// the robot heading (counter-clockwise positive). Unit vectors are precomputed so
/// that casting a fan costs no trigonometry per beam.
///
/// ```
/// use glm_sim::BeamFan;
/// let fan = BeamFan::new(-std::f64::consts::FRAC_PI_2, 0.5f64.to_radians(), 361).unwrap();
/// assert_eq!(fan.len(), 361);
/// assert!((fan.angle(360) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BeamFan {
    pub(super) angle_min: f64,
    pub(super) resolution: f64,
    angles: Vec<f64>,
    /// Unit direction (cos, sin) of each beam relative to the heading.
    pub(super) unit: Vec<(f64, f64)>,
}

impl BeamFan {
    /// A fan of `count` beams. An error names the field when an angle is not finite,
    /// the resolution is not positive, or `count` is 0 or above [`crate::MAX_BEAMS`].
    ///
    /// ```
    /// let e = glm_sim::BeamFan::new(0.0, -0.1, 5).unwrap_err();
    /// assert!(e.to_string().contains("resolution"));
    /// ```
    pub fn new(angle_min: f64, resolution: f64, count: usize) -> Result<BeamFan, LaserError> {
        let bad = |field, reason| Err(LaserError::Invalid { field, reason });
        if !angle_min.is_finite() {
            return bad("angle_min", "not finite");
        }
        if !(resolution.is_finite() && resolution > 0.0) {
            return bad("resolution", "must be finite and > 0");
        }
        if count == 0 || count > crate::MAX_BEAMS {
            return bad("count", "must be in [1, MAX_BEAMS]");
        }
        let angles: Vec<f64> = (0..count)
            .map(|k| angle_min + k as f64 * resolution)
            .collect();
        if !angles[count - 1].is_finite() {
            return bad("resolution", "the last beam angle is not finite");
        }
        let unit = angles.iter().map(|a| (a.cos(), a.sin())).collect();
        Ok(BeamFan {
            angle_min,
            resolution,
            angles,
            unit,
        })
    }

    /// Number of beams.
    ///
    /// ```
    /// assert_eq!(glm_sim::BeamFan::new(0.0, 0.1, 5).unwrap().len(), 5);
    /// ```
    pub fn len(&self) -> usize {
        self.angles.len()
    }

    /// Always false: a fan has at least one beam.
    ///
    /// ```
    /// assert!(!glm_sim::BeamFan::new(0.0, 0.1, 1).unwrap().is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.angles.is_empty()
    }

    /// Angle of beam k relative to the heading, radians (`angle_min + k·resolution`).
    ///
    /// ```
    /// assert!((glm_sim::BeamFan::new(-1.0, 0.5, 5).unwrap().angle(2) - 0.0).abs() < 1e-15);
    /// ```
    pub fn angle(&self, k: usize) -> f64 {
        self.angle_min + k as f64 * self.resolution
    }

    /// All beam angles relative to the heading, radians.
    ///
    /// ```
    /// assert_eq!(glm_sim::BeamFan::new(0.0, 0.5, 3).unwrap().angles(), &[0.0, 0.5, 1.0]);
    /// ```
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }
}
